//! `verdict.json` as types: what [`super::verdict`] writes and what the report, the diff and
//! the command line read, so that a renamed or missing key is a compile error on the writing
//! side and an error naming the file on the reading side, never a silent "" or NaN.
//!
//! JSON has no NaN or infinity: serde_json writes a non-finite number as `null`. Plain `f64`
//! fields therefore read `null` back as NaN ([`nan_if_null`]); the renderers show a
//! non-finite number as "–", as they show a missing one.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::math::nan_if_null;
use crate::rules::eedi::EediAssessment;
use crate::scenario::ScenarioKind;
use crate::study::sampling::Design;
use crate::study::stats::IntervalMethod;

/// The file name of the verdict inside a study's output folder.
pub const VERDICT_FILE: &str = "verdict.json";

/// The verdict of a finished study (`verdict.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// Study name.
    pub study: String,
    /// The study file's description ("" when it has none).
    pub description: String,
    /// Version of weatherly that wrote the verdict.
    pub weatherly_version: String,
    /// Master seed of the random streams.
    pub seed: u64,
    /// Digest of the resolved inputs (study, ship and environment files).
    pub input_digest: String,
    /// Runs per variant counted in the verdict.
    pub runs: u64,
    /// Sampling design.
    pub design: Design,
    /// Binomial interval method.
    pub interval: IntervalMethod,
    /// Confidence level of the intervals [-].
    #[serde(deserialize_with = "nan_if_null")]
    pub confidence: f64,
    /// Target pass probability of the minimum-power search [-] (none without a search).
    pub target_pass_probability: Option<f64>,
    /// The pass rule in words.
    pub pass_rule: String,
    /// One entry per design variant, in study order.
    pub variants: Vec<VariantVerdict>,
}

/// Why a variant's minimum power is what it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MinimumPowerStatus {
    /// The lowest grid MCR whose interval's lower bound reaches the target.
    Found,
    /// Already the bottom of the search range reaches the target: the minimum is at most that.
    AtOrBelowRangeMinimum,
    /// No MCR of the search range reaches the target.
    NotReachedInRange,
    /// The study has no power search (or the variant no search range).
    NoSearch,
}

/// The verdict of one design variant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantVerdict {
    /// Variant name.
    pub variant: String,
    /// Ship name.
    pub ship: String,
    /// Ship file, as the study names it.
    pub ship_file: String,
    /// Nominal MCR [kW].
    #[serde(deserialize_with = "nan_if_null")]
    pub mcr_kw: f64,
    /// EPL/ShaPoLi power limit [kW], if any.
    pub power_limit_kw: Option<f64>,
    /// Power available at nominal MCR: the limit where there is one, else MCR [kW].
    #[serde(deserialize_with = "nan_if_null")]
    pub available_power_kw: f64,
    /// Runs counted.
    pub runs: u64,
    /// Runs that pass every scenario.
    pub passes: u64,
    /// passes / runs (none without runs).
    pub pass_probability: Option<f64>,
    /// Lower bound of the pass probability's interval [-].
    #[serde(deserialize_with = "nan_if_null")]
    pub ci_low: f64,
    /// Upper bound [-].
    #[serde(deserialize_with = "nan_if_null")]
    pub ci_high: f64,
    /// Whether the interval's lower bound reaches the target (none without a target).
    pub meets_target: Option<bool>,
    /// Minimum MCR [kW] (see `minimum_power_status`).
    pub minimum_power_kw: Option<f64>,
    /// The limited power that minimum MCR implies (the limit kept as the same fraction) [kW].
    pub minimum_power_limited_kw: Option<f64>,
    /// What the minimum power means.
    pub minimum_power_status: MinimumPowerStatus,
    /// MCR range of the search [kW].
    pub search_range_kw: Option<[f64; 2]>,
    /// Runs that pass at no MCR of the search range.
    pub above_search_range: u64,
    /// Scenario runs whose nominal result contradicts their bisection threshold.
    pub monotonicity_violations: u64,
    /// Pass probability against MCR (empty without a search).
    pub power_curve: Vec<PowerCurvePoint>,
    /// One entry per scenario, in study order.
    pub scenarios: Vec<ScenarioVerdict>,
    /// The IMO checks of the variant.
    pub imo: ImoChecks,
}

/// One point of a variant's pass probability against MCR.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PowerCurvePoint {
    /// Grid MCR [kW].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) mcr_kw: f64,
    /// Runs passing at this MCR.
    pub(crate) passes: u64,
    /// passes / runs [-] (NaN, written null, without runs).
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) pass_probability: f64,
    /// Lower bound of its interval [-].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) ci_low: f64,
    /// Upper bound [-].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) ci_high: f64,
}

/// The verdict of one scenario of a variant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioVerdict {
    /// Scenario name.
    pub(crate) scenario: String,
    /// Scenario kind.
    pub(crate) kind: ScenarioKind,
    /// Runs counted.
    pub(crate) runs: u64,
    /// Runs passing.
    pub(crate) passes: u64,
    /// passes / runs (none without runs).
    pub(crate) pass_probability: Option<f64>,
    /// Lower bound of the interval [-].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) ci_low: f64,
    /// Upper bound [-].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) ci_high: f64,
    /// Minimum MCR for this scenario alone [kW].
    pub(crate) minimum_power_kw: Option<f64>,
    /// Runs by status (`ok`, `diverged`, `failed`).
    pub(crate) status_counts: BTreeMap<String, u64>,
    /// Runs by failed criterion.
    pub(crate) failed_criteria_counts: BTreeMap<String, u64>,
    /// Failures by peak period and initial weather on the bow.
    pub(crate) failure_map: Vec<FailureCell>,
}

