//! From a captive-test fit to a ship file: the added-mass correction between what the tests
//! measure and what weatherly's MMG hull model takes, and the edit of a ship file's `[hull]`
//! keys that keeps every comment and all formatting of the file.

use std::path::Path;

use super::{Coefficient, ComponentFit, FitError, captive_csv, fit_hull};
use crate::config::display::printable;
use crate::physics::hull::{Hull, MmgHull};
use crate::physics::ship::ShipModel;

/// The added-mass terms that captive tests measure as part of the hydrodynamic loads but that
/// weatherly's MMG hull adds itself from m'_x and m'_y (the terms m_y v r in X and −m_x u r
/// in Y of the MMG equations of motion, Yasukawa & Yoshimura 2015, J. Mar. Sci. Technol. 20):
/// the ship-file X'_vr and Y'_r exclude them. Non-dimensional on the MMG L·d basis (mass / (½ρL²d)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AddedMassCorrection {
    /// m'_x [-].
    pub(crate) surge_prime: f64,
    /// m'_y [-].
    pub(crate) sway_prime: f64,
}

impl AddedMassCorrection {
    /// The correction of `hull` in water of density `density_kg_m3` [kg/m³].
    pub(crate) fn of(hull: &MmgHull, density_kg_m3: f64) -> Self {
        let half_rho_l2d = 0.5 * density_kg_m3 * hull.lpp_m * hull.lpp_m * hull.draught_m;
        AddedMassCorrection {
            surge_prime: hull.added_mass_surge_kg / half_rho_l2d,
            sway_prime: hull.added_mass_sway_kg / half_rho_l2d,
        }
    }

    /// The value of a fitted coefficient as the ship file takes it: X'_vr − m'_y and
    /// Y'_r + m'_x, every other coefficient as fitted; `None` when it was not identified.
    pub fn ship_file_value(&self, c: &Coefficient) -> Option<f64> {
        let v = c.value?;
        Some(match c.name.as_str() {
            "x_vr" => v - self.sway_prime,
            "y_r" => v + self.surge_prime,
            _ => v,
        })
    }
}

/// A hull fit for one ship: the fits of each load component and the correction that turns
/// them into ship-file values.
#[derive(Debug, Clone, PartialEq)]
pub struct ShipHullFit {
    /// Test points used (after the exclusions).
    pub points: usize,
    /// The fits, per component.
    pub fits: Vec<ComponentFit>,
    /// The ship's added-mass correction.
    pub correction: AddedMassCorrection,
}

/// Why a ship's hull cannot be fitted.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ShipFitError {
    /// The ship's hull is not the MMG polynomial model that the fit identifies.
    #[error("`fit hull` fits the MMG polynomials; its [hull] is not model = \"mmg\"")]
    NotMmg,
    /// A captive-test file cannot be read; the message names the file and line.
    #[error(transparent)]
    Tests(#[from] crate::config::TableError),
    /// The least-squares fit failed.
    #[error(transparent)]
    Fit(#[from] FitError),
    /// An excluded kind that no test point has: a typo would otherwise exclude nothing.
    #[error(
        "--exclude-kind = {kind}: matches no test point; the tests have the kinds {}",
        present.join(", ")
    )]
    UnknownExclude {
        /// The kind as given (terminal-safe).
        kind: String,
        /// The kinds of the test points, in order of first appearance.
        present: Vec<String>,
    },
}

/// Fits the MMG hull polynomials of `ship` to the captive tests in the CSV files `tests`
/// ([`captive_csv`], converted to the MMG L·d basis with the ship's Lpp and draught), leaving
/// out the points whose kind is in `exclude_kinds`, and attaches the ship's added-mass
/// correction.
pub fn fit_ship_hull(
    ship: &ShipModel,
    tests: &[&Path],
    exclude_kinds: &[String],
) -> Result<ShipHullFit, ShipFitError> {
    let Hull::Mmg(hull) = &ship.hull else {
        return Err(ShipFitError::NotMmg);
    };
    let mut points = vec![];
    let mut present: Vec<String> = vec![];
    for path in tests {
        let (p, _) = captive_csv::read(path, ship.lpp_m, ship.draught_m)?;
        for point in &p {
            if !present.contains(&point.kind) {
                present.push(point.kind.clone());
            }
        }
        points.extend(p.into_iter().filter(|p| !exclude_kinds.contains(&p.kind)));
    }
    if let Some(kind) = exclude_kinds.iter().find(|k| !present.contains(k)) {
        return Err(ShipFitError::UnknownExclude {
            kind: printable(kind).into_owned(),
            present,
        });
    }
    Ok(ShipHullFit {
        points: points.len(),
        fits: fit_hull(&points)?,
        correction: AddedMassCorrection::of(hull, ship.density_kg_m3),
    })
}

