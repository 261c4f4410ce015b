//! Adverse-weather scenarios: advance into the weather, escape (turn into the weather from low
//! speed and make headway), and course keeping, each with its criteria and per-run margins.
//!
//! Directions are given relative to the weather: the *weather-on-bow angle* μ is the direction
//! the waves (or, without waves, the wind) come from, measured from the bow, clockwise:
//! 0 head seas, π/2 beam seas from starboard, π following seas. A ship with weather-on-bow μ
//! in weather from the true direction θ_from heads ψ = θ_from − μ.
//!
//! The engine is commanded to a propeller rate (by default the MCR speed: "full ahead"), and
//! its governor works towards it within the torque envelope; the heading autopilot
//! ([`crate::maneuver::autopilot`]) steers to the target heading with the rudder's angle and
//! rate limits.

pub(crate) mod criteria;

use serde::{Deserialize, Serialize};

use crate::maneuver::autopilot::{AutopilotGains, DEFAULT_SAMPLE_S, HeadingAutopilot};
use crate::maneuver::simulate::{
    AdaptiveMethod, DEFAULT_MAX_STEPS, IntegratorChoice, Trajectory, simulate,
};
use crate::maneuver::trim::self_propulsion_rate;
use crate::physics::ship::ShipModel;
use crate::physics::state::MotionState;
use crate::physics::weather::Weather;
use crate::units::knots_to_mps;
pub use criteria::Outcome;
use criteria::{Criteria, SpeedMeasure};

/// Relative tolerance of a scenario's adaptive integrator [-]: 1e-5, looser than the 1e-6 of
/// the calm-water manoeuvres ([`crate::maneuver::simulate::DEFAULT_RTOL`]), because a
/// scenario's steps are at most [`SCENARIO_MAX_STEP_S`] long, and at 1-s steps
/// Dormand–Prince 5(4) errs far less than the drift hold does. Measured on the 1-h KVLCC2
/// storm escapes against per-evaluation drift at rtol 1e-9 (`tests/drift_coefficient_hold.rs`):
/// the end position within 0.024 % (beam storm), 0.034 % (beam storm with T_p 7 s) and
/// 0.004 % (head seas) of the distance run, headings within 0.02°, against 0.024 %,
/// 0.033 % and 0.008 % at rtol 1e-6; the runs take 3601–3605 steps instead of 4127–6054 and
/// 14–48 % fewer evaluations of the loads. A study or `scenario --rtol` sets another value.
pub const SCENARIO_RTOL: f64 = 1e-5;

/// Largest adaptive step of a scenario [s]: 1 s, the autopilot's default sample interval,
/// whose samples end the steps anyway. It also bounds the steps when the autopilot samples
/// more slowly: there, without it, rtol 1e-5 took steps of up to the sample interval and ended
/// the escape in the beam storm with T_p 7 s and 3-s samples 0.21 % (per-step drift) and
/// 0.73 % (per-evaluation drift) of the distance run off, beyond the 0.1 % budget; with it
/// 0.077 % (per-step). (The per-step drift hold is less accurate under a slow autopilot
/// whatever the step: 0.5 % at 10-s samples.)
pub const SCENARIO_MAX_STEP_S: f64 = 1.0;

/// The integrator a scenario runs with unless told otherwise: Dormand–Prince 5(4) at
/// [`SCENARIO_RTOL`] and steps of at most [`SCENARIO_MAX_STEP_S`].
pub fn default_integrator() -> IntegratorChoice {
    IntegratorChoice::adaptive(
        AdaptiveMethod::DormandPrince,
        SCENARIO_RTOL,
        SCENARIO_MAX_STEP_S,
    )
}

/// The three scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScenarioKind {
    /// Keep a heading into the weather (head to 30° off the bow) and make headway
    /// (MEPC.1/Circ.850/Rev.3: 2.0 kn through the water).
    AdvanceIntoWeather,
    /// From low speed in beam or quartering weather, turn to head-to-bow weather and make
    /// headway away from the coast (the seed paper's storm escape at 4–6 kn).
    Escape,
    /// Hold a heading in weather from any direction.
    CourseKeeping,
}

