//! The time-stepping driver shared by all manoeuvres: integrates the ship with a rate-limited
//! steering gear and a constant propeller rate, lets a [`Pilot`] change the rudder command at
//! events located inside steps, and records every accepted step for dense output.

use crate::physics::engine::QUASI_STATIC_TIME_SCALE_RATIO;
use crate::physics::integrator::{BogackiShampine, DormandPrince, Rk4, Step, StepControl, hermite};
use crate::physics::ship::{Controls, ShipModel};
use crate::physics::state::{
    IX_CHARGE_AIR, IX_HEADING, IX_HEEL, IX_ROLL_RATE, IX_SHAFT_RATE, IX_SURGE, IX_SWAY,
    IX_YAW_RATE, STATE_DIM, StateVector,
};
use crate::physics::steering::SteeringGear;
use crate::physics::weather::Weather;

/// Default RK4 step [s].
pub const DEFAULT_RK4_STEP_S: f64 = 0.5;
/// Default relative tolerance of the adaptive integrator [-] of the calm-water manoeuvres
/// (scenarios use [`crate::scenario::SCENARIO_RTOL`]).
pub const DEFAULT_RTOL: f64 = 1e-6;
/// Default largest adaptive step [s] of the calm-water manoeuvres (scenarios, which the
/// autopilot's samples step, use [`crate::scenario::SCENARIO_MAX_STEP_S`]). Only a run that no
/// sampled pilot steps (a calm-water turning circle in its steady phase) reaches it. In the
/// full-scale KVLCC2 35° turn the error control alone would take 40–100 s steps there; 60 s
/// keeps a step under a tenth of a steady turn (about 1110 s at 4.1 kn) and the turning
/// indices read on the steps' cubic Hermite interpolant within 0.015 m of the rtol 1e-9
/// reference (`tests/quasi_static_shaft.rs`); the 3000-s turn takes 77 steps, against 161 at
/// the former 20 s.
pub const DEFAULT_MAX_STEP_S: f64 = 60.0;
/// First adaptive step [s].
pub(crate) const FIRST_ADAPTIVE_STEP_S: f64 = 0.5;

/// Default step budget of one run: accepted plus rejected integrator steps. The shipped 1-h
/// storm escapes take 4,200 (KVLCC2) to 9,500 (S175) accepted steps, so 500,000 leaves a factor
/// of 50 for longer runs, tighter tolerances and rougher seas, while the stored trajectory of a
/// run that exhausts it stays below 80 MB (152 bytes per accepted step). Counting steps, not
/// seconds, keeps a run's outcome independent of machine load and thread count.
pub const DEFAULT_MAX_STEPS: u64 = 500_000;

/// Largest step budget that flags and study files accept: 10⁷ steps, 1.5 GB of trajectory.
pub const MAX_STEPS_LIMIT: u64 = 10_000_000;

/// Bound on the speeds of the state [m/s]: |u|, |v|, the speed |r|·Lpp/2 that yaw gives the
/// ends of the ship and the speed |p|·B/2 that roll gives the deck edge. 50 m/s (97 kn) is
/// 2.4 times the fastest speed any input accepts (40 kn) and about twice the fastest
/// displacement ships, so only a blown-up state goes beyond it.
pub const SPEED_BOUND_MPS: f64 = 50.0;

/// Bound on |heel| [rad]: at 90° the ship lies on its side; beyond it the model (righting
/// lever GM·sin φ, hull forces of the upright ship) has no meaning and the ship has capsized.
pub const HEEL_BOUND_RAD: f64 = std::f64::consts::FRAC_PI_2;

/// Names of the state components, for the reason of a divergence.
const COMPONENT_NAMES: [&str; STATE_DIM] = [
    "north position x0",
    "east position y0",
    "heading psi",
    "surge velocity u",
    "sway velocity v",
    "yaw rate r",
    "heel phi",
    "roll rate p",
    "propeller rate n",
    "charge-air state s",
];

/// Which embedded Runge–Kutta pair an adaptive run uses (scenario key `integrator`).
///
/// Dormand–Prince 5(4) is the default everywhere, also under the autopilot: on the 1-h
/// KVLCC2 storm escape (`benches/escape.rs`, rtol 1e-6) the weather's own content, not the
/// autopilot's 1-s sample, sets the step (2828 steps without the autopilot), and
/// Bogacki–Shampine 3(2) needed 13843 steps with 4445 rejected, 54865 evaluations against
/// Dormand–Prince's 4100 steps, 58 rejected, 24949 evaluations. The lower-order pair pays
/// only for loose tolerances or smooth inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AdaptiveMethod {
    /// Dormand–Prince 5(4) (6 right-hand-side evaluations per step).
    #[default]
    DormandPrince,
    /// Bogacki–Shampine 3(2) (3 evaluations per step).
    BogackiShampine,
}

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
    /// Adaptive Bogacki–Shampine 3(2), with the error control and tolerances of
    /// [`IntegratorChoice::Adaptive`].
    BogackiShampine {
        /// Relative tolerance [-].
        rtol: f64,
        /// Largest step [s].
        max_step_s: f64,
    },
}

