//! The study file as written (TOML), before validation. Every key is documented in
//! `studies/README.md`; units are in the key names (`_m`, `_s`, `_kn`, `_deg`, `_kw`).
//! [`super::resolve`] turns it into the validated SI [`super::resolve::Study`]. Words of closed
//! choices stay strings here and are read with [`crate::config::Check::word`], so that an
//! unknown word is reported with its dotted key (`scenarios[1].kind`), which the TOML parser
//! cannot name inside arrays of tables.

use serde::Deserialize;

use super::distribution::Distribution;
use super::sampling::Design;
use super::stats::IntervalMethod;

/// The whole study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStudy {
    /// Study name (the output folder under `reports/`); default: the file stem.
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Seed of every random stream.
    pub seed: u64,
    /// Default ship file of the variants, relative to the study file.
    pub ship: Option<String>,
    /// Design variants; default: one variant `baseline` of `ship`.
    #[serde(default)]
    pub variants: Vec<RawVariant>,
    /// The environment model.
    pub environment: RawEnvironment,
    /// Scenarios run in every sea state.
    pub scenarios: Vec<RawScenario>,
    /// How sea states are sampled and how many.
    pub sampling: RawSampling,
    /// The minimum-power search.
    pub power_search: Option<RawPowerSearch>,
    /// Extra outputs.
    #[serde(default)]
    pub output: RawOutput,
}

/// `[[variants]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVariant {
    /// Name (unique).
    pub name: String,
    /// Ship file, relative to the study file; default: the study's `ship`.
    pub ship: Option<String>,
    /// Shorthand for `overrides.engine.mcr_kw`.
    pub mcr_kw: Option<f64>,
    /// Shorthand for `overrides.engine.power_limit_kw` (EPL / ShaPoLi).
    pub power_limit_kw: Option<f64>,
    /// Shorthand for `overrides.engine.rated_rpm`.
    pub rated_rpm: Option<f64>,
    /// Shorthand for `overrides.rudder.area_m2`.
    pub rudder_area_m2: Option<f64>,
    /// Any ship-file keys, merged into the ship file (tables merge, values replace) before
    /// it is validated.
    #[serde(default)]
    pub overrides: toml::Table,
}

/// `[environment]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEnvironment {
    /// A [`crate::config::vocabulary::SeaModelKind`] word: `imo_adverse`, `scatter` or
    /// `distributions`.
    pub model: String,
    /// Peak period [s]: `imo_adverse` (default uniform 7–15 s) and `distributions`.
    pub tp_s: Option<Distribution>,
    /// Significant wave height [m] (`distributions` only).
    pub hs_m: Option<Distribution>,
    /// Scatter table: `iacs-rec34-north-atlantic` (shipped) or a CSV file beside the study.
    pub table: Option<String>,
    /// Scatter conditioning: keep only sea states with Hs in this range [m].
    pub hs_min_m: Option<f64>,
    /// Scatter conditioning upper bound [m].
    pub hs_max_m: Option<f64>,
    /// Spectrum: `jonswap` (default) or `pierson_moskowitz` (default for `scatter`, IACS Rec. 34).
    pub spectrum: Option<String>,
    /// JONSWAP peak enhancement γ [-] (default 3.3).
    pub gamma: Option<Distribution>,
    /// `long_crested` (default for `distributions`), `cos_2s` or `cos_n` (default for
    /// `imo_adverse` and `scatter`: n = 2 is the IMO and IACS cos² rule).
    pub spreading: Option<String>,
    /// The spreading exponent n or s [-] (default 2 for cos_n, 1 for cos_2s).
    pub spreading_exponent: Option<Distribution>,
    /// True direction the waves come from [deg] (default 0: scenarios are relative to it).
    pub wave_from_deg: Option<Distribution>,
    /// Mean wind speed at 10 m [m/s] (`distributions`, `scatter`).
    pub wind_speed_mps: Option<Distribution>,
    /// Mean wind speed at 10 m [kn].
    pub wind_speed_kn: Option<Distribution>,
    /// `pierson_moskowitz`: wind speed of a fully developed sea of the sampled Hs.
    pub wind_speed_from: Option<String>,
    /// Wind direction relative to the waves' [deg] (default 0: wind and waves together).
    pub wind_relative_deg: Option<Distribution>,
    /// Gust spectrum: `npd` (default, as in environment files), `davenport` or `none`.
    pub gust: Option<String>,
    /// Number of regular wave components (default 200).
    pub components: Option<usize>,
    /// Number of gust components (default 200).
    pub gust_components: Option<usize>,
    /// Drift loads: `newman` (default), `mean` or `qtf`.
    pub drift: Option<String>,
}

