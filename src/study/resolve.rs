//! Resolution of a raw study file into the validated SI [`Study`] that the runner sees.
//!
//! Every check names the file, the key, the value and what is allowed; nothing is written
//! before a study resolves. Ship files are resolved here, once per variant, with the
//! variant's overrides merged in, so a bad override is reported like a bad ship file.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::environment::gust::GustSpectrum;
use crate::environment::scatter::ScatterDiagram;
use crate::maneuver::autopilot::AutopilotGains;
use crate::maneuver::simulate::IntegratorChoice;
use crate::physics::ship::ShipModel;
use crate::physics::waves::DriftMode;
use crate::scenario::criteria::SpeedMeasure;
use crate::scenario::{Propulsion, Scenario, ScenarioKind, default_autopilot};
use crate::shipfile;
use crate::units::MPS_PER_KNOT;

use super::distribution::Distribution;
use super::raw::{RawEnvironment, RawPowerSearch, RawScenario, RawStudy, RawVariant};
use super::sampling::{Design, Sampler};
use super::stats::IntervalMethod;

/// Ship files compiled into the binary, by the path a study names them with, so that the
/// embedded default study runs without any file on disk.
pub const EMBEDDED_SHIPS: &[(&str, &str)] = &[
    (
        "ships/kvlcc2.toml",
        include_str!("../../studies/ships/kvlcc2.toml"),
    ),
    (
        "ships/s175.toml",
        include_str!("../../studies/ships/s175.toml"),
    ),
];

/// The embedded default study (`weatherly study run` without a file).
pub const EMBEDDED_DEFAULT_STUDY: (&str, &str) = (
    "escape-storm-kvlcc2.toml",
    include_str!("../../studies/escape-storm-kvlcc2.toml"),
);

/// Everything that can be wrong with a study file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// A file could not be read.
    #[error("cannot read `{path}`: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not TOML, or a wrong type, an unknown or a missing key (message from the parser, with
    /// line and column).
    #[error("study file `{path}`: {message}")]
    Parse {
        /// The study file.
        path: PathBuf,
        /// Parser message.
        message: String,
    },
    /// A value out of range or inconsistent with another.
    #[error("study file `{path}`: key `{key}` = {value}: {allowed}")]
    Invalid {
        /// The study file.
        path: PathBuf,
        /// Dotted key.
        key: String,
        /// The value as written.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A variant's ship file (with its overrides) does not resolve.
    #[error("study file `{path}`: variant `{variant}`: {source}")]
    Ship {
        /// The study file.
        path: PathBuf,
        /// The variant.
        variant: String,
        /// What is wrong with the ship file (boxed: it is large and rare).
        source: Box<shipfile::ShipFileError>,
    },
}

/// A value sampled from a distribution given in user units, converted to SI.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledInput {
    /// The distribution in the file's units.
    pub distribution: Distribution,
    /// Factor from the file's unit to SI.
    pub to_si: f64,
    /// The key's physical range in the file's units. Resolution checks that at most
    /// [`TAIL_PROBABILITY`] of the distribution lies outside it on either side (so unbounded
    /// distributions such as the lognormal are usable); the rare values beyond are clamped.
    pub range: (f64, f64),
}

/// Largest probability a distribution may put beyond either end of its key's range.
pub const TAIL_PROBABILITY: f64 = 1e-6;

impl SampledInput {
    fn si(distribution: Distribution, range: (f64, f64)) -> Self {
        SampledInput {
            distribution,
            to_si: 1.0,
            range,
        }
    }

    fn constant(value: f64) -> Self {
        SampledInput::si(Distribution::Constant(value), (value, value))
    }

    /// The SI value at the uniform number `u` in [0, 1).
    pub fn value(&self, u: f64) -> f64 {
        self.distribution
            .quantile(u)
            .clamp(self.range.0, self.range.1)
            * self.to_si
    }

    /// Whether the value is the same for every run.
    pub fn is_constant(&self) -> bool {
        matches!(self.distribution, Distribution::Constant(_))
    }
}

/// A design variant: one resolved ship.
#[derive(Debug, Clone)]
pub struct Variant {
    /// Name.
    pub name: String,
    /// The ship, overrides applied.
    pub ship: ShipModel,
    /// The ship's particulars for the IMO rules, overrides applied.
    pub particulars: crate::rules::Particulars,
    /// Where the ship came from, for reports.
    pub ship_source: String,
    /// MCR as resolved [W].
    pub mcr_w: f64,
    /// EPL/ShaPoLi cap as a fraction of MCR, if any.
    pub power_limit_fraction: Option<f64>,
    /// Power-search range [W] for this variant.
    pub search_range_w: Option<(f64, f64)>,
}

/// How the sea state of a run is drawn.
#[derive(Debug, Clone)]
pub enum SeaModel {
    /// MEPC.1/Circ.850/Rev.3 adverse conditions for each ship's Lpp (H_s and wind speed fixed),
    /// with the peak period sampled.
    ImoAdverse {
        /// Peak period [s].
        tp_s: SampledInput,
    },
    /// A scatter diagram over (H_s, T_z).
    Scatter {
        /// The (conditioned) diagram.
        diagram: ScatterDiagram,
        /// Name, for reports.
        name: String,
    },
    /// Independent distributions.
    Distributions {
        /// H_s [m].
        hs_m: SampledInput,
        /// T_p [s].
        tp_s: SampledInput,
    },
}

/// The wave spectrum shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpectrumShape {
    /// JONSWAP with the sampled γ.
    Jonswap,
    /// Pierson–Moskowitz (γ = 1).
    PiersonMoskowitz,
}

/// Directional spreading family.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpreadingFamily {
    /// cosⁿ over ±90° (n = 2: IMO/IACS cos²).
    CosN,
    /// Longuet-Higgins cos-2s.
    Cos2s,
    /// Long-crested.
    LongCrested,
}

/// How the mean wind speed is drawn.
#[derive(Debug, Clone)]
pub enum WindSpeedModel {
    /// The Rev.3 adverse-conditions wind for the ship's Lpp.
    ImoAdverse,
    /// Sampled [m/s].
    Sampled(SampledInput),
    /// The 10-m wind of a fully developed Pierson–Moskowitz sea of the sampled H_s.
    PiersonMoskowitz,
}

