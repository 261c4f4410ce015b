//! From a run's point in the unit hypercube to its sea state, wind and initial conditions.
//!
//! The hypercube coordinates are laid out once ([`super::resolve::ENVIRONMENT_DIMENSIONS`]
//! for the environment, then [`super::resolve::SCENARIO_DIMENSIONS`] per scenario), so a
//! run's sea state is the same for every variant and power level: common random numbers.
//! The wave phases and gusts come from the run's own random streams (seed, run index).

use std::f64::consts::{PI, TAU};
use std::path::PathBuf;

use crate::envfile::{EnvironmentSpec, Sea, WaveSpec, WindSpec};
use crate::environment::scatter::peak_period_from_zero_crossing;
use crate::environment::spectrum::{Spectrum, Spreading, default_jonswap_gamma};
use crate::physics::ship::ShipModel;
use crate::rules::level2::adverse_conditions;
use crate::units::GRAVITY_MPS2;

use super::resolve::{
    ENVIRONMENT_DIMENSIONS, EnvironmentModel, EscapeSides, JonswapGamma, SCENARIO_DIMENSIONS,
    SeaModel, SpectrumShape, StudyScenario, WindSpeedModel,
};
use crate::config::vocabulary::SpreadingModel;

/// The environment of one run for one ship, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SeaDraw {
    /// Significant wave height [m].
    pub(crate) hs_m: f64,
    /// Peak period [s].
    pub(crate) tp_s: f64,
    /// Zero-crossing period of the scatter cell [s] (NaN when not drawn from a scatter diagram).
    pub(crate) tz_s: f64,
    /// JONSWAP γ [-] (1 for Pierson–Moskowitz).
    pub(crate) gamma: f64,
    /// Spreading exponent [-] (NaN when long-crested).
    pub(crate) spreading_exponent: f64,
    /// True direction the waves come from [rad, in [0, 2π)].
    pub(crate) wave_from_rad: f64,
    /// Mean wind speed at 10 m [m/s].
    pub(crate) wind_speed_mps: f64,
    /// True direction the wind comes from [rad, in [0, 2π)].
    pub(crate) wind_from_rad: f64,
    /// Scatter cell index (−1 when not drawn from a scatter diagram).
    pub(crate) scatter_cell: i64,
}

/// The initial conditions of one scenario in one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ScenarioDraw {
    /// Weather-on-bow angle at the start [rad].
    pub(crate) initial_on_bow_rad: f64,
    /// Weather-on-bow angle to hold or reach [rad].
    pub(crate) target_on_bow_rad: f64,
    /// Initial speed [m/s].
    pub(crate) initial_speed_mps: f64,
}

/// Ratio U₁₉.₅/U₁₀ of the 1/7 power-law profile, (19.5/10)^(1/7) (a project choice [R]).
const U195_OVER_U10: f64 = 1.100_0;

/// The 10-m wind speed of a fully developed Pierson–Moskowitz sea of height `hs_m`:
/// H_s = 0.21 U₁₉.₅²/g (Pierson & Moskowitz 1964), referred to 10 m by the 1/7 power law.
pub(crate) fn fully_developed_wind_mps(hs_m: f64) -> f64 {
    (GRAVITY_MPS2 * hs_m.max(0.0) / 0.21).sqrt() / U195_OVER_U10
}

/// The DNV-RP-C205 γ of a scatter cell's sea state, which gives T_z where the rule needs T_p:
/// the γ consistent with the T_p it implies. T_p falls as γ rises and the rule's γ falls as T_p
/// rises, so iterating from Pierson–Moskowitz (γ = 1) rises monotonically to the smallest
/// consistent γ (at most 5).
fn scatter_rule_gamma(hs_m: f64, tz_s: f64) -> f64 {
    let mut gamma = 1.0;
    for _ in 0..50 {
        let next = default_jonswap_gamma(hs_m, peak_period_from_zero_crossing(tz_s, gamma));
        if (next - gamma).abs() <= 1e-9 {
            return next;
        }
        gamma = next;
    }
    gamma
}

