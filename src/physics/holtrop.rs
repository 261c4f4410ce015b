//! Calm-water resistance by the Holtrop–Mennen statistical method.
//!
//! R_T = R_F (1 + k₁) + R_APP + R_W + R_B + R_TR + R_A, after
//! - Holtrop, J., Mennen, G.G.J. (1982), "An approximate power prediction method", International
//!   Shipbuilding Progress 29(335):166–170 (HM82);
//! - Holtrop, J. (1984), "A statistical re-analysis of resistance and propulsion data", ISP
//!   31(363):272–276 (H84).
//!
//! The formulas are checked by reproducing the worked examples of both papers (inputs and
//! printed results as transcribed in naval-group/LOTUSim-Xdyn
//! `code/force_models/unit_tests/src/HoltropMennenForceModelTest.cpp`; see the tests below).
//!
//! The two papers differ in the form factor 1 + k₁ and in the wave resistance R_W, and the two
//! forms are **not interchangeable** (1.156 by HM82 vs 1.185 by H84 for the HM82 example ship).
//! The simulation ([`PreparedHoltrop`]) uses the 1984 forms of both; the 1982 forms are compiled
//! for the unit tests only, which reproduce the worked example of Holtrop & Mennen (1982) with
//! them (it is only reproduced with the 1982 forms). Which paper each part comes from:
//!
//! | Part | Form used | Source | Tag |
//! |---|---|---|---|
//! | C_F | ITTC-1957 line | ITTC (1957) | \[V\] |
//! | 1 + k₁ | 1984 (default) or 1982 | H84, HM82 | \[V\] |
//! | S, i_E (when not given) | 1982 (no 1984 variant is used) | HM82 | \[V\] |
//! | R_W | 1984 with m₄ and the Fn ≥ 0.55 branch (default), or 1982 with m₂ | H84, HM82 | \[V\] |
//! | R_B, R_TR, C_A | one form (no 1982/1984 difference is known) | HM82 | \[V\] |
//! | R_APP from S_APP and (1 + k₂)_eq | one form | HM82 | \[V\] |
//! | bow-thruster tunnel R_BTO = ρV²πd²C_BTO | one form | HM82, not confirmed | **\[M\]** |
//! | roughness allowance ΔC_A (k_S > 150 µm) | one form | recalled, not confirmed | **\[M\]** |
//! | C_stern and 1 + k₂ tables (input guidance only) | – | HM82, recalled | **\[M\]** |
//!
//! The tags are those of README.md, "Sources and confirmation tags"; \[V\] here means that the
//! formula reproduces the papers' worked examples.
//!
//! Low speed: R_W contains Fn^−0.9, Fn^−2 and Fn^−3.29, which are infinite at Fn = 0 (and
//! cos(λ Fn^−2) is then NaN). Wave resistance is negligible for Fn ≲ 0.1, so R_W is set to 0
//! below [`WAVE_RESISTANCE_MIN_FROUDE`]. Every other term carries a factor V², so R(0) = 0
//! exactly, and every component is finite for every finite speed ≥ 0.
//!
//! Nothing here validates the hull: a hull outside the method's range still gives finite numbers
//! (bases of fractional powers are clamped, see [`HoltropHull`]); nothing checks it against the
//! ranges of the ships the regression was fitted to (Holtrop & Mennen 1982).

use crate::physics::friction::ittc1957_friction;

/// Gravity \[m/s²\] used by Holtrop & Mennen and by both worked examples (g = 9.81 m/s²). The
/// crate's standard gravity is 9.80665; the 0.035 % difference changes Fn and R_W slightly, so pass
/// this value to reproduce the published numbers.
pub(crate) const HOLTROP_GRAVITY_MPS2: f64 = 9.81;

/// Below this Froude number R_W is returned as 0 \[-\].
///
/// Why: the R_W formulas contain Fn^−0.9 inside exp(m₁ Fn^−0.9) and Fn^−2 inside a cosine, which
/// overflow or become NaN at Fn = 0. At Fn = 0.02, Fn^−0.9 = 33.8, so
/// R_W/(ρg∇) ≤ c₁c₂c₅·exp(33.8 m₁); with m₁ ≈ −2 to −3 for real hulls (−2.13 and −2.63 for the
/// two worked examples) this is below 10⁻³⁰, so cutting there leaves no visible step in R_T.
/// Below Fn ≈ 0.02 the cosine argument λFn^−2 > 1000 rad also oscillates faster than any
/// physical meaning the regression has.
pub(crate) const WAVE_RESISTANCE_MIN_FROUDE: f64 = 0.02;

/// Smallest base allowed in a fractional power \[-\]: bases are clamped to at least this so that a
/// hull outside the method's structural limits (e.g. C_P ≥ 1, i_E ≥ 90°) gives large but finite
/// numbers instead of NaN. Inside the valid range no base comes near it.
const MIN_POWER_BASE: f64 = 1.0e-9;

/// Largest argument passed to `exp` in R_W: exp(700) ≈ 10³⁰⁴ is still finite. Only reached for
/// absurd hulls (m₁ > 0), never inside the valid range, where the argument is negative.
const MAX_EXP_ARGUMENT: f64 = 700.0;

