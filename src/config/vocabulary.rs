//! The words of every closed choice in the input files, each concept one enum with one spelling
//! and one default, used by every file that has the key.
//!
//! | concept | key (environment file / study file) | words (default first) | other spellings accepted |
//! |---|---|---|---|
//! | wave spectrum | `waves.spectrum.model` / `environment.spectrum` | [`SpectrumModel`] | |
//! | directional spreading | `waves.spreading.model` / `environment.spreading` | `long_crested`, `cos_2s`, `cos_n` | `none`, `cos2s`, `cosn` |
//! | gust spectrum | `wind.gust` / `environment.gust` | `npd`, `none`, `davenport` | |
//! | second-order wave loads | `waves.drift` / `environment.drift` | `newman`, `mean`, `qtf` | |
//! | study sea-state model | `environment.model` | `imo_adverse`, `scatter`, `distributions` | |
//! | study wind from the sea | `environment.wind_speed_from` | `pierson_moskowitz`, `imo_adverse` | |
//! | scenario | `scenarios.kind` | [`ScenarioKind`] | |
//! | speed criterion | `scenarios.criteria.speed_measure` | [`SpeedMeasure`] | |
//! | adaptive integrator pair | `scenarios.integrator` | [`AdaptiveMethod`]: `dormand_prince`, `bogacki_shampine` | |
//! | sampling design | `sampling.design` | `monte_carlo`, `latin_hypercube`, `sobol` (required) | |
//! | confidence interval | `sampling.interval` | `wilson` (default), `clopper_pearson` | |
//! | engine envelope (ship file) | `engine.envelope` | `continuous`, `transient` | |
//! | low-speed cross-flow (ship file) | `hull.low_speed.cross_flow` | `yoshimura`, `hoerner` | |
//! | Blendermann wind ship type (ship file) | `wind.ship_type` (with `model = "blendermann"`) | [`BlendermannShipType`]: `car_carrier`, …, `tender` (required) | |
//! | ship type (ship file) | `ship.ship_type` | `tanker`, `bulk_carrier`, `combination_carrier`, `container_ship`, `gas_carrier`, `lng_carrier`, `general_cargo`, `refrigerated_cargo`, `other` (optional: without it no Level 1 or EEDI) | |
//! | EEDI fuel (ship file) | `eedi.fuel` | [`Fuel`]: `mdo`, `lfo`, `hfo`, `lpg_propane`, `lpg_butane`, `ethane`, `lng`, `methanol`, `ethanol` (optional: without it C_F defaults to HFO main, diesel auxiliary) | `mgo` (= `mdo`) |
//!
//! The ship file's model choices (`resistance`, `propeller.open_water`, `propeller.wake`,
//! `rudder`, `drift`, `wind`) and the study's `distribution` are serde-tagged enums of their own
//! sections, each defined once where its data is read ([`crate::shipfile::raw`],
//! `crate::study::distribution::Distribution`). The study's design and interval are the
//! serde enums `study::sampling::Design` and `study::stats::IntervalMethod`, defined with the
//! sampling and the statistics (a layer above this one); the study resolution gives them
//! [`Word`].
//!
//! Words are read with [`crate::config::Check::word`], so that an unknown word is reported
//! with the file, the dotted key and the allowed words.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::environment::gust::GustSpectrum;
use crate::maneuver::simulate::AdaptiveMethod;
use crate::physics::engine::EnvelopeLine;
use crate::physics::waves::{DriftCoefficientUpdate, WaveDriftMode};
use crate::physics::wind::BlendermannShipType;
use crate::rules::ShipType;
use crate::rules::eedi::Fuel;
pub(crate) use crate::scenario::ScenarioKind;
pub(crate) use crate::scenario::criteria::SpeedMeasure;

/// A closed set of words: serde gives the spelling (and any older spelling as an alias),
/// [`Word::ALL`] the list shown in messages.
pub(crate) trait Word: Copy + Serialize + DeserializeOwned + 'static {
    /// Every word, in the order messages list them.
    const ALL: &'static [Self];

    /// The word as written in files.
    fn word(self) -> String {
        match serde_json::to_value(self) {
            Ok(serde_json::Value::String(s)) => s,
            other => unreachable!("a vocabulary word serialises to a string, not {other:?}"),
        }
    }

    /// The value of `s`, its own spelling or an accepted older one.
    fn from_word(s: &str) -> Option<Self> {
        use serde::de::value::{Error, StrDeserializer};
        Self::deserialize(StrDeserializer::<Error>::new(s)).ok()
    }

    /// `"a", "b" or "c"`, for messages.
    fn allowed() -> String {
        let words: Vec<String> = Self::ALL
            .iter()
            .map(|w| format!("\"{}\"", w.word()))
            .collect();
        match words.split_last() {
            Some((last, [])) => last.clone(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
            None => String::new(),
        }
    }
}

