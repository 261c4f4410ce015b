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
