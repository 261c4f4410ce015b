//! Gust (longitudinal wind-speed) spectra and their time-domain realisation as a sum of
//! cosines.
//!
//! Only the along-wind speed fluctuates; direction fluctuations are not covered by these
//! spectra and are not modelled. Spectra are one-sided, in (m/s)²/Hz over the
//! frequency f [Hz]. The IMO check uses a steady mean wind (MEPC.1/Circ.850/Rev.3 para 1.1: a
//! "mean wind speed"); gusts are an
//! uncertainty for Monte Carlo storm runs, drawn from the per-run "wind" random stream.

use std::f64::consts::TAU;

use rand::{Rng, RngExt};

/// Davenport's length scale [m] in x = 1200 f/U₁₀ (constant as recalled, not confirmed) [M].
pub(crate) const DAVENPORT_LENGTH_M: f64 = 1200.0;

/// NPD/Frøya spectral shape exponent n (ISO 19901-1, DNV-RP-C205 §2.3; as recalled) [M].
pub(crate) const NPD_EXPONENT: f64 = 0.468;

/// Upper end [Hz] of the frequency band a [`GustRealisation`] covers.
///
/// Faster gusts are left out: their wavelength U/f (20 m at 10 m/s) is a small fraction of a
/// ship's length, so they are not coherent over the windage area and their loads average out;
/// and a manoeuvring model, whose yaw and sway time constants are tens to hundreds of seconds,
/// does not respond to them. The part of σ² left out is not small: above 0.5 Hz at z = 10 m
/// lie 11 %, 14 %, 17 % and 19 % of the NPD variance for U₀ = 10, 20, 30, 40 m/s, and 7 %
/// (10 %) of the Davenport variance for U₁₀ = 10 (20) m/s (computed by numerical integration of
/// the spectrum, as the unit tests do).
pub(crate) const GUST_BAND_TOP_HZ: f64 = 0.5;

/// Simpson intervals per decade of frequency in the numerical variance integrals. The
/// integrands f·S(f) are smooth in ln f and vary over about two decades, so this is far
/// more than needed for 1e-6 relative accuracy.
#[cfg(test)]
const INTERVALS_PER_DECADE: f64 = 64.0;

/// The numerical integrals run from 10⁻⁸ to 10⁸ times the spectrum's characteristic
/// frequency, with analytic tails outside (see [`GustSpectrum::variance_in_band`]).
#[cfg(test)]
const CORE_DECADES: f64 = 8.0;

/// A gust spectrum S(f) of the along-wind speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum GustSpectrum {
    /// NPD / Frøya spectrum (ISO 19901-1, DNV-RP-C205 §2.3; constants from memory, [M]):
    ///
    /// ```text
    /// S(f) = 320 (U₀/10)² (z/10)^0.45 / (1 + f̃ⁿ)^(5/(3n))
    /// f̃    = 172 f (z/10)^(2/3) (U₀/10)^(−0.75),  n = 0.468
    /// ```
    ///
    /// U₀ is the 1-hour mean speed at 10 m [m/s] and z the height above the sea [m]. Its
    /// integral at z = 10 m gives σ_u = 1.03, 2.66, 4.65, 6.9 m/s for U₀ = 10…40 m/s
    /// ([V, recomputed] by numerical integration, as the tests do), somewhat above the I_u U₀ of
    /// the NPD gust factor (I_u = 0.06 (1 + 0.043 U₀)(z/10)^(−0.22), [M]: 0.86, 2.23, 4.12,
    /// 6.53 m/s); which of the two the standard intends is unresolved.
    Npd,
    /// Davenport spectrum (constants [M]), independent of height, referred to U₁₀:
    ///
    /// ```text
    /// f S(f) / (κ U₁₀²) = 4 x² / (1 + x²)^(4/3),  x = 1200 f / U₁₀
    /// ```
    ///
    /// Its integral is σ² = 6 κ U₁₀² (integral recomputed, [V]).
    Davenport {
        /// κ [-]: the surface drag coefficient referred to U₁₀ (u*² = κ U₁₀²).
        surface_drag_coefficient_kappa: f64,
    },
    /// No gusts: S ≡ 0.
    None,
}

