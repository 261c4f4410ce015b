//! Second-order wave loads in irregular seas: the mean drift and the slowly varying drift,
//! superposed in the time domain from the ship's drift data and the sea's components
//! (the seed paper's R_X, R_Y, M_Z of eqs. 1–4).
//!
//! Each component i has amplitude a_i, frequency ω_i, wavenumber k_i, propagation direction θ_i
//! and phase φ_i. At the ship's position (x₀, y₀) its phase is
//! ϑ_i(t) = ω_i t − k_i (x₀ cos θ_i + y₀ sin θ_i) + φ_i, so the encounter frequency dϑ_i/dt
//! follows from the ship's own motion, and its relative heading β_i = θ_i − ψ changes as the
//! ship turns. Three levels:
//!
//! - [`WaveDriftMode::Mean`]: F = Σ a_i² T(ω_i, β_i, U), the mean drift in irregular seas
//!   (Faltinsen 1990, *Sea Loads on Ships and Offshore Structures*, ch. 5), at the
//!   instantaneous heading and table speed U = max(u, 0) ([`table_speed_mps`]: the forward
//!   component, zero-speed data when going astern or drifting sideways);
//! - [`WaveDriftMode::Newman`]: Newman's approximation in Standing's single-sum form,
//!   F = |Σ a_i √T⁺_i e^{iϑ_i}|² − |Σ a_i √T⁻_i e^{iϑ_i}|², T± = max(±T, 0) (Standing,
//!   Brendling & Wilson 1987):
//!   difference frequencies only, its time mean is the mean drift, and it equals the full
//!   double sum with T_ij = √(T⁺_i T⁺_j) − √(T⁻_i T⁻_j). T_i is interpolated in heading and
//!   speed first and the signed root taken after, so that the time mean is exactly the mean
//!   mode's between grid points too;
//! - [`WaveDriftMode::FullQtf`]: F = Σ_i Σ_j a_i a_j Re[T_ij e^{i(ϑ_i − ϑ_j)}] with the
//!   difference-frequency QTF (OpenFAST's form), for long-crested seas.
//!
//! For speed the drift coefficients of every component are tabulated on a grid of ship
//! headings (every [`HEADING_STEP_DEG`]) at the speeds of the drift table, each grid point on
//! first use (a run visits few of them); an evaluation then interpolates all components with
//! one shared set of weights (the table values a²T; Newman's roots are taken after the
//! interpolation). The slowly varying drift needs one sine and cosine per
//! component per evaluation, by [`fast_sin_cos`].

use std::cell::{OnceCell, RefCell};
use std::f64::consts::PI;

use super::wave_drift::{QuadraticTransferFunction, WAVE_DRIFT_DOF, WaveDriftTable, wrap_angle};
use super::{ForceInput, ForceModel, Loads};
use crate::environment::sea::WaveComponent as Component;
#[cfg(target_arch = "x86_64")]
use crate::math::fast_sin_cos_avx2;
use crate::math::{bracket, fast_sin_cos};

/// Spacing of the precomputed ship-heading grid [deg].
pub(crate) const HEADING_STEP_DEG: f64 = 2.0;

/// Which second-order wave loads are synthesised; in files `newman` (the default, which needs
/// only the mean drift coefficients), `mean` or `qtf`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WaveDriftMode {
    /// Mean drift only.
    Mean,
    /// Mean plus slowly varying drift, Newman's (1974) approximation.
    #[default]
    Newman,
    /// Mean plus slowly varying drift from the full difference-frequency QTF (long-crested
    /// seas only).
    #[serde(rename = "qtf")]
    FullQtf,
}

/// When the Newman sum's per-component coefficients (a²T interpolated in heading and table
/// speed, and their signed roots a√T±) are formed; in files `per_step` (the default),
/// `per_evaluation` or `interpolated_in_time`.
///
/// Within one integrator step (at most 1 s in the autopilot-sampled storm runs) heading and
/// speed barely move, while the wave phases ϑ_i turn by up to ω_i·h. `PerStep` forms the
/// coefficients once per step, at the step's middle predicted from its start state and rate
/// (the time-stepping driver calls [`WaveDrift::hold_drift_coefficients`]), and each stage
/// evaluates only the phases, their sine and cosine and the sums. The hold is an
/// approximation of first order in the step, not second: the step's first stage is the last
/// derivative of the previous step, formed under that step's hold, and a step that the error
/// control shortens keeps the hold of its first try. Measured on the 1-h KVLCC2 beam-storm
/// escape, the end position moves by 0.024 % of the distance run and the heading by 0.004°
/// (held at the step's start instead, 0.27 %).
/// At the held heading and speed the loads are bit-identical to `PerEvaluation`'s.
/// `PerEvaluation` interpolates at every evaluation (the drift of earlier versions).
///
/// `InterpolatedInTime` (in files `interpolated_in_time`) is the faster and coarser choice:
/// the loads with their first and second time derivatives are evaluated at nodes (the step's
/// end, and more when the step is long against the loads' frequencies) and interpolated in
/// time (quintic Hermite) for the stages, so a 1-s step costs about one evaluation of the sums
/// instead of six. Measured on the 1-h KVLCC2 escapes at rtol 1e-6 (which it needs: at the
/// scenarios' 1e-5 the T_p 7 s escape ends 0.21 % off) against per-evaluation loads at
/// rtol 1e-9: the end position within 0.009 % (beam storm), 0.039 % (beam storm with T_p 7 s)
/// and 0.053 % (head seas) of the distance run, headings within 0.04°; the RMS error of the
/// fluctuating loads 1–6 % (see [`WaveDrift::hold_drift_nodes`]). The default study's verdict
/// is the same. It is not the default: its RMS error in the fluctuating loads at 1-s nodes is
/// 1–6 %, while `PerStep` errs only through the change of heading and speed within a step; it
/// is meant for screening studies.
///
/// Only [`WaveDriftMode::Newman`] is affected: the mean mode has no roots to take, and the
/// full QTF interpolates only between two heading slices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriftCoefficientUpdate {
    /// Once per integrator step, at the step's predicted middle.
    #[default]
    PerStep,
    /// At every evaluation of the loads.
    PerEvaluation,
    /// The Newman loads themselves, not only their coefficients, evaluated at nodes over each
    /// integrator step (its ends, and more for a long step) and interpolated in time: see
    /// [`WaveDrift::hold_drift_nodes`].
    InterpolatedInTime,
}

/// The second-order wave load model of one ship in one sea realisation.
#[derive(Debug, Clone)]
pub struct WaveDrift {
    mode: WaveDriftMode,
    speeds_mps: Vec<f64>,
    heading_count: usize,
    amplitude: Vec<f64>,
    omega: Vec<f64>,
    kx: Vec<f64>,
    ky: Vec<f64>,
    phase: Vec<f64>,
    direction: Vec<f64>,
    table: WaveDriftTable,
    /// Per (speed, heading) grid point, filled on first use (a run visits few headings): a²T as
    /// `[dof][component]` (both modes: Newman interpolates a²T and takes the root after).
    slots: Vec<OnceCell<Slot>>,
    /// Full QTF: direction of the (long-crested) sea and per QTF heading slice the matrix
    /// a_i a_j T_ij, `[slice][i][j][dof]` as (re, im).
    qtf: Option<QtfSums>,
    /// When the Newman coefficients are formed.
    update: DriftCoefficientUpdate,
    /// The Newman roots held for the current integrator step (inactive outside one).
    held: RefCell<HeldRoots>,
    /// The Newman loads at the nodes of the current integrator step, for
    /// [`DriftCoefficientUpdate::InterpolatedInTime`] (inactive outside one).
    nodes: RefCell<TimeNodes>,
    /// The components' mean ω [rad/s] and mean wavenumber vector [rad/m]: the centre about
    /// which a node measures the spread of the encounter frequencies.
    mean_omega_rad_s: f64,
    mean_kx_rad_m: f64,
    mean_ky_rad_m: f64,
}

/// Where and when the Newman loads are evaluated as a node of
/// [`DriftCoefficientUpdate::InterpolatedInTime`]: the ship's position, heading and table speed
/// at `t_s`, and the velocity of its reference point over ground, which turns the wave phases
/// at the encounter frequencies dϑ_i/dt = ω_i − k_i (ẋ₀ cos θ_i + ẏ₀ sin θ_i).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriftNode {
    /// Time [s].
    pub t_s: f64,
    /// North position [m].
    pub north_m: f64,
    /// East position [m].
    pub east_m: f64,
    /// Heading [rad].
    pub heading_rad: f64,
    /// Speed at which the drift table is read [m/s] ([`table_speed_mps`]).
    pub table_speed_mps: f64,
    /// Northward velocity [m/s].
    pub north_rate_mps: f64,
    /// Eastward velocity [m/s].
    pub east_rate_mps: f64,
}

/// The Newman loads at one node in time: per dof F, dF/dt and d²F/dt².
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct NodeLoads {
    value: [f64; WAVE_DRIFT_DOF],
    rate: [f64; WAVE_DRIFT_DOF],
    curvature: [f64; WAVE_DRIFT_DOF],
    /// The RMS difference of the encounter frequencies of two components, weighted by their
    /// shares of the loads [rad/s] (0 unless asked for): see [`WaveDrift::node`].
    rms_difference_rate_rad_s: f64,
}

/// The Newman loads at equally spaced nodes over one integrator step and the quintic Hermite
/// interpolant through them (value, first and second derivative matched at every node, so
/// C² in time within the step and across steps that start where the previous one ended).
#[derive(Debug, Clone, Default)]
struct TimeNodes {
    active: bool,
    start_s: f64,
    /// End of the interval [s]: the step's end time as the driver gave it (not
    /// start + pieces·spacing, which can differ in the last bit), so that the next step, which
    /// starts there, finds its start node.
    end_s: f64,
    /// Node spacing [s].
    spacing_s: f64,
    /// The nodes, `pieces + 1` of them, at `start_s + j·spacing_s`.
    nodes: Vec<NodeLoads>,
}

impl TimeNodes {
    fn pieces(&self) -> usize {
        self.nodes.len().saturating_sub(1)
    }

    /// Whether `t_s` lies in the interval (allowing the rounding of t₀ + h by the stepper).
    fn covers(&self, t_s: f64) -> bool {
        let slack = 1e-9 * self.spacing_s;
        self.active && t_s >= self.start_s - slack && t_s <= self.end_s + slack
    }

    /// The interpolant per dof at `t_s` (within the interval).
    fn at(&self, t_s: f64) -> [f64; WAVE_DRIFT_DOF] {
        let h = self.spacing_s;
        let x = ((t_s - self.start_s) / h).clamp(0.0, self.pieces() as f64);
        let piece = (x.floor() as usize).min(self.pieces() - 1);
        let s = x - piece as f64;
        let (a, b) = (&self.nodes[piece], &self.nodes[piece + 1]);
        let (s2, s3) = (s * s, s * s * s);
        let (s4, s5) = (s3 * s, s3 * s2);
        // Quintic Hermite basis on [0, 1]: value, slope and curvature at 0 and at 1.
        let h0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
        let h1 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
        let h2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5;
        let h3 = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
        let h4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
        let h5 = 0.5 * s3 - s4 + 0.5 * s5;
        let hh = h * h;
        std::array::from_fn(|d| {
            h0 * a.value[d]
                + h1 * h * a.rate[d]
                + h2 * hh * a.curvature[d]
                + h3 * b.value[d]
                + h4 * h * b.rate[d]
                + h5 * hh * b.curvature[d]
        })
    }
}

