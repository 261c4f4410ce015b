//! Rudder forces with propeller slipstream and flow straightening (seed eqs. 12–19; MMG,
//! handbook `model.md` §3.4; Son & Nomoto as coded in MSS, `model.md` §4).
//!
//! F_N = ½ρA_R f_α U_R² sin α_R with α_R = δ − atan2(v_R, u_R) and U_R² = u_R² + v_R²;
//! X_R = −(1 − t_R) F_N sin δ, Y_R = −(1 + a_H) F_N cos δ, N_R = −(x_R + a_H x_H) F_N cos δ,
//! K_R = −z_R Y_R (the rudder force acts at depth z_R below O).
//!
//! The lateral inflow v_R uses the MMG sign (v_R = U γ_R β_R, positive when the flow comes from
//! port relative to the rudder). Son & Nomoto's v_R has the opposite sign and is converted.
//! No stall model: the lift is f_α sin α_R at all angles (handbook `propulsion.md` §6.3).

use super::{ForceInput, ForceModel, Loads};
use std::f64::consts::PI;

/// Longitudinal inflow speed u_R at the rudder from the propeller slipstream.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Slipstream {
    /// MMG: u_R = ε√(η[u_P + κ(√(u_P² + 8K_T n²D²/π) − u_P)]² + (1 − η)u_P²), the multiplied-out
    /// form that is regular at J = 0 (handbook `model.md` §3.4).
    Mmg {
        /// ε = (1 − w_R)/(1 − w_P) [-].
        epsilon: f64,
        /// κ [-].
        kappa: f64,
        /// η = D/H_R [-], capped at 1 (a propeller larger than the rudder span covers it all).
        eta: f64,
    },
    /// Son & Nomoto: u_R = ε√(u_P² + 8kK_T n²D²/π) (u_R = u_P ε √(1 + 8kK_T/(πJ²)) multiplied out).
    SonNomoto {
        /// ε [-].
        epsilon: f64,
        /// k [-].
        k: f64,
    },
}

/// Lateral inflow v_R at the rudder (flow straightening by hull and propeller).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FlowStraightening {
    /// MMG: v_R = U γ_R β_R with β_R = β − l'_R r'; γ_R takes the value for the sign of β_R.
    Mmg {
        /// γ_R for β_R < 0 [-].
        gamma_negative: f64,
        /// γ_R for β_R > 0 [-].
        gamma_positive: f64,
        /// l'_R = l_R/Lpp [-].
        lever_lpp: f64,
    },
    /// Son & Nomoto: v_R(S&N sign)/U = γv' + c_Rr r' + c_Rrrr r'³ + c_Rrrv r'²v'.
    SonNomoto {
        /// γ [-].
        gamma: f64,
        /// c_Rr [-].
        c_rr: f64,
        /// c_Rrrr [-].
        c_rrrr: f64,
        /// c_Rrrv [-].
        c_rrrv: f64,
    },
}

/// One rudder behind the propeller.
#[derive(Debug, Clone, PartialEq)]
pub struct Rudder {
    /// Movable rudder area A_R [m²].
    pub(crate) area_m2: f64,
    /// Lift-slope factor f_α (Fujii: 6.13Λ/(Λ + 2.25)) [1/rad].
    pub(crate) lift_slope: f64,
    /// Longitudinal position x_R [m], negative aft of midship.
    pub(crate) position_m: f64,
    /// Depth of the centre of effort below O [m] (used for K_R only).
    pub(crate) depth_m: f64,
    /// Rudder drag factor t_R [-]: X_R = −(1 − t_R) F_N sin δ.
    pub(crate) drag_factor: f64,
    /// Hull–rudder interaction a_H [-].
    pub(crate) interaction_factor: f64,
    /// Position of the interaction force x_H [m].
    pub(crate) interaction_position_m: f64,
    /// Slipstream model.
    pub(crate) slipstream: Slipstream,
    /// Flow-straightening model.
    pub straightening: FlowStraightening,
    /// Propeller diameter [m] (slipstream).
    pub(crate) propeller_diameter_m: f64,
    /// Lpp [m] (non-dimensional rates).
    pub(crate) lpp_m: f64,
    /// Water density [kg/m³].
    pub(crate) density_kg_m3: f64,
}

