//! Verdicts from the run table: pass probability per variant with its confidence interval, the
//! minimum power, the IMO Level 1 and Level 2 results alongside, and where failures
//! concentrate. Aggregation is sequential in run-index order over the part files, and holds
//! only counts (memory does not grow with the number of runs).
//!
//! A run *passes* for a variant when every scenario passes in its sea state. Its *threshold*
//! is the lowest MCR of the bisection grid at which every scenario passes (the largest of the
//! scenarios' thresholds). Assuming a run that passes at some MCR also passes at any higher
//! MCR (checked: a nominal result that contradicts the bisection is counted as a
//! monotonicity violation), the pass probability at grid power P is the fraction of runs whose
//! threshold is at most P, and the minimum power is the lowest grid power whose interval's
//! lower bound reaches the target.

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;

use serde_json::{Value, json};

use crate::rules::level1;
use crate::rules::level2::{self, Level2Config};

use super::evaluate::{grid_index, grid_power_w};
use super::parts::RowSummary;
use super::resolve::{Study, Variant};
use super::stats::{IntervalMethod, interval};

/// Counts per scenario of one variant.
#[derive(Debug, Clone, Default)]
struct ScenarioTally {
    runs: u64,
    passes: u64,
    status: BTreeMap<String, u64>,
    failed_criteria: BTreeMap<String, u64>,
    /// (T_p bin, heading bin) → (runs, failures).
    failure_map: BTreeMap<(i64, i64), (u64, u64)>,
    thresholds: BTreeMap<u64, u64>,
    above_range: u64,
}

/// Counts of one variant.
#[derive(Debug, Clone, Default)]
struct VariantTally {
    runs: u64,
    passes: u64,
    thresholds: BTreeMap<u64, u64>,
    above_range: u64,
    monotonicity_violations: u64,
    scenarios: Vec<ScenarioTally>,
    /// Worst (speed margin, run, scenario) at nominal power, at most `worst_runs`.
    worst: Vec<(f64, u64, usize)>,
}

/// One (run, variant) being accumulated.
#[derive(Debug, Clone)]
struct Pending {
    run_index: u64,
    variant: usize,
    all_pass: bool,
    /// Largest grid index over the scenarios; None: above the range in some scenario.
    threshold: Option<Option<u64>>,
}

/// Streaming aggregation of run rows.
#[derive(Debug, Clone)]
pub struct Tally {
    variants: Vec<VariantTally>,
    variant_index: HashMap<String, usize>,
    scenario_index: HashMap<String, usize>,
    pending: Option<Pending>,
    worst_runs: usize,
    tp_bin_s: f64,
    heading_bin_rad: f64,
    search: Option<(u32, Vec<(f64, f64)>)>,
    nominal_mcr_kw: Vec<f64>,
    /// Largest run index seen + 1.
    runs_seen: u64,
}

impl Tally {
    /// An empty tally for `study`.
    pub fn new(study: &Study) -> Tally {
        Tally {
            variants: study
                .variants
                .iter()
                .map(|_| VariantTally {
                    scenarios: vec![ScenarioTally::default(); study.scenarios.len()],
                    ..VariantTally::default()
                })
                .collect(),
            variant_index: study
                .variants
                .iter()
                .enumerate()
                .map(|(i, v)| (v.name.clone(), i))
                .collect(),
            scenario_index: study
                .scenarios
                .iter()
                .enumerate()
                .map(|(i, s)| (s.name.clone(), i))
                .collect(),
            pending: None,
            worst_runs: study.output.worst_runs,
            tp_bin_s: study.output.tp_bin_s,
            heading_bin_rad: study.output.heading_bin_rad,
            search: study.power_search.as_ref().map(|p| {
                (
                    p.steps,
                    study
                        .variants
                        .iter()
                        .map(|v| v.search_range_w.unwrap_or((0.0, 1.0)))
                        .collect(),
                )
            }),
            nominal_mcr_kw: study.variants.iter().map(|v| v.mcr_w / 1e3).collect(),
            runs_seen: 0,
        }
    }

