//! The ship's particulars for the rules: what the IMO checks need beyond the equations of
//! motion (ship type, deadweight, EEDI design data). Ship-file resolution builds them beside
//! the physics' [`crate::physics::ship::ShipModel`]; the rules take both.

use serde::{Deserialize, Serialize};

/// Ship type, the closed vocabulary of `ship.ship_type` in ship files. The Level 1 minimum
/// power lines (MEPC.232(65) as amended) exist for [`ShipType::Tanker`],
/// [`ShipType::BulkCarrier`] and [`ShipType::CombinationCarrier`]; the EEDI reference lines
/// (MARPOL Annex VI reg. 24 Table 2) for every type but [`ShipType::Other`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShipType {
    /// Tanker.
    Tanker,
    /// Bulk carrier.
    BulkCarrier,
    /// Combination carrier (Level 1 uses the tanker line).
    CombinationCarrier,
    /// Container ship.
    ContainerShip,
    /// Gas carrier (other than LNG carrier).
    GasCarrier,
    /// LNG carrier.
    LngCarrier,
    /// General cargo ship.
    GeneralCargo,
    /// Refrigerated cargo carrier.
    RefrigeratedCargo,
    /// Any other ship: no minimum power line and no EEDI reference line here.
    Other,
}

impl ShipType {
    /// Every type, in the order the README lists them.
    pub(crate) const ALL: [ShipType; 9] = [
        ShipType::Tanker,
        ShipType::BulkCarrier,
        ShipType::CombinationCarrier,
        ShipType::ContainerShip,
        ShipType::GasCarrier,
        ShipType::LngCarrier,
        ShipType::GeneralCargo,
        ShipType::RefrigeratedCargo,
        ShipType::Other,
    ];

    /// The ship-file spelling (the serde name).
    pub(crate) fn name(self) -> &'static str {
        match self {
            ShipType::Tanker => "tanker",
            ShipType::BulkCarrier => "bulk_carrier",
            ShipType::CombinationCarrier => "combination_carrier",
            ShipType::ContainerShip => "container_ship",
            ShipType::GasCarrier => "gas_carrier",
            ShipType::LngCarrier => "lng_carrier",
            ShipType::GeneralCargo => "general_cargo",
            ShipType::RefrigeratedCargo => "refrigerated_cargo",
            ShipType::Other => "other",
        }
    }
}

impl std::fmt::Display for ShipType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The particulars of one ship that the rules need and the physics does not.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Particulars {
    /// Ship type (`ship.ship_type`), if given.
    pub ship_type: Option<ShipType>,
    /// Deadweight [t] (`ship.deadweight_t`), if given.
    pub deadweight_t: Option<f64>,
    /// EEDI/EEXI design data (capacity, fuels, SFC, correction factors) from the ship file's
    /// `[eedi]` section, if given; see [`super::eedi::assess`].
    pub(crate) eedi: Option<EediInputs>,
}

/// Fuels with a conversion factor C_F (MEPC.364(79) §2.2.1), as the ship file's `eedi.fuel`
/// names them (read as a `config` word).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Fuel {
    /// Diesel / gas oil (ISO 8217 DMX–DMB): `mdo`, also read as `mgo`.
    #[serde(rename = "mdo", alias = "mgo")]
    DieselGasOil,
    /// Light fuel oil: `lfo`.
    #[serde(rename = "lfo")]
    LightFuelOil,
    /// Heavy fuel oil: `hfo`.
    #[serde(rename = "hfo")]
    HeavyFuelOil,
    /// LPG, propane.
    LpgPropane,
    /// LPG, butane.
    LpgButane,
    /// Ethane.
    Ethane,
    /// Liquefied natural gas.
    Lng,
    /// Methanol.
    Methanol,
    /// Ethanol.
    Ethanol,
}

