//! What a study can deliver, known before it runs: whether its number of runs can bound the
//! quantile its power search asks for, the resolution of that search, and what the runs will
//! cost in time (from one simulation measured on this machine, in this build).
//!
//! The one-sided upper bound of the p-quantile at confidence c exists only from
//! n ≥ ln(1 − c)/ln p runs (David & Nagaraja, *Order Statistics*, 3rd ed., 2003, §7.1): for
//! p = 0.9 and c = 0.95, 29 runs. A study with fewer still runs (small test studies must), and
//! its verdict says `not_reachable_with_runs`; `study check` and `study run` warn first.

use std::time::{Duration, Instant};

use super::evaluate::{run_scenario, weather_of};
use super::quantile::min_runs_for_upper_bound;
use super::resolve::Study;

/// Whether a study's run count can bound the quantile of its power search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuantileFeasibility {
    /// The target quantile p (`power_search.target_pass_probability`) [-].
    pub quantile: f64,
    /// The confidence of the bound (`sampling.confidence`) [-].
    pub confidence: f64,
    /// The study's (largest) number of runs; in a `worst_case` study the replicates of one
    /// cell, over which each cell's quantile is taken.
    pub max_runs: u64,
    /// The smallest number of runs for which the one-sided bound exists.
    pub min_runs: Option<u64>,
    /// Whether the quantile is a `worst_case` cell's, over its replicates.
    pub per_cell: bool,
    /// Whether the run count is the command line's (`--runs`), not the file's `sampling.runs`.
    pub runs_from_flag: bool,
}

impl QuantileFeasibility {
    /// Whether the study's (largest) run count reaches the runs needed.
    pub fn enough(&self) -> bool {
        self.min_runs.is_some_and(|n| self.max_runs >= n)
    }

    /// "at least 29 runs bound the 0.9-quantile at 95 %".
    pub fn needed(&self) -> String {
        format!(
            "at least {} {} bound the {}-quantile of the {} at {} (one-sided)",
            self.min_runs.map_or("–".to_string(), |n| n.to_string()),
            if self.per_cell {
                "replicates per cell"
            } else {
                "runs"
            },
            crate::config::format::number(self.quantile),
            if self.per_cell {
                "thresholds of a cell"
            } else {
                "per-run thresholds"
            },
            percent(self.confidence)
        )
    }

    /// The warning to print when the study cannot bound its quantile, naming the key, the
    /// value and what is needed; None when it can.
    pub fn warning(&self) -> Option<String> {
        if self.enough() {
            return None;
        }
        let (key, what) = if self.per_cell {
            ("assessment.replicates", "replicates")
        } else if self.runs_from_flag {
            ("--runs", "runs")
        } else {
            ("sampling.runs", "runs")
        };
        Some(format!(
            "warning: `{key}` = {}: {}, so the minimum power will be reported as \"too few runs\" (not_reachable_with_runs), not as a power; give {what} ≥ {} for a bound",
            self.max_runs,
            self.needed(),
            self.min_runs.map_or("–".to_string(), |n| n.to_string()),
        ))
    }
}

