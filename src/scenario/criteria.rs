//! Success criteria of the adverse-weather scenarios and their per-run margins.
//!
//! The measures follow the criteria recalled from SHOPERA and Shigunov (2018), "Manoeuvrability in
//! adverse conditions: rational criteria and standards", J. Mar. Sci. Technol. (the list itself not
//! confirmed, [M]): heading error and rudder usage while holding a heading, success of a heading
//! change within a time limit, and the speed made good. The numeric standards are study parameters,
//! because Shigunov's values could not be confirmed [M]; the defaults below say where they come
//! from. Every measure is reported with its margin (positive = passed by that much), not only the
//! verdict, so that a study can say how close a run came.

use serde::{Deserialize, Serialize};

use crate::maneuver::simulate::{RunStatus, Trajectory};
use crate::physics::ship::ShipModel;
use crate::physics::state::*;
use crate::physics::wave_drift::wrap_angle;

/// Which speed the speed criterion measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum SpeedMeasure {
    /// Mean surge velocity through the water (the ship's headway), for advancing into the
    /// weather (MEPC.1/Circ.850/Rev.3: "speed … through water").
    Headway,
    /// Speed made good along the target heading: the displacement over the window projected on
    /// the target heading, divided by its length (making headway away from the coast).
    MadeGood,
}

/// Acceptance standards of a scenario. Angles [rad], speeds [m/s], times [s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Criteria {
    /// Required speed [m/s].
    pub min_speed_mps: f64,
    /// How the speed is measured.
    pub(crate) speed_measure: SpeedMeasure,
    /// Length of the evaluation window at the end of the run [s].
    pub window_s: f64,
    /// Largest |heading error| inside the window [rad].
    pub max_heading_error_rad: f64,
    /// Largest mean |rudder angle| inside the window [rad]: a reserve must stay for gusts.
    pub max_mean_rudder_rad: f64,
    /// Largest |rudder angle| inside the window [rad].
    pub max_peak_rudder_rad: f64,
    /// For a heading change: the latest time [s] by which |heading error| must first fall
    /// below `turn_tolerance_rad`.
    pub max_turn_time_s: Option<f64>,
    /// Heading error [rad] at which a turn counts as completed.
    pub turn_tolerance_rad: f64,
}

/// Measures of one run and their margins against the criteria.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// All criteria met and the run completed.
    pub pass: bool,
    /// `ok`, `diverged` (the state left its physical bounds) or `failed` (the step budget ran
    /// out).
    pub status: &'static str,
    /// Why the run did not complete, with the time (`None` when it did).
    pub reason: Option<String>,
    /// The criteria that failed (empty when passed); only `diverged` or `step_budget` for a
    /// run that did not complete, whose measures are not computed.
    pub failed: Vec<&'static str>,
    /// The speed that the speed criterion measures, over the window [m/s].
    pub speed_mps: f64,
    /// Mean surge velocity over the window [m/s].
    pub mean_headway_mps: f64,
    /// Lowest surge velocity inside the window [m/s].
    pub min_headway_mps: f64,
    /// Speed made good along the target heading over the window [m/s].
    pub speed_made_good_mps: f64,
    /// Largest |heading error| inside the window [rad].
    pub max_heading_error_rad: f64,
    /// Mean |rudder angle| inside the window [rad].
    pub mean_abs_rudder_rad: f64,
    /// Largest |rudder angle| inside the window [rad].
    pub max_abs_rudder_rad: f64,
    /// Time at which |heading error| first fell below the turn tolerance [s], if it did.
    pub time_to_turn_s: Option<f64>,
    /// Largest engine brake power over the run, as a fraction of MCR (if simulated) [-].
    pub max_engine_load: Option<f64>,
    /// Largest ratio of engine torque to its envelope limit over the run (≤ 1) [-].
    pub max_torque_utilisation: Option<f64>,
    /// Largest |heel| over the run, at the integrator's accepted steps [rad] (0 when roll is
    /// not simulated; NaN for a run that did not complete).
    pub max_heel_rad: f64,
    /// The ship's heel validity limit (`ship.heel_limit_deg`) [rad]; `None` when roll is not
    /// simulated.
    pub heel_limit_rad: Option<f64>,
    /// Whether the largest |heel| exceeded the heel validity limit: the run left the range in
    /// which the hull and hydrostatic models are taken to hold, so it does not pass (failed
    /// criterion `heel_limit`) whatever its other measures. Distinct from the divergence bound
    /// ([`crate::maneuver::simulate::HEEL_BOUND_RAD`]), at which the run stops.
    pub beyond_heel_limit: bool,
    /// Margins: measure minus standard (speed), or standard minus measure (the others).
    pub margins: Margins,
}

