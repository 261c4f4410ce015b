//! One run of a study: every variant and scenario in the run's sea state, at the variant's own
//! MCR and, with a power search, at the MCR levels its bisection visits and at the power
//! limits (EPL/ShaPoLi, at the variant's own MCR) the second bisection visits; in every k-th
//! run also at the grid levels just below each threshold (the monotonicity check). A grid
//! level equal to the nominal point is not simulated again: the nominal row's result stands
//! for it. Pure and infallible:
//! a run that cannot be set up, or that exhausts its step budget, is a row with status
//! `failed` and its reason; one whose state leaves the physical bounds is `diverged`, with
//! its reason; all of them fail their criteria and report no measures.

use crate::config::FileError;
use crate::physics::ship::ShipModel;
use crate::physics::weather::Weather;
use crate::scenario::criteria::Outcome;
use crate::scenario::{self, PropulsionError, Scenario, ScenarioRun};

use super::draw::{ScenarioDraw, SeaDraw};
use super::resolve::{MONOTONICITY_LEVELS, Study, Variant};
use super::verdict::SearchedQuantity;

/// Why a row was simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Evaluation {
    /// At the variant's own MCR.
    Nominal,
    /// At an MCR level visited by the minimum-MCR bisection.
    Search,
    /// At a power limit visited by the minimum-power-limit bisection (MCR the variant's).
    SearchPowerLimit,
    /// At an MCR level below the run's MCR threshold (the monotonicity check).
    MonotonicityMcr,
    /// At a power limit below the run's power-limit threshold (the monotonicity check).
    MonotonicityPowerLimit,
}

impl Evaluation {
    /// The name in the `evaluation` column.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Evaluation::Nominal => "nominal",
            Evaluation::Search => "search",
            Evaluation::SearchPowerLimit => "search_power_limit",
            Evaluation::MonotonicityMcr => "monotonicity_mcr",
            Evaluation::MonotonicityPowerLimit => "monotonicity_power_limit",
        }
    }
}

/// Run status.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RowStatus {
    /// Simulated to the end.
    Ok,
    /// The state left its physical bounds; the reason, with the time.
    Diverged(String),
    /// Could not be simulated, or ran out of its step budget; the reason.
    Failed(String),
}

impl RowStatus {
    /// The name in the `status` column.
    pub(crate) fn name(&self) -> &'static str {
        match self {
            RowStatus::Ok => "ok",
            RowStatus::Diverged(_) => "diverged",
            RowStatus::Failed(_) => "failed",
        }
    }

    /// The text of the `reason` column: why the run diverged or failed (empty when ok).
    pub(crate) fn reason(&self) -> &str {
        match self {
            RowStatus::Ok => "",
            RowStatus::Diverged(why) | RowStatus::Failed(why) => why,
        }
    }
}

/// The minimum-power bisection of one (run, variant, scenario).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SearchResult {
    /// No bisection: the study has no power search, the variant no search range, or the row
    /// is not a nominal row.
    NoSearch,
    /// The lowest passing grid level [W] (the lower end of the range when it passes there).
    Found(f64),
    /// Fails even at the upper end of the range.
    AboveSearchRange,
}

impl SearchResult {
    /// The result of a run from those of its scenarios: a run passes where every scenario
    /// passes, so its threshold is the largest (above the range if any scenario is).
    pub(crate) fn max(self, other: SearchResult) -> SearchResult {
        use SearchResult::*;
        match (self, other) {
            (NoSearch, x) | (x, NoSearch) => x,
            (AboveSearchRange, _) | (_, AboveSearchRange) => AboveSearchRange,
            (Found(a), Found(b)) => Found(a.max(b)),
        }
    }

    /// The threshold [kW] as the verdict's arithmetic takes it: NaN without a search, +∞
    /// above the range (in memory only; the run table writes a null and a status).
    pub(crate) fn kw(self) -> f64 {
        match self {
            SearchResult::NoSearch => f64::NAN,
            SearchResult::Found(p) => p / 1e3,
            SearchResult::AboveSearchRange => f64::INFINITY,
        }
    }

    /// The value column [kW]: the threshold when found, else absent (its status column says
    /// why).
    pub(crate) fn column_kw(self) -> Option<f64> {
        match self {
            SearchResult::Found(p) => Some(p / 1e3),
            SearchResult::NoSearch | SearchResult::AboveSearchRange => None,
        }
    }