impl Fuel {
    /// C_F [t CO₂ / t fuel] (MEPC.364(79), 2022 EEDI Calculation Guidelines, §2.2.1 table).
    pub(crate) fn carbon_factor(self) -> f64 {
        match self {
            Fuel::DieselGasOil => 3.206,
            Fuel::LightFuelOil => 3.151,
            Fuel::HeavyFuelOil => 3.114,
            Fuel::LpgPropane => 3.000,
            Fuel::LpgButane => 3.030,
            Fuel::Ethane => 2.927,
            Fuel::Lng => 2.750,
            Fuel::Methanol => 1.375,
            Fuel::Ethanol => 1.913,
        }
    }
}

/// The design data of the attained index that the physics does not give. Built by ship-file
/// resolution (`[eedi]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct EediInputs {
    /// Capacity [t]: deadweight for cargo ships, 70 % of deadweight for container ships
    /// ([`super::eedi::capacity_t`]); the ship file may override it.
    pub(crate) capacity_t: f64,
    /// C_F of the main-engine fuel [t CO₂/t fuel] (default HFO, 3.114 [M]).
    pub(crate) cf_main: f64,
    /// C_F of the auxiliary-engine fuel [t CO₂/t fuel] (default diesel/gas oil, 3.206 [M]).
    pub(crate) cf_aux: f64,
    /// SFC of the main engine at 75 % MCR [g/kWh] (NOx Technical File value in practice).
    pub(crate) sfc_main_g_per_kwh: f64,
    /// SFC of the auxiliary engines at 50 % of their MCR [g/kWh].
    pub(crate) sfc_aux_g_per_kwh: f64,
    /// P_AE [kW], if given; otherwise the rule [`super::eedi::p_ae_kw`] from ΣMCR_ME.
    pub(crate) aux_power_kw: Option<f64>,
    /// f_j, ship-specific design elements (ice class, shuttle tankers, …) [-], default 1.
    pub(crate) f_j: f64,
    /// f_w, weather factor [-], default 1 (no weather factor claimed).
    pub(crate) f_w: f64,
    /// f_i, capacity factor (ice class, voluntary structural enhancement, CSR) [-], default 1.
    pub(crate) f_i: f64,
    /// f_c, cubic capacity correction (chemical tankers, gas carriers, …) [-], default 1.
    pub(crate) f_c: f64,
    /// f_l, general cargo ships with cranes [-], default 1.
    pub(crate) f_l: f64,
    /// f_m, IA Super / IA ice class (1.05, MEPC.314(74) [M]) [-], default 1.
    pub(crate) f_m: f64,
    /// V_ref [kn] as given by the designer (e.g. from the speed trial or model test); `None`:
    /// computed from the ship model (see [`super::eedi::assess`]).
    pub(crate) reference_speed_kn: Option<f64>,
}

impl EediInputs {
    /// Inputs with the default fuels (main HFO, auxiliaries diesel/gas oil), the rule P_AE,
    /// all correction factors 1 and a computed V_ref.
    #[cfg(test)]
    pub(crate) fn new(capacity_t: f64, sfc_main_g_per_kwh: f64, sfc_aux_g_per_kwh: f64) -> Self {
        EediInputs {
            capacity_t,
            cf_main: Fuel::HeavyFuelOil.carbon_factor(),
            cf_aux: Fuel::DieselGasOil.carbon_factor(),
            sfc_main_g_per_kwh,
            sfc_aux_g_per_kwh,
            aux_power_kw: None,
            f_j: 1.0,
            f_w: 1.0,
            f_i: 1.0,
            f_c: 1.0,
            f_l: 1.0,
            f_m: 1.0,
            reference_speed_kn: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_the_serde_spellings() {
        for t in ShipType::ALL {
            assert_eq!(
                serde_json::to_value(t).unwrap(),
                serde_json::Value::from(t.name())
            );
            let back: ShipType = serde_json::from_value(t.name().into()).unwrap();
            assert_eq!(back, t);
        }
        assert!(serde_json::from_value::<ShipType>("ro_ro_cargo".into()).is_err());
    }
}
