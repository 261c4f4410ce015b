//! Accuracy of the default integration of the storm escape that `benches/escape.rs`
//! (`escape_one_hour_full`) times: KVLCC2 from 5 kn with the beam storm of
//! `studies/environments/beam-sea-storm.toml` (Hs 6 m, 200 components, Newman drift, NPD gusts
//! and 40 kn wind), engine, governor and shaft simulated, autopilot turning to head seas, one
//! hour. The default settings (Dormand–Prince 5(4) at rtol 1e-6, the Newman drift
//! coefficients held once per step) must reproduce the same run integrated at rtol 1e-9 with
//! Dormand–Prince 5(4) and the coefficients formed at every evaluation after the hour:
//! position within 0.1 % of the distance run, heading within 0.5°, speed made good within
//! 0.01 kn.

mod common;

use weatherly::maneuver::simulate::{
    AdaptiveMethod, DEFAULT_MAX_STEP_S, IntegratorChoice, Trajectory,
};
use weatherly::physics::state::{IX_EAST, IX_HEADING, IX_NORTH};
use weatherly::scenario::{self, Scenario, ScenarioRun};
use weatherly::units::knots_to_mps;

/// The escape with the default settings, or with `integrator` and the drift coefficients
/// formed at every evaluation (the exact reference).
fn escape(integrator: Option<IntegratorChoice>) -> ScenarioRun {
    let ship = common::ship("kvlcc2.toml");
    let path = common::repo_path("studies/environments/beam-sea-storm.toml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    if integrator.is_some() {
        assert!(
            text.contains("drift = \"newman\""),
            "the storm uses Newman's drift"
        );
        text = text.replace(
            "drift = \"newman\"",
            "drift = \"newman\"\ndrift_coefficients = \"per_evaluation\"",
        );
    }
    let env = weatherly::envfile::parse(&text, &path).unwrap();
    let weather = env.weather_for(&ship, 0, 3600.0).unwrap();
    let mut sc = Scenario::escape(&ship, 90f64.to_radians(), 0.0);
    if let Some(i) = integrator {
        sc.integrator = i;
    }
    let full_ahead = sc.commanded_rate_rps(&ship).unwrap();
    scenario::run(&ship, &weather, env.weather_from_rad(), &sc, full_ahead)
}

/// Length of the track over the recorded steps [m] (chords: a lower bound of the arc).
fn distance_run(t: &Trajectory) -> f64 {
    t.samples
        .windows(2)
        .map(|w| (w[1].y[IX_NORTH] - w[0].y[IX_NORTH]).hypot(w[1].y[IX_EAST] - w[0].y[IX_EAST]))
        .sum()
}

#[test]
fn the_default_escape_integration_matches_a_tight_reference_after_an_hour() {
    let fast = escape(None);
    let reference = escape(Some(IntegratorChoice::adaptive(
        AdaptiveMethod::DormandPrince,
        1e-9,
        DEFAULT_MAX_STEP_S,
    )));
    for r in [&fast, &reference] {
        assert!(r.trajectory.status.completed(), "{:?}", r.trajectory.status);
        assert_eq!(r.trajectory.end_time(), 3600.0);
    }
    let (a, b) = (
        fast.trajectory.samples.last().unwrap().y,
        reference.trajectory.samples.last().unwrap().y,
    );
    let run_m = distance_run(&reference.trajectory);
    // The acceptance tolerances: 0.1 % of the distance run for the position, 0.5° for
    // the heading, 0.01 kn for the speed made good over the criteria window.
    let position_m = (a[IX_NORTH] - b[IX_NORTH]).hypot(a[IX_EAST] - b[IX_EAST]);
    let heading_deg = (a[IX_HEADING] - b[IX_HEADING]).to_degrees().abs();
    let smg_kn = (fast.outcome.speed_made_good_mps - reference.outcome.speed_made_good_mps).abs()
        / knots_to_mps(1.0);
    let cost = |r: &ScenarioRun| {
        let t = &r.trajectory;
        format!(
            "{} steps, {} rejected, {} evaluations",
            t.samples.len() - 1,
            t.cost.rejected_steps,
            t.cost.rhs_evaluations
        )
    };
    let report = format!(
        "position {position_m:.3} m of {run_m:.0} m run, heading {heading_deg:.4} deg, \
         speed made good {smg_kn:.5} kn; default: {}; reference: {}",
        cost(&fast),
        cost(&reference)
    );
    assert!(run_m > 1000.0, "{report}");
    assert!(position_m <= 1e-3 * run_m, "{report}");
    assert!(heading_deg <= 0.5, "{report}");
    assert!(smg_kn <= 0.01, "{report}");
    eprintln!("{report}");
}