    /// Which of the three it is: the status column beside the value column.
    pub(crate) fn status(self) -> SearchStatus {
        match self {
            SearchResult::NoSearch => SearchStatus::NoSearch,
            SearchResult::Found(_) => SearchStatus::Found,
            SearchResult::AboveSearchRange => SearchStatus::AboveSearchRange,
        }
    }
}

/// The status column of a bisection's threshold (`min_passing_mcr_status`, …): why its value
/// column holds a number or a null. The words are the verdict's (`found`, `no_search`, and
/// `above_search_range`, which counts these rows).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SearchStatus {
    /// No bisection on this row: the value is null.
    NoSearch,
    /// The value is the lowest passing grid level.
    Found,
    /// The row fails even at the top of the search range: the value is null.
    AboveSearchRange,
}

impl SearchStatus {
    /// Every status, for readers.
    pub(crate) const ALL: [SearchStatus; 3] = [
        SearchStatus::NoSearch,
        SearchStatus::Found,
        SearchStatus::AboveSearchRange,
    ];

    /// The word in the status column.
    pub(crate) fn name(self) -> &'static str {
        match self {
            SearchStatus::NoSearch => "no_search",
            SearchStatus::Found => "found",
            SearchStatus::AboveSearchRange => "above_search_range",
        }
    }

    /// The status of a word of the status column.
    pub(crate) fn from_name(word: &str) -> Option<SearchStatus> {
        SearchStatus::ALL.into_iter().find(|s| s.name() == word)
    }

    /// A threshold read back from its value column [kW] and this status, in memory as
    /// [`SearchResult::kw`] gives it (NaN without a search, +∞ above the range); `None` when
    /// the two contradict each other (a value without `found`, or `found` without one).
    pub(crate) fn threshold_kw(self, value_kw: Option<f64>) -> Option<f64> {
        match (self, value_kw) {
            (SearchStatus::Found, Some(kw)) => Some(kw),
            (SearchStatus::NoSearch, None) => Some(f64::NAN),
            (SearchStatus::AboveSearchRange, None) => Some(f64::INFINITY),
            _ => None,
        }
    }
}

/// The status column of the turn-time criterion (`turn_time_status`): why
/// `margin_turn_time_s` holds a number or a null.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TurnTimeStatus {
    /// The scenario has no turn-time criterion (it is not an escape): the margin is null.
    NoCriterion,
    /// The heading came within the turn tolerance: the margin is the limit minus the time.
    Turned,
    /// The heading never came within the turn tolerance: the margin is null (the criterion
    /// fails, `turn_time`).
    NeverTurned,
    /// The run did not complete (`status` diverged or failed): the margin is null.
    NotCompleted,
}

impl TurnTimeStatus {
    /// The status of `row`, whose scenario has a turn-time criterion when `has_criterion`.
    pub(crate) fn of(row: &RunRow, has_criterion: bool) -> TurnTimeStatus {
        match (&row.outcome, &row.status) {
            _ if !has_criterion => TurnTimeStatus::NoCriterion,
            (Some(o), RowStatus::Ok) if o.time_to_turn_s.is_some() => TurnTimeStatus::Turned,
            (Some(_), RowStatus::Ok) => TurnTimeStatus::NeverTurned,
            _ => TurnTimeStatus::NotCompleted,
        }
    }

    /// The word in the status column.
    pub(crate) fn name(self) -> &'static str {
        match self {
            TurnTimeStatus::NoCriterion => "no_criterion",
            TurnTimeStatus::Turned => "turned",
            TurnTimeStatus::NeverTurned => "never_turned",
            TurnTimeStatus::NotCompleted => "not_completed",
        }
    }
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
    /// EPL/ShaPoLi cap of this row [W] (NaN: none).
    pub(crate) power_limit_w: f64,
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
    /// The bisection result (on nominal rows; `NoSearch` on the other rows).
    pub(crate) search: SearchResult,
    /// The power-limit bisection result (on nominal rows).
    pub(crate) search_power_limit: SearchResult,
    /// The run's MCR threshold over all its scenarios (on nominal rows).
    pub(crate) run_search: SearchResult,
    /// The run's power-limit threshold over all its scenarios (on nominal rows).
    pub(crate) run_search_power_limit: SearchResult,
    /// Whether the monotonicity check sampled this (run, variant, scenario) (nominal rows).
    pub(crate) monotonicity_checked: bool,
    /// The searches in which the check found a passing level below the threshold.
    pub(crate) passes_below_threshold: Vec<SearchedQuantity>,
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

