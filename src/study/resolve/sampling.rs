//! `[sampling]` and `[output]`: the run count, the design, the intervals and the extra outputs.

use super::{
    DEFAULT_WORST_RUNS, ENVIRONMENT_DIMENSIONS, FileError, OutputPlan, RunCount,
    SCENARIO_DIMENSIONS, SamplingPlan,
};
use crate::config::Check;
use crate::config::vocabulary::Word;
use crate::study::raw::RawStudy;
use crate::study::sampling::{Design, Sampler};
use crate::study::stats::IntervalMethod;

pub(super) fn resolve_sampling(
    raw: &RawStudy,
    ctx: &Check,
    scenarios: usize,
) -> Result<SamplingPlan, FileError> {
    let s = &raw.sampling;
    let runs = match &s.runs {
        toml::Value::Integer(n) if *n >= 1 && *n <= 100_000_000 => RunCount::Fixed(*n as u64),
        toml::Value::Integer(n) => {
            return Err(ctx.invalid("sampling.runs", n, "must be in [1, 100000000]"));
        }
        toml::Value::Table(t) => {
            let get = |k: &str| -> Result<&toml::Value, FileError> {
                t.get(k).ok_or_else(|| {
                    ctx.invalid(
                        &format!("sampling.runs.{k}"),
                        "(missing)",
                        "adaptive runs need min, max and half_width",
                    )
                })
            };
            if let Some(k) = t
                .keys()
                .find(|k| !matches!(k.as_str(), "min" | "max" | "half_width"))
            {
                return Err(ctx.invalid(
                    &format!("sampling.runs.{k}"),
                    "(given)",
                    "unknown key: allowed are min, max, half_width",
                ));
            }
            let int = |k: &str| -> Result<u64, FileError> {
                match get(k)? {
                    toml::Value::Integer(n) if *n >= 1 && *n <= 100_000_000 => Ok(*n as u64),
                    v => Err(ctx.invalid(
                        &format!("sampling.runs.{k}"),
                        v,
                        "an integer in [1, 100000000]",
                    )),
                }
            };
            let min = int("min")?;
            let max = int("max")?;
            if min > max {
                return Err(ctx.invalid(
                    "sampling.runs.min",
                    min,
                    format!("must not exceed max = {max}"),
                ));
            }
            let half_width = match get("half_width")? {
                toml::Value::Float(h) => *h,
                toml::Value::Integer(h) => *h as f64,
                v => {
                    return Err(ctx.invalid("sampling.runs.half_width", v, "a number in (0, 0.5]"));
                }
            };
            if !(half_width > 0.0 && half_width <= 0.5) {
                return Err(ctx.invalid(
                    "sampling.runs.half_width",
                    half_width,
                    "must be in (0, 0.5]",
                ));
            }
            RunCount::Adaptive {
                min,
                max,
                half_width,
            }
        }
        v => {
            return Err(ctx.invalid(
                "sampling.runs",
                v,
                "a number of runs, or { min = .., max = .., half_width = .. } for adaptive stopping",
            ));
        }
    };
    if s.design == Design::LatinHypercube && matches!(runs, RunCount::Adaptive { .. }) {
        return Err(ctx.invalid(
            "sampling.runs",
            "adaptive",
            "a Latin hypercube is stratified for a fixed number of runs: give runs = N, or use sobol or monte_carlo",
        ));
    }
    let confidence = ctx.within(
        "sampling.confidence",
        s.confidence.unwrap_or(0.95),
        0.5,
        0.999_999,
    )?;
    let runs_per_part = s.runs_per_part.unwrap_or(32);
    if !(1..=100_000).contains(&runs_per_part) {
        return Err(ctx.invalid(
            "sampling.runs_per_part",
            runs_per_part,
            "must be in [1, 100000]",
        ));
    }
    let dimensions = ENVIRONMENT_DIMENSIONS + SCENARIO_DIMENSIONS * scenarios;
    let sampler = Sampler::new(s.design, raw.seed, dimensions, runs.max()).map_err(|e| {
        ctx.invalid(
            "sampling.design",
            format!("\"{}\"", s.design.word()),
            format!("{e} ({scenarios} scenarios need {dimensions} dimensions)"),
        )
    })?;
    Ok(SamplingPlan {
        design: s.design,
        runs,
        confidence,
        interval: s.interval.unwrap_or(IntervalMethod::Wilson),
        runs_per_part,
        sampler,
    })
}

pub(super) fn resolve_output(
    raw: &RawStudy,
    ctx: &Check,
    max_runs: u64,
) -> Result<OutputPlan, FileError> {
    let o = &raw.output;
    let worst_runs = o.worst_runs.unwrap_or(DEFAULT_WORST_RUNS);
    if worst_runs > 100 {
        return Err(ctx.invalid("output.worst_runs", worst_runs, "must be in [0, 100]"));
    }
    if let Some(r) = o.timeseries_runs.iter().find(|r| **r >= max_runs) {
        return Err(ctx.invalid(
            "output.timeseries_runs",
            r,
            format!("run indices run from 0 to {}", max_runs - 1),
        ));
    }
    Ok(OutputPlan {
        worst_runs,
        timeseries_runs: o.timeseries_runs.clone(),
        timeseries_step_s: ctx.within(
            "output.timeseries_step_s",
            o.timeseries_step_s.unwrap_or(1.0),
            0.01,
            600.0,
        )?,
        tp_bin_s: ctx.within("output.tp_bin_s", o.tp_bin_s.unwrap_or(1.0), 0.01, 100.0)?,
        heading_bin_rad: ctx
            .within(
                "output.heading_bin_deg",
                o.heading_bin_deg.unwrap_or(30.0),
                1.0,
                360.0,
            )?
            .to_radians(),
    })
}

impl Word for Design {
    const ALL: &'static [Self] = &[Design::MonteCarlo, Design::LatinHypercube, Design::Sobol];
}

impl Word for IntervalMethod {
    const ALL: &'static [Self] = &[IntervalMethod::Wilson, IntervalMethod::ClopperPearson];
}
