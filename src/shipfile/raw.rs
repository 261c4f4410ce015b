//! The ship file as written: serde structs mirroring the TOML, in the file's units (degrees,
//! knots, kilonewtons where the key says so). Unknown keys are rejected everywhere. Nothing
//! here is validated beyond types; [`super::resolve`] does that.

use serde::Deserialize;

/// A whole ship file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawShipFile {
    /// Principal particulars and mass properties.
    pub ship: RawParticulars,
    /// Hull force model.
    pub hull: RawHull,
    /// Calm-water resistance.
    pub resistance: RawResistance,
    /// Propeller.
    pub propeller: RawPropeller,
    /// Rudder.
    pub rudder: RawRudder,
    /// Steering gear (defaults: 35°, 2.32°/s).
    #[serde(default)]
    pub steering: RawSteering,
    /// Second-order wave drift data (needed only in waves).
    pub drift: Option<super::wave_drift::RawWaveDrift>,
    /// Wind-load coefficients (needed only in wind).
    pub wind: Option<super::wind::RawWind>,
    /// Main engine rating.
    pub engine: Option<RawEngine>,
    /// EEDI/EEXI design data.
    pub eedi: Option<RawEedi>,
}

/// `[ship]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)] // each key is documented in README.md, "Ship file format"
pub struct RawParticulars {
    pub name: String,
    pub lpp_m: f64,
    pub beam_m: f64,
    pub draught_m: f64,
    pub displacement_m3: f64,
    #[serde(default = "default_density")]
    pub water_density_kg_m3: f64,
    #[serde(default)]
    pub lcg_m: f64,
    pub yaw_gyration_radius_m: f64,
    pub pitch_gyration_radius_m: Option<f64>,
    pub roll_gyration_radius_m: Option<f64>,
    pub kg_m: Option<f64>,
    pub gm_m: Option<f64>,
    /// `tanker`, `bulk_carrier`, `combination_carrier`, `container_ship`, `gas_carrier`,
    /// `lng_carrier`, `general_cargo`, `refrigerated_cargo` or `other`.
    pub ship_type: Option<String>,
    pub deadweight_t: Option<f64>,
}

/// `[engine]`: the main engine rating, its envelope and the shaft.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)] // keys documented in README.md, "Ship file format"
pub struct RawEngine {
    pub mcr_kw: f64,
    pub rated_rpm: f64,
    /// `continuous` (default) or `transient`.
    pub envelope: Option<String>,
    /// Engine/shaft power limitation (EPL/ShaPoLi) [kW].
    pub power_limit_kw: Option<f64>,
    /// Present: the engine, governor and shaft are simulated (needs K_Q).
    pub shaft_inertia_kg_m2: Option<f64>,
    #[serde(default = "default_governor_time_constant")]
    pub governor_time_constant_s: f64,
    #[serde(default = "default_shaft_efficiency")]
    pub shaft_efficiency: f64,
}

/// `[eedi]`: design data of the attained EEDI/EEXI (MEPC.364(79); handbook regulation.md §3).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)] // keys documented in README.md, "Ship file format"
pub struct RawEedi {
    /// Default: 70 % of `ship.deadweight_t` for container ships, else the deadweight.
    pub capacity_t: Option<f64>,
    pub sfc_main_g_per_kwh: f64,
    pub sfc_aux_g_per_kwh: f64,
    /// Shortcut for both C_F (`hfo`, `mdo`, `lng`, …); `cf_main`/`cf_aux` override it.
    pub fuel: Option<String>,
    pub cf_main: Option<f64>,
    pub cf_aux: Option<f64>,
    /// Default: the P_AE rule from the MCR.
    pub aux_power_kw: Option<f64>,
    #[serde(default = "one")]
    pub f_j: f64,
    #[serde(default = "one")]
    pub f_w: f64,
    #[serde(default = "one")]
    pub f_i: f64,
    #[serde(default = "one")]
    pub f_c: f64,
    #[serde(default = "one")]
    pub f_l: f64,
    #[serde(default = "one")]
    pub f_m: f64,
    /// Default: computed from the ship model at P_ME.
    pub reference_speed_kn: Option<f64>,
}

fn one() -> f64 {
    1.0
}

fn default_governor_time_constant() -> f64 {
    5.0
}

fn default_shaft_efficiency() -> f64 {
    0.99
}

fn default_density() -> f64 {
    1025.0
}

/// `[hull]`, selected by `model`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum RawHull {
    /// MMG standard method.
    Mmg(Box<RawMmgHull>),
    /// Son & Nomoto 4-DOF polynomial.
    SonNomoto(Box<RawSonNomotoHull>),
}

