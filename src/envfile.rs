//! Environment files (TOML): the sea state and the wind a manoeuvre runs in.
//!
//! ```toml
//! seed = 1                      # random streams derive from (seed, run index) only
//!
//! [waves]                       # [waves], [wind] or both; or `calm = true` and neither
//! from_deg = 0.0                # true direction the waves come from (meteorological)
//! components = 200              # number of regular wave components
//! drift = "newman"              # "newman" (default), "mean" or "qtf" (full QTF; long-crested seas only)
//! drift_coefficients = "per_step"  # Newman coefficients once per integrator step (default), "per_evaluation" or "interpolated_in_time"
//! [waves.spectrum]
//! model = "jonswap"             # jonswap | pierson_moskowitz | bretschneider | ittc | ochi_hubble | regular (height_m, period_s)
//!                               # | tabulated (omega_rad_s and s_m2_s_rad arrays, or file = "x.csv" beside this file)
//! hs_m = 4.0
//! tp_s = 10.0
//! gamma = 3.3                   # optional: default from the DNV-RP-C205 rule
//! [waves.spreading]
//! model = "cos_2s"              # long_crested (also without the table) | cos_2s (s) | cos_n (n)
//! s = 2.0
//!
//! [wind]
//! speed_kn = 30.0               # or speed_mps: 1-hour mean at 10 m
//! from_deg = 0.0                # true direction the wind comes from
//! gust = "npd"                  # npd (default) | none | davenport
//! ```
//!
//! A file needs at least one of `[waves]` and `[wind]`. Calm water and calm air are asked for
//! explicitly with `calm = true` (and neither table), so that an empty or truncated file (a
//! failed copy, a download cut short) is an error rather than a calm-water run that passes.
//!
//! Directions come from the user as "coming-from" angles and are converted once, here, to the
//! travel-to directions the core uses.
//!
//! The words (`model`, `drift`, `gust`) are those of [`crate::config::vocabulary`], shared with
//! study files, with the same defaults; the ranges are those of [`crate::config::ranges`].

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::config::check::{TableSource, number};
use crate::config::vocabulary::{GustModel, SpreadingModel, Word};
use crate::config::{Check, FileKind, TableError, ranges};
use crate::environment::gust::{GustRealisation, GustSpectrum};
use crate::environment::sea::{SeaState, WaveComponent as Component};
use crate::environment::seeding::{Purpose, stream};
use crate::environment::spectrum::{OchiHubbleFamily, Spectrum, Spreading};
use crate::environment::wind_field::WindField;
use crate::physics::ship::ShipModel;
use crate::physics::waves::{DriftCoefficientUpdate, WaveDrift, WaveDriftMode};
use crate::physics::weather::{Weather, WindForcing};
use crate::units::{GRAVITY_MPS2, MPS_PER_KNOT};

