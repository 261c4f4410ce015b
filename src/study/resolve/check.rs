//! The study's own checks on top of [`Check`]: sampled inputs, whose distribution must lie in
//! the key's range.

use super::{FileError, SampledInput, TAIL_PROBABILITY};
use crate::config::check::{number, rounded};
use crate::config::{Check, Range};
use crate::study::distribution::Distribution;

/// Checks of distributions, for [`Check`].
pub(super) trait StudyCheck {
    /// Validates a distribution and that its support lies in `range` (user units).
    fn dist(&self, key: &str, d: &Distribution, range: Range) -> Result<Distribution, FileError>;

    /// The sampled input of `key`: its distribution, or the constant `default`, in `range`
    /// (user units), times `to_si`.
    fn input(
        &self,
        key: &str,
        d: Option<&Distribution>,
        default: f64,
        range: Range,
        to_si: f64,
    ) -> Result<SampledInput, FileError>;
}

impl StudyCheck for Check<'_> {
    fn dist(&self, key: &str, d: &Distribution, range: Range) -> Result<Distribution, FileError> {
        d.validate().map_err(|m| self.invalid(key, d, m))?;
        // At most TAIL_PROBABILITY may lie beyond either end of the range (so unbounded
        // distributions such as the lognormal are usable; the rare values beyond are clamped).
        let low = d.quantile(TAIL_PROBABILITY);
        let high = d.quantile(1.0 - TAIL_PROBABILITY);
        if !(low >= range.lo && high <= range.hi) {
            return Err(self.invalid(
                key,
                d,
                format_args!(
                    "every value must lie in [{}, {}] (this one spans [{}, {}] between its 1e-6 and 1 - 1e-6 quantiles)",
                    number(range.lo),
                    number(range.hi),
                    rounded(low, 6),
                    rounded(high, 6)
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
        range: Range,
        to_si: f64,
    ) -> Result<SampledInput, FileError> {
        let distribution = match d {
            Some(d) => self.dist(key, d, range)?,
            None => Distribution::Constant(default),
        };
        Ok(SampledInput {
            distribution,
            to_si,
            range: range.bounds(),
        })
    }
}