/// Main dimensions and form of a hull, the inputs of the Holtrop–Mennen method.
///
/// Symbols follow Holtrop & Mennen (1982) and Holtrop (1984). All lengths refer to the waterline
/// length L = L_WL (the papers' convention). SI units except where a field name says otherwise.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct HoltropHull {
    /// Waterline length L_WL \[m\]; the method's L everywhere.
    pub(crate) length_wl_m: f64,
    /// Moulded breadth B \[m\].
    pub(crate) beam_m: f64,
    /// Draught at the forward perpendicular T_F \[m\] (used by the bulb terms and c₄).
    pub(crate) draught_fore_m: f64,
    /// Draught at the aft perpendicular T_A \[m\]; the method's T is ½(T_A + T_F).
    pub(crate) draught_aft_m: f64,
    /// Moulded displacement volume ∇ \[m³\].
    pub(crate) displacement_m3: f64,
    /// Longitudinal centre of buoyancy lcb in **percent of L**, positive forward of ½L
    /// (the 1982 example has −0.75).
    pub(crate) lcb_percent_l: f64,
    /// Midship-section coefficient C_M \[-\].
    pub(crate) midship_coefficient: f64,
    /// Waterplane-area coefficient C_WP \[-\].
    pub(crate) waterplane_coefficient: f64,
    /// Transverse area of the bulbous bow A_BT at the forward perpendicular \[m²\]; 0 for no bulb.
    pub(crate) bulb_area_m2: f64,
    /// Height h_B of the centroid of A_BT above the keel \[m\] (ignored when A_BT = 0).
    pub(crate) bulb_centre_height_m: f64,
    /// Immersed transom area A_T at rest \[m²\]; 0 for no immersed transom.
    pub(crate) transom_area_m2: f64,
    /// Wetted surface of the bare hull S \[m²\]; `None` estimates it with the 1982 formula
    /// (Holtrop & Mennen 1982), which includes the bulb term 2.38 A_BT/C_B.
    pub(crate) wetted_surface_m2: Option<f64>,
    /// Stern-shape coefficient C_stern \[-\]: −25 pram with gondola, −10 V-shaped sections,
    /// 0 normal, +10 U-shaped with Hogner stern (Holtrop & Mennen 1982, as recalled; not
    /// confirmed against the original, \[M\]).
    pub(crate) stern_coefficient: f64,
    /// Total wetted area of the appendages S_APP \[m²\]; 0 for none.
    pub(crate) appendage_area_m2: f64,
    /// Equivalent appendage form factor (1 + k₂)_eq \[-\], the S-weighted mean of the individual
    /// 1 + k₂ (Σ(1 + k₂)ᵢ Sᵢ / Σ Sᵢ, Holtrop & Mennen 1982; their table of 1 + k₂ values is not
    /// confirmed against the paper here; note the convention is 1 + k₂, not k₂).
    pub(crate) appendage_form_factor: f64,
    /// Bow-thruster tunnel diameter d \[m\]; 0 for none. Its resistance is part of R_APP
    /// (Holtrop & Mennen 1982; not confirmed against the original, \[M\]).
    pub(crate) bow_thruster_diameter_m: f64,
    /// Bow-thruster tunnel drag coefficient C_BTO \[-\], ≈ 0.003–0.012 (Holtrop & Mennen 1982;
    /// not confirmed against the original, \[M\]).
    pub(crate) bow_thruster_drag_coefficient: f64,
    /// Half angle of entrance of the waterline i_E \[rad\]; `None` estimates it with the 1982
    /// formula (Holtrop & Mennen 1982). The method itself works in degrees.
    pub(crate) half_entrance_angle_rad: Option<f64>,
    /// Equivalent sand roughness of the hull k_S \[m\]; `None` is the standard 150 µm for which
    /// C_A is calibrated. Above 150 µm ΔC_A = (0.105 k_S^(1/3) − 0.005579)/L^(1/3) is added to C_A
    /// (as recalled from the literature, not confirmed against the original, **\[M\]**; the same
    /// constant 0.005579 is in an unattributed public Pascal implementation; ΔC_A is 0 at
    /// k_S = 150 µm).
    pub(crate) hull_roughness_m: Option<f64>,
    /// Water density ρ \[kg/m³\].
    pub(crate) water_density_kg_m3: f64,
    /// Kinematic viscosity ν \[m²/s\].
    pub(crate) kinematic_viscosity_m2_s: f64,
    /// Gravity g \[m/s²\]; the method and its examples use [`HOLTROP_GRAVITY_MPS2`] = 9.81.
    pub(crate) gravity_mps2: f64,
}

/// Which published form of the form factor 1 + k₁ to use (HM82 or H84).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum FormFactorVariant {
    /// Holtrop & Mennen (1982): c₁₃{0.93 + c₁₂ (B/L_R)^0.92497 (0.95 − C_P)^−0.521448 …}.
    #[cfg(test)]
    Holtrop1982,
    /// Holtrop (1984): 0.93 + 0.487118 c₁₄ (B/L)^1.06806 (T/L)^0.46106 ….
    #[default]
    Holtrop1984,
}

/// Which published form of the wave resistance R_W to use (HM82 or H84).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum WaveResistanceVariant {
    /// Holtrop & Mennen (1982): one formula with m₂ = c₁₅ C_P² exp(−0.1 Fn^−2), at every Fn.
    #[cfg(test)]
    Holtrop1982,
    /// Holtrop (1984): m₄ = 0.4 c₁₅ exp(−0.034 Fn^−3.29); R_W-A up to Fn 0.40, R_W-B from
    /// Fn 0.55, linear interpolation in between.
    #[default]
    Holtrop1984,
}

/// The choice of variant for each part that differs between the 1982 and 1984 papers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct HoltropOptions {
    /// Form factor 1 + k₁.
    pub(crate) form_factor: FormFactorVariant,
    /// Wave resistance R_W.
    pub(crate) wave_resistance: WaveResistanceVariant,
}

impl HoltropOptions {
    /// Holtrop (1984) throughout: what the simulation uses.
    pub(crate) const HOLTROP_1984: HoltropOptions = HoltropOptions {
        form_factor: FormFactorVariant::Holtrop1984,
        wave_resistance: WaveResistanceVariant::Holtrop1984,
    };
    /// Holtrop & Mennen (1982) throughout: reproduces the worked example of that paper.
    #[cfg(test)]
    pub(crate) const HOLTROP_MENNEN_1982: HoltropOptions = HoltropOptions {
        form_factor: FormFactorVariant::Holtrop1982,
        wave_resistance: WaveResistanceVariant::Holtrop1982,
    };
}

/// The speed-independent coefficients of the method for one hull (symbols of HM82 and H84).
/// Exposed for reports and for checking against printed intermediate values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HoltropCoefficients {
    /// Mean draught T = ½(T_A + T_F) \[m\].
    pub(crate) mean_draught_m: f64,
    /// Block coefficient C_B = ∇/(L B T) \[-\].
    pub(crate) block_coefficient: f64,
    /// Prismatic coefficient C_P = C_B/C_M \[-\].
    pub(crate) prismatic_coefficient: f64,
    /// Length of run L_R \[m\].
    pub(crate) length_of_run_m: f64,
    /// Wetted surface S used \[m²\] (given or estimated).
    pub(crate) wetted_surface_m2: f64,
    /// Half angle of entrance i_E used \[rad\] (given or estimated).
    pub(crate) half_entrance_angle_rad: f64,
    /// c₁₂ of the 1982 form factor \[-\].
    pub(crate) c12: f64,
    /// Form factor 1 + k₁ by Holtrop & Mennen (1982) \[-\].
    pub(crate) form_factor_1982: f64,
    /// Form factor 1 + k₁ by Holtrop (1984) \[-\].
    pub(crate) form_factor_1984: f64,
    /// c₁ \[-\].
    pub(crate) c1: f64,
    /// c₂ = exp(−1.89 √c₃), the bulb's reduction of R_W \[-\].
    pub(crate) c2: f64,
    /// c₃ \[-\].
    pub(crate) c3: f64,
    /// c₅ = 1 − 0.8 A_T/(B T C_M), the transom's influence on R_W \[-\] (clamped ≥ 0).
    pub(crate) c5: f64,
    /// c₇ \[-\].
    pub(crate) c7: f64,
    /// c₁₅ \[-\].
    pub(crate) c15: f64,
    /// c₁₆ \[-\].
    pub(crate) c16: f64,
    /// c₁₇ of the 1984 high-speed branch \[-\].
    pub(crate) c17: f64,
    /// m₁ \[-\].
    pub(crate) m1: f64,
    /// m₃ of the 1984 high-speed branch \[-\].
    pub(crate) m3: f64,
    /// λ \[-\].
    pub(crate) lambda: f64,
    /// Correlation allowance C_A, including ΔC_A when a roughness above 150 µm is given \[-\].
    pub(crate) correlation_allowance: f64,
}

