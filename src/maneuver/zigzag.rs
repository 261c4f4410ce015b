//! Zig-zag manoeuvre per IMO MSC.137(76) and MSC/Circ.1053.
//!
//! From a steady straight approach the rudder is put to δ at t = 0 (1st execute). When the
//! heading has changed by the switching angle ψ_s towards the rudder side, the rudder is
//! reversed to −δ (2nd execute); when the heading has changed by ψ_s to the other side, it is
//! reversed again (3rd execute), and so on. Indices:
//! - first overshoot: the largest heading change beyond ψ_s after the 2nd execute;
//! - second overshoot: the same after the 3rd execute, beyond −ψ_s;
//! - initial turning time: time from the 1st to the 2nd execute (the time of the first rudder
//!   reversal);
//! - period: time from the 2nd to the 4th execute, one full cycle of the heading.
//!
//! A negative rudder angle starts the manoeuvre to port.

use super::simulate::{
    IntegratorChoice, Pilot, Sample, Trajectory, crossing_in, heading_change, max_abs, simulate,
    yaw_rate_zeros,
};
use crate::physics::ship::ShipModel;
use crate::physics::state::*;
use crate::physics::weather::Weather;

/// Executes after which a zig-zag stops (the 5th execute ends the second full cycle).
pub const EXECUTES: usize = 5;

/// Inputs of a zig-zag run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZigzagSpec {
    /// Approach speed [m/s].
    pub approach_speed_mps: f64,
    /// Rudder angle δ [rad]; negative starts to port.
    pub rudder_rad: f64,
    /// Switching heading change ψ_s [rad] (> 0).
    pub switch_rad: f64,
    /// Propeller rate [rev/s].
    pub propeller_rate_rps: f64,
    /// Longest simulated time [s].
    pub duration_s: f64,
    /// Integrator.
    pub integrator: IntegratorChoice,
    /// Step budget: accepted plus rejected steps (see
    /// [`DEFAULT_MAX_STEPS`](super::simulate::DEFAULT_MAX_STEPS)).
    pub max_steps: u64,
}

/// Zig-zag indices (angles in rad, times in s).
#[derive(Debug, Clone, PartialEq)]
pub struct ZigzagResult {
    /// First overshoot angle [rad].
    pub first_overshoot_rad: Option<f64>,
    /// Second overshoot angle [rad].
    pub second_overshoot_rad: Option<f64>,
    /// Initial turning time (1st to 2nd execute) [s].
    pub initial_turning_time_s: Option<f64>,
    /// Period (2nd to 4th execute) [s].
    pub period_s: Option<f64>,
    /// Times of all executes [s], the first at 0.
    pub execute_times_s: Vec<f64>,
    /// Largest |heel| [rad].
    pub max_heel_rad: f64,
}

struct ZigzagPilot {
    rudder: f64,
    switch: f64,
    initial_heading: f64,
    /// +1 while the rudder is on the side of the first execute, −1 after a reversal.
    side: f64,
    executes: usize,
}

impl ZigzagPilot {
    /// Heading at which the current rudder side is reversed, and the crossing direction.
    fn target(&self) -> (f64, bool) {
        let direction = self.side * self.rudder.signum();
        (
            self.initial_heading + direction * self.switch,
            direction > 0.0,
        )
    }
}

impl Pilot for ZigzagPilot {
    fn initial_command(&self) -> f64 {
        self.rudder
    }
    fn switch_time(&self, a: &Sample, b: &Sample) -> Option<f64> {
        let (level, rising) = self.target();
        crossing_in(a, b, IX_HEADING, level, rising)
    }
    fn switch(&mut self, _t: f64, _y: &StateVector) -> f64 {
        self.side = -self.side;
        self.executes += 1;
        self.side * self.rudder
    }
    fn finished(&self) -> bool {
        self.executes >= EXECUTES
    }
}

/// Runs the zig-zag in calm water.
pub fn run(ship: &ShipModel, spec: &ZigzagSpec) -> Trajectory {
    run_in(ship, &Weather::calm(), spec)
}

/// Runs the manoeuvre in `weather`.
pub fn run_in(ship: &ShipModel, weather: &Weather, spec: &ZigzagSpec) -> Trajectory {
    let initial = MotionState::straight_ahead(spec.approach_speed_mps, 0.0)
        .with_propeller_rate(spec.propeller_rate_rps)
        .to_vector();
    let mut pilot = ZigzagPilot {
        rudder: spec.rudder_rad,
        switch: spec.switch_rad,
        initial_heading: initial[IX_HEADING],
        side: 1.0,
        executes: 1,
    };
    simulate(
        ship,
        weather,
        initial,
        spec.propeller_rate_rps,
        &mut pilot,
        spec.integrator,
        spec.duration_s,
        spec.max_steps,
    )
}

/// Extracts the indices from a zig-zag trajectory with switching angle `switch_rad`. A run
/// that did not complete (diverged, or out of its step budget) has none: every index is
/// `None` or NaN; only the execute times it reached are kept.
pub fn indices(traj: &Trajectory, switch_rad: f64) -> ZigzagResult {
    let ex = &traj.executes;
    if !traj.status.completed() {
        return ZigzagResult {
            first_overshoot_rad: None,
            second_overshoot_rad: None,
            initial_turning_time_s: None,
            period_s: None,
            execute_times_s: ex.clone(),
            max_heel_rad: f64::NAN,
        };
    }
    let overshoot = |k: usize| -> Option<f64> {
        // After execute k (1-based: k = 2 or 3) the heading keeps going until r = 0.
        let from = *ex.get(k - 1)?;
        let to = ex.get(k).copied().unwrap_or(traj.end_time());
        let t = *yaw_rate_zeros(traj, from, to).first()?;
        let change = heading_change(traj, &traj.state_at(t)).abs();
        Some(change - switch_rad)
    };
    ZigzagResult {
        first_overshoot_rad: overshoot(2),
        second_overshoot_rad: overshoot(3),
        initial_turning_time_s: ex.get(1).copied(),
        period_s: match (ex.get(1), ex.get(3)) {
            (Some(a), Some(b)) => Some(b - a),
            _ => None,
        },
        execute_times_s: ex.clone(),
        max_heel_rad: max_abs(traj, IX_HEEL, IX_ROLL_RATE),
    }
}