    /// Adds one row (rows must come in the order they are written).
    pub fn add(&mut self, row: &RowSummary) -> Result<(), String> {
        if !row.nominal {
            return Ok(());
        }
        let v = *self
            .variant_index
            .get(&row.variant)
            .ok_or_else(|| format!("unknown variant `{}` in the run table", row.variant))?;
        let s = *self
            .scenario_index
            .get(&row.scenario)
            .ok_or_else(|| format!("unknown scenario `{}` in the run table", row.scenario))?;
        if self
            .pending
            .as_ref()
            .is_some_and(|p| p.run_index != row.run_index || p.variant != v)
        {
            self.flush();
        }
        self.runs_seen = self.runs_seen.max(row.run_index + 1);
        let threshold = self.search.as_ref().map(|(steps, ranges)| {
            if row.min_passing_mcr_kw.is_finite() {
                Some(grid_index(ranges[v], *steps, row.min_passing_mcr_kw * 1e3))
            } else {
                None
            }
        });
        let p = self.pending.get_or_insert(Pending {
            run_index: row.run_index,
            variant: v,
            all_pass: true,
            threshold: threshold.map(|_| Some(0)),
        });
        p.all_pass &= row.pass;
        if let (Some(acc), Some(t)) = (p.threshold.as_mut(), threshold) {
            *acc = match (*acc, t) {
                (Some(a), Some(b)) => Some(a.max(b)),
                _ => None,
            };
        }
        let tally = &mut self.variants[v];
        let st = &mut tally.scenarios[s];
        st.runs += 1;
        st.passes += u64::from(row.pass);
        *st.status.entry(row.status.clone()).or_default() += 1;
        for c in row.failed_criteria.split(',').filter(|c| !c.is_empty()) {
            *st.failed_criteria.entry(c.to_string()).or_default() += 1;
        }
        let tp_bin = (row.tp_s / self.tp_bin_s).floor() as i64;
        let heading = row.initial_on_bow_rad.rem_euclid(std::f64::consts::TAU);
        let heading_bin = (heading / self.heading_bin_rad).floor() as i64;
        let cell = st.failure_map.entry((tp_bin, heading_bin)).or_default();
        cell.0 += 1;
        cell.1 += u64::from(!row.pass);
        match threshold {
            Some(Some(k)) => *st.thresholds.entry(k).or_default() += 1,
            Some(None) => st.above_range += 1,
            None => {}
        }
        // Consistency of the bisection with the nominal run (monotonicity in MCR): a run that
        // passes at its nominal MCR inside the range must have a threshold at or below it.
        if let (Some(t), Some((steps, ranges))) = (threshold, self.search.as_ref()) {
            let nominal_w = self.nominal_mcr_kw[v] * 1e3;
            let (lo, hi) = ranges[v];
            if nominal_w >= lo && nominal_w <= hi {
                let passes_by_search =
                    t.is_some_and(|k| nominal_w >= grid_power_w(ranges[v], *steps, k));
                if row.pass != passes_by_search {
                    tally.monotonicity_violations += 1;
                }
            }
        }
        if self.worst_runs > 0 && row.margin_speed_mps.is_finite() {
            tally.worst.push((row.margin_speed_mps, row.run_index, s));
            tally
                .worst
                .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
            tally.worst.truncate(self.worst_runs);
        }
        Ok(())
    }

    fn flush(&mut self) {
        if let Some(p) = self.pending.take() {
            let t = &mut self.variants[p.variant];
            t.runs += 1;
            t.passes += u64::from(p.all_pass);
            match p.threshold {
                Some(Some(k)) => *t.thresholds.entry(k).or_default() += 1,
                Some(None) => t.above_range += 1,
                None => {}
            }
        }
    }

    /// Completes the pending run; call before reading results.
    pub fn finish(&mut self) {
        self.flush();
    }

    /// Runs counted for variant `v`.
    pub fn runs(&self, v: usize) -> u64 {
        self.variants[v].runs
    }

    /// Largest run index + 1 seen.
    pub fn runs_seen(&self) -> u64 {
        self.runs_seen
    }

    /// Largest interval half-width over the variants (adaptive stopping).
    pub fn max_half_width(&self, method: IntervalMethod, confidence: f64) -> f64 {
        self.variants
            .iter()
            .map(|t| {
                let i = interval(method, t.passes, t.runs, confidence);
                0.5 * (i.high - i.low)
            })
            .fold(0.0, f64::max)
    }

    /// The worst runs: (variant, run, scenario, speed margin).
    pub fn worst_runs(&self) -> Vec<(usize, u64, usize, f64)> {
        self.variants
            .iter()
            .enumerate()
            .flat_map(|(v, t)| t.worst.iter().map(move |&(m, r, s)| (v, r, s, m)))
            .collect()
    }
}