/// One cell of a scenario's failure map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailureCell {
    /// Peak-period bin [s]: lower and upper edge.
    pub(crate) tp_s: [f64; 2],
    /// Initial weather-on-bow bin [deg]: lower and upper edge.
    pub(crate) initial_weather_on_bow_deg: [f64; 2],
    /// Runs in the cell.
    pub(crate) runs: u64,
    /// Failed runs in the cell.
    pub(crate) failures: u64,
}

/// An IMO check: its result, or why it does not apply (written `{"error": "..."}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ImoEntry<T> {
    /// The check does not apply or could not be made.
    NotAssessed {
        /// Why.
        error: String,
    },
    /// The result.
    Assessed(T),
}

impl<T> ImoEntry<T> {
    /// The result, if assessed.
    pub(crate) fn assessed(&self) -> Option<&T> {
        match self {
            ImoEntry::Assessed(t) => Some(t),
            ImoEntry::NotAssessed { .. } => None,
        }
    }
}

/// The IMO checks of a variant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImoChecks {
    /// Minimum power lines (MEPC.232(65) as amended).
    pub level1: ImoEntry<Level1Entry>,
    /// Simplified assessment (MEPC.1/Circ.850/Rev.3 Level 2).
    pub level2: ImoEntry<Level2Entry>,
    /// EEDI (MARPOL Annex VI reg. 24) and EEXI (reg. 25).
    pub eedi: ImoEntry<EediAssessment>,
}

/// IMO Level 1: the minimum power line against the available power.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Level1Entry {
    /// Minimum power line value [kW].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) required_power_kw: f64,
    /// Available power (the limited power with an EPL) [kW].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) available_power_kw: f64,
    /// available ≥ required.
    pub(crate) pass: bool,
}

/// IMO Level 2: the governing case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Level2Entry {
    /// Required brake power [kW].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) required_power_kw: f64,
    /// Available brake power at the required speed [kW].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) available_power_kw: f64,
    /// Required ≤ available in every case.
    pub(crate) pass: bool,
    /// Governing peak period [s].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) tp_s: f64,
    /// Governing off-bow angle [deg].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) heading_off_bow_deg: f64,
    /// Propeller speed at the governing case [rpm].
    #[serde(deserialize_with = "nan_if_null")]
    pub(crate) propeller_rpm: f64,
}

/// A verdict that cannot be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VerdictError {
    /// The file cannot be read.
    #[error("cannot read `{path}`: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a verdict (of this version).
    #[error("`{path}` is not a verdict this version of weatherly reads: {source}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// Why.
        source: serde_json::Error,
    },
    /// The verdict cannot be written as JSON.
    #[error("cannot write the verdict as JSON: {0}")]
    Write(serde_json::Error),
}

/// Reads `verdict.json` of the study output folder `out`.
pub fn read(out: &Path) -> Result<Verdict, VerdictError> {
    let path = out.join(VERDICT_FILE);
    let text = std::fs::read_to_string(&path).map_err(|source| VerdictError::Read {
        path: path.clone(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|source| VerdictError::Parse { path, source })
}

impl Verdict {
    /// The verdict as `verdict.json` text: pretty-printed, keys sorted at every level (the
    /// order of every verdict.json so far, which was written from a sorted JSON map).
    pub fn to_json(&self) -> Result<String, VerdictError> {
        serde_json::to_value(self)
            .and_then(|v| serde_json::to_string_pretty(&v))
            .map_err(VerdictError::Write)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn imo_entries_are_a_result_or_an_error_object() {
        let error: ImoEntry<Level1Entry> = ImoEntry::NotAssessed {
            error: "no [engine]".to_string(),
        };
        let text = serde_json::to_string(&error).unwrap();
        assert_eq!(text, r#"{"error":"no [engine]"}"#);
        assert_eq!(
            serde_json::from_str::<ImoEntry<Level1Entry>>(&text).unwrap(),
            error
        );
        let result = ImoEntry::Assessed(Level1Entry {
            required_power_kw: 25_520.0,
            available_power_kw: 29_000.0,
            pass: true,
        });
        let text = serde_json::to_string(&result).unwrap();
        assert_eq!(
            text,
            r#"{"required_power_kw":25520.0,"available_power_kw":29000.0,"pass":true}"#
        );
        assert_eq!(
            serde_json::from_str::<ImoEntry<Level1Entry>>(&text).unwrap(),
            result
        );
    }

    #[test]
    fn non_finite_numbers_are_written_null_and_read_back_as_nan() {
        let p = PowerCurvePoint {
            mcr_kw: 10_000.0,
            passes: 0,
            pass_probability: f64::NAN,
            ci_low: 0.0,
            ci_high: 1.0,
        };
        let text = serde_json::to_string(&p).unwrap();
        assert!(text.contains(r#""pass_probability":null"#), "{text}");
        let back: PowerCurvePoint = serde_json::from_str(&text).unwrap();
        assert!(back.pass_probability.is_nan() && back.ci_high == 1.0);
    }

    #[test]
    fn a_verdict_with_a_missing_key_is_an_error_naming_the_file() {
        let dir = std::env::temp_dir().join(format!("weatherly-verdict-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(VERDICT_FILE), r#"{"variants": []}"#).unwrap();
        let e = read(&dir).unwrap_err();
        assert!(matches!(e, VerdictError::Parse { .. }), "{e}");
        assert!(e.to_string().contains("verdict.json"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
        let e = read(&dir).unwrap_err();
        assert!(matches!(e, VerdictError::Read { .. }), "{e}");
    }
}
