//! One run of a study: every variant and scenario in the run's sea state, at the variant's own
//! MCR and, with a power search, at the MCR levels its bisection visits. Pure and infallible:
//! a run that cannot be set up is a row with status `failed` and its reason; one that blows
//! up is `diverged`; both fail their criteria.

use crate::config::FileError;
use crate::physics::ship::ShipModel;
use crate::physics::weather::Weather;
use crate::scenario::criteria::Outcome;
use crate::scenario::{self, PropulsionError, Scenario, ScenarioRun};

use super::draw::{ScenarioDraw, SeaDraw};
use super::resolve::{Study, Variant};

/// Why a row was simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Evaluation {
    /// At the variant's own MCR.
    Nominal,
    /// At a power level visited by the minimum-power bisection.
    Search,
}

impl Evaluation {
    /// The name in the `evaluation` column.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Evaluation::Nominal => "nominal",
            Evaluation::Search => "search",
        }
    }
}

/// Run status.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RowStatus {
    /// Simulated to the end.
    Ok,
    /// The state blew up or the integrator gave up.
    Diverged,
    /// Could not be simulated; the reason.
    Failed(String),
}

impl RowStatus {
    /// The name in the `status` column.
    pub(crate) fn name(&self) -> &'static str {
        match self {
            RowStatus::Ok => "ok",
            RowStatus::Diverged => "diverged",
            RowStatus::Failed(_) => "failed",
        }
    }
}

/// The minimum-power bisection of one (run, variant, scenario).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SearchResult {
    /// No power search in this study.
    NotSearched,
    /// The lowest passing grid level [W] (the lower end of the range when it passes there).
    Found(f64),
    /// Fails even at the upper end of the range.
    AboveRange,
}

/// One simulated row.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// Global run index.
    pub(crate) run_index: u64,
    /// Variant index.
    pub(crate) variant: usize,
    /// Scenario index.
    pub(crate) scenario: usize,
    /// Why it was simulated.
    pub(crate) evaluation: Evaluation,
    /// MCR of this row [W].
    pub(crate) mcr_w: f64,
    /// The environment.
    pub(crate) sea: SeaDraw,
    /// Initial conditions.
    pub(crate) start: ScenarioDraw,
    /// Status.
    pub(crate) status: RowStatus,
    /// Whether every criterion was met.
    pub(crate) pass: bool,
    /// Criteria and margins (None when the run could not be simulated).
    pub(crate) outcome: Option<Outcome>,
    /// Integrator steps.
    pub(crate) steps: u64,
    /// The bisection result (on nominal rows; `NotSearched` on search rows).
    pub(crate) search: SearchResult,
}

/// The ship of `variant` with its MCR set to `mcr_w`; the rated speed, the envelope shape and
/// any power limitation as a fraction of MCR are kept, so the whole envelope scales.
pub(crate) fn ship_at_power(variant: &Variant, mcr_w: f64) -> ShipModel {
    let mut ship = variant.ship.clone();
    if let Some(e) = ship.engine.as_mut() {
        e.mcr_w = mcr_w;
    }
    ship
}

/// Runs `template` from the run's initial conditions `start` in its sea state (the scenario
/// itself never fails; the error is a ship that cannot be commanded full ahead).
pub(crate) fn run_scenario(
    ship: &ShipModel,
    weather: &Weather,
    sea: &SeaDraw,
    start: ScenarioDraw,
    template: &Scenario,
) -> Result<ScenarioRun, PropulsionError> {
    let mut s = template.clone();
    s.initial_weather_on_bow_rad = start.initial_on_bow_rad;
    s.target_weather_on_bow_rad = start.target_on_bow_rad;
    s.initial_speed_mps = start.initial_speed_mps;
    let commanded = s.commanded_rate_rps(ship)?;
    Ok(scenario::run(
        ship,
        weather,
        sea.wave_from_rad,
        &s,
        commanded,
    ))
}

