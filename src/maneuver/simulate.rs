//! The time-stepping driver shared by all manoeuvres: integrates the ship with a rate-limited
//! steering gear and a constant propeller rate, lets a [`Pilot`] change the rudder command at
//! events located inside steps, and records every accepted step for dense output.

use crate::physics::integrator::{DormandPrince, Rk4, Step, hermite};
use crate::physics::ship::{Controls, ShipModel};
use crate::physics::state::{
    IX_HEADING, IX_SHAFT_RATE, IX_SURGE, IX_YAW_RATE, STATE_DIM, StateVector,
};
use crate::physics::steering::SteeringGear;
use crate::physics::weather::Weather;

/// Default RK4 step [s].
pub const DEFAULT_RK4_STEP_S: f64 = 0.5;
/// Default relative tolerance of the adaptive integrator [-].
pub const DEFAULT_RTOL: f64 = 1e-6;
/// Default largest adaptive step [s].
pub const DEFAULT_MAX_STEP_S: f64 = 20.0;
/// First adaptive step [s].
pub(crate) const FIRST_ADAPTIVE_STEP_S: f64 = 0.5;

/// Most accepted steps in one run; a run that needs more is treated as diverged (an adaptive
/// integrator that keeps shrinking its step is the symptom of a blow-up).
pub(crate) const MAX_STEPS: usize = 10_000_000;

/// Which integrator to use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegratorChoice {
    /// Fixed-step RK4 (shortened only to land on input kinks).
    Rk4 {
        /// Step [s].
        step_s: f64,
    },
    /// Adaptive Dormand–Prince 5(4). The absolute tolerance of each state is `rtol` times its
    /// scale: Lpp for positions, 1 rad for angles, the approach speed for velocities and
    /// approach speed / Lpp for rates.
    Adaptive {
        /// Relative tolerance [-].
        rtol: f64,
        /// Largest step [s].
        max_step_s: f64,
    },
}

impl Default for IntegratorChoice {
    fn default() -> Self {
        IntegratorChoice::Adaptive {
            rtol: DEFAULT_RTOL,
            max_step_s: DEFAULT_MAX_STEP_S,
        }
    }
}

/// One recorded instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time [s].
    pub t: f64,
    /// State.
    pub y: StateVector,
    /// dy/dt.
    pub(crate) dydt: StateVector,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunStatus {
    /// Reached the end time or the pilot's end condition.
    Completed,
    /// The state became non-finite (or the run needed more than [`MAX_STEPS`] steps) at this
    /// time [s]; the samples before it are kept.
    Diverged {
        /// Time of the last finite sample [s].
        t_s: f64,
    },
}

/// A simulated run: every accepted step, plus the steering gear history.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Accepted steps, starting with the initial state.
    pub samples: Vec<Sample>,
    /// Steering gear state after each command, with the command time [s].
    pub(crate) steering: Vec<(f64, SteeringGear)>,
    /// Commanded propeller rate [rev/s] (the actual rate is the state entry `IX_SHAFT_RATE`).
    pub commanded_rate_rps: f64,
    /// Outcome.
    pub status: RunStatus,
    /// Times [s] at which the pilot changed the rudder command: the executes of a manoeuvre, or
    /// every sample of an autopilot.
    pub executes: Vec<f64>,
}

impl Trajectory {
    /// The steering gear in force at time `t`.
    pub fn gear_at(&self, t: f64) -> &SteeringGear {
        let i = self.steering.partition_point(|(start, _)| *start <= t);
        &self.steering[i.saturating_sub(1)].1
    }

    /// Controls at time `t`.
    pub fn controls_at(&self, t: f64) -> Controls {
        Controls {
            rudder_angle_rad: self.gear_at(t).angle_at(t),
            commanded_rate_rps: self.commanded_rate_rps,
        }
    }

    /// State at time `t` by cubic Hermite interpolation between the recorded steps.
    pub fn state_at(&self, t: f64) -> StateVector {
        let s = &self.samples;
        if s.len() < 2 {
            return s[0].y;
        }
        let i = s.partition_point(|x| x.t < t).clamp(1, s.len() - 1);
        let (a, b) = (&s[i - 1], &s[i]);
        hermite((a.t, &a.y, &a.dydt), (b.t, &b.y, &b.dydt), t)
    }

    /// Last recorded time [s].
    pub fn end_time(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t)
    }

    /// The first time at which component `index` crosses `level` in the direction `rising`
    /// (true: from below), located on the Hermite interpolant.
    pub fn first_crossing(&self, index: usize, level: f64, rising: bool) -> Option<f64> {
        self.samples
            .windows(2)
            .find_map(|w| crossing_in(&w[0], &w[1], index, level, rising))
    }
}