/// Resistance components at one speed, in N (positive, opposing forward motion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HoltropComponents {
    /// Frictional resistance of the bare hull R_F = ½ρV²S C_F \[N\] (without 1 + k₁).
    pub(crate) frictional_n: f64,
    /// Form factor 1 + k₁ used \[-\] (multiplies R_F in the total).
    pub(crate) form_factor: f64,
    /// Appendage resistance R_APP \[N\], including a bow-thruster tunnel if one is given.
    pub(crate) appendage_n: f64,
    /// Wave resistance R_W \[N\]; 0 below [`WAVE_RESISTANCE_MIN_FROUDE`].
    pub(crate) wave_n: f64,
    /// Additional pressure resistance of the bulbous bow near the surface R_B \[N\].
    pub(crate) bulb_n: f64,
    /// Additional pressure resistance of the immersed transom R_TR \[N\].
    pub(crate) transom_n: f64,
    /// Model–ship correlation resistance R_A = ½ρV²S C_A \[N\]. Signed, as the regression is:
    /// C_A < 0 only for L ≳ 700 m.
    pub(crate) correlation_n: f64,
    /// Total R_T = R_F (1 + k₁) + R_APP + R_W + R_B + R_TR + R_A \[N\].
    pub(crate) total_n: f64,
    /// Wetted surface S used \[m²\].
    pub(crate) wetted_surface_m2: f64,
    /// Froude number Fn = V/√(gL) \[-\].
    pub(crate) froude_number: f64,
    /// Reynolds number Rn = VL/ν \[-\].
    pub(crate) reynolds_number: f64,
    /// ITTC-1957 friction coefficient C_F \[-\] (Rn clamped as in
    /// [`crate::physics::friction::ittc1957_friction`]).
    pub(crate) friction_coefficient: f64,
    /// Correlation allowance C_A used \[-\].
    pub(crate) correlation_allowance: f64,
    /// Effective power P_E = R_T V \[W\].
    pub(crate) effective_power_w: f64,
}

/// x^e with the base clamped to at least [`MIN_POWER_BASE`], so out-of-range hulls stay finite.
fn ppow(base: f64, exponent: f64) -> f64 {
    base.max(MIN_POWER_BASE).powf(exponent)
}

/// Computes the speed-independent coefficients for `hull` (HM82, H84).
pub(crate) fn hull_coefficients(hull: &HoltropHull) -> HoltropCoefficients {
    let l = hull.length_wl_m;
    let b = hull.beam_m;
    let tf = hull.draught_fore_m;
    // HM82: T = ½(T_A + T_F).
    let t = 0.5 * (hull.draught_aft_m + tf);
    let vol = hull.displacement_m3;
    let lcb = hull.lcb_percent_l;
    let cm = hull.midship_coefficient;
    let cwp = hull.waterplane_coefficient;
    let abt = hull.bulb_area_m2.max(0.0);
    let hb = hull.bulb_centre_height_m;
    let at = hull.transom_area_m2.max(0.0);

    // HM82: C_B = ∇/(L B T), C_P = C_B/C_M on L_WL.
    let cb = vol / (l * b * t);
    let cp = cb / cm;

    // HM82: L_R = L (1 − C_P + 0.06 C_P lcb/(4 C_P − 1)). The pole at C_P = 0.25 lies outside the
    // method's range (its regression sample has C_P ≥ 0.55); keep the denominator away from 0 so it
    // stays finite.
    let four_cp_minus_one = {
        let d = 4.0 * cp - 1.0;
        if d.abs() < MIN_POWER_BASE {
            MIN_POWER_BASE
        } else {
            d
        }
    };
    let lr = l * (1.0 - cp + 0.06 * cp * lcb / four_cp_minus_one);

    // HM82 form factor.
    let t_over_l = t / l;
    let c12 = if t_over_l >= 0.05 {
        ppow(t_over_l, 0.2228446)
    } else if t_over_l > 0.02 {
        48.20 * ppow(t_over_l - 0.02, 2.078) + 0.479948
    } else {
        0.479948
    };
    let c13 = 1.0 + 0.003 * hull.stern_coefficient;
    let form_factor_1982 = c13
        * (0.93
            + c12
                * ppow(b / lr, 0.92497)
                * ppow(0.95 - cp, -0.521448)
                * ppow(1.0 - cp + 0.0225 * lcb, 0.6906));

    // H84 form factor.
    let c14 = 1.0 + 0.011 * hull.stern_coefficient;
    let form_factor_1984 = 0.93
        + 0.487118
            * c14
            * ppow(b / l, 1.06806)
            * ppow(t / l, 0.46106)
            * ppow(l / lr, 0.121563)
            * ppow(l * l * l / vol, 0.36486)
            * ppow(1.0 - cp, -0.604247);

    // HM82 wetted surface, including the bulb term.
    let wetted_surface_m2 = hull.wetted_surface_m2.unwrap_or_else(|| {
        l * (2.0 * t + b)
            * cm.max(0.0).sqrt()
            * (0.453 + 0.4425 * cb - 0.2862 * cm - 0.003467 * b / t + 0.3696 * cwp)
            + 2.38 * abt / cb
    });

    // HM82 half angle of entrance in degrees.
    let ie_deg = match hull.half_entrance_angle_rad {
        Some(ie) => ie.to_degrees(),
        None => {
            1.0 + 89.0
                * (-(ppow(l / b, 0.80856)
                    * ppow(1.0 - cwp, 0.30484)
                    * ppow(1.0 - cp - 0.0225 * lcb, 0.6367)
                    * ppow(lr / b, 0.34574)
                    * ppow(100.0 * vol / (l * l * l), 0.16302)))
                .exp()
        }
    };

    // HM82/H84 common wave-resistance coefficients.
    let b_over_l = b / l;
    let c7 = if b_over_l < 0.11 {
        0.229577 * ppow(b_over_l, 0.33333)
    } else if b_over_l <= 0.25 {
        b_over_l
    } else {
        0.5 - 0.0625 * l / b
    };
    let c1 = 2223105.0 * ppow(c7, 3.78613) * ppow(t / b, 1.07961) * ppow(90.0 - ie_deg, -1.37565);
    // c₃ = 0.56 A_BT^1.5/{B T (0.31 √A_BT + T_F − h_B)}. A bulb whose centroid sits above
    // T_F + 0.31√A_BT makes the denominator ≤ 0, where the regression means nothing: treat it as
    // no bulb effect on R_W (c₃ = 0, c₂ = 1).
    let c3 = {
        let d = b * t * (0.31 * abt.sqrt() + tf - hb);
        if abt > 0.0 && d > 0.0 {
            0.56 * abt.powf(1.5) / d
        } else {
            0.0
        }
    };
    let c2 = (-1.89 * c3.sqrt()).exp();
    // A transom larger than 1.25 B T C_M would make c₅ < 0 and R_W < 0: clamp.
    let c5 = (1.0 - 0.8 * at / (b * t * cm)).max(0.0);
    let l_over_b = l / b;
    let lambda = if l_over_b < 12.0 {
        1.446 * cp - 0.03 * l_over_b
    } else {
        1.446 * cp - 0.36
    };
    let c16 = if cp < 0.8 {
        8.07981 * cp - 13.8673 * cp * cp + 6.984388 * cp * cp * cp
    } else {
        1.73014 - 0.7067 * cp
    };
    let vol_third = vol.max(0.0).cbrt();
    let m1 = 0.0140407 * l / t - 1.75254 * vol_third / l - 4.79323 * b / l - c16;
    let l3_over_vol = l * l * l / vol;
    let c15 = if l3_over_vol < 512.0 {
        -1.69385
    } else if l3_over_vol <= 1726.91 {
        -1.69385 + (l / vol_third - 8.0) / 2.36
    } else {
        0.0
    };
    // H84 high-speed branch.
    let c17 = 6919.3
        * ppow(cm, -1.3346)
        * ppow(vol / (l * l * l), 2.00977)
        * ppow(l_over_b - 2.0, 1.40692);
    let m3 = -7.2035 * ppow(b / l, 0.326869) * ppow(t / b, 0.605375);

    // HM82 model–ship correlation allowance.
    let c4 = (tf / l).min(0.04);
    let mut ca = 0.006 * ppow(l + 100.0, -0.16) - 0.00205
        + 0.003 * ppow(l / 7.5, 0.5) * cb.powi(4) * c2 * (0.04 - c4);
    if let Some(ks) = hull.hull_roughness_m {
        // [M], not confirmed against the original: ΔC_A = (0.105 k_S^(1/3) − 0.005579)/L^(1/3), k_S
        // and L in m; zero at the standard 150 µm, so only roughness above the standard adds.
        let dca = (0.105 * ks.max(0.0).cbrt() - 0.005579) / ppow(l, 1.0 / 3.0);
        ca += dca.max(0.0);
    }

    HoltropCoefficients {
        mean_draught_m: t,
        block_coefficient: cb,
        prismatic_coefficient: cp,
        length_of_run_m: lr,
        wetted_surface_m2,
        half_entrance_angle_rad: ie_deg.to_radians(),
        c12,
        form_factor_1982,
        form_factor_1984,
        c1,
        c2,
        c3,
        c5,
        c7,
        c15,
        c16,
        c17,
        m1,
        m3,
        lambda,
        correlation_allowance: ca,
    }
}

