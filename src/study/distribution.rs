//! Input distributions of a study, sampled by inverse CDF.
//!
//! A design ([`super::sampling`]) gives each run a point u in [0, 1)^d; input j of the run is
//! `distribution_j.quantile(u_j)`. Sampling by the quantile function (rather than by a
//! distribution-specific random draw) is what lets Latin-hypercube strata and Sobol' nets in
//! u carry over to the inputs.
//!
//! Units are those of the input the distribution is attached to (e.g. m for Hs, s for Tp):
//! every parameter except the dimensionless shapes (`sigma_ln`, Weibull `shape`, `weights`)
//! is in that unit.
//!
//! In TOML an input is either a bare number (a constant) or a table tagged by `distribution`:
//!
//! ```toml
//! hs_m = 6.0                                                   # constant
//! tp_s = { distribution = "uniform", min = 9.0, max = 13.0 }
//! heading_deg = { distribution = "normal", mean = 0.0, sd = 10.0, min = -30.0, max = 30.0 }
//! wind_mps = { distribution = "lognormal", median = 20.0, sigma_ln = 0.2 }
//! hs2_m = { distribution = "weibull", scale = 3.0, shape = 1.5, location = 0.5 }
//! loading = { distribution = "choice", values = [0.6, 0.8, 1.0], weights = [1, 2, 1] }
//! ```
//!
//! Parsing validates: a distribution that deserializes is valid ([`Distribution::validate`]).

use std::fmt;

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};

#[cfg(test)]
use super::stats::ln_gamma;
use super::stats::{normal_cdf, normal_quantile};
use crate::config::check::number;

/// The distribution of one sampled input.
///
/// Deserializes from TOML as described in the module docs (and validates); it has no
/// `Serialize`: the tagged form with a bare-number constant is not serde-derivable.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Distribution {
    /// A fixed value.
    Constant(f64),
    /// Uniform on [min, max].
    Uniform {
        /// Lower end.
        min: f64,
        /// Upper end (> min).
        max: f64,
    },
    /// Normal N(mean, sd²), optionally truncated to [min, max] (either end may be open).
    /// Truncation renormalises: the quantile is that of the truncated distribution, not a
    /// clipped normal, so no probability piles up at the bounds.
    Normal {
        /// Mean of the untruncated normal.
        mean: f64,
        /// Standard deviation of the untruncated normal (> 0).
        sd: f64,
        /// Optional lower truncation.
        min: Option<f64>,
        /// Optional upper truncation.
        max: Option<f64>,
    },
    /// Log-normal: ln X ~ N(ln median, sigma_ln²).
    LogNormal {
        /// Median, e^μ (> 0).
        median: f64,
        /// Standard deviation of ln X (> 0, dimensionless).
        sigma_ln: f64,
    },
    /// Three-parameter Weibull: F(x) = 1 − exp(−((x − location)/scale)^shape), x ≥ location.
    Weibull {
        /// Scale λ (> 0).
        scale: f64,
        /// Shape k (> 0, dimensionless).
        shape: f64,
        /// Location (lower end of the support); 0 when omitted in TOML.
        location: f64,
    },
    /// A discrete choice among `values`, with probabilities proportional to `weights`
    /// (equal when `None`).
    Choice {
        /// The possible values (at least one).
        values: Vec<f64>,
        /// Non-negative weights, one per value, with a positive sum.
        weights: Option<Vec<f64>>,
    },
}