/// The Newman roots a√T⁺ and a√T⁻ of every component, formed at one (heading, table speed) by
/// [`WaveDrift::hold_drift_coefficients`] and used by every evaluation until released.
#[derive(Debug, Clone, Default)]
struct HeldRoots {
    active: bool,
    /// Per dof whether any interpolation corner has a positive and a negative a²T (as the
    /// per-evaluation kernel decides which sums to form).
    has: [[bool; 2]; WAVE_DRIFT_DOF],
    /// `[dof][sign][component]`: a√T⁺ (sign 0) and a√T⁻ (sign 1).
    roots: Vec<f64>,
}

/// The per-component coefficients a²T at one (speed, heading) grid point, and per dof whether
/// any of them is positive and whether any is negative, so that the Newman sums of a part
/// (T⁺ or T⁻) that no corner of an interpolation has are skipped.
#[derive(Debug, Clone)]
struct Slot {
    values: Box<[f64]>,
    nonzero: [[bool; 2]; WAVE_DRIFT_DOF],
}

#[derive(Debug, Clone)]
struct QtfSums {
    direction_to_rad: f64,
    headings_rad: Vec<f64>,
    matrices: Vec<[[f64; 2]; WAVE_DRIFT_DOF]>,
}

/// The body of [`WaveDrift::block_sin_cos_avx2`] and [`WaveDrift::block_sin_cos_avx512`]: the
/// phases of `$lanes` components per vector and their sines and cosines by `$sin_cos`, two
/// vectors in flight per iteration (the polynomials are chains of dependent operations whose
/// latency a second independent vector hides), then vectors one at a time, then the scalar
/// function for the rest. One body for both widths, so that they perform the same operations
/// per component as the portable [`WaveDrift::block_sin_cos`]. A macro, as the intrinsics of
/// the two widths have different names and a closure would not carry the target feature.
#[cfg(target_arch = "x86_64")]
macro_rules! block_sin_cos_in_vectors {
    (
        $self:ident, $range:ident, $t_s:ident, $north_m:ident, $east_m:ident, $sin:ident,
        $cos:ident; $lanes:literal, $sin_cos:path, $setzero:ident, $set1:ident, $load:ident,
        $store:ident, $mul:ident, $add:ident, $sub:ident
    ) => {{
        use std::arch::x86_64::*;
        let (start, width) = ($range.start, $range.len());
        let (omega, phase) = (&$self.omega[$range.clone()], &$self.phase[$range.clone()]);
        let (kx, ky) = (&$self.kx[$range.clone()], &$self.ky[$range]);
        let (t, north, east) = ($set1($t_s), $set1($north_m), $set1($east_m));
        // The phases ω t − (k_x x₀ + k_y y₀) + φ of components l..l + $lanes.
        macro_rules! theta {
            ($l:expr) => {{
                let l = $l;
                let own = $mul($load(omega.as_ptr().add(l)), t);
                let travel = $add(
                    $mul($load(kx.as_ptr().add(l)), north),
                    $mul($load(ky.as_ptr().add(l)), east),
                );
                $add($sub(own, travel), $load(phase.as_ptr().add(l)))
            }};
        }
        const IN_FLIGHT: usize = 2;
        let mut l = 0;
        // SAFETY: every index l..l + $lanes loaded or stored is below `width`, the length of
        // the four input slices, and width ≤ CHUNK, the length of `sin` and `cos`; the caller
        // has the target features of the intrinsics.
        unsafe {
            while l + $lanes * IN_FLIGHT <= width {
                let mut results = [($setzero(), $setzero()); IN_FLIGHT];
                for (k, result) in results.iter_mut().enumerate() {
                    *result = $sin_cos(theta!(l + $lanes * k));
                }
                for (k, (s, c)) in results.into_iter().enumerate() {
                    $store($sin.as_mut_ptr().add(l + $lanes * k), s);
                    $store($cos.as_mut_ptr().add(l + $lanes * k), c);
                }
                l += $lanes * IN_FLIGHT;
            }
            while l + $lanes <= width {
                let (s, c) = $sin_cos(theta!(l));
                $store($sin.as_mut_ptr().add(l), s);
                $store($cos.as_mut_ptr().add(l), c);
                l += $lanes;
            }
        }
        for l in l..width {
            ($sin[l], $cos[l]) = fast_sin_cos($self.phase_at(start + l, $t_s, $north_m, $east_m));
        }
    }};
}

impl WaveDrift {
    /// Builds the model. `qtf` is used only with [`WaveDriftMode::FullQtf`]; the caller ensures
    /// that the sea is long-crested in that case (the first component's direction is used).
    pub(crate) fn new(
        table: &WaveDriftTable,
        qtf: Option<&QuadraticTransferFunction>,
        components: &[Component],
        mode: WaveDriftMode,
    ) -> Self {
        let heading_count = (360.0 / HEADING_STEP_DEG).round() as usize;
        let n = components.len();
        let qtf = match (mode, qtf) {
            (WaveDriftMode::FullQtf, Some(q)) => {
                let mut matrices = Vec::with_capacity(q.headings_rad.len() * n * n);
                for h in 0..q.headings_rad.len() {
                    for ci in components {
                        for cj in components {
                            let t = q.on_slice(h, ci.omega_rad_s, cj.omega_rad_s);
                            let aa = ci.amplitude_m * cj.amplitude_m;
                            matrices.push(t.map(|[re, im]| [aa * re, aa * im]));
                        }
                    }
                }
                Some(QtfSums {
                    direction_to_rad: components.first().map_or(0.0, |c| c.direction_to_rad),
                    headings_rad: q.headings_rad.clone(),
                    matrices,
                })
            }
            _ => None,
        };
        WaveDrift {
            mode: if qtf.is_none() && mode == WaveDriftMode::FullQtf {
                WaveDriftMode::Newman
            } else {
                mode
            },
            speeds_mps: table.speeds_mps.clone(),
            heading_count,
            amplitude: components.iter().map(|c| c.amplitude_m).collect(),
            omega: components.iter().map(|c| c.omega_rad_s).collect(),
            kx: components
                .iter()
                .map(|c| c.wavenumber_rad_m * c.direction_to_rad.cos())
                .collect(),
            ky: components
                .iter()
                .map(|c| c.wavenumber_rad_m * c.direction_to_rad.sin())
                .collect(),
            phase: components.iter().map(|c| c.phase_rad).collect(),
            direction: components.iter().map(|c| c.direction_to_rad).collect(),
            table: table.clone(),
            slots: (0..table.speeds_mps.len() * heading_count)
                .map(|_| OnceCell::new())
                .collect(),
            qtf,
            update: DriftCoefficientUpdate::default(),
            held: RefCell::new(HeldRoots::default()),
            nodes: RefCell::new(TimeNodes::default()),
            mean_omega_rad_s: mean(components.iter().map(|c| c.omega_rad_s)),
            mean_kx_rad_m: mean(
                components
                    .iter()
                    .map(|c| c.wavenumber_rad_m * c.direction_to_rad.cos()),
            ),
            mean_ky_rad_m: mean(
                components
                    .iter()
                    .map(|c| c.wavenumber_rad_m * c.direction_to_rad.sin()),
            ),
        }
    }

    /// The same model with the coefficients formed `update` (default
    /// [`DriftCoefficientUpdate::PerStep`]).
    pub fn with_coefficient_update(mut self, update: DriftCoefficientUpdate) -> Self {
        self.update = update;
        self
    }

    /// When the Newman coefficients are formed.
    pub fn coefficient_update(&self) -> DriftCoefficientUpdate {
        self.update
    }

    /// Forms the Newman coefficients of every component at `heading_rad` and the table speed
    /// `table_speed_mps` ([`table_speed_mps`] of the step's middle) and holds them for
    /// every evaluation of [`WaveDrift::loads_at`] until the next call or
    /// [`WaveDrift::release_drift_coefficients`]: called once per integrator step by the
    /// time-stepping driver, so that the loads stay a function of (t, state, step start) and a
    /// run stays deterministic. Does nothing unless the mode is Newman and the update
    /// [`DriftCoefficientUpdate::PerStep`].
    pub fn hold_drift_coefficients(&self, heading_rad: f64, table_speed_mps: f64) {
        let n = self.amplitude.len();
        if self.mode != WaveDriftMode::Newman
            || self.update != DriftCoefficientUpdate::PerStep
            || n == 0
        {
            return;
        }
        let (live, count) = self.live_corners(heading_rad, table_speed_mps);
        let live = &live[..count];
        let mut held = self.held.borrow_mut();
        #[cfg(target_arch = "x86_64")]
        {
            if crate::math::vector_kernels_available() {
                // SAFETY: the CPU supports AVX2 and FMA, checked just above.
                unsafe { hold_roots_avx2(live, n, &mut held) };
                return;
            }
        }
        hold_roots(live, n, &mut held);
    }

    /// Ends the hold of [`WaveDrift::hold_drift_coefficients`]: evaluations interpolate again.
    pub fn release_drift_coefficients(&self) {
        self.held.borrow_mut().active = false;
        self.nodes.borrow_mut().active = false;
    }