impl EnvironmentModel {
    /// The environment for `ship` at hypercube point `u` (its first
    /// [`ENVIRONMENT_DIMENSIONS`] coordinates are used).
    pub(crate) fn draw(&self, u: &[f64], ship: &ShipModel) -> SeaDraw {
        let (adverse_hs, adverse_wind) = adverse_conditions(ship.lpp_m);
        // γ given (or prescribed by the sea model), or None for the DNV-RP-C205 rule.
        let given_gamma = match (self.spectrum, &self.gamma) {
            (SpectrumShape::PiersonMoskowitz, _) => Some(1.0),
            (SpectrumShape::Jonswap, JonswapGamma::Sampled(g)) => Some(g.value(u[3])),
            (SpectrumShape::Jonswap, JonswapGamma::Dnv) => None,
        };
        let (hs_m, tp_s, tz_s, gamma, scatter_cell) = match &self.sea {
            SeaModel::ImoAdverse { tp_s } => {
                let tp_s = tp_s.value(u[0]);
                let gamma = given_gamma.unwrap_or_else(|| default_jonswap_gamma(adverse_hs, tp_s));
                (adverse_hs, tp_s, f64::NAN, gamma, -1)
            }
            SeaModel::Distributions { hs_m, tp_s } => {
                let (hs_m, tp_s) = (hs_m.value(u[0]), tp_s.value(u[1]));
                let gamma = given_gamma.unwrap_or_else(|| default_jonswap_gamma(hs_m, tp_s));
                (hs_m, tp_s, f64::NAN, gamma, -1)
            }
            SeaModel::Scatter { diagram } => {
                let s = diagram.sample(u[0], u[1], u[2]);
                let gamma = given_gamma.unwrap_or_else(|| scatter_rule_gamma(s.hs_m, s.tz_s));
                (
                    s.hs_m,
                    peak_period_from_zero_crossing(s.tz_s, gamma),
                    s.tz_s,
                    gamma,
                    s.cell_index as i64,
                )
            }
        };
        let spreading_exponent = match self.spreading {
            SpreadingModel::LongCrested => f64::NAN,
            _ => self.spreading_exponent.value(u[4]),
        };
        let wave_from_rad = self.wave_from_rad.value(u[5]).rem_euclid(TAU);
        let wind_speed_mps = match &self.wind_speed {
            WindSpeedModel::ImoAdverse => adverse_wind,
            WindSpeedModel::Sampled(s) => s.value(u[6]),
            WindSpeedModel::PiersonMoskowitz => fully_developed_wind_mps(hs_m),
        };
        let wind_from_rad = (wave_from_rad + self.wind_relative_rad.value(u[7])).rem_euclid(TAU);
        SeaDraw {
            hs_m,
            tp_s,
            tz_s,
            gamma,
            spreading_exponent,
            wave_from_rad,
            wind_speed_mps,
            wind_from_rad,
            scatter_cell,
        }
    }

    /// The environment specification of a draw; its random streams come from (`seed`, run
    /// index) when it is realised ([`EnvironmentSpec::weather_for`]).
    pub(crate) fn spec(&self, draw: &SeaDraw, seed: u64) -> EnvironmentSpec {
        let spectrum = match self.spectrum {
            SpectrumShape::Jonswap => Spectrum::jonswap(draw.hs_m, draw.tp_s, draw.gamma),
            SpectrumShape::PiersonMoskowitz => Spectrum::pierson_moskowitz(draw.hs_m, draw.tp_s),
        };
        let spreading = match self.spreading {
            SpreadingModel::LongCrested => Spreading::long_crested(),
            SpreadingModel::CosN => Spreading::cos_n(draw.spreading_exponent),
            SpreadingModel::Cos2s => Spreading::cos2s(draw.spreading_exponent),
        };
        let waves = (draw.hs_m > 0.0).then(|| WaveSpec {
            sea: Sea::Irregular(spectrum),
            spreading,
            mean_direction_to_rad: (draw.wave_from_rad + PI).rem_euclid(TAU),
            components: self.components,
            drift: self.drift,
            drift_coefficients: self.drift_coefficients,
        });
        let wind = (draw.wind_speed_mps > 0.0).then(|| WindSpec {
            mean_speed_mps: draw.wind_speed_mps,
            direction_to_rad: (draw.wind_from_rad + PI).rem_euclid(TAU),
            gust: self.gust,
            reference_height_m: 10.0,
            gust_components: self.gust_components,
        });
        EnvironmentSpec {
            seed,
            waves,
            wind,
            source: PathBuf::from("<study environment>"),
        }
    }
}