/// Why the parameters of a [`Distribution`] do not make a proper distribution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub(crate) enum DistributionError {
    /// A parameter that must be finite is not.
    #[error("{parameter} must be finite (got {})", number(*.value))]
    NotFinite {
        /// Family and parameter, e.g. `normal mean`.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter that must be positive is not.
    #[error("{parameter} must be > 0 and finite (got {})", number(*.value))]
    NotPositive {
        /// Family and parameter, e.g. `normal sd`.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// min ≥ max.
    #[error("{family}: min must be < max (got min = {}, max = {})", number(*.min), number(*.max))]
    EmptyRange {
        /// `uniform` or `normal`.
        family: &'static str,
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
    /// A truncated normal whose truncation range holds no probability in f64.
    #[error(
        "normal: the truncation range [{}, {}] lies too far in the tail (more than 37 sd from the mean) to hold any probability",
        number(*.min),
        number(*.max)
    )]
    TruncationInTail {
        /// Lower truncation.
        min: f64,
        /// Upper truncation.
        max: f64,
    },
    /// A choice among no values.
    #[error("choice: empty choice list (values needs at least one value)")]
    EmptyChoice,
    /// A choice value that is not finite.
    #[error("choice: values must be finite (got {})", number(*.value))]
    ChoiceNotFinite {
        /// The value.
        value: f64,
    },
    /// Choice weights that are negative, sum to zero, or do not match the values.
    #[error(
        "choice: weights must be >= 0 with a positive sum and as many as values (got {weights} for {values} values)"
    )]
    BadWeights {
        /// The weights as written.
        weights: String,
        /// Number of values.
        values: usize,
    },
    /// Parameters so extreme that the end quantiles overflow.
    #[error(
        "{distribution}: the quantile at u = {} is {}; the parameters are too extreme for finite samples",
        quantile_level(*.u),
        number(*.x)
    )]
    ExtremeQuantile {
        /// The distribution, as written.
        distribution: String,
        /// The uniform number.
        u: f64,
        /// Its quantile.
        x: f64,
    },
}

/// The distribution as it is written in a study file: a bare number for a constant, else the
/// tagged inline table (`{ distribution = "uniform", min = 4, max = 6 }`).
impl fmt::Display for Distribution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use crate::config::check::{list, number};
        match self {
            Distribution::Constant(c) => write!(f, "{}", number(*c)),
            Distribution::Uniform { min, max } => write!(
                f,
                "{{ distribution = \"uniform\", min = {}, max = {} }}",
                number(*min),
                number(*max)
            ),
            Distribution::Normal { mean, sd, min, max } => {
                write!(
                    f,
                    "{{ distribution = \"normal\", mean = {}, sd = {}",
                    number(*mean),
                    number(*sd)
                )?;
                if let Some(lo) = min {
                    write!(f, ", min = {}", number(*lo))?;
                }
                if let Some(hi) = max {
                    write!(f, ", max = {}", number(*hi))?;
                }
                f.write_str(" }")
            }
            Distribution::LogNormal { median, sigma_ln } => write!(
                f,
                "{{ distribution = \"lognormal\", median = {}, sigma_ln = {} }}",
                number(*median),
                number(*sigma_ln)
            ),
            Distribution::Weibull {
                scale,
                shape,
                location,
            } => write!(
                f,
                "{{ distribution = \"weibull\", scale = {}, shape = {}, location = {} }}",
                number(*scale),
                number(*shape),
                number(*location)
            ),
            Distribution::Choice { values, weights } => {
                write!(f, "{{ distribution = \"choice\", values = {}", list(values))?;
                if let Some(w) = weights {
                    write!(f, ", weights = {}", list(w))?;
                }
                f.write_str(" }")
            }
        }
    }
}

/// `u` as messages write it: the two clamping levels as `2^-53` and `1 - 2^-53` (printed as
/// decimals they read 1.1102230246251565e-16 and 9.999999999999999e-1), others as numbers.
fn quantile_level(u: f64) -> String {
    if u == U_MIN {
        "2^-53".to_string()
    } else if u == U_MAX {
        "1 - 2^-53".to_string()
    } else {
        number(u)
    }
}

/// The smallest u given to a quantile function: 2^−53. Points of the designs can be exactly 0
/// (and up to 1 − 2^−53), where unbounded distributions have infinite quantiles; clamping u
/// to [2^−53, 1 − 2^−53] keeps every value finite (|z| ≤ 8.21 for the normal) and symmetric.
const U_MIN: f64 = f64::EPSILON / 2.0;
/// The largest u given to a quantile function: 1 − 2^−53.
const U_MAX: f64 = 1.0 - f64::EPSILON / 2.0;