/// One value to write into a ship file's `[hull]`.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedValue {
    /// Ship-file key, e.g. `y_v`.
    pub(crate) key: String,
    /// Value as the ship file takes it (added-mass corrected) [-].
    pub(crate) value: f64,
    /// Standard error of the fit [-].
    pub(crate) standard_error: f64,
}

impl ShipHullFit {
    /// The identified coefficients that a ship file's `[hull]` takes, as it takes them. X'_0
    /// is left out (resistance belongs to `[resistance]`), and so are the roll terms (`k_*`,
    /// not keys of the MMG hull section).
    pub fn ship_file_values(&self) -> Vec<FittedValue> {
        self.fits
            .iter()
            .flat_map(|f| &f.coefficients)
            .filter(|c| c.name != "x_0" && !c.name.starts_with("k_"))
            .filter_map(|c| {
                Some(FittedValue {
                    key: c.name.clone(),
                    value: self.correction.ship_file_value(c)?,
                    standard_error: c.standard_error?,
                })
            })
            .collect()
    }
}

/// Why a ship file's `[hull]` keys cannot be replaced.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HullEditError {
    /// The text is not TOML.
    #[error("not valid TOML: {0}")]
    Parse(String),
    /// The file has no `[hull]` table.
    #[error("no [hull] section")]
    NoHull,
    /// A fitted key is not in the `[hull]` table (the edit replaces keys, never adds them).
    #[error("no `{0}` key in its [hull] section to replace")]
    MissingKey(String),
}

/// `text` with the `[hull]` keys of `values` replaced, each value written to 6 decimals with a
/// trailing comment giving its standard error and `source`; everything else, comments and
/// formatting included, stays as it was.
pub fn write_hull_keys(
    text: &str,
    values: &[FittedValue],
    source: &str,
) -> Result<String, HullEditError> {
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| HullEditError::Parse(e.to_string()))?;
    let hull = doc
        .get_mut("hull")
        .and_then(toml_edit::Item::as_table_like_mut)
        .ok_or(HullEditError::NoHull)?;
    for v in values {
        let item = hull
            .get_mut(&v.key)
            .filter(|i| i.is_value())
            .ok_or_else(|| HullEditError::MissingKey(v.key.clone()))?;
        // Parsed from its text, the number keeps the 6-decimal spelling.
        let mut number: toml_edit::Value = format!("{:.6}", v.value)
            .parse()
            .expect("a formatted finite f64 is a TOML float");
        number.decor_mut().set_prefix(" ");
        number.decor_mut().set_suffix(format!(
            "  # fitted: ±{:.2e} (weatherly fit hull, {source})",
            v.standard_error
        ));
        *item = toml_edit::Item::Value(number);
    }
    Ok(doc.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_keeps_comments_and_other_keys() {
        let text = "# a ship\n[ship]\nname = \"x\"  # keep\n\n[hull]\nmodel = \"mmg\"  # basis\n\
                    # the sway derivative\ny_v = -0.3   # from the paper\nn_v = -0.1\n\n\
                    [hull.low_speed]\ny_v = 9.0\n";
        let values = [FittedValue {
            key: "y_v".into(),
            value: -0.3154321,
            standard_error: 0.0012,
        }];
        let out = write_hull_keys(text, &values, "t.csv").unwrap();
        assert_eq!(
            out,
            "# a ship\n[ship]\nname = \"x\"  # keep\n\n[hull]\nmodel = \"mmg\"  # basis\n\
             # the sway derivative\ny_v = -0.315432  # fitted: ±1.20e-3 (weatherly fit hull, t.csv)\n\
             n_v = -0.1\n\n[hull.low_speed]\ny_v = 9.0\n"
        );
        let missing = [FittedValue {
            key: "n_r".into(),
            ..values[0].clone()
        }];
        assert_eq!(
            write_hull_keys(text, &missing, "t.csv"),
            Err(HullEditError::MissingKey("n_r".into()))
        );
        assert_eq!(
            write_hull_keys("[ship]\n", &values, "t.csv"),
            Err(HullEditError::NoHull)
        );
    }

    #[test]
    fn correction_moves_only_the_munk_terms() {
        let c = AddedMassCorrection {
            surge_prime: 0.02,
            sway_prime: 0.2,
        };
        let coef = |name: &str| Coefficient {
            name: name.into(),
            value: Some(1.0),
            standard_error: Some(0.1),
        };
        assert_eq!(c.ship_file_value(&coef("x_vr")), Some(0.8));
        assert_eq!(c.ship_file_value(&coef("y_r")), Some(1.02));
        assert_eq!(c.ship_file_value(&coef("n_r")), Some(1.0));
        let none = Coefficient {
            value: None,
            ..coef("y_v")
        };
        assert_eq!(c.ship_file_value(&none), None);
    }
}