/// The environment model of a study.
#[derive(Debug, Clone)]
pub struct EnvironmentModel {
    /// Sea states.
    pub sea: SeaModel,
    /// Spectrum shape.
    pub spectrum: SpectrumShape,
    /// γ [-].
    pub gamma: SampledInput,
    /// Spreading family.
    pub spreading: SpreadingFamily,
    /// Spreading exponent [-].
    pub spreading_exponent: SampledInput,
    /// True direction the waves come from [rad].
    pub wave_from_rad: SampledInput,
    /// Wind speed.
    pub wind_speed: WindSpeedModel,
    /// Wind direction relative to the waves [rad].
    pub wind_relative_rad: SampledInput,
    /// Gusts.
    pub gust: GustSpectrum,
    /// Wave components.
    pub components: usize,
    /// Gust components.
    pub gust_components: usize,
    /// Second-order loads.
    pub drift: DriftMode,
}

/// A scenario of the study with its sampled initial conditions.
#[derive(Debug, Clone)]
pub struct StudyScenario {
    /// Name.
    pub name: String,
    /// The scenario template of each variant, by variant index (its angles and speed are
    /// replaced per run; rudder limits default to each variant's steering gear).
    pub templates: Vec<Scenario>,
    /// Initial weather-on-bow angle [rad].
    pub initial_on_bow_rad: SampledInput,
    /// Target weather-on-bow angle [rad].
    pub target_on_bow_rad: SampledInput,
    /// Initial speed [m/s].
    pub initial_speed_mps: SampledInput,
}

/// How many runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunCount {
    /// Exactly this many.
    Fixed(u64),
    /// Stop at a part boundary once every variant's interval half-width is at most
    /// `half_width`, after at least `min` and at most `max` runs.
    Adaptive {
        /// Least runs.
        min: u64,
        /// Most runs.
        max: u64,
        /// Target half-width.
        half_width: f64,
    },
}

impl RunCount {
    /// The largest number of runs.
    pub fn max(&self) -> u64 {
        match *self {
            RunCount::Fixed(n) => n,
            RunCount::Adaptive { max, .. } => max,
        }
    }
}

/// Sampling plan.
#[derive(Debug, Clone)]
pub struct SamplingPlan {
    /// Design.
    pub design: Design,
    /// Runs.
    pub runs: RunCount,
    /// Confidence level.
    pub confidence: f64,
    /// Interval.
    pub interval: IntervalMethod,
    /// Runs per part file.
    pub runs_per_part: u64,
    /// The sampler (seeded).
    pub sampler: Sampler,
}

/// The minimum-power search: per run, bisection over MCR on the dyadic grid
/// `lo + k (hi − lo)/2^steps`, with the run's sea realisation unchanged (common random numbers).
#[derive(Debug, Clone)]
pub struct PowerSearch {
    /// Bisection steps.
    pub steps: u32,
    /// Target pass probability (the interval's lower bound must reach it).
    pub target_pass_probability: f64,
}

/// Extra outputs.
#[derive(Debug, Clone)]
pub struct OutputPlan {
    /// Worst runs per variant written as time series.
    pub worst_runs: usize,
    /// Runs written as time series.
    pub timeseries_runs: Vec<u64>,
    /// Time-series step [s].
    pub timeseries_step_s: f64,
    /// Failure-map peak-period bin [s].
    pub tp_bin_s: f64,
    /// Failure-map heading bin [rad].
    pub heading_bin_rad: f64,
}

/// A validated study.
#[derive(Debug, Clone)]
pub struct Study {
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// The study file.
    pub source: PathBuf,
    /// The study file's text (embedded in outputs).
    pub text: String,
    /// Seed.
    pub seed: u64,
    /// Variants.
    pub variants: Vec<Variant>,
    /// Environment.
    pub environment: EnvironmentModel,
    /// Scenarios.
    pub scenarios: Vec<StudyScenario>,
    /// Sampling.
    pub sampling: SamplingPlan,
    /// Power search.
    pub power_search: Option<PowerSearch>,
    /// Outputs.
    pub output: OutputPlan,
    /// FNV-1a digest of every input (study text, ship texts, overrides, tables), hex.
    pub input_digest: String,
}

/// Hypercube dimensions the environment uses (fixed, so that adding a scenario does not move
/// the sea states): sea primary, secondary, tertiary, γ, spreading, wave direction, wind speed,
/// wind direction.
pub const ENVIRONMENT_DIMENSIONS: usize = 8;
/// Hypercube dimensions per scenario: initial angle, target angle, initial speed.
pub const SCENARIO_DIMENSIONS: usize = 3;

/// Worst runs per variant whose time series are written (and shown in the report) unless the
/// study says otherwise.
pub const DEFAULT_WORST_RUNS: usize = 3;

/// Bisection steps are at most this many (2^20 grid cells is far below any useful MCR
/// resolution).
const MAX_SEARCH_STEPS: u32 = 20;