impl Distribution {
    /// The value at cumulative probability `u` (the inverse CDF), for u in [0, 1).
    ///
    /// u is clamped to [2^−53, 1 − 2^−53] (see the module docs; NaN is treated as ½), so the
    /// result is finite for a validated distribution and never panics. Formulas, with
    /// Φ⁻¹ = [`normal_quantile`]:
    ///
    /// * uniform: min·(1 − u) + max·u;
    /// * normal: mean + sd·Φ⁻¹(Φ(α) + u(Φ(β) − Φ(α))), α, β the standardised bounds;
    /// * lognormal: median·exp(sigma_ln·Φ⁻¹(u));
    /// * Weibull: location + scale·(−ln(1 − u))^(1/shape);
    /// * choice: the first value whose cumulative weight exceeds u·Σw.
    pub(crate) fn quantile(&self, u: f64) -> f64 {
        let u = if u.is_nan() {
            0.5
        } else {
            u.clamp(U_MIN, U_MAX)
        };
        match self {
            Distribution::Constant(c) => *c,
            // This form cannot overflow for finite min and max, unlike min + u(max − min).
            Distribution::Uniform { min, max } => (min * (1.0 - u) + max * u).clamp(*min, *max),
            Distribution::Normal { mean, sd, min, max } => {
                let (a, b) = standardised_bounds(*mean, *sd, *min, *max);
                mean + sd * truncated_standard_normal_quantile(a, b, u)
            }
            Distribution::LogNormal { median, sigma_ln } => {
                median * (sigma_ln * normal_quantile(u)).exp()
            }
            Distribution::Weibull {
                scale,
                shape,
                location,
            } => location + scale * (-(-u).ln_1p()).powf(1.0 / shape),
            Distribution::Choice { values, weights } => choose(values, weights.as_deref(), u),
        }
    }