impl IntegratorChoice {
    /// The adaptive integrator of `method` with relative tolerance `rtol` [-] and largest
    /// step `max_step_s` [s].
    pub fn adaptive(method: AdaptiveMethod, rtol: f64, max_step_s: f64) -> IntegratorChoice {
        match method {
            AdaptiveMethod::DormandPrince => IntegratorChoice::Adaptive { rtol, max_step_s },
            AdaptiveMethod::BogackiShampine => {
                IntegratorChoice::BogackiShampine { rtol, max_step_s }
            }
        }
    }

    /// The adaptive method, relative tolerance [-] and largest step [s]; `None` for RK4.
    pub fn adaptive_parts(&self) -> Option<(AdaptiveMethod, f64, f64)> {
        match *self {
            IntegratorChoice::Rk4 { .. } => None,
            IntegratorChoice::Adaptive { rtol, max_step_s } => {
                Some((AdaptiveMethod::DormandPrince, rtol, max_step_s))
            }
            IntegratorChoice::BogackiShampine { rtol, max_step_s } => {
                Some((AdaptiveMethod::BogackiShampine, rtol, max_step_s))
            }
        }
    }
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

/// Why a run was stopped as diverged: the first state check that failed on an accepted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Divergence {
    /// A state component, or its rate of change, became NaN or infinite.
    NonFinite {
        /// The component.
        quantity: &'static str,
        /// Whether it was the rate of change (dy/dt) rather than the value.
        rate: bool,
    },
    /// A component left its physical bound ([`SPEED_BOUND_MPS`], [`HEEL_BOUND_RAD`]).
    OutOfBounds {
        /// The component.
        quantity: &'static str,
        /// Its value, in `unit`.
        value: f64,
        /// The bound on its magnitude, in `unit`.
        bound: f64,
        /// Unit of `value` and `bound`.
        unit: &'static str,
    },
}

/// A number for a message: plain below 10⁵, in scientific notation above (a blown-up value
/// must not print as hundreds of digits).
fn short_number(x: f64) -> String {
    if x.abs() < 1e5 {
        format!("{x:.2}")
    } else {
        format!("{x:.3e}")
    }
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Divergence::NonFinite { quantity, rate } => {
                let what = if rate {
                    "the rate of change of the "
                } else {
                    "the "
                };
                write!(f, "{what}{quantity} became non-finite")
            }
            Divergence::OutOfBounds {
                quantity,
                value,
                bound,
                unit,
            } => write!(
                f,
                "{quantity} = {} {unit}, beyond the physical bound of ±{} {unit}",
                short_number(value),
                short_number(bound)
            ),
        }
    }
}

/// The first failed check of an accepted state `y` (with its rate `dydt`) of `ship`: every
/// component and rate finite, the speeds within [`SPEED_BOUND_MPS`] (yaw and roll rates
/// through the speeds they give the ends of the ship and the deck edge), the heel within
/// [`HEEL_BOUND_RAD`].
pub fn check_state(ship: &ShipModel, y: &StateVector, dydt: &StateVector) -> Option<Divergence> {
    // Values before rates: a non-finite value makes the rates that depend on it non-finite
    // too, and the value is the cause.
    for (values, rate) in [(y, false), (dydt, true)] {
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            let quantity = COMPONENT_NAMES[i];
            return Some(Divergence::NonFinite { quantity, rate });
        }
    }
    let half_length = 0.5 * ship.lpp_m;
    let half_beam = 0.5 * ship.beam_m;
    let bounds = [
        (IX_SURGE, SPEED_BOUND_MPS, 1.0, "m/s"),
        (IX_SWAY, SPEED_BOUND_MPS, 1.0, "m/s"),
        (IX_YAW_RATE, SPEED_BOUND_MPS / half_length, 1.0, "rad/s"),
        (IX_HEEL, HEEL_BOUND_RAD, 180.0 / std::f64::consts::PI, "deg"),
        (IX_ROLL_RATE, SPEED_BOUND_MPS / half_beam, 1.0, "rad/s"),
    ];
    bounds.into_iter().find_map(|(i, bound, scale, unit)| {
        (y[i].abs() > bound).then(|| Divergence::OutOfBounds {
            quantity: COMPONENT_NAMES[i],
            value: y[i] * scale,
            bound: bound * scale,
            unit,
        })
    })
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunStatus {
    /// Reached the end time or the pilot's end condition.
    Completed,
    /// An accepted step failed the state check ([`check_state`]); the samples before it are
    /// kept, and all of them pass the check.
    Diverged {
        /// Time of the last sample that passed [s].
        t_s: f64,
        /// The check that failed.
        reason: Divergence,
    },
    /// The run used up its step budget (accepted plus rejected steps) before the end.
    StepBudgetExhausted {
        /// Time reached [s].
        t_s: f64,
        /// The budget [steps].
        max_steps: u64,
    },
}

impl RunStatus {
    /// The status word of outputs: `ok`, `diverged` or `failed` (the budget).
    pub fn name(&self) -> &'static str {
        match self {
            RunStatus::Completed => "ok",
            RunStatus::Diverged { .. } => "diverged",
            RunStatus::StepBudgetExhausted { .. } => "failed",
        }
    }

    /// Why the run did not complete, with the time (`None` when it completed).
    pub fn reason(&self) -> Option<String> {
        match *self {
            RunStatus::Completed => None,
            RunStatus::Diverged { t_s, reason } => Some(format!("at t = {t_s:.1} s: {reason}")),
            RunStatus::StepBudgetExhausted { t_s, max_steps } => Some(format!(
                "step budget of {max_steps} steps exhausted at t = {t_s:.1} s"
            )),
        }
    }

    /// Whether the run completed.
    pub fn completed(&self) -> bool {
        matches!(self, RunStatus::Completed)
    }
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
    /// Cost of the run: right-hand-side evaluations and rejected integrator steps.
    pub cost: RunCost,
    /// How the shaft was simulated (`None` without simulated machinery: the rate was fixed).
    pub shaft: Option<ShaftTreatment>,
}

