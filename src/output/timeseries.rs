//! The time series of a simulated manoeuvre, resampled at a fixed output interval from the
//! integrator's dense output, with the loads of every force model recomputed at each instant.

use super::parquet::Column;
use crate::maneuver::simulate::Trajectory;
use crate::physics::Loads;
use crate::physics::ship::{LoadBreakdown, ShipModel};
use crate::physics::state::*;
use crate::physics::weather::Weather;

/// Names of the fixed columns of a time series, shared by its writer ([`columns`]) and its
/// readers (the study report). The loads of each force model follow as `{model}_x_n`,
/// `{model}_y_n`, `{model}_k_nm` and `{model}_n_nm`.
pub(crate) mod column {
    /// Time since the first execute [s].
    pub(crate) const T_S: &str = "t_s";
    /// North position of midship [m].
    pub(crate) const X_NORTH_M: &str = "x_north_m";
    /// East position of midship [m].
    pub(crate) const Y_EAST_M: &str = "y_east_m";
    /// Heading, clockwise from north, not wrapped [rad].
    pub(crate) const PSI_RAD: &str = "psi_rad";
    /// Heel, starboard down positive [rad].
    pub(crate) const PHI_RAD: &str = "phi_rad";
    /// Surge velocity of midship [m/s].
    pub(crate) const U_MPS: &str = "u_mps";
    /// Sway velocity of midship, to starboard [m/s].
    pub(crate) const V_MPS: &str = "v_mps";
    /// Yaw rate [rad/s].
    pub(crate) const R_RAD_S: &str = "r_rad_s";
    /// Roll rate [rad/s].
    pub(crate) const P_RAD_S: &str = "p_rad_s";
    /// Speed U of midship [m/s].
    pub(crate) const SPEED_MPS: &str = "speed_mps";
    /// Drift angle atan2(-v, u) [rad].
    pub(crate) const DRIFT_RAD: &str = "drift_rad";
    /// Rudder angle, positive to starboard [rad].
    pub(crate) const RUDDER_ANGLE_RAD: &str = "rudder_angle_rad";
    /// Propeller revolutions per second [1/s].
    pub(crate) const PROPELLER_RATE_RPS: &str = "propeller_rate_rps";
    /// Propeller advance ratio J [-].
    pub(crate) const ADVANCE_RATIO: &str = "advance_ratio";
    /// Propeller open-water thrust T [N].
    pub(crate) const THRUST_N: &str = "thrust_n";
    /// Propeller open-water torque Q [N*m].
    pub(crate) const TORQUE_NM: &str = "torque_nm";
    /// Delivered power 2 pi n Q [W].
    pub(crate) const DELIVERED_POWER_W: &str = "delivered_power_w";
    /// Governor set point n_c [1/s].
    pub(crate) const COMMANDED_RATE_RPS: &str = "commanded_rate_rps";
    /// Engine brake torque Q_E [N*m].
    pub(crate) const ENGINE_TORQUE_NM: &str = "engine_torque_nm";
    /// Engine envelope torque limit Q_max(n) [N*m].
    pub(crate) const ENGINE_TORQUE_LIMIT_NM: &str = "engine_torque_limit_nm";
    /// Engine brake power 2 pi n Q_E [W].
    pub(crate) const BRAKE_POWER_W: &str = "brake_power_w";
}

/// File metadata keys of a study's time series (`timeseries/*.parquet`), shared by the study
/// runner that writes them and the report that reads them.
pub(crate) mod meta {
    /// weatherly version.
    pub(crate) const VERSION: &str = "weatherly.version";
    /// Study name.
    pub(crate) const STUDY: &str = "weatherly.study";
    /// Run index.
    pub(crate) const RUN_INDEX: &str = "weatherly.run_index";
    /// Variant name.
    pub(crate) const VARIANT: &str = "weatherly.variant";
    /// Scenario name.
    pub(crate) const SCENARIO: &str = "weatherly.scenario";
    /// Why the run was kept: `worst` or `chosen`.
    pub(crate) const SELECTED: &str = "weatherly.selected";
    /// `true` when the run passes at nominal power, else `false`.
    pub(crate) const PASS: &str = "weatherly.pass";
}

/// Selects one force model's loads from a breakdown.
type LoadPicker = fn(&LoadBreakdown) -> Loads;

