//! How the Newman drift is updated within an integrator step (`drift_coefficients`): the
//! coefficients held once per step (`"per_step"`, the default) and the loads interpolated in
//! time between step nodes (`"interpolated_in_time"`), each against forming everything at every
//! evaluation (`"per_evaluation"`) with the integrator at rtol 1e-9. The runs are the one-hour
//! storm escape of `benches/escape.rs` (KVLCC2, 200 components, engine and governor, autopilot
//! turning to head seas) in the beam storm of `studies/environments/beam-sea-storm.toml`, the
//! same storm with a short peak period, and the head-sea escape of `imo-adverse-head.toml`
//! (keeping head seas): each must end at the same place and heading.
//!
//! The accuracy budget of the escape is 0.1 % of the distance run and 0.5° of heading against
//! the rtol 1e-9 reference, shared with the integrator's own error. The runs use the scenario's
//! integrator (`weatherly::scenario::default_integrator`: rtol 1e-5, steps of at most 1 s), as
//! a study does, except where a test says otherwise. The default drift update may spend 40 % of
//! the position budget and 10 % of the heading budget; the coarser `interpolated_in_time`
//! (at rtol 1e-6, which it needs) 70 % and 10 %.

use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex, OnceLock};

use weatherly::maneuver::simulate::{IntegratorChoice, Trajectory};
use weatherly::physics::state::{IX_EAST, IX_HEADING, IX_NORTH};
use weatherly::physics::waves::DriftCoefficientUpdate;
use weatherly::scenario::{self, Scenario};

