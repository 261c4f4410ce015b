//! Hydrostatic roll restoring moment, K = −ρg∇·GM·sin φ (GZ ≈ GM sin φ, small heel).
//!
//! The seed paper's eq. (3) has no explicit restoring term; the handbook recommends adding it
//! explicitly and keeping the hull's K_φ for the hydrodynamic part only, as Son & Nomoto do
//! (`model.md` §2.2 note 3). Weight and buoyancy form a couple, so the moment is the same
//! about any point.

use super::{ForceInput, ForceModel, Loads};

/// Upright metacentric stability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatics {
    /// Displacement weight ρg∇ [N].
    pub(crate) displacement_weight_n: f64,
    /// Metacentric height GM [m].
    pub(crate) metacentric_height_m: f64,
}

impl ForceModel for Hydrostatics {
    fn loads(&self, input: &ForceInput) -> Loads {
        Loads {
            roll_nm: -self.displacement_weight_n
                * self.metacentric_height_m
                * input.kinematics.phi.sin(),
            ..Loads::ZERO
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::Kinematics;

    #[test]
    fn restoring_moment_opposes_heel() {
        let h = Hydrostatics {
            displacement_weight_n: 2.0e8,
            metacentric_height_m: 0.3,
        };
        let input = ForceInput {
            time_s: 0.0,
            pose: Default::default(),
            kinematics: Kinematics::new(5.0, 0.0, 0.0, 0.0, 0.1),
            rudder_angle_rad: 0.0,
            propeller: Default::default(),
        };
        let k = h.loads(&input).roll_nm;
        assert!((k + 2.0e8 * 0.3 * 0.1f64.sin()).abs() < 1e-6);
    }
}