/// Errors of an environment file, or of combining it with a ship: the one input-file error.
pub(crate) use crate::config::FileError;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEnvironment {
    #[serde(default)]
    seed: u64,
    /// `true`: calm water and calm air, on purpose (no [waves], no [wind]).
    calm: Option<bool>,
    waves: Option<RawWaves>,
    wind: Option<RawWind>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWaves {
    from_deg: f64,
    #[serde(default = "default_components")]
    components: usize,
    drift: Option<String>,
    drift_coefficients: Option<String>,
    spectrum: RawSpectrum,
    #[serde(default)]
    spreading: Option<RawSpreading>,
}

fn default_components() -> usize {
    200
}

#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
enum RawSpectrum {
    Regular {
        height_m: f64,
        period_s: f64,
    },
    Jonswap {
        hs_m: f64,
        tp_s: f64,
        gamma: Option<f64>,
    },
    PiersonMoskowitz {
        hs_m: f64,
        tp_s: f64,
    },
    Bretschneider {
        hs_m: f64,
        tp_s: f64,
    },
    Ittc {
        hs_m: f64,
        t1_s: f64,
    },
    OchiHubble {
        hs_m: [f64; 2],
        peak_frequency_rad_s: [f64; 2],
        lambda: [f64; 2],
    },
    Tabulated {
        #[serde(default)]
        omega_rad_s: Vec<f64>,
        #[serde(default)]
        s_m2_s_rad: Vec<f64>,
        file: Option<String>,
    },
}

/// `[waves.spreading]`: `model` is a [`SpreadingModel`] word; cos-2s takes `s`, cosⁿ takes `n`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpreading {
    model: String,
    s: Option<f64>,
    n: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWind {
    speed_mps: Option<f64>,
    speed_kn: Option<f64>,
    from_deg: f64,
    gust: Option<String>,
    #[serde(default = "default_height")]
    reference_height_m: f64,
    #[serde(default = "default_components")]
    gust_components: usize,
}

fn default_height() -> f64 {
    10.0
}

/// The waves: a spectrum to realise, or one regular wave.
#[derive(Debug, Clone, PartialEq)]
pub enum Sea {
    /// Irregular sea from a spectrum.
    Irregular(Spectrum),
    /// A regular wave of height H = 2a and period T (phase 0 at the origin at t = 0).
    Regular {
        /// Wave height [m].
        height_m: f64,
        /// Period [s].
        period_s: f64,
    },
}

/// A validated sea state.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveSpec {
    /// The waves.
    pub sea: Sea,
    /// Directional spreading.
    pub(crate) spreading: Spreading,
    /// Mean travel-to direction [rad], clockwise from north.
    pub(crate) mean_direction_to_rad: f64,
    /// Number of components.
    pub(crate) components: usize,
    /// Which second-order loads to synthesise.
    pub(crate) drift: WaveDriftMode,
    /// When the Newman coefficients are formed.
    pub(crate) drift_coefficients: DriftCoefficientUpdate,
}

/// A validated wind.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct WindSpec {
    /// Mean speed at the reference height [m/s].
    pub(crate) mean_speed_mps: f64,
    /// Travel-to direction [rad].
    pub(crate) direction_to_rad: f64,
    /// Gust spectrum.
    pub(crate) gust: GustSpectrum,
    /// Reference height [m].
    pub(crate) reference_height_m: f64,
    /// Gust components.
    pub(crate) gust_components: usize,
}

/// A validated environment.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentSpec {
    /// Seed of all random streams.
    pub(crate) seed: u64,
    /// Waves, if any.
    pub waves: Option<WaveSpec>,
    /// Wind, if any.
    pub(crate) wind: Option<WindSpec>,
    /// Where it came from, for messages.
    pub(crate) source: PathBuf,
}

/// Reads and validates an environment file.
pub fn load(path: &Path) -> Result<EnvironmentSpec, FileError> {
    parse(&Check::new(FileKind::Environment, path).read()?, path)
}

/// Parses and validates environment-file text; `path` names it in messages.
pub fn parse(text: &str, path: &Path) -> Result<EnvironmentSpec, FileError> {
    let c = Check::new(FileKind::Environment, path);
    let raw: RawEnvironment = c.parse(text)?;
    match (raw.calm, raw.waves.is_some(), raw.wind.is_some()) {
        (Some(true), false, false)
        | (None | Some(false), true, _)
        | (None | Some(false), _, true) => {}
        (Some(true), waves, _) => {
            return Err(c.invalid(
                "calm",
                "true",
                format!(
                    "calm = true means no waves and no wind, but the file has a [{}] table: remove one or the other",
                    if waves { "waves" } else { "wind" }
                ),
            ));
        }
        (calm, false, false) => {
            return Err(c.invalid(
                if calm.is_some() { "calm" } else { "waves" },
                if calm.is_some() { "false" } else { "(missing)" },
                "an environment file needs a [waves] table, a [wind] table or both; for calm water and calm air write `calm = true` (an empty or cut-off file is not calm water)",
            ));
        }
    }
    let waves = match &raw.waves {
        None => None,
        Some(w) => Some(resolve_waves(&c, w)?),
    };
    let wind = match &raw.wind {
        None => None,
        Some(w) => Some(resolve_wind(&c, w)?),
    };
    Ok(EnvironmentSpec {
        seed: raw.seed,
        waves,
        wind,
        source: path.to_path_buf(),
    })
}