/// The wave spectrum. Environment files give its parameters in `[waves.spectrum]` (tagged by
/// `model`); studies sample the parametric ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum SpectrumModel {
    /// JONSWAP (Hasselmann et al. 1973), the North Sea fetch-limited spectrum.
    #[default]
    Jonswap,
    /// Pierson–Moskowitz (1964), a fully developed sea.
    PiersonMoskowitz,
    /// Bretschneider (two-parameter, H_s and T_p).
    Bretschneider,
    /// ITTC (two-parameter, H_s and T_1).
    Ittc,
    /// Ochi–Hubble (1976) six-parameter, two families.
    OchiHubble,
    /// A tabulated S(ω).
    Tabulated,
    /// One regular wave (environment files only).
    Regular,
}

impl Word for SpectrumModel {
    const ALL: &'static [Self] = &[
        SpectrumModel::Jonswap,
        SpectrumModel::PiersonMoskowitz,
        SpectrumModel::Bretschneider,
        SpectrumModel::Ittc,
        SpectrumModel::OchiHubble,
        SpectrumModel::Tabulated,
        SpectrumModel::Regular,
    ];
}

/// Directional spreading of the wave energy about the mean direction. The default is none
/// (long-crested): a spread sea needs its exponent, which has no neutral value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub(crate) enum SpreadingModel {
    /// All energy travels in the mean direction.
    #[default]
    #[serde(rename = "long_crested", alias = "none")]
    LongCrested,
    /// Longuet-Higgins et al. (1963) cos-2s: D(θ) ∝ cos^{2s}(θ/2) over ±180°.
    #[serde(rename = "cos_2s", alias = "cos2s")]
    Cos2s,
    /// cosⁿ θ over ±90°; n = 2 is the cos² rule of MEPC.1/Circ.850/Rev.3 and IACS Rec. 34.
    #[serde(rename = "cos_n", alias = "cosn")]
    CosN,
}

impl Word for SpreadingModel {
    const ALL: &'static [Self] = &[
        SpreadingModel::LongCrested,
        SpreadingModel::Cos2s,
        SpreadingModel::CosN,
    ];
}

/// The gust spectrum of the along-wind speed. The default is NPD, the spectrum ISO 19901-1 and
/// DNV-RP-C205 §2.3 recommend for wind over the sea (steady wind is `none`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum GustModel {
    /// NPD / Frøya.
    #[default]
    Npd,
    /// No gusts: the mean wind only.
    None,
    /// Davenport (1961), with the open-sea surface drag coefficient κ = 0.005.
    Davenport,
}

impl Word for GustModel {
    const ALL: &'static [Self] = &[GustModel::Npd, GustModel::None, GustModel::Davenport];
}

impl From<GustModel> for GustSpectrum {
    fn from(g: GustModel) -> Self {
        match g {
            GustModel::Npd => GustSpectrum::Npd,
            GustModel::None => GustSpectrum::None,
            // κ = 0.005: Davenport's (1961) surface drag coefficient for open, unobstructed
            // terrain, used for the open sea as well.
            GustModel::Davenport => GustSpectrum::Davenport {
                surface_drag_coefficient_kappa: 0.005,
            },
        }
    }
}

impl Word for WaveDriftMode {
    const ALL: &'static [Self] = &[
        WaveDriftMode::Newman,
        WaveDriftMode::Mean,
        WaveDriftMode::FullQtf,
    ];
}

impl Word for DriftCoefficientUpdate {
    const ALL: &'static [Self] = &[
        DriftCoefficientUpdate::PerStep,
        DriftCoefficientUpdate::PerEvaluation,
        DriftCoefficientUpdate::InterpolatedInTime,
    ];
}

/// How a study draws its sea states (required: no default).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum SeaModelKind {
    /// MEPC.1/Circ.850/Rev.3 adverse conditions for the ship's Lpp.
    ImoAdverse,
    /// A scatter diagram over (H_s, T_z).
    Scatter,
    /// Independent distributions of H_s and T_p.
    Distributions,
}

impl Word for SeaModelKind {
    const ALL: &'static [Self] = &[
        SeaModelKind::ImoAdverse,
        SeaModelKind::Scatter,
        SeaModelKind::Distributions,
    ];
}

/// Where a study's wind speed comes from when it is not sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum WindSpeedFrom {
    /// The 10-m wind of a fully developed Pierson–Moskowitz sea of the sampled H_s.
    PiersonMoskowitz,
    /// The Rev.3 adverse-conditions wind for the ship's Lpp.
    ImoAdverse,
}

impl Word for WindSpeedFrom {
    const ALL: &'static [Self] = &[WindSpeedFrom::PiersonMoskowitz, WindSpeedFrom::ImoAdverse];
}