/// The rudder's inflow and normal force, for output and tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RudderFlow {
    /// u_R [m/s].
    pub(crate) axial_mps: f64,
    /// v_R (MMG sign) [m/s].
    pub(crate) lateral_mps: f64,
    /// Effective angle of attack α_R [rad].
    pub(crate) angle_of_attack_rad: f64,
    /// Normal force F_N [N].
    pub(crate) normal_force_n: f64,
}

impl Rudder {
    /// Inflow and normal force for the given input.
    pub(crate) fn flow(&self, input: &ForceInput) -> RudderFlow {
        let k = &input.kinematics;
        let op = &input.propeller;
        let u_p = op.inflow_mps.max(0.0);
        let n = op.rate_rps.max(0.0);
        let jet = (u_p * u_p
            + 8.0 * op.thrust_coefficient * n * n * self.propeller_diameter_m.powi(2) / PI)
            .max(0.0)
            .sqrt();
        let axial_mps = match self.slipstream {
            Slipstream::Mmg {
                epsilon,
                kappa,
                eta,
            } => {
                let inner = u_p + kappa * (jet - u_p);
                epsilon * (eta * inner * inner + (1.0 - eta) * u_p * u_p).sqrt()
            }
            Slipstream::SonNomoto { epsilon, k: kk } => {
                let j2 = (u_p * u_p
                    + 8.0 * kk * op.thrust_coefficient * n * n * self.propeller_diameter_m.powi(2)
                        / PI)
                    .max(0.0);
                epsilon * j2.sqrt()
            }
        };
        let rp = k.yaw_rate_prime(self.lpp_m);
        let lateral_mps = match self.straightening {
            FlowStraightening::Mmg {
                gamma_negative,
                gamma_positive,
                lever_lpp,
            } => {
                let beta_r = k.drift - lever_lpp * rp;
                let gamma = if beta_r < 0.0 {
                    gamma_negative
                } else {
                    gamma_positive
                };
                k.speed * gamma * beta_r
            }
            FlowStraightening::SonNomoto {
                gamma,
                c_rr,
                c_rrrr,
                c_rrrv,
            } => {
                let vp = k.sway_prime();
                -k.speed * (gamma * vp + c_rr * rp + c_rrrr * rp.powi(3) + c_rrrv * rp * rp * vp)
            }
        };
        let angle_of_attack_rad = input.rudder_angle_rad - lateral_mps.atan2(axial_mps);
        let speed2 = axial_mps * axial_mps + lateral_mps * lateral_mps;
        let normal_force_n = 0.5
            * self.density_kg_m3
            * self.area_m2
            * self.lift_slope
            * speed2
            * angle_of_attack_rad.sin();
        RudderFlow {
            axial_mps,
            lateral_mps,
            angle_of_attack_rad,
            normal_force_n,
        }
    }
}

impl ForceModel for Rudder {
    fn loads(&self, input: &ForceInput) -> Loads {
        let f = self.flow(input).normal_force_n;
        let (s, c) = input.rudder_angle_rad.sin_cos();
        let sway = -(1.0 + self.interaction_factor) * f * c;
        Loads {
            surge_n: -(1.0 - self.drag_factor) * f * s,
            sway_n: sway,
            roll_nm: -self.depth_m * sway,
            yaw_nm: -(self.position_m + self.interaction_factor * self.interaction_position_m)
                * f
                * c,
        }
    }
}