/// What a run cost the integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunCost {
    /// Evaluations of the state derivative f(t, y).
    pub rhs_evaluations: u64,
    /// Integrator steps tried and rejected by the error control.
    pub rejected_steps: u64,
}

/// How a run simulated the shaft, and the time scales that decided it.
///
/// The shaft is taken as settled (quasi-static: the rate is the settled rate of
/// `Machinery::settled_rate_rps` at every evaluation, no state of its own) when all of
/// - the ship allows it (not [`ShipModel::force_dynamic_shaft`]);
/// - the integrator is the adaptive Dormand–Prince 5(4) and no sampled pilot ends the steps: only then would the
///   settled shaft mode, not the accuracy, limit an explicit step (measured on the KVLCC2 35°
///   turn: 588 steps with the dynamic shaft, 160 without machinery). An autopilot's 1-s samples
///   and fixed RK4 steps keep the dynamic shaft, at no extra cost;
/// - the run starts at the settled rate (to 1e-9 of it), so that no start-up transient of the
///   governor or shaft is skipped (an acceleration from a lower rate keeps the dynamic shaft);
/// - the slower of the governor's and the shaft's own time constants is at most
///   1/[`QUASI_STATIC_TIME_SCALE_RATIO`] of the ship's time scale Lpp/U at the start, and the
///   ship is moving (Lpp/U finite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftTreatment {
    /// Whether the shaft was taken as settled.
    pub quasi_static: bool,
    /// The governor's time constant τ [s].
    pub governor_time_constant_s: f64,
    /// The shaft's own time constant on its torque limit, 2πI/(∂Q_P/∂n − η_S ∂Q_max/∂n) at
    /// the start [s].
    pub shaft_time_constant_s: f64,
    /// The ship's time scale Lpp/U at the start [s].
    pub ship_time_scale_s: f64,
}

impl ShaftTreatment {
    /// The slower of the governor's and the shaft's time constants [s].
    pub fn slowest_time_constant_s(&self) -> f64 {
        self.governor_time_constant_s
            .max(self.shaft_time_constant_s)
    }

    /// One line for printed summaries, e.g. `quasi-static (tau_shaft 5.0 s << L/U 40.1 s)`.
    pub fn describe(&self) -> String {
        let (word, relation) = if self.quasi_static {
            ("quasi-static", "<<")
        } else {
            ("dynamic", "vs")
        };
        format!(
            "{word} (tau_shaft {:.1} s {relation} L/U {:.1} s)",
            self.slowest_time_constant_s(),
            self.ship_time_scale_s
        )
    }
}

/// How a run of `ship` from `initial` with the commanded rate `rate_rps` simulates the shaft
/// (see [`ShaftTreatment`]); `sampled` is whether a sampled pilot ends the steps.
pub(crate) fn shaft_treatment(
    ship: &ShipModel,
    initial: &StateVector,
    rate_rps: f64,
    integrator: IntegratorChoice,
    sampled: bool,
) -> Option<ShaftTreatment> {
    let (governor, shaft) = ship.shaft_time_constants_s(initial)?;
    let speed = initial[IX_SURGE].hypot(initial[IX_SWAY]);
    let ship_time_scale_s = ship.lpp_m / speed;
    let controls = Controls {
        rudder_angle_rad: 0.0,
        commanded_rate_rps: rate_rps,
    };
    let n0 = initial[IX_SHAFT_RATE];
    let starts_settled = ship
        .settled_shaft_rate(initial, &controls)
        .is_some_and(|n| n0 > 0.0 && (n - n0).abs() <= 1e-9 * n0);
    let treatment = ShaftTreatment {
        quasi_static: false,
        governor_time_constant_s: governor,
        shaft_time_constant_s: shaft,
        ship_time_scale_s,
    };
    // From rest (or a non-finite speed) Lpp/U is unbounded and says nothing about the shaft
    // being fast against the ship: keep the dynamic shaft.
    let quasi_static = ship.quasi_static_shaft_allowed()
        && ship_time_scale_s.is_finite()
        && matches!(integrator, IntegratorChoice::Adaptive { .. })
        && !sampled
        && starts_settled
        && treatment.slowest_time_constant_s() * QUASI_STATIC_TIME_SCALE_RATIO <= ship_time_scale_s;
    Some(ShaftTreatment {
        quasi_static,
        ..treatment
    })
}