/// Steepest regular wave in deep water, H/λ (Michell 1893, "The highest waves in water",
/// Phil. Mag. 36: 0.142).
const MAX_REGULAR_STEEPNESS: f64 = 0.142;

fn resolve_spectrum(c: &Check, spectrum: &RawSpectrum) -> Result<Sea, FileError> {
    let hs = |key: &str, v: f64| c.range(key, v, ranges::WAVE_HEIGHT_M);
    let period = |key: &str, v: f64| c.range(key, v, ranges::WAVE_PERIOD_S);
    Ok(match spectrum {
        RawSpectrum::Regular { height_m, period_s } => {
            let height_m = hs("waves.spectrum.height_m", *height_m)?;
            let period_s = period("waves.spectrum.period_s", *period_s)?;
            // Deep-water wavelength λ = g T²/(2π); no wave is steeper than H/λ = 0.142
            // without breaking (Michell 1893), so a steeper pair is a wrong height or period.
            let wavelength_m = GRAVITY_MPS2 * period_s * period_s / (2.0 * std::f64::consts::PI);
            let steepness = height_m / wavelength_m;
            if steepness > MAX_REGULAR_STEEPNESS {
                return Err(c.invalid(
                    "waves.spectrum.height_m",
                    number(height_m),
                    format!(
                        "with period_s = {} (deep-water wavelength {} m) the wave steepness is H/λ = {}; a wave breaks beyond H/λ = {MAX_REGULAR_STEEPNESS}, so height_m must be at most {} m",
                        number(period_s),
                        crate::config::check::rounded(wavelength_m, 4),
                        crate::config::check::rounded(steepness, 3),
                        crate::config::check::rounded(MAX_REGULAR_STEEPNESS * wavelength_m, 3)
                    ),
                ));
            }
            Sea::Regular { height_m, period_s }
        }
        RawSpectrum::Jonswap { hs_m, tp_s, gamma } => {
            let hs = hs("waves.spectrum.hs_m", *hs_m)?;
            let tp = period("waves.spectrum.tp_s", *tp_s)?;
            let gamma = match gamma {
                Some(g) => c.range("waves.spectrum.gamma", *g, ranges::JONSWAP_GAMMA)?,
                None => crate::environment::spectrum::default_jonswap_gamma(hs, tp),
            };
            Sea::Irregular(Spectrum::jonswap(hs, tp, gamma))
        }
        RawSpectrum::PiersonMoskowitz { hs_m, tp_s } => {
            Sea::Irregular(Spectrum::pierson_moskowitz(
                hs("waves.spectrum.hs_m", *hs_m)?,
                period("waves.spectrum.tp_s", *tp_s)?,
            ))
        }
        RawSpectrum::Bretschneider { hs_m, tp_s } => Sea::Irregular(Spectrum::bretschneider(
            hs("waves.spectrum.hs_m", *hs_m)?,
            period("waves.spectrum.tp_s", *tp_s)?,
        )),
        RawSpectrum::Ittc { hs_m, t1_s } => Sea::Irregular(Spectrum::ittc(
            hs("waves.spectrum.hs_m", *hs_m)?,
            period("waves.spectrum.t1_s", *t1_s)?,
        )),
        RawSpectrum::OchiHubble {
            hs_m,
            peak_frequency_rad_s,
            lambda,
        } => {
            let mut families = [OchiHubbleFamily::NONE; 2];
            for (j, f) in families.iter_mut().enumerate() {
                *f = OchiHubbleFamily {
                    hs_m: hs(&format!("waves.spectrum.hs_m[{j}]"), hs_m[j])?,
                    omega_m_rad_s: c.within(
                        &format!("waves.spectrum.peak_frequency_rad_s[{j}]"),
                        peak_frequency_rad_s[j],
                        0.1,
                        5.0,
                    )?,
                    lambda: c.within(
                        &format!("waves.spectrum.lambda[{j}]"),
                        lambda[j],
                        0.5,
                        20.0,
                    )?,
                };
            }
            Sea::Irregular(Spectrum::ochi_hubble(families))
        }
        RawSpectrum::Tabulated {
            omega_rad_s,
            s_m2_s_rad,
            file,
        } => {
            let (omega_rad_s, s_m2_s_rad) = match file {
                None => (omega_rad_s.clone(), s_m2_s_rad.clone()),
                Some(_) if !omega_rad_s.is_empty() || !s_m2_s_rad.is_empty() => {
                    return Err(c.invalid(
                        "waves.spectrum.file",
                        "(with inline values)",
                        "give either file or omega_rad_s and s_m2_s_rad, not both",
                    ));
                }
                Some(f) => {
                    let full = c.path().parent().unwrap_or(Path::new(".")).join(f);
                    read_spectrum_csv(&full)
                        .map_err(|e| c.invalid("waves.spectrum.file", format!("\"{f}\""), e))?
                }
            };
            if omega_rad_s.len() < 2 || omega_rad_s.len() != s_m2_s_rad.len() {
                return Err(c.invalid(
                    "waves.spectrum.omega_rad_s",
                    format!("{} entries", omega_rad_s.len()),
                    format!(
                        "needs at least 2 entries and as many as s_m2_s_rad ({})",
                        s_m2_s_rad.len()
                    ),
                ));
            }
            for (i, w) in omega_rad_s.windows(2).enumerate() {
                if w[1] <= w[0] || w[0] < 0.0 || w[1].is_nan() {
                    return Err(c.invalid(
                        &format!("waves.spectrum.omega_rad_s[{}]", i + 1),
                        number(w[1]),
                        "frequencies must be ≥ 0 and strictly increasing",
                    ));
                }
            }
            for (i, &s) in s_m2_s_rad.iter().enumerate() {
                c.within(&format!("waves.spectrum.s_m2_s_rad[{i}]"), s, 0.0, 1e4)?;
            }
            Sea::Irregular(Spectrum::tabulated(omega_rad_s, s_m2_s_rad))
        }
    })
}

