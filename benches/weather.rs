//! Second-order wave drift synthesis and a one-hour low-speed run in a storm sea.
//!
//! - `drift_synthesis_*`: one evaluation of the wave drift loads (all four DOFs) for a
//!   200-component short-crested JONSWAP sea on KVLCC2's empirical drift table; divide by 200
//!   for the cost per component per evaluation. `drift_synthesis_newman_200_components`
//!   interpolates the coefficients at every evaluation (`drift_coefficients =
//!   "per_evaluation"`); with the default `"per_step"` a storm run pays
//!   `drift_hold_coefficients_200_components` once per integrator step and
//!   `drift_synthesis_newman_200_components_held` at each of its stages (the number a run
//!   sees per evaluation).
//! - `one_hour_low_speed_run`: KVLCC2 at 4 kn with the rudder held at 10°, in the IMO adverse
//!   sea of `studies/environments/imo-adverse-head.toml` (200 components, Newman drift, NPD
//!   gusts), 3600 s with the default adaptive integrator; `…_waves_only`: the same sea without
//!   wind, rudder amidships.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use weatherly::maneuver::simulate::IntegratorChoice;
use weatherly::maneuver::{trim, turning};
use weatherly::physics::ForceModel;
use weatherly::physics::ship::ShipModel;
use weatherly::physics::waves::WaveDriftMode;
use weatherly::units::knots_to_mps;

fn repo(p: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn ship() -> ShipModel {
    weatherly::shipfile::load(&repo("studies/ships/kvlcc2.toml")).expect("ship")
}

fn drift_synthesis(c: &mut Criterion) {
    let ship = ship();
    let env =
        weatherly::envfile::load(&repo("studies/environments/imo-adverse-head.toml")).unwrap();
    let weather = env.weather_for(&ship, 0, 3600.0).unwrap();
    let waves = weather.waves.expect("waves");
    assert_eq!(waves.component_count(), 200);
    assert_eq!(waves.mode(), WaveDriftMode::Newman);
    let mut t = 0.0;
    c.bench_function("drift_synthesis_newman_200_components", |b| {
        b.iter(|| {
            t += 0.37;
            black_box(waves.loads_at(black_box(t), 12.0, -3.0, 0.3, 2.0))
        })
    });
    let input = weatherly::physics::ForceInput {
        time_s: 100.0,
        pose: Default::default(),
        kinematics: weatherly::physics::Kinematics::new(2.0, 0.1, 0.001, 0.0, 0.0),
        rudder_angle_rad: 0.0,
        propeller: Default::default(),
    };
    c.bench_function("drift_force_model_200_components", |b| {
        b.iter(|| black_box(&waves).loads(black_box(&input)))
    });
    // With the coefficients held (the default `drift_coefficients = "per_step"`): the
    // time-stepping driver forms them once per integrator step, and each of its stages (six
    // per adaptive step) then costs one held evaluation.
    c.bench_function("drift_hold_coefficients_200_components", |b| {
        b.iter(|| waves.hold_drift_coefficients(black_box(0.3), black_box(2.0)))
    });
    waves.hold_drift_coefficients(0.3, 2.0);
    c.bench_function("drift_synthesis_newman_200_components_held", |b| {
        b.iter(|| {
            t += 0.37;
            black_box(waves.loads_at(black_box(t), 12.0, -3.0, 0.3, 2.0))
        })
    });
    waves.release_drift_coefficients();
    // The loads interpolated in time (`drift_coefficients = "interpolated_in_time"`): the
    // driver evaluates one node per node interval (the loads with their first and second time
    // derivatives, and at the end node the RMS difference frequency that spaces the next
    // step's nodes); the stages between read a polynomial.
    let node = |t_s: f64| weatherly::physics::waves::DriftNode {
        t_s,
        north_m: 12.0 + 2.0 * t_s,
        east_m: -3.0,
        heading_rad: 0.3,
        table_speed_mps: 2.0,
        north_rate_mps: 2.0,
        east_rate_mps: 0.0,
    };
    let timed = waves.clone().with_coefficient_update(
        weatherly::physics::waves::DriftCoefficientUpdate::InterpolatedInTime,
    );
    let mut start_s = 0.0;
    c.bench_function("drift_nodes_200_components_two_nodes", |b| {
        b.iter(|| {
            // A new start each time, so that both nodes are evaluated: the cost of two nodes.
            start_s += 10.0;
            timed.release_drift_coefficients();
            timed.hold_drift_nodes(&node(black_box(start_s)), &node(start_s + 0.05));
        })
    });
}

fn one_hour_run(c: &mut Criterion) {
    let ship = ship();
    let env =
        weatherly::envfile::load(&repo("studies/environments/imo-adverse-head.toml")).unwrap();
    let weather = env.weather_for(&ship, 0, 3600.0).unwrap();
    let speed = knots_to_mps(4.0);
    let spec = turning::TurningSpec {
        approach_speed_mps: speed,
        rudder_rad: 10f64.to_radians(),
        propeller_rate_rps: trim::self_propulsion_rate(&ship, speed).unwrap(),
        duration_s: 3600.0,
        integrator: IntegratorChoice::default(),
        max_steps: weatherly::maneuver::simulate::DEFAULT_MAX_STEPS,
    };
    let steps = turning::run_in(&ship, &weather, &spec).samples.len() - 1;
    eprintln!("one-hour run: {steps} adaptive steps");
    let mut group = c.benchmark_group("storm");
    group.sample_size(20);
    group.bench_function("one_hour_low_speed_run", |b| {
        b.iter(|| turning::run_in(black_box(&ship), black_box(&weather), black_box(&spec)))
    });
    // The same sea without the wind, rudder amidships: waves only.
    let waves_only = weatherly::physics::weather::Weather {
        waves: weather.waves.clone(),
        wind: None,
    };
    let straight = turning::TurningSpec {
        rudder_rad: 0.0,
        ..spec
    };
    let steps = turning::run_in(&ship, &waves_only, &straight).samples.len() - 1;
    eprintln!("waves-only one-hour run: {steps} adaptive steps");
    group.bench_function("one_hour_low_speed_run_waves_only", |b| {
        b.iter(|| {
            turning::run_in(
                black_box(&ship),
                black_box(&waves_only),
                black_box(&straight),
            )
        })
    });
    // The same waves-only run at rtol 1e-5: 2× faster, but after one hour 26 m and 3.4° from
    // the converged solution (1.7 m and 0.12° at the default 1e-6).
    let loose = turning::TurningSpec {
        integrator: IntegratorChoice::Adaptive {
            rtol: 1e-5,
            max_step_s: weatherly::maneuver::simulate::DEFAULT_MAX_STEP_S,
        },
        ..straight
    };
    let steps = turning::run_in(&ship, &waves_only, &loose).samples.len() - 1;
    eprintln!("waves-only one-hour run at rtol 1e-5: {steps} adaptive steps");
    group.bench_function("one_hour_low_speed_run_waves_only_rtol_1e-5", |b| {
        b.iter(|| turning::run_in(black_box(&ship), black_box(&waves_only), black_box(&loose)))
    });
    group.finish();
}

criterion_group!(benches, drift_synthesis, one_hour_run);
criterion_main!(benches);