/// exp of an R_W exponent, capped at [`MAX_EXP_ARGUMENT`] so the result stays finite.
fn capped_exp(x: f64) -> f64 {
    x.min(MAX_EXP_ARGUMENT).exp()
}

/// The 1984 m₄ = 0.4 c₁₅ exp(−0.034 Fn^−3.29) (H84).
fn m4(c: &HoltropCoefficients, fn_: f64) -> f64 {
    c.c15 * 0.4 * (-0.034 * fn_.powf(-3.29)).exp()
}

/// Below this Froude number [-] the exponential of [`m4`] underflows to exactly 0:
/// 0.034·0.0479^−3.29 = 746.7, beyond the −745.13 under which exp of an f64 rounds to +0.
/// (Storm escapes run at 2–6 kn, Fn 0.02–0.05 for a 320-m hull, mostly below it.)
const M4_UNDERFLOW_FROUDE: f64 = 0.0479;

/// m₄ cos(λ Fn⁻²), the oscillating term of the 1984 exponent; ±0 below
/// [`M4_UNDERFLOW_FROUDE`] without evaluating the pow, exp and cos whose product is ±0 there
/// (with λ finite the cosine is finite). Adding ±0 to the rest of the exponent leaves it
/// unchanged, so R_W keeps its bits.
fn m4_cos_term(c: &HoltropCoefficients, fn_: f64) -> f64 {
    if fn_ < M4_UNDERFLOW_FROUDE && c.lambda.is_finite() {
        return 0.0;
    }
    m4(c, fn_) * (c.lambda * fn_.powi(-2)).cos()
}

/// R_W / (ρ g ∇) for Fn ≥ [`WAVE_RESISTANCE_MIN_FROUDE`] (HM82, H84).
fn wave_resistance_per_weight(
    c: &HoltropCoefficients,
    fn_: f64,
    variant: WaveResistanceVariant,
) -> f64 {
    // d = −0.9 (HM82, H84).
    const D: f64 = -0.9;
    match variant {
        #[cfg(test)]
        WaveResistanceVariant::Holtrop1982 => {
            let m2 = c.c15 * c.prismatic_coefficient.powi(2) * (-0.1 * fn_.powi(-2)).exp();
            let cos_term = (c.lambda * fn_.powi(-2)).cos();
            c.c1 * c.c2 * c.c5 * capped_exp(c.m1 * fn_.powf(D) + m2 * cos_term)
        }
        WaveResistanceVariant::Holtrop1984 => {
            let rw_a =
                |f: f64| c.c1 * c.c2 * c.c5 * capped_exp(c.m1 * f.powf(D) + m4_cos_term(c, f));
            let rw_b =
                |f: f64| c.c17 * c.c2 * c.c5 * capped_exp(c.m3 * f.powf(D) + m4_cos_term(c, f));
            if fn_ <= 0.40 {
                rw_a(fn_)
            } else if fn_ >= 0.55 {
                rw_b(fn_)
            } else {
                // Holtrop (1984): R_W-A(0.40) + (10 Fn − 4){R_W-B(0.55) − R_W-A(0.40)}/1.5.
                let a = rw_a(0.40);
                a + (10.0 * fn_ - 4.0) * (rw_b(0.55) - a) / 1.5
            }
        }
    }
}

/// Holtrop (1984) calm-water resistance of `hull` at `speed_mps`: the 1984 form factor and the 1984
/// wave resistance (m₄ and the Fn ≥ 0.55 branch); S and i_E, when not given, by the 1982 formulas;
/// bulb, transom, correlation and appendages as Holtrop & Mennen (1982) (see the module doc for the
/// table of variants and \[M\] parts).
///
/// Negative speeds are treated as 0 (the method is for ahead motion only); the result is finite
/// and every component except the signed R_A is ≥ 0 for every finite speed; R(0) = 0 exactly.
#[cfg(test)]
pub(crate) fn resistance(hull: &HoltropHull, speed_mps: f64) -> HoltropComponents {
    resistance_with(hull, speed_mps, HoltropOptions::HOLTROP_1984)
}