/// Gives the recorded samples of a run with a settled shaft their settled rate, and its rate
/// of change dn/dt for the dense output: the three-point difference of the settled rates of
/// the sample and its neighbours (second order in the step; one-sided at the ends).
fn record_settled_shaft(ship: &ShipModel, traj: &mut Trajectory) {
    let controls = Controls {
        rudder_angle_rad: 0.0,
        commanded_rate_rps: traj.commanded_rate_rps,
    };
    let samples = &mut traj.samples;
    for s in samples.iter_mut() {
        if let Some(n) = ship.settled_shaft_rate(&s.y, &controls) {
            s.y[IX_SHAFT_RATE] = n;
        }
    }
    let points: Vec<(f64, f64)> = samples.iter().map(|s| (s.t, s.y[IX_SHAFT_RATE])).collect();
    for (i, s) in samples.iter_mut().enumerate() {
        let slope = match (i.checked_sub(1).map(|j| points[j]), points.get(i + 1)) {
            (Some((t0, n0)), Some(&(t2, n2))) => {
                let (t1, n1) = points[i];
                let (h1, h2) = (t1 - t0, t2 - t1);
                -n0 * h2 / (h1 * (h1 + h2))
                    + n1 * (h2 - h1) / (h1 * h2)
                    + n2 * h1 / (h2 * (h1 + h2))
            }
            (Some((t0, n0)), None) => (points[i].1 - n0) / (points[i].0 - t0),
            (None, Some(&(t2, n2))) => (n2 - points[i].1) / (t2 - points[i].0),
            (None, None) => 0.0,
        };
        s.dydt[IX_SHAFT_RATE] = if slope.is_finite() { slope } else { 0.0 };
    }
}

impl Trajectory {
    /// The steering gear in force at time `t`.
    pub fn gear_at(&self, t: f64) -> &SteeringGear {
        self.gear_after(self.commands_by(t))
    }

    /// The number of steering commands issued by time `t`.
    fn commands_by(&self, t: f64) -> usize {
        self.steering.partition_point(|(start, _)| *start <= t)
    }

    /// The steering gear after the first `commands` commands (the first one's before any).
    fn gear_after(&self, commands: usize) -> &SteeringGear {
        &self.steering[commands.saturating_sub(1)].1
    }

    /// Controls at time `t`.
    pub fn controls_at(&self, t: f64) -> Controls {
        self.controls_after(self.commands_by(t), t)
    }

    /// Controls at time `t`, given `commands`, the number of steering commands issued by `t`.
    fn controls_after(&self, commands: usize, t: f64) -> Controls {
        Controls {
            rudder_angle_rad: self.gear_after(commands).angle_at(t),
            commanded_rate_rps: self.commanded_rate_rps,
        }
    }

    /// State at time `t` by cubic Hermite interpolation between the recorded steps.
    pub fn state_at(&self, t: f64) -> StateVector {
        self.state_in_step(self.samples.partition_point(|x| x.t < t), t)
    }

    /// State at time `t`, given `earlier`, the number of samples before `t`: the Hermite
    /// interpolant of the step that ends at the first sample not before `t` (the first or last
    /// step outside the record).
    fn state_in_step(&self, earlier: usize, t: f64) -> StateVector {
        let s = &self.samples;
        if s.len() < 2 {
            return s[0].y;
        }
        let i = earlier.clamp(1, s.len() - 1);
        let (a, b) = (&s[i - 1], &s[i]);
        hermite((a.t, &a.y, &a.dydt), (b.t, &b.y, &b.dydt), t)
    }

    /// A reader of this trajectory for queries at nearby times, as a scan over a window makes
    /// them: see [`TrajectoryCursor`].
    pub fn cursor(&self) -> TrajectoryCursor<'_> {
        TrajectoryCursor {
            trajectory: self,
            sample: 0,
            steering: 0,
        }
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

/// [`Trajectory::state_at`] and [`Trajectory::controls_at`] for a sequence of queries at nearby
/// times: each query walks from the step and the steering command of the last, where
/// `Trajectory` searches all of them (a 1-h run has 3600 of each). The same step and command
/// are found for any sequence of times, so the results are bit-identical.
#[derive(Debug, Clone)]
pub struct TrajectoryCursor<'a> {
    trajectory: &'a Trajectory,
    /// The index that `samples.partition_point(|x| x.t < t)` gave for the last query.
    sample: usize,
    /// The index that `steering.partition_point(|(start, _)| *start <= t)` gave for the last
    /// query.
    steering: usize,
}

impl TrajectoryCursor<'_> {
    /// [`Trajectory::state_at`]`(t)`.
    pub fn state_at(&mut self, t: f64) -> StateVector {
        let s = &self.trajectory.samples;
        // A NaN t is after no sample, as in the search.
        self.sample = partition_point_near(self.sample, s.len(), |k| s[k].t < t);
        self.trajectory.state_in_step(self.sample, t)
    }

    /// [`Trajectory::controls_at`]`(t)`.
    pub fn controls_at(&mut self, t: f64) -> Controls {
        let steering = &self.trajectory.steering;
        self.steering = partition_point_near(self.steering, steering.len(), |k| steering[k].0 <= t);
        self.trajectory.controls_after(self.steering, t)
    }
}

