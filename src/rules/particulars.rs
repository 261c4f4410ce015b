//! The ship's particulars for the rules: what the IMO checks need beyond the equations of
//! motion (ship type, deadweight, EEDI design data). Ship-file resolution builds them beside
//! the physics' [`crate::physics::ship::ShipModel`]; the rules take both.

use serde::{Deserialize, Serialize};

use super::eedi::EediInputs;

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

    /// The type spelled `name` in a ship file, if any.
    pub fn parse(name: &str) -> Option<ShipType> {
        Self::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The allowed spellings, comma-separated, for error messages.
    pub(crate) fn names() -> String {
        Self::ALL.map(ShipType::name).join(", ")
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
            assert_eq!(ShipType::parse(t.name()), Some(t));
        }
        assert_eq!(ShipType::parse("ro_ro_cargo"), None);
        assert!(ShipType::names().starts_with("tanker, bulk_carrier, "));
    }
}