    /// For [`DriftCoefficientUpdate::InterpolatedInTime`]: evaluates the Newman loads, their
    /// rates and curvatures in time at nodes spaced evenly from `start` to `end` (the driver
    /// predicts the step's end from its start; the nodes between lie on the straight line
    /// between the two), and serves every evaluation of [`WaveDrift::loads_at`] within
    /// [start.t_s, end.t_s] from the quintic Hermite interpolant through them, until the next
    /// call or [`WaveDrift::release_drift_coefficients`]. A step that starts where the previous
    /// one ended takes its start node from it. Does nothing unless the mode is Newman and the
    /// update `InterpolatedInTime`.
    ///
    /// The node spacing: the Newman loads contain only difference frequencies, whose phases
    /// turn at ϑ̇_i − ϑ̇_j. The start node measures Ω, the RMS of ϑ̇_i − ϑ̇_j over pairs of
    /// components weighted by their shares of the loads (p_i² p_j², p = a√|T|), and the nodes
    /// are spaced at most `NODE_PHASE_SPAN_RAD / Ω` apart. The quintic Hermite error of one
    /// difference frequency Ω' is (Ω'Δ)⁶/46080 of its amplitude (the Hermite interpolation
    /// error theorem, Burden & Faires, *Numerical Analysis*, §3.4), small at Ω but not in the
    /// tail of the pairs. Measured along a straight path at the storm speeds, the RMS
    /// interpolation error relative to the RMS fluctuation of the loads is, for node spacing
    /// 1 / 0.5 / 0.25 s: 1.1e-2 / 2.8e-4 / 4.6e-6 (beam storm of
    /// `studies/environments/beam-sea-storm.toml`, waves on the beam, 3 m/s) and
    /// 5.6e-2 / 1.9e-3 / 3.7e-5 (head seas of `imo-adverse-head.toml`, 4 m/s), where Ω is
    /// 0.5–1.0 rad/s and the rule gives one node per 1-s step. The error is of the fluctuating
    /// part only: the time mean (the mean drift) stays exact. Within a step the loads do not
    /// respond to the stages' departures from the predicted path (first order in the step in
    /// position, heading and speed, as with the held coefficients); the rates hold the
    /// coefficients a²T fixed. The trajectories are compared with per-evaluation loads at
    /// rtol 1e-9 in `tests/drift_coefficient_hold.rs`.
    pub fn hold_drift_nodes(&self, start: &DriftNode, end: &DriftNode) {
        if self.mode != WaveDriftMode::Newman
            || self.update != DriftCoefficientUpdate::InterpolatedInTime
            || self.amplitude.is_empty()
        {
            return;
        }
        let mut held = self.nodes.borrow_mut();
        let span_s = end.t_s - start.t_s;
        let reuse = if held.active && held.end_s == start.t_s {
            held.nodes.last().copied()
        } else {
            None
        };
        let first = reuse.unwrap_or_else(|| self.node(start, true));
        let pieces = (span_s * first.rms_difference_rate_rad_s / NODE_PHASE_SPAN_RAD).ceil();
        // A step too long for MAX_NODE_PIECES (or not finite): per-evaluation loads instead.
        if !(span_s > 0.0 && pieces <= MAX_NODE_PIECES as f64) {
            held.active = false;
            return;
        }
        let pieces = (pieces as usize).max(1);
        held.nodes.clear();
        held.nodes.push(first);
        for j in 1..=pieces {
            let f = j as f64 / pieces as f64;
            let along = |a: f64, b: f64| if j == pieces { b } else { a + f * (b - a) };
            held.nodes.push(self.node(
                &DriftNode {
                    t_s: along(start.t_s, end.t_s),
                    north_m: along(start.north_m, end.north_m),
                    east_m: along(start.east_m, end.east_m),
                    heading_rad: along(start.heading_rad, end.heading_rad),
                    table_speed_mps: along(start.table_speed_mps, end.table_speed_mps),
                    north_rate_mps: start.north_rate_mps,
                    east_rate_mps: start.east_rate_mps,
                },
                j == pieces,
            ));
        }
        held.start_s = start.t_s;
        held.end_s = end.t_s;
        held.spacing_s = span_s / pieces as f64;
        held.active = true;
    }

    /// The Newman loads at `node`: the per-evaluation sums (bit-identical loads) and the
    /// loads' first and second time derivatives along the ship's motion, from the sums
    /// Σ a√T± ϑ̇ⁿ cos ϑ and Σ a√T± ϑ̇ⁿ sin ϑ (n = 1, 2) with ϑ̇ the encounter frequency. The
    /// derivatives hold the coefficients a²T fixed and the velocity over ground constant
    /// (ϑ̈ = −k·a, the ship's acceleration, is dropped: about 1 % of ϑ̇² in a storm).
    fn node(&self, node: &DriftNode, with_spread: bool) -> NodeLoads {
        let (live, count) = self.live_corners(node.heading_rad, node.table_speed_mps);
        let live = &live[..count];
        #[cfg(target_arch = "x86_64")]
        {
            if crate::math::vector_kernels_available() {
                // SAFETY: the CPU supports AVX2 and FMA, checked just above.
                return unsafe { self.newman_node_avx2(live, node, with_spread) };
            }
        }
        self.newman_node::<false>(live, node, with_spread)
    }