    /// Whether the parameters make a proper distribution; the error names the parameter,
    /// what is allowed and the value given.
    pub(crate) fn validate(&self) -> Result<(), DistributionError> {
        let finite = |parameter: &'static str, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(DistributionError::NotFinite { parameter, value })
            }
        };
        let positive = |parameter: &'static str, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(DistributionError::NotPositive { parameter, value })
            }
        };
        match self {
            Distribution::Constant(c) => finite("constant value", *c)?,
            Distribution::Uniform { min, max } => {
                finite("uniform min", *min)?;
                finite("uniform max", *max)?;
                if min >= max {
                    return Err(DistributionError::EmptyRange {
                        family: "uniform",
                        min: *min,
                        max: *max,
                    });
                }
            }
            Distribution::Normal { mean, sd, min, max } => {
                finite("normal mean", *mean)?;
                positive("normal sd", *sd)?;
                if let Some(lo) = min {
                    finite("normal min", *lo)?;
                }
                if let Some(hi) = max {
                    finite("normal max", *hi)?;
                }
                if let (Some(lo), Some(hi)) = (min, max)
                    && lo >= hi
                {
                    return Err(DistributionError::EmptyRange {
                        family: "normal",
                        min: *lo,
                        max: *hi,
                    });
                }
                let (a, b) = standardised_bounds(*mean, *sd, *min, *max);
                let (lo, hi) = if a > 0.0 { (-b, -a) } else { (a, b) };
                if normal_cdf(hi) - normal_cdf(lo) <= 0.0 {
                    return Err(DistributionError::TruncationInTail {
                        min: min.unwrap_or(f64::NEG_INFINITY),
                        max: max.unwrap_or(f64::INFINITY),
                    });
                }
            }
            Distribution::LogNormal { median, sigma_ln } => {
                positive("lognormal median", *median)?;
                positive("lognormal sigma_ln", *sigma_ln)?;
            }
            Distribution::Weibull {
                scale,
                shape,
                location,
            } => {
                positive("weibull scale", *scale)?;
                positive("weibull shape", *shape)?;
                finite("weibull location", *location)?;
            }
            Distribution::Choice { values, weights } => {
                if values.is_empty() {
                    return Err(DistributionError::EmptyChoice);
                }
                if let Some(x) = values.iter().find(|x| !x.is_finite()) {
                    return Err(DistributionError::ChoiceNotFinite { value: *x });
                }
                if let Some(w) = weights {
                    let sum: f64 = w.iter().sum();
                    let bad = w.len() != values.len()
                        || w.iter().any(|&x| !(x >= 0.0 && x.is_finite()))
                        || !(sum > 0.0 && sum.is_finite());
                    if bad {
                        return Err(DistributionError::BadWeights {
                            weights: crate::config::check::list(w),
                            values: values.len(),
                        });
                    }
                }
            }
        }
        // Parameters in range can still overflow at the extreme quantiles (e.g. sigma_ln =
        // 100, or a Weibull shape of 1e-3); the quantile is monotone, so checking both ends
        // proves every value finite.
        for u in [U_MIN, U_MAX] {
            let x = self.quantile(u);
            if !x.is_finite() {
                return Err(DistributionError::ExtremeQuantile {
                    distribution: self.to_string(),
                    u,
                    x,
                });
            }
        }
        Ok(())
    }

    /// The smallest and largest possible values (the closure of the support; may be ±∞), for
    /// callers to range-check an input (e.g. Hs > 0 needs `support().0 > 0`, which an
    /// untruncated normal fails). For a choice, values of zero weight are not possible.
    #[cfg(test)]
    pub(crate) fn support(&self) -> (f64, f64) {
        match self {
            Distribution::Constant(c) => (*c, *c),
            Distribution::Uniform { min, max } => (*min, *max),
            Distribution::Normal { min, max, .. } => (
                min.unwrap_or(f64::NEG_INFINITY),
                max.unwrap_or(f64::INFINITY),
            ),
            Distribution::LogNormal { .. } => (0.0, f64::INFINITY),
            Distribution::Weibull { location, .. } => (*location, f64::INFINITY),
            Distribution::Choice { values, weights } => {
                let possible = values.iter().enumerate().filter(|(i, _)| match weights {
                    Some(w) => w.get(*i).is_some_and(|&w| w > 0.0),
                    None => true,
                });
                possible.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, &x)| {
                    (lo.min(x), hi.max(x))
                })
            }
        }
    }

    /// The mean.
    ///
    /// Exact for all but the far-truncated normal: uniform (min + max)/2; normal
    /// mean + sd·(φ(α) − φ(β))/(Φ(β) − Φ(α)); lognormal median·e^(σ²/2); Weibull
    /// location + scale·Γ(1 + 1/shape); choice Σwᵢxᵢ/Σwᵢ. When Φ(β) − Φ(α) underflows (a
    /// truncation range beyond ~37 sd, which [`Distribution::validate`] rejects) the bound
    /// nearest the mean is returned.
    #[cfg(test)]
    pub(crate) fn mean(&self) -> f64 {
        match self {
            Distribution::Constant(c) => *c,
            Distribution::Uniform { min, max } => 0.5 * (min + max),
            Distribution::Normal { mean, sd, min, max } => {
                let (a, b) = standardised_bounds(*mean, *sd, *min, *max);
                // Reflect into the lower half, where Φ is accurate in relative terms.
                let (lo, hi, sign) = if a > 0.0 { (-b, -a, -1.0) } else { (a, b, 1.0) };
                let mass = normal_cdf(hi) - normal_cdf(lo);
                let pdf = |z: f64| {
                    if z.is_finite() {
                        (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt()
                    } else {
                        0.0
                    }
                };
                let z = if mass > 0.0 {
                    (pdf(lo) - pdf(hi)) / mass
                } else {
                    hi
                };
                mean + sd * sign * z
            }
            Distribution::LogNormal { median, sigma_ln } => {
                median * (0.5 * sigma_ln * sigma_ln).exp()
            }
            Distribution::Weibull {
                scale,
                shape,
                location,
            } => location + scale * ln_gamma(1.0 + 1.0 / shape).exp(),
            Distribution::Choice { values, weights } => match weights {
                Some(w) => {
                    let sum: f64 = w.iter().sum();
                    values.iter().zip(w).map(|(x, w)| x * w).sum::<f64>() / sum
                }
                None => values.iter().sum::<f64>() / values.len() as f64,
            },
        }
    }
}

