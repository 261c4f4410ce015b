//! One KVLCC2 35° turning circle of 3000 s simulated (full scale, self-propulsion point),
//! with the adaptive Dormand–Prince 5(4) integrator at its default tolerance (the shaft taken
//! as settled, as the manoeuvre runs by default; and with the dynamic shaft forced) and with
//! fixed-step RK4 at 0.5 s. Also one derivative evaluation (all force models plus the 4×4
//! solve), for the 4-DOF S175 as well, and one KVLCC2 evaluation in the wind and gusts of the
//! escape study's beam storm with its waves removed (`derivative_kvlcc2_in_wind`), so that the
//! wind path (NPD gust sum, wind-load coefficients) is measured apart from the wave drift.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use weatherly::maneuver::simulate::IntegratorChoice;
use weatherly::maneuver::{trim, turning};
use weatherly::physics::ship::{Controls, ShipModel};
use weatherly::physics::state::{IX_SHAFT_RATE, MotionState};
use weatherly::units::knots_to_mps;

fn ship(file: &str) -> ShipModel {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies/ships")
        .join(file);
    weatherly::shipfile::load(&path).expect("ship file")
}

fn turning_circle(c: &mut Criterion) {
    let ship = ship("kvlcc2.toml");
    let speed = knots_to_mps(15.5);
    let rate = trim::self_propulsion_rate(&ship, speed).unwrap();
    let spec = |integrator| turning::TurningSpec {
        approach_speed_mps: speed,
        rudder_rad: 35f64.to_radians(),
        propeller_rate_rps: rate,
        duration_s: 3000.0,
        integrator,
        max_steps: weatherly::maneuver::simulate::DEFAULT_MAX_STEPS,
    };
    let adaptive = spec(IntegratorChoice::default());
    let rk4 = spec(IntegratorChoice::Rk4 { step_s: 0.5 });
    let mut group = c.benchmark_group("kvlcc2_turning_35deg_3000s");
    group.bench_function("adaptive_dp54", |b| {
        b.iter(|| turning::indices(&turning::run(black_box(&ship), black_box(&adaptive))))
    });
    // The same turn with the shaft rate kept a state (`--dynamic-shaft`): the run that the
    // settled shaft mode limits to about 588 steps.
    let mut dynamic_ship = ship.clone();
    dynamic_ship.force_dynamic_shaft();
    group.bench_function("adaptive_dp54_dynamic_shaft", |b| {
        b.iter(|| {
            turning::indices(&turning::run(
                black_box(&dynamic_ship),
                black_box(&adaptive),
            ))
        })
    });
    group.bench_function("rk4_0.5s", |b| {
        b.iter(|| turning::indices(&turning::run(black_box(&ship), black_box(&rk4))))
    });
    group.finish();
}

fn derivative(c: &mut Criterion) {
    for file in ["kvlcc2.toml", "s175.toml"] {
        let ship = ship(file);
        let mut y = MotionState::straight_ahead(6.0, 0.0).to_vector();
        y[4] = -0.8;
        y[5] = 0.004;
        y[6] = 0.05;
        y[IX_SHAFT_RATE] = 1.2;
        let controls = Controls {
            rudder_angle_rad: 0.3,
            commanded_rate_rps: 1.2,
        };
        c.bench_function(&format!("derivative_{file}"), |b| {
            b.iter(|| black_box(&ship).derivative(black_box(&y), black_box(&controls)))
        });
    }
}

fn derivative_in_wind(c: &mut Criterion) {
    let ship = ship("kvlcc2.toml");
    let env_path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies/environments/beam-sea-storm.toml");
    let env = weatherly::envfile::load(&env_path).expect("environment file");
    let storm = env.weather_for(&ship, 0, 3600.0).expect("weather");
    let wind_only = weatherly::physics::weather::Weather {
        waves: None,
        ..storm
    };
    let mut y = MotionState::straight_ahead(6.0, 0.4).to_vector();
    y[4] = -0.8;
    y[5] = 0.004;
    y[IX_SHAFT_RATE] = 1.2;
    let controls = Controls {
        rudder_angle_rad: 0.3,
        commanded_rate_rps: 1.2,
    };
    // A time inside the hour, so the gust sum is evaluated as the escape run evaluates it.
    let t_s = 1234.5;
    c.bench_function("derivative_kvlcc2_in_wind", |b| {
        b.iter(|| {
            black_box(&ship)
                .evaluate_in(
                    black_box(&wind_only),
                    black_box(t_s),
                    black_box(&y),
                    &controls,
                )
                .derivative
        })
    });
}

criterion_group!(benches, turning_circle, derivative, derivative_in_wind);
criterion_main!(benches);