    /// [`WaveDrift::newman_node`] compiled for AVX2 and FMA (bit-identical to the portable
    /// build, whose `mul_add` is the same fused operation).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn newman_node_avx2(
        &self,
        live: &[(&Slot, f64)],
        node: &DriftNode,
        with_spread: bool,
    ) -> NodeLoads {
        self.newman_node::<true>(live, node, with_spread)
    }

    /// [`WaveDrift::newman`] and the loads' derivatives, and with `with_spread` the spread of
    /// their frequencies: see [`WaveDrift::node`].
    #[inline(always)]
    fn newman_node<const SIMD: bool>(
        &self,
        live: &[(&Slot, f64)],
        node: &DriftNode,
        with_spread: bool,
    ) -> NodeLoads {
        let n = self.amplitude.len();
        let (t_s, north_m, east_m) = (node.t_s, node.north_m, node.east_m);
        let (vn, ve) = (node.north_rate_mps, node.east_rate_mps);
        // The centre of the encounter frequencies, about which their spread is measured.
        let centre = self.mean_omega_rad_s - (self.mean_kx_rad_m * vn + self.mean_ky_rad_m * ve);
        // Per dof the sums of cos, sin ([`accumulate`]'s layout) weighted by ϑ̇⁰, ϑ̇¹, ϑ̇²;
        // with the spread, per dof the sums of p², p²δ and p²δ² (δ = ϑ̇ − centre).
        let mut acc = [[[[0.0_f64; LANES]; 4]; WAVE_DRIFT_DOF]; 3];
        let mut spread = [[[[0.0_f64; LANES]; 4]; WAVE_DRIFT_DOF]; 2];
        let mut trig = [[[0.0; CHUNK]; 2]; 3];
        let mut offsets = [[0.0; CHUNK]; 2];
        let ones = [1.0; CHUNK];
        let mut roots = [[0.0; CHUNK]; 2];
        let mut squares = [0.0; CHUNK];
        let mut m0 = 0;
        while m0 < n {
            let width = CHUNK.min(n - m0);
            {
                let [sin, cos] = &mut trig[0];
                self.sin_cos_block::<SIMD>(m0..m0 + width, t_s, north_m, east_m, sin, cos);
            }
            let (omega, kx, ky) = (
                &self.omega[m0..m0 + width],
                &self.kx[m0..m0 + width],
                &self.ky[m0..m0 + width],
            );
            let [plain, once, twice] = &mut trig;
            for l in 0..width {
                let phase_rate = omega[l] - (kx[l] * vn + ky[l] * ve);
                once[0][l] = phase_rate * plain[0][l];
                once[1][l] = phase_rate * plain[1][l];
                twice[0][l] = phase_rate * once[0][l];
                twice[1][l] = phase_rate * once[1][l];
                if with_spread {
                    offsets[0][l] = phase_rate - centre;
                    offsets[1][l] = offsets[0][l] * offsets[0][l];
                }
            }
            for d in 0..WAVE_DRIFT_DOF {
                let has = parts_present(live, d);
                if !has[0] && !has[1] {
                    continue;
                }
                let [plus, minus] = &mut roots;
                signed_roots(live, d * n + m0, &mut plus[..width], &mut minus[..width]);
                for sign in 0..2 {
                    if has[sign] {
                        let part = &roots[sign][..width];
                        for (order, [sin, cos]) in trig.iter().enumerate() {
                            accumulate_block::<SIMD>(part, cos, sin, &mut acc[order][d], sign);
                        }
                        if with_spread {
                            for (square, p) in squares.iter_mut().zip(part) {
                                *square = p * p;
                            }
                            let squares = &squares[..width];
                            let [offset, offset_squared] = &offsets;
                            accumulate_block::<SIMD>(
                                squares,
                                &ones,
                                offset,
                                &mut spread[0][d],
                                sign,
                            );
                            accumulate_block::<SIMD>(
                                squares,
                                offset_squared,
                                offset,
                                &mut spread[1][d],
                                sign,
                            );
                        }
                    }
                }
            }
            m0 += width;
        }
        let mut loads = NodeLoads {
            value: combine(&acc[0]),
            ..NodeLoads::default()
        };
        let mut widest: f64 = 0.0;
        for d in 0..WAVE_DRIFT_DOF {
            let sums = |order: usize| acc[order][d].map(|lanes| lanes.iter().sum::<f64>());
            // Per part (T⁺, T⁻) the phasor P = C + iS, Ṗ = (−S₁, C₁), P̈ = (−C₂, −S₂) with
            // Cₙ = Σ p ϑ̇ⁿ cos ϑ, Sₙ = Σ p ϑ̇ⁿ sin ϑ; F = |P⁺|² − |P⁻|².
            let ([pc, mc, ps, ms], [pc1, mc1, ps1, ms1], [pc2, mc2, ps2, ms2]) =
                (sums(0), sums(1), sums(2));
            let rate = |c: f64, s: f64, c1: f64, s1: f64| 2.0 * (s * c1 - c * s1);
            let curvature = |c: f64, s: f64, c1: f64, s1: f64, c2: f64, s2: f64| {
                2.0 * (c1 * c1 + s1 * s1 - c * c2 - s * s2)
            };
            loads.rate[d] = rate(pc, ps, pc1, ps1) - rate(mc, ms, mc1, ms1);
            loads.curvature[d] =
                curvature(pc, ps, pc1, ps1, pc2, ps2) - curvature(mc, ms, mc1, ms1, mc2, ms2);
            if with_spread {
                // The energy-weighted spread σ² of the encounter frequencies (weights p², the
                // components' shares of the mean load), both parts together; two independent
                // components then differ by √2·σ in RMS.
                let [weight_plus, weight_minus, first_plus, first_minus] =
                    spread[0][d].map(|lanes| lanes.iter().sum::<f64>());
                let [second_plus, second_minus, _, _] =
                    spread[1][d].map(|lanes| lanes.iter().sum::<f64>());
                let weight = weight_plus + weight_minus;
                if weight > 0.0 || weight.is_nan() {
                    let mean = (first_plus + first_minus) / weight;
                    let variance = ((second_plus + second_minus) / weight - mean * mean).max(0.0);
                    let rms_difference = (2.0 * variance).sqrt();
                    // NaN (a diverged state) wins, so that the step falls back to evaluations.
                    widest = if rms_difference.is_nan() || widest.is_nan() {
                        f64::NAN
                    } else {
                        widest.max(rms_difference)
                    };
                }
            }
        }
        loads.rms_difference_rate_rad_s = widest;
        loads
    }

    /// The mode actually used (FullQtf falls back to Newman without a QTF).
    pub fn mode(&self) -> WaveDriftMode {
        self.mode
    }

    /// Number of wave components.
    pub fn component_count(&self) -> usize {
        self.amplitude.len()
    }

    /// Interpolation corners: four (slot index, weight) pairs in ship heading and speed.
    fn corners(&self, heading_rad: f64, speed_mps: f64) -> [(usize, f64); 4] {
        let step = HEADING_STEP_DEG.to_radians();
        let x = heading_rad.rem_euclid(2.0 * PI) / step;
        let k0 = (x.floor() as usize).min(self.heading_count - 1);
        let wk = (x - k0 as f64).clamp(0.0, 1.0);
        let k1 = (k0 + 1) % self.heading_count;
        let speeds = &self.speeds_mps;
        let (s0, ws) = bracket(speeds, speed_mps);
        let s1 = (s0 + 1).min(speeds.len() - 1);
        let slot = |s: usize, k: usize| s * self.heading_count + k;
        [
            (slot(s0, k0), (1.0 - ws) * (1.0 - wk)),
            (slot(s0, k1), (1.0 - ws) * wk),
            (slot(s1, k0), ws * (1.0 - wk)),
            (slot(s1, k1), ws * wk),
        ]
    }

    /// The interpolation corners of (`heading_rad`, `speed_mps`) that carry weight: their slots
    /// (computed on first use) and weights, the first `count` of the array.
    fn live_corners(&self, heading_rad: f64, speed_mps: f64) -> ([(&Slot, f64); 4], usize) {
        let corners = self.corners(heading_rad, speed_mps);
        let mut live: [(&Slot, f64); 4] = [(self.slot(corners[0].0), corners[0].1); 4];
        let mut count = 0;
        for &(slot, w) in &corners {
            if w != 0.0 {
                live[count] = (self.slot(slot), w);
                count += 1;
            }
        }
        (live, count)
    }

    /// The coefficients of every component at heading-grid point `slot` (computed once).
    fn slot(&self, slot: usize) -> &Slot {
        self.slots[slot].get_or_init(|| {
            let n = self.amplitude.len();
            let speed = self.speeds_mps[slot / self.heading_count];
            let psi = (slot % self.heading_count) as f64 * HEADING_STEP_DEG.to_radians();
            let mut values = vec![0.0; WAVE_DRIFT_DOF * n];
            for m in 0..n {
                let t = self.table.coefficients(
                    self.omega[m],
                    wrap_angle(self.direction[m] - psi),
                    speed,
                );
                let a = self.amplitude[m];
                for d in 0..WAVE_DRIFT_DOF {
                    values[d * n + m] = a * a * t[d];
                }
            }
            let mut nonzero = [[false; 2]; WAVE_DRIFT_DOF];
            for (d, [positive, negative]) in nonzero.iter_mut().enumerate() {
                let part = &values[d * n..(d + 1) * n];
                *positive = part.iter().any(|&v| v > 0.0);
                *negative = part.iter().any(|&v| v < 0.0);
            }
            Slot {
                values: values.into_boxed_slice(),
                nonzero,
            }
        })
    }

    /// Phase ϑ_m = ω_m t − k_m (x₀ cos θ_m + y₀ sin θ_m) + φ_m of component `m` at the ship.
    #[inline(always)]
    fn phase_at(&self, m: usize, t_s: f64, north_m: f64, east_m: f64) -> f64 {
        self.omega[m] * t_s - (self.kx[m] * north_m + self.ky[m] * east_m) + self.phase[m]
    }

    /// Loads per DOF (X, Y, K, N) at time `t_s`, position, heading and the speed `speed_mps` at
    /// which the drift table is read (the force model passes [`table_speed_mps`]: the forward
    /// component u, 0 when u ≤ 0).
    pub fn loads_at(
        &self,
        t_s: f64,
        north_m: f64,
        east_m: f64,
        heading_rad: f64,
        speed_mps: f64,
    ) -> [f64; WAVE_DRIFT_DOF] {
        let n = self.amplitude.len();
        if n == 0 {
            return [0.0; WAVE_DRIFT_DOF];
        }
        if let (WaveDriftMode::FullQtf, Some(q)) = (self.mode, &self.qtf) {
            return self.full_qtf(q, t_s, north_m, east_m, heading_rad);
        }
        if self.mode == WaveDriftMode::Newman {
            let nodes = self.nodes.borrow();
            if nodes.covers(t_s) {
                return nodes.at(t_s);
            }
            drop(nodes);
            let held = self.held.borrow();
            if held.active {
                #[cfg(target_arch = "x86_64")]
                {
                    if crate::math::vector_kernels_available() {
                        // SAFETY: the CPU supports AVX2 and FMA, checked just above.
                        return unsafe { self.newman_held_avx2(&held, t_s, north_m, east_m) };
                    }
                }
                return self.newman_held(&held, t_s, north_m, east_m);
            }
        }
        let (live, count) = self.live_corners(heading_rad, speed_mps);
        let live = &live[..count];
        let mut out = [0.0; WAVE_DRIFT_DOF];
        if self.mode == WaveDriftMode::Mean {
            for (d, slot_out) in out.iter_mut().enumerate() {
                let mut lanes = [0.0; LANES];
                for (m, lane) in (0..n).zip((0..LANES).cycle()) {
                    let v: f64 = live.iter().map(|(c, w)| w * c.values[d * n + m]).sum();
                    lanes[lane] += v;
                }
                *slot_out = lanes.iter().sum();
            }
            return out;
        }
        #[cfg(target_arch = "x86_64")]
        {
            if crate::math::vector_kernels_available() {
                // SAFETY: the CPU supports AVX2 and FMA, checked just above.
                return unsafe { self.newman_avx2(live, t_s, north_m, east_m) };
            }
        }
        self.newman::<false>(live, t_s, north_m, east_m)
    }

    /// The Newman kernel compiled for AVX2 and FMA. The vector code performs the same IEEE
    /// operations in the same order as the portable one (whose `mul_add` is the same fused
    /// multiply-add), so results are bit-identical.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn newman_avx2(
        &self,
        live: &[(&Slot, f64)],
        t_s: f64,
        north_m: f64,
        east_m: f64,
    ) -> [f64; WAVE_DRIFT_DOF] {
        self.newman::<true>(live, t_s, north_m, east_m)
    }

    /// sin ϑ_m and cos ϑ_m of the components `range` (at most CHUNK) into the first
    /// `range.len()` entries of `sin` and `cos`: [`WaveDrift::phase_at`] on slices, which
    /// without per-element bounds checks vectorises.
    #[inline(always)]
    fn block_sin_cos(
        &self,
        range: std::ops::Range<usize>,
        t_s: f64,
        north_m: f64,
        east_m: f64,
        sin: &mut [f64; CHUNK],
        cos: &mut [f64; CHUNK],
    ) {
        let width = range.len();
        let (omega, phase) = (&self.omega[range.clone()], &self.phase[range.clone()]);
        let (kx, ky) = (&self.kx[range.clone()], &self.ky[range]);
        for l in 0..width {
            let theta = omega[l] * t_s - (kx[l] * north_m + ky[l] * east_m) + phase[l];
            (sin[l], cos[l]) = fast_sin_cos(theta);
        }
    }

    /// [`WaveDrift::block_sin_cos`], by explicit AVX2 vectors when `SIMD` (which only the
    /// AVX2 builds of the kernels pass, on a CPU that has it).
    #[inline(always)]
    fn sin_cos_block<const SIMD: bool>(
        &self,
        range: std::ops::Range<usize>,
        t_s: f64,
        north_m: f64,
        east_m: f64,
        sin: &mut [f64; CHUNK],
        cos: &mut [f64; CHUNK],
    ) {
        #[cfg(target_arch = "x86_64")]
        if SIMD {
            // SAFETY: `SIMD` is true only in the AVX2 builds, called where the CPU has AVX2 and FMA.
            unsafe { self.block_sin_cos_vector(range, t_s, north_m, east_m, sin, cos) };
            return;
        }
        self.block_sin_cos(range, t_s, north_m, east_m, sin, cos);
    }

    /// [`WaveDrift::block_sin_cos`] in the widest vectors the CPU has: AVX-512 (eight
    /// components per instruction) where it has AVX-512F, else AVX2. The sines and cosines are
    /// bit-identical either way; the wider vectors halve the instructions of a kernel whose
    /// polynomials are chains of dependent operations, so that more chains are in flight
    /// (held evaluation of 200 components: 0.72× the time on an AMD EPYC with AVX-512).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA ([`crate::math::vector_kernels_available`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    unsafe fn block_sin_cos_vector(
        &self,
        range: std::ops::Range<usize>,
        t_s: f64,
        north_m: f64,
        east_m: f64,
        sin: &mut [f64; CHUNK],
        cos: &mut [f64; CHUNK],
    ) {
        // SAFETY: AVX-512F checked here, AVX2 and FMA guaranteed by the caller.
        unsafe {
            if crate::math::wide_vector_kernels_available() {
                self.block_sin_cos_avx512(range, t_s, north_m, east_m, sin, cos);
            } else {
                self.block_sin_cos_avx2(range, t_s, north_m, east_m, sin, cos);
            }
        }
    }

    /// [`WaveDrift::block_sin_cos`] in AVX2 vectors, two in flight per iteration (the sine
    /// and cosine polynomials are chains of dependent operations whose latency a second
    /// independent vector hides): per component the same operations, so bit-identical.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA ([`crate::math::vector_kernels_available`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn block_sin_cos_avx2(
        &self,
        range: std::ops::Range<usize>,
        t_s: f64,
        north_m: f64,
        east_m: f64,
        sin: &mut [f64; CHUNK],
        cos: &mut [f64; CHUNK],
    ) {
        block_sin_cos_in_vectors!(
            self, range, t_s, north_m, east_m, sin, cos;
            4, fast_sin_cos_avx2, _mm256_setzero_pd, _mm256_set1_pd, _mm256_loadu_pd,
            _mm256_storeu_pd, _mm256_mul_pd, _mm256_add_pd, _mm256_sub_pd
        );
    }

    /// [`WaveDrift::block_sin_cos_avx2`] in AVX-512 vectors of eight components, two in flight
    /// per iteration: per component the same operations, so bit-identical.
    ///
    /// # Safety
    /// The CPU must support AVX-512F, AVX2 and FMA
    /// ([`crate::math::wide_vector_kernels_available`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    unsafe fn block_sin_cos_avx512(
        &self,
        range: std::ops::Range<usize>,
        t_s: f64,
        north_m: f64,
        east_m: f64,
        sin: &mut [f64; CHUNK],
        cos: &mut [f64; CHUNK],
    ) {
        block_sin_cos_in_vectors!(
            self, range, t_s, north_m, east_m, sin, cos;
            8, crate::math::fast_sin_cos_avx512, _mm512_setzero_pd, _mm512_set1_pd,
            _mm512_loadu_pd, _mm512_storeu_pd, _mm512_mul_pd, _mm512_add_pd, _mm512_sub_pd
        );
    }

    /// Newman's approximation in Standing's form: per dof the sums Σ a√T± cos ϑ and
    /// Σ a√T± sin ϑ, where a²T is first interpolated between the grid corners and the signed
    /// root taken after. (Interpolating a√T± instead gives (Σ w √T)² ≤ Σ w T by Jensen's
    /// inequality, a mean biased low between grid points, and where T changes sign within a
    /// cell it cancels T⁺ against T⁻ and can halve the load.) Components are processed in
    /// blocks of CHUNK with simple array loops (which the compiler vectorises) and summed in
    /// LANES fixed partial sums: a fixed order, so the result is deterministic.
    #[inline(always)]
    fn newman<const SIMD: bool>(
        &self,
        live: &[(&Slot, f64)],
        t_s: f64,
        north_m: f64,
        east_m: f64,
    ) -> [f64; WAVE_DRIFT_DOF] {
        let n = self.amplitude.len();
        let mut acc = [[[0.0_f64; LANES]; 4]; WAVE_DRIFT_DOF];
        let mut cos = [0.0; CHUNK];
        let mut sin = [0.0; CHUNK];
        let mut roots = [[0.0; CHUNK]; 2];
        let mut m0 = 0;
        while m0 < n {
            let width = CHUNK.min(n - m0);
            self.sin_cos_block::<SIMD>(m0..m0 + width, t_s, north_m, east_m, &mut sin, &mut cos);
            for (d, acc_d) in acc.iter_mut().enumerate() {
                let has = parts_present(live, d);
                if !has[0] && !has[1] {
                    continue;
                }
                let [plus, minus] = &mut roots;
                signed_roots(live, d * n + m0, &mut plus[..width], &mut minus[..width]);
                for sign in 0..2 {
                    if has[sign] {
                        accumulate_block::<SIMD>(&roots[sign][..width], &cos, &sin, acc_d, sign);
                    }
                }
            }
            m0 += width;
        }
        combine(&acc)
    }

    /// The Newman kernel on held roots in AVX2 and FMA, with one pass over a block's sines and
    /// cosines for the sums of every dof that has a load and both of its parts: up to twelve
    /// independent chains of fused multiply-adds in flight together, where the portable
    /// kernel's one pass per dof and part waits on the latency of two. (Forming the sines and
    /// cosines in the same pass, without storing them, was slower: the sums' registers and the
    /// polynomial's do not fit together.)
    ///
    /// Bit-identical to [`WaveDrift::newman_held`]: per lane the same fused multiply-adds in
    /// the same order, and per block the same remainder and lane sums ([`finish_lanes`]). A
    /// part that no corner has (which the portable kernel skips) has roots exactly 0 (the
    /// corner weights lie in [0, 1], so no interpolated a²T takes that sign), whose sums stay
    /// +0, and +0 changes neither the lane sums nor [`combine`].
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn newman_held_avx2(
        &self,
        held: &HeldRoots,
        t_s: f64,
        north_m: f64,
        east_m: f64,
    ) -> [f64; WAVE_DRIFT_DOF] {
        let mut dofs = [0; WAVE_DRIFT_DOF];
        let mut count = 0;
        for d in 0..WAVE_DRIFT_DOF {
            if held.has[d] != [false, false] {
                dofs[count] = d;
                count += 1;
            }
        }
        // SAFETY (all arms): the CPU supports AVX2 and FMA, as this function requires.
        unsafe {
            match count {
                0 => [0.0; WAVE_DRIFT_DOF],
                1 => self.newman_held_fused::<1>(held, &dofs, t_s, north_m, east_m),
                2 => self.newman_held_fused::<2>(held, &dofs, t_s, north_m, east_m),
                3 => self.newman_held_fused::<3>(held, &dofs, t_s, north_m, east_m),
                _ => self.newman_held_fused::<4>(held, &dofs, t_s, north_m, east_m),
            }
        }
    }

    /// [`WaveDrift::newman_held_avx2`] for the first `D` of `dofs`, the dofs with a load.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA ([`crate::math::vector_kernels_available`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    unsafe fn newman_held_fused<const D: usize>(
        &self,
        held: &HeldRoots,
        dofs: &[usize; WAVE_DRIFT_DOF],
        t_s: f64,
        north_m: f64,
        east_m: f64,
    ) -> [f64; WAVE_DRIFT_DOF] {
        use std::arch::x86_64::*;
        let n = self.amplitude.len();
        let roots = &held.roots[..];
        assert!(roots.len() >= WAVE_DRIFT_DOF * 2 * n);
        let mut acc = [[[0.0_f64; LANES]; 4]; WAVE_DRIFT_DOF];
        let mut cos = [0.0; CHUNK];
        let mut sin = [0.0; CHUNK];
        let mut m0 = 0;
        while m0 < n {
            let width = CHUNK.min(n - m0);
            let full = width / LANES * LANES;
            // `[dof][sign]` lane sums of root·cos ϑ and root·sin ϑ over the block's vectors.
            let mut sums_cos = [[_mm256_setzero_pd(); 2]; D];
            let mut sums_sin = [[_mm256_setzero_pd(); 2]; D];
            // SAFETY: the CPU supports AVX2 and FMA, as this function requires.
            unsafe {
                self.block_sin_cos_vector(m0..m0 + width, t_s, north_m, east_m, &mut sin, &mut cos)
            };
            let mut l = 0;
            // SAFETY: every vector loaded covers components m0 + l .. m0 + l + 4 ≤ m0 + full ≤ n,
            // within the component slices (length n) and, at offset (2d + sign)·n with
            // d < WAVE_DRIFT_DOF, within `roots` (length ≥ WAVE_DRIFT_DOF·2·n, asserted above).
            unsafe {
                while l < full {
                    let m = m0 + l;
                    let c = _mm256_loadu_pd(cos.as_ptr().add(l));
                    let s = _mm256_loadu_pd(sin.as_ptr().add(l));
                    for k in 0..D {
                        for sign in 0..2 {
                            let p =
                                _mm256_loadu_pd(roots.as_ptr().add((2 * dofs[k] + sign) * n + m));
                            sums_cos[k][sign] = _mm256_fmadd_pd(p, c, sums_cos[k][sign]);
                            sums_sin[k][sign] = _mm256_fmadd_pd(p, s, sums_sin[k][sign]);
                        }
                    }
                    l += LANES;
                }
            }
            for k in 0..D {
                let d = dofs[k];
                for sign in 0..2 {
                    let (mut lane_cos, mut lane_sin) = ([0.0; LANES], [0.0; LANES]);
                    // SAFETY: the arrays hold LANES = 4 f64.
                    unsafe {
                        _mm256_storeu_pd(lane_cos.as_mut_ptr(), sums_cos[k][sign]);
                        _mm256_storeu_pd(lane_sin.as_mut_ptr(), sums_sin[k][sign]);
                    }
                    let start = (2 * d + sign) * n + m0;
                    finish_lanes(
                        &roots[start..start + width],
                        &cos,
                        &sin,
                        full,
                        (lane_cos, lane_sin),
                        &mut acc[d],
                        sign,
                    );
                }
            }
            m0 += width;
        }
        combine(&acc)
    }

    /// [`WaveDrift::newman`] with the roots of [`WaveDrift::hold_drift_coefficients`]: the same
    /// sums in the same order, so at the held heading and speed the result is bit-identical.
    /// Portable: on a CPU with AVX2 and FMA, [`WaveDrift::newman_held_avx2`] forms the same sums.
    fn newman_held(
        &self,
        held: &HeldRoots,
        t_s: f64,
        north_m: f64,
        east_m: f64,
    ) -> [f64; WAVE_DRIFT_DOF] {
        let n = self.amplitude.len();
        let mut acc = [[[0.0_f64; LANES]; 4]; WAVE_DRIFT_DOF];
        let mut cos = [0.0; CHUNK];
        let mut sin = [0.0; CHUNK];
        let mut m0 = 0;
        while m0 < n {
            let width = CHUNK.min(n - m0);
            self.block_sin_cos(m0..m0 + width, t_s, north_m, east_m, &mut sin, &mut cos);
            for (d, acc_d) in acc.iter_mut().enumerate() {
                for sign in 0..2 {
                    if held.has[d][sign] {
                        let start = (2 * d + sign) * n + m0;
                        accumulate(&held.roots[start..start + width], &cos, &sin, acc_d, sign);
                    }
                }
            }
            m0 += width;
        }
        combine(&acc)
    }

    fn full_qtf(
        &self,
        q: &QtfSums,
        t_s: f64,
        north_m: f64,
        east_m: f64,
        heading_rad: f64,
    ) -> [f64; WAVE_DRIFT_DOF] {
        let n = self.amplitude.len();
        let phasors: Vec<(f64, f64)> = (0..n)
            .map(|m| {
                let (s, c) = fast_sin_cos(self.phase_at(m, t_s, north_m, east_m));
                (c, s)
            })
            .collect();
        let beta = wrap_angle(q.direction_to_rad - heading_rad);
        let (h0, h1, w) = super::wave_drift::heading_bracket(&q.headings_rad, beta);
        let mut out = [0.0; WAVE_DRIFT_DOF];
        for (h, weight) in [(h0, 1.0 - w), (h1, w)] {
            if weight == 0.0 {
                continue;
            }
            let slice = &q.matrices[h * n * n..(h + 1) * n * n];
            for (&(ci, si), row) in phasors.iter().zip(slice.chunks_exact(n)) {
                for (&(cj, sj), t) in phasors.iter().zip(row) {
                    // e^{i(ϑ_i − ϑ_j)} = (ci + i si)(cj − i sj)
                    let re = ci * cj + si * sj;
                    let im = si * cj - ci * sj;
                    for d in 0..WAVE_DRIFT_DOF {
                        out[d] += weight * (t[d][0] * re - t[d][1] * im);
                    }
                }
            }
        }
        out
    }
}