/// `[hull]` with `model = "mmg"`: L·d basis.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct RawMmgHull {
    pub m_x: f64,
    pub m_y: f64,
    pub j_z: f64,
    pub x_vv: f64,
    pub x_vr: f64,
    pub x_rr: f64,
    pub x_vvvv: f64,
    pub y_v: f64,
    pub y_r: f64,
    pub y_vvv: f64,
    pub y_vvr: f64,
    pub y_vrr: f64,
    pub y_rrr: f64,
    pub n_v: f64,
    pub n_r: f64,
    pub n_vvv: f64,
    pub n_vvr: f64,
    pub n_vrr: f64,
    pub n_rrr: f64,
    pub roll: Option<RawMmgRoll>,
    pub low_speed: Option<RawLowSpeed>,
}

/// `[hull.low_speed]`: the unified low-speed model blended in at low speed and large drift.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)] // keys documented in README.md, "Ship file format"
pub struct RawLowSpeed {
    /// `yoshimura` (regression constants) or `hoerner` (Hoerner C_D, C_r = 1).
    pub cross_flow: String,
    pub drag_coefficient: Option<f64>,
    pub blend_speed_low_mps: Option<f64>,
    pub blend_speed_high_mps: Option<f64>,
    pub blend_drift_low_deg: Option<f64>,
    pub blend_drift_high_deg: Option<f64>,
}

/// `[hull.roll]` for an MMG hull.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct RawMmgRoll {
    pub lateral_force_depth_m: f64,
    pub roll_damping_knms: f64,
    pub added_roll_inertia_fraction: f64,
}

/// `[hull]` with `model = "son_nomoto"`: prime-L² basis.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct RawSonNomotoHull {
    #[serde(default)]
    pub reference_depth_m: f64,
    pub m_x: f64,
    pub m_y: f64,
    pub j_x: f64,
    pub j_z: f64,
    pub alpha_y: f64,
    pub l_x: f64,
    pub l_y: f64,
    pub x_vr: f64,
    pub x_vv: f64,
    pub x_rr: f64,
    pub x_phiphi: f64,
    pub y: RawSonNomotoTerms,
    pub k: RawSonNomotoTerms,
    pub n: RawSonNomotoTerms,
}

/// One of `[hull.y]`, `[hull.k]`, `[hull.n]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct RawSonNomotoTerms {
    pub v: f64,
    pub r: f64,
    pub p: f64,
    pub phi: f64,
    pub vvv: f64,
    pub rrr: f64,
    pub vvr: f64,
    pub vrr: f64,
    pub vvphi: f64,
    pub vphiphi: f64,
    pub rrphi: f64,
    pub rphiphi: f64,
}

/// `[resistance]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum RawResistance {
    /// MMG R'_0.
    MmgR0 {
        /// R'_0 on the L·d basis.
        r0_prime: f64,
        /// If present, R'_0 is a model-scale value scaled by ITTC-1978.
        ittc1978: Option<RawIttc1978>,
    },
    /// Tabulated curve.
    Curve {
        /// Speeds [kn].
        speed_kn: Vec<f64>,
        /// Resistance [kN].
        resistance_kn: Vec<f64>,
    },
    /// Son & Nomoto X_uu.
    Quadratic {
        /// X_uu on the prime-L² basis (negative).
        x_uu: f64,
    },
    /// Holtrop (1984) full-scale resistance estimate from the hull form.
    Holtrop(Box<RawHoltrop>),
}

/// `[resistance]` with `model = "holtrop"`; B, ∇ and ρ come from `[ship]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)] // keys documented in README.md, "Ship file format"
pub struct RawHoltrop {
    pub length_wl_m: f64,
    pub draught_fore_m: Option<f64>,
    pub draught_aft_m: Option<f64>,
    pub lcb_percent_l: f64,
    pub midship_coefficient: f64,
    pub waterplane_coefficient: f64,
    #[serde(default)]
    pub bulb_area_m2: f64,
    #[serde(default)]
    pub bulb_centre_height_m: f64,
    #[serde(default)]
    pub transom_area_m2: f64,
    pub wetted_surface_m2: Option<f64>,
    #[serde(default)]
    pub stern_coefficient: f64,
    #[serde(default)]
    pub appendage_area_m2: f64,
    #[serde(default = "default_appendage_form_factor")]
    pub appendage_form_factor: f64,
    pub half_entrance_angle_deg: Option<f64>,
    #[serde(default = "default_ship_viscosity")]
    pub kinematic_viscosity_m2_s: f64,
}