fn power_curve(
    thresholds: &BTreeMap<u64, u64>,
    runs: u64,
    range: (f64, f64),
    steps: u32,
    method: IntervalMethod,
    confidence: f64,
    target: f64,
) -> (Vec<Value>, Option<f64>, &'static str) {
    let top = 1u64 << steps;
    // Curve points: 16 evenly spaced grid levels plus every level where the count changes.
    let stride = (top / 16).max(1);
    let mut cumulative = 0u64;
    let mut curve = Vec::new();
    let mut minimum = None;
    let mut at = thresholds.iter().peekable();
    for k in 0..=top {
        while let Some(&(&t, &n)) = at.peek() {
            if t <= k {
                cumulative += n;
                at.next();
            } else {
                break;
            }
        }
        let i = interval(method, cumulative, runs, confidence);
        if minimum.is_none() && runs > 0 && i.low >= target {
            minimum = Some(k);
        }
        if k % stride == 0 || thresholds.contains_key(&k) || minimum == Some(k) {
            curve.push(json!({
                "mcr_kw": grid_power_w(range, steps, k) / 1e3,
                "passes": cumulative,
                "pass_probability": if runs > 0 { cumulative as f64 / runs as f64 } else { f64::NAN },
                "ci_low": i.low,
                "ci_high": i.high,
            }));
        }
        if k >= top {
            break;
        }
    }
    let status = match minimum {
        Some(0) => "at_or_below_range_minimum",
        Some(_) => "found",
        None => "not_reached_in_range",
    };
    (
        curve,
        minimum.map(|k| grid_power_w(range, steps, k) / 1e3),
        status,
    )
}

/// IMO Level 1 and Level 2, and the EEDI and EEXI, of a variant (an `error` entry where a
/// check does not apply).
pub fn imo_checks(variant: &Variant) -> Value {
    let ship = &variant.ship;
    // The engine carries the MCR and any EPL/ShaPoLi, with which the limited power stands in
    // for MCR.
    let level1 = match level1::assess_ship(&variant.particulars, ship.engine.as_ref()) {
        Ok(a) => json!({
            "required_power_kw": a.result.required_power_kw,
            "available_power_kw": a.result.available_power_kw,
            "pass": a.result.pass,
        }),
        Err(e) => json!({"error": e.to_string()}),
    };
    let level2 = match ship.engine.as_ref() {
        Some(engine) => match level2::assess(ship, engine, &Level2Config::default()) {
            Ok(r) => json!({
                "required_power_kw": r.required_power_kw,
                "available_power_kw": r.available_power_kw,
                "pass": r.pass,
                "tp_s": r.tp_s,
                "heading_off_bow_deg": r.heading_off_bow_deg,
                "propeller_rpm": r.propeller_rpm,
            }),
            Err(e) => json!({"error": e.to_string()}),
        },
        None => json!({"error": "no [engine]"}),
    };
    let eedi = match crate::rules::eedi::assess(
        &variant.particulars,
        variant.mcr_w,
        variant.power_limit_fraction,
        crate::rules::eedi::shaft_efficiency(ship),
        |p_d, range| crate::maneuver::calm_water::speed_at_delivered_power_kn(ship, p_d, range),
    ) {
        Ok(a) => serde_json::to_value(a).unwrap_or_else(|e| json!({"error": e.to_string()})),
        Err(e) => json!({"error": e.to_string()}),
    };
    json!({"level1": level1, "level2": level2, "eedi": eedi})
}

/// The IMO checks of every variant (in parallel: Level 2 is a few hundred milliseconds each).
pub fn imo_checks_all(study: &Study) -> Vec<Value> {
    use rayon::prelude::*;
    study.variants.par_iter().map(imo_checks).collect()
}

