//! The resolved, validated ship: all force models plus mass properties, and the state
//! derivative that the integrators call.

use super::engine::{Engine, EngineOperatingPoint, Machinery};
use super::equations::{self, MassProperties};
use super::hull::{Hull, Matrix4};
use super::hydrostatics::Hydrostatics;
use super::propeller::Propeller;
use super::resistance::Resistance;
use super::rudder::Rudder;
use super::state::{StateVector, *};
use super::steering::SteeringGear;
use super::wave_drift::WaveDriftData;
use super::weather::Weather;
use super::wind::WindLoadModel;
use super::{ForceInput, ForceModel, Kinematics, Loads, Pose, PropellerOperatingPoint};
use crate::math::Factorised4;

/// Actuator positions and commands at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// Actual rudder angle δ [rad].
    pub rudder_angle_rad: f64,
    /// Commanded propeller rate n_c [rev/s]: the governor's set point. The actual rate is the
    /// state entry [`IX_SHAFT_RATE`]; without an engine model it stays where it started.
    pub commanded_rate_rps: f64,
}

/// Loads of each force model about O, for output and checks.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct LoadBreakdown {
    /// Hull (without resistance).
    pub(crate) hull: Loads,
    /// Calm-water resistance.
    pub(crate) resistance: Loads,
    /// Propeller (X_P = (1 − t_P) T).
    pub(crate) propeller: Loads,
    /// Rudder.
    pub(crate) rudder: Loads,
    /// Hydrostatic restoring.
    pub(crate) hydrostatics: Loads,
    /// Second-order wave drift (zero in calm water).
    pub(crate) waves: Loads,
    /// Wind in excess of still air (zero in calm air).
    pub(crate) wind: Loads,
}

impl LoadBreakdown {
    /// Sum of all loads.
    pub(crate) fn total(&self) -> Loads {
        self.hull
            + self.resistance
            + self.propeller
            + self.rudder
            + self.hydrostatics
            + self.waves
            + self.wind
    }
}

/// Everything computed in one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// dy/dt in the [`StateVector`] layout.
    pub derivative: StateVector,
    /// Loads per model.
    pub(crate) loads: LoadBreakdown,
    /// Propeller operating point.
    pub(crate) propeller: PropellerOperatingPoint,
    /// Engine working point, if the engine and shaft are simulated.
    pub engine: Option<EngineOperatingPoint>,
}

/// A ship ready to simulate: what the equations of motion need, nothing more (the particulars
/// the IMO rules need besides, ship type, deadweight and EEDI data, are a type of the rules
/// layer that ship-file resolution builds beside this one). Built only by [`crate::shipfile`]
/// resolution (or tests), which guarantees positive masses, lengths and areas, so evaluations
/// cannot fail.
#[derive(Debug, Clone, PartialEq)]
pub struct ShipModel {
    /// Display name.
    pub name: String,
    /// Lpp [m].
    pub lpp_m: f64,
    /// Beam [m].
    pub beam_m: f64,
    /// Mean draught [m].
    pub draught_m: f64,
    /// Displacement volume ∇ [m³].
    pub displacement_m3: f64,
    /// Water density ρ [kg/m³].
    pub density_kg_m3: f64,
    /// Rigid-body mass properties.
    pub mass: MassProperties,
    /// Hull model.
    pub hull: Hull,
    /// Calm-water resistance.
    pub resistance: Resistance,
    /// Propeller.
    pub propeller: Propeller,
    /// Rudder.
    pub rudder: Rudder,
    /// Steering-gear limits (the gear's state lives in the simulation).
    pub steering: SteeringGear,
    /// Roll restoring (present for 4-DOF ships).
    pub hydrostatics: Option<Hydrostatics>,
    /// Added-mass matrix about O (from the hull), cached.
    pub added_mass: Matrix4,
    /// The mass matrix (rigid body plus `added_mass`) of the upright ship, factorised once
    /// (`equations::upright_mass_matrix`): every evaluation of a 3-DOF ship solves with it
    /// instead of eliminating the same matrix again. An evaluation uses it only where it was
    /// built from exactly that evaluation's matrix, so a stale one costs time, never accuracy.
    pub upright_mass_matrix: Factorised4,
    /// Second-order wave drift data, if the ship file gives them.
    pub wave_drift: Option<WaveDriftData>,
    /// Wind-load model, if the ship file gives one.
    pub wind: Option<WindLoadModel>,
    /// Main engine rating and envelope (with any power limitation), if given.
    pub engine: Option<Engine>,
    /// Governor and shaft, if the engine is simulated (resolution gives it only with an
    /// engine and a torque characteristic); `None` holds the propeller rate fixed.
    pub machinery: Option<Machinery>,
}