/// The held roots of [`WaveDrift::hold_drift_coefficients`] for the `n` components at the
/// `live` corners.
#[inline(always)]
fn hold_roots(live: &[(&Slot, f64)], n: usize, held: &mut HeldRoots) {
    held.roots.resize(WAVE_DRIFT_DOF * 2 * n, 0.0);
    for d in 0..WAVE_DRIFT_DOF {
        held.has[d] = parts_present(live, d);
        // A dof with no load at any corner (roll, without roll drift data) is never read.
        if held.has[d] == [false, false] {
            continue;
        }
        let (plus, minus) = held.roots[2 * d * n..2 * (d + 1) * n].split_at_mut(n);
        let mut m0 = 0;
        while m0 < n {
            let width = CHUNK.min(n - m0);
            let range = m0..m0 + width;
            signed_roots(
                live,
                d * n + m0,
                &mut plus[range.clone()],
                &mut minus[range],
            );
            m0 += width;
        }
    }
    held.active = true;
}

/// [`hold_roots`] compiled for AVX2: four square roots per instruction instead of two. Rust
/// does not contract `a * b + c` into a fused multiply-add, so the roots are bit-identical to
/// the portable build's.
///
/// # Safety
/// The CPU must support AVX2 and FMA ([`crate::math::vector_kernels_available`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn hold_roots_avx2(live: &[(&Slot, f64)], n: usize, held: &mut HeldRoots) {
    hold_roots(live, n, held);
}

/// Per part of dof `d` (T⁺, T⁻) whether any of the `live` corners has a component with it:
/// the Newman sums of a part that none has are skipped.
#[inline(always)]
fn parts_present(live: &[(&Slot, f64)], d: usize) -> [bool; 2] {
    [0, 1].map(|sign| live.iter().any(|(slot, _)| slot.nonzero[d][sign]))
}