/// The verdict of a finished tally: the `verdict.json` document; `imo` holds
/// [`imo_checks_all`] of the study.
pub fn verdict(study: &Study, tally: &Tally, runs: u64, imo: &[Value]) -> Value {
    let method = study.sampling.interval;
    let confidence = study.sampling.confidence;
    let target = study
        .power_search
        .as_ref()
        .map(|p| p.target_pass_probability);
    let variants: Vec<Value> = study
        .variants
        .iter()
        .zip(&tally.variants)
        .zip(imo)
        .map(|((v, t), imo)| {
            let limit = v.power_limit_fraction.unwrap_or(1.0).min(1.0);
            let i = interval(method, t.passes, t.runs, confidence);
            let (curve, minimum, min_status) = match (&study.power_search, v.search_range_w) {
                (Some(p), Some(range)) => power_curve(
                    &t.thresholds,
                    t.runs,
                    range,
                    p.steps,
                    method,
                    confidence,
                    p.target_pass_probability,
                ),
                _ => (Vec::new(), None, "no_search"),
            };
            let scenarios: Vec<Value> = study
                .scenarios
                .iter()
                .zip(&t.scenarios)
                .map(|(s, st)| {
                    let i = interval(method, st.passes, st.runs, confidence);
                    let minimum = match (&study.power_search, v.search_range_w) {
                        (Some(p), Some(range)) => power_curve(
                            &st.thresholds,
                            st.runs,
                            range,
                            p.steps,
                            method,
                            confidence,
                            p.target_pass_probability,
                        )
                        .1,
                        _ => None,
                    };
                    json!({
                        "scenario": s.name,
                        "kind": s.templates[0].kind,
                        "runs": st.runs,
                        "passes": st.passes,
                        "pass_probability": ratio(st.passes, st.runs),
                        "ci_low": i.low,
                        "ci_high": i.high,
                        "minimum_power_kw": minimum,
                        "status_counts": st.status,
                        "failed_criteria_counts": st.failed_criteria,
                        "failure_map": st.failure_map.iter().map(|((tp, h), (n, f))| json!({
                            "tp_s": [*tp as f64 * study.output.tp_bin_s, (*tp + 1) as f64 * study.output.tp_bin_s],
                            "initial_weather_on_bow_deg": [(*h as f64 * study.output.heading_bin_rad).to_degrees(), ((*h + 1) as f64 * study.output.heading_bin_rad).to_degrees()],
                            "runs": n,
                            "failures": f,
                        })).collect::<Vec<_>>(),
                    })
                })
                .collect();
            json!({
                "variant": v.name,
                "ship": v.ship.name,
                "ship_file": v.ship_source,
                "mcr_kw": v.mcr_w / 1e3,
                "power_limit_kw": v.power_limit_fraction.map(|f| f * v.mcr_w / 1e3),
                "available_power_kw": limit * v.mcr_w / 1e3,
                "runs": t.runs,
                "passes": t.passes,
                "pass_probability": ratio(t.passes, t.runs),
                "ci_low": i.low,
                "ci_high": i.high,
                "meets_target": target.map(|p| i.low >= p),
                // The search scales MCR with any power limitation kept as the same fraction
                // of it. The minimum power is that MCR; the limited power it implies is given
                // beside it (at low speed the engine is mostly torque-limited, so a power cap
                // alone moves the minimum MCR little).
                "minimum_power_kw": minimum,
                "minimum_power_limited_kw": minimum.map(|m| m * limit),
                "minimum_power_status": min_status,
                "search_range_kw": v.search_range_w.map(|(a, b)| [a / 1e3, b / 1e3]),
                "above_search_range": t.above_range,
                "monotonicity_violations": t.monotonicity_violations,
                "power_curve": curve,
                "scenarios": scenarios,
                "imo": imo,
            })
        })
        .collect();
    json!({
        "study": study.name,
        "description": study.description,
        "weatherly_version": env!("CARGO_PKG_VERSION"),
        "seed": study.seed,
        "input_digest": study.input_digest,
        "runs": runs,
        "design": study.sampling.design,
        "interval": method,
        "confidence": confidence,
        "target_pass_probability": target,
        "pass_rule": "a run passes when every scenario meets every criterion",
        "variants": variants,
    })
}

fn ratio(k: u64, n: u64) -> Option<f64> {
    (n > 0).then(|| k as f64 / n as f64)
}