impl GustSpectrum {
    /// S(f) [(m/s)²/Hz] at `frequency_hz` for the mean speed at 10 m `mean_speed_10m_mps` and
    /// the height `height_m` (NPD only). Zero for f < 0, a mean speed ≤ 0, a height ≤ 0 (NPD)
    /// or κ ≤ 0 (Davenport); finite for all other finite inputs.
    pub(crate) fn density(&self, frequency_hz: f64, mean_speed_10m_mps: f64, height_m: f64) -> f64 {
        let f = frequency_hz;
        let u = mean_speed_10m_mps;
        if f < 0.0 || u <= 0.0 {
            return 0.0;
        }
        match *self {
            GustSpectrum::Npd => {
                if height_m <= 0.0 {
                    return 0.0;
                }
                let zr = height_m / 10.0;
                let ur = u / 10.0;
                // f̃ = 172 f (z/10)^(2/3) (U₀/10)^(−0.75)
                let f_tilde = 172.0 * f * zr.powf(2.0 / 3.0) * ur.powf(-0.75);
                // S = 320 (U₀/10)² (z/10)^0.45 / (1 + f̃ⁿ)^(5/(3n))
                320.0 * ur * ur * zr.powf(0.45)
                    / (1.0 + f_tilde.powf(NPD_EXPONENT)).powf(5.0 / (3.0 * NPD_EXPONENT))
            }
            GustSpectrum::Davenport {
                surface_drag_coefficient_kappa: kappa,
            } => {
                if kappa <= 0.0 {
                    return 0.0;
                }
                let x = DAVENPORT_LENGTH_M * f / u;
                // S = κU² 4x²/(f (1 + x²)^(4/3)) = 4κ 1200² f/(1 + x²)^(4/3): the second form
                // has no 1/f, so S(0) = 0 comes out without a division by zero.
                4.0 * kappa * DAVENPORT_LENGTH_M * DAVENPORT_LENGTH_M * f
                    / (1.0 + x * x).powf(4.0 / 3.0)
            }
            GustSpectrum::None => 0.0,
        }
    }

    /// The variance σ² = ∫₀^∞ S(f) df [(m/s)²], by numerical integration
    /// ([`GustSpectrum::variance_in_band`] over [0, ∞)).
    #[cfg(test)]
    pub(crate) fn variance(&self, mean_speed_10m_mps: f64, height_m: f64) -> f64 {
        self.variance_in_band(0.0, f64::INFINITY, mean_speed_10m_mps, height_m)
    }

    /// ∫ S(f) df over [`low_hz`, `high_hz`] [(m/s)²]; 0 for an empty band.
    ///
    /// Method: composite Simpson in ln f (64 intervals per decade) over the part of the band
    /// within 10^±8 of the characteristic frequency f_c (f̃ = 1 for NPD, x = 1 for Davenport);
    /// a trapezoid below it, where S is flat (NPD) or linear (Davenport) in f; and above it
    /// the exact integral of the f^(−5/3) inertial-range tail both spectra share. The tails
    /// are below 10⁻⁵ of σ², the Simpson error far below that.
    #[cfg(test)]
    pub(crate) fn variance_in_band(
        &self,
        low_hz: f64,
        high_hz: f64,
        mean_speed_10m_mps: f64,
        height_m: f64,
    ) -> f64 {
        let Some(f_c) = self.characteristic_frequency(mean_speed_10m_mps, height_m) else {
            return 0.0;
        };
        // f64::max ignores a NaN, so `lo` is a number; a NaN `hi` is caught explicitly.
        let lo = low_hz.max(0.0);
        let hi = high_hz;
        if hi.is_nan() || hi <= lo {
            return 0.0;
        }
        let s = |f: f64| self.density(f, mean_speed_10m_mps, height_m);
        let core_lo = f_c * 10f64.powf(-CORE_DECADES);
        let core_hi = f_c * 10f64.powf(CORE_DECADES);
        let mut total = 0.0;
        // Below the core: trapezoid (S is flat or linear there).
        if lo < core_lo {
            let b = hi.min(core_lo);
            total += 0.5 * (s(lo) + s(b)) * (b - lo);
        }
        // Core: Simpson in ln f of f·S(f).
        let (a, b) = (lo.max(core_lo), hi.min(core_hi));
        if b > a {
            total += simpson_log(a, b, &s);
        }
        // Above the core: S(p) (f/p)^(−5/3) integrates to 1.5 p S(p) (1 − (q/p)^(−2/3)).
        if hi > core_hi {
            let p = lo.max(core_hi);
            let fraction = if hi.is_finite() {
                1.0 - (hi / p).powf(-2.0 / 3.0)
            } else {
                1.0
            };
            total += 1.5 * p * s(p) * fraction;
        }
        total
    }