/// Warnings of a study whose integration settings leave the conditions under which its drift
/// update keeps the 0.1 %-of-distance accuracy measured for it (1-h KVLCC2 storm escapes against
/// per-evaluation drift at rtol 1e-9, `tests/drift_coefficient_hold.rs`), naming the keys:
/// - `per_step` (the default) under an autopilot that samples more slowly than the scenarios'
///   1-s steps: the run grows sensitive, and the hold's small bias grows with it (10-s samples:
///   0.5 % in the beam storm; `per_evaluation` 0.035 %);
/// - `interpolated_in_time` at an rtol above 1e-6, whose nodes then lie a whole 1-s step apart
///   (rtol 1e-5: 0.21 % in the beam storm at T_p 7 s).
///
/// The study still runs as written.
pub fn accuracy_warnings(study: &Study) -> Vec<String> {
    use crate::physics::waves::{DriftCoefficientUpdate, WaveDriftMode};
    let environment = &study.environment;
    if environment.drift != WaveDriftMode::Newman {
        return Vec::new();
    }
    let mut warnings = Vec::new();
    for (i, scenario) in study.scenarios.iter().enumerate() {
        match environment.drift_coefficients {
            DriftCoefficientUpdate::PerStep => {
                let sample_s = scenario
                    .templates
                    .iter()
                    .map(|t| t.autopilot.sample_s)
                    .fold(0.0, f64::max);
                if sample_s > crate::scenario::SCENARIO_MAX_STEP_S {
                    warnings.push(format!(
                        "warning: `scenarios[{i}].autopilot.sample_s` = {} s with `environment.drift_coefficients` = \"per_step\" (the default): under an autopilot slower than 1 s the held drift errs more (measured on a 1-h storm escape at 10-s samples: 0.5 % of the distance run, against 0.035 % with \"per_evaluation\"); set `environment.drift_coefficients = \"per_evaluation\"` or `sample_s` ≤ 1",
                        crate::config::format::number(sample_s)
                    ));
                }
            }
            DriftCoefficientUpdate::InterpolatedInTime => {
                let rtol = scenario
                    .templates
                    .iter()
                    .filter_map(|t| t.integrator.adaptive_parts().map(|(_, rtol, _)| rtol))
                    .fold(0.0, f64::max);
                if rtol > INTERPOLATED_DRIFT_MAX_RTOL {
                    warnings.push(format!(
                        "warning: `scenarios[{i}].rtol` = {} with `environment.drift_coefficients` = \"interpolated_in_time\": its accuracy is measured at rtol ≤ 1e-6 (at 1e-5 a 1-h storm escape ended 0.21 % of its distance run off, against the 0.1 % budget); set `rtol = 1e-6`",
                        crate::config::format::number(rtol)
                    ));
                }
            }
            DriftCoefficientUpdate::PerEvaluation => {}
        }
    }
    warnings
}

/// The largest rtol at which `drift_coefficients = "interpolated_in_time"` was measured to keep
/// the escapes within their budget (see [`accuracy_warnings`]).
const INTERPOLATED_DRIFT_MAX_RTOL: f64 = 1e-6;

/// A confidence as a percentage: 0.95 → "95 %", 0.999 → "99.9 %".
pub fn percent(confidence: f64) -> String {
    format!(
        "{} %",
        crate::config::format::number((confidence * 1e6).round() / 1e4)
    )
}

/// The feasibility of the study's quantile (None without a power search): the target
/// quantile over the runs, or in a `worst_case` study the cell quantile over a cell's
/// replicates.
pub fn quantile_feasibility(study: &Study) -> Option<QuantileFeasibility> {
    let p = study.power_search.as_ref()?;
    let confidence = study.sampling.confidence;
    let (quantile, max_runs, per_cell) = match &study.assessment.case_matrix {
        Some(m) => (m.cell_quantile, m.replicates, true),
        None => (p.target_pass_probability, study.sampling.runs.max(), false),
    };
    Some(QuantileFeasibility {
        quantile,
        confidence,
        max_runs,
        min_runs: min_runs_for_upper_bound(quantile, confidence),
        per_cell,
        runs_from_flag: study.overrides.runs.is_some(),
    })
}

/// The rule that gives the study's minimum MCR, in words (None without a power search).
pub fn minimum_rule(study: &Study) -> Option<String> {
    let p = study.power_search.as_ref()?;
    Some(match &study.assessment.case_matrix {
        Some(m) => format!(
            "worst case: the minimum MCR is the largest over {} cells of the {}-quantile of each cell's {} replicate thresholds",
            m.cells(),
            crate::config::format::number(m.cell_quantile),
            m.replicates
        ),
        None => format!(
            "minimum MCR: the {}-quantile of the per-run thresholds, bounded one-sided at {}",
            crate::config::format::number(p.target_pass_probability),
            percent(study.sampling.confidence)
        ),
    })
}

