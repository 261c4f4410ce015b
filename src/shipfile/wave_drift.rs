//! The `[drift]` section of a ship file: where the ship's second-order wave data come from.
//!
//! - `model = "empirical"`: generated from the hull form, SNNM (Liu & Papanikolaou 2020) for the
//!   surge drift at any heading and speed, and the Faltinsen et al. (1980) short-wave asymptote
//!   (with the finite-draught factor of seed eq. 30) for sway and yaw; no roll moment (the
//!   reflected-wave pressure acts at the waterline, so about the waterline origin K = 0).
//! - `model = "table"`: a drift-table CSV ([`super::wave_drift_csv`]), path relative to the ship file.
//! - `model = "wamit"`: WAMIT `.8`/`.9` mean drift (zero speed) and optionally a `.12d` QTF.

use std::path::Path;

use serde::Deserialize;

use super::{InputFile, wamit, wave_drift_csv};
use crate::config::{Check, FileError, FileKind};
use crate::physics::wave_drift::{
    QuadraticTransferFunction, WAVE_DRIFT_DOF, WaveDriftData, WaveDriftTable,
};
use crate::physics::wave_drift_empirical::{HullForm, SpeedTerm, Waterline, snnm_surge_drift};
use crate::units::GRAVITY_MPS2;

/// Frequencies of a generated table: 0.10 to 3.00 rad/s every 0.05 rad/s (wavelengths from
/// 6.8 m to 6 km: covers every ship and sea state of interest; SNNM and the short-wave formula
/// both fade to zero in long waves).
pub(crate) fn empirical_frequencies() -> Vec<f64> {
    (2..=60).map(|k| k as f64 * 0.05).collect()
}

/// Headings of a generated table: −170° to 180° every 10°.
pub(crate) fn empirical_headings() -> Vec<f64> {
    (-17..=18).map(|k| (k as f64 * 10.0).to_radians()).collect()
}

/// Speeds of a generated table [m/s]: 0 to 10 m/s (19.4 kn).
pub(crate) const EMPIRICAL_SPEEDS_MPS: [f64; 9] = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0];

/// `[drift]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub(crate) enum RawWaveDrift {
    /// SNNM + Faltinsen from the hull form.
    Empirical {
        /// Length of entrance L_E [m]: from the forward perpendicular to where the waterline
        /// reaches 99 % of the beam.
        entrance_length_m: f64,
        /// Length of run L_R [m], the same at the stern.
        run_length_m: f64,
        /// Draught at the forward perpendicular [m] (default: the mean draught).
        draught_fore_m: Option<f64>,
        /// Draught at the aft perpendicular [m] (default: the mean draught).
        draught_aft_m: Option<f64>,
    },
    /// A drift-table CSV.
    Table {
        /// Path, relative to the ship file.
        file: String,
    },
    /// WAMIT output.
    Wamit {
        /// `.8` (momentum) or `.9` (pressure) mean-drift file, relative to the ship file.
        mean_file: String,
        /// Optional `.12d` difference-frequency QTF.
        qtf_file: Option<String>,
        /// WAMIT's ULEN [m].
        length_m: f64,
        /// Position of the WAMIT body origin forward of midship [m] (loads are moved to midship).
        origin_forward_of_midship_m: f64,
        /// Depth of the WAMIT origin below the waterline [m] (usually 0).
        #[serde(default)]
        origin_depth_m: f64,
    },
}

/// What the empirical model needs besides `[drift]`.
pub(crate) struct HullParticulars {
    /// Lpp [m].
    pub(crate) lpp_m: f64,
    /// Beam [m].
    pub(crate) beam_m: f64,
    /// Mean draught [m].
    pub(crate) draught_m: f64,
    /// Block coefficient [-].
    pub(crate) block_coefficient: f64,
    /// Pitch radius of gyration over Lpp [-].
    pub(crate) pitch_gyration_lpp: f64,
    /// Water density [kg/m³].
    pub(crate) density_kg_m3: f64,
}