/// The ship of `variant` with its power limit set to `limit_w` [W] at its own MCR. A limit at
/// or above MCR is no limit: the envelope never exceeds MCR on the continuous line.
pub(crate) fn ship_at_power_limit(variant: &Variant, limit_w: f64) -> ShipModel {
    let mut ship = variant.ship.clone();
    if let Some(e) = ship.engine.as_mut() {
        let fraction = limit_w / e.mcr_w;
        e.power_limit_fraction = (fraction < 1.0).then_some(fraction);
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
pub(crate) fn simulate_row(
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
    let power_limit_w = ship
        .engine
        .as_ref()
        .and_then(|e| e.power_limit_fraction.map(|f| f * e.mcr_w))
        .unwrap_or(f64::NAN);
    let failed = |reason: String| RunRow {
        run_index,
        variant: variant_index,
        scenario: scenario_index,
        evaluation,
        mcr_w,
        power_limit_w,
        sea,
        start,
        status: RowStatus::Failed(reason),
        pass: false,
        outcome: None,
        steps: 0,
        search: SearchResult::NoSearch,
        search_power_limit: SearchResult::NoSearch,
        run_search: SearchResult::NoSearch,
        run_search_power_limit: SearchResult::NoSearch,
        monotonicity_checked: false,
        passes_below_threshold: Vec::new(),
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
        power_limit_w,
        sea,
        start,
        status: match (outcome.status, &outcome.reason) {
            ("ok", _) => RowStatus::Ok,
            ("diverged", why) => RowStatus::Diverged(why.clone().unwrap_or_default()),
            (_, why) => RowStatus::Failed(why.clone().unwrap_or_default()),
        },
        pass: outcome.pass,
        steps: result.trajectory.samples.len().saturating_sub(1) as u64,
        outcome: Some(outcome),
        search: SearchResult::NoSearch,
        search_power_limit: SearchResult::NoSearch,
        run_search: SearchResult::NoSearch,
        run_search_power_limit: SearchResult::NoSearch,
        monotonicity_checked: false,
        passes_below_threshold: Vec::new(),
    }
}

/// The lowest grid index of `0..=2^steps` at which `passes` holds, by bisection: the top
/// first, then the bottom, then midpoints (None: it fails at the top). Assumes a level that
/// passes is followed by passing levels above it ([`passes_below`] checks that).
pub(crate) fn bisect(steps: u32, mut passes: impl FnMut(u64) -> bool) -> Option<u64> {
    let top = 1u64 << steps;
    if !passes(top) {
        return None;
    }
    if passes(0) {
        return Some(0);
    }
    // Invariant: grid point `lo` fails and `hi` passes.
    let (mut lo, mut hi) = (0u64, top);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if passes(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// Whether any of the `levels` grid levels below `threshold − 1` passes: the bisection proved
/// that `threshold − 1` fails, so a pass further down contradicts monotonicity, and the
/// threshold over-states what that run needs. Stops at the first pass.
pub(crate) fn passes_below(
    threshold: u64,
    levels: u64,
    mut passes: impl FnMut(u64) -> bool,
) -> bool {
    let below = threshold.saturating_sub(1);
    (below.saturating_sub(levels)..below).rev().any(&mut passes)
}

/// The grid index of the nominal point `nominal_w` [W] when it is a grid level (to within
/// 1e-9 of it, rounding of the grid formula), so that it is not simulated twice.
fn nominal_level(range: (f64, f64), steps: u32, nominal_w: f64) -> Option<u64> {
    let k = grid_index(range, steps, nominal_w);
    ((grid_power_w(range, steps, k) - nominal_w).abs() <= 1e-9 * nominal_w.abs()).then_some(k)
}

/// One search of one (run, variant, scenario): the bisection over `range` with `steps` steps
/// and, when `check`, the monotonicity check below its threshold. `simulate(power, is_check)`
/// simulates one grid level (and keeps its row); a level already simulated, or equal to the
/// nominal point (`nominal`: its level and whether the nominal row passes), is not simulated
/// again.
fn search_one(
    range: (f64, f64),
    steps: u32,
    nominal: Option<(u64, bool)>,
    check: bool,
    mut simulate: impl FnMut(f64, bool) -> bool,
) -> (SearchResult, bool) {
    let mut known: std::collections::BTreeMap<u64, bool> = nominal.into_iter().collect();
    let mut eval = |k: u64, is_check: bool| -> bool {
        *known
            .entry(k)
            .or_insert_with(|| simulate(grid_power_w(range, steps, k), is_check))
    };
    let found = bisect(steps, |k| eval(k, false));
    let violation = match found {
        Some(t) if check => passes_below(t, MONOTONICITY_LEVELS, |k| eval(k, true)),
        _ => false,
    };
    let result = match found {
        None => SearchResult::AboveSearchRange,
        Some(k) => SearchResult::Found(grid_power_w(range, steps, k)),
    };
    (result, violation)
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
        if let Some(search) = &study.power_search {
            let check = search.monotonicity_every > 0
                && run_index.is_multiple_of(search.monotonicity_every);
            nominal.monotonicity_checked = check;
            if let Some(range) = variant.search_range_w {
                let at =
                    nominal_level(range, search.steps, variant.mcr_w).map(|k| (k, nominal.pass));
                let (result, violation) = search_one(range, search.steps, at, check, |p, c| {
                    let evaluation = if c {
                        Evaluation::MonotonicityMcr
                    } else {
                        Evaluation::Search
                    };
                    let r = row(evaluation, &ship_at_power(variant, p));
                    let pass = r.pass;
                    visited.push(r);
                    pass
                });
                nominal.search = result;
                if violation {
                    nominal.passes_below_threshold.push(SearchedQuantity::Mcr);
                }
            }
            if let Some(range) = variant.power_limit_search_range_w {
                // The nominal point of this search: the variant's own limit, or its MCR when it
                // has none (a limit at MCR takes nothing away).
                let nominal_limit_w = variant
                    .power_limit_fraction
                    .map_or(variant.mcr_w, |f| f.min(1.0) * variant.mcr_w);
                let at = nominal_level(range, search.power_limit_steps, nominal_limit_w)
                    .map(|k| (k, nominal.pass));
                let (result, violation) =
                    search_one(range, search.power_limit_steps, at, check, |p, c| {
                        let evaluation = if c {
                            Evaluation::MonotonicityPowerLimit
                        } else {
                            Evaluation::SearchPowerLimit
                        };
                        let r = row(evaluation, &ship_at_power_limit(variant, p));
                        let pass = r.pass;
                        visited.push(r);
                        pass
                    });
                nominal.search_power_limit = result;
                if violation {
                    nominal
                        .passes_below_threshold
                        .push(SearchedQuantity::PowerLimit);
                }
            }
        }
        rows.push(nominal);
        rows.append(&mut visited);
    }
    // The run's thresholds over all its scenarios, on each of its nominal rows.
    let (run_mcr, run_limit) = rows
        .iter()
        .filter(|r| r.evaluation == Evaluation::Nominal)
        .fold(
            (SearchResult::NoSearch, SearchResult::NoSearch),
            |(a, b), r| (a.max(r.search), b.max(r.search_power_limit)),
        );
    for r in rows
        .iter_mut()
        .filter(|r| r.evaluation == Evaluation::Nominal)
    {
        r.run_search = run_mcr;
        r.run_search_power_limit = run_limit;
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_capsizing_and_an_over_budget_run_are_rows_with_their_reasons_and_no_measures() {
        // The study of the corpus case: an S175 with GM 0.05 m in a beam storm; its first
        // scenario capsizes, its second has a budget of 10 steps (steps are at most 1 s, and
        // the capsize comes at about 28 s).
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/corpus/study-with-diverging-run/study.toml");
        let study = crate::study::resolve::load(&path).unwrap();
        assert_eq!(study.scenarios[1].templates[0].max_steps, 10);
        let rows = evaluate(&study, 0, 0);
        assert_eq!(rows.len(), 2);
        let (capsized, budget) = (&rows[0], &rows[1]);
        let RowStatus::Diverged(why) = &capsized.status else {
            panic!("{:?}", capsized.status)
        };
        assert!(
            why.starts_with("at t = ") && why.contains("heel phi = "),
            "{why}"
        );
        assert_eq!(capsized.status.reason(), why);
        assert_eq!(capsized.status.name(), "diverged");
        let RowStatus::Failed(why) = &budget.status else {
            panic!("{:?}", budget.status)
        };
        assert!(
            why.starts_with("step budget of 10 steps exhausted at t = "),
            "{why}"
        );
        assert_eq!(budget.status.name(), "failed");
        for (row, criterion) in [(capsized, "diverged"), (budget, "step_budget")] {
            assert!(!row.pass);
            let o = row.outcome.as_ref().unwrap();
            assert_eq!(o.failed, [criterion]);
            for m in [
                o.speed_mps,
                o.mean_headway_mps,
                o.min_headway_mps,
                o.speed_made_good_mps,
                o.max_heading_error_rad,
                o.mean_abs_rudder_rad,
                o.max_abs_rudder_rad,
                o.margins.speed_mps,
                o.margins.heading_rad,
                o.margins.mean_rudder_rad,
                o.margins.peak_rudder_rad,
            ] {
                assert!(m.is_nan(), "{criterion}: {o:?}");
            }
            assert_eq!(o.time_to_turn_s, None);
            assert!(o.margins.turn_time_s.unwrap().is_nan());
        }
        // The run table carries the reasons in its `reason` column.
        let columns = crate::study::parts::columns(&study, &rows);
        let reason = columns
            .iter()
            .find(|c| c.name == crate::study::parts::column::REASON)
            .unwrap();
        let crate::output::parquet::ColumnValues::Utf8(reasons) = &reason.values else {
            panic!("reason is a string column")
        };
        assert_eq!(reasons[0], capsized.status.reason());
        assert_eq!(reasons[1], budget.status.reason());
        // Their measures are absent: nulls of nullable columns, not NaN; so are the values
        // these rows have none of (no power limit, no scatter cell, a long-crested sea, no
        // search), and the status columns say why.
        use crate::output::parquet::ColumnValues;
        use crate::study::parts::column as c;
        let values = |name: &str| &columns.iter().find(|x| x.name == name).unwrap().values;
        for name in [
            c::SPEED_MPS,
            c::MIN_HEADWAY_MPS,
            c::MEAN_HEADWAY_MPS,
            c::SPEED_MADE_GOOD_MPS,
            c::MAX_HEADING_ERROR_RAD,
            c::MEAN_ABS_RUDDER_RAD,
            c::MAX_ABS_RUDDER_RAD,
            c::TIME_TO_TURN_S,
            c::MAX_ENGINE_LOAD,
            c::MAX_TORQUE_UTILISATION,
            c::MAX_HEEL_DEG,
            c::MARGIN_SPEED_MPS,
            c::MARGIN_HEADING_RAD,
            c::MARGIN_MEAN_RUDDER_RAD,
            c::MARGIN_PEAK_RUDDER_RAD,
            c::MARGIN_TURN_TIME_S,
            c::POWER_LIMIT_KW,
            c::TZ_S,
            c::SPREADING_EXPONENT,
            c::MIN_PASSING_MCR_KW,
            c::MIN_PASSING_POWER_LIMIT_KW,
            c::RUN_MIN_MCR_KW,
            c::RUN_MIN_POWER_LIMIT_KW,
        ] {
            assert_eq!(
                values(name),
                &ColumnValues::OptF64(vec![None, None]),
                "{name}"
            );
        }
        assert_eq!(
            values(c::SCATTER_CELL),
            &ColumnValues::OptI64(vec![None, None])
        );
        let words = |w: &str| ColumnValues::Utf8(vec![w.to_string(), w.to_string()]);
        assert_eq!(values(c::TURN_TIME_STATUS), &words("not_completed"));
        for name in [
            c::MIN_PASSING_MCR_STATUS,
            c::MIN_PASSING_POWER_LIMIT_STATUS,
            c::RUN_MIN_MCR_STATUS,
            c::RUN_MIN_POWER_LIMIT_STATUS,
        ] {
            assert_eq!(values(name), &words("no_search"), "{name}");
        }
        // No float column holds a NaN or an infinity.
        for column in &columns {
            let finite = match &column.values {
                ColumnValues::F64(v) => v.iter().all(|x| x.is_finite()),
                ColumnValues::OptF64(v) => v.iter().flatten().all(|x| x.is_finite()),
                _ => true,
            };
            assert!(finite, "{}: {:?}", column.name, column.values);
        }
        // The budget decides the outcome, not the machine: the same run gives the same row.
        let again = evaluate(&study, 0, 0);
        for (a, b) in again.iter().zip(&rows) {
            assert_eq!((&a.status, a.steps), (&b.status, b.steps));
        }
    }
}

#[cfg(test)]
mod search_tests {
    use super::*;
    use crate::study::resolve::{FileSource, resolve_text};

    /// A variant's override that turns the ship file's charge-air limiter off.
    const CHARGE_AIR_LIMITER_OFF: &str =
        "[variants.overrides.engine.charge_air_limiter]\nenabled = false";

    /// One variant of the ship with its engine cut by the envelope only.
    const ENVELOPE_ONLY: &str = "[[variants]]\nname = \"envelope-only\"\n[variants.overrides.engine.charge_air_limiter]\nenabled = false";

    /// The tiny study of the integration tests (4 Sobol' runs, two short scenarios of the
    /// KVLCC2 in a 4-6 m sea), with the `[power_search]` and variants given.
    fn tiny(variants: &str, power_search: &str) -> Study {
        tiny_from(variants, power_search, 1.0)
    }

    /// [`tiny`] with the advance starting at `advance_kn` [kn].
    fn tiny_from(variants: &str, power_search: &str, advance_kn: f64) -> Study {
        let text = format!(
            r#"
name = "tiny"
seed = 42
ship = "ships/kvlcc2.toml"
{variants}

[environment]
model = "distributions"
hs_m = {{ distribution = "uniform", min = 4.0, max = 6.0 }}
tp_s = {{ distribution = "uniform", min = 8.0, max = 12.0 }}
wind_speed_kn = {{ distribution = "uniform", min = 20.0, max = 40.0 }}
spreading = "cos_n"
components = 24
gust_components = 24

[[scenarios]]
name = "escape"
kind = "escape"
initial_weather_on_bow_deg = {{ distribution = "uniform", min = 60.0, max = 120.0 }}
initial_speed_kn = 5.0
duration_s = 150.0
rtol = 1e-4
[scenarios.criteria]
window_s = 60.0
max_turn_time_s = 150.0
min_speed_kn = 1.0

[[scenarios]]
name = "advance"
kind = "advance_into_weather"
# From low speed, so that making 2 kn within the run takes power.
initial_speed_kn = {advance_kn}
duration_s = 150.0
rtol = 1e-4
[scenarios.criteria]
window_s = 60.0

[sampling]
design = "sobol"
runs = 4
runs_per_part = 2

[power_search]
{power_search}
"#
        );
        resolve_text(
            &text,
            std::path::Path::new("tiny.toml"),
            &FileSource::Disk(concat!(env!("CARGO_MANIFEST_DIR"), "/studies").into()),
        )
        .unwrap()
    }

    #[test]
    fn the_monotonicity_check_finds_a_pass_below_the_threshold_that_bisection_misses() {
        // A synthetic non-monotone run on 8 levels: it passes at level 2 and from level 6 up.
        // Bisection visits 8, 0, 4, 6, 5 and reports 6; the pass at 2 is three levels below.
        let passes = |k: u64| k == 2 || k >= 6;
        let mut visited = Vec::new();
        let found = bisect(3, |k| {
            visited.push(k);
            passes(k)
        });
        assert_eq!(found, Some(6));
        assert_eq!(visited, [8, 0, 4, 6, 5]);
        assert!(passes_below(6, 3, passes), "levels 4, 3, 2 are checked");
        assert!(!passes_below(6, 1, passes), "only level 4 is checked");
        // A monotone run has no pass below its threshold, and a threshold of 0 or 1 has
        // nothing left to check (level threshold − 1 failed in the bisection).
        assert!(!passes_below(6, 8, |k| k >= 6));
        let mut asked = Vec::new();
        assert!(!passes_below(1, 3, |k| {
            asked.push(k);
            true
        }));
        assert!(asked.is_empty(), "{asked:?}");
        assert_eq!(bisect(3, |_| false), None);
        assert_eq!(bisect(3, |_| true), Some(0));
    }

    #[test]
    fn a_grid_level_at_the_nominal_mcr_reuses_the_nominal_row_with_the_same_result() {
        // MCR 50-150 % in 2 halvings: levels 50, 75, 100, 125, 150 %; the nominal MCR is level
        // 2, the first midpoint the bisection visits.
        let study = tiny(
            "",
            "mcr_fraction = [0.5, 1.5]\ntolerance_fraction = 0.25\ntarget_pass_probability = 0.5\nsearches = [\"mcr\"]\nmonotonicity_every = 0",
        );
        let variant = &study.variants[0];
        let range = variant.search_range_w.unwrap();
        let steps = study.power_search.as_ref().unwrap().steps;
        assert_eq!(grid_power_w(range, steps, 2), variant.mcr_w);
        let (mut before, mut after, mut reused) = (0, 0, 0);
        for run in 0..4 {
            let rows = evaluate(&study, run, 0);
            for (s, sc) in study.scenarios.iter().enumerate() {
                let nominal = rows
                    .iter()
                    .find(|r| r.scenario == s && r.evaluation == Evaluation::Nominal)
                    .unwrap();
                let search: Vec<&RunRow> = rows
                    .iter()
                    .filter(|r| r.scenario == s && r.evaluation == Evaluation::Search)
                    .collect();
                assert!(
                    search.iter().all(|r| r.mcr_w != variant.mcr_w),
                    "run {run}: the nominal MCR is simulated twice"
                );
                after += search.len();
                // The same bisection simulating every level it visits, the nominal one too.
                let point = study.sampling.sampler.point(run);
                let start = sc.draw(s, &point);
                let (sea, weather) =
                    weather_of(&study, &point, variant, run, sc.templates[0].duration_s);
                let mut nominal_again = None;
                let (result, _) = search_one(range, steps, None, false, |p, _| {
                    before += 1;
                    let r = simulate_row(
                        run,
                        0,
                        s,
                        Evaluation::Search,
                        &ship_at_power(variant, p),
                        &weather,
                        sea,
                        start,
                        &sc.templates[0],
                    );
                    if p == variant.mcr_w {
                        nominal_again = Some(r.clone());
                    }
                    r.pass
                });
                assert_eq!(result, nominal.search, "run {run} scenario {s}");
                if let Some(again) = nominal_again {
                    reused += 1;
                    assert_eq!(
                        (again.pass, &again.outcome, again.steps),
                        (nominal.pass, &nominal.outcome, nominal.steps),
                        "the nominal row stands for the grid level it equals"
                    );
                }
            }
        }
        assert!(reused > 0, "the nominal level was visited");
        assert_eq!(before, after + reused);
    }

    /// The rows of `rows` of scenario `s` that vary the power limit (and the nominal row), as
    /// (power limit [W], pass) by increasing limit; no limit is a limit at MCR.
    fn by_limit(rows: &[RunRow], s: usize, mcr_w: f64) -> Vec<(f64, bool)> {
        let mut v: Vec<(f64, bool)> = rows
            .iter()
            .filter(|r| {
                r.scenario == s
                    && matches!(
                        r.evaluation,
                        Evaluation::Nominal
                            | Evaluation::SearchPowerLimit
                            | Evaluation::MonotonicityPowerLimit
                    )
            })
            .map(|r| {
                let limit = if r.power_limit_w.is_nan() {
                    mcr_w
                } else {
                    r.power_limit_w
                };
                (limit, r.pass)
            })
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    }

    #[test]
    fn the_minimum_power_limit_is_monotone_in_the_cap_and_the_run_thresholds_are_the_largest() {
        // Every run checked: the levels below each threshold are simulated too.
        // The envelope-only engine: with the charge-air limiter of kvlcc2.toml no threshold of
        // these four 150-s runs lies inside the range, and the check below would test nothing.
        let study = tiny(
            ENVELOPE_ONLY,
            "mcr_fraction = [0.2, 1.2]\ntolerance_fraction = 0.125\ntarget_pass_probability = 0.5\nmonotonicity_every = 1",
        );
        let variant = &study.variants[0];
        let (lo, hi) = variant.power_limit_search_range_w.unwrap();
        assert_eq!((lo, hi), (0.2 * variant.mcr_w, variant.mcr_w));
        let mut inside = 0;
        for run in 0..4 {
            let rows = evaluate(&study, run, 0);
            let nominal: Vec<&RunRow> = rows
                .iter()
                .filter(|r| r.evaluation == Evaluation::Nominal)
                .collect();
            for (s, n) in nominal.iter().enumerate() {
                // A run that passes at a cap passes at every higher cap simulated.
                let levels = by_limit(&rows, s, variant.mcr_w);
                let first_pass = levels.iter().position(|l| l.1);
                if let Some(i) = first_pass {
                    assert!(
                        levels[i..].iter().all(|l| l.1),
                        "run {run} scenario {s}: {levels:?}"
                    );
                }
                // The threshold is the lowest passing cap.
                match n.search_power_limit {
                    SearchResult::Found(p) => {
                        assert_eq!(Some(p), first_pass.map(|i| levels[i].0));
                        inside += usize::from(p > lo);
                    }
                    SearchResult::AboveSearchRange => assert_eq!(first_pass, None),
                    SearchResult::NoSearch => panic!("searched"),
                }
                assert!(n.passes_below_threshold.is_empty());
                assert!(n.monotonicity_checked);
            }
            // The run's thresholds are the largest of its scenarios', on every nominal row.
            let run_mcr = nominal
                .iter()
                .map(|r| r.search)
                .fold(SearchResult::NoSearch, SearchResult::max);
            let run_limit = nominal
                .iter()
                .map(|r| r.search_power_limit)
                .fold(SearchResult::NoSearch, SearchResult::max);
            for n in &nominal {
                assert_eq!(
                    (n.run_search, n.run_search_power_limit),
                    (run_mcr, run_limit)
                );
            }
            assert!(
                rows.iter().all(|r| r.evaluation == Evaluation::Nominal
                    || r.run_search == SearchResult::NoSearch)
            );
        }
        assert!(inside > 0, "some threshold lies inside the range");
    }

    #[test]
    fn the_power_limit_search_equals_the_mcr_search_where_the_cap_binds_everywhere() {
        // A variant capped at 20 % of its MCR M. The MCR search at MCR m keeps the cap at
        // 0.2 m and the power-limit search at M caps at L; the available power is
        // min(env(n) m, 0.2 m) and min(env(n) M, L). On the continuous envelope (MAN/WinGD
        // line: 20 % power at 40 % speed, rising above it) env(n) ≥ 0.2 wherever the shaft
        // turns faster than 40 % of rated, where both are the cap alone when m ≤ M and
        // L = 0.2 m. With the MCR range 20-100 % of M and the power-limit range 0.2 × that,
        // level k of both grids simulates the same engine, so the thresholds agree level for
        // level (the full-ahead governor commands the rated rpm in both, which does not scale).
        // The envelope-only engine: the charge-air limiter's curve and state are fractions of
        // the MCR, so an engine of MCR m is not the same as one of MCR M capped at 0.2 m and
        // the equivalence holds for the envelope alone.
        let m = 29_000.0;
        let study = tiny_from(
            &format!(
                "[[variants]]\nname = \"capped\"\npower_limit_kw = {}\n{CHARGE_AIR_LIMITER_OFF}",
                0.2 * m
            ),
            &format!(
                "mcr_fraction = [0.2, 1.0]\npower_limit_kw = [{}, {}]\ntolerance_fraction = 0.125\ntarget_pass_probability = 0.5\nmonotonicity_every = 0",
                0.2 * 0.2 * m,
                0.2 * m
            ),
            // From 2 kn: thresholds inside the range of 20 % of MCR for some runs.
            2.0,
        );
        let variant = &study.variants[0];
        assert_eq!(variant.mcr_w, m * 1e3);
        let mut inside = 0;
        for run in 0..4 {
            for n in evaluate(&study, run, 0)
                .iter()
                .filter(|r| r.evaluation == Evaluation::Nominal)
            {
                match (n.search, n.search_power_limit) {
                    (SearchResult::Found(mcr), SearchResult::Found(limit)) => {
                        assert!(
                            (limit - 0.2 * mcr).abs() < 1e-6 * limit,
                            "run {run}: MCR {mcr} W, limit {limit} W"
                        );
                        inside += usize::from(mcr > 0.2 * m * 1e3);
                    }
                    (a, b) => assert_eq!(a, b, "run {run}"),
                }
            }
        }
        assert!(inside > 0, "some threshold lies inside the range");
    }
}