    /// The frequency [Hz] where the spectrum turns from its low-frequency form to its f^(−5/3)
    /// tail; `None` when the spectrum is zero for these inputs.
    #[cfg(test)]
    fn characteristic_frequency(&self, mean_speed_10m_mps: f64, height_m: f64) -> Option<f64> {
        let u = mean_speed_10m_mps;
        if u <= 0.0 || !u.is_finite() {
            return None;
        }
        let f_c = match *self {
            GustSpectrum::Npd if height_m > 0.0 && height_m.is_finite() => {
                // f̃ = 1
                (u / 10.0).powf(0.75) / (172.0 * (height_m / 10.0).powf(2.0 / 3.0))
            }
            GustSpectrum::Davenport {
                surface_drag_coefficient_kappa: kappa,
            } if kappa > 0.0 => u / DAVENPORT_LENGTH_M, // x = 1
            _ => return None,
        };
        (f_c > 0.0 && f_c.is_finite()).then_some(f_c)
    }
}

/// Composite Simpson rule for ∫ₐᵇ S(f) df = ∫ f S(f) d(ln f), 0 < a < b.
#[cfg(test)]
fn simpson_log(a: f64, b: f64, s: &dyn Fn(f64) -> f64) -> f64 {
    let (la, lb) = (a.ln(), b.ln());
    let decades = (lb - la) / std::f64::consts::LN_10;
    // An even count, at least 2; the cap only matters for absurdly wide finite bands.
    let n = ((decades * INTERVALS_PER_DECADE).ceil() as usize).clamp(2, 1 << 16);
    let n = n + n % 2;
    let h = (lb - la) / n as f64;
    let g = |k: usize| {
        let f = (la + h * k as f64).exp();
        f * s(f)
    };
    let mut sum = g(0) + g(n);
    for k in 1..n {
        sum += if k % 2 == 1 { 4.0 } else { 2.0 } * g(k);
    }
    sum * h / 3.0
}

/// One realisation of the gust speed u'(t) = Σ aᵢ cos(ωᵢ t + φᵢ) [m/s], to be added to the mean
/// wind speed along the mean wind direction.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct GustRealisation {
    /// (ωᵢ [rad/s], aᵢ [m/s], φᵢ [rad]) in increasing frequency.
    components: Vec<(f64, f64, f64)>,
    /// u'(t) sampled every [`SAMPLE_INTERVAL_S`] from t = 0 over the realised duration, so
    /// that an evaluation interpolates instead of summing every cosine (the sum is used
    /// beyond the samples).
    samples: Vec<f64>,
}

/// Interval of the precomputed gust samples [s]: 20 samples per period at the band top
/// (0.5 Hz), interpolated by Catmull–Rom cubics (error below 1e-3 of a component's amplitude).
pub(crate) const SAMPLE_INTERVAL_S: f64 = 0.1;

impl GustRealisation {
    /// A realisation with no components: u'(t) ≡ 0.
    #[cfg(test)]
    pub(crate) fn none() -> Self {
        GustRealisation::default()
    }