/// The truncation bounds in standard units, α = (min − mean)/sd, β = (max − mean)/sd.
fn standardised_bounds(mean: f64, sd: f64, min: Option<f64>, max: Option<f64>) -> (f64, f64) {
    (
        min.map_or(f64::NEG_INFINITY, |x| (x - mean) / sd),
        max.map_or(f64::INFINITY, |x| (x - mean) / sd),
    )
}

/// Quantile of the standard normal truncated to [a, b] at 0 < u < 1.
///
/// An interval wholly in the upper tail (a > 0) is reflected to [−b, −a] with 1 − u, because
/// Φ near 1 has only absolute precision: Φ(9) rounds to 1, while Φ(−9) = 1.1e-19 is exact.
fn truncated_standard_normal_quantile(a: f64, b: f64, u: f64) -> f64 {
    if a == f64::NEG_INFINITY && b == f64::INFINITY {
        return normal_quantile(u);
    }
    let (lo, hi, u, sign) = if a > 0.0 {
        (-b, -a, 1.0 - u, -1.0)
    } else {
        (a, b, u, 1.0)
    };
    let (p_lo, p_hi) = (normal_cdf(lo), normal_cdf(hi));
    let z = normal_quantile(p_lo + u * (p_hi - p_lo));
    // Rounding can put z a hair outside [lo, hi] (or at ±∞ for a vanishing range).
    sign * z.clamp(lo, hi)
}

/// Inverse CDF of a discrete choice at u in (0, 1).
fn choose(values: &[f64], weights: Option<&[f64]>, u: f64) -> f64 {
    let Some(&last) = values.last() else {
        return f64::NAN; // rejected by validate; a NaN rather than a panic
    };
    let Some(weights) = weights else {
        let i = ((u * values.len() as f64) as usize).min(values.len() - 1);
        return values[i];
    };
    let total: f64 = weights.iter().sum();
    let target = u * total;
    let mut cumulative = 0.0;
    let mut fallback = last;
    for (&x, &w) in values.iter().zip(weights) {
        if w > 0.0 {
            cumulative += w;
            fallback = x;
            if target < cumulative {
                return x;
            }
        }
    }
    // Rounding of the cumulative sum: the last value with positive weight.
    fallback
}

/// The tagged table form, deserialized by serde's internally tagged enum (which reports
/// unknown keys and unknown distribution names by name).
#[derive(Deserialize)]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
enum Tagged {
    Constant {
        value: f64,
    },
    Uniform {
        min: f64,
        max: f64,
    },
    Normal {
        mean: f64,
        sd: f64,
        #[serde(default)]
        min: Option<f64>,
        #[serde(default)]
        max: Option<f64>,
    },
    #[serde(rename = "lognormal")]
    LogNormal {
        median: f64,
        sigma_ln: f64,
    },
    Weibull {
        scale: f64,
        shape: f64,
        #[serde(default)]
        location: f64,
    },
    Choice {
        values: Vec<f64>,
        #[serde(default)]
        weights: Option<Vec<f64>>,
    },
}

impl From<Tagged> for Distribution {
    fn from(t: Tagged) -> Distribution {
        match t {
            Tagged::Constant { value } => Distribution::Constant(value),
            Tagged::Uniform { min, max } => Distribution::Uniform { min, max },
            Tagged::Normal { mean, sd, min, max } => Distribution::Normal { mean, sd, min, max },
            Tagged::LogNormal { median, sigma_ln } => Distribution::LogNormal { median, sigma_ln },
            Tagged::Weibull {
                scale,
                shape,
                location,
            } => Distribution::Weibull {
                scale,
                shape,
                location,
            },
            Tagged::Choice { values, weights } => Distribution::Choice { values, weights },
        }
    }
}

/// Accepts a number (a constant) or a tagged table. Written by hand rather than as an
/// untagged enum, whose only error is "data did not match any variant".
struct DistributionVisitor;