/// The interpolated a²T of components `base..base + plus.len()` of one dof (a slot's values
/// are `[dof][component]`), then a√T⁺ into `plus` and a√T⁻ into `minus`.
#[inline(always)]
fn signed_roots(live: &[(&Slot, f64)], base: usize, plus: &mut [f64], minus: &mut [f64]) {
    let width = plus.len();
    let mut part = [0.0; CHUNK];
    for (slot, weight) in live {
        for (p, c) in part[..width]
            .iter_mut()
            .zip(&slot.values[base..base + width])
        {
            *p += weight * c;
        }
    }
    for ((v, p), m) in part[..width]
        .iter()
        .zip(plus.iter_mut())
        .zip(minus.iter_mut())
    {
        // A NaN (a diverged state) goes to both parts and so reaches the result.
        let root = v.abs().sqrt();
        *p = if *v < 0.0 { 0.0 } else { root };
        *m = if *v > 0.0 { 0.0 } else { root };
    }
}

/// Adds Σ root·cos ϑ and Σ root·sin ϑ of one block to the accumulators of part `sign` (0: T⁺,
/// 1: T⁻) of one dof: register accumulators over whole LANES-blocks (vectorised), then the
/// remainder into the first lanes.
#[inline(always)]
fn accumulate(
    part: &[f64],
    cos: &[f64; CHUNK],
    sin: &[f64; CHUNK],
    acc_d: &mut [[f64; LANES]; 4],
    sign: usize,
) {
    let width = part.len();
    let mut lane_cos = [0.0; LANES];
    let mut lane_sin = [0.0; LANES];
    let full = width / LANES * LANES;
    for ((p, c), s) in part[..full]
        .chunks_exact(LANES)
        .zip(cos[..full].chunks_exact(LANES))
        .zip(sin[..full].chunks_exact(LANES))
    {
        for l in 0..LANES {
            lane_cos[l] = p[l].mul_add(c[l], lane_cos[l]);
            lane_sin[l] = p[l].mul_add(s[l], lane_sin[l]);
        }
    }
    finish_lanes(part, cos, sin, full, (lane_cos, lane_sin), acc_d, sign);
}

/// The end of [`accumulate`] (portable and AVX2): components `full..` of the block (fewer than
/// LANES) into the first lanes, then the lane sums into part `sign`'s accumulators.
#[inline(always)]
fn finish_lanes(
    part: &[f64],
    cos: &[f64; CHUNK],
    sin: &[f64; CHUNK],
    full: usize,
    (mut lane_cos, mut lane_sin): ([f64; LANES], [f64; LANES]),
    acc_d: &mut [[f64; LANES]; 4],
    sign: usize,
) {
    for l in full..part.len() {
        lane_cos[l - full] = part[l].mul_add(cos[l], lane_cos[l - full]);
        lane_sin[l - full] = part[l].mul_add(sin[l], lane_sin[l - full]);
    }
    for l in 0..LANES {
        acc_d[sign][l] += lane_cos[l];
        acc_d[2 + sign][l] += lane_sin[l];
    }
}

/// [`accumulate`], by explicit AVX2 vectors when `SIMD` (see [`WaveDrift::sin_cos_block`]).
#[inline(always)]
fn accumulate_block<const SIMD: bool>(
    part: &[f64],
    cos: &[f64; CHUNK],
    sin: &[f64; CHUNK],
    acc_d: &mut [[f64; LANES]; 4],
    sign: usize,
) {
    #[cfg(target_arch = "x86_64")]
    if SIMD {
        // SAFETY: `SIMD` is true only in the AVX2 builds, called where the CPU has AVX2 and FMA.
        unsafe { accumulate_avx2(part, cos, sin, acc_d, sign) };
        return;
    }
    accumulate(part, cos, sin, acc_d, sign);
}

/// [`accumulate`] with its LANES partial sums in one AVX2 vector: the same fused
/// multiply-adds in the same order per lane, so bit-identical.
///
/// # Safety
/// The CPU must support AVX2 and FMA ([`crate::math::vector_kernels_available`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn accumulate_avx2(
    part: &[f64],
    cos: &[f64; CHUNK],
    sin: &[f64; CHUNK],
    acc_d: &mut [[f64; LANES]; 4],
    sign: usize,
) {
    use std::arch::x86_64::*;
    const { assert!(LANES == 4, "one AVX2 vector holds the LANES partial sums") };
    let width = part.len().min(CHUNK);
    let full = width / LANES * LANES;
    let mut lane_cos = _mm256_setzero_pd();
    let mut lane_sin = _mm256_setzero_pd();
    let mut l = 0;
    let (mut sums_cos, mut sums_sin) = ([0.0; LANES], [0.0; LANES]);
    // SAFETY: l + 4 ≤ full ≤ width ≤ the lengths of `part`, `cos` and `sin`; the arrays hold
    // LANES = 4 f64.
    unsafe {
        while l < full {
            let p = _mm256_loadu_pd(part.as_ptr().add(l));
            let c = _mm256_loadu_pd(cos.as_ptr().add(l));
            let s = _mm256_loadu_pd(sin.as_ptr().add(l));
            lane_cos = _mm256_fmadd_pd(p, c, lane_cos);
            lane_sin = _mm256_fmadd_pd(p, s, lane_sin);
            l += LANES;
        }
        _mm256_storeu_pd(sums_cos.as_mut_ptr(), lane_cos);
        _mm256_storeu_pd(sums_sin.as_mut_ptr(), lane_sin);
    }
    finish_lanes(
        &part[..width],
        cos,
        sin,
        full,
        (sums_cos, sums_sin),
        acc_d,
        sign,
    );
}

/// The Newman loads |Σ a√T⁺ e^{iϑ}|² − |Σ a√T⁻ e^{iϑ}|² per dof from the lane sums
/// `[cos+, cos−, sin+, sin−]`.
#[inline(always)]
fn combine(acc: &[[[f64; LANES]; 4]; WAVE_DRIFT_DOF]) -> [f64; WAVE_DRIFT_DOF] {
    let mut out = [0.0; WAVE_DRIFT_DOF];
    for (slot_out, acc_d) in out.iter_mut().zip(acc) {
        let [pc, mc, ps, ms] = acc_d.map(|lanes| lanes.iter().sum::<f64>());
        *slot_out = pc * pc + ps * ps - mc * mc - ms * ms;
    }
    out
}

/// The largest phase, Ω·Δ [rad], that the RMS difference frequency Ω of the loads turns
/// between two nodes of [`DriftCoefficientUpdate::InterpolatedInTime`]: the quintic Hermite
/// error (ΩΔ)⁶/46080 of that frequency is then 1e-3 (see [`WaveDrift::hold_drift_nodes`] for
/// the measured error of the whole load, which the faster pairs dominate).
const NODE_PHASE_SPAN_RAD: f64 = 1.9;

/// The most node intervals one step is given; a longer step (beyond about 64 s in a storm)
/// evaluates the loads at every stage.
const MAX_NODE_PIECES: usize = 64;

/// The mean of `values` (0 for none).
fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if count == 0 { 0.0 } else { sum / count as f64 }
}

/// Number of partial sums the component loops keep.
const LANES: usize = 4;

/// Components per block of the Newman loop.
const CHUNK: usize = 64;

/// The speed at which the drift table is read [m/s]: the forward component u of the velocity
/// of O, and 0 (the zero-speed data) when u ≤ 0.
///
/// Why not the speed magnitude U: forward-speed drift data (from a forward-speed panel code,
/// or an empirical formula such as SNNM, Liu & Papanikolaou 2020) are computed for a ship
/// advancing along its own x-axis, where the speed enters through the encounter frequency
/// ω_e = ω − k U cos β_w and the steady flow past the bow. Sideways motion v is no such
/// advance, and motion astern would need data for a reversed hull (stern first) that the
/// tables do not hold. With U, a ship set astern in head seas, or drifting sideways in beam
/// seas, was given the larger added resistance of a ship going ahead at the same speed,
/// which drove it further astern.
///
/// Why the zero-speed data for u ≤ 0 rather than an extrapolation: at small speeds the drift
/// force changes linearly with the velocity, and a body moving with the waves feels less
/// drift than at rest (the wave-drift damping of Wichers & Huijsmans 1984, Offshore Technology Conference, given in
/// closed form by Aranha 1994, J. Fluid Mech. 275, 147–155). So for a ship set astern in head
/// seas the zero-speed value bounds the surge drift from above; it omits that damping, which
/// errs towards more drift, the cautious side for an escape verdict. The ahead-speed
/// dependence is kept for u > 0, read at u (not U), so a drift angle does not raise it.
#[inline]
pub fn table_speed_mps(kinematics: &super::Kinematics) -> f64 {
    table_speed_of_surge_mps(kinematics.u)
}

/// [`table_speed_mps`] of a motion with surge velocity `u_mps` [m/s]: the drift table is read
/// at u alone, so a caller with only the state need not form the speed and drift angle.
#[inline]
pub(crate) fn table_speed_of_surge_mps(u_mps: f64) -> f64 {
    // `max` would turn a NaN u into 0 and hide a diverged state; keep NaN (the table lookup
    // propagates it to the loads, where the divergence check sees it).
    if u_mps > 0.0 || u_mps.is_nan() {
        u_mps
    } else {
        0.0
    }
}