impl StudyScenario {
    /// The initial conditions of scenario number `index` at hypercube point `u`.
    pub(crate) fn draw(&self, index: usize, u: &[f64]) -> ScenarioDraw {
        let base = ENVIRONMENT_DIMENSIONS + SCENARIO_DIMENSIONS * index;
        // Both sides: the lower half of the angle's coordinate is the port side, its upper half
        // starboard, each stretched back over [0, 1) so the drawn angle keeps its distribution
        // on either side (and a stratified design stays stratified within each side). The
        // port half runs backwards, so that the angle rises with the coordinate: −max … −min,
        // then min … max.
        let (u_initial, mirrored) = match self.sides {
            EscapeSides::Starboard => (u[base], false),
            EscapeSides::Port => (u[base], true),
            EscapeSides::Both if u[base] < 0.5 => (1.0 - 2.0 * u[base], true),
            EscapeSides::Both => (2.0 * u[base] - 1.0, false),
        };
        let side = if mirrored { -1.0 } else { 1.0 };
        let initial = side * self.initial_on_bow_rad.value(u_initial);
        // A target that is the initial angle by definition uses the same coordinate.
        let target = if self.target_on_bow_rad == self.initial_on_bow_rad {
            initial
        } else {
            side * self.target_on_bow_rad.value(u[base + 1])
        };
        ScenarioDraw {
            initial_on_bow_rad: initial,
            target_on_bow_rad: target,
            initial_speed_mps: self.initial_speed_mps.value(u[base + 2]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nightly(edit: impl Fn(String) -> String) -> crate::study::resolve::Study {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
        let text = edit(std::fs::read_to_string(dir.join("nightly.toml")).unwrap());
        crate::study::resolve::resolve_text(
            &text,
            std::path::Path::new("nightly.toml"),
            &crate::study::resolve::FileSource::Disk(dir),
        )
        .unwrap()
    }

    #[test]
    fn an_escape_starts_on_both_sides_of_the_bow_by_default() {
        // nightly's escape draws 60-150 deg; a single-screw ship is not symmetric, so half the
        // runs start with the weather on the port bow (-150 ... -60 deg).
        let study = nightly(|t| t.replace("runs = 12", "runs = 200"));
        let angles: Vec<f64> = (0..200)
            .map(|i| {
                let u = study.sampling.sampler.point(i);
                study.scenarios[0]
                    .draw(0, &u)
                    .initial_on_bow_rad
                    .to_degrees()
            })
            .collect();
        let port = angles.iter().filter(|a| **a < 0.0).count();
        assert_eq!(port, 100, "a Latin hypercube halves the coordinate exactly");
        for a in &angles {
            assert!((60.0..=150.0).contains(&a.abs()), "{a}");
        }
        // Each side still spans the whole range (stratified within the side).
        for side in [-1.0, 1.0] {
            let on: Vec<f64> = angles
                .iter()
                .map(|a| a * side)
                .filter(|a| *a > 0.0)
                .collect();
            let (lo, hi) = on
                .iter()
                .fold((f64::MAX, f64::MIN), |(l, h), a| (l.min(*a), h.max(*a)));
            assert!(lo < 62.0 && hi > 148.0, "{side}: {lo} {hi}");
        }
        // The advance (±30 deg) is drawn as written; a mirrored escape's target is mirrored.
        let u = study.sampling.sampler.point(3);
        let d = study.scenarios[1].draw(1, &u);
        assert_eq!(d.initial_on_bow_rad, d.target_on_bow_rad);
        // The side depends only on the run's point: the same run is the same escape.
        let again = nightly(|t| t.replace("runs = 12", "runs = 200"));
        let u = again.sampling.sampler.point(17);
        assert_eq!(
            again.scenarios[0]
                .draw(0, &u)
                .initial_on_bow_rad
                .to_degrees(),
            angles[17]
        );
        // `sides` chooses one side.
        let starboard = nightly(|t| {
            t.replace("runs = 12", "runs = 200").replace(
                "kind = \"escape\"",
                "kind = \"escape\"\nsides = \"starboard\"",
            )
        });
        let port = nightly(|t| {
            t.replace("runs = 12", "runs = 200")
                .replace("kind = \"escape\"", "kind = \"escape\"\nsides = \"port\"")
        });
        for i in 0..200 {
            let u = starboard.sampling.sampler.point(i);
            let s = starboard.scenarios[0].draw(0, &u).initial_on_bow_rad;
            let p = port.scenarios[0].draw(0, &u).initial_on_bow_rad;
            assert!(s > 0.0 && p == -s, "{s} {p}");
        }
    }

    #[test]
    fn fully_developed_wind_follows_pierson_moskowitz() {
        // H_s = 0.21 U19.5²/g: U19.5 = 20 m/s gives H_s = 8.56 m.
        let hs = 0.21 * 20.0 * 20.0 / GRAVITY_MPS2;
        assert!((fully_developed_wind_mps(hs) * U195_OVER_U10 - 20.0).abs() < 1e-9);
        assert!((U195_OVER_U10 - 1.95f64.powf(1.0 / 7.0)).abs() < 1e-3);
    }

    #[test]
    fn scatter_gamma_is_consistent_with_its_peak_period() {
        // Steep (γ = 5), intermediate and swell-like (γ = 1) cells.
        for (hs, tz) in [(8.0, 7.5), (4.0, 7.5), (5.0, 8.5), (2.0, 11.5)] {
            let g = scatter_rule_gamma(hs, tz);
            let tp = peak_period_from_zero_crossing(tz, g);
            assert!(
                (default_jonswap_gamma(hs, tp) - g).abs() < 1e-6,
                "{hs} {tz}: {g}"
            );
            assert!((1.0..=5.0).contains(&g), "{g}");
        }
    }
}
