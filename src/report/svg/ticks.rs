//! "Nice" axis ticks (multiples of 1, 2 or 5 × 10ᵏ) and their labels.

/// Ticks of one axis: the axis range and the tick values inside it, all multiples of `step`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ticks {
    /// Lower end of the axis.
    pub(crate) min: f64,
    /// Upper end of the axis.
    pub(crate) max: f64,
    /// Tick spacing, 1, 2 or 5 × 10ᵏ.
    pub(crate) step: f64,
    /// Tick values, ascending, within `[min, max]`.
    pub(crate) values: Vec<f64>,
}

/// Nice ticks for data in `[lo, hi]` with at most about `max_ticks` ticks: the step is the
/// smallest 1-2-5 × 10ᵏ giving at most `max_ticks − 1` intervals over the data, and the range is
/// rounded out to multiples of the step, so the ticks cover the data. Degenerate input (lo = hi,
/// lo > hi, non-finite) is widened or swapped first.
#[cfg(test)]
pub(crate) fn nice_ticks(lo: f64, hi: f64, max_ticks: usize) -> Ticks {
    let (lo, hi) = widen(lo, hi, false, false);
    let step = nice_step((hi - lo) / max_ticks.saturating_sub(1).max(1) as f64);
    ticks_rounded_out(lo, hi, step)
}

/// The smallest 1-2-5 × 10ᵏ that is at least `raw`.
pub(super) fn nice_step(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let base = 10f64.powf(raw.log10().floor());
    let f = raw / base;
    let m = if f <= 1.0 + 1e-9 {
        1.0
    } else if f <= 2.0 + 1e-9 {
        2.0
    } else if f <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    m * base
}

/// The next nice step above `step` (1 → 2 → 5 → 10).
pub(super) fn next_step(step: f64) -> f64 {
    let base = 10f64.powf(step.log10().floor());
    let f = (step / base).round();
    if f < 1.5 {
        2.0 * base
    } else if f < 3.5 {
        5.0 * base
    } else {
        10.0 * base
    }
}

pub(super) fn ticks_rounded_out(lo: f64, hi: f64, step: f64) -> Ticks {
    let min = multiple((lo / step + 1e-9).floor(), step);
    let max = multiple((hi / step - 1e-9).ceil(), step);
    ticks_within(min, max, step)
}

/// `k · step`, computed as `k / (1/step)` for steps below 1 so that 3 × 0.2 prints and
/// compares as 0.6; never −0.
pub(super) fn multiple(k: f64, step: f64) -> f64 {
    let v = if step < 1.0 {
        k / (1.0 / step).round()
    } else {
        k * step
    };
    if v == 0.0 { 0.0 } else { v }
}

pub(super) fn ticks_within(min: f64, max: f64, step: f64) -> Ticks {
    let first = (min / step - 1e-9).ceil() as i64;
    let last = (max / step + 1e-9).floor() as i64;
    let values = (first..=last.max(first - 1))
        .map(|i| multiple(i as f64, step))
        .collect();
    Ticks {
        min,
        max,
        step,
        values,
    }
}

/// Makes `[lo, hi]` a usable range: non-finite ends become 0 and 1, reversed ends are swapped,
/// and an empty range is widened by 10 % of its value (±1 around zero), moving only the ends
/// that are not `fixed`.
pub(super) fn widen(lo: f64, hi: f64, lo_fixed: bool, hi_fixed: bool) -> (f64, f64) {
    let lo = if lo.is_finite() { lo } else { 0.0 };
    let hi = if hi.is_finite() { hi } else { lo + 1.0 };
    let (mut lo, mut hi) = if hi < lo { (hi, lo) } else { (lo, hi) };
    let scale = lo.abs().max(hi.abs());
    if hi - lo <= scale * 1e-12 {
        let d = if scale == 0.0 { 1.0 } else { scale * 0.1 };
        match (lo_fixed, hi_fixed) {
            (true, false) => hi += d,
            (false, true) => lo -= d,
            _ => {
                lo -= d;
                hi += d;
            }
        }
    }
    (lo, hi)
}

/// Formats a tick value with the decimals that `step` needs, a real minus sign and thin-space
/// grouping of integer parts with five or more digits (see the module documentation).
pub(crate) fn format_tick(value: f64, step: f64) -> String {
    let decimals = if step.is_finite() && step > 0.0 {
        (-(step.log10() + 1e-9).floor()).clamp(0.0, 12.0) as usize
    } else {
        0
    };
    let digits = format!("{:.*}", decimals, value.abs());
    let negative = value < 0.0 && digits.bytes().any(|b| (b'1'..=b'9').contains(&b));
    let (int, frac) = match digits.split_once('.') {
        Some((i, f)) => (i, Some(f)),
        None => (digits.as_str(), None),
    };
    let mut out = String::new();
    if negative {
        out.push('\u{2212}');
    }
    if int.len() >= 5 {
        for (i, c) in int.chars().enumerate() {
            if i > 0 && (int.len() - i) % 3 == 0 {
                out.push('\u{2009}');
            }
            out.push(c);
        }
    } else {
        out.push_str(int);
    }
    if let Some(f) = frac {
        out.push('.');
        out.push_str(f);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::svg::testing::is_nice;

    #[test]
    fn ticks_are_nice_and_cover_the_data() {
        for (lo, hi) in [
            (0.0, 1.0),
            (7250.0, 36250.0),
            (-3.2, 0.4),
            (0.0013, 0.0021),
            (5.0, 5.0),
        ] {
            for max_ticks in [3, 5, 8, 11] {
                let t = nice_ticks(lo, hi, max_ticks);
                assert!(is_nice(t.step), "{lo}..{hi}: step {}", t.step);
                assert!(t.min <= lo && t.max >= hi, "{t:?}");
                assert_eq!(t.values.first(), Some(&t.min), "{t:?}");
                assert_eq!(t.values.last(), Some(&t.max), "{t:?}");
                for v in &t.values {
                    let k = v / t.step;
                    assert!(
                        (k - k.round()).abs() < 1e-6,
                        "{v} not a multiple of {}",
                        t.step
                    );
                }
                assert!(t.values.len() <= max_ticks + 2, "{t:?}");
            }
        }
        assert_eq!(
            nice_ticks(0.0, 1.0, 6).values,
            vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
        );
        let t = nice_ticks(7250.0, 36250.0, 8);
        assert_eq!((t.min, t.max, t.step), (5000.0, 40000.0, 5000.0));
        let t = nice_ticks(-3.2, 0.4, 6);
        assert_eq!((t.min, t.max, t.step), (-4.0, 1.0, 1.0));
    }

    #[test]
    fn tick_labels() {
        assert_eq!(format_tick(25000.0, 5000.0), "25\u{2009}000");
        assert_eq!(
            format_tick(1_250_000.0, 250_000.0),
            "1\u{2009}250\u{2009}000"
        );
        assert_eq!(format_tick(7250.0, 250.0), "7250");
        assert_eq!(format_tick(-3.0, 0.5), "\u{2212}3.0");
        assert_eq!(format_tick(0.4, 0.2), "0.4");
        assert_eq!(format_tick(-1e-17, 0.1), "0.0");
        assert_eq!(format_tick(0.0015, 0.0005), "0.0015");
        assert_eq!(format_tick(40.0, 10.0), "40");
    }
}