/// Fujii's lift-slope factor f_α = 6.13Λ/(Λ + 2.25) for aspect ratio Λ (seed eq. 17).
pub(crate) fn fujii_lift_slope(aspect_ratio: f64) -> f64 {
    6.13 * aspect_ratio / (aspect_ratio + 2.25)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::{Kinematics, PropellerOperatingPoint};

    fn kvlcc2() -> Rudder {
        // ships.md §1.3 (MMG KVLCC2 set), full scale.
        Rudder {
            area_m2: 112.5,
            lift_slope: 2.747,
            position_m: -0.5 * 320.0,
            depth_m: 0.0,
            drag_factor: 0.387,
            interaction_factor: 0.312,
            interaction_position_m: -0.464 * 320.0,
            slipstream: Slipstream::Mmg {
                epsilon: 1.09,
                kappa: 0.5,
                eta: 0.626,
            },
            straightening: FlowStraightening::Mmg {
                gamma_negative: 0.395,
                gamma_positive: 0.640,
                lever_lpp: -0.710,
            },
            propeller_diameter_m: 9.86,
            lpp_m: 320.0,
            density_kg_m3: 1025.0,
        }
    }

    fn input(u: f64, delta: f64, n: f64, kt: f64, u_p: f64) -> ForceInput {
        ForceInput {
            time_s: 0.0,
            pose: Default::default(),
            kinematics: Kinematics::new(u, 0.0, 0.0, 0.0, 0.0),
            rudder_angle_rad: delta,
            propeller: PropellerOperatingPoint {
                rate_rps: n,
                wake_fraction: 0.4,
                inflow_mps: u_p,
                advance_ratio: u_p / (n * 9.86),
                thrust_coefficient: kt,
                thrust_n: 0.0,
            },
        }
    }

    #[test]
    fn multiplied_out_slipstream_matches_textbook_form() {
        // u_R = ε u_P √(η{1 + κ[√(1 + 8K_T/(πJ²)) − 1]}² + 1 − η)   (model.md §3.4)
        let r = kvlcc2();
        let (u_p, n, kt) = (4.8, 1.3, 0.18);
        let j = u_p / (n * 9.86);
        let textbook = 1.09
            * u_p
            * (0.626 * (1.0 + 0.5 * ((1.0 + 8.0 * kt / (PI * j * j)).sqrt() - 1.0)).powi(2) + 1.0
                - 0.626)
                .sqrt();
        let flow = r.flow(&input(8.0, 0.0, n, kt, u_p));
        assert!((flow.axial_mps - textbook).abs() < 1e-12);
    }

    #[test]
    fn bollard_slipstream_is_finite() {
        // u_R(u_P = 0) = ε κ n D √(8 η K_T / π)
        let r = kvlcc2();
        let flow = r.flow(&input(0.0, 0.0, 1.0, 0.29, 0.0));
        let expected = 1.09 * 0.5 * 9.86 * (8.0 * 0.626 * 0.29 / PI).sqrt();
        assert!((flow.axial_mps - expected).abs() < 1e-12);
    }

    #[test]
    fn positive_rudder_turns_to_starboard() {
        let r = kvlcc2();
        let loads = r.loads(&input(8.0, 35f64.to_radians(), 1.3, 0.18, 4.8));
        assert!(loads.sway_n < 0.0, "side force at the stern to port");
        assert!(loads.yaw_nm > 0.0, "bow to starboard");
        assert!(loads.surge_n < 0.0, "rudder drag");
        // N_R/Y_R = (x_R + a_H x_H)/(1 + a_H) by hand.
        let lever = (-0.5 * 320.0 - 0.312 * 0.464 * 320.0) / 1.312;
        assert!((loads.yaw_nm / loads.sway_n - lever).abs() < 1e-9);
    }

    #[test]
    fn son_nomoto_lateral_inflow_sign() {
        // S&N: α_R = δ + atan(v_R/u_R) with v_R = γ v' + ...; for v' > 0 (moving to starboard)
        // the effective angle increases. Our MMG-sign v_R is its negative.
        let mut r = kvlcc2();
        r.straightening = FlowStraightening::SonNomoto {
            gamma: 0.088,
            c_rr: -0.156,
            c_rrrr: -0.275,
            c_rrrv: 1.96,
        };
        let mut inp = input(8.0, 0.1, 1.3, 0.18, 4.8);
        inp.kinematics = Kinematics::new(8.0, 1.0, 0.0, 0.0, 0.0);
        let f = r.flow(&inp);
        let u = 65.0_f64.sqrt();
        let vr_sn = u * 0.088 * (1.0 / u);
        assert!((f.angle_of_attack_rad - (0.1 + vr_sn.atan2(f.axial_mps))).abs() < 1e-12);
    }

    #[test]
    fn fujii_matches_kvlcc2_f_alpha() {
        // model.md §2.5 note 3: f_α = 2.747 corresponds to Λ = 1.827; S175 Λ = 1.8219 → 2.743.
        assert!((fujii_lift_slope(1.827) - 2.747).abs() < 1e-3);
        assert!((fujii_lift_slope(1.8219) - 2.743).abs() < 1e-3);
    }
}