impl<'de> Visitor<'de> for DistributionVisitor {
    type Value = Distribution;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(
            "a number (a constant) or a table with a `distribution` key (one of constant, uniform, normal, lognormal, weibull, choice)",
        )
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Distribution, E> {
        let d = Distribution::Constant(v);
        d.validate().map_err(E::custom)?;
        Ok(d)
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Distribution, E> {
        self.visit_f64(v as f64)
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Distribution, E> {
        self.visit_f64(v as f64)
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Distribution, A::Error> {
        let tagged = Tagged::deserialize(de::value::MapAccessDeserializer::new(map))?;
        let d = Distribution::from(tagged);
        d.validate().map_err(de::Error::custom)?;
        Ok(d)
    }
}

impl<'de> Deserialize<'de> for Distribution {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Distribution, D::Error> {
        deserializer.deserialize_any(DistributionVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    #[allow(dead_code)]
    struct Inputs {
        hs_m: Distribution,
        #[serde(default)]
        tp_s: Option<Distribution>,
    }

    fn parse(toml_text: &str) -> Result<Distribution, toml::de::Error> {
        toml::from_str::<Inputs>(toml_text).map(|i| i.hs_m)
    }

    #[test]
    fn error_messages_print_numbers_compactly() {
        let cases = [
            (
                Distribution::Uniform {
                    min: 1e300,
                    max: 1.0,
                },
                "uniform: min must be < max (got min = 1e300, max = 1)",
            ),
            (
                Distribution::LogNormal {
                    median: 4.0,
                    sigma_ln: 1e300,
                },
                "the quantile at u = 1 - 2^-53 is inf",
            ),
            (
                Distribution::LogNormal {
                    median: -1e-300,
                    sigma_ln: 1.0,
                },
                "lognormal median must be > 0 and finite (got -1e-300)",
            ),
            (
                Distribution::Choice {
                    values: vec![1.0, f64::INFINITY],
                    weights: None,
                },
                "values must be finite (got inf)",
            ),
        ];
        for (d, needle) in cases {
            let m = d.validate().unwrap_err().to_string();
            assert!(m.contains(needle), "{m}");
            assert!(!m.contains("00000000") && !m.contains("e-1 "), "{m}");
        }
        let m = Distribution::Normal {
            mean: 0.0,
            sd: 1.0,
            min: Some(1e300),
            max: None,
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(m.contains("[1e300, inf]"), "{m}");
    }

    #[test]
    fn parses_numbers_and_tables() {
        assert_eq!(parse("hs_m = 6.0").unwrap(), Distribution::Constant(6.0));
        assert_eq!(parse("hs_m = 6").unwrap(), Distribution::Constant(6.0));
        assert_eq!(
            parse("hs_m = { distribution = \"constant\", value = 2 }").unwrap(),
            Distribution::Constant(2.0)
        );
        assert_eq!(
            parse("hs_m = { distribution = \"uniform\", min = 4, max = 8.0 }").unwrap(),
            Distribution::Uniform { min: 4.0, max: 8.0 }
        );
        assert_eq!(
            parse("hs_m = { distribution = \"normal\", mean = 6.0, sd = 1.0, min = 0.5 }").unwrap(),
            Distribution::Normal {
                mean: 6.0,
                sd: 1.0,
                min: Some(0.5),
                max: None
            }
        );
        assert_eq!(
            parse("hs_m = { distribution = \"lognormal\", median = 5.0, sigma_ln = 0.3 }").unwrap(),
            Distribution::LogNormal {
                median: 5.0,
                sigma_ln: 0.3
            }
        );
        assert_eq!(
            parse("hs_m = { distribution = \"weibull\", scale = 3.0, shape = 1.5 }").unwrap(),
            Distribution::Weibull {
                scale: 3.0,
                shape: 1.5,
                location: 0.0
            }
        );
        assert_eq!(
            parse("[hs_m]\ndistribution = \"choice\"\nvalues = [4, 6.5]\nweights = [1, 3]\n")
                .unwrap(),
            Distribution::Choice {
                values: vec![4.0, 6.5],
                weights: Some(vec![1.0, 3.0])
            }
        );
    }

    #[test]
    fn parse_errors_are_clear() {
        let e = parse("hs_m = \"six\"").unwrap_err().to_string();
        assert!(e.contains("a number (a constant) or a table"), "{e}");
        let e = parse("hs_m = { distribution = \"uniform\", min = 4.0, max = 8.0, mean = 6 }")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `mean`"), "{e}");
        let e = parse("hs_m = { distribution = \"gaussian\", mean = 6.0, sd = 1.0 }")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown variant `gaussian`") && e.contains("lognormal"),
            "{e}"
        );
        let e = parse("hs_m = { mean = 6.0, sd = 1.0 }")
            .unwrap_err()
            .to_string();
        assert!(e.contains("distribution"), "{e}");
        let e = parse("hs_m = { distribution = \"normal\", mean = 6.0 }")
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing field `sd`"), "{e}");
        // Validation runs at parse time, with the location of the table.
        let e = parse("hs_m = { distribution = \"normal\", mean = 6.0, sd = -1 }")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("sd must be > 0") && e.contains("-1") && e.contains("line 1"),
            "{e}"
        );
    }

    #[test]
    fn validation_messages_name_the_problem() {
        let msg = |d: Distribution| d.validate().unwrap_err().to_string();
        assert!(msg(Distribution::Uniform { min: 8.0, max: 4.0 }).contains("min must be < max"));
        assert!(
            msg(Distribution::Normal {
                mean: 0.0,
                sd: 1.0,
                min: Some(1.0),
                max: Some(1.0)
            })
            .contains("min must be < max")
        );
        assert!(
            msg(Distribution::Normal {
                mean: 0.0,
                sd: 1.0,
                min: Some(50.0),
                max: None
            })
            .contains("too far in the tail")
        );
        assert!(
            msg(Distribution::LogNormal {
                median: 0.0,
                sigma_ln: 1.0
            })
            .contains("median")
        );
        assert!(
            msg(Distribution::LogNormal {
                median: 1.0,
                sigma_ln: 100.0
            })
            .contains("too extreme")
        );
        assert!(
            msg(Distribution::Weibull {
                scale: 1.0,
                shape: 0.0,
                location: 0.0
            })
            .contains("shape must be > 0")
        );
        assert!(
            msg(Distribution::Choice {
                values: vec![],
                weights: None
            })
            .contains("empty choice list")
        );
        for w in [vec![1.0], vec![1.0, -1.0], vec![0.0, 0.0]] {
            let e = msg(Distribution::Choice {
                values: vec![1.0, 2.0],
                weights: Some(w),
            });
            assert!(e.contains("weights must be >= 0 with a positive sum and as many as values"));
        }
        assert!(msg(Distribution::Constant(f64::NAN)).contains("finite"));
    }

    #[test]
    fn quantiles_match_closed_forms() {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        let u = Distribution::Uniform { min: 4.0, max: 8.0 };
        assert!(close(u.quantile(0.25), 5.0) && u.quantile(0.0) == 4.0);
        let n = Distribution::Normal {
            mean: 6.0,
            sd: 2.0,
            min: None,
            max: None,
        };
        assert!(close(n.quantile(0.975), 6.0 + 2.0 * 1.959963984540054));
        assert!(close(n.quantile(0.5), 6.0));
        let ln = Distribution::LogNormal {
            median: 5.0,
            sigma_ln: 0.5,
        };
        assert!(close(ln.quantile(0.5), 5.0));
        assert!(close(
            ln.quantile(0.975),
            5.0 * (0.5f64 * 1.959963984540054).exp()
        ));
        let w = Distribution::Weibull {
            scale: 3.0,
            shape: 2.0,
            location: 1.0,
        };
        // F(x) = 1 − exp(−((x − 1)/3)²) ⇒ x(0.5) = 1 + 3√(ln 2).
        assert!(close(w.quantile(0.5), 1.0 + 3.0 * 2f64.ln().sqrt()));
        let c = Distribution::Choice {
            values: vec![1.0, 2.0, 3.0],
            weights: Some(vec![1.0, 0.0, 3.0]),
        };
        assert_eq!(c.quantile(0.0), 1.0);
        assert_eq!(c.quantile(0.2499), 1.0);
        assert_eq!(c.quantile(0.25), 3.0);
        assert_eq!(c.quantile(0.9999), 3.0);
        assert_eq!(c.support(), (1.0, 3.0));
        let equal = Distribution::Choice {
            values: vec![1.0, 2.0],
            weights: None,
        };
        assert_eq!((equal.quantile(0.49), equal.quantile(0.5)), (1.0, 2.0));
    }

    #[test]
    fn truncated_normal_stays_in_bounds_and_is_monotone() {
        let cases = [
            (Some(-1.0), Some(2.0)),
            (Some(0.5), None),
            (None, Some(-3.0)),
            (Some(9.0), Some(10.0)), // wholly in the upper tail
            (Some(-12.0), Some(-11.0)),
        ];
        for (min, max) in cases {
            let d = Distribution::Normal {
                mean: 0.0,
                sd: 1.0,
                min,
                max,
            };
            d.validate().unwrap();
            let (lo, hi) = d.support();
            let mut previous = f64::NEG_INFINITY;
            for i in 0..=1000 {
                let x = d.quantile(i as f64 / 1000.0);
                assert!(x.is_finite() && lo <= x && x <= hi, "{min:?} {max:?}: {x}");
                assert!(x >= previous);
                previous = x;
            }
        }
        // The median of [9, 10]: Φ(−9) − Φ(−x) = (Φ(−9) − Φ(−10))/2, computed in reflection;
        // it sits near 9 + ln 2/9 (exponential tail approximation).
        let tail = Distribution::Normal {
            mean: 0.0,
            sd: 1.0,
            min: Some(9.0),
            max: Some(10.0),
        };
        assert!((tail.quantile(0.5) - (9.0 + 2f64.ln() / 9.0)).abs() < 0.01);
        // Symmetric truncation keeps the median at the mean.
        let sym = Distribution::Normal {
            mean: 3.0,
            sd: 2.0,
            min: Some(1.0),
            max: Some(5.0),
        };
        assert!((sym.quantile(0.5) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn means_match_the_quantile_average() {
        let cases = [
            Distribution::Constant(2.5),
            Distribution::Uniform { min: 4.0, max: 8.0 },
            Distribution::Normal {
                mean: 6.0,
                sd: 1.5,
                min: Some(5.0),
                max: None,
            },
            Distribution::Normal {
                mean: 0.0,
                sd: 1.0,
                min: Some(9.0),
                max: Some(10.0),
            },
            Distribution::LogNormal {
                median: 5.0,
                sigma_ln: 0.3,
            },
            Distribution::Weibull {
                scale: 3.0,
                shape: 1.5,
                location: 0.5,
            },
            Distribution::Choice {
                values: vec![0.6, 0.8, 1.0],
                weights: Some(vec![1.0, 2.0, 1.0]),
            },
        ];
        // E[X] = ∫₀¹ Q(u) du by the midpoint rule on 10⁵ cells.
        let n = 100_000;
        for d in cases {
            let average = (0..n)
                .map(|i| d.quantile((i as f64 + 0.5) / n as f64))
                .sum::<f64>()
                / n as f64;
            assert!(
                (average - d.mean()).abs() < 1e-3 * d.mean().abs().max(1.0),
                "{d:?}"
            );
        }
    }

    #[test]
    fn quantile_never_fails_at_the_ends() {
        let d = Distribution::Normal {
            mean: 0.0,
            sd: 1.0,
            min: None,
            max: None,
        };
        for u in [0.0, 1.0 - f64::EPSILON / 2.0, f64::NAN, -1.0, 2.0] {
            assert!(d.quantile(u).is_finite());
        }
        assert_eq!(d.quantile(f64::NAN), 0.0);
        assert_eq!(d.support(), (f64::NEG_INFINITY, f64::INFINITY));
    }
}