    /// Draws a realisation of `spectrum` for the mean speed at 10 m `mean_speed_10m_mps` and
    /// the height `height_m`, with `component_count` cosines, for a record of `duration_s`.
    ///
    /// **Frequency grid.** The band [1/duration, [`GUST_BAND_TOP_HZ`]] is cut into
    /// `component_count` bins of equal width in ln f, and one frequency is drawn uniformly
    /// (in f) inside each bin. Log spacing puts the same number of components in each decade,
    /// so the slow gusts that drive the yaw and sway of a ship (periods of tens to hundreds of
    /// seconds, where the NPD spectrum also holds most of its energy) are resolved; a linear
    /// grid would put nearly all components above 0.05 Hz. Slower variations than 1/duration
    /// are indistinguishable from the mean over the record and are left out; so is the
    /// spectrum's tail above the band top. The jitter makes the frequencies incommensurate,
    /// so the record does not repeat.
    ///
    /// **Amplitudes and phases.** aᵢ = √(2 S(fᵢ) Δfᵢ) with Δfᵢ the bin width, φᵢ ~ U[0, 2π),
    /// so E[u'²] ≈ ∫ S df over the band (the realisation's variance is Σ aᵢ²/2).
    ///
    /// **Draw order (fixed).** For i = 0, 1, …, `component_count` − 1 in increasing
    /// frequency: one `f64` for the position inside bin i, then one `f64` for φᵢ. Exactly
    /// 2·`component_count` values are always drawn, whatever the spectrum, speed or duration,
    /// so the stream's later draws do not depend on them.
    ///
    /// A [`GustSpectrum::None`] spectrum, a mean speed ≤ 0, a duration that is not finite or
    /// not above 1/[`GUST_BAND_TOP_HZ`], or zero components give no components at all, so
    /// [`GustRealisation::speed_fluctuation`] is exactly 0.
    pub(crate) fn realise(
        spectrum: GustSpectrum,
        mean_speed_10m_mps: f64,
        height_m: f64,
        component_count: usize,
        duration_s: f64,
        rng: &mut impl Rng,
    ) -> GustRealisation {
        let low_hz = 1.0 / duration_s;
        // A valid, non-empty band, or nothing (then the draws are still made, see above).
        let valid_duration = duration_s.is_finite() && duration_s * GUST_BAND_TOP_HZ > 1.0;
        let band = (valid_duration && component_count > 0).then(|| {
            (
                low_hz.ln(),
                (GUST_BAND_TOP_HZ / low_hz).ln() / component_count as f64,
            )
        });
        let mut components = Vec::with_capacity(if band.is_some() { component_count } else { 0 });
        for i in 0..component_count {
            let jitter: f64 = rng.random();
            let phase_draw: f64 = rng.random();
            let Some((ln_lo, ln_step)) = band else {
                continue;
            };
            let e0 = (ln_lo + ln_step * i as f64).exp();
            let e1 = (ln_lo + ln_step * (i + 1) as f64).exp();
            let width = e1 - e0;
            let f = e0 + jitter * width;
            let amplitude =
                (2.0 * spectrum.density(f, mean_speed_10m_mps, height_m) * width).sqrt();
            // Zero-amplitude components add nothing; leaving them out makes a calm or
            // gust-free realisation empty, hence exactly zero.
            if amplitude != 0.0 {
                components.push((TAU * f, amplitude, TAU * phase_draw));
            }
        }
        let mut g = GustRealisation {
            components,
            samples: Vec::new(),
        };
        if !g.components.is_empty() && duration_s.is_finite() && duration_s > 0.0 {
            // Two samples beyond the end so that the cubic has its neighbours at t = duration.
            let count = (duration_s / SAMPLE_INTERVAL_S).ceil() as usize + 3;
            // Each cosine advanced by a complex rotation per sample (4 flops instead of a cos):
            // the rounding drift over 10⁵ samples is ~1e-11 rad, far below the interpolation
            // error. The rotations of GROUP components run side by side, independent chains
            // that the one-component loop would wait on; each sample still adds the components
            // in their order, so the sums are those of one component after the other.
            const GROUP: usize = 4;
            let mut samples = vec![0.0; count];
            let mut groups = g.components.chunks_exact(GROUP);
            for group in &mut groups {
                let amplitude: [f64; GROUP] = std::array::from_fn(|k| group[k].1);
                let step: [(f64, f64); GROUP] =
                    std::array::from_fn(|k| (group[k].0 * SAMPLE_INTERVAL_S).sin_cos());
                let start: [(f64, f64); GROUP] = std::array::from_fn(|k| group[k].2.sin_cos());
                let mut re: [f64; GROUP] = std::array::from_fn(|k| start[k].1);
                let mut im: [f64; GROUP] = std::array::from_fn(|k| start[k].0);
                for sample in samples.iter_mut() {
                    let mut sum = *sample;
                    for k in 0..GROUP {
                        sum += amplitude[k] * re[k];
                    }
                    *sample = sum;
                    for k in 0..GROUP {
                        let (step_im, step_re) = step[k];
                        (re[k], im[k]) = (
                            re[k] * step_re - im[k] * step_im,
                            re[k] * step_im + im[k] * step_re,
                        );
                    }
                }
            }
            for &(omega, a, phase) in groups.remainder() {
                let (step_im, step_re) = (omega * SAMPLE_INTERVAL_S).sin_cos();
                let (mut im, mut re) = phase.sin_cos();
                for sample in samples.iter_mut() {
                    *sample += a * re;
                    (re, im) = (re * step_re - im * step_im, re * step_im + im * step_re);
                }
            }
            g.samples = samples;
        }
        g
    }

