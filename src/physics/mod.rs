//! The physics core: force models, equations of motion and integrators.
//!
//! Nothing in here reads files or returns errors: every model is built from an already
//! validated [`ship::ShipModel`] (see [`crate::shipfile`]) and every evaluation is total.
//!
//! Every force model implements [`ForceModel`]: it receives the same [`ForceInput`] (body
//! kinematics, actuator positions and the propeller operating point) and returns [`Loads`] about
//! the body origin O (midship, centre plane, calm waterline). A model whose coefficients refer to
//! another point (the Son & Nomoto hull refers to the centre of gravity) moves its loads to O
//! itself, so the equations of motion only ever add loads about O.

use std::ops::{Add, AddAssign};

pub(crate) mod engine;
pub(crate) mod equations;
pub(crate) mod friction;
pub(crate) mod holtrop;
pub mod hull;
pub(crate) mod hydrostatics;
pub(crate) mod integrator;
pub(crate) mod lowspeed;
pub mod propeller;
pub mod resistance;
pub mod rudder;
pub mod ship;
pub mod state;
pub(crate) mod steering;
pub(crate) mod wageningen;
pub mod wave_drift;
pub(crate) mod wave_drift_empirical;
pub mod waves;
pub mod weather;
pub(crate) mod wind;

/// Below this speed [m/s] the non-dimensional rates v' = v/U and r' = rL/U are formed with this
/// value instead of U, so that nothing divides by zero at rest. The polynomial hull models are
/// not valid at such speeds: where a ship file gives `[hull.low_speed]`, the unified low-speed
/// model (`lowspeed`) takes over from them at low speed, large drift and astern.
pub(crate) const SPEED_FLOOR_MPS: f64 = 1e-6;

/// Forces and moments about the body origin O, in the horizontal body axes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Loads {
    /// Surge force X [N], positive forward.
    pub(crate) surge_n: f64,
    /// Sway force Y [N], positive to starboard.
    pub(crate) sway_n: f64,
    /// Roll moment K [N·m], positive heeling starboard side down.
    pub(crate) roll_nm: f64,
    /// Yaw moment N [N·m], positive turning the bow to starboard.
    pub(crate) yaw_nm: f64,
}

impl Loads {
    /// Zero loads.
    pub(crate) const ZERO: Loads = Loads {
        surge_n: 0.0,
        sway_n: 0.0,
        roll_nm: 0.0,
        yaw_nm: 0.0,
    };

    /// Loads given about a reference point at depth `depth_m` below O (on the centre plane
    /// above or below O), moved to O: K_O = K_ref − z_ref·Y (the x-component of r × F).
    pub(crate) fn moved_from_depth(self, depth_m: f64) -> Loads {
        Loads {
            roll_nm: self.roll_nm - depth_m * self.sway_n,
            ..self
        }
    }
}

impl Add for Loads {
    type Output = Loads;
    fn add(self, o: Loads) -> Loads {
        Loads {
            surge_n: self.surge_n + o.surge_n,
            sway_n: self.sway_n + o.sway_n,
            roll_nm: self.roll_nm + o.roll_nm,
            yaw_nm: self.yaw_nm + o.yaw_nm,
        }
    }
}

impl AddAssign for Loads {
    fn add_assign(&mut self, o: Loads) {
        *self = *self + o;
    }
}

/// Velocities and heel of the body origin O, with the derived speed and drift angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Surge velocity u of O [m/s].
    pub(crate) u: f64,
    /// Sway velocity v of O (midship) [m/s].
    pub(crate) v: f64,
    /// Yaw rate r [rad/s].
    pub(crate) r: f64,
    /// Roll rate p [rad/s].
    pub(crate) p: f64,
    /// Heel φ [rad].
    pub(crate) phi: f64,
    /// Speed U = √(u² + v²) [m/s].
    pub(crate) speed: f64,
    /// Drift angle β = atan2(−v, u) [rad]; 0 at rest.
    pub(crate) drift: f64,
}