impl Word for EnvelopeLine {
    const ALL: &'static [Self] = &[EnvelopeLine::Continuous, EnvelopeLine::Transient];
}

/// The cross-flow drag constants of the unified low-speed hull model (required).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum CrossFlow {
    /// Yoshimura's regression of the constants on L/d and L/B.
    Yoshimura,
    /// Hoerner's cross-flow drag coefficient with strip theory (C_r = 1).
    Hoerner,
}

impl Word for AdaptiveMethod {
    const ALL: &'static [Self] = &[
        AdaptiveMethod::DormandPrince,
        AdaptiveMethod::BogackiShampine,
    ];
}

impl Word for CrossFlow {
    const ALL: &'static [Self] = &[CrossFlow::Yoshimura, CrossFlow::Hoerner];
}

impl Word for BlendermannShipType {
    const ALL: &'static [Self] = &BlendermannShipType::ALL;
}

impl Word for Fuel {
    const ALL: &'static [Self] = &[
        Fuel::DieselGasOil,
        Fuel::LightFuelOil,
        Fuel::HeavyFuelOil,
        Fuel::LpgPropane,
        Fuel::LpgButane,
        Fuel::Ethane,
        Fuel::Lng,
        Fuel::Methanol,
        Fuel::Ethanol,
    ];
}

impl Word for ShipType {
    const ALL: &'static [Self] = &ShipType::ALL;
}

impl Word for ScenarioKind {
    const ALL: &'static [Self] = &[
        ScenarioKind::Escape,
        ScenarioKind::AdvanceIntoWeather,
        ScenarioKind::CourseKeeping,
    ];
}

impl Word for SpeedMeasure {
    const ALL: &'static [Self] = &[SpeedMeasure::Headway, SpeedMeasure::MadeGood];
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trips<T: Word + PartialEq + std::fmt::Debug>() {
        for &w in T::ALL {
            assert_eq!(T::from_word(&w.word()), Some(w), "{}", w.word());
        }
        assert_eq!(T::from_word("no-such-word"), None);
    }

    #[test]
    fn every_word_reads_back() {
        round_trips::<SpectrumModel>();
        round_trips::<SpreadingModel>();
        round_trips::<GustModel>();
        round_trips::<WaveDriftMode>();
        round_trips::<DriftCoefficientUpdate>();
        round_trips::<SeaModelKind>();
        round_trips::<WindSpeedFrom>();
        round_trips::<EnvelopeLine>();
        round_trips::<CrossFlow>();
        round_trips::<ScenarioKind>();
        round_trips::<SpeedMeasure>();
        round_trips::<ShipType>();
        round_trips::<BlendermannShipType>();
        round_trips::<Fuel>();
    }

    #[test]
    fn ship_file_spellings_are_kept() {
        // The spellings ship files used before these were enums.
        assert_eq!(
            BlendermannShipType::from_word("cargo_vessel_container_on_deck"),
            Some(BlendermannShipType::CargoVesselContainerOnDeck)
        );
        assert_eq!(
            BlendermannShipType::from_word("lng_tanker"),
            Some(BlendermannShipType::LngTanker)
        );
        assert_eq!(
            BlendermannShipType::from_word("tanker_in_ballast"),
            Some(BlendermannShipType::TankerInBallast)
        );
        assert_eq!(Fuel::from_word("mdo"), Some(Fuel::DieselGasOil));
        assert_eq!(Fuel::from_word("mgo"), Some(Fuel::DieselGasOil));
        assert_eq!(Fuel::from_word("lfo"), Some(Fuel::LightFuelOil));
        assert_eq!(Fuel::from_word("hfo"), Some(Fuel::HeavyFuelOil));
        assert_eq!(Fuel::from_word("lpg_propane"), Some(Fuel::LpgPropane));
        assert_eq!(Fuel::from_word("coal"), None);
    }

    #[test]
    fn one_spelling_older_ones_accepted() {
        assert_eq!(SpreadingModel::CosN.word(), "cos_n");
        assert_eq!(SpreadingModel::Cos2s.word(), "cos_2s");
        assert_eq!(
            SpreadingModel::from_word("cosn"),
            Some(SpreadingModel::CosN)
        );
        assert_eq!(
            SpreadingModel::from_word("cos2s"),
            Some(SpreadingModel::Cos2s)
        );
        assert_eq!(
            SpreadingModel::from_word("none"),
            Some(SpreadingModel::LongCrested)
        );
        assert_eq!(
            SpreadingModel::allowed(),
            "\"long_crested\", \"cos_2s\" or \"cos_n\""
        );
        assert_eq!(GustModel::default(), GustModel::Npd);
        assert_eq!(SpreadingModel::default(), SpreadingModel::LongCrested);
    }
}