/// `[[scenarios]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    /// Name (unique; default: the kind).
    pub name: Option<String>,
    /// `escape`, `advance_into_weather` or `course_keeping`.
    pub kind: String,
    /// Weather-on-bow angle at the start [deg] (0 head seas, 90 beam seas from starboard).
    pub initial_weather_on_bow_deg: Option<Distribution>,
    /// Weather-on-bow angle to hold or turn to [deg].
    pub target_weather_on_bow_deg: Option<Distribution>,
    /// Initial speed [kn] (default 5).
    pub initial_speed_kn: Option<Distribution>,
    /// Simulated time [s] (default 3600).
    pub duration_s: Option<f64>,
    /// Commanded propeller rate [rpm]; default: full ahead (the engine's rated speed).
    pub propeller_rpm: Option<f64>,
    /// Pass criteria.
    #[serde(default)]
    pub criteria: RawCriteria,
    /// Heading autopilot.
    #[serde(default)]
    pub autopilot: RawAutopilot,
    /// Relative tolerance of the adaptive integrator.
    pub rtol: Option<f64>,
}

/// `[scenarios.criteria]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCriteria {
    /// Least speed [kn].
    pub min_speed_kn: Option<f64>,
    /// `headway` or `made_good`.
    pub speed_measure: Option<String>,
    /// Length of the end window the criteria are measured over [s].
    pub window_s: Option<f64>,
    /// Largest heading error in the window [deg].
    pub max_heading_error_deg: Option<f64>,
    /// Largest mean |rudder| in the window [deg].
    pub max_mean_rudder_deg: Option<f64>,
    /// Largest |rudder| in the window [deg].
    pub max_peak_rudder_deg: Option<f64>,
    /// Turn to within the tolerance by this time [s].
    pub max_turn_time_s: Option<f64>,
    /// Turn tolerance [deg].
    pub turn_tolerance_deg: Option<f64>,
}

/// `[scenarios.autopilot]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAutopilot {
    /// K_P [rad/rad].
    pub kp: Option<f64>,
    /// K_I [1/s].
    pub ki: Option<f64>,
    /// K_D [s].
    pub kd_s: Option<f64>,
    /// Sample interval [s].
    pub sample_s: Option<f64>,
}

/// `[sampling]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSampling {
    /// `monte_carlo`, `latin_hypercube` or `sobol`.
    pub design: Design,
    /// Run count: a number, or `{ min, max, half_width }` for adaptive stopping (checked in
    /// [`super::resolve`], so that a wrong type gets a message naming the key).
    pub runs: toml::Value,
    /// Confidence level of the intervals (default 0.95).
    pub confidence: Option<f64>,
    /// `wilson` (default) or `clopper_pearson`.
    pub interval: Option<IntervalMethod>,
    /// Runs per Parquet part (default 32).
    pub runs_per_part: Option<u64>,
}

/// `[power_search]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPowerSearch {
    /// MCR range searched [kW].
    pub mcr_kw: Option<[f64; 2]>,
    /// MCR range as fractions of each variant's MCR.
    pub mcr_fraction: Option<[f64; 2]>,
    /// Bisection resolution [kW] (or as a fraction with `tolerance_fraction`).
    pub tolerance_kw: Option<f64>,
    /// Bisection resolution as a fraction of the range (default 1/64).
    pub tolerance_fraction: Option<f64>,
    /// Pass probability the minimum power must reach (its interval's lower bound).
    pub target_pass_probability: f64,
}

/// `[output]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutput {
    /// Time series of the worst runs of every variant (by speed margin, at nominal power;
    /// default 3).
    pub worst_runs: Option<usize>,
    /// Time series of these run indices.
    #[serde(default)]
    pub timeseries_runs: Vec<u64>,
    /// Time-series output step [s] (default 1).
    pub timeseries_step_s: Option<f64>,
    /// Failure-map bin widths: peak period [s] (default 1) and heading [deg] (default 30).
    pub tp_bin_s: Option<f64>,
    /// Heading bin width [deg].
    pub heading_bin_deg: Option<f64>,
}