/// The verdict as Markdown.
pub fn markdown(v: &Value) -> String {
    let mut md = String::new();
    let f = number_cell;
    let _ = writeln!(md, "# Verdict: {}\n", v["study"].as_str().unwrap_or(""));
    if let Some(d) = v["description"].as_str().filter(|d| !d.is_empty()) {
        let _ = writeln!(md, "{d}\n");
    }
    let _ = writeln!(
        md,
        "{} runs per variant ({} design, seed {}); {} intervals at {} confidence. A run passes when every scenario meets every criterion.\n",
        v["runs"],
        v["design"].as_str().unwrap_or(""),
        v["seed"],
        v["interval"].as_str().unwrap_or(""),
        f(&v["confidence"], 3)
    );
    if let Some(t) = v["target_pass_probability"].as_f64() {
        let _ = writeln!(
            md,
            "Minimum power: the lowest MCR whose pass-probability interval's lower bound reaches {t} (a variant's power limit is kept as the same fraction of MCR). It is searched by bisection over MCR for every sea state, with its wave and gust realisation unchanged (common random numbers).\n"
        );
    }
    let _ = writeln!(
        md,
        "| variant | MCR [kW] | power limit [kW] | runs | pass probability | interval | minimum power [kW] | IMO Level 1 | IMO Level 2 |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---|---:|---|---|");
    for var in v["variants"].as_array().into_iter().flatten() {
        let minimum = minimum_power_cell(var);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | [{}, {}] | {} | {} | {} |",
            var["variant"].as_str().unwrap_or(""),
            f(&var["mcr_kw"], 0),
            f(&var["power_limit_kw"], 0),
            var["runs"],
            f(&var["pass_probability"], 3),
            f(&var["ci_low"], 3),
            f(&var["ci_high"], 3),
            minimum,
            imo_cell(&var["imo"]["level1"]),
            imo_cell(&var["imo"]["level2"]),
        );
    }
    for var in v["variants"].as_array().into_iter().flatten() {
        let _ = writeln!(md, "\n## {}\n", var["variant"].as_str().unwrap_or(""));
        let _ = writeln!(
            md,
            "| scenario | runs | pass probability | interval | minimum power [kW] | statuses | failed criteria |"
        );
        let _ = writeln!(md, "|---|---:|---:|---|---:|---|---|");
        for s in var["scenarios"].as_array().into_iter().flatten() {
            let _ = writeln!(
                md,
                "| {} | {} | {} | [{}, {}] | {} | {} | {} |",
                s["scenario"].as_str().unwrap_or(""),
                s["runs"],
                f(&s["pass_probability"], 3),
                f(&s["ci_low"], 3),
                f(&s["ci_high"], 3),
                f(&s["minimum_power_kw"], 0),
                counts_cell(&s["status_counts"]),
                counts_cell(&s["failed_criteria_counts"]),
            );
        }
        let mut worst: Vec<(f64, String)> = Vec::new();
        for s in var["scenarios"].as_array().into_iter().flatten() {
            for c in s["failure_map"].as_array().into_iter().flatten() {
                let (n, k) = (
                    c["runs"].as_f64().unwrap_or(0.0),
                    c["failures"].as_f64().unwrap_or(0.0),
                );
                if k > 0.0 {
                    worst.push((
                        k,
                        format!(
                            "{}: Tp {}–{} s, weather {}–{}° on the bow: {k} of {n} failed",
                            s["scenario"].as_str().unwrap_or(""),
                            f(&c["tp_s"][0], 1),
                            f(&c["tp_s"][1], 1),
                            f(&c["initial_weather_on_bow_deg"][0], 0),
                            f(&c["initial_weather_on_bow_deg"][1], 0),
                        ),
                    ));
                }
            }
        }
        worst.sort_by(|a, b| b.0.total_cmp(&a.0));
        if !worst.is_empty() {
            let _ = writeln!(md, "\nWhere failures concentrate (most first):\n");
            for (_, line) in worst.iter().take(5) {
                let _ = writeln!(md, "- {line}");
            }
        }
        if var["monotonicity_violations"].as_u64().unwrap_or(0) > 0 {
            let _ = writeln!(
                md,
                "\nNote: {} scenario runs pass or fail at the nominal MCR against their bisection threshold (pass is not monotone in MCR there; the minimum power assumes it is).",
                var["monotonicity_violations"]
            );
        }
    }
    md
}

/// A verdict number with `digits` decimals, or "–" when it is missing (null).
pub fn number_cell(v: &Value, digits: usize) -> String {
    v.as_f64()
        .map_or("–".to_string(), |x| format!("{x:.digits$}"))
}