fn resolve_spreading(c: &Check, raw: Option<&RawSpreading>) -> Result<Spreading, FileError> {
    let Some(raw) = raw else {
        return Ok(Spreading::long_crested());
    };
    let model: SpreadingModel = c.word("waves.spreading.model", &raw.model)?;
    // Each family takes its own exponent and only that one.
    let exponent = |name: &str, given: Option<f64>, other: (&str, Option<f64>)| {
        if other.1.is_some() {
            return Err(c.invalid(
                &format!("waves.spreading.{}", other.0),
                "(given)",
                format!("model = \"{}\" takes `{name}`", model.word()),
            ));
        }
        let v = given.ok_or_else(|| {
            c.invalid(
                &format!("waves.spreading.{name}"),
                "(missing)",
                format!("model = \"{}\" needs `{name}`", model.word()),
            )
        })?;
        c.range(
            &format!("waves.spreading.{name}"),
            v,
            ranges::SPREADING_EXPONENT,
        )
    };
    Ok(match model {
        SpreadingModel::LongCrested => {
            for (k, v) in [("s", raw.s), ("n", raw.n)] {
                if v.is_some() {
                    return Err(c.invalid(
                        &format!("waves.spreading.{k}"),
                        "(given)",
                        "a long-crested sea has no spreading exponent",
                    ));
                }
            }
            Spreading::long_crested()
        }
        SpreadingModel::Cos2s => Spreading::cos2s(exponent("s", raw.s, ("n", raw.n))?),
        SpreadingModel::CosN => Spreading::cos_n(exponent("n", raw.n, ("s", raw.s))?),
    })
}