    fn direct_sum(&self, t_s: f64) -> f64 {
        self.components
            .iter()
            .map(|&(omega, a, phase)| a * (omega * t_s + phase).cos())
            .sum()
    }

    /// The components (ωᵢ [rad/s], aᵢ [m/s], φᵢ [rad]), in increasing frequency.
    #[cfg(test)]
    pub(crate) fn components(&self) -> &[(f64, f64, f64)] {
        &self.components
    }

    /// The realisation's variance Σ aᵢ²/2 [(m/s)²], the long-record mean of u'(t)².
    #[cfg(test)]
    pub(crate) fn variance(&self) -> f64 {
        self.components.iter().map(|&(_, a, _)| 0.5 * a * a).sum()
    }

    /// The gust speed u'(t) = Σ aᵢ cos(ωᵢ t + φᵢ) [m/s] at time `t_s` [s].
    pub(crate) fn speed_fluctuation(&self, t_s: f64) -> f64 {
        let x = t_s / SAMPLE_INTERVAL_S;
        let k = x.floor();
        let n = self.samples.len();
        if !(k >= 1.0 && (k as usize) + 2 < n) {
            return self.direct_sum(t_s);
        }
        let i = k as usize;
        let (p0, p1, p2, p3) = (
            self.samples[i - 1],
            self.samples[i],
            self.samples[i + 1],
            self.samples[i + 2],
        );
        let u = x - k;
        // Catmull–Rom: C¹ and exact for cubics on a uniform grid.
        p1 + 0.5
            * u
            * (p2 - p0
                + u * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + u * (3.0 * (p1 - p2) + p3 - p0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand::rngs::ChaCha8Rng;

    #[test]
    fn interpolated_samples_match_the_cosine_sum() {
        // The rotation-recurrence samples with Catmull–Rom interpolation against the direct
        // sum, over a one-hour record: within 1e-3 of the standard deviation.
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let g = GustRealisation::realise(GustSpectrum::Npd, 20.0, 10.0, 200, 3600.0, &mut rng);
        let sigma = g.variance().sqrt();
        let mut worst: f64 = 0.0;
        for k in 0..5000 {
            let t = 0.1 + k as f64 * 0.7137;
            worst = worst.max((g.speed_fluctuation(t) - g.direct_sum(t)).abs());
        }
        assert!(worst < 1e-3 * sigma, "worst {worst} against sigma {sigma}");
    }

    #[test]
    fn the_grouped_rotations_give_the_samples_of_one_component_after_the_other() {
        // The samples as the rotations of one component after the other add them, against the
        // realisation's side-by-side groups: bit for bit, with a remainder after the groups.
        for count in [200, 203] {
            let mut rng = ChaCha8Rng::seed_from_u64(5);
            let g = GustRealisation::realise(GustSpectrum::Npd, 20.0, 10.0, count, 600.0, &mut rng);
            assert_eq!(g.components().len(), count);
            let mut want = vec![0.0; g.samples.len()];
            for &(omega, a, phase) in g.components() {
                let (step_im, step_re) = (omega * SAMPLE_INTERVAL_S).sin_cos();
                let (mut im, mut re) = phase.sin_cos();
                for sample in want.iter_mut() {
                    *sample += a * re;
                    (re, im) = (re * step_re - im * step_im, re * step_im + im * step_re);
                }
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&g.samples), bits(&want), "{count} components");
        }
    }

    const DAVENPORT: GustSpectrum = GustSpectrum::Davenport {
        surface_drag_coefficient_kappa: 0.003,
    };

    #[test]
    fn davenport_variance_is_six_kappa_u_squared() {
        // The recomputed integral σ² = 6 κ U₁₀² [V].
        for u in [2.0, 10.0, 25.0, 45.0] {
            let v = DAVENPORT.variance(u, 10.0);
            let want = 6.0 * 0.003 * u * u;
            assert!((v - want).abs() < 1e-6 * want, "U = {u}: {v} vs {want}");
            // Height does not enter Davenport.
            assert_eq!(DAVENPORT.variance(u, 50.0), v);
        }
    }

    #[test]
    fn npd_sigma_matches_recomputed_values() {
        // Integrated independently of this code, z = 10 m, full band 0…∞: σ_u = 1.03, 2.66, 4.65,
        // 6.9 m/s (±0.02).
        for (u0, sigma) in [(10.0, 1.03), (20.0, 2.66), (30.0, 4.65), (40.0, 6.9)] {
            let s = GustSpectrum::Npd.variance(u0, 10.0).sqrt();
            assert!((s - sigma).abs() <= 0.02, "U₀ = {u0}: σ_u = {s} vs {sigma}");
        }
    }

    #[test]
    fn band_variances_add_up() {
        for spec in [GustSpectrum::Npd, DAVENPORT] {
            let total = spec.variance(15.0, 30.0);
            let parts = spec.variance_in_band(0.0, 0.01, 15.0, 30.0)
                + spec.variance_in_band(0.01, 0.5, 15.0, 30.0)
                + spec.variance_in_band(0.5, f64::INFINITY, 15.0, 30.0);
            assert!((parts - total).abs() < 1e-6 * total);
            assert_eq!(spec.variance_in_band(0.5, 0.1, 15.0, 30.0), 0.0);
        }
    }

    #[test]
    fn density_edge_cases() {
        for spec in [GustSpectrum::Npd, DAVENPORT, GustSpectrum::None] {
            assert_eq!(spec.density(0.1, 0.0, 10.0), 0.0);
            assert_eq!(spec.density(-0.1, 10.0, 10.0), 0.0);
            assert_eq!(spec.density(0.1, -5.0, 10.0), 0.0);
            assert!(spec.density(0.0, 10.0, 10.0).is_finite());
            assert!(spec.density(1e9, 10.0, 10.0) >= 0.0);
            assert_eq!(spec.variance(0.0, 10.0), 0.0);
        }
        assert_eq!(GustSpectrum::Npd.density(0.1, 10.0, 0.0), 0.0);
        assert_eq!(GustSpectrum::Npd.density(0.1, 10.0, -3.0), 0.0);
        assert_eq!(GustSpectrum::None.variance(10.0, 10.0), 0.0);
        // NPD at f = 0 is its plateau 320 (U₀/10)² (z/10)^0.45.
        assert!((GustSpectrum::Npd.density(0.0, 20.0, 10.0) - 1280.0).abs() < 1e-9);
    }

    #[test]
    fn realisation_is_deterministic_for_a_seed() {
        let make = |seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            GustRealisation::realise(GustSpectrum::Npd, 20.0, 10.0, 150, 3600.0, &mut rng)
        };
        let (a, b, c) = (make(11), make(11), make(12));
        assert_eq!(a.components().len(), 150);
        for (x, y) in a.components().iter().zip(b.components()) {
            assert_eq!(
                (x.0.to_bits(), x.1.to_bits(), x.2.to_bits()),
                (y.0.to_bits(), y.1.to_bits(), y.2.to_bits())
            );
        }
        for t in [0.0, 17.5, 1234.0] {
            assert_eq!(
                a.speed_fluctuation(t).to_bits(),
                b.speed_fluctuation(t).to_bits()
            );
        }
        assert_ne!(a, c);
        // Frequencies ascend inside the documented band, phases lie in [0, 2π).
        let w = a.components();
        assert!(w.windows(2).all(|p| p[1].0 > p[0].0));
        assert!(w[0].0 >= TAU / 3600.0 && w[w.len() - 1].0 <= TAU * GUST_BAND_TOP_HZ);
        assert!(
            w.iter()
                .all(|&(_, amp, ph)| amp > 0.0 && (0.0..TAU).contains(&ph))
        );
    }

    #[test]
    fn draw_count_does_not_depend_on_the_spectrum() {
        let next_after = |spec, u, d| {
            let mut rng = ChaCha8Rng::seed_from_u64(5);
            let _ = GustRealisation::realise(spec, u, 10.0, 40, d, &mut rng);
            rng.random::<u64>()
        };
        let reference = next_after(GustSpectrum::Npd, 15.0, 1800.0);
        assert_eq!(next_after(GustSpectrum::None, 15.0, 1800.0), reference);
        assert_eq!(next_after(DAVENPORT, 0.0, 1800.0), reference);
        assert_eq!(next_after(GustSpectrum::Npd, 15.0, f64::NAN), reference);
    }

    #[test]
    fn no_gusts_give_exactly_zero() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let cases = [
            GustRealisation::realise(GustSpectrum::None, 20.0, 10.0, 100, 3600.0, &mut rng),
            GustRealisation::realise(GustSpectrum::Npd, 0.0, 10.0, 100, 3600.0, &mut rng),
            GustRealisation::realise(DAVENPORT, 0.0, 10.0, 100, 3600.0, &mut rng),
            GustRealisation::realise(GustSpectrum::Npd, 20.0, 10.0, 0, 3600.0, &mut rng),
            GustRealisation::realise(GustSpectrum::Npd, 20.0, 10.0, 100, 1.0, &mut rng),
            GustRealisation::realise(GustSpectrum::Npd, 20.0, 10.0, 100, -5.0, &mut rng),
            GustRealisation::none(),
        ];
        for g in cases {
            assert!(g.components().is_empty());
            for t in [0.0, 1.0, 1e6] {
                assert_eq!(g.speed_fluctuation(t), 0.0);
            }
        }
    }

    #[test]
    fn time_variance_matches_spectral_variance() {
        // NPD, U₀ = 20 m/s, z = 10 m; 1-hour band design, sampled over ten hours.
        for (spec, seed) in [(GustSpectrum::Npd, 1), (DAVENPORT, 2)] {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let duration = 3600.0;
            let g = GustRealisation::realise(spec, 20.0, 10.0, 200, duration, &mut rng);
            let band = spec.variance_in_band(1.0 / duration, GUST_BAND_TOP_HZ, 20.0, 10.0);
            let (n, dt) = (72_000, 0.5);
            let (mut sum, mut sum_sq) = (0.0, 0.0);
            for k in 0..n {
                let x = g.speed_fluctuation(k as f64 * dt);
                sum += x;
                sum_sq += x * x;
            }
            let mean = sum / n as f64;
            let time_var = sum_sq / n as f64 - mean * mean;
            assert!(
                (g.variance() - band).abs() < 0.05 * band,
                "{} vs {band}",
                g.variance()
            );
            assert!(
                (time_var - band).abs() < 0.05 * band,
                "{time_var} vs {band}"
            );
            assert!(mean.abs() < 0.05 * band.sqrt());
        }
    }
}
