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
    LazyWaveDriftTable, QuadraticTransferFunction, WAVE_DRIFT_DOF, WaveDriftData, WaveDriftTable,
};
use crate::physics::wave_drift_empirical::HullForm;
use crate::units::GRAVITY_MPS2;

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

/// Moves the phase reference of one difference-frequency QTF element T(ω_i, ω_j; β_w) from the
/// WAMIT origin, `x_o` \[m\] forward of midship, to midship.
///
/// WAMIT refers the phase of every load to the incident wave at the origin of its coordinates
/// (WAMIT User Manual, v7, ch. 3: the incident wave is Re{A e^{iωt} e^{−iK(x cos β + y sin β)}}
/// and loads are given relative to it; the `.12d` QTF relative to the two waves there), while
/// weatherly's sea gives each component's phase at midship O (see [`crate::physics::waves`]).
/// A component travelling at β_w relative to the ship reaches a point x_o forward of O with
/// the phase ϑ_o = ϑ_O − k·x_o·cos β_w, so with η = Re Σ A_i e^{iϑ_i} the slow drift
/// Re Σ A_i A_j T_o,ij e^{i(ϑ_o,i − ϑ_o,j)} equals Re Σ A_i A_j T_ij e^{i(ϑ_O,i − ϑ_O,j)} with
/// T_ij = T_o,ij·e^{−i(k_i − k_j)·x_o·cos β_w}. The heading's cosine is the same in WAMIT's and
/// weatherly's axes (β_w = −β_WAMIT). The wavenumbers are deep-water, k = ω²/g, as weatherly's
/// sea is (`environment::sea`); the factor is 1 on the diagonal (k_i = k_j), so mean drift is
/// unaffected. A vertical offset of the origin does not change the phase (plane waves), only
/// the roll moment's lever.
pub(crate) fn qtf_phase_to_midship(
    element: [[f64; 2]; WAVE_DRIFT_DOF],
    omega_i_rad_s: f64,
    omega_j_rad_s: f64,
    heading_rad: f64,
    origin_forward_of_midship_m: f64,
) -> [[f64; 2]; WAVE_DRIFT_DOF] {
    let k = |w: f64| w * w / GRAVITY_MPS2;
    let shift =
        -(k(omega_i_rad_s) - k(omega_j_rad_s)) * origin_forward_of_midship_m * heading_rad.cos();
    let (s, c) = shift.sin_cos();
    element.map(|[re, im]| [re * c - im * s, re * s + im * c])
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
                // Checked now, built when first read (a calm-water run never reads it).
                table: LazyWaveDriftTable::empirical(form, hull.density_kg_m3),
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
                table: LazyWaveDriftTable::given(table),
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
            // The origin offsets move the moments and the QTF phases (k·x_o): a value in the
            // wrong units would silently scramble both, so both must lie within the hull.
            let check = Check::new(FileKind::Ship, path);
            let x_o = check.within(
                "drift.origin_forward_of_midship_m",
                *origin_forward_of_midship_m,
                -hull.lpp_m,
                hull.lpp_m,
            )?;
            let z_o = check.within(
                "drift.origin_depth_m",
                *origin_depth_m,
                -hull.lpp_m,
                hull.lpp_m,
            )?;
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
                        .map(|cell| {
                            let (h, i, j) = (cell / (n * n), (cell / n) % n, cell % n);
                            let element: [[f64; 2]; WAVE_DRIFT_DOF] =
                                [q.surge[cell], q.sway[cell], q.roll[cell], q.yaw[cell]];
                            let shifted = qtf_phase_to_midship(
                                element,
                                q.omegas_rad_s[i],
                                q.omegas_rad_s[j],
                                q.headings_rad[h],
                                x_o,
                            );
                            let re = to_midship(shifted.map(|c| c[0]));
                            let im = to_midship(shifted.map(|c| c[1]));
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
                table: LazyWaveDriftTable::given(table),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::sea::WaveComponent;
    use crate::physics::waves::{WaveDrift, WaveDriftMode};
    use std::f64::consts::PI;

    const RHO: f64 = 1025.0;

    /// Frequencies of the synthetic body [rad/s] and its headings β_w \[rad\] (weatherly's,
    /// 0 following, π head, +π/2 travelling to starboard).
    const OMEGAS: [f64; 4] = [0.35, 0.5, 0.65, 0.8];
    const HEADINGS_DEG: [f64; 3] = [-150.0, 60.0, 180.0];

    /// A difference-frequency QTF about midship, in weatherly's axes, phase referred to the
    /// wave at midship: (X, Y, K, N) as (re, im), with T(j, i) = conj T(i, j) and a real
    /// diagonal. Smooth made-up numbers of the right size for a 300 m hull (N/m², N·m/m²).
    fn qtf_at_midship(beta: f64, i: usize, j: usize) -> [[f64; 2]; 4] {
        let (wi, wj) = (OMEGAS[i], OMEGAS[j]);
        let mean = 0.5 * (wi + wj);
        let diff = wi - wj;
        let base = [
            -2.0e5 * mean * (1.0 + beta.cos()),
            1.5e5 * mean * beta.sin(),
            3.0e5 * mean * beta.sin(),
            -4.0e6 * mean * (2.0 * beta).sin(),
        ];
        // The imaginary part is odd in (ω_i − ω_j), so that T(j, i) = conj T(i, j).
        let odd = [4.0e5, -2.0e5, 1.0e5, 6.0e6];
        std::array::from_fn(|d| [base[d] * (1.0 + 0.3 * diff * diff), odd[d] * diff])
    }

    /// The WAMIT `.8` and `.12d` text of that body as a BEM code reports it with its origin at
    /// `x_o` forward of midship and `z_o` below the waterline, ULEN = 1 m: moments about that
    /// origin (N_o = N_mid − x_o·Y, K_o = K_mid + z_o·Y), phases referred to the incident wave
    /// at that origin (T_o = T_mid·e^{+i(k_i − k_j)·x_o·cos β}, the inverse of what the reader
    /// must apply), WAMIT axes (y to port, z up: Y and N flip, BETA = −β_w) and F̄ = F/(ρ g).
    fn wamit_files(x_o: f64, z_o: f64) -> (String, String) {
        let (mut mean, mut qtf) = (String::new(), String::new());
        let k = |w: f64| w * w / GRAVITY_MPS2;
        for &deg in &HEADINGS_DEG {
            let beta = deg.to_radians();
            let beta_wamit = -deg;
            for (i, &omega_i) in OMEGAS.iter().enumerate() {
                for (j, &omega_j) in OMEGAS.iter().enumerate() {
                    let t = qtf_at_midship(beta, i, j);
                    let phase = (k(omega_i) - k(omega_j)) * x_o * beta.cos();
                    let (s, c) = phase.sin_cos();
                    let shifted: [[f64; 2]; 4] =
                        t.map(|[re, im]| [re * c - im * s, re * s + im * c]);
                    let about_origin = [
                        shifted[0],
                        shifted[1],
                        [
                            shifted[2][0] + z_o * shifted[1][0],
                            shifted[2][1] + z_o * shifted[1][1],
                        ],
                        [
                            shifted[3][0] - x_o * shifted[1][0],
                            shifted[3][1] - x_o * shifted[1][1],
                        ],
                    ];
                    for (d, mode, sign) in [(0, 1, 1.0), (1, 2, -1.0), (2, 4, 1.0), (3, 6, -1.0)] {
                        let [re, im] = about_origin[d].map(|v| sign * v / (RHO * GRAVITY_MPS2));
                        let (per_i, per_j) = (2.0 * PI / omega_i, 2.0 * PI / omega_j);
                        let modulus = re.hypot(im);
                        qtf.push_str(&format!(
                            "{per_i:.15e} {per_j:.15e} {beta_wamit} {beta_wamit} {mode} {modulus:.15e} 0 {re:.15e} {im:.15e}\n"
                        ));
                        if i == j {
                            mean.push_str(&format!(
                                "{per_i:.15e} {beta_wamit} {beta_wamit} {mode} {:.15e} 0 {re:.15e} 0\n",
                                re.abs()
                            ));
                        }
                    }
                }
            }
        }
        (mean, qtf)
    }

    fn hull() -> HullParticulars {
        HullParticulars {
            lpp_m: 320.0,
            beam_m: 58.0,
            draught_m: 20.8,
            block_coefficient: 0.81,
            pitch_gyration_lpp: 0.25,
            density_kg_m3: RHO,
        }
    }

    /// Writes the files for a WAMIT origin at (`x_o`, `z_o`) and reads them back as a ship
    /// file's `[drift]` would.
    fn resolved(tag: &str, x_o: f64, z_o: f64) -> WaveDriftData {
        let dir =
            std::env::temp_dir().join(format!("weatherly-qtf-origin-{}-{tag}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (mean, qtf) = wamit_files(x_o, z_o);
        std::fs::write(dir.join("body.8"), mean).unwrap();
        std::fs::write(dir.join("body.12d"), qtf).unwrap();
        let raw = RawWaveDrift::Wamit {
            mean_file: "body.8".into(),
            qtf_file: Some("body.12d".into()),
            length_m: 1.0,
            origin_forward_of_midship_m: x_o,
            origin_depth_m: z_o,
        };
        let mut read = Vec::new();
        let data = resolve(&raw, &dir.join("ship.toml"), &hull(), &mut read).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        data
    }

    /// The slowly varying load of a long-crested sea on the body, synthesised by
    /// [`WaveDrift`] in full-QTF mode, at midship held at the earth origin, heading north.
    fn slow_drift_series(data: &WaveDriftData, beta: f64) -> Vec<[f64; 4]> {
        let components: Vec<WaveComponent> = OMEGAS
            .iter()
            .enumerate()
            .map(|(m, &w)| WaveComponent {
                omega_rad_s: w,
                wavenumber_rad_m: w * w / GRAVITY_MPS2,
                amplitude_m: 1.0 + 0.25 * m as f64,
                direction_to_rad: beta,
                phase_rad: 1.7 * m as f64 + 0.3,
            })
            .collect();
        let drift = WaveDrift::new(
            &data.table,
            data.qtf.as_ref(),
            &components,
            WaveDriftMode::FullQtf,
        );
        assert_eq!(drift.mode(), WaveDriftMode::FullQtf);
        (0..200)
            .map(|s| drift.loads_at(s as f64 * 3.1, 0.0, 0.0, 0.0, 0.0))
            .collect()
    }

    #[test]
    fn moving_the_wamit_origin_leaves_the_slowly_varying_force_unchanged() {
        // The same body, reported with its WAMIT origin at the stern quarter and forward of
        // the bow quarter (and at two depths): after the reader moves the moments and the
        // phase reference to midship, the QTFs and the slow-drift time series agree.
        let aft = resolved("aft", -120.0, 0.0);
        let fore = resolved("fore", 95.0, 8.0);
        let at_midship = resolved("midship", 0.0, 0.0);
        let (qa, qf, qm) = (
            aft.qtf.as_ref().unwrap(),
            fore.qtf.as_ref().unwrap(),
            at_midship.qtf.as_ref().unwrap(),
        );
        let scale = qm
            .values
            .iter()
            .flatten()
            .flatten()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        for (n, ((a, f), m)) in qa.values.iter().zip(&qf.values).zip(&qm.values).enumerate() {
            for d in 0..WAVE_DRIFT_DOF {
                for part in 0..2 {
                    for (got, name) in [(a[d][part], "aft"), (f[d][part], "fore")] {
                        assert!(
                            (got - m[d][part]).abs() <= 1e-9 * scale,
                            "{name} origin, element {n}, dof {d}, part {part}: {got} vs {}",
                            m[d][part]
                        );
                    }
                }
            }
        }
        for &deg in &HEADINGS_DEG {
            let beta = deg.to_radians();
            let series: Vec<Vec<[f64; 4]>> = [&aft, &fore, &at_midship]
                .iter()
                .map(|d| slow_drift_series(d, beta))
                .collect();
            let peak = series[2]
                .iter()
                .flatten()
                .fold(0.0_f64, |m, v| m.max(v.abs()));
            for other in &series[..2] {
                for (t, (got, want)) in other.iter().zip(&series[2]).enumerate() {
                    for d in 0..WAVE_DRIFT_DOF {
                        assert!(
                            (got[d] - want[d]).abs() <= 1e-9 * peak,
                            "β_w {deg}°, step {t}, dof {d}: {} vs {}",
                            got[d],
                            want[d]
                        );
                    }
                }
            }
        }
    }

    const KVLCC2: &str = include_str!("../../studies/ships/kvlcc2.toml");

    fn kvlcc2() -> crate::physics::ship::ShipModel {
        crate::shipfile::parse_and_resolve(KVLCC2, Path::new("kvlcc2.toml")).unwrap()
    }

    #[test]
    fn the_lazily_built_empirical_table_is_the_eager_one_and_is_shared_by_clones() {
        let ship = kvlcc2();
        let lazy = &ship.wave_drift.as_ref().unwrap().table;
        assert!(!lazy.is_built(), "resolving the ship file built the table");
        // What resolving the ship file computed before the table was lazy: the particulars of
        // `kvlcc2.toml` formed as `resolve` forms them (C_B = ∇/(L·B·d), k_yy = k_zz), the
        // `[drift]` lengths, draughts defaulting to the mean, and the same function.
        let (lpp, beam, draught) = (320.0, 58.0, 20.8);
        let hull = HullParticulars {
            lpp_m: lpp,
            beam_m: beam,
            draught_m: draught,
            block_coefficient: 312600.0 / (lpp * beam * draught),
            pitch_gyration_lpp: 80.0 / lpp,
            density_kg_m3: 1025.0,
        };
        let form = hull_form(Path::new("kvlcc2.toml"), &hull, 55.0, 75.0, None, None).unwrap();
        let eager = crate::physics::wave_drift::empirical_table(&form, ship.density_kg_m3);
        // A clone (as a study makes per variant and bisection level) reads it first: the
        // original sees it built, and it is the one built table, not a second one.
        let clone = ship.clone();
        let through_clone = clone.wave_drift.as_ref().unwrap().table.get();
        assert!(lazy.is_built(), "a clone built its own table");
        assert!(std::ptr::eq(through_clone, lazy.get()));
        let bits = |t: &WaveDriftTable| -> Vec<u64> {
            let axes = t
                .speeds_mps
                .iter()
                .chain(&t.headings_rad)
                .chain(&t.omegas_rad_s);
            axes.chain(t.values.iter().flatten())
                .map(|v| v.to_bits())
                .collect()
        };
        assert_eq!(bits(lazy.get()), bits(&eager), "not bit-identical");
        assert_eq!(lazy.get(), &eager);
    }

    #[test]
    fn a_calm_water_manoeuvre_never_builds_the_drift_table() {
        use crate::maneuver::simulate::{DEFAULT_MAX_STEPS, IntegratorChoice};
        use crate::maneuver::{trim, turning, zigzag};
        let ship = kvlcc2();
        let speed = 7.97;
        let rate = trim::self_propulsion_rate(&ship, speed).unwrap();
        let turn = turning::TurningSpec {
            approach_speed_mps: speed,
            rudder_rad: 35f64.to_radians(),
            propeller_rate_rps: rate,
            duration_s: 300.0,
            integrator: IntegratorChoice::default(),
            max_steps: DEFAULT_MAX_STEPS,
        };
        let _ = turning::run(&ship, &turn);
        let zig = zigzag::ZigzagSpec {
            approach_speed_mps: speed,
            rudder_rad: 10f64.to_radians(),
            switch_rad: 10f64.to_radians(),
            propeller_rate_rps: rate,
            duration_s: 300.0,
            integrator: IntegratorChoice::default(),
            max_steps: DEFAULT_MAX_STEPS,
        };
        let _ = zigzag::run(&ship, &zig);
        assert!(!ship.wave_drift.as_ref().unwrap().table.is_built());
    }

    #[test]
    fn bad_empirical_drift_inputs_are_refused_at_load_with_the_key() {
        // The table is built later and cannot fail, so its inputs are checked when the ship
        // file is read.
        for (from, to, key) in [
            (
                "entrance_length_m = 55.0",
                "entrance_length_m = 500.0",
                "drift.entrance_length_m",
            ),
            (
                "run_length_m = 75.0",
                "run_length_m = 250.0",
                "drift.run_length_m",
            ),
            (
                "run_length_m = 75.0",
                "run_length_m = 75.0\ndraught_fore_m = -1.0",
                "drift.draught_fore_m",
            ),
        ] {
            let text = KVLCC2.replacen(from, to, 1);
            assert_ne!(text, KVLCC2, "{from} not in the ship file");
            let e = crate::shipfile::parse_and_resolve(&text, Path::new("bad.toml"))
                .expect_err("bad [drift] input accepted")
                .to_string();
            assert!(e.contains("bad.toml") && e.contains(key), "{key}: {e}");
        }
    }

    #[test]
    fn the_mean_drift_diagonal_needs_no_phase_shift() {
        // k_i = k_j on the diagonal: the mean drift table and the QTF diagonal are only moved
        // for the moments, and match the midship values whatever the origin.
        let fore = resolved("diag", 95.0, 8.0);
        let q = fore.qtf.as_ref().unwrap();
        let n = OMEGAS.len();
        let expected: Vec<f64> = HEADINGS_DEG.iter().map(|d| d.to_radians()).collect();
        for (h, want) in q.headings_rad.iter().zip(&expected) {
            assert!((h - want).abs() < 1e-9, "heading {h} vs {want}");
        }
        for (slot, &beta) in q.headings_rad.iter().enumerate() {
            for (i, &omega) in OMEGAS.iter().enumerate() {
                let want = qtf_at_midship(beta, i, i);
                let diagonal = q.values[(slot * n + i) * n + i];
                let mean = fore.table.coefficients(omega, beta, 0.0);
                for d in 0..WAVE_DRIFT_DOF {
                    let tol = 1e-9 * want[d][0].abs().max(1.0);
                    assert!((diagonal[d][0] - want[d][0]).abs() <= tol, "dof {d}");
                    assert!(diagonal[d][1].abs() <= tol, "dof {d} im {}", diagonal[d][1]);
                    assert!((mean[d] - want[d][0]).abs() <= tol, "mean dof {d}");
                }
            }
        }
    }
}