/// Per-run margins, positive when the criterion is met.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Margins {
    /// speed − required [m/s].
    pub speed_mps: f64,
    /// limit − max |heading error| [rad].
    pub heading_rad: f64,
    /// limit − mean |rudder| [rad].
    pub mean_rudder_rad: f64,
    /// limit − max |rudder| [rad].
    pub peak_rudder_rad: f64,
    /// limit − time to turn [s] (−∞ when the turn was never completed), if the scenario has a
    /// turn.
    pub turn_time_s: Option<f64>,
}

/// Output sampling of the window [s]: fine next to the rudder rate and the wave groups.
const MEASURE_STEP_S: f64 = 0.5;

/// The outcome of a run that did not complete: it fails, with the reason, and reports no
/// measures (NaN, `None`): what it recorded before it stopped says nothing about the criteria.
fn incomplete(
    status: &'static str,
    reason: String,
    criterion: &'static str,
    c: &Criteria,
) -> Outcome {
    let nan = f64::NAN;
    Outcome {
        pass: false,
        status,
        reason: Some(reason),
        failed: vec![criterion],
        speed_mps: nan,
        mean_headway_mps: nan,
        min_headway_mps: nan,
        speed_made_good_mps: nan,
        max_heading_error_rad: nan,
        mean_abs_rudder_rad: nan,
        max_abs_rudder_rad: nan,
        time_to_turn_s: None,
        max_engine_load: None,
        max_torque_utilisation: None,
        max_heel_rad: nan,
        heel_limit_rad: None,
        beyond_heel_limit: false,
        margins: Margins {
            speed_mps: nan,
            heading_rad: nan,
            mean_rudder_rad: nan,
            peak_rudder_rad: nan,
            turn_time_s: c.max_turn_time_s.map(|_| nan),
        },
    }
}