/// The bisection steps of the MCR search (None without a power search).
pub fn search_steps(study: &Study) -> Option<u32> {
    study.power_search.as_ref().map(|p| p.steps)
}

/// The bisection grid of each variant [kW]: (variant name, grid step), for variants with a
/// search range.
pub fn grids_kw(study: &Study) -> Vec<(String, f64)> {
    let Some(p) = study.power_search.as_ref() else {
        return Vec::new();
    };
    study
        .variants
        .iter()
        .filter_map(|v| {
            let (lo, hi) = v.search_range_w?;
            Some((v.name.clone(), (hi - lo) / (1u64 << p.steps) as f64 / 1e3))
        })
        .collect()
}

/// The expected cost of a study from one measured simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredCost {
    /// Wall time of the measured simulation (run 0, first variant, first scenario, at the
    /// nominal MCR).
    pub measured: Duration,
    /// Simulated time of the measured simulation (the scenario's duration) [s].
    pub measured_simulated_s: f64,
    /// Simulations of the whole study (at most, with a power search).
    pub simulations: u64,
    /// Simulated time of the whole study [s] (at most, with a power search).
    pub simulated_s: f64,
}

impl MeasuredCost {
    /// Expected CPU time of the study [s]: the measured cost per simulated second times the
    /// study's simulated time (for scenarios of one duration, simulations × measured cost).
    pub fn cpu_s(&self) -> f64 {
        if self.measured_simulated_s > 0.0 {
            self.measured.as_secs_f64() / self.measured_simulated_s * self.simulated_s
        } else {
            self.measured.as_secs_f64() * self.simulations as f64
        }
    }

    /// Expected wall time on `threads` worker threads [s] (the runs are independent).
    pub fn wall_s(&self, threads: usize) -> f64 {
        self.cpu_s() / threads.max(1) as f64
    }

    /// One line for `study check`.
    pub fn describe(&self, threads: usize) -> String {
        format!(
            "expected cost: about {} CPU time, {} wall time on {threads} thread(s), for at most {} simulations (an estimate from one measured simulation of {:.0} s simulated in {}, in this build; the IMO checks and time series come on top)",
            duration(self.cpu_s()),
            duration(self.wall_s(threads)),
            self.simulations,
            self.measured_simulated_s,
            duration(self.measured.as_secs_f64())
        )
    }
}

