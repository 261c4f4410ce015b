//! The checks of study values: each error names the file, the key, the value and what is
//! allowed.

use std::path::Path;

use super::{SampledInput, StudyError, TAIL_PROBABILITY};
use crate::study::distribution::Distribution;

pub(super) struct Ctx<'a> {
    pub(super) path: &'a Path,
}

impl Ctx<'_> {
    pub(super) fn invalid(
        &self,
        key: &str,
        value: impl std::fmt::Display,
        allowed: &str,
    ) -> StudyError {
        StudyError::Invalid {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    pub(super) fn range(&self, key: &str, value: f64, lo: f64, hi: f64) -> Result<f64, StudyError> {
        if value.is_finite() && value >= lo && value <= hi {
            Ok(value)
        } else {
            Err(self.invalid(key, value, &format!("must be in [{lo}, {hi}]")))
        }
    }

    /// Validates a distribution and that its support lies in [lo, hi] (user units).
    pub(super) fn dist(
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

    pub(super) fn input(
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