impl Kinematics {
    /// Builds the kinematics from the velocity components and heel.
    pub fn new(u: f64, v: f64, r: f64, p: f64, phi: f64) -> Self {
        let speed = u.hypot(v);
        let drift = if speed > 0.0 { (-v).atan2(u) } else { 0.0 };
        Kinematics {
            u,
            v,
            r,
            p,
            phi,
            speed,
            drift,
        }
    }

    /// The speed used to form non-dimensional rates: max(U, [`SPEED_FLOOR_MPS`]) [m/s].
    pub(crate) fn speed_for_scaling(&self) -> f64 {
        self.speed.max(SPEED_FLOOR_MPS)
    }

    /// Non-dimensional yaw rate r' = r·L/U for a length `lpp_m`.
    pub(crate) fn yaw_rate_prime(&self, lpp_m: f64) -> f64 {
        self.r * lpp_m / self.speed_for_scaling()
    }

    /// Non-dimensional sway velocity v' = v/U.
    pub(crate) fn sway_prime(&self) -> f64 {
        self.v / self.speed_for_scaling()
    }

    /// The kinematics seen at a point at depth `depth_m` below O on the centre plane:
    /// v_ref = v − p·z_ref (the y-component of ω × r); the other components are unchanged.
    /// (The Son & Nomoto hull forms v_ref itself, without the drift angle; this is its
    /// reference in the tests.)
    #[cfg(test)]
    pub(crate) fn at_depth(&self, depth_m: f64) -> Kinematics {
        Kinematics::new(self.u, self.v - self.p * depth_m, self.r, self.p, self.phi)
    }
}

/// The propeller's operating point, computed once per evaluation because the rudder's
/// slipstream model needs it as much as the propeller force does.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PropellerOperatingPoint {
    /// Propeller rate n [rev/s].
    pub(crate) rate_rps: f64,
    /// Effective wake fraction w_P [-].
    pub(crate) wake_fraction: f64,
    /// Axial inflow speed u_P = u (1 − w_P) [m/s].
    pub(crate) inflow_mps: f64,
    /// Advance ratio J = u_P/(nD) [-], negative when set astern with n > 0 (0 when n ≤ 0).
    pub(crate) advance_ratio: f64,
    /// Thrust coefficient K_T(J) [-].
    pub(crate) thrust_coefficient: f64,
    /// Open-water thrust T = ρ n² D⁴ K_T [N] (0 when n ≤ 0).
    pub(crate) thrust_n: f64,
}

/// Position and heading of the body origin O in the earth frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// North position x₀ [m].
    pub(crate) north_m: f64,
    /// East position y₀ [m].
    pub(crate) east_m: f64,
    /// Heading ψ [rad], clockwise from north.
    pub(crate) heading_rad: f64,
    /// (sin ψ, cos ψ), formed once per evaluation for every rotation between the earth and the
    /// body axes.
    pub(crate) heading_sin_cos: (f64, f64),
}

impl Pose {
    /// The pose at (`north_m`, `east_m`) [m] with heading `heading_rad` [rad].
    pub(crate) fn new(north_m: f64, east_m: f64, heading_rad: f64) -> Self {
        Pose {
            north_m,
            east_m,
            heading_rad,
            heading_sin_cos: heading_rad.sin_cos(),
        }
    }
}

impl Default for Pose {
    /// At the origin, heading north.
    fn default() -> Self {
        Pose::new(0.0, 0.0, 0.0)
    }
}

/// Everything a force model may look at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceInput {
    /// Simulation time [s] (waves and gusts are functions of time).
    pub time_s: f64,
    /// Earth-frame position and heading (waves are functions of position and relative heading).
    pub pose: Pose,
    /// Body kinematics at O.
    pub kinematics: Kinematics,
    /// Actual rudder angle δ [rad].
    pub rudder_angle_rad: f64,
    /// Propeller operating point.
    pub propeller: PropellerOperatingPoint,
}

/// One force model: a room of the same shape as all the others.
pub trait ForceModel {
    /// Loads about O for the given input. Must be finite for finite input and never panic.
    fn loads(&self, input: &ForceInput) -> Loads;
}
