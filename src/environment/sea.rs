//! A realised irregular sea: a finite sum of linear, deep-water wave components drawn from a
//! spectrum and a spreading function.
//!
//! Each component travels to θ_i (earth frame, clockwise from north, `model.md` §1.1), so its
//! wave-vector is k_i (cos θ_i, sin θ_i) in (north, east). The elevation is
//! η(t, x, y) = Σ a_i cos(ω_i t − k_i (x cos θ_i + y sin θ_i) + φ_i).

use rand::RngExt;

use crate::environment::spectrum::{Spectrum, Spreading};
use crate::units::GRAVITY_MPS2;

/// Energy fraction of the discretisation band: 0.05 % of m₀ is left out of each tail.
const BAND_ENERGY_FRACTION: f64 = 0.999;

/// Band used when the spectrum has no band at all (e.g. an empty table or an invalid period).
///
/// The amplitudes are then all zero anyway; the band only keeps ω and k positive so that
/// downstream terms such as the group velocity g/(2ω) stay finite.
const FALLBACK_BAND_RAD_S: (f64, f64) = (0.2, 2.0);

/// One regular, deep-water wave component of a realised sea.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WaveComponent {
    /// Circular frequency ω [rad/s].
    pub(crate) omega_rad_s: f64,
    /// Deep-water wavenumber k = ω²/g [rad/m].
    pub(crate) wavenumber_rad_m: f64,
    /// Amplitude a = √(2 S(ω) Δω) [m].
    pub(crate) amplitude_m: f64,
    /// Travel-to direction θ in the earth frame, clockwise from north [rad]. Not wrapped: only its
    /// cosine and sine are used.
    pub(crate) direction_to_rad: f64,
    /// Phase φ ∈ [0, 2π) [rad].
    pub(crate) phase_rad: f64,
}

/// A realised sea state: the wave components in ascending frequency.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SeaState {
    /// The components, one per frequency bin, in ascending ω.
    pub(crate) components: Vec<WaveComponent>,
}

