//! One-hour storm escape with engine, governor, shaft, autopilot and wave drift, against the
//! same run without the engine model and without the autopilot (issue 4's ratio goal: ≤ 1.5×).
//!
//! - `escape_one_hour_full`: KVLCC2 from 5 kn with the beam storm of
//!   `studies/environments/beam-sea-storm.toml` (Hs 6 m, 200 components, Newman drift, 40 kn
//!   NPD wind) on the starboard beam, full ahead commanded, autopilot turning to head seas.
//! - `escape_one_hour_bare`: the same ship, sea and start without machinery (propeller held at
//!   the MCR speed) and with the rudder held amidships.
//! - `escape_one_hour_no_engine`, `escape_one_hour_no_autopilot`: one of the two removed, to
//!   show which costs what.
//! - `escape_one_hour_full_interpolated_drift`: the full run with the Newman loads interpolated
//!   in time between step nodes (`drift_coefficients = "interpolated_in_time"`).

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use weatherly::maneuver::simulate::{
    AdaptiveMethod, DEFAULT_MAX_STEP_S, DEFAULT_RTOL, IntegratorChoice, Pilot, Sample, simulate,
};
use weatherly::physics::ship::ShipModel;
use weatherly::physics::state::{MotionState, StateVector};
use weatherly::physics::waves::DriftCoefficientUpdate;
use weatherly::physics::weather::Weather;
use weatherly::scenario::{self, Scenario};

fn repo(p: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// Rudder amidships throughout.
struct Fixed;

impl Pilot for Fixed {
    fn initial_command(&self) -> f64 {
        0.0
    }
    fn switch_time(&self, _: &Sample, _: &Sample) -> Option<f64> {
        None
    }
    fn switch(&mut self, _: f64, _: &StateVector) -> f64 {
        0.0
    }
    fn finished(&self) -> bool {
        false
    }
}

fn escape(c: &mut Criterion) {
    let ship = weatherly::shipfile::load(&repo("studies/ships/kvlcc2.toml")).unwrap();
    let env = weatherly::envfile::load(&repo("studies/environments/beam-sea-storm.toml")).unwrap();
    let weather: Weather = env.weather_for(&ship, 0, 3600.0).unwrap();
    let from = env.weather_from_rad();
    let sc = Scenario::escape(&ship, 90f64.to_radians(), 0.0);
    let full_ahead = sc.commanded_rate_rps(&ship).unwrap();
    let bare_ship = ShipModel {
        machinery: None,
        ..ship.clone()
    };
    let start =
        MotionState::straight_ahead(sc.initial_speed_mps, from - sc.initial_weather_on_bow_rad)
            .to_vector();
    let bare = |s: &ShipModel| {
        simulate(
            s,
            &weather,
            start,
            full_ahead,
            &mut Fixed,
            IntegratorChoice::default(),
            3600.0,
            weatherly::maneuver::simulate::DEFAULT_MAX_STEPS,
        )
    };
    let full = scenario::run(&ship, &weather, from, &sc, full_ahead);
    let mut bs = sc.clone();
    bs.integrator = IntegratorChoice::adaptive(
        AdaptiveMethod::BogackiShampine,
        DEFAULT_RTOL,
        DEFAULT_MAX_STEP_S,
    );
    for (name, run) in [
        ("full (default: dormand_prince)", &full),
        (
            "full, bogacki_shampine",
            &scenario::run(&ship, &weather, from, &bs, full_ahead),
        ),
    ] {
        let t = &run.trajectory;
        eprintln!(
            "{name}: {} steps, {} rejected, {} right-hand-side evaluations",
            t.samples.len() - 1,
            t.cost.rejected_steps,
            t.cost.rhs_evaluations
        );
    }
    eprintln!(
        "steps: full {}, no engine {}, no autopilot {}, bare {}",
        full.trajectory.samples.len() - 1,
        scenario::run(&bare_ship, &weather, from, &sc, full_ahead)
            .trajectory
            .samples
            .len()
            - 1,
        bare(&ship).samples.len() - 1,
        bare(&bare_ship).samples.len() - 1
    );
    // The same run with the drift loads interpolated in time between step nodes
    // (`drift_coefficients = "interpolated_in_time"`, not the default).
    let mut interpolated = weather.clone();
    interpolated.waves = interpolated
        .waves
        .map(|w| w.with_coefficient_update(DriftCoefficientUpdate::InterpolatedInTime));
    let t = scenario::run(&ship, &interpolated, from, &sc, full_ahead).trajectory;
    eprintln!(
        "full, interpolated_in_time drift: {} steps, {} rejected, {} right-hand-side evaluations",
        t.samples.len() - 1,
        t.cost.rejected_steps,
        t.cost.rhs_evaluations
    );
    let mut group = c.benchmark_group("escape");
    group.sample_size(20);
    group.bench_function("escape_one_hour_full", |b| {
        b.iter(|| scenario::run(black_box(&ship), &weather, from, &sc, full_ahead))
    });
    group.bench_function("escape_one_hour_full_interpolated_drift", |b| {
        b.iter(|| scenario::run(black_box(&ship), &interpolated, from, &sc, full_ahead))
    });
    group.bench_function("escape_one_hour_no_engine", |b| {
        b.iter(|| scenario::run(black_box(&bare_ship), &weather, from, &sc, full_ahead))
    });
    group.bench_function("escape_one_hour_no_autopilot", |b| {
        b.iter(|| bare(black_box(&ship)))
    });
    group.bench_function("escape_one_hour_bare", |b| {
        b.iter(|| bare(black_box(&bare_ship)))
    });
    group.finish();
}

criterion_group!(benches, escape);
criterion_main!(benches);