impl ForceModel for WaveDrift {
    fn loads(&self, input: &ForceInput) -> Loads {
        let p = &input.pose;
        let f = self.loads_at(
            input.time_s,
            p.north_m,
            p.east_m,
            p.heading_rad,
            table_speed_mps(&input.kinematics),
        );
        Loads {
            surge_n: f[0],
            sway_n: f[1],
            roll_nm: f[2],
            yaw_nm: f[3],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> WaveDriftTable {
        // T_X = −1e4 (ω/0.6)², T_Y = 5e3 sin β, T_N = 2e5 sin 2β, zero-speed only.
        let headings: Vec<f64> = (-17..=18).map(|k| (k as f64 * 10.0).to_radians()).collect();
        let omegas: Vec<f64> = (1..=30).map(|k| k as f64 * 0.1).collect();
        let mut values = vec![];
        for &b in &headings {
            for &w in &omegas {
                values.push([
                    -1e4 * (w / 0.6f64).powi(2),
                    5e3 * b.sin(),
                    0.0,
                    2e5 * (2.0 * b).sin(),
                ]);
            }
        }
        WaveDriftTable {
            speeds_mps: vec![0.0],
            headings_rad: headings,
            omegas_rad_s: omegas,
            values,
        }
    }

    fn components(n: usize, direction: f64) -> Vec<Component> {
        (0..n)
            .map(|i| {
                let w = 0.4 + 0.01 * i as f64 + 0.003 * ((i * 7919) % 13) as f64 / 13.0;
                Component {
                    omega_rad_s: w,
                    wavenumber_rad_m: w * w / 9.80665,
                    amplitude_m: 0.3 + 0.01 * (i % 5) as f64,
                    direction_to_rad: direction,
                    phase_rad: (i as f64 * 2.399_963).rem_euclid(2.0 * PI),
                }
            })
            .collect()
    }

    /// A drift table with a speed axis: T_X = −1e4 (ω/0.6)² (1 + U/2) (the added resistance in
    /// head seas grows with forward speed), T_Y = 5e3 sin β (1 + U/4), T_K = 0,
    /// T_N = 2e5 sin 2β, at U = 0 and 4 m/s.
    fn table_with_speeds() -> WaveDriftTable {
        let speeds = vec![0.0, 4.0];
        let headings: Vec<f64> = (-17..=18).map(|k| (k as f64 * 10.0).to_radians()).collect();
        let omegas: Vec<f64> = (1..=30).map(|k| k as f64 * 0.1).collect();
        let mut values = vec![];
        for &u in &speeds {
            for &b in &headings {
                for &w in &omegas {
                    values.push([
                        -1e4 * (w / 0.6f64).powi(2) * (1.0 + u / 2.0),
                        5e3 * b.sin() * (1.0 + u / 4.0),
                        0.0,
                        2e5 * (2.0 * b).sin(),
                    ]);
                }
            }
        }
        WaveDriftTable {
            speeds_mps: speeds,
            headings_rad: headings,
            omegas_rad_s: omegas,
            values,
        }
    }

    /// The wave loads through the force-model interface, at O = (0, 0) and heading 0.
    fn loads_for(w: &WaveDrift, t_s: f64, u: f64, v: f64) -> Loads {
        w.loads(&ForceInput {
            time_s: t_s,
            pose: super::super::Pose::default(),
            kinematics: super::super::Kinematics::new(u, v, 0.0, 0.0, 0.0),
            rudder_angle_rad: 0.0,
            propeller: super::super::PropellerOperatingPoint::default(),
        })
    }

    #[test]
    fn astern_and_sideways_motion_use_the_zero_speed_data() {
        // Head seas (waves travelling south, ship heading north). Going astern, or drifting
        // sideways, is no forward speed: the surge force never exceeds its zero-speed value.
        let t = table_with_speeds();
        let comps = components(40, PI);
        for mode in [WaveDriftMode::Mean, WaveDriftMode::Newman] {
            let w = WaveDrift::new(&t, None, &comps, mode);
            for time in [0.0, 17.3, 250.0] {
                let rest = loads_for(&w, time, 0.0, 0.0);
                if mode == WaveDriftMode::Mean {
                    assert!(rest.surge_n < 0.0, "head-sea added resistance {rest:?}");
                }
                for u in [-0.3, -2.0, -6.8] {
                    for v in [-1.0, 0.0, 1.0] {
                        let astern = loads_for(&w, time, u, v);
                        assert!(
                            astern.surge_n.abs() <= rest.surge_n.abs(),
                            "{mode:?} t {time} u {u} v {v}: {} vs {} at rest",
                            astern.surge_n,
                            rest.surge_n
                        );
                    }
                }
                for v in [-3.0, -0.5, 0.5, 3.0] {
                    assert_eq!(loads_for(&w, time, 0.0, v), rest, "{mode:?} sideways v {v}");
                }
                // Ahead with drift: the table speed is the forward component u, not U.
                let oblique = loads_for(&w, time, 3.0, 4.0);
                let forward = w.loads_at(time, 0.0, 0.0, 0.0, 3.0);
                assert_eq!(oblique.surge_n, forward[0], "{mode:?} u 3 v 4");
                assert_eq!(oblique.sway_n, forward[1], "{mode:?} u 3 v 4");
            }
        }
    }

    /// Components on a uniform frequency grid ω_m = 0.4 + 0.02 m, so that over one period
    /// 2π/0.02 s sampled at more than twice the component count the difference-frequency terms
    /// of the Newman sum average to exactly zero; directions spread ±0.3 rad about `direction`.
    fn uniform_components(n: usize, direction: f64) -> Vec<Component> {
        (0..n)
            .map(|i| {
                let w = 0.4 + 0.02 * i as f64;
                Component {
                    omega_rad_s: w,
                    wavenumber_rad_m: w * w / 9.80665,
                    amplitude_m: 0.3 + 0.01 * (i % 5) as f64,
                    direction_to_rad: direction + 0.3 * (i as f64 * 1.7).sin(),
                    phase_rad: (i as f64 * 2.399_963).rem_euclid(2.0 * PI),
                }
            })
            .collect()
    }

    #[test]
    fn newman_time_mean_is_the_mean_mode_between_grid_points() {
        // Between heading-grid points and table speeds the Newman sum must interpolate T, not
        // √T: (Σ w √T)² < Σ w T (Jensen), and near a sign change of T it halves the load.
        let t = table_with_speeds();
        let n = 40;
        let samples = 128;
        let period = 2.0 * PI / 0.02;
        for direction in [PI, 0.0, 2.1] {
            let comps = uniform_components(n, direction);
            let newman = WaveDrift::new(&t, None, &comps, WaveDriftMode::Newman);
            let mean = WaveDrift::new(&t, None, &comps, WaveDriftMode::Mean);
            for psi_deg in [1.0, 31.0, 90.7, 181.0, 299.5] {
                let psi = f64::to_radians(psi_deg);
                for speed in [0.0, 1.0, 2.0, 3.3] {
                    let expected = mean.loads_at(0.0, 0.0, 0.0, psi, speed);
                    let mut got = [0.0; WAVE_DRIFT_DOF];
                    for k in 0..samples {
                        let time = k as f64 * period / samples as f64;
                        let f = newman.loads_at(time, 0.0, 0.0, psi, speed);
                        for d in 0..WAVE_DRIFT_DOF {
                            got[d] += f[d] / samples as f64;
                        }
                    }
                    for d in 0..WAVE_DRIFT_DOF {
                        assert!(
                            (got[d] - expected[d]).abs() <= 5e-3 * expected[d].abs() + 1e-9,
                            "direction {direction} ψ {psi_deg}° U {speed}: dof {d} Newman \
                             mean {} vs mean mode {}",
                            got[d],
                            expected[d]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn a_time_node_is_the_per_evaluation_load_with_its_time_derivatives() {
        // The node's value forms the per-evaluation sums in the same order (bit-identical);
        // its rate and curvature are d/dt and d²/dt² of the loads along a path at constant
        // velocity over ground, heading and speed fixed, checked against central differences
        // of the per-evaluation loads (step 1e-3 s: truncation ~1e-6, rounding ~1e-10 of the
        // scale).
        for t in [table(), table_with_speeds()] {
            let comps = uniform_components(150, 2.1);
            let w = WaveDrift::new(&t, None, &comps, WaveDriftMode::Newman);
            for (psi, speed, vn, ve) in [
                (0.0, 0.0, 0.0, 0.0),
                (0.3, 2.0, 1.9, 0.6),
                (4.0, 3.3, -2.5, 2.2),
            ] {
                let at = |time: f64| {
                    let node = DriftNode {
                        t_s: time,
                        north_m: 120.0 + vn * time,
                        east_m: -45.0 + ve * time,
                        heading_rad: psi,
                        table_speed_mps: speed,
                        north_rate_mps: vn,
                        east_rate_mps: ve,
                    };
                    let free = w.loads_at(time, node.north_m, node.east_m, psi, speed);
                    (node, free)
                };
                let time = 17.3;
                let (node, free) = at(time);
                let loads = w.node(&node, true);
                assert_eq!(loads.value, free);
                let dt = 1e-3;
                let (ahead, behind) = (at(time + dt).1, at(time - dt).1);
                for d in 0..WAVE_DRIFT_DOF {
                    let rate = (ahead[d] - behind[d]) / (2.0 * dt);
                    let curvature = (ahead[d] - 2.0 * free[d] + behind[d]) / (dt * dt);
                    let scale = [free[d], loads.rate[d], loads.curvature[d]]
                        .iter()
                        .fold(1e-300_f64, |m, f| m.max(f.abs()));
                    assert!(
                        (loads.rate[d] - rate).abs() <= 1e-5 * scale,
                        "dof {d}: rate {} against {rate} (ψ {psi})",
                        loads.rate[d]
                    );
                    assert!(
                        (loads.curvature[d] - curvature).abs() <= 1e-5 * scale,
                        "dof {d}: curvature {} against {curvature} (ψ {psi})",
                        loads.curvature[d]
                    );
                }
            }
        }
    }

    #[test]
    fn interpolated_in_time_loads_meet_their_nodes_and_follow_the_loads_between_them() {
        let t = table_with_speeds();
        // Components over 0.4–3.4 rad/s with equal amplitudes: a much wider difference band
        // than a sea's, so the node spacing rule is what keeps the error small.
        let comps = uniform_components(150, 2.1);
        let w = WaveDrift::new(&t, None, &comps, WaveDriftMode::Newman)
            .with_coefficient_update(DriftCoefficientUpdate::InterpolatedInTime);
        let (vn, ve) = (2.0, 0.5);
        let node = |t_s: f64| DriftNode {
            t_s,
            north_m: vn * t_s,
            east_m: ve * t_s,
            heading_rad: 0.3,
            table_speed_mps: 2.0,
            north_rate_mps: vn,
            east_rate_mps: ve,
        };
        let free = |t_s: f64| w.loads_at(t_s, vn * t_s, ve * t_s, 0.3, 2.0);
        let (start_s, end_s) = (100.0, 100.5);
        let expected: Vec<_> = (0..=40)
            .map(|k| free(start_s + 0.5 * k as f64 / 40.0))
            .collect();
        w.hold_drift_nodes(&node(start_s), &node(end_s));
        // The RMS difference rate of these components at 2.06 m/s is 1.5–1.9 rad/s: one node
        // interval for 0.5 s.
        let rms = w.nodes.borrow().nodes[0].rms_difference_rate_rad_s;
        assert!((1.5..1.9).contains(&rms), "{rms}");
        assert_eq!(w.nodes.borrow().pieces(), 1);
        let scale = expected
            .iter()
            .flatten()
            .fold(0.0_f64, |m, f| m.max(f.abs()));
        let mut worst: f64 = 0.0;
        for (k, f) in expected.iter().enumerate() {
            let got = w.loads_at(start_s + 0.5 * k as f64 / 40.0, 0.0, 0.0, 0.3, 2.0);
            for d in 0..WAVE_DRIFT_DOF {
                worst = worst.max((got[d] - f[d]).abs() / scale);
            }
        }
        assert_eq!(w.loads_at(start_s, 0.0, 0.0, 0.3, 2.0), expected[0]);
        // The widest difference frequency here is 3 rad/s plus the Doppler spread 2 k_max |v|,
        // 4.9 rad/s; the quintic Hermite error (ΩΔ)⁶/46080 of a pair at Ω = 3 rad/s and
        // Δ = 0.5 s is 2.5e-4 of its amplitude, and few pairs are that far apart.
        assert!(worst <= 2.5e-4, "worst {worst:e} of the scale");
        // The next step starts from the interpolant's end node, so the loads are continuous.
        let end = w.loads_at(end_s, 0.0, 0.0, 0.3, 2.0);
        w.hold_drift_nodes(&node(end_s), &node(end_s + 1.0));
        assert_eq!(w.loads_at(end_s, 0.0, 0.0, 0.3, 2.0), end);
        // Outside the nodes' interval, and after the release, the loads are evaluated.
        assert_eq!(w.loads_at(120.0, 240.0, 60.0, 0.3, 2.0), free(120.0));
        w.release_drift_coefficients();
        let t_s = end_s + 0.5;
        assert_eq!(w.loads_at(t_s, vn * t_s, ve * t_s, 0.3, 2.0), free(t_s));
        // A longer step gets several nodes, one per 1.9 rad / Ω at most.
        w.hold_drift_nodes(&node(150.0), &node(154.0));
        assert_eq!(w.nodes.borrow().pieces(), 4);
        // A step too long for the node budget evaluates the loads at every stage.
        w.hold_drift_nodes(&node(200.0), &node(400.0));
        assert_eq!(w.loads_at(300.0, 600.0, 150.0, 0.3, 2.0), free(300.0));
    }

    #[test]
    fn held_coefficients_give_the_per_evaluation_loads_at_the_hold_point() {
        // Holding forms the same roots as an evaluation does, and the held kernel forms the
        // same sums in the same order: at the held heading and speed the loads are
        // bit-identical, with and without a speed axis, on and between grid points.
        for t in [table(), table_with_speeds()] {
            let comps = uniform_components(150, 2.1);
            let w = WaveDrift::new(&t, None, &comps, WaveDriftMode::Newman);
            for (psi, speed) in [(0.0, 0.0), (0.3, 2.0), (4.0, 3.3), (1.2, 9.0)] {
                for (time, north, east) in [(0.0, 0.0, 0.0), (17.3, 120.0, -45.0), (3e3, -8e3, 2e3)]
                {
                    let free = w.loads_at(time, north, east, psi, speed);
                    w.hold_drift_coefficients(psi, speed);
                    let held = w.loads_at(time, north, east, psi, speed);
                    w.release_drift_coefficients();
                    assert_eq!(held, free, "ψ {psi} U {speed} t {time}");
                    assert!(free.iter().any(|&f| f != 0.0));
                }
            }
        }
    }

    #[test]
    fn held_coefficients_are_used_until_released() {
        // While held, the heading and speed of an evaluation no longer move the coefficients
        // (the phases do not depend on them); after release they do again.
        let t = table_with_speeds();
        let comps = uniform_components(70, 0.4);
        let w = WaveDrift::new(&t, None, &comps, WaveDriftMode::Newman);
        assert_eq!(w.coefficient_update(), DriftCoefficientUpdate::PerStep);
        let at_hold = w.loads_at(40.0, 5.0, 6.0, 0.5, 1.5);
        let elsewhere = w.loads_at(40.0, 5.0, 6.0, 0.9, 2.5);
        assert_ne!(at_hold, elsewhere);
        w.hold_drift_coefficients(0.5, 1.5);
        assert_eq!(w.loads_at(40.0, 5.0, 6.0, 0.9, 2.5), at_hold);
        w.hold_drift_coefficients(0.9, 2.5);
        assert_eq!(w.loads_at(40.0, 5.0, 6.0, 0.5, 1.5), elsewhere);
        w.release_drift_coefficients();
        assert_eq!(w.loads_at(40.0, 5.0, 6.0, 0.5, 1.5), at_hold);
        // A NaN hold (a diverged state) reaches the loads.
        w.hold_drift_coefficients(0.5, f64::NAN);
        assert!(w.loads_at(40.0, 5.0, 6.0, 0.5, 1.5)[0].is_nan());
        w.release_drift_coefficients();
        // Per evaluation, and in the other modes, a hold changes nothing.
        let per_evaluation = WaveDrift::new(&t, None, &comps, WaveDriftMode::Newman)
            .with_coefficient_update(DriftCoefficientUpdate::PerEvaluation);
        let mean = WaveDrift::new(&t, None, &comps, WaveDriftMode::Mean);
        for m in [&per_evaluation, &mean] {
            let before = m.loads_at(40.0, 5.0, 6.0, 0.9, 2.5);
            m.hold_drift_coefficients(0.5, 1.5);
            assert_eq!(
                m.loads_at(40.0, 5.0, 6.0, 0.9, 2.5),
                before,
                "{:?}",
                m.mode()
            );
        }
    }

    #[test]
    fn avx2_and_portable_newman_kernels_are_bit_identical() {
        // Determinism across CPUs: the AVX2 build of the kernels (taken by `loads_at` where
        // the CPU has it) performs the same IEEE operations in the same order as the portable
        // build called here directly, so results do not depend on the instruction set.
        let t = table_with_speeds();
        // 203 components: three full blocks of CHUNK and a remainder that is not a multiple
        // of LANES.
        let comps = components(203, 1.0);
        let w = WaveDrift::new(&t, None, &comps, WaveDriftMode::Newman);
        for (psi, speed) in [(0.3, 2.0), (5.9, 0.7)] {
            let corners = w.corners(psi, speed);
            let live: Vec<(&Slot, f64)> = corners
                .iter()
                .filter(|(_, weight)| *weight != 0.0)
                .map(|&(slot, weight)| (w.slot(slot), weight))
                .collect();
            for (time, north, east) in [(0.0, 0.0, 0.0), (1234.5, -300.0, 77.0)] {
                let portable = w.newman::<false>(&live, time, north, east);
                assert_eq!(w.loads_at(time, north, east, psi, speed), portable);
                w.hold_drift_coefficients(psi, speed);
                let node = DriftNode {
                    t_s: time,
                    north_m: north,
                    east_m: east,
                    heading_rad: psi,
                    table_speed_mps: speed,
                    north_rate_mps: 1.5,
                    east_rate_mps: -0.4,
                };
                let node_portable = w.newman_node::<false>(&live, &node, true);
                assert_eq!(w.node(&node, true), node_portable);
                assert_eq!(node_portable.value, portable);
                let held_portable = w.newman_held(&w.held.borrow(), time, north, east);
                assert_eq!(held_portable, portable);
                assert_eq!(w.loads_at(time, north, east, psi, speed), portable);
                w.release_drift_coefficients();
            }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_vector_sines_and_cosines_of_the_phases_are_the_portable_ones_bit_for_bit() {
        // Each vector build of the block (AVX2, and AVX-512 where the CPU has it) against the
        // portable one, on blocks whose widths leave every kind of remainder (8-wide, 4-wide,
        // scalar) and at phases of an hour into a storm.
        if !crate::math::vector_kernels_available() {
            eprintln!("skipped: this CPU has no AVX2 and FMA");
            return;
        }
        let t = table_with_speeds();
        let comps = components(203, 1.0);
        let w = WaveDrift::new(&t, None, &comps, WaveDriftMode::Newman);
        type Block = unsafe fn(
            &WaveDrift,
            std::ops::Range<usize>,
            f64,
            f64,
            f64,
            &mut [f64; CHUNK],
            &mut [f64; CHUNK],
        );
        let mut kernels: Vec<Block> = vec![WaveDrift::block_sin_cos_avx2];
        if crate::math::wide_vector_kernels_available() {
            kernels.push(WaveDrift::block_sin_cos_avx512);
        } else {
            eprintln!("AVX-512 part skipped: this CPU has no AVX-512F");
        }
        let bits = |a: &[f64; CHUNK]| a.map(f64::to_bits);
        for range in [0..CHUNK, CHUNK..2 * CHUNK - 1, 150..203, 190..203, 200..203] {
            for (time, north, east) in [(0.0, 0.0, 0.0), (3599.7, -2300.0, 770.5)] {
                let mut want = ([0.0; CHUNK], [0.0; CHUNK]);
                w.block_sin_cos(range.clone(), time, north, east, &mut want.0, &mut want.1);
                for kernel in &kernels {
                    let mut got = ([0.0; CHUNK], [0.0; CHUNK]);
                    // SAFETY: the features of each kernel in the list were checked above.
                    unsafe { kernel(&w, range.clone(), time, north, east, &mut got.0, &mut got.1) };
                    assert_eq!((bits(&got.0), bits(&got.1)), (bits(&want.0), bits(&want.1)));
                }
            }
        }
    }

    #[test]
    fn newman_equals_full_qtf_built_from_the_diagonal() {
        // Standing's single sum = the double sum with T_ij = √T⁺T⁺ − √T⁻T⁻.
        let t = table();
        let comps = components(40, 0.0);
        let q = QuadraticTransferFunction::from_diagonal(&t, 0.0);
        // Component frequencies on the table grid so that both interpolate identically.
        let comps: Vec<Component> = comps
            .into_iter()
            .enumerate()
            .map(|(i, mut c)| {
                c.omega_rad_s = t.omegas_rad_s[3 + i % 20];
                c
            })
            .collect();
        let newman = WaveDrift::new(&t, None, &comps, WaveDriftMode::Newman);
        let full = WaveDrift::new(&t, Some(&q), &comps, WaveDriftMode::FullQtf);
        assert_eq!(full.mode(), WaveDriftMode::FullQtf);
        // Headings on the 2° heading grid whose relative wave angle β = 0 − ψ lies on the 10°
        // table and QTF grids, so that both interpolate the same values.
        for (time, psi) in [(0.0, 30f64.to_radians()), (123.4, 320f64.to_radians())] {
            let a = newman.loads_at(time, 10.0, -20.0, psi, 0.0);
            let b = full.loads_at(time, 10.0, -20.0, psi, 0.0);
            for d in 0..WAVE_DRIFT_DOF {
                let scale = a[d].abs().max(b[d].abs()).max(1e-6);
                assert!(
                    (a[d] - b[d]).abs() < 1e-9 * scale,
                    "dof {d}: {} vs {}",
                    a[d],
                    b[d]
                );
            }
        }
    }

    #[test]
    fn a_nan_speed_reaches_the_loads() {
        // A diverged state must show in the loads (where the divergence check sees it), not
        // vanish into a zero drift.
        let t = table_with_speeds();
        let comps = components(10, PI);
        for mode in [WaveDriftMode::Mean, WaveDriftMode::Newman] {
            let w = WaveDrift::new(&t, None, &comps, mode);
            assert!(
                loads_for(&w, 3.0, f64::NAN, 0.0).surge_n.is_nan(),
                "{mode:?}"
            );
        }
    }

    #[test]
    fn zero_amplitudes_give_exactly_zero() {
        let t = table();
        let mut comps = components(10, 0.3);
        for c in &mut comps {
            c.amplitude_m = 0.0;
        }
        for mode in [WaveDriftMode::Mean, WaveDriftMode::Newman] {
            let w = WaveDrift::new(&t, None, &comps, mode);
            assert_eq!(w.loads_at(5.0, 1.0, 2.0, 0.2, 3.0), [0.0; WAVE_DRIFT_DOF]);
        }
    }

    #[test]
    fn mean_mode_is_the_sum_of_regular_wave_drifts() {
        let t = table();
        let comps = components(5, 2.0);
        let w = WaveDrift::new(&t, None, &comps, WaveDriftMode::Mean);
        let psi = 0.5;
        let got = w.loads_at(0.0, 0.0, 0.0, psi, 0.0);
        let expected: f64 = comps
            .iter()
            .map(|c| {
                c.amplitude_m.powi(2)
                    * t.coefficients(c.omega_rad_s, wrap_angle(c.direction_to_rad - psi), 0.0)[1]
            })
            .sum();
        // Linear interpolation on a 2° grid of a 10°-grid table: sin β error below 1e-3 relative.
        assert!(
            (got[1] - expected).abs() < 2e-3 * expected.abs(),
            "{} {}",
            got[1],
            expected
        );
    }
}