/// A duration in the unit that reads best.
fn duration(s: f64) -> String {
    if s < 1.0 {
        format!("{:.0} ms", s * 1e3)
    } else if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// Measures one simulation: run 0 of the first variant in the first scenario at its nominal
/// MCR, as the runner simulates it (its weather realisation built first, not timed). Err with
/// the reason when that run cannot be set up.
pub fn measure(study: &Study) -> Result<MeasuredCost, String> {
    let (Some(variant), Some(scenario)) = (study.variants.first(), study.scenarios.first()) else {
        return Err("the study has no variant or no scenario".to_string());
    };
    let template = &scenario.templates[0];
    let point = study.sampling.sampler.point(0);
    let start = scenario.draw(0, &point);
    let (sea, weather) = weather_of(study, &point, variant, 0, template.duration_s);
    let weather = weather.map_err(|e| e.to_string())?;
    let began = Instant::now();
    run_scenario(&variant.ship, &weather, &sea, start, template).map_err(|e| e.to_string())?;
    let measured = began.elapsed();
    let cost = study.cost();
    Ok(MeasuredCost {
        measured,
        measured_simulated_s: template.duration_s,
        simulations: cost.simulations,
        simulated_s: cost.simulated_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_study_below_the_runs_that_bound_its_quantile_is_told_so() {
        let f = |max_runs| QuantileFeasibility {
            quantile: 0.9,
            confidence: 0.95,
            max_runs,
            min_runs: min_runs_for_upper_bound(0.9, 0.95),
            per_cell: false,
            runs_from_flag: false,
        };
        let w = f(16).warning().unwrap();
        assert!(
            w.contains("`sampling.runs` = 16")
                && w.contains("at least 29 runs")
                && w.contains("0.9-quantile")
                && w.contains("95 %"),
            "{w}"
        );
        assert!(f(29).warning().is_none() && f(64).enough());
        // Runs given by `--runs` are named so.
        let flagged = QuantileFeasibility {
            runs_from_flag: true,
            ..f(16)
        };
        let w = flagged.warning().unwrap();
        assert!(
            w.contains("`--runs` = 16") && w.contains("runs ≥ 29"),
            "{w}"
        );
        // A worst_case cell's median over its replicates: 5 are needed at 95 %.
        let cell = QuantileFeasibility {
            quantile: 0.5,
            confidence: 0.95,
            max_runs: 3,
            min_runs: min_runs_for_upper_bound(0.5, 0.95),
            per_cell: true,
            runs_from_flag: false,
        };
        let w = cell.warning().unwrap();
        assert!(
            w.contains("`assessment.replicates` = 3")
                && w.contains("at least 5 replicates per cell")
                && w.contains("thresholds of a cell"),
            "{w}"
        );
        assert_eq!(percent(0.999), "99.9 %");
        assert_eq!(percent(0.95), "95 %");
    }

    #[test]
    fn a_study_outside_its_drift_updates_measured_accuracy_is_told_so() {
        let studies = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies");
        let text = std::fs::read_to_string(studies.join("escape-storm-kvlcc2.toml")).unwrap();
        let warnings = |edits: &[(&str, &str)]| {
            let mut t = text.clone();
            for (from, to) in edits {
                assert!(t.contains(from), "{from}");
                t = t.replacen(from, to, 1);
            }
            let source = crate::study::resolve::FileSource::Disk(studies.clone());
            let study =
                crate::study::resolve::resolve_text(&t, std::path::Path::new("s.toml"), &source)
                    .unwrap();
            accuracy_warnings(&study)
        };
        let slow = (
            "[scenarios.criteria]",
            "[scenarios.autopilot]\nsample_s = 3.0\n[scenarios.criteria]",
        );
        let interpolated = (
            "gust = \"npd\"",
            "gust = \"npd\"\ndrift_coefficients = \"interpolated_in_time\"",
        );
        let per_evaluation = (
            "gust = \"npd\"",
            "gust = \"npd\"\ndrift_coefficients = \"per_evaluation\"",
        );
        let fine_rtol = ("duration_s = 2400.0", "duration_s = 2400.0\nrtol = 1e-6");
        // The shipped study: the default update, 1-s samples, the scenarios' rtol.
        assert_eq!(warnings(&[]), Vec::<String>::new());
        // One warning, which names every one of `parts`.
        let one_naming = |w: Vec<String>, parts: &[&str]| {
            assert_eq!(w.len(), 1, "{w:?}");
            assert!(parts.iter().all(|p| w[0].contains(p)), "{}", w[0]);
        };
        one_naming(
            warnings(&[slow]),
            &[
                "`scenarios[0].autopilot.sample_s` = 3 s",
                "\"per_step\"",
                "set `environment.drift_coefficients = \"per_evaluation\"`",
            ],
        );
        assert_eq!(warnings(&[slow, per_evaluation]), Vec::<String>::new());
        one_naming(
            warnings(&[interpolated]),
            &[
                "`scenarios[0].rtol` = 1e-5",
                "\"interpolated_in_time\"",
                "set `rtol = 1e-6`",
            ],
        );
        assert_eq!(warnings(&[interpolated, fine_rtol]), Vec::<String>::new());
    }
}