/// As [`resistance`], with the 1982/1984 variant of 1 + k₁ and R_W chosen by `options`.
#[cfg(test)]
pub(crate) fn resistance_with(
    hull: &HoltropHull,
    speed_mps: f64,
    options: HoltropOptions,
) -> HoltropComponents {
    resistance_for(hull, &hull_coefficients(hull), speed_mps, options)
}

/// A hull with its speed-independent coefficients worked out once, for evaluation at every
/// step of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedHoltrop {
    /// The hull form.
    pub(crate) hull: HoltropHull,
    /// [`hull_coefficients`] of `hull`.
    pub(crate) coefficients: HoltropCoefficients,
}

impl PreparedHoltrop {
    /// Prepares `hull`.
    pub(crate) fn new(hull: HoltropHull) -> Self {
        let coefficients = hull_coefficients(&hull);
        PreparedHoltrop { hull, coefficients }
    }

    /// The Holtrop (1984) resistance at `speed_mps`.
    pub(crate) fn resistance(&self, speed_mps: f64) -> HoltropComponents {
        resistance_for(
            &self.hull,
            &self.coefficients,
            speed_mps,
            HoltropOptions::HOLTROP_1984,
        )
    }
}

/// The speed-dependent part of the method, given the hull's coefficients `c`.
fn resistance_for(
    hull: &HoltropHull,
    c: &HoltropCoefficients,
    speed_mps: f64,
    options: HoltropOptions,
) -> HoltropComponents {
    // NaN or negative speed → 0; the method has no astern form.
    let v = if speed_mps > 0.0 { speed_mps } else { 0.0 };
    let rho = hull.water_density_kg_m3;
    let g = hull.gravity_mps2;
    let l = hull.length_wl_m;
    let b = hull.beam_m;
    let tf = hull.draught_fore_m;
    let s = c.wetted_surface_m2;
    let q = 0.5 * rho * v * v;

    let froude_number = v / (g * l).sqrt();
    let reynolds_number = v * l / hull.kinematic_viscosity_m2_s;
    // ITTC-1957 line, with the crate's clamp of Rn below 10⁵ (C_F stays finite at V = 0
    // and R_F = ½ρV²S C_F is then exactly 0).
    let cf = ittc1957_friction(reynolds_number);
    let frictional_n = q * s * cf;

    let form_factor = match options.form_factor {
        #[cfg(test)]
        FormFactorVariant::Holtrop1982 => c.form_factor_1982,
        FormFactorVariant::Holtrop1984 => c.form_factor_1984,
    };

    // HM82: R_APP = ½ρV² S_APP (1 + k₂)_eq C_F [V], plus the bow-thruster tunnel
    // R_BTO = ρV²πd²C_BTO [M, not confirmed against the original].
    let d_bt = hull.bow_thruster_diameter_m;
    let appendage_n = q * hull.appendage_area_m2.max(0.0) * hull.appendage_form_factor * cf
        + rho * v * v * std::f64::consts::PI * d_bt * d_bt * hull.bow_thruster_drag_coefficient;

    // HM82/H84 wave resistance; zero below the threshold (see WAVE_RESISTANCE_MIN_FROUDE).
    let wave_n = if froude_number >= WAVE_RESISTANCE_MIN_FROUDE && froude_number.is_finite() {
        rho * g
            * hull.displacement_m3
            * wave_resistance_per_weight(c, froude_number, options.wave_resistance)
    } else {
        0.0
    };

    // HM82 bulbous bow near the surface.
    let abt = hull.bulb_area_m2.max(0.0);
    let hb = hull.bulb_centre_height_m;
    let bulb_n = if abt > 0.0 && v > 0.0 {
        // exp(−3 P_B^−2) with P_B = 0.56 √A_BT/(T_F − 1.5 h_B), written as
        // exp(−3 (T_F − 1.5h_B)²/(0.56² A_BT)) so it is finite at T_F = 1.5 h_B. A bulb centre
        // above T_F/1.5 means strong emergence (P_B → ∞, factor → 1); use 1 there rather than
        // the meaningless negative P_B.
        let immersion_pb = tf - 1.5 * hb;
        let emergence = if immersion_pb > 0.0 {
            (-3.0 * immersion_pb * immersion_pb / (0.56 * 0.56 * abt)).exp()
        } else {
            1.0
        };
        // Fn_i = V/√{g (T_F − h_B − 0.25 √A_BT) + 0.15 V²}; the immersion is clamped at 0 so that
        // an emerged bulb gives Fn_i ≤ 1/√0.15 instead of the root of a negative number.
        let immersion = (tf - hb - 0.25 * abt.sqrt()).max(0.0);
        let fni = v / (g * immersion + 0.15 * v * v).sqrt();
        0.11 * emergence * fni.powi(3) * abt.powf(1.5) * rho * g / (1.0 + fni * fni)
    } else {
        0.0
    };

    // HM82 immersed transom.
    let at = hull.transom_area_m2.max(0.0);
    let transom_n = if at > 0.0 && v > 0.0 {
        let cwp = hull.waterplane_coefficient;
        let fnt = v / (2.0 * g * at / (b + b * cwp)).max(MIN_POWER_BASE).sqrt();
        // c₆ = 0.2(1 − 0.2 Fn_T) for Fn_T < 5, else 0: the transom runs dry from Fn_T = 5.
        let c6 = if fnt < 5.0 {
            0.2 * (1.0 - 0.2 * fnt)
        } else {
            0.0
        };
        q * at * c6
    } else {
        0.0
    };

    // HM82 correlation allowance.
    let correlation_n = q * s * c.correlation_allowance;

    let total_n =
        frictional_n * form_factor + appendage_n + wave_n + bulb_n + transom_n + correlation_n;

    HoltropComponents {
        frictional_n,
        form_factor,
        appendage_n,
        wave_n,
        bulb_n,
        transom_n,
        correlation_n,
        total_n,
        wetted_surface_m2: s,
        froude_number,
        reynolds_number,
        friction_coefficient: cf,
        correlation_allowance: c.correlation_allowance,
        effective_power_w: total_n * v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sea-water density \[kg/m³\] of the Holtrop–Mennen 1982 example (15 °C).
    const SEA_WATER_DENSITY_KG_M3: f64 = 1025.0;

    /// Sea-water kinematic viscosity \[m²/s\] at 15 °C, the value of the Holtrop–Mennen 1982
    /// example.
    const SEA_WATER_VISCOSITY_M2_S: f64 = 1.18831e-6;

    const KNOT: f64 = 1852.0 / 3600.0;

    /// Holtrop & Mennen (1982) example ship: the paper's inputs, as transcribed in LOTUSim-Xdyn
    /// `HoltropMennenForceModelTest.cpp` (L_PP 200 m; the method uses L_WL 205 m).
    fn example_1982() -> HoltropHull {
        HoltropHull {
            length_wl_m: 205.0,
            beam_m: 32.0,
            draught_fore_m: 10.0,
            draught_aft_m: 10.0,
            displacement_m3: 37500.0,
            lcb_percent_l: -0.75,
            midship_coefficient: 0.98,
            waterplane_coefficient: 0.75,
            bulb_area_m2: 20.0,
            bulb_centre_height_m: 4.0,
            transom_area_m2: 16.0,
            wetted_surface_m2: None,
            stern_coefficient: 10.0,
            appendage_area_m2: 50.0,
            appendage_form_factor: 1.5,
            bow_thruster_diameter_m: 0.0,
            bow_thruster_drag_coefficient: 0.0,
            half_entrance_angle_rad: None,
            hull_roughness_m: None,
            water_density_kg_m3: SEA_WATER_DENSITY_KG_M3,
            kinematic_viscosity_m2_s: SEA_WATER_VISCOSITY_M2_S,
            gravity_mps2: HOLTROP_GRAVITY_MPS2,
        }
    }

    /// Holtrop (1984) small fast ship: the paper's inputs (S and i_E given), as in the
    /// LOTUSim-Xdyn test "Example from Holtrop's 1984 paper".
    fn example_1984() -> HoltropHull {
        HoltropHull {
            length_wl_m: 50.0,
            beam_m: 12.0,
            draught_fore_m: 3.1,
            draught_aft_m: 3.3,
            displacement_m3: 900.0,
            lcb_percent_l: -4.5,
            midship_coefficient: 0.78,
            waterplane_coefficient: 0.80,
            bulb_area_m2: 0.0,
            bulb_centre_height_m: 0.0,
            transom_area_m2: 10.0,
            wetted_surface_m2: Some(584.9),
            stern_coefficient: 0.0,
            appendage_area_m2: 50.0,
            appendage_form_factor: 3.0,
            bow_thruster_diameter_m: 0.0,
            bow_thruster_drag_coefficient: 0.0,
            half_entrance_angle_rad: Some(25.0_f64.to_radians()),
            hull_roughness_m: None,
            water_density_kg_m3: SEA_WATER_DENSITY_KG_M3,
            kinematic_viscosity_m2_s: SEA_WATER_VISCOSITY_M2_S,
            gravity_mps2: HOLTROP_GRAVITY_MPS2,
        }
    }

    #[track_caller]
    fn close(name: &str, got: f64, want: f64, tol: f64) {
        assert!(
            (got - want).abs() <= tol,
            "{name}: got {got}, want {want} ± {tol} (off by {})",
            got - want
        );
    }

    // Tolerances: a value printed with n digits after the point is matched to half a unit of
    // its last digit (±0.5·10⁻ⁿ), the precision the print carries. "Recomputed" values are an
    // independent evaluation of the papers' formulas with the papers' inputs, kept to more digits
    // than the papers print; they are matched to their half unit, and the papers' printed values
    // to a looser tolerance (HM82 example: R_W ±0.1 %, R_T ±0.2 %; H84 example: R_T ±1 %, the
    // tolerance of the LOTUSim-Xdyn test).

    #[test]
    fn example_1982_coefficients_match_paper_and_recomputation() {
        let h = example_1982();
        let c = hull_coefficients(&h);
        let fn_ = 25.0 * KNOT / (HOLTROP_GRAVITY_MPS2 * 205.0).sqrt();
        // Recomputed values of the HM82 example (25 kn).
        close("Fn", fn_, 0.28679, 5e-6);
        close("C_P", c.prismatic_coefficient, 0.58331, 5e-6);
        close("C_B", c.block_coefficient, 0.57165, 5e-6);
        close("L_R", c.length_of_run_m, 81.385, 5e-4);
        close("c12", c.c12, 0.51022, 5e-6);
        close("1+k1 (1982)", c.form_factor_1982, 1.15644, 5e-6);
        close("S", c.wetted_surface_m2, 7381.449, 5e-4);
        close("i_E", c.half_entrance_angle_rad.to_degrees(), 12.077, 5e-4);
        close("c7", c.c7, 0.15610, 5e-6);
        close("c1", c.c1, 1.39773, 5e-6);
        close("c2", c.c2, 0.75947, 5e-6);
        close("c3", c.c3, 0.02119, 5e-6);
        close("c5", c.c5, 0.95918, 5e-6);
        close("m1", c.m1, -2.12740, 5e-6);
        let m2 = c.c15 * c.prismatic_coefficient.powi(2) * (-0.1 * fn_.powi(-2)).exp();
        close("m2", m2, -0.17087, 5e-6);
        close("lambda", c.lambda, 0.65128, 5e-6);
        close("C_A", c.correlation_allowance, 0.000352, 5e-7);
        // The H84 form factor gives 1.185 for this ship (recomputed).
        close("1+k1 (1984)", c.form_factor_1984, 1.185, 5e-4);
        // Paper column (printed to 4 significant figures).
        close("S paper", c.wetted_surface_m2, 7381.45, 5e-3);
        close(
            "i_E paper",
            c.half_entrance_angle_rad.to_degrees(),
            12.08,
            5e-3,
        );
        close("1+k1 paper", c.form_factor_1982, 1.156, 5e-4);
        close("c1 paper", c.c1, 1.398, 5e-4);
        close("c2 paper", c.c2, 0.7595, 5e-5);
        close("c5 paper", c.c5, 0.9592, 5e-5);
        close("m1 paper", c.m1, -2.1274, 5e-5);
        close("lambda paper", c.lambda, 0.6513, 5e-5);
    }

    #[test]
    fn example_1982_components_match_paper_and_recomputation() {
        let h = example_1982();
        let v = 25.0 * KNOT;
        let r = resistance_with(&h, v, HoltropOptions::HOLTROP_MENNEN_1982);
        // Recomputed values of the HM82 example, kept in kN to 2 decimals (3 for R_B): ±5 N.
        close("C_F", r.friction_coefficient, 0.001390, 5e-7);
        close("1+k1", r.form_factor, 1.15644, 5e-6);
        close("S", r.wetted_surface_m2, 7381.449, 5e-4);
        close("R_F", r.frictional_n, 869.64e3, 5.0);
        close("R_APP", r.appendage_n, 8.84e3, 5.0);
        close("R_W", r.wave_n, 556.84e3, 5.0);
        close("R_B", r.bulb_n, 0.049e3, 0.5);
        assert_eq!(r.transom_n, 0.0, "R_TR: Fn_T > 5, transom dry");
        close("R_A", r.correlation_n, 220.57e3, 5.0);
        close("R_T", r.total_n, 1791.98e3, 5.0);
        close("P_E", r.effective_power_w, 23047e3, 500.0);
        let sum = r.frictional_n * r.form_factor
            + r.appendage_n
            + r.wave_n
            + r.bulb_n
            + r.transom_n
            + r.correlation_n;
        close("R_T = sum", r.total_n, sum, 1e-6);
        // The paper's printed values. R_F and R_APP are printed to 10 N, and the recomputation
        // differs from the paper by one printed unit there (869.63 vs 869.64, 8.83 vs 8.84), so
        // allow that unit plus half a unit of rounding: ±15 N.
        close("R_F paper", r.frictional_n, 869.63e3, 15.0);
        close("R_APP paper", r.appendage_n, 8.83e3, 15.0);
        close("R_W paper", r.wave_n, 557.11e3, 557.11e3 * 1e-3);
        close("R_T paper", r.total_n, 1793.26e3, 1793.26e3 * 2e-3);
        // The paper's R_A = 221.98 kN is inconsistent with its own C_A (the LOTUSim-Xdyn test
        // calls it a "rounding error in the reference paper"):
        // ½ρV²S·C_A with the printed C_A = 0.000352 gives the recomputed value instead.
        let ra_printed_ca = 0.5 * 1025.0 * v * v * r.wetted_surface_m2 * 0.000352;
        close(
            "R_A from printed C_A",
            r.correlation_n,
            ra_printed_ca,
            220.57e3 * 1.5e-3,
        );
    }

    #[test]
    fn example_1982_ship_with_1984_method() {
        // Recomputed: R_W = 553.79 kN with the 1984 m4 (±5 N, kept to 10 N), and the H84
        // 1 + k1 = 1.185. resistance() is the 1984 method.
        let r = resistance(&example_1982(), 25.0 * KNOT);
        close("R_W 1984", r.wave_n, 553.79e3, 5.0);
        close("1+k1 1984", r.form_factor, 1.185, 5e-4);
        // The other components do not depend on the variant.
        close("R_F", r.frictional_n, 869.64e3, 5.0);
        close("R_A", r.correlation_n, 220.57e3, 5.0);
    }

    #[test]
    fn example_1984_matches_paper_and_recomputation() {
        let h = example_1984();
        let c = hull_coefficients(&h);
        // H84 example: the paper's 1 + k1 = 1.297; the HM82 form gives 1.2785 (recomputed).
        close("1+k1 1984", c.form_factor_1984, 1.297, 5e-4);
        close("1+k1 1982", c.form_factor_1982, 1.2785, 5e-5);
        // (V kn, Fn, R_W, R_APP, R_TR, R_T) recomputed, kN to 1 decimal (±50 N), Fn to 3 (±5e-4).
        let table = [
            (25.0, 0.581, 475.0, 21.0, 24.8, 659.1),
            (27.0, 0.627, 512.4, 24.3, 15.5, 712.2),
            (29.0, 0.674, 539.3, 27.8, 2.3, 752.6),
            (31.0, 0.720, 563.9, 31.5, 0.0, 803.4),
            (33.0, 0.767, 589.9, 35.4, 0.0, 859.5),
            (35.0, 0.813, 618.5, 39.5, 0.0, 920.1),
        ];
        // Paper R_W and R_T (kN, integers).
        let paper = [
            (475.0, 662.0),
            (512.0, 715.0),
            (539.0, 756.0),
            (564.0, 807.0),
            (590.0, 864.0),
            (618.0, 925.0),
        ];
        for (&(kn, fn_, rw, rapp, rtr, rt), &(rw_p, rt_p)) in table.iter().zip(paper.iter()) {
            let r = resistance(&h, kn * KNOT);
            let tag = |q: &str| format!("{q} at {kn} kn");
            close(&tag("Fn"), r.froude_number, fn_, 5e-4 + 1e-9);
            close(&tag("R_W"), r.wave_n, rw * 1e3, 50.0);
            close(&tag("R_APP"), r.appendage_n, rapp * 1e3, 50.0);
            close(&tag("R_TR"), r.transom_n, rtr * 1e3, 50.0);
            close(&tag("R_T"), r.total_n, rt * 1e3, 50.0);
            assert_eq!(r.bulb_n, 0.0, "no bulb");
            close(&tag("R_W paper"), r.wave_n, rw_p * 1e3, rw_p * 1e3 * 1e-3);
            // The recomputed R_T is 0.4–0.5 % below the paper's print, cause unknown (perhaps
            // the paper's C_A or ν; the components match).
            close(&tag("R_T paper"), r.total_n, rt_p * 1e3, rt_p * 1e3 * 1e-2);
        }
    }

    #[test]
    fn wave_branch_interpolation_is_continuous() {
        // Holtrop (1984): R_W-A up to Fn 0.40, R_W-B from 0.55, linear in between, so R_W is
        // continuous at both ends.
        let h = example_1984();
        let g_l = (HOLTROP_GRAVITY_MPS2 * h.length_wl_m).sqrt();
        for fn_edge in [0.40, 0.55] {
            let below = resistance(&h, (fn_edge - 1e-9) * g_l).wave_n;
            let above = resistance(&h, (fn_edge + 1e-9) * g_l).wave_n;
            close("R_W continuity", below, above, 1e-3 * below.abs().max(1.0));
        }
    }

    #[test]
    fn zero_speed_is_exactly_zero() {
        for h in [example_1982(), example_1984()] {
            for opts in [
                HoltropOptions::HOLTROP_1984,
                HoltropOptions::HOLTROP_MENNEN_1982,
            ] {
                let r = resistance_with(&h, 0.0, opts);
                assert_eq!(r.total_n, 0.0);
                assert_eq!(r.frictional_n, 0.0);
                assert_eq!(r.wave_n, 0.0);
                assert_eq!(r.appendage_n, 0.0);
                assert_eq!(r.bulb_n, 0.0);
                assert_eq!(r.transom_n, 0.0);
                assert_eq!(r.correlation_n, 0.0);
                assert_eq!(r.effective_power_w, 0.0);
                assert!(r.friction_coefficient.is_finite() && r.form_factor.is_finite());
            }
        }
    }

    #[test]
    fn low_speeds_are_finite_and_non_negative() {
        for h in [example_1982(), example_1984()] {
            for v in [0.0, 1e-12, 0.01, 0.5, 1.0] {
                for opts in [
                    HoltropOptions::HOLTROP_1984,
                    HoltropOptions::HOLTROP_MENNEN_1982,
                ] {
                    let r = resistance_with(&h, v, opts);
                    for (name, x) in [
                        ("R_F", r.frictional_n),
                        ("R_APP", r.appendage_n),
                        ("R_W", r.wave_n),
                        ("R_B", r.bulb_n),
                        ("R_TR", r.transom_n),
                        ("R_A", r.correlation_n),
                        ("R_T", r.total_n),
                        ("P_E", r.effective_power_w),
                    ] {
                        assert!(x.is_finite() && x >= 0.0, "{name} = {x} at {v} m/s");
                    }
                }
            }
        }
    }

    #[test]
    fn below_the_m4_underflow_the_wave_resistance_keeps_its_bits() {
        // The 1984 exponent as Holtrop (1984) writes it, every term evaluated.
        let in_place = |c: &HoltropCoefficients, f: f64| {
            let cos_f = (c.lambda * f.powi(-2)).cos();
            c.c1 * c.c2 * c.c5 * capped_exp(c.m1 * f.powf(-0.9) + m4(c, f) * cos_f)
        };
        for hull in [example_1982(), example_1984()] {
            let c = hull_coefficients(&hull);
            let mut fn_ = WAVE_RESISTANCE_MIN_FROUDE;
            while fn_ < 0.06 {
                if fn_ < M4_UNDERFLOW_FROUDE {
                    assert_eq!(m4(&c, fn_), 0.0, "m4 at Fn {fn_}");
                }
                let got = wave_resistance_per_weight(&c, fn_, WaveResistanceVariant::Holtrop1984);
                assert_eq!(got.to_bits(), in_place(&c, fn_).to_bits(), "Fn {fn_}");
                fn_ += 1.0e-6;
            }
        }
    }

    #[test]
    fn wave_resistance_cut_off_below_threshold_without_a_step() {
        let h = example_1982();
        let g_l = (HOLTROP_GRAVITY_MPS2 * h.length_wl_m).sqrt();
        let below = resistance(&h, 0.999 * WAVE_RESISTANCE_MIN_FROUDE * g_l);
        assert_eq!(below.wave_n, 0.0);
        let at = resistance(&h, WAVE_RESISTANCE_MIN_FROUDE * g_l);
        // The formula's own value at the threshold is ~1e-23 N: the cut leaves no step.
        assert!(
            at.wave_n >= 0.0 && at.wave_n < 1e-9,
            "R_W at threshold = {}",
            at.wave_n
        );
        // And R_W is negligible for Fn ≲ 0.1: < 1 % of R_T there.
        let r = resistance(&h, 0.1 * g_l);
        assert!(
            r.wave_n < 0.01 * r.total_n,
            "R_W/R_T at Fn 0.1 = {}",
            r.wave_n / r.total_n
        );
    }

    #[test]
    fn negative_and_nan_speed_are_treated_as_rest() {
        let h = example_1982();
        for v in [-3.0, f64::NAN, f64::NEG_INFINITY] {
            let r = resistance(&h, v);
            assert_eq!(r.total_n, 0.0, "speed {v}");
        }
    }

    #[test]
    fn total_increases_monotonically_up_to_30_knots() {
        // Example 1, 0–30 kn in 0.01-kn steps, both variants.
        let h = example_1982();
        for opts in [
            HoltropOptions::HOLTROP_1984,
            HoltropOptions::HOLTROP_MENNEN_1982,
        ] {
            let mut prev = resistance_with(&h, 0.0, opts).total_n;
            for i in 1..=3000 {
                let v = i as f64 * 0.01 * KNOT;
                let r = resistance_with(&h, v, opts).total_n;
                assert!(
                    r > prev,
                    "{opts:?}: R_T({} kn) = {r} ≤ {prev}",
                    i as f64 * 0.01
                );
                prev = r;
            }
        }
    }

    #[test]
    fn roughness_allowance_is_zero_at_standard_roughness() {
        let mut h = example_1982();
        let base = hull_coefficients(&h).correlation_allowance;
        h.hull_roughness_m = Some(150e-6);
        assert_eq!(hull_coefficients(&h).correlation_allowance, base);
        h.hull_roughness_m = Some(300e-6);
        // ΔC_A = (0.105·(300e-6)^(1/3) − 0.005579)/205^(1/3) = 0.0014500/5.8964 ≈ 2.459e-4.
        let dca = (0.105 * 300e-6_f64.cbrt() - 0.005579) / 205.0_f64.cbrt();
        close(
            "ΔC_A",
            hull_coefficients(&h).correlation_allowance - base,
            dca,
            1e-12,
        );
        close("ΔC_A by hand", dca, 2.459e-4, 5e-8);
    }

    #[test]
    fn bow_thruster_tunnel_adds_to_appendage_resistance() {
        // Bow-thruster tunnel R_BTO = ρV²πd²C_BTO adds to R_APP.
        let mut h = example_1982();
        let v = 5.0;
        let without = resistance(&h, v).appendage_n;
        h.bow_thruster_diameter_m = 2.0;
        h.bow_thruster_drag_coefficient = 0.005;
        let with = resistance(&h, v).appendage_n;
        let rbto = 1025.0 * 25.0 * std::f64::consts::PI * 4.0 * 0.005;
        close("R_BTO", with - without, rbto, 1e-9);
    }

    #[test]
    fn out_of_range_hulls_stay_finite() {
        let mut hulls = Vec::new();
        let mut h = example_1982();
        h.displacement_m3 = 70000.0; // C_P > 1
        hulls.push(h);
        let mut h = example_1982();
        h.half_entrance_angle_rad = Some(std::f64::consts::FRAC_PI_2); // i_E = 90°
        hulls.push(h);
        let mut h = example_1982();
        h.bulb_centre_height_m = 20.0; // bulb above the waterline
        hulls.push(h);
        let mut h = example_1982();
        h.bulb_centre_height_m = 10.0 / 1.5; // T_F = 1.5 h_B
        hulls.push(h);
        let mut h = example_1982();
        h.transom_area_m2 = 1000.0; // c5 < 0
        hulls.push(h);
        let mut h = example_1982();
        h.beam_m = 150.0; // L/B < 2, C_P small
        hulls.push(h);
        let mut h = example_1982();
        h.lcb_percent_l = -40.0; // 1 − C_P + 0.0225 lcb < 0
        hulls.push(h);
        let mut h = example_1982();
        h.draught_fore_m = 0.1;
        h.draught_aft_m = 0.1; // T/L < 0.02, huge L/T
        hulls.push(h);
        for (i, h) in hulls.iter().enumerate() {
            for v in [0.0, 0.01, 0.5, 5.0, 15.0, 30.0, 60.0] {
                for opts in [
                    HoltropOptions::HOLTROP_1984,
                    HoltropOptions::HOLTROP_MENNEN_1982,
                ] {
                    let r = resistance_with(h, v, opts);
                    for x in [
                        r.frictional_n,
                        r.form_factor,
                        r.appendage_n,
                        r.wave_n,
                        r.bulb_n,
                        r.transom_n,
                        r.correlation_n,
                        r.total_n,
                    ] {
                        assert!(x.is_finite(), "hull {i} at {v} m/s: {r:?}");
                    }
                    assert!(r.wave_n >= 0.0 && r.bulb_n >= 0.0 && r.transom_n >= 0.0);
                }
            }
        }
    }
}