/// Crossing of `level` by component `index` within one step, in the given direction, located
/// by bisection on the cubic Hermite interpolant (60 halvings: to round-off).
pub(crate) fn crossing_in(
    a: &Sample,
    b: &Sample,
    index: usize,
    level: f64,
    rising: bool,
) -> Option<f64> {
    let sign = if rising { 1.0 } else { -1.0 };
    let g = |y: &StateVector| sign * (y[index] - level);
    let (g0, g1) = (g(&a.y), g(&b.y));
    if !(g0 < 0.0 && g1 >= 0.0) {
        return None;
    }
    let (mut lo, mut hi) = (a.t, b.t);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let y = hermite((a.t, &a.y, &a.dydt), (b.t, &b.y, &b.dydt), mid);
        if g(&y) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi)
}

/// Decides the rudder command of a manoeuvre.
pub trait Pilot {
    /// The rudder command [rad] at t = 0 (the first execute).
    fn initial_command(&self) -> f64;
    /// The earliest time inside the step from `a` to `b` at which the command must change.
    fn switch_time(&self, a: &Sample, b: &Sample) -> Option<f64>;
    /// The new command [rad] at a switch at time `t` with state `y`.
    fn switch(&mut self, t: f64, y: &StateVector) -> f64;
    /// Whether the manoeuvre is over.
    fn finished(&self) -> bool;
    /// The next instant after `t` at which a sampled pilot (an autopilot) updates its command;
    /// steps end exactly there, and [`Pilot::switch`] is called. `None` for event-driven pilots.
    fn next_sample(&self, _t: f64) -> Option<f64> {
        None
    }
}

enum Stepper {
    Rk4(Rk4),
    Adaptive(DormandPrince<STATE_DIM>),
}

impl Stepper {
    fn step<F: FnMut(f64, &StateVector) -> StateVector>(
        &mut self,
        f: &mut F,
        s: &Sample,
        limit: f64,
    ) -> Step<STATE_DIM> {
        match self {
            Stepper::Rk4(rk) => rk.step(f, s.t, &s.y, &s.dydt, limit),
            Stepper::Adaptive(dp) => dp.step(f, s.t, &s.y, &s.dydt, limit),
        }
    }
}

/// Atol scales per state component for a ship at `speed` (see [`IntegratorChoice::Adaptive`]).
fn tolerance_scales(ship: &ShipModel, speed: f64, rate_rps: f64) -> StateVector {
    let l = ship.lpp_m;
    let u = speed.max(0.5);
    let n = ship
        .simulated_engine()
        .map_or(rate_rps, |e| e.rated_rps)
        .max(0.1);
    [l, l, 1.0, u, u, u / l, 1.0, u / l, n]
}

