//! The `[wind]` section of a ship file: the ship's wind-load coefficients and windage.
//!
//! - `model = "fujiwara"`: Fujiwara et al. (2005) regression; no heel coefficient is
//!   published, so K_w = 0;
//! - `model = "blendermann"`: Blendermann (1994) with a ship type from his table
//!   ([`BlendermannShipType`], a `config` word);
//! - `model = "table"`: the user's C_X, C_Y, C_K, C_N over the apparent wind angle 0–180°
//!   (coming from, 0 = head wind, weatherly signs: C_X > 0 forward, C_Y > 0 to starboard,
//!   C_K > 0 starboard down, C_N > 0 bow to starboard, for wind from starboard), mirrored for
//!   wind from port.

use std::path::Path;

use serde::Deserialize;

use crate::config::check::list;
use crate::config::{Check, FileError, FileKind};
use crate::physics::wind::{
    BlendermannInputs, BlendermannShipType, DEFAULT_AIR_DENSITY_KG_M3, FujiwaraInputs,
    WindLoadModel, WindTable,
};

/// `[wind]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
#[allow(missing_docs)] // keys documented in README.md, "Ship file format"
pub(crate) enum RawWind {
    Fujiwara {
        length_m: f64,
        frontal_area_m2: f64,
        lateral_area_m2: f64,
        superstructure_lateral_area_m2: f64,
        superstructure_height_m: f64,
        lateral_centroid_height_m: f64,
        lateral_centroid_x_m: f64,
        air_density_kg_m3: Option<f64>,
    },
    Blendermann {
        ship_type: String,
        frontal_area_m2: f64,
        lateral_area_m2: f64,
        length_overall_m: f64,
        lateral_centroid_height_m: f64,
        lateral_centroid_x_m: f64,
        air_density_kg_m3: Option<f64>,
    },
    Table {
        angle_deg: Vec<f64>,
        c_x: Vec<f64>,
        c_y: Vec<f64>,
        c_k: Vec<f64>,
        c_n: Vec<f64>,
        frontal_area_m2: f64,
        lateral_area_m2: f64,
        length_m: f64,
        air_density_kg_m3: Option<f64>,
    },
}

/// Resolves `[wind]`; `beam_m` and `lpp_m` bound the inputs.
pub(crate) fn resolve(
    raw: &RawWind,
    path: &Path,
    beam_m: f64,
    lpp_m: f64,
) -> Result<WindLoadModel, FileError> {
    let c = Check::new(FileKind::Ship, path);
    let err = |key: &str, value: String, allowed: String| {
        c.invalid(&format!("wind.{key}"), value, allowed)
    };
    let range = |key: &str, v: f64, lo: f64, hi: f64| c.within(&format!("wind.{key}"), v, lo, hi);
    let area = |key: &str, v: f64| range(key, v, 1.0, 10.0 * lpp_m * lpp_m);
    let density = |v: Option<f64>| {
        range(
            "air_density_kg_m3",
            v.unwrap_or(DEFAULT_AIR_DENSITY_KG_M3),
            0.9,
            1.5,
        )
    };
    let mut model = match raw {
        RawWind::Fujiwara {
            length_m,
            frontal_area_m2,
            lateral_area_m2,
            superstructure_lateral_area_m2,
            superstructure_height_m,
            lateral_centroid_height_m,
            lateral_centroid_x_m,
            air_density_kg_m3,
        } => {
            let mut m = WindLoadModel::fujiwara(FujiwaraInputs {
                length_m: range("length_m", *length_m, 0.5 * lpp_m, 1.5 * lpp_m)?,
                breadth_m: beam_m,
                frontal_area_m2: area("frontal_area_m2", *frontal_area_m2)?,
                lateral_area_m2: area("lateral_area_m2", *lateral_area_m2)?,
                superstructure_lateral_area_m2: range(
                    "superstructure_lateral_area_m2",
                    *superstructure_lateral_area_m2,
                    0.0,
                    *lateral_area_m2,
                )?,
                superstructure_height_m: range(
                    "superstructure_height_m",
                    *superstructure_height_m,
                    0.1,
                    lpp_m,
                )?,
                lateral_centroid_height_m: range(
                    "lateral_centroid_height_m",
                    *lateral_centroid_height_m,
                    0.0,
                    *superstructure_height_m,
                )?,
                lateral_centroid_x_m: range(
                    "lateral_centroid_x_m",
                    *lateral_centroid_x_m,
                    -lpp_m,
                    lpp_m,
                )?,
            });
            m.air_density_kg_m3 = density(*air_density_kg_m3)?;
            m
        }
        RawWind::Blendermann {
            ship_type,
            frontal_area_m2,
            lateral_area_m2,
            length_overall_m,
            lateral_centroid_height_m,
            lateral_centroid_x_m,
            air_density_kg_m3,
        } => {
            let kind: BlendermannShipType = c.word("wind.ship_type", ship_type)?;
            let mut m = WindLoadModel::blendermann(BlendermannInputs {
                coefficients: kind.coefficients(),
                frontal_area_m2: area("frontal_area_m2", *frontal_area_m2)?,
                lateral_area_m2: area("lateral_area_m2", *lateral_area_m2)?,
                length_overall_m: range(
                    "length_overall_m",
                    *length_overall_m,
                    0.5 * lpp_m,
                    1.5 * lpp_m,
                )?,
                centroid_height_m: range(
                    "lateral_centroid_height_m",
                    *lateral_centroid_height_m,
                    0.0,
                    lpp_m,
                )?,
                centroid_x_m: range("lateral_centroid_x_m", *lateral_centroid_x_m, -lpp_m, lpp_m)?,
            });
            m.air_density_kg_m3 = density(*air_density_kg_m3)?;
            m
        }
        RawWind::Table {
            angle_deg,
            c_x,
            c_y,
            c_k,
            c_n,
            frontal_area_m2,
            lateral_area_m2,
            length_m,
            air_density_kg_m3,
        } => {
            let n = angle_deg.len();
            for (name, v) in [("c_x", c_x), ("c_y", c_y), ("c_k", c_k), ("c_n", c_n)] {
                if v.len() != n {
                    return Err(err(
                        name,
                        format!("{} values", v.len()),
                        format!("needs one value per angle_deg entry ({n})"),
                    ));
                }
            }
            let rows = (0..n).map(|i| [c_x[i], c_y[i], c_k[i], c_n[i]]).collect();
            let table = WindTable::new(angle_deg.iter().map(|a| a.to_radians()).collect(), rows)
                .map_err(|m| err("angle_deg", list(angle_deg), m.to_string()))?;
            let mut m = WindLoadModel::table(
                table,
                area("frontal_area_m2", *frontal_area_m2)?,
                area("lateral_area_m2", *lateral_area_m2)?,
                range("length_m", *length_m, 0.5 * lpp_m, 1.5 * lpp_m)?,
            );
            m.air_density_kg_m3 = density(*air_density_kg_m3)?;
            m
        }
    };
    model.reference_x_m = 0.0;
    Ok(model)
}