/// ∫ S dω over [lo, lo + width] by Simpson's rule with 8 intervals.
fn bin_energy(spectrum: &Spectrum, lo: f64, width: f64) -> f64 {
    const N: usize = 8;
    let h = width / N as f64;
    let sum: f64 = (0..=N)
        .map(|k| {
            let weight = if k == 0 || k == N {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            weight * spectrum.density(lo + k as f64 * h).max(0.0)
        })
        .sum();
    sum * h / 3.0
}

impl SeaState {
    /// Realise `component_count` components of `spectrum` spread by `spreading` about
    /// `mean_direction_to_rad` (travel-to, clockwise from north).
    ///
    /// Discretisation:
    /// - band [ω_lo, ω_hi] = `spectrum.frequency_range(0.999)`: it drops 0.05 % of m₀ from each
    ///   tail, so E[Σ a²/2] = 0.999 m₀; the long ω⁻⁵ tail would otherwise take many components
    ///   for very little energy;
    /// - N equal bins of width Δω = (ω_hi − ω_lo)/N, and ω_i drawn uniformly inside bin i (a
    ///   jittered grid). The frequencies are then incommensurate, so neither the sea nor its
    ///   difference-frequency drift ever repeats. A uniform FFT grid repeats with period 2π/Δω
    ///   (`waves.md` §5, the OpenFAST WaveTMax caveat);
    /// - amplitude a_i from the energy of its bin, a_i²/2 = ∫_bin S dω, rather than the usual
    ///   S(ω_i) Δω of `waves.md` §5: with jittered ω_i the latter is only an unbiased estimate,
    ///   whose spread between seeds is 1.2 % of m₀ for JONSWAP γ = 3.3 at N = 200; with the bin
    ///   energy every realisation has Σ a²/2 = 0.999 m₀ (the band's share);
    /// - phase φ_i uniform in [0, 2π);
    /// - one direction per component, θ_i = mean + `spreading.sample(u_i)` (the OpenFAST "one
    ///   direction per frequency component" practice). It keeps the mean drift free of
    ///   cross-direction terms (`waves.md` §7).
    ///
    /// Draw order, fixed: for each component i = 0, 1, …, N−1 in turn, three `f64` draws from
    /// `rng`: the frequency jitter, then the phase, then the direction. All three are drawn even
    /// for a long-crested sea or a zero spectrum. The realisation therefore depends only on the
    /// rng state (use `seeding::stream(seed, run, Purpose::WavePhases)`), and changing the
    /// spreading does not change the frequencies or phases.
    ///
    /// A spectrum that is identically zero (H_s = 0) gives amplitudes of exactly 0.0.
    pub(crate) fn realise(
        spectrum: &Spectrum,
        spreading: &Spreading,
        mean_direction_to_rad: f64,
        component_count: usize,
        rng: &mut impl rand::Rng,
    ) -> SeaState {
        let (mut lo, mut hi) = spectrum.frequency_range(BAND_ENERGY_FRACTION);
        if !(lo >= 0.0 && hi > lo && hi.is_finite()) {
            (lo, hi) = FALLBACK_BAND_RAD_S;
        }
        let bin_width = if component_count > 0 {
            (hi - lo) / component_count as f64
        } else {
            0.0
        };
        let components = (0..component_count)
            .map(|i| {
                let jitter: f64 = rng.random();
                let phase_u: f64 = rng.random();
                let direction_u: f64 = rng.random();
                let omega = lo + (i as f64 + jitter) * bin_width;
                // The component carries the energy of its whole bin (Simpson, 8 intervals), so
                // that Σ a²/2 reproduces the band's m₀ for every seed rather than only on
                // average; max(0) so that a (mis-built) negative density gives a zero amplitude.
                let bin_lo = lo + i as f64 * bin_width;
                let variance = bin_energy(spectrum, bin_lo, bin_width).max(0.0);
                WaveComponent {
                    omega_rad_s: omega,
                    wavenumber_rad_m: omega * omega / GRAVITY_MPS2,
                    amplitude_m: (2.0 * variance).sqrt(),
                    direction_to_rad: mean_direction_to_rad + spreading.sample(direction_u),
                    phase_rad: std::f64::consts::TAU * phase_u,
                }
            })
            .collect();
        SeaState { components }
    }

    /// Surface elevation η [m] (positive up) at time t [s] and earth position (north, east) [m]:
    /// η = Σ a_i cos(ω_i t − k_i (x cos θ_i + y sin θ_i) + φ_i).
    #[cfg(test)]
    pub(crate) fn elevation(&self, t_s: f64, north_m: f64, east_m: f64) -> f64 {
        self.components
            .iter()
            .map(|c| {
                let (sin_t, cos_t) = c.direction_to_rad.sin_cos();
                let along = north_m * cos_t + east_m * sin_t;
                c.amplitude_m
                    * (c.omega_rad_s * t_s - c.wavenumber_rad_m * along + c.phase_rad).cos()
            })
            .sum()
    }

    /// Variance of the realised elevation Σ a_i²/2 [m²]: the realised m₀.
    #[cfg(test)]
    pub(crate) fn variance_m2(&self) -> f64 {
        self.components
            .iter()
            .map(|c| 0.5 * c.amplitude_m * c.amplitude_m)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::seeding::{Purpose, stream};
    use std::f64::consts::{FRAC_PI_2, PI, TAU};

    fn jonswap() -> Spectrum {
        Spectrum::jonswap(4.0, 10.0, 3.3)
    }

    #[test]
    fn realisation_is_deterministic_for_a_seed() {
        let sp = Spreading::cos_n(2.0);
        let a = SeaState::realise(
            &jonswap(),
            &sp,
            1.0,
            200,
            &mut stream(42, 3, Purpose::WavePhases),
        );
        let b = SeaState::realise(
            &jonswap(),
            &sp,
            1.0,
            200,
            &mut stream(42, 3, Purpose::WavePhases),
        );
        assert_eq!(a, b);
        let c = SeaState::realise(
            &jonswap(),
            &sp,
            1.0,
            200,
            &mut stream(42, 4, Purpose::WavePhases),
        );
        assert_ne!(a, c);
        // Bitwise: PartialEq on f64 would accept −0.0 == 0.0.
        for (x, y) in a.components.iter().zip(&b.components) {
            assert_eq!(x.omega_rad_s.to_bits(), y.omega_rad_s.to_bits());
            assert_eq!(x.phase_rad.to_bits(), y.phase_rad.to_bits());
            assert_eq!(x.direction_to_rad.to_bits(), y.direction_to_rad.to_bits());
        }
    }

    #[test]
    fn draw_order_is_jitter_phase_direction() {
        let spectrum = jonswap();
        let sp = Spreading::cos2s(4.0);
        let n = 50;
        let sea = SeaState::realise(
            &spectrum,
            &sp,
            0.5,
            n,
            &mut stream(9, 0, Purpose::WavePhases),
        );
        let mut rng = stream(9, 0, Purpose::WavePhases);
        let (lo, hi) = spectrum.frequency_range(0.999);
        let dw = (hi - lo) / n as f64;
        for (i, c) in sea.components.iter().enumerate() {
            let u_f: f64 = rng.random();
            let u_p: f64 = rng.random();
            let u_d: f64 = rng.random();
            assert_eq!(c.omega_rad_s, lo + (i as f64 + u_f) * dw);
            assert_eq!(c.phase_rad, TAU * u_p);
            assert_eq!(c.direction_to_rad, 0.5 + sp.sample(u_d));
            assert_eq!(
                c.amplitude_m,
                (2.0 * bin_energy(&spectrum, lo + i as f64 * dw, dw)).sqrt()
            );
            assert_eq!(c.wavenumber_rad_m, c.omega_rad_s.powi(2) / GRAVITY_MPS2);
            // Each frequency lies in its own bin.
            assert!(
                c.omega_rad_s >= lo + i as f64 * dw && c.omega_rad_s < lo + (i + 1) as f64 * dw
            );
        }
        // Changing the spreading changes only the directions.
        let long = SeaState::realise(
            &spectrum,
            &Spreading::LongCrested,
            0.5,
            n,
            &mut stream(9, 0, Purpose::WavePhases),
        );
        for (x, y) in sea.components.iter().zip(&long.components) {
            assert_eq!(
                (x.omega_rad_s, x.phase_rad, x.amplitude_m),
                (y.omega_rad_s, y.phase_rad, y.amplitude_m)
            );
        }
    }

    #[test]
    fn realised_variance_matches_m0() {
        // With the bin energy as a_i²/2, Σ a²/2 is the band's energy, 0.999 m₀ (the band drops
        // 0.05 % of m₀ at each end), for every seed, up to Simpson's error in the bins.
        let s = jonswap();
        let m0 = s.moments().m0;
        for (n, seed) in [(50, 1), (200, 2), (400, 3)] {
            let mut rng = stream(seed, 0, Purpose::WavePhases);
            let sea = SeaState::realise(&s, &Spreading::cos_n(2.0), 0.0, n, &mut rng);
            let ratio = sea.variance_m2() / m0;
            assert!((ratio - 0.999).abs() < 1e-4, "N = {n}: {ratio}");
        }
    }

    #[test]
    fn time_variance_of_elevation_matches_m0() {
        let s = jonswap();
        let m0 = s.moments().m0;
        let sea = SeaState::realise(
            &s,
            &Spreading::cos2s(5.0),
            0.3,
            200,
            &mut stream(1, 0, Purpose::WavePhases),
        );
        let dt = 0.5;
        let samples = (3.0 * 3600.0 / dt) as usize;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for k in 0..samples {
            let eta = sea.elevation(k as f64 * dt, 120.0, -40.0);
            sum += eta;
            sum2 += eta * eta;
        }
        let mean = sum / samples as f64;
        let var = sum2 / samples as f64 - mean * mean;
        assert!((var / m0 - 1.0).abs() < 0.05, "variance {var} vs m0 {m0}");
        assert!(mean.abs() < 0.05);
    }

    #[test]
    fn long_crested_directions_equal_the_mean() {
        let mean = 2.0 * PI / 3.0;
        let sea = SeaState::realise(
            &jonswap(),
            &Spreading::long_crested(),
            mean,
            100,
            &mut stream(5, 0, Purpose::WavePhases),
        );
        assert!(sea.components.iter().all(|c| c.direction_to_rad == mean));
    }

    #[test]
    fn spread_directions_follow_the_spreading() {
        let mean = 0.7;
        let sea = SeaState::realise(
            &jonswap(),
            &Spreading::cos_n(2.0),
            mean,
            4000,
            &mut stream(5, 0, Purpose::WavePhases),
        );
        let offsets: Vec<f64> = sea
            .components
            .iter()
            .map(|c| c.direction_to_rad - mean)
            .collect();
        assert!(offsets.iter().all(|d| d.abs() <= FRAC_PI_2));
        let mean_cos = offsets.iter().map(|d| d.cos()).sum::<f64>() / offsets.len() as f64;
        // E[cos Δθ] for cos² over ±π/2 is 8/(3π); sampling error ~ 0.15/√4000.
        assert!((mean_cos - 8.0 / (3.0 * PI)).abs() < 0.01, "{mean_cos}");
    }

    #[test]
    fn zero_height_gives_zero_amplitudes() {
        for s in [
            Spectrum::jonswap(0.0, 10.0, 3.3),
            Spectrum::pierson_moskowitz(0.0, 8.0),
            Spectrum::tabulated(vec![0.5, 1.0], vec![0.0, 0.0]),
            Spectrum::tabulated(vec![], vec![]),
            Spectrum::ittc(3.0, 0.0),
        ] {
            let sea = SeaState::realise(
                &s,
                &Spreading::cos2s(2.0),
                0.0,
                64,
                &mut stream(2, 0, Purpose::WavePhases),
            );
            assert_eq!(sea.components.len(), 64);
            assert!(sea.components.iter().all(|c| c.amplitude_m == 0.0), "{s:?}");
            assert!(
                sea.components
                    .iter()
                    .all(|c| c.omega_rad_s > 0.0 && c.wavenumber_rad_m > 0.0)
            );
            assert_eq!(sea.elevation(12.0, 3.0, 4.0), 0.0);
        }
        let empty = SeaState::realise(
            &jonswap(),
            &Spreading::LongCrested,
            0.0,
            0,
            &mut stream(2, 0, Purpose::WavePhases),
        );
        assert!(empty.components.is_empty());
        assert_eq!(empty.elevation(1.0, 0.0, 0.0), 0.0);
    }

    #[test]
    fn elevation_travels_towards_its_direction() {
        let omega: f64 = 0.6;
        let k = omega * omega / GRAVITY_MPS2;
        let c = omega / k;
        // Travelling to the east (θ = π/2).
        let sea = SeaState {
            components: vec![WaveComponent {
                omega_rad_s: omega,
                wavenumber_rad_m: k,
                amplitude_m: 1.5,
                direction_to_rad: FRAC_PI_2,
                phase_rad: 0.4,
            }],
        };
        let eta0 = sea.elevation(3.0, 10.0, 20.0);
        assert!((eta0 - 1.5 * (omega * 3.0 - k * 20.0 + 0.4).cos()).abs() < 1e-12);
        // Independent of north; the pattern moves east at the phase speed ω/k.
        assert!((sea.elevation(3.0, -500.0, 20.0) - eta0).abs() < 1e-9);
        assert!((sea.elevation(3.0 + 7.0, 10.0, 20.0 + 7.0 * c) - eta0).abs() < 1e-9);
        assert!((sea.elevation(3.0 + 7.0, 10.0, 20.0 - 7.0 * c) - eta0).abs() > 1e-3);
    }
}