/// Evaluates `traj` (run with target heading `target_heading_rad`) against `criteria`.
pub(crate) fn evaluate(
    ship: &ShipModel,
    traj: &Trajectory,
    target_heading_rad: f64,
    criteria: &Criteria,
    duration_s: f64,
) -> Outcome {
    let end = traj.end_time();
    match traj.status {
        RunStatus::Completed if end < duration_s - 1e-9 => {
            let reason = format!("the run ended at t = {end:.1} s, before its {duration_s} s");
            return incomplete("diverged", reason, "diverged", criteria);
        }
        RunStatus::Completed => {}
        RunStatus::Diverged { .. } => {
            let reason = traj.status.reason().unwrap_or_default();
            return incomplete("diverged", reason, "diverged", criteria);
        }
        RunStatus::StepBudgetExhausted { .. } => {
            let reason = traj.status.reason().unwrap_or_default();
            return incomplete("failed", reason, "step_budget", criteria);
        }
    }
    let from = (end - criteria.window_s).max(0.0);
    let count = (((end - from) / MEASURE_STEP_S).round() as usize).max(1);
    let times: Vec<f64> = (0..=count)
        .map(|k| from + (end - from) * k as f64 / count as f64)
        .collect();
    let error = |y: &StateVector| wrap_angle(target_heading_rad - y[IX_HEADING]).abs();
    let (mut sum_u, mut min_u, mut max_err, mut sum_rudder, mut max_rudder) =
        (0.0, f64::INFINITY, 0.0f64, 0.0, 0.0f64);
    let mut at = traj.cursor();
    for &t in &times {
        let y = at.state_at(t);
        let rudder = at.controls_at(t).rudder_angle_rad.abs();
        sum_u += y[IX_SURGE];
        min_u = min_u.min(y[IX_SURGE]);
        max_err = max_err.max(error(&y));
        sum_rudder += rudder;
        max_rudder = max_rudder.max(rudder);
    }
    let n = times.len() as f64;
    let (y0, y1) = (traj.state_at(from), traj.state_at(end));
    let (s, c) = target_heading_rad.sin_cos();
    let made_good = if end > from {
        ((y1[IX_NORTH] - y0[IX_NORTH]) * c + (y1[IX_EAST] - y0[IX_EAST]) * s) / (end - from)
    } else {
        0.0
    };
    let time_to_turn_s = first_time_within(traj, target_heading_rad, criteria.turn_tolerance_rad);
    let mean_headway = sum_u / n;
    let speed = match criteria.speed_measure {
        SpeedMeasure::Headway => mean_headway,
        SpeedMeasure::MadeGood => made_good,
    };
    let margins = Margins {
        speed_mps: speed - criteria.min_speed_mps,
        heading_rad: criteria.max_heading_error_rad - max_err,
        mean_rudder_rad: criteria.max_mean_rudder_rad - sum_rudder / n,
        peak_rudder_rad: criteria.max_peak_rudder_rad - max_rudder,
        turn_time_s: criteria
            .max_turn_time_s
            .map(|limit| time_to_turn_s.map_or(f64::NEG_INFINITY, |t| limit - t)),
    };
    let mut failed = Vec::new();
    for (name, margin) in [
        ("speed", margins.speed_mps),
        ("heading_error", margins.heading_rad),
        ("mean_rudder", margins.mean_rudder_rad),
        ("peak_rudder", margins.peak_rudder_rad),
        ("turn_time", margins.turn_time_s.unwrap_or(0.0)),
    ] {
        // NaN fails too.
        if margin.is_nan() || margin < 0.0 {
            failed.push(name);
        }
    }
    let max_heel_rad = max_abs_heel(traj);
    let heel_limit_rad = ship.heel_limit_rad();
    let beyond_heel_limit = heel_limit_rad.is_some_and(|limit| max_heel_rad > limit);
    if beyond_heel_limit {
        failed.push("heel_limit");
    }
    let (max_engine_load, max_torque_utilisation) = engine_extremes(ship, traj);
    Outcome {
        pass: failed.is_empty(),
        status: "ok",
        reason: None,
        failed,
        speed_mps: speed,
        mean_headway_mps: mean_headway,
        min_headway_mps: min_u,
        speed_made_good_mps: made_good,
        max_heading_error_rad: max_err,
        mean_abs_rudder_rad: sum_rudder / n,
        max_abs_rudder_rad: max_rudder,
        time_to_turn_s,
        max_engine_load,
        max_torque_utilisation,
        max_heel_rad,
        heel_limit_rad,
        beyond_heel_limit,
        margins,
    }
}

/// Largest |heel| over the accepted steps of `traj` [rad].
fn max_abs_heel(traj: &Trajectory) -> f64 {
    traj.samples
        .iter()
        .map(|s| s.y[IX_HEEL].abs())
        .fold(0.0, f64::max)
}

/// The first time at which |ψ_ref − ψ| falls below `tolerance`, on the dense output (the
/// error is piecewise smooth, so a 1-s scan refined by bisection finds the crossing).
fn first_time_within(traj: &Trajectory, target: f64, tolerance: f64) -> Option<f64> {
    let mut at = traj.cursor();
    let mut g = |t: f64| wrap_angle(target - at.state_at(t)[IX_HEADING]).abs() - tolerance;
    if g(0.0) <= 0.0 {
        return Some(0.0);
    }
    let end = traj.end_time();
    let mut t0 = 0.0;
    while t0 < end {
        let t1 = (t0 + 1.0).min(end);
        if g(t1) <= 0.0 {
            let (mut lo, mut hi) = (t0, t1);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if g(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(hi);
        }
        t0 = t1;
    }
    None
}

/// Largest brake-power fraction of MCR and torque utilisation over the recorded steps.
fn engine_extremes(ship: &ShipModel, traj: &Trajectory) -> (Option<f64>, Option<f64>) {
    let Some(engine) = ship.simulated_engine() else {
        return (None, None);
    };
    let (mut load, mut utilisation) = (0.0f64, 0.0f64);
    let mut at = traj.cursor();
    for s in &traj.samples {
        let e = ship
            .engine_point(&s.y, &at.controls_at(s.t))
            .unwrap_or_default();
        load = load.max(e.brake_power_w / engine.mcr_w);
        if e.torque_limit_nm > 0.0 {
            utilisation = utilisation.max(e.torque_nm / e.torque_limit_nm);
        }
    }
    (Some(load), Some(utilisation))
}