/// An `{name: count}` object as "name count, …".
pub fn counts_cell(v: &Value) -> String {
    v.as_object()
        .map(|m| {
            m.iter()
                .map(|(k, n)| format!("{k} {n}"))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default()
}

/// An IMO Level 1 or Level 2 entry of a variant: "pass (required of available kW)", or why
/// it does not apply.
pub fn imo_cell(x: &Value) -> String {
    if let Some(e) = x["error"].as_str() {
        format!("n/a ({e})")
    } else {
        format!(
            "{} ({} of {} kW)",
            if x["pass"].as_bool() == Some(true) {
                "pass"
            } else {
                "FAIL"
            },
            number_cell(&x["required_power_kw"], 0),
            number_cell(&x["available_power_kw"], 0)
        )
    }
}

/// A variant's minimum power with its status ("≤ x" at the bottom of the range).
pub fn minimum_power_cell(var: &Value) -> String {
    match var["minimum_power_status"].as_str() {
        Some("no_search") => "no search".to_string(),
        Some("not_reached_in_range") => "not reached in range".to_string(),
        Some("at_or_below_range_minimum") => {
            format!("≤ {}", number_cell(&var["minimum_power_kw"], 0))
        }
        _ => number_cell(&var["minimum_power_kw"], 0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::stats::wilson;

    #[test]
    fn minimum_power_is_the_first_grid_level_whose_lower_bound_reaches_the_target() {
        // 100 runs: 10 pass already at the bottom of the range, 80 more from grid level 2,
        // 10 never. Pass probability: 0.10 up to level 1, 0.90 from level 2.
        let thresholds = BTreeMap::from([(0, 10), (2, 80)]);
        let range = (10.0e6, 18.0e6);
        let (curve, minimum, status) = power_curve(
            &thresholds,
            100,
            range,
            2,
            IntervalMethod::Wilson,
            0.95,
            0.8,
        );
        // Wilson 95 % for 90/100 is [0.8256, 0.9448]: reaches 0.8 at level 2 = 14 MW.
        assert!((wilson(90, 100, 0.95).low - 0.8256).abs() < 1e-3);
        assert_eq!(status, "found");
        assert_eq!(minimum, Some(14_000.0));
        let p: Vec<f64> = curve
            .iter()
            .map(|c| c["pass_probability"].as_f64().unwrap())
            .collect();
        assert_eq!(p, vec![0.1, 0.1, 0.9, 0.9, 0.9]);
        // A target the interval cannot reach with 100 runs.
        let (_, minimum, status) = power_curve(
            &thresholds,
            100,
            range,
            2,
            IntervalMethod::Wilson,
            0.95,
            0.95,
        );
        assert_eq!((minimum, status), (None, "not_reached_in_range"));
        // Everything passes at the bottom.
        let (_, minimum, status) = power_curve(
            &BTreeMap::from([(0, 100)]),
            100,
            range,
            2,
            IntervalMethod::ClopperPearson,
            0.95,
            0.9,
        );
        assert_eq!(
            (minimum, status),
            (Some(10_000.0), "at_or_below_range_minimum")
        );
    }

    fn row(run: u64, variant: &str, scenario: &str, pass: bool, min_mcr_kw: f64) -> RowSummary {
        RowSummary {
            run_index: run,
            variant: variant.to_string(),
            scenario: scenario.to_string(),
            nominal: true,
            status: "ok".to_string(),
            pass,
            failed_criteria: if pass {
                String::new()
            } else {
                "speed".to_string()
            },
            tp_s: 10.5,
            initial_on_bow_rad: 1.6,
            margin_speed_mps: if pass { 0.5 } else { -0.5 },
            min_passing_mcr_kw: min_mcr_kw,
        }
    }

    #[test]
    fn a_run_passes_when_every_scenario_passes_and_needs_the_larger_threshold() {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/nightly.toml"))
                .unwrap();
        let study = crate::study::resolve::resolve_text(
            &text,
            std::path::Path::new("nightly.toml"),
            &crate::study::resolve::FileSource::Disk(
                concat!(env!("CARGO_MANIFEST_DIR"), "/studies").into(),
            ),
        )
        .unwrap();
        let range = study.variants[0].search_range_w.unwrap();
        let steps = study.power_search.as_ref().unwrap().steps;
        let kw = |k: u64| grid_power_w(range, steps, k) / 1e3;
        let mut t = Tally::new(&study);
        // Run 0: both pass (thresholds levels 2 and 5); run 1: advance fails (above range).
        for r in [
            row(0, "installed", "escape", true, kw(2)),
            row(0, "installed", "advance", true, kw(5)),
            row(1, "installed", "escape", true, kw(1)),
            row(1, "installed", "advance", false, f64::INFINITY),
        ] {
            t.add(&r).unwrap();
        }
        t.finish();
        let v = &t.variants[0];
        assert_eq!((v.runs, v.passes), (2, 1));
        assert_eq!(v.thresholds, BTreeMap::from([(5, 1)]));
        assert_eq!(v.above_range, 1);
        assert_eq!(v.scenarios[1].failed_criteria.get("speed"), Some(&1));
        // Nominal MCR 29 MW is grid level 6 of 8 (0.25 + 0.125 k): run 0 passes there, consistent.
        assert_eq!(v.monotonicity_violations, 0);
        assert!(t.add(&row(2, "nonexistent", "escape", true, 1.0)).is_err());
    }
}