/// Simulates from `initial` in `weather` with the commanded propeller rate `rate_rps` until
/// `duration_s` or until the pilot is finished, whichever comes first. A ship with simulated
/// machinery starts at the propeller rate of `initial` and its governor works towards
/// `rate_rps`; without machinery the propeller turns at `rate_rps` throughout (the initial
/// state's rate is overwritten).
pub fn simulate(
    ship: &ShipModel,
    weather: &Weather,
    mut initial: StateVector,
    rate_rps: f64,
    pilot: &mut dyn Pilot,
    integrator: IntegratorChoice,
    duration_s: f64,
) -> Trajectory {
    if ship.machinery.is_none() {
        initial[IX_SHAFT_RATE] = rate_rps;
    }
    let mut gear = ship.steering;
    gear.command(0.0, pilot.initial_command());
    let mut stepper = match integrator {
        IntegratorChoice::Rk4 { step_s } => Stepper::Rk4(Rk4 { step_s }),
        IntegratorChoice::Adaptive { rtol, max_step_s } => {
            let speed = initial[IX_SURGE].hypot(initial[IX_SURGE + 1]);
            let atol = tolerance_scales(ship, speed, rate_rps).map(|s| rtol * s);
            Stepper::Adaptive(DormandPrince::new(
                rtol,
                atol,
                FIRST_ADAPTIVE_STEP_S,
                max_step_s,
            ))
        }
    };
    let controls = |gear: &SteeringGear, t: f64| Controls {
        rudder_angle_rad: gear.angle_at(t),
        commanded_rate_rps: rate_rps,
    };
    let mut traj = Trajectory {
        samples: vec![Sample {
            t: 0.0,
            y: initial,
            dydt: ship.derivative_in(weather, 0.0, &initial, &controls(&gear, 0.0)),
        }],
        steering: vec![(0.0, gear)],
        commanded_rate_rps: rate_rps,
        status: RunStatus::Completed,
        executes: vec![0.0],
    };
    let mut current = traj.samples[0];
    while current.t < duration_s && !pilot.finished() {
        let scheduled = pilot.next_sample(current.t).filter(|&ts| ts > current.t);
        // Steps end at the gear's kinks (where the rudder reaches its command), except under
        // a sampled pilot, where a kink falls inside nearly every sample interval: there the
        // step ends at the sample and the error control absorbs the kink (the rudder angle is
        // continuous; only its rate jumps). Measured on the 1-h storm escape: 4160 instead of
        // 7217 steps, speed made good within 4e-4 kn of an rtol 1e-9 run either way.
        let kink = match scheduled {
            Some(_) => None,
            None => gear.next_kink(current.t),
        };
        let limit = [kink, scheduled]
            .into_iter()
            .flatten()
            .fold(duration_s, f64::min);
        let mut rhs =
            |t: f64, y: &StateVector| ship.derivative_in(weather, t, y, &controls(&gear, t));
        let backup = match &stepper {
            Stepper::Adaptive(dp) => Some(*dp),
            Stepper::Rk4(_) => None,
        };
        let step = stepper.step(&mut rhs, &current, limit);
        let mut next = Sample {
            t: step.t,
            y: step.y,
            dydt: step.dydt,
        };
        if traj.samples.len() >= MAX_STEPS
            || !next.y.iter().chain(&next.dydt).all(|x| x.is_finite())
        {
            traj.status = RunStatus::Diverged { t_s: current.t };
            break;
        }
        let switch_at = pilot
            .switch_time(&current, &next)
            .filter(|&te| te > current.t && te < next.t);
        if let Some(te) = switch_at {
            // Redo the step so that it ends exactly at the event; the command changes there.
            if let (Some(dp), Stepper::Adaptive(live)) = (backup, &mut stepper) {
                *live = dp;
            }
            let mut from = current;
            while from.t < te {
                let s = stepper.step(&mut rhs, &from, te);
                from = Sample {
                    t: s.t,
                    y: s.y,
                    dydt: s.dydt,
                };
                if from.t < te {
                    traj.samples.push(from);
                }
            }
            next = from;
        }
        current = next;
        let sampled = switch_at.is_none() && scheduled.is_some_and(|ts| current.t >= ts);
        if switch_at.is_some() || sampled {
            let command = pilot.switch(current.t, &current.y);
            gear.command(current.t, command);
            current.dydt =
                ship.derivative_in(weather, current.t, &current.y, &controls(&gear, current.t));
            traj.steering.push((current.t, gear));
            traj.executes.push(current.t);
        }
        traj.samples.push(current);
    }
    traj
}

/// Heading change Δψ = ψ(t) − ψ(0) [rad] of a sample.
pub(crate) fn heading_change(traj: &Trajectory, y: &StateVector) -> f64 {
    y[IX_HEADING] - traj.samples[0].y[IX_HEADING]
}

/// The largest |y[index]| over the whole trajectory, between the recorded steps too: the
/// extrema of a component lie where its rate `rate_index` crosses zero, located on the
/// Hermite interpolant (the recorded steps of an adaptive run can be far apart).
pub fn max_abs(traj: &Trajectory, index: usize, rate_index: usize) -> f64 {
    let mut best = traj
        .samples
        .iter()
        .map(|s| s.y[index].abs())
        .fold(0.0, f64::max);
    for w in traj.samples.windows(2) {
        for rising in [true, false] {
            if let Some(t) = crossing_in(&w[0], &w[1], rate_index, 0.0, rising) {
                let y = hermite(
                    (w[0].t, &w[0].y, &w[0].dydt),
                    (w[1].t, &w[1].y, &w[1].dydt),
                    t,
                );
                best = best.max(y[index].abs());
            }
        }
    }
    best
}

/// Times in the trajectory at which the yaw rate crosses zero, between `from` and `to` [s].
pub(crate) fn yaw_rate_zeros(traj: &Trajectory, from: f64, to: f64) -> Vec<f64> {
    traj.samples
        .windows(2)
        .filter(|w| w[1].t > from && w[0].t < to)
        .filter_map(|w| {
            crossing_in(&w[0], &w[1], IX_YAW_RATE, 0.0, true)
                .or_else(|| crossing_in(&w[0], &w[1], IX_YAW_RATE, 0.0, false))
        })
        .filter(|&t| t > from && t < to)
        .collect()
}