/// 1 + k₂ of a rudder behind the skeg, the commonest single appendage (handbook
/// propulsion.md §3.7 table, [M]).
fn default_appendage_form_factor() -> f64 {
    1.5
}

/// `[resistance.ittc1978]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct RawIttc1978 {
    pub model_lpp_m: f64,
    pub wetted_surface_m2: f64,
    pub form_factor: f64,
    pub roughness_allowance: f64,
    #[serde(default = "default_model_viscosity")]
    pub model_viscosity_m2_s: f64,
    #[serde(default = "default_ship_viscosity")]
    pub ship_viscosity_m2_s: f64,
}

/// Fresh water at 15 °C (ITTC 7.5-02-01-03).
fn default_model_viscosity() -> f64 {
    1.1386e-6
}

/// Sea water at 15 °C (ITTC 7.5-02-01-03).
fn default_ship_viscosity() -> f64 {
    1.1892e-6
}

/// `[propeller]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct RawPropeller {
    pub diameter_m: f64,
    pub thrust_deduction: f64,
    pub wake_fraction: f64,
    pub position_lpp: f64,
    pub open_water: RawOpenWater,
    pub wake: RawWake,
}

/// `[propeller.open_water]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum RawOpenWater {
    /// K_T = k0 + k1 J + k2 J² (+ k3 J³).
    Polynomial {
        /// Coefficients k0, k1, k2 (and optionally k3).
        kt: Vec<f64>,
        /// Optional torque coefficients q0…q3 of K_Q = q0 + q1 J + q2 J² + q3 J³.
        kq: Option<Vec<f64>>,
    },
    /// Wageningen B-series.
    Wageningen {
        /// Number of blades Z.
        blades: u32,
        /// Pitch ratio P/D at 0.7R.
        pitch_ratio: f64,
        /// Expanded area ratio A_E/A_0.
        area_ratio: f64,
    },
}

/// `[propeller.wake]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum RawWake {
    /// Constant w_P0.
    Constant {},
    /// w_P0 exp(−C β_P²).
    Exponential {
        /// C.
        coefficient: f64,
    },
    /// MMG 2015 C₁/C₂ form.
    Mmg2015 {
        /// C₁.
        c1: f64,
        /// C₂ for β_P > 0.
        c2_positive: f64,
        /// C₂ for β_P < 0.
        c2_negative: f64,
    },
    /// Son & Nomoto τ form.
    Quadratic {
        /// τ.
        tau: f64,
    },
}

/// `[rudder]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct RawRudder {
    pub area_m2: f64,
    pub span_m: Option<f64>,
    pub lift_slope: Option<f64>,
    pub aspect_ratio: Option<f64>,
    pub position_lpp: f64,
    #[serde(default)]
    pub depth_m: f64,
    pub drag_factor: f64,
    pub interaction_factor: f64,
    pub interaction_position_lpp: f64,
    pub slipstream: RawSlipstream,
    pub inflow: RawInflow,
}

/// `[rudder.slipstream]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum RawSlipstream {
    /// MMG (needs `rudder.span_m` for η).
    Mmg {
        /// ε.
        epsilon: f64,
        /// κ.
        kappa: f64,
    },
    /// Son & Nomoto.
    SonNomoto {
        /// ε.
        epsilon: f64,
        /// k.
        k: f64,
    },
}

/// `[rudder.inflow]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum RawInflow {
    /// MMG flow straightening.
    Mmg {
        /// γ_R for β_R < 0.
        gamma_negative: f64,
        /// γ_R for β_R > 0.
        gamma_positive: f64,
        /// l'_R.
        lever_lpp: f64,
    },
    /// Son & Nomoto polynomial inflow.
    SonNomoto {
        /// γ.
        gamma: f64,
        /// c_Rr.
        c_rr: f64,
        /// c_Rrrr.
        c_rrrr: f64,
        /// c_Rrrv.
        c_rrrv: f64,
    },
}

/// `[steering]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct RawSteering {
    #[serde(default = "default_max_angle")]
    pub max_angle_deg: f64,
    #[serde(default = "default_max_rate")]
    pub max_rate_deg_s: f64,
}

impl Default for RawSteering {
    fn default() -> Self {
        RawSteering {
            max_angle_deg: default_max_angle(),
            max_rate_deg_s: default_max_rate(),
        }
    }
}

fn default_max_angle() -> f64 {
    crate::physics::steering::DEFAULT_MAX_ANGLE_DEG
}

fn default_max_rate() -> f64 {
    crate::physics::steering::DEFAULT_MAX_RATE_DEG_S
}