fn invalid(path: &Path, key: &str, value: impl std::fmt::Display, allowed: &str) -> FileError {
    Check::new(FileKind::Ship, path).invalid(key, value, allowed)
}

/// The hull form for the empirical drift formulas.
pub(crate) fn hull_form(
    path: &Path,
    hull: &HullParticulars,
    entrance_length_m: f64,
    run_length_m: f64,
    draught_fore_m: Option<f64>,
    draught_aft_m: Option<f64>,
) -> Result<HullForm, FileError> {
    let l = hull.lpp_m;
    let c = Check::new(FileKind::Ship, path);
    let check = |key: &str, v: f64, lo: f64, hi: f64| c.within(key, v, lo, hi);
    let entrance = check("drift.entrance_length_m", entrance_length_m, 0.0, 0.6 * l)?;
    let run = check("drift.run_length_m", run_length_m, 0.0, 0.6 * l)?;
    if entrance + run > l {
        return Err(invalid(
            path,
            "drift.run_length_m",
            run,
            &format!("entrance + run must not exceed Lpp ({l} m)"),
        ));
    }
    let d = hull.draught_m;
    Ok(HullForm {
        lpp_m: l,
        beam_m: hull.beam_m,
        draught_fore_m: check(
            "drift.draught_fore_m",
            draught_fore_m.unwrap_or(d),
            0.05,
            3.0 * d,
        )?,
        draught_aft_m: check(
            "drift.draught_aft_m",
            draught_aft_m.unwrap_or(d),
            0.05,
            3.0 * d,
        )?,
        block_coefficient: hull.block_coefficient,
        pitch_gyration_lpp: hull.pitch_gyration_lpp,
        entrance_length_m: entrance,
        run_length_m: run,
    })
}

/// The empirical drift table of a hull form on the standard grid.
pub(crate) fn empirical_table(form: &HullForm, density_kg_m3: f64) -> WaveDriftTable {
    let waterline = Waterline::from_hull(form);
    let omegas = empirical_frequencies();
    let headings = empirical_headings();
    let mut values = Vec::with_capacity(EMPIRICAL_SPEEDS_MPS.len() * headings.len() * omegas.len());
    for &u in &EMPIRICAL_SPEEDS_MPS {
        for &beta in &headings {
            for &w in &omegas {
                let short = waterline.drift(w, u, beta, density_kg_m3, SpeedTerm::HeadingCosine);
                let surge = snnm_surge_drift(form, w, u, beta, density_kg_m3);
                values.push([surge, short.sway_n_m2, 0.0, short.yaw_nm_m2]);
            }
        }
    }
    WaveDriftTable {
        speeds_mps: EMPIRICAL_SPEEDS_MPS.to_vec(),
        headings_rad: headings,
        omegas_rad_s: omegas,
        values,
    }
}