/// Columns of the time series of `traj`, sampled every `interval_s` from 0 to the end.
pub fn columns(
    ship: &ShipModel,
    weather: &Weather,
    traj: &Trajectory,
    interval_s: f64,
) -> Vec<Column> {
    let end = traj.end_time();
    let count = (end / interval_s).floor() as usize + 1;
    let mut times: Vec<f64> = (0..count).map(|i| i as f64 * interval_s).collect();
    if times.last().is_some_and(|&t| t < end) {
        times.push(end);
    }
    let mut rows = Vec::with_capacity(times.len());
    for &t in &times {
        let y = traj.state_at(t);
        let controls = traj.controls_at(t);
        rows.push((y, controls, ship.evaluate_in(weather, t, &y, &controls)));
    }
    let rows = &rows;
    let col = |name: &str, unit: &str, description: &str, f: &dyn Fn(usize) -> f64| {
        Column::f64(name, unit, description, (0..rows.len()).map(f).collect())
    };
    let state = |index: usize| move |i: usize| rows[i].0[index];
    let mut out = vec![
        Column::f64(
            column::T_S,
            "s",
            "time since the first execute",
            times.clone(),
        ),
        col(
            column::X_NORTH_M,
            "m",
            "north position of midship",
            &state(IX_NORTH),
        ),
        col(
            column::Y_EAST_M,
            "m",
            "east position of midship",
            &state(IX_EAST),
        ),
        col(
            column::PSI_RAD,
            "rad",
            "heading, clockwise from north, not wrapped",
            &state(IX_HEADING),
        ),
        col(
            column::PHI_RAD,
            "rad",
            "heel, starboard down positive",
            &state(IX_HEEL),
        ),
        col(
            column::U_MPS,
            "m/s",
            "surge velocity of midship",
            &state(IX_SURGE),
        ),
        col(
            column::V_MPS,
            "m/s",
            "sway velocity of midship, to starboard",
            &state(IX_SWAY),
        ),
        col(column::R_RAD_S, "rad/s", "yaw rate", &state(IX_YAW_RATE)),
        col(column::P_RAD_S, "rad/s", "roll rate", &state(IX_ROLL_RATE)),
        col(column::SPEED_MPS, "m/s", "speed U of midship", &|i| {
            rows[i].0[IX_SURGE].hypot(rows[i].0[IX_SWAY])
        }),
        col(column::DRIFT_RAD, "rad", "drift angle atan2(-v, u)", &|i| {
            (-rows[i].0[IX_SWAY]).atan2(rows[i].0[IX_SURGE])
        }),
        col(
            column::RUDDER_ANGLE_RAD,
            "rad",
            "rudder angle, positive to starboard",
            &|i| rows[i].1.rudder_angle_rad,
        ),
        col(
            column::PROPELLER_RATE_RPS,
            "1/s",
            "propeller revolutions per second",
            &state(IX_SHAFT_RATE),
        ),
        col(
            column::ADVANCE_RATIO,
            "1",
            "propeller advance ratio J",
            &|i| rows[i].2.propeller.advance_ratio,
        ),
        col(
            column::THRUST_N,
            "N",
            "propeller open-water thrust T",
            &|i| rows[i].2.propeller.thrust_n,
        ),
    ];
    // Torque and delivered power, where the ship's K_Q is known.
    if ship.propeller.open_water.kq_coefficients.is_some() {
        let tp = |i: usize| {
            ship.propeller
                .torque_and_power(&rows[i].2.propeller)
                .unwrap_or((0.0, 0.0))
        };
        out.push(col(
            column::TORQUE_NM,
            "N*m",
            "propeller open-water torque Q",
            &|i| tp(i).0,
        ));
        out.push(col(
            column::DELIVERED_POWER_W,
            "W",
            "delivered power 2 pi n Q",
            &|i| tp(i).1,
        ));
    }
    if ship.machinery.is_some() {
        let engine = |i: usize| rows[i].2.engine.unwrap_or_default();
        out.push(col(
            column::COMMANDED_RATE_RPS,
            "1/s",
            "governor set point n_c",
            &|i| rows[i].1.commanded_rate_rps,
        ));
        out.push(col(
            column::ENGINE_TORQUE_NM,
            "N*m",
            "engine brake torque Q_E",
            &|i| engine(i).torque_nm,
        ));
        out.push(col(
            column::ENGINE_TORQUE_LIMIT_NM,
            "N*m",
            "engine envelope torque limit Q_max(n)",
            &|i| engine(i).torque_limit_nm,
        ));
        out.push(col(
            column::BRAKE_POWER_W,
            "W",
            "engine brake power 2 pi n Q_E",
            &|i| engine(i).brake_power_w,
        ));
    }
    let models: [(&str, LoadPicker); 8] = [
        ("hull", |b| b.hull),
        ("resistance", |b| b.resistance),
        ("propeller", |b| b.propeller),
        ("rudder", |b| b.rudder),
        ("hydrostatic", |b| b.hydrostatics),
        ("waves", |b| b.waves),
        ("wind", |b| b.wind),
        ("total", |b| b.total()),
    ];
    for (name, pick) in models {
        let loads: Vec<Loads> = rows.iter().map(|r| pick(&r.2.loads)).collect();
        let component = |suffix: &str, unit: &str, what: &str, f: fn(&Loads) -> f64| {
            Column::f64(
                format!("{name}_{suffix}"),
                unit,
                format!("{what} of the {name} loads about midship"),
                loads.iter().map(f).collect(),
            )
        };
        out.push(component("x_n", "N", "surge force X", |l| l.surge_n));
        out.push(component("y_n", "N", "sway force Y", |l| l.sway_n));
        out.push(component("k_nm", "N*m", "roll moment K", |l| l.roll_nm));
        out.push(component("n_nm", "N*m", "yaw moment N", |l| l.yaw_nm));
    }
    out
}