/// How the propeller is commanded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Propulsion {
    /// The governor's set point is the engine's MCR speed (needs simulated machinery).
    FullAhead,
    /// A fixed commanded rate [rev/s].
    Rate(f64),
}

/// One scenario, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Which scenario.
    pub kind: ScenarioKind,
    /// Weather-on-bow angle at the start [rad].
    pub initial_weather_on_bow_rad: f64,
    /// Weather-on-bow angle of the heading to hold or turn to [rad].
    pub(crate) target_weather_on_bow_rad: f64,
    /// Initial speed, straight ahead, with the propeller at its calm-water self-propulsion
    /// rate for that speed [m/s].
    pub initial_speed_mps: f64,
    /// Propeller command.
    pub propulsion: Propulsion,
    /// Autopilot gains.
    pub autopilot: AutopilotGains,
    /// Simulated time [s].
    pub duration_s: f64,
    /// Acceptance standards.
    pub criteria: Criteria,
    /// Integrator.
    pub integrator: IntegratorChoice,
    /// Step budget: accepted plus rejected integrator steps; a run that needs more ends as
    /// `failed` ([`DEFAULT_MAX_STEPS`] unless given).
    pub max_steps: u64,
}

/// Autopilot gains tuned for KVLCC2 at full scale: a PD with a slow integral, well damped for
/// a 30° course change at 15.5 kn (tests/autopilot.rs; no published benchmark gains, e.g. of the
/// SHOPERA benchmark, were found). Other ships should give their own. `max_rudder_rad` is the
/// ship's steering limit, which the rudder command is clamped to.
pub fn default_autopilot(max_rudder_rad: f64) -> AutopilotGains {
    AutopilotGains {
        proportional: 3.0,
        integral: 0.006,
        derivative: 150.0,
        sample_s: DEFAULT_SAMPLE_S,
        max_rudder_rad,
    }
}

impl Scenario {
    /// Defaults shared by the three scenarios: one hour, full ahead, mean rudder ≤ 25° (a
    /// reserve below the 35° maximum, as recalled for the SHOPERA/Shigunov weather-vaning
    /// criterion [M]), heading error ≤ 15°
    /// (project choice [R]), evaluated over the last 30 minutes.
    fn base(kind: ScenarioKind, ship: &ShipModel) -> Scenario {
        let max_rudder = ship.steering.max_angle_rad;
        Scenario {
            kind,
            initial_weather_on_bow_rad: 0.0,
            target_weather_on_bow_rad: 0.0,
            initial_speed_mps: knots_to_mps(5.0),
            propulsion: Propulsion::FullAhead,
            autopilot: default_autopilot(max_rudder),
            duration_s: 3600.0,
            criteria: Criteria {
                min_speed_mps: knots_to_mps(2.0),
                speed_measure: SpeedMeasure::Headway,
                window_s: 1800.0,
                max_heading_error_rad: 15f64.to_radians(),
                max_mean_rudder_rad: 25f64.to_radians(),
                max_peak_rudder_rad: max_rudder,
                max_turn_time_s: None,
                turn_tolerance_rad: 10f64.to_radians(),
            },
            integrator: default_integrator(),
            max_steps: DEFAULT_MAX_STEPS,
        }
    }

    /// Advance into the weather with it `off_bow_rad` off the bow: 2.0 kn headway through the
    /// water (Rev.3), starting at 5 kn.
    pub fn advance_into_weather(ship: &ShipModel, off_bow_rad: f64) -> Scenario {
        Scenario {
            initial_weather_on_bow_rad: off_bow_rad,
            target_weather_on_bow_rad: off_bow_rad,
            ..Scenario::base(ScenarioKind::AdvanceIntoWeather, ship)
        }
    }

    /// Escape: start at 5 kn (the seed's 4–6 kn) with the weather `initial_rad` on the bow,
    /// turn to `target_rad` within 15 minutes (to 10°), then make 2.0 kn good along the
    /// target heading over the last 30 minutes. The turn-time limit is a project choice [R].
    pub fn escape(ship: &ShipModel, initial_rad: f64, target_rad: f64) -> Scenario {
        let mut s = Scenario::base(ScenarioKind::Escape, ship);
        s.initial_weather_on_bow_rad = initial_rad;
        s.target_weather_on_bow_rad = target_rad;
        s.criteria.speed_measure = SpeedMeasure::MadeGood;
        s.criteria.max_turn_time_s = Some(900.0);
        s
    }