fn repo(p: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// A sea for the escape: the environment file, a text substitution on it, and the initial
/// weather angle on the bow and the target [deg].
struct Sea {
    file: &'static str,
    replace: Option<(&'static str, &'static str)>,
    initial_on_bow_deg: f64,
}

const BEAM_STORM: Sea = Sea {
    file: "studies/environments/beam-sea-storm.toml",
    replace: None,
    initial_on_bow_deg: 90.0,
};

/// The beam storm with T_p 7 s instead of 11 s: shorter waves, larger wavenumbers and so
/// faster encounter-frequency differences for the same ship speed.
const SHORT_BEAM_STORM: Sea = Sea {
    file: "studies/environments/beam-sea-storm.toml",
    replace: Some(("tp_s = 11.0", "tp_s = 7.0")),
    initial_on_bow_deg: 90.0,
};

const HEAD_SEA: Sea = Sea {
    file: "studies/environments/imo-adverse-head.toml",
    replace: None,
    initial_on_bow_deg: 20.0,
};

/// How a run is integrated and steered: the integrator and the autopilot's sample interval [s].
#[derive(Clone, Copy)]
struct Run {
    integrator: IntegratorChoice,
    autopilot_sample_s: f64,
}

/// What a study runs: the scenario's integrator and the autopilot's default 1-s samples.
fn as_studied() -> Run {
    Run {
        integrator: scenario::default_integrator(),
        autopilot_sample_s: 1.0,
    }
}

/// The same run with the integrator at `rtol` and its largest step the manoeuvres' 60 s.
fn at_rtol(run: Run, rtol: f64) -> Run {
    Run {
        integrator: IntegratorChoice::Adaptive {
            rtol,
            max_step_s: weatherly::maneuver::simulate::DEFAULT_MAX_STEP_S,
        },
        ..run
    }
}

/// The escape in `sea` with the drift updated `update`, integrated and steered as `run` says.
fn escape(sea: &Sea, update: &str, run: Run) -> (Trajectory, DriftCoefficientUpdate) {
    let duration_s = 3600.0;
    let ship = weatherly::shipfile::load(&repo("studies/ships/kvlcc2.toml")).unwrap();
    let path = repo(sea.file);
    let mut text = std::fs::read_to_string(&path).unwrap();
    if let Some((from, to)) = sea.replace {
        assert!(text.contains(from), "{} has {from}", sea.file);
        text = text.replace(from, to);
    }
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
    let used = weather.waves.as_ref().unwrap().coefficient_update();
    let from = env.weather_from_rad();
    let mut sc = Scenario::escape(&ship, sea.initial_on_bow_deg.to_radians(), 0.0);
    sc.duration_s = duration_s;
    assert_eq!(sc.integrator, scenario::default_integrator());
    sc.integrator = run.integrator;
    sc.autopilot.sample_s = run.autopilot_sample_s;
    let full_ahead = sc.commanded_rate_rps(&ship).unwrap();
    let traj = scenario::run(&ship, &weather, from, &sc, full_ahead).trajectory;
    assert!(traj.status.completed(), "{:?}", traj.status);
    assert_eq!(traj.end_time(), duration_s);
    (traj, used)
}

/// The per-evaluation escape at rtol 1e-9 in `sea` with the autopilot of `run`, computed once
/// per test process (several tests compare against the same one).
fn reference(sea: &Sea, run: Run) -> Arc<Trajectory> {
    static DONE: OnceLock<Mutex<HashMap<String, Arc<Trajectory>>>> = OnceLock::new();
    let key = format!("{} {:?} {}", sea.file, sea.replace, run.autopilot_sample_s);
    // Held while computing, so that two tests wanting the same reference compute it once.
    let mut done = DONE.get_or_init(Default::default).lock().unwrap();
    done.entry(key)
        .or_insert_with(|| {
            let (reference, used) = escape(sea, "per_evaluation", at_rtol(run, 1e-9));
            assert_eq!(used, DriftCoefficientUpdate::PerEvaluation);
            Arc::new(reference)
        })
        .clone()
}

/// (distance apart at the end [m], distance run [m], heading apart [deg]) of `update`,
/// integrated as `run`, against the per-evaluation reference at rtol 1e-9.
fn against_reference(
    sea: &Sea,
    update: &str,
    expected: DriftCoefficientUpdate,
    run_as: Run,
) -> (f64, f64, f64) {
    let (run, used) = escape(sea, update, run_as);
    let reference = reference(sea, run_as);
    assert_eq!(used, expected);
    let (a, b) = (run.state_at(3600.0), reference.state_at(3600.0));
    let start = reference.samples[0].y;
    let run_m = (b[IX_NORTH] - start[IX_NORTH]).hypot(b[IX_EAST] - start[IX_EAST]);
    let apart_m = (a[IX_NORTH] - b[IX_NORTH]).hypot(a[IX_EAST] - b[IX_EAST]);
    let heading_deg = (a[IX_HEADING] - b[IX_HEADING]).to_degrees().abs();
    eprintln!(
        "{} {update}: {apart_m:.3} m apart of {run_m:.0} m run ({:.2e}), heading {heading_deg:.4} \
         deg; {} steps, {} evaluations (reference {} steps)",
        sea.file,
        apart_m / run_m,
        run.samples.len() - 1,
        run.cost.rhs_evaluations,
        reference.samples.len() - 1,
    );
    assert!(run_m > 1000.0, "the ship made way: {run_m} m");
    (apart_m, run_m, heading_deg)
}

fn within_budget((apart_m, run_m, heading_deg): (f64, f64, f64), position_share: f64) {
    assert!(
        apart_m <= position_share * 1e-3 * run_m,
        "{apart_m} m apart after {run_m} m run"
    );
    assert!(heading_deg <= 0.05, "{heading_deg} deg apart");
}

/// `interpolated_in_time` at rtol 1e-6: at the scenario's 1e-5 its nodes, one per 1-s step,
/// are too far apart in the short sea (0.21 % of the distance run off).
fn for_interpolation() -> Run {
    at_rtol(as_studied(), 1e-6)
}

#[test]
fn interpolating_the_drift_in_time_keeps_the_beam_storm_escape_within_its_tolerance() {
    // Measured: 1.0 m of 10975 m (9e-5), 0.008°; 3755 steps and 22603 evaluations against
    // per_step's 3601 and 21607 at the scenario's rtol.
    within_budget(
        against_reference(
            &BEAM_STORM,
            "interpolated_in_time",
            DriftCoefficientUpdate::InterpolatedInTime,
            for_interpolation(),
        ),
        0.7,
    );
}

#[test]
fn interpolating_the_drift_in_time_keeps_a_short_sea_escape_within_its_tolerance() {
    // Measured: 3.9 m of 10132 m (3.9e-4), 0.039°.
    within_budget(
        against_reference(
            &SHORT_BEAM_STORM,
            "interpolated_in_time",
            DriftCoefficientUpdate::InterpolatedInTime,
            for_interpolation(),
        ),
        0.7,
    );
}

#[test]
fn interpolating_the_drift_in_time_keeps_the_head_sea_escape_within_its_tolerance() {
    // Measured: 8.1 m of 15262 m (5.3e-4), 0.0014°; the rtol 1e-6 per-evaluation run alone
    // is 1.2 m off.
    within_budget(
        against_reference(
            &HEAD_SEA,
            "interpolated_in_time",
            DriftCoefficientUpdate::InterpolatedInTime,
            for_interpolation(),
        ),
        0.7,
    );
}

#[test]
fn holding_the_drift_coefficients_per_step_keeps_the_escape_within_its_tolerance() {
    // Measured: 2.7 m of 10975 m (2.4e-4), 0.004°; 3601 steps (4127 at rtol 1e-6, which ends
    // at the same 2.4e-4).
    within_budget(
        against_reference(
            &BEAM_STORM,
            "per_step",
            DriftCoefficientUpdate::PerStep,
            as_studied(),
        ),
        0.4,
    );
}

#[test]
fn holding_the_drift_coefficients_per_step_keeps_a_short_sea_escape_within_its_tolerance() {
    // Measured: 3.5 m of 10132 m (3.4e-4), 0.017°; 3605 steps (6054 at rtol 1e-6: 3.3e-4).
    within_budget(
        against_reference(
            &SHORT_BEAM_STORM,
            "per_step",
            DriftCoefficientUpdate::PerStep,
            as_studied(),
        ),
        0.4,
    );
}

#[test]
fn holding_the_drift_coefficients_per_step_keeps_the_head_sea_escape_within_its_tolerance() {
    // Measured: 0.5 m of 15262 m (3.5e-5), 0.0002°; 3601 steps (4826 at rtol 1e-6: 7.5e-5).
    within_budget(
        against_reference(
            &HEAD_SEA,
            "per_step",
            DriftCoefficientUpdate::PerStep,
            as_studied(),
        ),
        0.4,
    );
}

#[test]
fn with_slower_autopilot_samples_the_one_second_step_bound_keeps_the_escape_within_its_tolerance() {
    // With 3-s samples the steps could be 3 s long. Measured at the scenario's integrator
    // (rtol 1e-5, steps ≤ 1 s): 7.8 m of 10153 m (7.7e-4), 0.013°; without the 1-s bound
    // 2.1e-3 (and at rtol 1e-6 without it, 9.8e-4). The whole budget, not a share: the 3-s
    // autopilot makes the run more sensitive (the per-evaluation run at rtol 1e-6 is 1.8e-5
    // off, the per-step one at 1-s steps 1.3e-4).
    let run = Run {
        autopilot_sample_s: 3.0,
        ..as_studied()
    };
    within_budget(
        against_reference(
            &SHORT_BEAM_STORM,
            "per_step",
            DriftCoefficientUpdate::PerStep,
            run,
        ),
        1.0,
    );
}