impl ShipModel {
    /// The engine, when it is simulated (with its governor and shaft).
    pub fn simulated_engine(&self) -> Option<&Engine> {
        self.machinery.as_ref().and(self.engine.as_ref())
    }

    /// Whether roll is simulated (4-DOF) or held at zero (3-DOF).
    pub fn has_roll(&self) -> bool {
        self.hull.has_roll() && self.hydrostatics.is_some()
    }

    /// The heel validity limit [rad] of a 4-DOF ship (`None` when roll is not simulated):
    /// a run whose |heel| exceeds it is flagged, distinct from the divergence bound.
    pub fn heel_limit_rad(&self) -> Option<f64> {
        self.hydrostatics
            .as_ref()
            .filter(|_| self.has_roll())
            .map(|h| h.heel_limit_rad())
    }

    /// Kinematics of the state.
    pub fn kinematics(y: &StateVector) -> Kinematics {
        Kinematics::new(
            y[IX_SURGE],
            y[IX_SWAY],
            y[IX_YAW_RATE],
            y[IX_ROLL_RATE],
            y[IX_HEEL],
        )
    }

    /// Loads of every model in `weather` at time `t_s` and state `y` with controls `c`.
    #[cfg(test)]
    pub(crate) fn loads(
        &self,
        weather: &Weather,
        t_s: f64,
        y: &StateVector,
        c: &Controls,
    ) -> (LoadBreakdown, PropellerOperatingPoint) {
        let pose = Pose::new(y[IX_NORTH], y[IX_EAST], y[IX_HEADING]);
        self.loads_at(weather, t_s, pose, y, c)
    }

    /// [`ShipModel::loads`] with the pose of `y` formed by the caller.
    fn loads_at(
        &self,
        weather: &Weather,
        t_s: f64,
        pose: Pose,
        y: &StateVector,
        c: &Controls,
    ) -> (LoadBreakdown, PropellerOperatingPoint) {
        let k = Self::kinematics(y);
        let propeller = self.propeller.operating_point(&k, y[IX_SHAFT_RATE]);
        let input = ForceInput {
            time_s: t_s,
            pose,
            kinematics: k,
            rudder_angle_rad: c.rudder_angle_rad,
            propeller,
        };
        let (waves, wind) = weather.loads(&input);
        let loads = LoadBreakdown {
            hull: self.hull.loads(&input),
            resistance: self.resistance.loads(&input),
            propeller: self.propeller.loads(&input),
            rudder: self.rudder.loads(&input),
            hydrostatics: self
                .hydrostatics
                .as_ref()
                .map_or(Loads::ZERO, |h| h.loads(&input)),
            waves,
            wind,
        };
        (loads, propeller)
    }

    /// Full evaluation in calm water at state `y` with controls `c`.
    pub fn evaluate(&self, y: &StateVector, c: &Controls) -> Evaluation {
        self.evaluate_in(&Weather::calm(), 0.0, y, c)
    }