/// Reads and resolves a study file.
pub fn load(path: &Path) -> Result<Study, StudyError> {
    let text = std::fs::read_to_string(path).map_err(|source| StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    resolve_text(&text, path, &FileSource::Disk(base))
}

/// The embedded default study.
pub fn embedded_default() -> Result<Study, StudyError> {
    let (name, text) = EMBEDDED_DEFAULT_STUDY;
    resolve_text(
        text,
        Path::new(&format!("<embedded {name}>")),
        &FileSource::Embedded,
    )
}

/// Where the files a study names come from.
#[derive(Debug, Clone)]
pub enum FileSource {
    /// Relative to this folder.
    Disk(PathBuf),
    /// From [`EMBEDDED_SHIPS`].
    Embedded,
}

impl FileSource {
    fn read(&self, name: &str) -> Result<(String, PathBuf), std::io::Error> {
        match self {
            FileSource::Disk(base) => {
                let path = base.join(name);
                std::fs::read_to_string(&path).map(|t| (t, path))
            }
            FileSource::Embedded => EMBEDDED_SHIPS
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(n, t)| (t.to_string(), PathBuf::from(format!("<embedded {n}>"))))
                .ok_or_else(|| {
                    std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        format!(
                            "not embedded (embedded: {})",
                            EMBEDDED_SHIPS
                                .iter()
                                .map(|(n, _)| *n)
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                }),
        }
    }
}

/// 64-bit FNV-1a, fed incrementally.
#[derive(Debug, Clone, Copy)]
pub struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    /// Adds bytes (with a length prefix, so that concatenations differ).
    pub fn add(&mut self, bytes: &[u8]) {
        for b in (bytes.len() as u64).to_le_bytes().iter().chain(bytes) {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// The digest as 16 hex digits.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

struct Ctx<'a> {
    path: &'a Path,
}

impl Ctx<'_> {
    fn invalid(&self, key: &str, value: impl std::fmt::Display, allowed: &str) -> StudyError {
        StudyError::Invalid {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    fn range(&self, key: &str, value: f64, lo: f64, hi: f64) -> Result<f64, StudyError> {
        if value.is_finite() && value >= lo && value <= hi {
            Ok(value)
        } else {
            Err(self.invalid(key, value, &format!("must be in [{lo}, {hi}]")))
        }
    }

    /// Validates a distribution and that its support lies in [lo, hi] (user units).
    fn dist(
        &self,
        key: &str,
        d: &Distribution,
        lo: f64,
        hi: f64,
    ) -> Result<Distribution, StudyError> {
        d.validate()
            .map_err(|m| self.invalid(key, format!("{d:?}"), &m))?;
        // At most TAIL_PROBABILITY may lie beyond either end of the range (so unbounded
        // distributions such as the lognormal are usable; the rare values beyond are clamped).
        let low = d.quantile(TAIL_PROBABILITY);
        let high = d.quantile(1.0 - TAIL_PROBABILITY);
        if !(low >= lo && high <= hi) {
            return Err(self.invalid(
                key,
                format!("{d:?}"),
                &format!(
                    "every value must lie in [{lo}, {hi}] (this one spans [{low}, {high}] between its 1e-6 and 1 - 1e-6 quantiles)"
                ),
            ));
        }
        Ok(d.clone())
    }

    fn input(
        &self,
        key: &str,
        d: Option<&Distribution>,
        default: f64,
        (lo, hi): (f64, f64),
        to_si: f64,
    ) -> Result<SampledInput, StudyError> {
        let distribution = match d {
            Some(d) => self.dist(key, d, lo, hi)?,
            None => Distribution::Constant(default),
        };
        Ok(SampledInput {
            distribution,
            to_si,
            range: (lo, hi),
        })
    }
}

/// Resolves study-file text; `path` names it in messages.
pub fn resolve_text(text: &str, path: &Path, files: &FileSource) -> Result<Study, StudyError> {
    let raw: RawStudy = toml::from_str(text).map_err(|e| StudyError::Parse {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })?;
    let ctx = Ctx { path };
    let mut digest = Fnv1a::default();
    digest.add(text.as_bytes());

    let name = match &raw.name {
        Some(n) => n.clone(),
        // `<embedded x.toml>` or `dir/x.toml`: the file name without `.toml`.
        None => path
            .to_string_lossy()
            .trim_start_matches("<embedded ")
            .trim_end_matches('>')
            .rsplit('/')
            .next()
            .unwrap_or("study")
            .trim_end_matches(".toml")
            .to_string(),
    };
    check_name(&ctx, "name", &name)?;

    let sampling_power = raw.power_search.as_ref();
    let variants = resolve_variants(&raw, &ctx, files, &mut digest, sampling_power)?;
    let environment = resolve_environment(&raw.environment, &ctx, files, &mut digest)?;
    if raw.scenarios.is_empty() {
        return Err(ctx.invalid("scenarios", "[]", "give at least one [[scenarios]]"));
    }
    let mut scenarios = Vec::new();
    let mut names = BTreeSet::new();
    for (i, s) in raw.scenarios.iter().enumerate() {
        let sc = resolve_scenario(s, i, &ctx, &variants)?;
        if !names.insert(sc.name.clone()) {
            return Err(ctx.invalid(
                &format!("scenarios[{i}].name"),
                &sc.name,
                "scenario names must be unique",
            ));
        }
        scenarios.push(sc);
    }
    check_environment_needs(&environment, &variants, &ctx)?;

    let sampling = resolve_sampling(&raw, &ctx, scenarios.len())?;
    let power_search = match &raw.power_search {
        None => None,
        Some(p) => Some(resolve_search_target(p, &ctx)?),
    };
    let output = resolve_output(&raw, &ctx, sampling.runs.max())?;
    Ok(Study {
        name,
        description: raw.description.clone(),
        source: path.to_path_buf(),
        text: text.to_string(),
        seed: raw.seed,
        variants,
        environment,
        scenarios,
        sampling,
        power_search,
        output,
        input_digest: digest.hex(),
    })
}

/// Names become folder and file names: keep them to a portable character set.
fn check_name(ctx: &Ctx, key: &str, name: &str) -> Result<(), StudyError> {
    if name.is_empty()
        || name.len() > 100
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
        || name.starts_with('.')
    {
        return Err(ctx.invalid(
            key,
            format!("\"{name}\""),
            "1 to 100 letters, digits, '-', '_' and '.', not starting with '.' (it names files)",
        ));
    }
    Ok(())
}

fn resolve_variants(
    raw: &RawStudy,
    ctx: &Ctx,
    files: &FileSource,
    digest: &mut Fnv1a,
    search: Option<&RawPowerSearch>,
) -> Result<Vec<Variant>, StudyError> {
    let default_variant = [RawVariant {
        name: "baseline".to_string(),
        ship: None,
        mcr_kw: None,
        power_limit_kw: None,
        rated_rpm: None,
        rudder_area_m2: None,
        overrides: toml::Table::new(),
    }];
    let raw_variants: &[RawVariant] = if raw.variants.is_empty() {
        &default_variant
    } else {
        &raw.variants
    };
    let mut out: Vec<Variant> = Vec::new();
    for (i, v) in raw_variants.iter().enumerate() {
        let key = |k: &str| format!("variants[{i}].{k}");
        if v.name.is_empty() || out.iter().any(|o| o.name == v.name) {
            return Err(ctx.invalid(
                &key("name"),
                &v.name,
                "variant names must be unique and non-empty",
            ));
        }
        let ship_name = v.ship.as_ref().or(raw.ship.as_ref()).ok_or_else(|| {
            ctx.invalid(
                &key("ship"),
                "(none)",
                "give `ship` at the top of the study or in the variant",
            )
        })?;
        let (ship_text, ship_path) = files.read(ship_name).map_err(|e| {
            ctx.invalid(
                if v.ship.is_some() {
                    key("ship")
                } else {
                    "ship".to_string()
                }
                .as_str(),
                ship_name,
                &format!("cannot read the ship file: {e}"),
            )
        })?;
        let mut overrides = v.overrides.clone();
        let mut short = |k: &str,
                         table: &str,
                         field: &str,
                         value: Option<f64>,
                         lo: f64,
                         hi: f64|
         -> Result<(), StudyError> {
            if let Some(x) = value {
                ctx.range(&key(k), x, lo, hi)?;
                let t = overrides
                    .entry(table.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                match t {
                    toml::Value::Table(t) => {
                        t.insert(field.to_string(), toml::Value::Float(x));
                    }
                    _ => {
                        return Err(ctx.invalid(
                            &key(&format!("overrides.{table}")),
                            "a value",
                            "must be a table",
                        ));
                    }
                }
            }
            Ok(())
        };
        short("mcr_kw", "engine", "mcr_kw", v.mcr_kw, 1.0, 1.0e6)?;
        short(
            "power_limit_kw",
            "engine",
            "power_limit_kw",
            v.power_limit_kw,
            1.0,
            1.0e6,
        )?;
        short("rated_rpm", "engine", "rated_rpm", v.rated_rpm, 1.0, 3000.0)?;
        short(
            "rudder_area_m2",
            "rudder",
            "area_m2",
            v.rudder_area_m2,
            0.01,
            1000.0,
        )?;
        digest.add(ship_text.as_bytes());
        digest.add(toml::to_string(&overrides).unwrap_or_default().as_bytes());
        let shipfile::ResolvedShip {
            model: ship,
            particulars,
        } = shipfile::parse_and_resolve_with_overrides(&ship_text, &ship_path, &overrides)
            .map_err(|source| StudyError::Ship {
                path: ctx.path.to_path_buf(),
                variant: v.name.clone(),
                source: Box::new(source),
            })?;
        let engine = ship.engine.as_ref().ok_or_else(|| {
            ctx.invalid(
                &key("ship"),
                ship_name,
                "the ship file has no [engine]: studies need the MCR (give [engine] or override it)",
            )
        })?;
        let mcr_w = engine.mcr_w;
        let search_range_w = match search {
            None => None,
            Some(p) => Some(search_range(p, ctx, mcr_w)?),
        };
        out.push(Variant {
            name: v.name.clone(),
            ship_source: ship_path.display().to_string(),
            mcr_w,
            power_limit_fraction: engine.power_limit_fraction,
            search_range_w,
            ship,
            particulars,
        });
    }
    Ok(out)
}

fn search_range(p: &RawPowerSearch, ctx: &Ctx, mcr_w: f64) -> Result<(f64, f64), StudyError> {
    let (lo, hi, key) = match (p.mcr_kw, p.mcr_fraction) {
        (Some(_), Some(_)) => {
            return Err(ctx.invalid(
                "power_search",
                "mcr_kw and mcr_fraction",
                "give one of `mcr_kw` and `mcr_fraction`, not both",
            ));
        }
        (Some([a, b]), None) => {
            ctx.range("power_search.mcr_kw[0]", a, 1.0, 1.0e6)?;
            ctx.range("power_search.mcr_kw[1]", b, 1.0, 1.0e6)?;
            (a * 1e3, b * 1e3, "power_search.mcr_kw")
        }
        (None, Some([a, b])) => {
            ctx.range("power_search.mcr_fraction[0]", a, 0.01, 10.0)?;
            ctx.range("power_search.mcr_fraction[1]", b, 0.01, 10.0)?;
            (a * mcr_w, b * mcr_w, "power_search.mcr_fraction")
        }
        (None, None) => (0.2 * mcr_w, 1.5 * mcr_w, "power_search"),
    };
    if lo >= hi {
        return Err(ctx.invalid(
            key,
            format!("[{lo}, {hi}] W"),
            "the range must be non-empty: lower < upper",
        ));
    }
    Ok((lo, hi))
}

fn resolve_search_target(p: &RawPowerSearch, ctx: &Ctx) -> Result<PowerSearch, StudyError> {
    let target = ctx.range(
        "power_search.target_pass_probability",
        p.target_pass_probability,
        0.0,
        1.0,
    )?;
    if target <= 0.0 || target >= 1.0 {
        return Err(ctx.invalid(
            "power_search.target_pass_probability",
            target,
            "must be strictly between 0 and 1",
        ));
    }
    let fraction = match (p.tolerance_kw, p.tolerance_fraction) {
        (Some(_), Some(_)) => {
            return Err(ctx.invalid(
                "power_search",
                "tolerance_kw and tolerance_fraction",
                "give one of them, not both",
            ));
        }
        (Some(t), None) => {
            ctx.range("power_search.tolerance_kw", t, 1e-3, 1.0e6)?;
            let span_kw = match (p.mcr_kw, p.mcr_fraction) {
                (Some([a, b]), _) => b - a,
                _ => {
                    return Err(ctx.invalid(
                        "power_search.tolerance_kw",
                        t,
                        "needs an absolute range `mcr_kw`; with `mcr_fraction` give `tolerance_fraction`",
                    ));
                }
            };
            t / span_kw
        }
        (None, Some(f)) => ctx.range("power_search.tolerance_fraction", f, 1e-6, 0.5)?,
        (None, None) => 1.0 / 64.0,
    };
    let steps = (1.0 / fraction).log2().ceil().max(1.0) as u32;
    if steps > MAX_SEARCH_STEPS {
        return Err(ctx.invalid(
            "power_search.tolerance_kw",
            fraction,
            &format!("the resolution is finer than 2^-{MAX_SEARCH_STEPS} of the range"),
        ));
    }
    Ok(PowerSearch {
        steps,
        target_pass_probability: target,
    })
}

fn resolve_environment(
    e: &RawEnvironment,
    ctx: &Ctx,
    files: &FileSource,
    digest: &mut Fnv1a,
) -> Result<EnvironmentModel, StudyError> {
    let model = e.model.as_str();
    let not_for = |key: &str, present: bool| -> Result<(), StudyError> {
        if present {
            Err(ctx.invalid(
                &format!("environment.{key}"),
                "(given)",
                &format!("is not used by model = \"{model}\""),
            ))
        } else {
            Ok(())
        }
    };
    let deg = std::f64::consts::PI / 180.0;
    let sea = match model {
        "imo_adverse" => {
            not_for("hs_m", e.hs_m.is_some())?;
            not_for("table", e.table.is_some())?;
            not_for("hs_min_m", e.hs_min_m.is_some())?;
            not_for("hs_max_m", e.hs_max_m.is_some())?;
            let tp = match &e.tp_s {
                Some(d) => ctx.dist("environment.tp_s", d, 1.0, 40.0)?,
                // Rev.3: T_p from 7.0 to 15.0 s (regulation.md §1.4).
                None => Distribution::Uniform {
                    min: 7.0,
                    max: 15.0,
                },
            };
            SeaModel::ImoAdverse {
                tp_s: SampledInput::si(tp, (1.0, 40.0)),
            }
        }
        "scatter" => {
            not_for("hs_m", e.hs_m.is_some())?;
            not_for("tp_s", e.tp_s.is_some())?;
            let table = e.table.as_deref().unwrap_or("iacs-rec34-north-atlantic");
            let diagram = if table == "iacs-rec34-north-atlantic" {
                ScatterDiagram::iacs_rec34_north_atlantic()
            } else {
                let (text, p) = files.read(table).map_err(|err| {
                    ctx.invalid(
                        "environment.table",
                        table,
                        &format!("cannot read the table: {err}"),
                    )
                })?;
                digest.add(text.as_bytes());
                ScatterDiagram::parse(&text, &p.display().to_string())
                    .map_err(|m| ctx.invalid("environment.table", table, &m))?
            };
            let lo = ctx.range("environment.hs_min_m", e.hs_min_m.unwrap_or(0.0), 0.0, 30.0)?;
            let hi = ctx.range(
                "environment.hs_max_m",
                e.hs_max_m.unwrap_or(30.0),
                0.0,
                30.0,
            )?;
            if lo >= hi {
                return Err(ctx.invalid(
                    "environment.hs_min_m",
                    lo,
                    &format!("must be below hs_max_m = {hi}"),
                ));
            }
            let diagram = if e.hs_min_m.is_some() || e.hs_max_m.is_some() {
                diagram
                    .conditioned(lo, hi)
                    .map_err(|m| ctx.invalid("environment.hs_min_m", lo, &m))?
            } else {
                diagram
            };
            SeaModel::Scatter {
                diagram,
                name: table.to_string(),
            }
        }
        "distributions" => {
            not_for("table", e.table.is_some())?;
            not_for("hs_min_m", e.hs_min_m.is_some())?;
            not_for("hs_max_m", e.hs_max_m.is_some())?;
            let hs = e.hs_m.as_ref().ok_or_else(|| {
                ctx.invalid(
                    "environment.hs_m",
                    "(missing)",
                    "model = \"distributions\" needs hs_m",
                )
            })?;
            let tp = e.tp_s.as_ref().ok_or_else(|| {
                ctx.invalid(
                    "environment.tp_s",
                    "(missing)",
                    "model = \"distributions\" needs tp_s",
                )
            })?;
            let hs = ctx.dist("environment.hs_m", hs, 1e-3, 30.0)?;
            let tp = ctx.dist("environment.tp_s", tp, 1.0, 40.0)?;
            SeaModel::Distributions {
                hs_m: SampledInput::si(hs, (1e-3, 30.0)),
                tp_s: SampledInput::si(tp, (1.0, 40.0)),
            }
        }
        other => {
            return Err(ctx.invalid(
                "environment.model",
                format!("\"{other}\""),
                "one of \"imo_adverse\", \"scatter\", \"distributions\"",
            ));
        }
    };
    let spectrum = match e.spectrum.as_deref() {
        None if model == "scatter" => SpectrumShape::PiersonMoskowitz,
        None | Some("jonswap") => SpectrumShape::Jonswap,
        Some("pierson_moskowitz") => SpectrumShape::PiersonMoskowitz,
        Some(other) => {
            return Err(ctx.invalid(
                "environment.spectrum",
                format!("\"{other}\""),
                "\"jonswap\" or \"pierson_moskowitz\"",
            ));
        }
    };
    if spectrum == SpectrumShape::PiersonMoskowitz {
        not_for(
            "gamma (with spectrum = \"pierson_moskowitz\")",
            e.gamma.is_some(),
        )?;
    }
    let gamma = ctx.input("environment.gamma", e.gamma.as_ref(), 3.3, (1.0, 10.0), 1.0)?;
    let spreading = match e.spreading.as_deref() {
        None | Some("cos_n") => SpreadingFamily::CosN,
        Some("cos_2s") => SpreadingFamily::Cos2s,
        Some("long_crested") => SpreadingFamily::LongCrested,
        Some(other) => {
            return Err(ctx.invalid(
                "environment.spreading",
                format!("\"{other}\""),
                "\"cos_n\", \"cos_2s\" or \"long_crested\"",
            ));
        }
    };
    let default_exponent = if spreading == SpreadingFamily::Cos2s {
        1.0
    } else {
        2.0
    };
    if spreading == SpreadingFamily::LongCrested {
        not_for(
            "spreading_exponent (long-crested)",
            e.spreading_exponent.is_some(),
        )?;
    }
    let spreading_exponent = ctx.input(
        "environment.spreading_exponent",
        e.spreading_exponent.as_ref(),
        default_exponent,
        (0.1, 100.0),
        1.0,
    )?;
    let wave_from_rad = ctx.input(
        "environment.wave_from_deg",
        e.wave_from_deg.as_ref(),
        0.0,
        (-720.0, 720.0),
        deg,
    )?;
    let wind_speed = match (
        &e.wind_speed_mps,
        &e.wind_speed_kn,
        e.wind_speed_from.as_deref(),
    ) {
        (None, None, None) if model == "imo_adverse" => WindSpeedModel::ImoAdverse,
        (None, None, None) => {
            return Err(ctx.invalid(
                "environment.wind_speed_mps",
                "(missing)",
                "give wind_speed_mps, wind_speed_kn or wind_speed_from = \"pierson_moskowitz\" (or 0 for no wind)",
            ));
        }
        (Some(d), None, None) => WindSpeedModel::Sampled(ctx.input(
            "environment.wind_speed_mps",
            Some(d),
            0.0,
            (0.0, 80.0),
            1.0,
        )?),
        (None, Some(d), None) => WindSpeedModel::Sampled(ctx.input(
            "environment.wind_speed_kn",
            Some(d),
            0.0,
            (0.0, 155.0),
            MPS_PER_KNOT,
        )?),
        (None, None, Some("pierson_moskowitz")) => WindSpeedModel::PiersonMoskowitz,
        (None, None, Some("imo_adverse")) => WindSpeedModel::ImoAdverse,
        (None, None, Some(other)) => {
            return Err(ctx.invalid(
                "environment.wind_speed_from",
                format!("\"{other}\""),
                "\"pierson_moskowitz\" or \"imo_adverse\"",
            ));
        }
        _ => {
            return Err(ctx.invalid(
                "environment.wind_speed_mps",
                "(several)",
                "give only one of wind_speed_mps, wind_speed_kn and wind_speed_from",
            ));
        }
    };
    let wind_relative_rad = ctx.input(
        "environment.wind_relative_deg",
        e.wind_relative_deg.as_ref(),
        0.0,
        (-360.0, 360.0),
        deg,
    )?;
    let gust = match e.gust.as_deref() {
        None | Some("npd") => GustSpectrum::Npd,
        // κ = 0.005, the open-sea surface drag coefficient environment files use too.
        Some("davenport") => GustSpectrum::Davenport {
            surface_drag_coefficient_kappa: 0.005,
        },
        Some("none") => GustSpectrum::None,
        Some(other) => {
            return Err(ctx.invalid(
                "environment.gust",
                format!("\"{other}\""),
                "\"npd\", \"davenport\" or \"none\"",
            ));
        }
    };
    let components = e.components.unwrap_or(200);
    if !(1..=5000).contains(&components) {
        return Err(ctx.invalid("environment.components", components, "must be in [1, 5000]"));
    }
    let gust_components = e.gust_components.unwrap_or(200);
    if !(1..=5000).contains(&gust_components) {
        return Err(ctx.invalid(
            "environment.gust_components",
            gust_components,
            "must be in [1, 5000]",
        ));
    }
    let drift = match e.drift.as_deref() {
        None | Some("newman") => DriftMode::Newman,
        Some("mean") => DriftMode::Mean,
        Some("qtf") => DriftMode::FullQtf,
        Some(other) => {
            return Err(ctx.invalid(
                "environment.drift",
                format!("\"{other}\""),
                "\"newman\", \"mean\" or \"qtf\"",
            ));
        }
    };
    if drift == DriftMode::FullQtf && spreading != SpreadingFamily::LongCrested {
        return Err(ctx.invalid(
            "environment.drift",
            "\"qtf\"",
            "the full QTF is for long-crested seas only: set spreading = \"long_crested\"",
        ));
    }
    Ok(EnvironmentModel {
        sea,
        spectrum,
        gamma,
        spreading,
        spreading_exponent,
        wave_from_rad,
        wind_speed,
        wind_relative_rad,
        gust,
        components,
        gust_components,
        drift,
    })
}

fn check_environment_needs(
    env: &EnvironmentModel,
    variants: &[Variant],
    ctx: &Ctx,
) -> Result<(), StudyError> {
    let windless = matches!(&env.wind_speed, WindSpeedModel::Sampled(s)
        if s.distribution == Distribution::Constant(0.0));
    for v in variants {
        let lacks = |what: &str| {
            ctx.invalid(
                "environment",
                &v.name,
                &format!(
                    "variant `{}`: the ship file `{}` has no {what}",
                    v.name, v.ship_source
                ),
            )
        };
        match &v.ship.drift {
            None => return Err(lacks("[drift] section (wave drift loads)")),
            Some(d) if env.drift == DriftMode::FullQtf && d.qtf.is_none() => {
                return Err(lacks("difference-frequency QTF ([drift] qtf_file)"));
            }
            _ => {}
        }
        if !windless && v.ship.wind.is_none() {
            return Err(lacks("[wind] section (wind loads)"));
        }
    }
    Ok(())
}

fn resolve_scenario(
    s: &RawScenario,
    i: usize,
    ctx: &Ctx,
    variants: &[Variant],
) -> Result<StudyScenario, StudyError> {
    let key = |k: &str| format!("scenarios[{i}].{k}");
    let deg = std::f64::consts::PI / 180.0;
    let ship = &variants[0].ship;
    let (kind, mut template, initial_default, target_default) = match s.kind.as_str() {
        "escape" => (
            ScenarioKind::Escape,
            Scenario::escape(ship, 90f64.to_radians(), 0.0),
            90.0,
            0.0,
        ),
        "advance_into_weather" => (
            ScenarioKind::AdvanceIntoWeather,
            Scenario::advance_into_weather(ship, 0.0),
            0.0,
            f64::NAN,
        ),
        "course_keeping" => (
            ScenarioKind::CourseKeeping,
            Scenario::course_keeping(ship, 0.0),
            0.0,
            f64::NAN,
        ),
        other => {
            return Err(ctx.invalid(
                &key("kind"),
                format!("\"{other}\""),
                "one of \"escape\", \"advance_into_weather\", \"course_keeping\"",
            ));
        }
    };
    let name = s.name.clone().unwrap_or_else(|| s.kind.clone());
    check_name(ctx, &key("name"), &name)?;
    let initial = ctx.input(
        &key("initial_weather_on_bow_deg"),
        s.initial_weather_on_bow_deg.as_ref(),
        initial_default,
        (-360.0, 360.0),
        deg,
    )?;
    // Advance and course keeping hold the heading they start on unless told otherwise.
    let target = match (&s.target_weather_on_bow_deg, kind) {
        (Some(d), ScenarioKind::Escape) => ctx.input(
            &key("target_weather_on_bow_deg"),
            Some(d),
            0.0,
            (-360.0, 360.0),
            deg,
        )?,
        (Some(_), _) => {
            return Err(ctx.invalid(
                &key("target_weather_on_bow_deg"),
                "(given)",
                "only an escape turns to a target; the other scenarios hold their initial heading",
            ));
        }
        (None, ScenarioKind::Escape) => SampledInput::constant(target_default * deg),
        (None, _) => initial.clone(),
    };
    let speed = ctx.input(
        &key("initial_speed_kn"),
        s.initial_speed_kn.as_ref(),
        5.0,
        (0.0, 30.0),
        MPS_PER_KNOT,
    )?;
    if let Some(d) = s.duration_s {
        template.duration_s = ctx.range(&key("duration_s"), d, 10.0, 1.0e6)?;
    }
    if let Some(rpm) = s.propeller_rpm {
        template.propulsion =
            Propulsion::Rate(ctx.range(&key("propeller_rpm"), rpm, 0.1, 3000.0)? / 60.0);
    }
    let c = &s.criteria;
    let ck = |k: &str| key(&format!("criteria.{k}"));
    let cr = &mut template.criteria;
    if let Some(v) = c.min_speed_kn {
        cr.min_speed_mps = ctx.range(&ck("min_speed_kn"), v, -30.0, 30.0)? * MPS_PER_KNOT;
    }
    match c.speed_measure.as_deref() {
        None => {}
        Some("headway") => cr.speed_measure = SpeedMeasure::Headway,
        Some("made_good") => cr.speed_measure = SpeedMeasure::MadeGood,
        Some(other) => {
            return Err(ctx.invalid(
                &ck("speed_measure"),
                format!("\"{other}\""),
                "\"headway\" or \"made_good\"",
            ));
        }
    }
    match c.window_s {
        Some(v) => cr.window_s = ctx.range(&ck("window_s"), v, 1.0, template.duration_s)?,
        // A run shorter than twice the default window is scored over its second half.
        None => cr.window_s = cr.window_s.min(0.5 * template.duration_s),
    }
    if cr.window_s > template.duration_s {
        return Err(ctx.invalid(
            &ck("window_s"),
            cr.window_s,
            &format!("must not exceed duration_s = {}", template.duration_s),
        ));
    }
    if let Some(v) = c.max_heading_error_deg {
        cr.max_heading_error_rad = ctx.range(&ck("max_heading_error_deg"), v, 0.0, 180.0)? * deg;
    }
    if let Some(v) = c.max_mean_rudder_deg {
        cr.max_mean_rudder_rad = ctx.range(&ck("max_mean_rudder_deg"), v, 0.0, 90.0)? * deg;
    }
    if let Some(v) = c.max_peak_rudder_deg {
        cr.max_peak_rudder_rad = ctx.range(&ck("max_peak_rudder_deg"), v, 0.0, 90.0)? * deg;
    }
    if let Some(v) = c.max_turn_time_s {
        if kind != ScenarioKind::Escape {
            return Err(ctx.invalid(&ck("max_turn_time_s"), v, "only an escape has a turn"));
        }
        cr.max_turn_time_s =
            Some(ctx.range(&ck("max_turn_time_s"), v, 1.0, template.duration_s)?);
    }
    if let Some(v) = c.turn_tolerance_deg {
        cr.turn_tolerance_rad = ctx.range(&ck("turn_tolerance_deg"), v, 0.1, 90.0)? * deg;
    }
    let a = &s.autopilot;
    let defaults: AutopilotGains = default_autopilot(template.autopilot.max_rudder_rad);
    template.autopilot = AutopilotGains {
        proportional: ctx.range(
            &key("autopilot.kp"),
            a.kp.unwrap_or(defaults.proportional),
            0.0,
            100.0,
        )?,
        integral: ctx.range(
            &key("autopilot.ki"),
            a.ki.unwrap_or(defaults.integral),
            0.0,
            10.0,
        )?,
        derivative: ctx.range(
            &key("autopilot.kd_s"),
            a.kd_s.unwrap_or(defaults.derivative),
            0.0,
            1.0e4,
        )?,
        sample_s: ctx.range(
            &key("autopilot.sample_s"),
            a.sample_s.unwrap_or(defaults.sample_s),
            0.01,
            60.0,
        )?,
        max_rudder_rad: defaults.max_rudder_rad,
    };
    if let Some(rtol) = s.rtol {
        let rtol = ctx.range(&key("rtol"), rtol, 1e-12, 1e-2)?;
        if let IntegratorChoice::Adaptive { max_step_s, .. } = template.integrator {
            template.integrator = IntegratorChoice::Adaptive { rtol, max_step_s };
        }
    }
    let mut templates = Vec::with_capacity(variants.len());
    for v in variants {
        let mut t = template.clone();
        // Rudder limits not given in the study are each variant's own steering-gear limit.
        let max_rudder = v.ship.steering.max_angle_rad;
        t.autopilot.max_rudder_rad = max_rudder;
        if c.max_peak_rudder_deg.is_none() {
            t.criteria.max_peak_rudder_rad = max_rudder;
        }
        t.commanded_rate_rps(&v.ship).map_err(|m| {
            ctx.invalid(
                &key("propeller_rpm"),
                "full_ahead",
                &format!("variant `{}`: {m}", v.name),
            )
        })?;
        templates.push(t);
    }
    Ok(StudyScenario {
        name,
        templates,
        initial_on_bow_rad: initial,
        target_on_bow_rad: target,
        initial_speed_mps: speed,
    })
}

fn resolve_sampling(
    raw: &RawStudy,
    ctx: &Ctx,
    scenarios: usize,
) -> Result<SamplingPlan, StudyError> {
    let s = &raw.sampling;
    let runs = match &s.runs {
        toml::Value::Integer(n) if *n >= 1 && *n <= 100_000_000 => RunCount::Fixed(*n as u64),
        toml::Value::Integer(n) => {
            return Err(ctx.invalid("sampling.runs", n, "must be in [1, 100000000]"));
        }
        toml::Value::Table(t) => {
            let get = |k: &str| -> Result<&toml::Value, StudyError> {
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
            let int = |k: &str| -> Result<u64, StudyError> {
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
                    &format!("must not exceed max = {max}"),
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
    let confidence = ctx.range(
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
            format!("{:?}", s.design),
            &format!("{e} ({scenarios} scenarios need {dimensions} dimensions)"),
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

fn resolve_output(raw: &RawStudy, ctx: &Ctx, max_runs: u64) -> Result<OutputPlan, StudyError> {
    let o = &raw.output;
    let worst_runs = o.worst_runs.unwrap_or(DEFAULT_WORST_RUNS);
    if worst_runs > 100 {
        return Err(ctx.invalid("output.worst_runs", worst_runs, "must be in [0, 100]"));
    }
    if let Some(r) = o.timeseries_runs.iter().find(|r| **r >= max_runs) {
        return Err(ctx.invalid(
            "output.timeseries_runs",
            r,
            &format!("run indices run from 0 to {}", max_runs - 1),
        ));
    }
    Ok(OutputPlan {
        worst_runs,
        timeseries_runs: o.timeseries_runs.clone(),
        timeseries_step_s: ctx.range(
            "output.timeseries_step_s",
            o.timeseries_step_s.unwrap_or(1.0),
            0.01,
            600.0,
        )?,
        tp_bin_s: ctx.range("output.tp_bin_s", o.tp_bin_s.unwrap_or(1.0), 0.01, 100.0)?,
        heading_bin_rad: ctx
            .range(
                "output.heading_bin_deg",
                o.heading_bin_deg.unwrap_or(30.0),
                1.0,
                360.0,
            )?
            .to_radians(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn studies_dir() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies")
    }

    fn resolve(text: &str) -> Result<Study, StudyError> {
        resolve_text(
            text,
            Path::new("test.toml"),
            &FileSource::Disk(studies_dir()),
        )
    }

    fn nightly_text() -> String {
        std::fs::read_to_string(studies_dir().join("nightly.toml")).unwrap()
    }

    fn message(text: &str) -> String {
        resolve(text).expect_err("should be rejected").to_string()
    }

    #[test]
    fn nightly_resolves_with_its_overrides_and_defaults() {
        let s = resolve(&nightly_text()).unwrap();
        assert_eq!(s.name, "nightly");
        assert_eq!(s.variants.len(), 3);
        let base = &s.variants[0];
        assert_eq!(base.mcr_w, 29.0e6);
        assert_eq!(base.power_limit_fraction, None);
        assert_eq!(s.variants[1].power_limit_fraction, Some(0.5));
        assert_eq!(s.variants[2].ship.rudder.area_m2, 90.0);
        assert_ne!(base.ship.rudder.area_m2, 90.0);
        // mcr_fraction = [0.25, 1.25], tolerance 1/8 of the range: 3 halvings.
        assert_eq!(base.search_range_w, Some((0.25 * 29.0e6, 1.25 * 29.0e6)));
        assert_eq!(s.power_search.as_ref().unwrap().steps, 3);
        assert_eq!(s.scenarios[0].templates[0].kind, ScenarioKind::Escape);
        assert_eq!(s.scenarios[0].templates[2].duration_s, 900.0);
        assert_eq!(
            s.scenarios[0].templates[1].criteria.max_turn_time_s,
            Some(600.0)
        );
        // The advance holds the heading it starts on.
        assert!(s.scenarios[1].target_on_bow_rad == s.scenarios[1].initial_on_bow_rad);
        assert_eq!(s.sampling.runs, RunCount::Fixed(12));
        assert_eq!(s.sampling.runs_per_part, 4);
        // Knots in the file, m/s inside.
        let w = match &s.environment.wind_speed {
            WindSpeedModel::Sampled(w) => w.value(0.5),
            other => panic!("{other:?}"),
        };
        assert!((w - 35.0 * MPS_PER_KNOT).abs() < 1e-9);
    }

    #[test]
    fn unbounded_distributions_are_usable_within_a_tail_probability() {
        let t = nightly_text().replace(
            "hs_m = { distribution = \"uniform\", min = 4.0, max = 6.0 }",
            "hs_m = { distribution = \"lognormal\", median = 5.0, sigma_ln = 0.15 }",
        );
        let s = resolve(&t).unwrap();
        let SeaModel::Distributions { hs_m, .. } = &s.environment.sea else {
            panic!("distributions");
        };
        assert!((hs_m.value(0.5) - 5.0).abs() < 1e-9);
        // Far tails are clamped to the key's range instead of giving an unphysical sea.
        assert!(hs_m.value(1.0 - 1e-17) <= 30.0);
        // sigma_ln = 0.6 puts more than 1e-6 above 30 m (exp(ln 5 + 4.75 * 0.6) = 86 m).
        let m = message(&t.replace("sigma_ln = 0.15", "sigma_ln = 0.6"));
        assert!(
            m.contains("environment.hs_m") && m.contains("quantiles"),
            "{m}"
        );
    }

    #[test]
    fn embedded_default_resolves_and_digest_tracks_inputs() {
        let a = embedded_default().unwrap();
        assert_eq!(a.name, "escape-storm-kvlcc2");
        let from_disk = load(&studies_dir().join("escape-storm-kvlcc2.toml")).unwrap();
        assert_eq!(
            a.input_digest, from_disk.input_digest,
            "same texts, same digest"
        );
        let changed = resolve(&nightly_text().replace("seed = 1", "seed = 2")).unwrap();
        assert_ne!(
            changed.input_digest,
            resolve(&nightly_text()).unwrap().input_digest
        );
    }

    #[test]
    fn inconsistent_studies_are_rejected() {
        let t = nightly_text();
        let m = message(&t.replace("name = \"epl-50\"", "name = \"installed\""));
        assert!(
            m.contains("variants[1].name") && m.contains("unique"),
            "{m}"
        );
        let m = message(&t.replace(
            "runs = 12",
            "runs = { min = 8, max = 64, half_width = 0.1 }",
        ));
        assert!(m.contains("Latin hypercube"), "{m}");
        let m = message(
            &t.replace("design = \"latin_hypercube\"", "design = \"sobol\"")
                .replace("runs = 12", "runs = { min = 8, max = 4, half_width = 0.1 }"),
        );
        assert!(m.contains("sampling.runs.min"), "{m}");
        let m = message(&t.replace("model = \"distributions\"", "model = \"imo_adverse\""));
        assert!(
            m.contains("environment.hs_m") && m.contains("not used"),
            "{m}"
        );
        let m = message(&t.replace(
            "target_pass_probability = 0.6",
            "target_pass_probability = 1.0",
        ));
        assert!(m.contains("strictly between 0 and 1"), "{m}");
        let m = message(&t.replace(
            "window_s = 300.0\nmax_turn_time_s",
            "window_s = 3000.0\nmax_turn_time_s",
        ));
        assert!(m.contains("scenarios[0].criteria.window_s"), "{m}");
        let m = message(&t.replace(
            "kind = \"advance_into_weather\"",
            "kind = \"advance_into_weather\"\ntarget_weather_on_bow_deg = 10.0",
        ));
        assert!(m.contains("only an escape"), "{m}");
        let m = message(&t.replace(
            "min = 4.0, max = 6.0 }\ntp_s",
            "min = 4.0, max = 60.0 }\ntp_s",
        ));
        assert!(
            m.contains("environment.hs_m") && m.contains("[0.001, 30]"),
            "{m}"
        );
        let m = message(&t.replace("area_m2 = 90.0", "area_m2 = -90.0"));
        assert!(
            m.contains("variant `small-rudder`") && m.contains("rudder.area_m2"),
            "{m}"
        );
    }
}