/// The partition point of `0..len` under `before` (true on a prefix, false after, as
/// `slice::partition_point` takes it), found by walking from `hint` instead of bisecting: the
/// same index, at a cost proportional to the distance from `hint`.
fn partition_point_near(hint: usize, len: usize, before: impl Fn(usize) -> bool) -> usize {
    let mut i = hint.min(len);
    while i > 0 && !before(i - 1) {
        i -= 1;
    }
    while i < len && before(i) {
        i += 1;
    }
    i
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

/// The pilot of a fixed rudder angle [rad], held to the end (a turning circle).
pub(crate) struct HoldRudder(pub(crate) f64);

impl Pilot for HoldRudder {
    fn initial_command(&self) -> f64 {
        self.0
    }
    fn switch_time(&self, _: &Sample, _: &Sample) -> Option<f64> {
        None
    }
    fn switch(&mut self, _: f64, _: &StateVector) -> f64 {
        self.0
    }
    fn finished(&self) -> bool {
        false
    }
}

#[derive(Clone, Copy)]
enum Stepper {
    Rk4(Rk4),
    Adaptive(DormandPrince<STATE_DIM>),
    Cheap(BogackiShampine<STATE_DIM>),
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
            Stepper::Cheap(bs) => bs.step(f, s.t, &s.y, &s.dydt, limit),
        }
    }

    /// The step control of an adaptive stepper (`None` for RK4).
    fn control(&self) -> Option<&StepControl<STATE_DIM>> {
        match self {
            Stepper::Rk4(_) => None,
            Stepper::Adaptive(dp) => Some(&dp.control),
            Stepper::Cheap(bs) => Some(&bs.control),
        }
    }

    /// Steps rejected so far.
    fn rejected(&self) -> u64 {
        self.control().map_or(0, |c| c.rejected as u64)
    }
}

/// The length of the first attempt of the step from `s` towards `limit` (the stepper's own
/// choice), over which the wave-drift loads are prepared ([`Weather::hold_drift`]).
fn drift_hold_span_s(stepper: &Stepper, s: &Sample, limit: f64) -> f64 {
    let remaining = limit - s.t;
    let first_try_s = match stepper {
        Stepper::Rk4(rk) => rk.step_s,
        Stepper::Adaptive(dp) => dp.control.next_try_s(),
        Stepper::Cheap(bs) => bs.control.next_try_s(),
    };
    first_try_s.min(remaining)
}

/// Prepares the wave-drift loads of the step from `s` towards `limit`.
fn hold_drift(weather: &Weather, stepper: &Stepper, s: &Sample, limit: f64) {
    weather.hold_drift(s.t, &s.y, &s.dydt, drift_hold_span_s(stepper, s, limit));
}

/// Atol scales per state component for a ship at `speed` (see [`IntegratorChoice::Adaptive`]).
fn tolerance_scales(ship: &ShipModel, speed: f64, rate_rps: f64) -> StateVector {
    let l = ship.lpp_m;
    let u = speed.max(0.5);
    let n = ship
        .simulated_engine()
        .map_or(rate_rps, |e| e.rated_rps)
        .max(0.1);
    // The charge-air state is a fraction of the MCR load: scale 1.
    [l, l, 1.0, u, u, u / l, 1.0, u / l, n, 1.0]
}

