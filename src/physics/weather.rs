//! The environmental loads of one ship in one environment: second-order wave drift and wind,
//! prepared once per run (the wave model precomputes its per-component coefficients) and then
//! evaluated like any other force model.

use super::state::{IX_EAST, IX_HEADING, IX_NORTH, IX_SURGE, StateVector};
use super::waves::{DriftCoefficientUpdate, DriftNode, WaveDrift, table_speed_of_surge_mps};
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
        let (s, c) = input.pose.heading_sin_cos;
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
    /// Prepares the wave-drift loads for the stages of one integrator step of length about
    /// `step_s` from time `t_s`, state `y` and rate `dydt` (called by the time-stepping driver
    /// once per step), as the wave model's [`DriftCoefficientUpdate`] says:
    /// - `PerStep`: the coefficients held at the step's predicted middle, `y + h/2·dydt`, so
    ///   that the held heading and speed do not lag by half a step
    ///   ([`WaveDrift::hold_drift_coefficients`]);
    /// - `InterpolatedInTime`: the loads at the start and at the predicted end, `y + h·dydt`,
    ///   with the start's velocity over ground ([`WaveDrift::hold_drift_nodes`]);
    /// - `PerEvaluation`: nothing.
    ///
    /// Nothing to do without waves.
    pub fn hold_drift(&self, t_s: f64, y: &StateVector, dydt: &StateVector, step_s: f64) {
        let Some(w) = &self.waves else {
            return;
        };
        let advanced = |fraction: f64| -> StateVector {
            std::array::from_fn(|i| y[i] + fraction * step_s * dydt[i])
        };
        match w.coefficient_update() {
            DriftCoefficientUpdate::PerEvaluation => {}
            DriftCoefficientUpdate::PerStep => {
                let middle = advanced(0.5);
                w.hold_drift_coefficients(
                    middle[IX_HEADING],
                    table_speed_of_surge_mps(middle[IX_SURGE]),
                );
            }
            DriftCoefficientUpdate::InterpolatedInTime => {
                let node = |t_s: f64, s: &StateVector| DriftNode {
                    t_s,
                    north_m: s[IX_NORTH],
                    east_m: s[IX_EAST],
                    heading_rad: s[IX_HEADING],
                    table_speed_mps: table_speed_of_surge_mps(s[IX_SURGE]),
                    north_rate_mps: dydt[IX_NORTH],
                    east_rate_mps: dydt[IX_EAST],
                };
                w.hold_drift_nodes(&node(t_s, y), &node(t_s + step_s, &advanced(1.0)));
            }
        }
    }

    /// Ends the hold of [`Weather::hold_drift`].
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