fn resolve_waves(c: &Check, w: &RawWaves) -> Result<WaveSpec, FileError> {
    let sea = resolve_spectrum(c, &w.spectrum)?;
    let spreading = resolve_spreading(c, w.spreading.as_ref())?;
    let drift: WaveDriftMode = c.word_or_default("waves.drift", w.drift.as_deref())?;
    if drift == WaveDriftMode::FullQtf && !matches!(spreading, Spreading::LongCrested) {
        return Err(c.invalid(
            "waves.drift",
            "\"qtf\"",
            "the full-QTF sum is for long-crested seas; use no [waves.spreading] or drift = \"newman\"",
        ));
    }
    let drift_coefficients: DriftCoefficientUpdate =
        c.word_or_default("waves.drift_coefficients", w.drift_coefficients.as_deref())?;
    // The key sets how Newman's coefficients are updated; with another drift it would be
    // ignored without a word.
    if let Some(word) = &w.drift_coefficients
        && drift != WaveDriftMode::Newman
    {
        return Err(c.invalid(
            "waves.drift_coefficients",
            format!("\"{word}\""),
            "applies to drift = \"newman\" only (it sets how Newman's coefficients are updated): remove it or set drift = \"newman\"",
        ));
    }
    let components = c.count("waves.components", w.components, ranges::COMPONENTS)?;
    if matches!(sea, Sea::Regular { .. }) && !matches!(spreading, Spreading::LongCrested) {
        return Err(c.invalid(
            "waves.spreading",
            "(given)",
            "a regular wave has a single direction: remove [waves.spreading]",
        ));
    }
    Ok(WaveSpec {
        sea,
        spreading,
        mean_direction_to_rad: (c.range("waves.from_deg", w.from_deg, ranges::DIRECTION_DEG)?
            + 180.0)
            .to_radians(),
        components,
        drift,
        drift_coefficients,
    })
}

fn resolve_wind(c: &Check, w: &RawWind) -> Result<WindSpec, FileError> {
    let speed = match (w.speed_mps, w.speed_kn) {
        (Some(v), None) => c.range("wind.speed_mps", v, ranges::WIND_SPEED_MPS)?,
        (None, Some(v)) => c.range("wind.speed_kn", v, ranges::WIND_SPEED_KN)? * MPS_PER_KNOT,
        (mps, kn) => {
            let given = |v: Option<f64>| v.map_or("(missing)".to_string(), number);
            return Err(c.invalid(
                "wind.speed_mps",
                format!("{} (speed_kn {})", given(mps), given(kn)),
                "give exactly one of wind.speed_mps or wind.speed_kn",
            ));
        }
    };
    let gust: GustModel = c.word_or_default("wind.gust", w.gust.as_deref())?;
    let gust_components = c.count(
        "wind.gust_components",
        w.gust_components,
        ranges::COMPONENTS,
    )?;
    Ok(WindSpec {
        mean_speed_mps: speed,
        direction_to_rad: (c.range("wind.from_deg", w.from_deg, ranges::DIRECTION_DEG)? + 180.0)
            .to_radians(),
        gust: gust.into(),
        reference_height_m: c.within(
            "wind.reference_height_m",
            w.reference_height_m,
            1.0,
            200.0,
        )?,
        gust_components,
    })
}

/// Reads a tabulated spectrum: CSV with the header `omega_rad_s,s_m2_s_rad` (comment lines
/// start with `#`), one-sided S(ω) in m²·s/rad.
fn read_spectrum_csv(path: &Path) -> Result<(Vec<f64>, Vec<f64>), TableError> {
    const WHAT: &str = "spectrum table";
    let text = crate::config::check::read_input(path).map_err(|source| TableError::Read {
        what: WHAT,
        path: path.to_path_buf(),
        source,
    })?;
    let name = path.display().to_string();
    let table = TableSource {
        what: WHAT,
        name: &name,
    };
    let at = |line: usize, problem: String| table.line(line, problem);
    let (mut omega, mut density) = (vec![], vec![]);
    let mut header = false;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if !header {
            if line.replace(' ', "") != "omega_rad_s,s_m2_s_rad" {
                return Err(at(
                    i + 1,
                    "expected the header `omega_rad_s,s_m2_s_rad`".to_string(),
                ));
            }
            header = true;
            continue;
        }
        let values: Vec<Option<f64>> = line
            .split(',')
            .map(|f| f.trim().parse::<f64>().ok())
            .collect();
        match values.as_slice() {
            [Some(w), Some(s)] => {
                omega.push(*w);
                density.push(*s);
            }
            _ => {
                return Err(at(i + 1, format!("expected two numbers, found `{line}`")));
            }
        }
    }
    Ok((omega, density))
}

