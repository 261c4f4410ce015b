//! The time series of a simulated manoeuvre, resampled at a fixed output interval from the
//! integrator's dense output, with the loads of every force model recomputed at each instant.

use super::parquet::Column;
use crate::maneuver::simulate::Trajectory;
use crate::physics::Loads;
use crate::physics::ship::{LoadBreakdown, ShipModel};
use crate::physics::state::*;
use crate::physics::weather::Weather;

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
        Column::f64("t_s", "s", "time since the first execute", times.clone()),
        col(
            "x_north_m",
            "m",
            "north position of midship",
            &state(IX_NORTH),
        ),
        col("y_east_m", "m", "east position of midship", &state(IX_EAST)),
        col(
            "psi_rad",
            "rad",
            "heading, clockwise from north, not wrapped",
            &state(IX_HEADING),
        ),
        col(
            "phi_rad",
            "rad",
            "heel, starboard down positive",
            &state(IX_HEEL),
        ),
        col(
            "u_mps",
            "m/s",
            "surge velocity of midship",
            &state(IX_SURGE),
        ),
        col(
            "v_mps",
            "m/s",
            "sway velocity of midship, to starboard",
            &state(IX_SWAY),
        ),
        col("r_rad_s", "rad/s", "yaw rate", &state(IX_YAW_RATE)),
        col("p_rad_s", "rad/s", "roll rate", &state(IX_ROLL_RATE)),
        col("speed_mps", "m/s", "speed U of midship", &|i| {
            rows[i].0[IX_SURGE].hypot(rows[i].0[IX_SWAY])
        }),
        col("drift_rad", "rad", "drift angle atan2(-v, u)", &|i| {
            (-rows[i].0[IX_SWAY]).atan2(rows[i].0[IX_SURGE])
        }),
        col(
            "rudder_angle_rad",
            "rad",
            "rudder angle, positive to starboard",
            &|i| rows[i].1.rudder_angle_rad,
        ),
        col(
            "propeller_rate_rps",
            "1/s",
            "propeller revolutions per second",
            &state(IX_SHAFT_RATE),
        ),
        col("advance_ratio", "1", "propeller advance ratio J", &|i| {
            rows[i].2.propeller.advance_ratio
        }),
        col("thrust_n", "N", "propeller open-water thrust T", &|i| {
            rows[i].2.propeller.thrust_n
        }),
    ];
    // Torque and delivered power, where the ship's K_Q is known.
    if ship.propeller.open_water.kq_coefficients.is_some() {
        let tp = |i: usize| {
            ship.propeller
                .torque_and_power(&rows[i].2.propeller)
                .unwrap_or((0.0, 0.0))
        };
        out.push(col(
            "torque_nm",
            "N*m",
            "propeller open-water torque Q",
            &|i| tp(i).0,
        ));
        out.push(col(
            "delivered_power_w",
            "W",
            "delivered power 2 pi n Q",
            &|i| tp(i).1,
        ));
    }
    if ship.machinery.is_some() {
        let engine = |i: usize| rows[i].2.engine.unwrap_or_default();
        out.push(col(
            "commanded_rate_rps",
            "1/s",
            "governor set point n_c",
            &|i| rows[i].1.commanded_rate_rps,
        ));
        out.push(col(
            "engine_torque_nm",
            "N*m",
            "engine brake torque Q_E",
            &|i| engine(i).torque_nm,
        ));
        out.push(col(
            "engine_torque_limit_nm",
            "N*m",
            "engine envelope torque limit Q_max(n)",
            &|i| engine(i).torque_limit_nm,
        ));
        out.push(col(
            "brake_power_w",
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