    /// Course keeping with the weather `on_bow_rad` on the bow, from 5 kn: heading error and
    /// rudder limits, and positive headway.
    pub fn course_keeping(ship: &ShipModel, on_bow_rad: f64) -> Scenario {
        let mut s = Scenario::base(ScenarioKind::CourseKeeping, ship);
        s.initial_weather_on_bow_rad = on_bow_rad;
        s.target_weather_on_bow_rad = on_bow_rad;
        s.criteria.min_speed_mps = 0.0;
        s
    }

    /// The commanded propeller rate [rev/s], or why there is none.
    pub fn commanded_rate_rps(&self, ship: &ShipModel) -> Result<f64, PropulsionError> {
        match self.propulsion {
            Propulsion::Rate(n) => Ok(n),
            Propulsion::FullAhead => {
                ship.simulated_engine().map(|e| e.rated_rps).ok_or_else(|| {
                    PropulsionError::NoSimulatedEngine {
                        ship: ship.name.clone(),
                    }
                })
            }
        }
    }
}

/// Why a scenario's propeller cannot be commanded ([`Scenario::commanded_rate_rps`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PropulsionError {
    /// Full ahead was asked of a ship whose engine is not simulated.
    #[error(
        "ship `{ship}` has no simulated engine ([engine] shaft_inertia_kg_m2): give a propeller rate"
    )]
    NoSimulatedEngine {
        /// The ship's name.
        ship: String,
    },
}

/// A scenario run: what was simulated and how it went. Headings are in [0, 2π).
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioRun {
    /// The trajectory.
    pub trajectory: Trajectory,
    /// Initial heading [rad].
    pub initial_heading_rad: f64,
    /// Target heading [rad].
    pub target_heading_rad: f64,
    /// Governor set point [rev/s].
    pub(crate) commanded_rate_rps: f64,
    /// Initial propeller rate [rev/s].
    pub initial_rate_rps: f64,
    /// Criteria and margins.
    pub outcome: Outcome,
}

/// Runs `scenario` on `ship` in `weather` coming from the true direction `weather_from_rad`,
/// with the propeller commanded to `commanded_rate_rps`. Never fails: a run that blows up is
/// reported with status `diverged`, one that exhausts its step budget with `failed`; both
/// fail and report no measures.
pub fn run(
    ship: &ShipModel,
    weather: &Weather,
    weather_from_rad: f64,
    scenario: &Scenario,
    commanded_rate_rps: f64,
) -> ScenarioRun {
    let tau = std::f64::consts::TAU;
    let initial_heading = (weather_from_rad - scenario.initial_weather_on_bow_rad).rem_euclid(tau);
    let target_heading = (weather_from_rad - scenario.target_weather_on_bow_rad).rem_euclid(tau);
    // Calm-water self-propulsion at the initial speed (a ship that cannot reach that speed
    // at all starts at the commanded rate); without an engine model the rate is the command.
    let initial_rate = match ship.machinery {
        Some(_) => {
            self_propulsion_rate(ship, scenario.initial_speed_mps).unwrap_or(commanded_rate_rps)
        }
        None => commanded_rate_rps,
    };
    let initial = MotionState::straight_ahead(scenario.initial_speed_mps, initial_heading)
        .with_propeller_rate(initial_rate)
        .to_vector();
    let mut pilot = HeadingAutopilot::new(scenario.autopilot, target_heading, &initial);
    let trajectory = simulate(
        ship,
        weather,
        initial,
        commanded_rate_rps,
        &mut pilot,
        scenario.integrator,
        scenario.duration_s,
        scenario.max_steps,
    );
    let outcome = criteria::evaluate(
        ship,
        &trajectory,
        target_heading,
        &scenario.criteria,
        scenario.duration_s,
    );
    ScenarioRun {
        trajectory,
        initial_heading_rad: initial_heading,
        target_heading_rad: target_heading,
        commanded_rate_rps,
        initial_rate_rps: initial_rate,
        outcome,
    }
}
