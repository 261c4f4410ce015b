//! The wind as the air's velocity in the earth frame: a steady mean speed and direction, plus
//! longitudinal gusts realised from a gust spectrum (NPD/Frøya or Davenport, see [`super::gust`]).
//! Direction fluctuations are not modelled (the spectra do not cover them).

use super::gust::GustRealisation;

/// Air velocity field, uniform in space.
#[derive(Debug, Clone)]
pub(crate) struct WindField {
    /// Mean wind speed at the reference height [m/s].
    pub(crate) mean_speed_mps: f64,
    /// (sin, cos) of the direction the air moves to (clockwise from north, coming-from + π),
    /// formed once: the direction is steady.
    direction_to_sin_cos: (f64, f64),
    /// Gust speed fluctuations along the mean direction, if any.
    pub(crate) gusts: Option<GustRealisation>,
}

impl WindField {
    /// The field of mean speed `mean_speed_mps` [m/s] blowing to `direction_to_rad` [rad,
    /// clockwise from north], with `gusts` along it.
    pub(crate) fn new(
        mean_speed_mps: f64,
        direction_to_rad: f64,
        gusts: Option<GustRealisation>,
    ) -> Self {
        WindField {
            mean_speed_mps,
            direction_to_sin_cos: direction_to_rad.sin_cos(),
            gusts,
        }
    }

    /// Wind speed at time `t_s` [m/s] (never negative).
    pub(crate) fn speed_mps(&self, t_s: f64) -> f64 {
        let gust = self
            .gusts
            .as_ref()
            .map_or(0.0, |g| g.speed_fluctuation(t_s));
        (self.mean_speed_mps + gust).max(0.0)
    }

    /// Air velocity (north, east) at time `t_s` [m/s].
    pub(crate) fn air_velocity_mps(&self, t_s: f64) -> [f64; 2] {
        let u = self.speed_mps(t_s);
        let (s, c) = self.direction_to_sin_cos;
        [u * c, u * s]
    }
}
