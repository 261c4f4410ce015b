//! Turning circle per IMO MSC.137(76) and MSC/Circ.1053.
//!
//! From a steady straight approach the rudder is put over at t = 0 (the execute) and held.
//! Positions are those of the midship point O. With ψ₀ the heading at execute and P₀ the
//! position there:
//! - advance: distance travelled along the original course, from P₀ to where the heading has
//!   changed by 90°;
//! - transfer: distance perpendicular to the original course at a 90° heading change;
//! - tactical diameter: distance perpendicular to the original course at a 180° change;
//! - steady turning diameter: the distance between the positions at 360° and 540° heading
//!   change, a chord across a half circle once the turn is steady (also 2U/|r| there);
//! - speed loss: 1 − U_steady/U₀ with U_steady at 540° (or at the end of a shorter run).
//!
//! Distances are reported as magnitudes; `turn_to_starboard` says which way the ship turned.

use super::simulate::{HoldRudder, IntegratorChoice, Trajectory, max_abs, simulate};
use crate::physics::ship::ShipModel;
use crate::physics::state::*;
use crate::physics::weather::Weather;

/// Inputs of a turning-circle run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurningSpec {
    /// Approach speed [m/s].
    pub approach_speed_mps: f64,
    /// Rudder angle [rad]; negative turns to port.
    pub rudder_rad: f64,
    /// Propeller rate [rev/s].
    pub propeller_rate_rps: f64,
    /// Simulated duration after the execute [s].
    pub duration_s: f64,
    /// Integrator.
    pub integrator: IntegratorChoice,
    /// Step budget: accepted plus rejected steps (see
    /// [`DEFAULT_MAX_STEPS`](super::simulate::DEFAULT_MAX_STEPS)).
    pub max_steps: u64,
}

/// Turning-circle indices. Lengths in m, times in s, angles in rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurningResult {
    /// Whether the ship turned to starboard.
    pub turn_to_starboard: bool,
    /// Advance [m].
    pub advance_m: Option<f64>,
    /// Transfer [m].
    pub transfer_m: Option<f64>,
    /// Tactical diameter [m].
    pub tactical_diameter_m: Option<f64>,
    /// Steady turning diameter from the trajectory chord [m].
    pub steady_diameter_m: Option<f64>,
    /// Time from execute to 90° heading change [s].
    pub time_to_90_deg_s: Option<f64>,
    /// Time from execute to 180° heading change [s].
    pub time_to_180_deg_s: Option<f64>,
    /// Speed at the steady point (540°, or the end) [m/s].
    pub steady_speed_mps: f64,
    /// Yaw rate at the steady point [rad/s].
    pub steady_yaw_rate_rad_s: f64,
    /// Drift angle at the steady point [rad].
    pub steady_drift_rad: f64,
    /// Largest |heel| over the run [rad] (0 for a 3-DOF ship).
    pub max_heel_rad: f64,
    /// Speed loss 1 − U_steady/U₀ [-].
    pub speed_loss: f64,
}

/// Runs the turning circle in calm water and returns the trajectory.
pub fn run(ship: &ShipModel, spec: &TurningSpec) -> Trajectory {
    run_in(ship, &Weather::calm(), spec)
}

/// Runs the manoeuvre in `weather`.
pub fn run_in(ship: &ShipModel, weather: &Weather, spec: &TurningSpec) -> Trajectory {
    let initial = MotionState::straight_ahead(spec.approach_speed_mps, 0.0)
        .with_propeller_rate(spec.propeller_rate_rps)
        .to_vector();
    simulate(
        ship,
        weather,
        initial,
        spec.propeller_rate_rps,
        &mut HoldRudder(spec.rudder_rad),
        spec.integrator,
        spec.duration_s,
        spec.max_steps,
    )
}

/// Extracts the indices from a turning trajectory. A run that did not complete (diverged, or
/// out of its step budget) has none: every index is `None` or NaN, since what it recorded
/// before it stopped is no turning circle of the ship.
pub fn indices(traj: &Trajectory) -> TurningResult {
    let first = traj.samples[0].y;
    let last = traj.samples.last().map_or(first, |s| s.y);
    let starboard = last[IX_HEADING] >= first[IX_HEADING];
    if !traj.status.completed() {
        return TurningResult {
            turn_to_starboard: starboard,
            advance_m: None,
            transfer_m: None,
            tactical_diameter_m: None,
            steady_diameter_m: None,
            time_to_90_deg_s: None,
            time_to_180_deg_s: None,
            steady_speed_mps: f64::NAN,
            steady_yaw_rate_rad_s: f64::NAN,
            steady_drift_rad: f64::NAN,
            max_heel_rad: f64::NAN,
            speed_loss: f64::NAN,
        };
    }
    let sign = if starboard { 1.0 } else { -1.0 };
    let psi0 = first[IX_HEADING];
    let (s0, c0) = psi0.sin_cos();
    let at_change = |deg: f64| -> Option<(f64, StateVector)> {
        let level = psi0 + sign * deg.to_radians();
        let t = traj.first_crossing(IX_HEADING, level, starboard)?;
        Some((t, traj.state_at(t)))
    };
    let along =
        |y: &StateVector| (y[IX_NORTH] - first[IX_NORTH]) * c0 + (y[IX_EAST] - first[IX_EAST]) * s0;
    let across = |y: &StateVector| {
        (-(y[IX_NORTH] - first[IX_NORTH]) * s0 + (y[IX_EAST] - first[IX_EAST]) * c0).abs()
    };
    let p90 = at_change(90.0);
    let p180 = at_change(180.0);
    let p360 = at_change(360.0);
    let p540 = at_change(540.0);
    let steady_diameter_m = match (p360, p540) {
        (Some((_, a)), Some((_, b))) => {
            Some((a[IX_NORTH] - b[IX_NORTH]).hypot(a[IX_EAST] - b[IX_EAST]))
        }
        _ => None,
    };
    let steady = p540.map_or(last, |(_, y)| y);
    let steady_speed = steady[IX_SURGE].hypot(steady[IX_SWAY]);
    let approach = first[IX_SURGE].hypot(first[IX_SWAY]);
    let max_heel_rad = max_abs(traj, IX_HEEL, IX_ROLL_RATE);
    TurningResult {
        turn_to_starboard: starboard,
        advance_m: p90.map(|(_, y)| along(&y)),
        transfer_m: p90.map(|(_, y)| across(&y)),
        tactical_diameter_m: p180.map(|(_, y)| across(&y)),
        steady_diameter_m,
        time_to_90_deg_s: p90.map(|(t, _)| t),
        time_to_180_deg_s: p180.map(|(t, _)| t),
        steady_speed_mps: steady_speed,
        steady_yaw_rate_rad_s: steady[IX_YAW_RATE],
        steady_drift_rad: (-steady[IX_SWAY]).atan2(steady[IX_SURGE]),
        max_heel_rad,
        speed_loss: 1.0 - steady_speed / approach,
    }
}