impl EnvironmentSpec {
    /// The true direction the weather comes from [rad, in [0, 2π)]: the mean wave direction,
    /// or the wind's without waves, or north in calm conditions. Scenario headings are relative to it.
    pub fn weather_from_rad(&self) -> f64 {
        let to = self
            .waves
            .as_ref()
            .map(|w| w.mean_direction_to_rad)
            .or(self.wind.as_ref().map(|w| w.direction_to_rad));
        to.map_or(0.0, |to| {
            (to + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        })
    }

    /// Calm water and calm air.
    pub fn calm() -> Self {
        EnvironmentSpec {
            seed: 0,
            waves: None,
            wind: None,
            source: PathBuf::from("<calm>"),
        }
    }

    /// Realises the environment for run `run_index` (streams from (seed, run index) only) and
    /// prepares its loads on `ship`, for a run of `duration_s`.
    pub fn weather_for(
        &self,
        ship: &ShipModel,
        run_index: u64,
        duration_s: f64,
    ) -> Result<Weather, FileError> {
        let waves = match &self.waves {
            None => None,
            Some(w) => {
                let drift = ship
                    .wave_drift
                    .as_ref()
                    .ok_or_else(|| FileError::ShipLacks {
                        what: format!("the sea state of `{}`", self.source.display()),
                        needs: "a [drift] section".to_string(),
                        ship: ship.name.clone(),
                    })?;
                if w.drift == WaveDriftMode::FullQtf && drift.qtf.is_none() {
                    return Err(FileError::ShipLacks {
                        what: format!("waves.drift = \"qtf\" in `{}`", self.source.display()),
                        needs: "a [drift] qtf_file (a difference-frequency QTF)".to_string(),
                        ship: ship.name.clone(),
                    });
                }
                let components: Vec<Component> = match &w.sea {
                    Sea::Regular { height_m, period_s } => {
                        let omega = 2.0 * std::f64::consts::PI / period_s;
                        vec![Component {
                            omega_rad_s: omega,
                            wavenumber_rad_m: omega * omega / GRAVITY_MPS2,
                            amplitude_m: 0.5 * height_m,
                            direction_to_rad: w.mean_direction_to_rad,
                            phase_rad: 0.0,
                        }]
                    }
                    Sea::Irregular(spectrum) => {
                        let mut rng = stream(self.seed, run_index, Purpose::WavePhases);
                        SeaState::realise(
                            spectrum,
                            &w.spreading,
                            w.mean_direction_to_rad,
                            w.components,
                            &mut rng,
                        )
                        .components
                    }
                };
                Some(
                    WaveDrift::new(&drift.table, drift.qtf.as_ref(), &components, w.drift)
                        .with_coefficient_update(w.drift_coefficients),
                )
            }
        };
        let wind = match &self.wind {
            None => None,
            Some(w) => {
                let model = ship.wind.clone().ok_or_else(|| FileError::ShipLacks {
                    what: format!("the wind of `{}`", self.source.display()),
                    needs: "a [wind] section".to_string(),
                    ship: ship.name.clone(),
                })?;
                let mut rng = stream(self.seed, run_index, Purpose::WindGusts);
                let gusts = GustRealisation::realise(
                    w.gust,
                    w.mean_speed_mps,
                    w.reference_height_m,
                    w.gust_components,
                    duration_s,
                    &mut rng,
                );
                Some(WindForcing {
                    model,
                    field: WindField::new(w.mean_speed_mps, w.direction_to_rad, Some(gusts)),
                })
            }
        };
        Ok(Weather { waves, wind })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(text: &str) -> Result<EnvironmentSpec, FileError> {
        parse(text, Path::new("env.toml"))
    }

    const SEA: &str =
        "[waves]\nfrom_deg = 0\n[waves.spectrum]\nmodel = \"jonswap\"\nhs_m = 2\ntp_s = 9\n";

    #[test]
    fn calm_water_is_asked_for_never_assumed() {
        // Empty, comments only, or cut off after the seed: refused, naming calm = true.
        for text in ["", "# a storm\n", "seed = 7\n", "calm = false\n"] {
            let m = parse_str(text).unwrap_err().to_string();
            assert!(
                m.contains("env.toml") && m.contains("calm = true") && m.contains("[waves]"),
                "{text:?}: {m}"
            );
        }
        let e = parse_str("calm = true\n").unwrap();
        assert!(e.waves.is_none() && e.wind.is_none());
        let m = parse_str(&format!("calm = true\n{SEA}"))
            .unwrap_err()
            .to_string();
        assert!(m.contains("`calm`") && m.contains("[waves]"), "{m}");
        assert!(parse_str(&format!("calm = false\n{SEA}")).is_ok());
    }

    #[test]
    fn defaults_are_the_vocabulary_defaults() {
        let e = parse_str("[wind]\nspeed_kn = 30\nfrom_deg = 0\n").unwrap();
        assert_eq!(e.wind.unwrap().gust, GustSpectrum::Npd);
        let e = parse_str(SEA).unwrap();
        let w = e.waves.unwrap();
        assert_eq!(w.drift, WaveDriftMode::Newman);
        assert!(matches!(w.spreading, Spreading::LongCrested));
    }

    #[test]
    fn drift_coefficients_without_the_newman_drift_is_an_error_naming_the_key() {
        // The key only sets how Newman's coefficients are updated: with the mean or the full
        // QTF drift it was accepted and ignored.
        for drift in ["mean", "qtf"] {
            let text = SEA.replace(
                "[waves]\n",
                &format!("[waves]\ndrift = \"{drift}\"\ndrift_coefficients = \"per_evaluation\"\n"),
            );
            let m = parse_str(&text).unwrap_err().to_string();
            assert!(
                m.contains("env.toml")
                    && m.contains("waves.drift_coefficients")
                    && m.contains("drift = \"newman\" only"),
                "{drift}: {m}"
            );
        }
        // With the Newman drift, given or by default, it is taken.
        for head in ["[waves]\n", "[waves]\ndrift = \"newman\"\n"] {
            let text = SEA.replace(
                "[waves]\n",
                &format!("{head}drift_coefficients = \"interpolated_in_time\"\n"),
            );
            let w = parse_str(&text).unwrap().waves.unwrap();
            assert_eq!(
                w.drift_coefficients,
                DriftCoefficientUpdate::InterpolatedInTime
            );
        }
    }

    #[test]
    fn older_spreading_spellings_still_read() {
        for (model, key) in [
            ("cosn", "n"),
            ("cos_n", "n"),
            ("cos2s", "s"),
            ("cos_2s", "s"),
        ] {
            let text = format!("{SEA}[waves.spreading]\nmodel = \"{model}\"\n{key} = 2\n");
            let w = parse_str(&text).unwrap().waves.unwrap();
            assert!(!matches!(w.spreading, Spreading::LongCrested), "{model}");
        }
        let text = format!("{SEA}[waves.spreading]\nmodel = \"none\"\n");
        assert!(matches!(
            parse_str(&text).unwrap().waves.unwrap().spreading,
            Spreading::LongCrested
        ));
        let text = format!("{SEA}[waves.spreading]\nmodel = \"cos_n\"\ns = 2\n");
        let m = parse_str(&text).unwrap_err().to_string();
        assert!(
            m.contains("waves.spreading.s") && m.contains("takes `n`"),
            "{m}"
        );
        let text = format!("{SEA}[waves.spreading]\nmodel = \"cos3\"\nn = 2\n");
        let m = parse_str(&text).unwrap_err().to_string();
        assert!(
            m.contains("env.toml")
                && m.contains("waves.spreading.model")
                && m.contains("\"long_crested\", \"cos_2s\" or \"cos_n\""),
            "{m}"
        );
    }

    #[test]
    fn every_spectrum_word_is_an_environment_file_model() {
        use crate::config::vocabulary::{SpectrumModel, Word};
        // The [waves.spectrum] table is tagged by the same words as the study's `spectrum`.
        for w in SpectrumModel::ALL {
            let text = format!(
                "[waves]\nfrom_deg = 0\n[waves.spectrum]\nmodel = \"{}\"\n",
                w.word()
            );
            let m = parse_str(&text).unwrap_err().to_string();
            assert!(!m.contains("unknown variant"), "{}: {m}", w.word());
        }
    }
}