/// Simulates from `initial` in `weather` with the commanded propeller rate `rate_rps` until
/// `duration_s` or until the pilot is finished, whichever comes first. A ship with simulated
/// machinery starts at the propeller rate of `initial` and its governor works towards
/// `rate_rps`; without machinery the propeller turns at `rate_rps` throughout (the initial
/// state's rate is overwritten). The engine's charge-air state starts in equilibrium with the
/// load that holds the initial rate (the initial state's entry is overwritten).
///
/// Every accepted step passes [`check_state`] or ends the run as [`RunStatus::Diverged`];
/// the run ends as [`RunStatus::StepBudgetExhausted`] once it has tried `max_steps` steps
/// (accepted plus rejected), which also bounds the stored trajectory.
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    ship: &ShipModel,
    weather: &Weather,
    mut initial: StateVector,
    rate_rps: f64,
    pilot: &mut dyn Pilot,
    integrator: IntegratorChoice,
    duration_s: f64,
    max_steps: u64,
) -> Trajectory {
    if ship.machinery.is_none() {
        initial[IX_SHAFT_RATE] = rate_rps;
    }
    // The turbocharger has settled at the initial rate's load before the command changes.
    initial[IX_CHARGE_AIR] = ship.charge_air_equilibrium(&initial);
    let mut gear = ship.steering;
    gear.command(0.0, pilot.initial_command());
    let shaft = shaft_treatment(
        ship,
        &initial,
        rate_rps,
        integrator,
        pilot.next_sample(0.0).is_some(),
    );
    let quasi_static = shaft.is_some_and(|s| s.quasi_static);
    let derivative = |t: f64, y: &StateVector, c: &Controls| {
        if quasi_static {
            ship.derivative_settled_in(weather, t, y, c)
        } else {
            ship.derivative_in(weather, t, y, c)
        }
    };
    let mut stepper = match integrator.adaptive_parts() {
        None => match integrator {
            IntegratorChoice::Rk4 { step_s } => Stepper::Rk4(Rk4 { step_s }),
            _ => unreachable!("only RK4 has no adaptive parts"),
        },
        Some((method, rtol, max_step_s)) => {
            let speed = initial[IX_SURGE].hypot(initial[IX_SURGE + 1]);
            let atol = tolerance_scales(ship, speed, rate_rps).map(|s| rtol * s);
            match method {
                AdaptiveMethod::BogackiShampine => Stepper::Cheap(BogackiShampine::new(
                    rtol,
                    atol,
                    FIRST_ADAPTIVE_STEP_S,
                    max_step_s,
                )),
                AdaptiveMethod::DormandPrince => Stepper::Adaptive(DormandPrince::new(
                    rtol,
                    atol,
                    FIRST_ADAPTIVE_STEP_S,
                    max_step_s,
                )),
            }
        }
    };
    // Right-hand-side evaluations, counted for the run's cost.
    let evaluations = std::cell::Cell::new(1u64);
    let controls = |gear: &SteeringGear, t: f64| Controls {
        rudder_angle_rad: gear.angle_at(t),
        commanded_rate_rps: rate_rps,
    };
    // The wave-drift loads are prepared once per step (see `Weather::hold_drift`); released
    // when the run ends, however it ends.
    let _drift_hold = weather.drift_hold_release();
    let mut traj = Trajectory {
        samples: vec![Sample {
            t: 0.0,
            y: initial,
            dydt: derivative(0.0, &initial, &controls(&gear, 0.0)),
        }],
        steering: vec![(0.0, gear)],
        commanded_rate_rps: rate_rps,
        status: RunStatus::Completed,
        executes: vec![0.0],
        cost: RunCost::default(),
        shaft,
    };
    let mut current = traj.samples[0];
    if let Some(reason) = check_state(ship, &current.y, &current.dydt) {
        traj.status = RunStatus::Diverged { t_s: 0.0, reason };
        traj.cost.rhs_evaluations = evaluations.get();
        return traj;
    }
    // Steps tried so far, accepted and rejected.
    let mut tried: u64 = 0;
    let budget_spent = |tried: u64, t_s: f64| {
        (tried >= max_steps).then_some(RunStatus::StepBudgetExhausted { t_s, max_steps })
    };
    'run: while current.t < duration_s && !pilot.finished() {
        if let Some(status) = budget_spent(tried, current.t) {
            traj.status = status;
            break;
        }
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
        let mut rhs = |t: f64, y: &StateVector| {
            evaluations.set(evaluations.get() + 1);
            derivative(t, y, &controls(&gear, t))
        };
        let backup = stepper;
        hold_drift(weather, &stepper, &current, limit);
        let step = stepper.step(&mut rhs, &current, limit);
        tried += step.attempts;
        let mut next = Sample {
            t: step.t,
            y: step.y,
            dydt: step.dydt,
        };
        if let Some(reason) = check_state(ship, &next.y, &next.dydt) {
            traj.status = RunStatus::Diverged {
                t_s: current.t,
                reason,
            };
            break;
        }
        let switch_at = pilot
            .switch_time(&current, &next)
            .filter(|&te| te > current.t && te < next.t);
        if let Some(te) = switch_at {
            // Redo the step so that it ends exactly at the event; the command changes there.
            stepper = backup;
            let mut from = current;
            while from.t < te {
                if let Some(status) = budget_spent(tried, from.t) {
                    traj.status = status;
                    break 'run;
                }
                hold_drift(weather, &stepper, &from, te);
                let s = stepper.step(&mut rhs, &from, te);
                tried += s.attempts;
                if let Some(reason) = check_state(ship, &s.y, &s.dydt) {
                    traj.status = RunStatus::Diverged {
                        t_s: from.t,
                        reason,
                    };
                    break 'run;
                }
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
            let before = gear.angle_at(current.t);
            gear.command(current.t, command);
            // The rudder angle is continuous through a command (only its rate jumps), and f
            // depends on the angle, not the rate: when the angle is bit for bit the same, so
            // is f, and the evaluation is saved.
            if gear.angle_at(current.t).to_bits() != before.to_bits() {
                evaluations.set(evaluations.get() + 1);
                current.dydt = derivative(current.t, &current.y, &controls(&gear, current.t));
            }
            traj.steering.push((current.t, gear));
            traj.executes.push(current.t);
        }
        traj.samples.push(current);
    }
    traj.cost = RunCost {
        rhs_evaluations: evaluations.get(),
        rejected_steps: stepper.rejected(),
    };
    if quasi_static {
        record_settled_shaft(ship, &mut traj);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cursor_reads_the_trajectory_as_its_searches_do() {
        // A 10-min storm run under an autopilot (a steering command every second), read at
        // times forward, backward, repeated, between and on the steps, before the start, after
        // the end and at NaN: the cursor's states and controls have the searches' bits.
        let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let ship = crate::shipfile::load(&repo.join("studies/ships/kvlcc2.toml")).unwrap();
        let env =
            crate::envfile::load(&repo.join("studies/environments/beam-sea-storm.toml")).unwrap();
        let weather = env.weather_for(&ship, 0, 600.0).unwrap();
        let mut sc = crate::scenario::Scenario::escape(&ship, 90f64.to_radians(), 0.0);
        sc.duration_s = 600.0;
        let full_ahead = sc.commanded_rate_rps(&ship).unwrap();
        let traj = crate::scenario::run(&ship, &weather, env.weather_from_rad(), &sc, full_ahead)
            .trajectory;
        assert!(traj.samples.len() > 500 && traj.steering.len() > 500);
        let mut times: Vec<f64> = (0..=1300).map(|k| k as f64 * 0.4619).collect();
        times.extend((0..400).rev().map(|k| k as f64 * 1.37));
        times.extend(traj.samples.iter().map(|s| s.t));
        times.extend(traj.steering.iter().map(|(start, _)| *start));
        times.extend([
            -5.0,
            0.0,
            0.0,
            599.0,
            600.0,
            650.0,
            12.5,
            12.5,
            f64::NAN,
            3.0,
        ]);
        let mut at = traj.cursor();
        for &t in &times {
            let bits = |y: StateVector| y.map(f64::to_bits);
            assert_eq!(bits(at.state_at(t)), bits(traj.state_at(t)), "state at {t}");
            let (got, want) = (at.controls_at(t), traj.controls_at(t));
            assert_eq!(
                got.rudder_angle_rad.to_bits(),
                want.rudder_angle_rad.to_bits(),
                "rudder at {t}"
            );
            assert_eq!(got.commanded_rate_rps, want.commanded_rate_rps);
        }
    }
    use crate::physics::resistance::Resistance;
    use crate::physics::state::MotionState;

    fn ship(file: &str) -> ShipModel {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("studies/ships")
            .join(file);
        crate::shipfile::load(&path).expect("shipped ship file loads")
    }

    fn run(ship: &ShipModel, integrator: IntegratorChoice, max_steps: u64) -> Trajectory {
        let initial = MotionState::straight_ahead(8.0, 0.0).to_vector();
        simulate(
            ship,
            &Weather::calm(),
            initial,
            1.0,
            &mut HoldRudder(0.0),
            integrator,
            3000.0,
            max_steps,
        )
    }

    #[test]
    fn a_finite_blow_up_stops_at_the_speed_bound_with_its_reason() {
        // A "resistance" that pushes forward like u² makes u̇ = c·u²: the speed grows without
        // bound in finite time. Before the state check the run went on until the state was
        // non-finite, recording speeds up to 1e150 m/s that the measures were computed from.
        let mut ship = ship("kvlcc2.toml");
        ship.resistance = Resistance::Quadratic {
            x_uu: 0.05,
            lpp_m: 320.0,
            density_kg_m3: 1025.0,
        };
        for integrator in [
            IntegratorChoice::default(),
            IntegratorChoice::Rk4 { step_s: 0.5 },
        ] {
            let traj = run(&ship, integrator, DEFAULT_MAX_STEPS);
            let RunStatus::Diverged { t_s, reason } = traj.status else {
                panic!("{integrator:?}: expected divergence, got {:?}", traj.status)
            };
            assert!(t_s > 0.0 && t_s < 3000.0, "{t_s}");
            assert_eq!(t_s, traj.end_time());
            assert!(
                matches!(
                    reason,
                    Divergence::OutOfBounds {
                        quantity: "surge velocity u",
                        ..
                    }
                ),
                "{reason}"
            );
            for s in &traj.samples {
                assert_eq!(check_state(&ship, &s.y, &s.dydt), None, "t = {}", s.t);
            }
            let why = traj.status.reason().unwrap();
            assert!(why.starts_with(&format!("at t = {t_s:.1} s: surge velocity u = ")));
            assert!(
                why.contains("beyond the physical bound of ±50.00 m/s"),
                "{why}"
            );
            assert_eq!(traj.status.name(), "diverged");
        }
    }

    #[test]
    fn the_step_budget_ends_a_run_as_failed_and_bounds_its_samples() {
        let ship = ship("kvlcc2.toml");
        for integrator in [
            IntegratorChoice::default(),
            IntegratorChoice::Rk4 { step_s: 0.5 },
        ] {
            let full = run(&ship, integrator, DEFAULT_MAX_STEPS);
            assert_eq!(full.status, RunStatus::Completed, "{integrator:?}");
            let budget = 40;
            assert!(full.samples.len() > 2 * budget as usize);
            let cut = run(&ship, integrator, budget);
            let RunStatus::StepBudgetExhausted { t_s, max_steps } = cut.status else {
                panic!(
                    "{integrator:?}: expected the budget to end it, got {:?}",
                    cut.status
                )
            };
            assert_eq!(max_steps, budget);
            assert_eq!(t_s, cut.end_time());
            assert!(cut.samples.len() <= budget as usize + 1);
            // The same steps as the full run, up to where the budget ended it.
            assert_eq!(cut.samples[..], full.samples[..cut.samples.len()]);
            assert_eq!(cut.status.name(), "failed");
            assert_eq!(
                cut.status.reason().unwrap(),
                format!("step budget of {budget} steps exhausted at t = {t_s:.1} s")
            );
        }
    }

    #[test]
    fn the_state_check_names_the_first_bound_left() {
        let ship = ship("s175.toml");
        let ok = {
            let mut y = [0.0; STATE_DIM];
            (y[IX_SURGE], y[IX_SWAY], y[IX_YAW_RATE]) = (12.0, -3.0, 0.05);
            (y[IX_HEEL], y[IX_ROLL_RATE], y[IX_SHAFT_RATE]) = (0.6, 0.4, 1.6);
            y
        };
        let d = [0.1; STATE_DIM];
        assert_eq!(check_state(&ship, &ok, &d), None);
        let with = |i: usize, v: f64| {
            let mut y = ok;
            y[i] = v;
            check_state(&ship, &y, &d).map(|r| r.to_string())
        };
        assert_eq!(
            with(IX_HEADING, f64::NAN).as_deref(),
            Some("the heading psi became non-finite")
        );
        let mut bad_rate = d;
        bad_rate[IX_ROLL_RATE] = f64::INFINITY;
        assert_eq!(
            check_state(&ship, &ok, &bad_rate).map(|r| r.to_string()),
            Some("the rate of change of the roll rate p became non-finite".to_string())
        );
        assert_eq!(
            with(IX_SURGE, -334.0).as_deref(),
            Some("surge velocity u = -334.00 m/s, beyond the physical bound of ±50.00 m/s")
        );
        // A blown-up value prints short, not as 300 digits.
        assert_eq!(
            with(IX_SWAY, 1e300).as_deref(),
            Some("sway velocity v = 1.000e300 m/s, beyond the physical bound of ±50.00 m/s")
        );
        // Yaw: 50 m/s at the ends of the 175-m ship is 0.571 rad/s.
        assert_eq!(with(IX_YAW_RATE, 0.57), None);
        assert!(
            with(IX_YAW_RATE, -0.58)
                .unwrap()
                .starts_with("yaw rate r = -0.58 rad/s")
        );
        assert!(
            with(IX_HEEL, 1.6)
                .unwrap()
                .starts_with("heel phi = 91.67 deg")
        );
        assert_eq!(with(IX_HEEL, -1.5), None);
        // Roll: 50 m/s at the deck edge of the 25.4-m beam is 3.94 rad/s.
        assert_eq!(with(IX_ROLL_RATE, 3.9), None);
        assert!(
            with(IX_ROLL_RATE, 4.0)
                .unwrap()
                .starts_with("roll rate p = 4.00 rad/s")
        );
    }

    #[test]
    fn no_table_lookup_panics_on_a_blown_up_state() {
        // A diverging run evaluates the loads at non-finite and absurd states before the state
        // check sees them: every grid lookup (drift tables and their speed and heading grids,
        // engine envelope, resistance curve, wind table) must stay in range, with the
        // empirical and the tabulated (CSV) drift data and both slowly varying drift models.
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let storm =
            std::fs::read_to_string(root.join("studies/environments/beam-sea-storm.toml")).unwrap();
        let table_ship = root.join("tests/corpus/huge-drift-run-hangs/kvlcc2-huge-drift.toml");
        let ships = [
            ship("kvlcc2.toml"),
            ship("s175.toml"),
            ship("dtc.toml"),
            crate::shipfile::load(&table_ship).unwrap(),
        ];
        for drift in ["newman", "mean"] {
            let text = storm
                .replace("drift = \"newman\"", &format!("drift = \"{drift}\""))
                .replace("components = 200", "components = 30");
            let env = crate::envfile::parse(&text, std::path::Path::new("storm.toml")).unwrap();
            for ship in &ships {
                let weather = env.weather_for(ship, 0, 60.0).unwrap();
                for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300] {
                    for i in 0..STATE_DIM {
                        let mut y = MotionState::straight_ahead(3.0, 1.0)
                            .with_propeller_rate(1.0)
                            .to_vector();
                        y[i] = value;
                        let controls = Controls {
                            rudder_angle_rad: 0.2,
                            commanded_rate_rps: 1.0,
                        };
                        // Must return (whatever it returns) rather than panic.
                        let _ = ship.derivative_in(&weather, 10.0, &y, &controls);
                    }
                }
            }
        }
    }

    #[test]
    fn an_autopilot_sample_costs_no_evaluation_and_the_cost_is_counted() {
        // The rudder angle is continuous through every autopilot command, so f at a sample is
        // the f the step ended with: before, it was evaluated again at each of the 600
        // samples (1 + 6·tries + 600 evaluations with Dormand–Prince).
        let ship = ship("kvlcc2.toml");
        let initial = MotionState::straight_ahead(6.0, 0.0)
            .with_propeller_rate(1.0)
            .to_vector();
        let gains = crate::scenario::default_autopilot(ship.steering.max_angle_rad);
        for (method, per_try) in [
            (AdaptiveMethod::DormandPrince, 6),
            (AdaptiveMethod::BogackiShampine, 3),
        ] {
            let mut pilot = crate::maneuver::autopilot::HeadingAutopilot::new(gains, 0.5, &initial);
            let traj = simulate(
                &ship,
                &Weather::calm(),
                initial,
                1.0,
                &mut pilot,
                IntegratorChoice::adaptive(method, DEFAULT_RTOL, DEFAULT_MAX_STEP_S),
                600.0,
                DEFAULT_MAX_STEPS,
            );
            assert!(traj.status.completed(), "{:?}", traj.status);
            assert_eq!(traj.executes.len(), 601, "{method:?}");
            let tries = (traj.samples.len() - 1) as u64 + traj.cost.rejected_steps;
            assert_eq!(traj.cost.rhs_evaluations, 1 + per_try * tries, "{method:?}");
            // And f of every recorded sample is f of its state with the controls then in force.
            for s in traj.samples.iter().step_by(37) {
                let f = ship.derivative_in(&Weather::calm(), s.t, &s.y, &traj.controls_at(s.t));
                assert_eq!(f, s.dydt, "{method:?} at t = {}", s.t);
            }
        }
    }

    #[test]
    fn a_non_finite_initial_state_diverges_at_once() {
        let ship = ship("kvlcc2.toml");
        let mut initial = MotionState::straight_ahead(8.0, 0.0).to_vector();
        initial[IX_SWAY] = f64::NAN;
        let traj = simulate(
            &ship,
            &Weather::calm(),
            initial,
            1.0,
            &mut HoldRudder(0.1),
            IntegratorChoice::default(),
            100.0,
            DEFAULT_MAX_STEPS,
        );
        assert_eq!(traj.samples.len(), 1);
        assert!(matches!(
            traj.status,
            RunStatus::Diverged {
                t_s: 0.0,
                reason: Divergence::NonFinite {
                    quantity: "sway velocity v",
                    rate: false
                }
            }
        ));
    }
}