    /// Full evaluation in `weather` at time `t_s`.
    pub fn evaluate_in(
        &self,
        weather: &Weather,
        t_s: f64,
        y: &StateVector,
        c: &Controls,
    ) -> Evaluation {
        // The velocities alone, read from the state: `loads` builds the kinematics (with the
        // speed and drift angle, a hypot and an atan2) for the force models.
        let k = (
            y[IX_SURGE],
            y[IX_SWAY],
            y[IX_YAW_RATE],
            y[IX_ROLL_RATE],
            y[IX_HEEL],
        );
        let pose = Pose::new(y[IX_NORTH], y[IX_EAST], y[IX_HEADING]);
        let (loads, propeller) = self.loads_at(weather, t_s, pose, y, c);
        let with_roll = self.has_roll();
        let acc = equations::accelerations_with(
            &self.mass,
            &self.added_mass,
            Some(&self.upright_mass_matrix),
            &loads.total(),
            k,
            with_roll,
        );
        let (u, v, r, p) = (k.0, k.1, k.2, k.3);
        let (s, co) = pose.heading_sin_cos;
        let mut d = [0.0; STATE_DIM];
        d[IX_NORTH] = u * co - v * s;
        d[IX_EAST] = u * s + v * co;
        d[IX_HEADING] = r;
        d[IX_SURGE] = acc.surge;
        d[IX_SWAY] = acc.sway;
        d[IX_YAW_RATE] = acc.yaw;
        if with_roll {
            d[IX_HEEL] = p;
            d[IX_ROLL_RATE] = acc.roll;
        }
        let engine = self.engine_at(&propeller, y, c);
        if let Some(e) = &engine {
            d[IX_SHAFT_RATE] = e.shaft_acceleration_rps2;
            d[IX_CHARGE_AIR] = e.charge_air_rate_per_s;
        }
        Evaluation {
            derivative: d,
            loads,
            propeller,
            engine,
        }
    }

    /// The engine's working point for a propeller operating point (`None` without machinery).
    fn engine_at(
        &self,
        propeller: &PropellerOperatingPoint,
        y: &StateVector,
        c: &Controls,
    ) -> Option<EngineOperatingPoint> {
        let (Some(engine), Some(m)) = (&self.engine, &self.machinery) else {
            return None;
        };
        // Resolution guarantees K_Q whenever the machinery is simulated.
        let q_prop = self
            .propeller
            .torque_and_power(propeller)
            .map_or(0.0, |(q, _)| q);
        Some(m.operating_point(
            engine,
            y[IX_SHAFT_RATE],
            c.commanded_rate_rps,
            q_prop,
            y[IX_CHARGE_AIR],
        ))
    }

    /// The engine's charge-air state [-] in equilibrium with the load that holds the propeller
    /// rate of `y` steady in calm water (see `Machinery::charge_air_equilibrium`); 0 without
    /// simulated machinery.
    pub fn charge_air_equilibrium(&self, y: &StateVector) -> f64 {
        let (Some(engine), Some(m)) = (&self.engine, &self.machinery) else {
            return 0.0;
        };
        let propeller = self
            .propeller
            .operating_point(&Self::kinematics(y), y[IX_SHAFT_RATE]);
        let q_prop = self
            .propeller
            .torque_and_power(&propeller)
            .map_or(0.0, |(q, _)| q);
        m.charge_air_equilibrium(engine, y[IX_SHAFT_RATE], q_prop)
    }

    /// The engine's working point alone at state `y` with controls `c`: the same numbers as
    /// [`ShipModel::evaluate_in`] gives (the engine depends on the propeller only, never on
    /// the weather), without evaluating the other force models.
    pub fn engine_point(&self, y: &StateVector, c: &Controls) -> Option<EngineOperatingPoint> {
        let propeller = self
            .propeller
            .operating_point(&Self::kinematics(y), y[IX_SHAFT_RATE]);
        self.engine_at(&propeller, y, c)
    }

    /// Keeps the dynamic shaft in every run of this ship, even where its time constants are far
    /// below the ship's and a run would take it as settled (see
    /// [`crate::maneuver::simulate::ShaftTreatment`]). No effect without simulated machinery.
    pub fn force_dynamic_shaft(&mut self) {
        if let Some(m) = &mut self.machinery {
            m.quasi_static_allowed = false;
        }
    }

    /// Whether runs of this ship may take the shaft as settled (`false` after
    /// [`ShipModel::force_dynamic_shaft`] and without simulated machinery).
    pub fn quasi_static_shaft_allowed(&self) -> bool {
        self.simulated_engine().is_some()
            && self
                .machinery
                .as_ref()
                .is_some_and(|m| m.quasi_static_allowed)
    }