/// Simulates one scenario of one run and scores it.
#[allow(clippy::too_many_arguments)]
fn simulate_row(
    run_index: u64,
    variant_index: usize,
    scenario_index: usize,
    evaluation: Evaluation,
    ship: &ShipModel,
    weather: &Result<Weather, FileError>,
    sea: SeaDraw,
    start: ScenarioDraw,
    template: &Scenario,
) -> RunRow {
    let mcr_w = ship.engine.as_ref().map_or(f64::NAN, |e| e.mcr_w);
    let failed = |reason: String| RunRow {
        run_index,
        variant: variant_index,
        scenario: scenario_index,
        evaluation,
        mcr_w,
        sea,
        start,
        status: RowStatus::Failed(reason),
        pass: false,
        outcome: None,
        steps: 0,
        search: SearchResult::NotSearched,
    };
    let weather = match weather {
        Ok(w) => w,
        Err(reason) => return failed(reason.to_string()),
    };
    let result = match run_scenario(ship, weather, &sea, start, template) {
        Ok(r) => r,
        Err(reason) => return failed(reason.to_string()),
    };
    let outcome = result.outcome;
    RunRow {
        run_index,
        variant: variant_index,
        scenario: scenario_index,
        evaluation,
        mcr_w,
        sea,
        start,
        status: if outcome.status == "diverged" {
            RowStatus::Diverged
        } else {
            RowStatus::Ok
        },
        pass: outcome.pass,
        steps: result.trajectory.samples.len().saturating_sub(1) as u64,
        outcome: Some(outcome),
        search: SearchResult::NotSearched,
    }
}

/// The power level of grid point `k` of a bisection with `steps` halvings over `range`.
pub(crate) fn grid_power_w(range: (f64, f64), steps: u32, k: u64) -> f64 {
    range.0 + (range.1 - range.0) * k as f64 / (1u64 << steps) as f64
}

/// The nearest grid index of power `p` [W].
pub(crate) fn grid_index(range: (f64, f64), steps: u32, p: f64) -> u64 {
    (((p - range.0) / (range.1 - range.0)) * (1u64 << steps) as f64)
        .round()
        .clamp(0.0, (1u64 << steps) as f64) as u64
}

/// The sea state of `run_index` for variant `variant_index` and its realised weather for
/// `duration_s` (the error when the ship cannot be put in it).
pub(crate) fn weather_of(
    study: &Study,
    point: &[f64],
    variant: &Variant,
    run_index: u64,
    duration_s: f64,
) -> (SeaDraw, Result<Weather, FileError>) {
    let sea = study.environment.draw(point, &variant.ship);
    let weather =
        study
            .environment
            .spec(&sea, study.seed)
            .weather_for(&variant.ship, run_index, duration_s);
    (sea, weather)
}

/// Every row of run `run_index` for variant `variant_index`: per scenario, the nominal row
/// (first, carrying the bisection result) and the bisection's rows in the order visited.
pub fn evaluate(study: &Study, run_index: u64, variant_index: usize) -> Vec<RunRow> {
    let point = study.sampling.sampler.point(run_index);
    let variant = &study.variants[variant_index];
    let mut rows = Vec::new();
    for (scenario_index, sc) in study.scenarios.iter().enumerate() {
        let start = sc.draw(scenario_index, &point);
        let (sea, weather) = weather_of(
            study,
            &point,
            variant,
            run_index,
            sc.templates[variant_index].duration_s,
        );
        let row = |evaluation: Evaluation, ship: &ShipModel| {
            simulate_row(
                run_index,
                variant_index,
                scenario_index,
                evaluation,
                ship,
                &weather,
                sea,
                start,
                &sc.templates[variant_index],
            )
        };
        let mut nominal = row(Evaluation::Nominal, &variant.ship);
        let mut visited = Vec::new();
        if let (Some(search), Some(range)) = (&study.power_search, variant.search_range_w) {
            let mut eval = |k: u64| {
                let ship = ship_at_power(variant, grid_power_w(range, search.steps, k));
                let r = row(Evaluation::Search, &ship);
                let pass = r.pass;
                visited.push(r);
                pass
            };
            let top = 1u64 << search.steps;
            nominal.search = if !eval(top) {
                SearchResult::AboveRange
            } else if eval(0) {
                SearchResult::Found(range.0)
            } else {
                // Invariant: grid point `lo` fails and `hi` passes.
                let (mut lo, mut hi) = (0u64, top);
                while hi - lo > 1 {
                    let mid = (lo + hi) / 2;
                    if eval(mid) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                SearchResult::Found(grid_power_w(range, search.steps, hi))
            };
        }
        rows.push(nominal);
        rows.append(&mut visited);
    }
    rows
}