/// Resolves `[drift]` for the ship file at `path`, recording in `read` the files it reads.
pub(crate) fn resolve(
    raw: &RawWaveDrift,
    path: &Path,
    hull: &HullParticulars,
    read: &mut Vec<InputFile>,
) -> Result<WaveDriftData, FileError> {
    let beside = |file: &str| path.parent().unwrap_or(Path::new(".")).join(file);
    match raw {
        RawWaveDrift::Empirical {
            entrance_length_m,
            run_length_m,
            draught_fore_m,
            draught_aft_m,
        } => {
            let form = hull_form(
                path,
                hull,
                *entrance_length_m,
                *run_length_m,
                *draught_fore_m,
                *draught_aft_m,
            )?;
            Ok(WaveDriftData {
                table: empirical_table(&form, hull.density_kg_m3),
                qtf: None,
                source: format!(
                    "empirical: SNNM surge, Faltinsen short-wave sway/yaw (L_E {entrance_length_m} m, L_R {run_length_m} m)"
                ),
            })
        }
        RawWaveDrift::Table { file } => {
            let full = beside(file);
            let bad = |e: crate::config::TableError| {
                invalid(path, "drift.file", format!("\"{file}\""), &e.to_string())
            };
            let text = wave_drift_csv::read_text(&full).map_err(bad)?;
            read.push(InputFile::of(&full, &text));
            let table = wave_drift_csv::parse(&text, &full.display().to_string()).map_err(bad)?;
            Ok(WaveDriftData {
                table,
                qtf: None,
                source: format!("table {}", full.display()),
            })
        }
        RawWaveDrift::Wamit {
            mean_file,
            qtf_file,
            length_m,
            origin_forward_of_midship_m,
            origin_depth_m,
        } => {
            let scaling = wamit::WamitScaling {
                length_m: *length_m,
                density_kg_m3: hull.density_kg_m3,
                gravity_mps2: GRAVITY_MPS2,
            };
            let (x_o, z_o) = (*origin_forward_of_midship_m, *origin_depth_m);
            // Moments about midship: N_mid = N_o + x_o·Y, K_mid = K_o − z_o·Y.
            let to_midship =
                |v: [f64; WAVE_DRIFT_DOF]| [v[0], v[1], v[2] - z_o * v[1], v[3] + x_o * v[1]];
            // What is wrong with the mean-drift file, reading it or in its grid.
            let bad_mean_file = |e: &dyn std::fmt::Display| {
                invalid(
                    path,
                    "drift.mean_file",
                    format!("\"{mean_file}\""),
                    &e.to_string(),
                )
            };
            let mean_path = beside(mean_file);
            let text = wamit::read_text(&mean_path).map_err(|e| bad_mean_file(&e))?;
            read.push(InputFile::of(&mean_path, &text));
            let mean = wamit::parse_mean_drift(&text, &mean_path.display().to_string(), &scaling)
                .map_err(|e| bad_mean_file(&e))?;
            let (nh, no) = (mean.headings_rad.len(), mean.omegas_rad_s.len());
            let mut values = Vec::with_capacity(nh * no);
            for h in 0..nh {
                for o in 0..no {
                    let i = h * no + o;
                    values.push(to_midship([
                        mean.surge[i],
                        mean.sway[i],
                        mean.roll[i],
                        mean.yaw[i],
                    ]));
                }
            }
            let table = WaveDriftTable {
                speeds_mps: vec![0.0],
                headings_rad: mean.headings_rad.clone(),
                omegas_rad_s: mean.omegas_rad_s.clone(),
                values,
            };
            table.validate().map_err(|e| bad_mean_file(&e))?;
            let qtf = match qtf_file {
                None => None,
                Some(file) => {
                    let bad_qtf_file = |e: wamit::WamitError| {
                        invalid(
                            path,
                            "drift.qtf_file",
                            format!("\"{file}\""),
                            &e.to_string(),
                        )
                    };
                    let qtf_path = beside(file);
                    let text = wamit::read_text(&qtf_path).map_err(bad_qtf_file)?;
                    read.push(InputFile::of(&qtf_path, &text));
                    let q = wamit::parse_difference_qtf(
                        &text,
                        &qtf_path.display().to_string(),
                        &scaling,
                    )
                    .map_err(bad_qtf_file)?;
                    let n = q.omegas_rad_s.len();
                    let values = (0..q.headings_rad.len() * n * n)
                        .map(|i| {
                            let re = to_midship([
                                q.surge[i][0],
                                q.sway[i][0],
                                q.roll[i][0],
                                q.yaw[i][0],
                            ]);
                            let im = to_midship([
                                q.surge[i][1],
                                q.sway[i][1],
                                q.roll[i][1],
                                q.yaw[i][1],
                            ]);
                            std::array::from_fn(|d| [re[d], im[d]])
                        })
                        .collect();
                    Some(QuadraticTransferFunction {
                        omegas_rad_s: q.omegas_rad_s,
                        headings_rad: q.headings_rad,
                        values,
                    })
                }
            };
            Ok(WaveDriftData {
                table,
                qtf,
                source: format!(
                    "WAMIT {mean_file}{}",
                    qtf_file
                        .as_ref()
                        .map_or(String::new(), |f| format!(" + {f}"))
                ),
            })
        }
    }
}
