//! The Newman drift coefficients held once per integrator step (`drift_coefficients =
//! "per_step"`, the default) against forming them at every evaluation (`"per_evaluation"`):
//! the one-hour storm escape of `benches/escape.rs` (KVLCC2, the beam storm of
//! `studies/environments/beam-sea-storm.toml`, 200 components, engine and governor, autopilot
//! turning to head seas) must end at the same place and heading.

use std::path::Path;

use weatherly::maneuver::simulate::{IntegratorChoice, Trajectory};
use weatherly::physics::state::{IX_EAST, IX_HEADING, IX_NORTH};
use weatherly::physics::waves::DriftCoefficientUpdate;
use weatherly::scenario::{self, Scenario};

fn repo(p: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// The escape of `benches/escape.rs` with the coefficients formed `update`, at relative
/// tolerance `rtol`, for `duration_s`.
fn escape(update: &str, rtol: f64, duration_s: f64) -> (Trajectory, DriftCoefficientUpdate) {
    let ship = weatherly::shipfile::load(&repo("studies/ships/kvlcc2.toml")).unwrap();
    let path = repo("studies/environments/beam-sea-storm.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("drift = \"newman\""),
        "the storm uses Newman's drift"
    );
    let text = text.replace(
        "drift = \"newman\"",
        &format!("drift = \"newman\"\ndrift_coefficients = \"{update}\""),
    );
    let env = weatherly::envfile::parse(&text, &path).unwrap();
    let weather = env.weather_for(&ship, 0, duration_s).unwrap();
    let held = weather.waves.as_ref().unwrap().coefficient_update();
    let from = env.weather_from_rad();
    let mut sc = Scenario::escape(&ship, 90f64.to_radians(), 0.0);
    sc.duration_s = duration_s;
    sc.integrator = IntegratorChoice::Adaptive {
        rtol,
        max_step_s: weatherly::maneuver::simulate::DEFAULT_MAX_STEP_S,
    };
    let full_ahead = sc.commanded_rate_rps(&ship).unwrap();
    (
        scenario::run(&ship, &weather, from, &sc, full_ahead).trajectory,
        held,
    )
}

#[test]
fn holding_the_drift_coefficients_per_step_keeps_the_escape_within_its_tolerance() {
    // Both at the default integrator tolerance, which the studies run: its own integration
    // error here is 0.1 m, a twentieth of the held coefficients' effect, so the difference
    // is the caching's. Debug builds take about 15 s for the pair of one-hour runs.
    let rtol = weatherly::maneuver::simulate::DEFAULT_RTOL;
    let duration_s = 3600.0;
    let (held, held_update) = escape("per_step", rtol, duration_s);
    let (exact, exact_update) = escape("per_evaluation", rtol, duration_s);
    assert_eq!(held_update, DriftCoefficientUpdate::PerStep);
    assert_eq!(exact_update, DriftCoefficientUpdate::PerEvaluation);
    for t in [&held, &exact] {
        assert!(t.status.completed(), "{:?}", t.status);
        assert_eq!(t.end_time(), duration_s);
    }
    // Not the same run: the held coefficients change the loads at every stage but the first.
    assert_ne!(held.samples.last(), exact.samples.last());
    let (a, b) = (held.state_at(duration_s), exact.state_at(duration_s));
    let start = exact.samples[0].y;
    let run_m = (b[IX_NORTH] - start[IX_NORTH]).hypot(b[IX_EAST] - start[IX_EAST]);
    let apart_m = (a[IX_NORTH] - b[IX_NORTH]).hypot(a[IX_EAST] - b[IX_EAST]);
    let heading_deg = (a[IX_HEADING] - b[IX_HEADING]).to_degrees().abs();
    eprintln!(
        "after {duration_s} s: {apart_m:.3} m apart of {run_m:.0} m run ({:.2e}), heading \
         {heading_deg:.4} deg; steps {} held, {} per evaluation",
        apart_m / run_m,
        held.samples.len() - 1,
        exact.samples.len() - 1
    );
    // The accuracy budget of the escape is 0.1 % of the distance run and 0.5 deg of heading
    // against an rtol 1e-9 reference, shared with the integrator's own error. Measured on
    // this run: the held coefficients move the end by 2.7 m of 10975 m (2.4e-4) and the
    // heading by 0.004 deg, while the integration error of the default rtol 1e-6 is 0.1 m
    // and 0.0002 deg (against rtol 1e-8). The held coefficients may spend 40 % of the
    // position budget and 10 % of the heading budget, which leaves the integrator 60 % and
    // 90 % (it uses about 1 % at the default tolerance).
    assert!(run_m > 1000.0, "the ship made way: {run_m} m");
    assert!(
        apart_m <= 4e-4 * run_m,
        "{apart_m} m apart after {run_m} m run"
    );
    assert!(heading_deg <= 0.05, "{heading_deg} deg apart");
}
