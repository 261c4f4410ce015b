//! The environmental loads of one ship in one environment: second-order wave drift and wind,
//! prepared once per run (the wave model precomputes its per-component coefficients) and then
//! evaluated like any other force model.

use super::waves::WaveDrift;
use super::wind::WindLoadModel;
use super::{ForceInput, ForceModel, Loads};
use crate::environment::wind_field::WindField;

/// Wind acting on a ship: the ship's load coefficients and the air's motion.
#[derive(Debug, Clone)]
pub struct WindForcing {
    /// The ship's wind-load model.
    pub(crate) model: WindLoadModel,
    /// The wind field (mean plus gusts).
    pub(crate) field: WindField,
}

impl ForceModel for WindForcing {
    fn loads(&self, input: &ForceInput) -> Loads {
        let [north, east] = self.field.air_velocity_mps(input.time_s);
        let (s, c) = input.pose.heading_rad.sin_cos();
        // Earth (north, east) to horizontal body axes (forward, starboard).
        let air_body = [north * c + east * s, -north * s + east * c];
        let k = &input.kinematics;
        self.model.excess_over_still_air(air_body, [k.u, k.v])
    }
}

/// Environmental forcing of a run. [`Weather::calm`] has none, and then the ship's loads are
/// exactly its calm-water loads.
#[derive(Debug, Clone, Default)]
pub struct Weather {
    /// Second-order wave loads.
    pub waves: Option<WaveDrift>,
    /// Wind loads.
    pub wind: Option<WindForcing>,
}

impl Weather {
    /// No waves, no wind.
    pub fn calm() -> Self {
        Weather::default()
    }

    /// (wave loads, wind loads) for the input; zero where absent.
    pub(crate) fn loads(&self, input: &ForceInput) -> (Loads, Loads) {
        (
            self.waves.as_ref().map_or(Loads::ZERO, |w| w.loads(input)),
            self.wind.as_ref().map_or(Loads::ZERO, |w| w.loads(input)),
        )
    }
}

impl Weather {
    /// Holds the wave-drift coefficients at the state `y` (its heading and
    /// [`super::waves::table_speed_mps`]; the driver passes the step's predicted middle) for
    /// the stages of that step: see
    /// [`WaveDrift::hold_drift_coefficients`]. Nothing to do without waves.
    pub fn hold_drift_coefficients(&self, y: &super::state::StateVector) {
        if let Some(w) = &self.waves {
            let kinematics = super::ship::ShipModel::kinematics(y);
            w.hold_drift_coefficients(
                y[super::state::IX_HEADING],
                super::waves::table_speed_mps(&kinematics),
            );
        }
    }

    /// Ends the hold of [`Weather::hold_drift_coefficients`].
    pub fn release_drift_coefficients(&self) {
        if let Some(w) = &self.waves {
            w.release_drift_coefficients();
        }
    }

    /// Releases the held wave-drift coefficients when dropped, so that a run that returns
    /// early leaves none behind for the next user of this weather.
    pub(crate) fn drift_hold_release(&self) -> DriftHoldRelease<'_> {
        self.release_drift_coefficients();
        DriftHoldRelease(self)
    }
}

/// See [`Weather::drift_hold_release`].
pub(crate) struct DriftHoldRelease<'a>(&'a Weather);

impl Drop for DriftHoldRelease<'_> {
    fn drop(&mut self) {
        self.0.release_drift_coefficients();
    }
}