    /// The propeller torque Q_P(n) [N·m] at rate n for the kinematics of `y` (0 where the
    /// torque characteristic is unknown, as in the shaft balance).
    fn propeller_torque_at(&self, y: &StateVector) -> impl Fn(f64) -> f64 + '_ {
        let k = Self::kinematics(y);
        move |n| {
            self.propeller
                .torque_and_power(&self.propeller.operating_point(&k, n))
                .map_or(0.0, |(q, _)| q)
        }
    }

    /// The propeller torque Q_P(n) [N·m] and its slope dQ_P/dn [N·m·s] at rate n for the
    /// kinematics of `y`. Ahead (n > 0, inflow u_P ≥ 0, so J ≥ 0) from the K_Q cubic in closed
    /// form, Q_P = ρD⁵(q₀n² + q₁an + q₂a² + q₃a³/n) with a = u_P/D, so that the wake is
    /// evaluated once; otherwise [`Propeller::torque_and_power`] with a central difference.
    fn propeller_torque_and_slope_at(&self, y: &StateVector) -> impl Fn(f64) -> (f64, f64) + '_ {
        let k = Self::kinematics(y);
        let torque = self.propeller_torque_at(y);
        let inflow = self.propeller.operating_point(&k, 1.0).inflow_mps;
        let d = self.propeller.diameter_m;
        let scale = self.propeller.density_kg_m3 * d.powi(5);
        let cubic = self.propeller.open_water.kq_coefficients;
        move |n| match cubic {
            Some(q) if n > 0.0 && inflow >= 0.0 => {
                let a = inflow / d;
                let a3 = a * a * a;
                (
                    scale * (q[0] * n * n + q[1] * a * n + q[2] * a * a + q[3] * a3 / n),
                    scale * (2.0 * q[0] * n + q[1] * a - q[3] * a3 / (n * n)),
                )
            }
            _ => {
                let dn = 1e-7 * n.abs().max(1e-3);
                (torque(n), (torque(n + dn) - torque(n - dn)) / (2.0 * dn))
            }
        }
    }

    /// The settled shaft rate [rev/s] at the motion and charge-air state of `y` with controls
    /// `c` (see `Machinery::settled_rate_rps`); `None` without simulated machinery.
    pub fn settled_shaft_rate(&self, y: &StateVector, c: &Controls) -> Option<f64> {
        let (Some(engine), Some(m)) = (&self.engine, &self.machinery) else {
            return None;
        };
        Some(m.settled_rate_rps(
            engine,
            c.commanded_rate_rps,
            y[IX_CHARGE_AIR],
            self.propeller_torque_and_slope_at(y),
        ))
    }

    /// The shaft's time constants [s] at the state `y` (its propeller rate and motion): the
    /// governor's τ and the shaft's own on the envelope's torque limit (see
    /// `Machinery::time_constants_s`); `None` without simulated machinery.
    pub fn shaft_time_constants_s(&self, y: &StateVector) -> Option<(f64, f64)> {
        let (Some(engine), Some(m)) = (&self.engine, &self.machinery) else {
            return None;
        };
        Some(m.time_constants_s(engine, y[IX_SHAFT_RATE], self.propeller_torque_at(y)))
    }

    /// dy/dt in `weather` at time `t_s` with the shaft settled: the loads and the engine at the
    /// settled rate ([`ShipModel::settled_shaft_rate`]) instead of the state's, and ṅ = 0 for
    /// the state's rate entry, which the integrator then carries unchanged (the recorded
    /// samples get the settled rate afterwards). Without simulated machinery it is
    /// [`ShipModel::derivative_in`].
    pub(crate) fn derivative_settled_in(
        &self,
        weather: &Weather,
        t_s: f64,
        y: &StateVector,
        c: &Controls,
    ) -> StateVector {
        let Some(n) = self.settled_shaft_rate(y, c) else {
            return self.derivative_in(weather, t_s, y, c);
        };
        let mut settled = *y;
        settled[IX_SHAFT_RATE] = n;
        let mut d = self.derivative_in(weather, t_s, &settled, c);
        d[IX_SHAFT_RATE] = 0.0;
        d
    }

    /// dy/dt in calm water at state `y` with controls `c`.
    pub fn derivative(&self, y: &StateVector, c: &Controls) -> StateVector {
        self.evaluate(y, c).derivative
    }

    /// dy/dt in `weather` at time `t_s`.
    pub(crate) fn derivative_in(
        &self,
        weather: &Weather,
        t_s: f64,
        y: &StateVector,
        c: &Controls,
    ) -> StateVector {
        self.evaluate_in(weather, t_s, y, c).derivative
    }
}
