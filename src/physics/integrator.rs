//! Time integrators: fixed-step classical Runge–Kutta (RK4), the adaptive embedded
//! Dormand–Prince 5(4) and Bogacki–Shampine 3(2) pairs, plus cubic Hermite dense output.
//!
//! All take `(t, y, f(t, y))` and return the end of one accepted step together with f there,
//! so f is never evaluated twice at the same point (RK4: 4 evaluations per step; DP5(4): 6,
//! BS3(2): 3, both first-same-as-last). Neither may step past `t_limit`, which the caller sets to the next
//! kink of the inputs (rudder command changes, rudder reaching its target) so that no step
//! straddles a discontinuity of the right-hand side.
//!
//! Error control of DP5(4) (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4): the RMS over
//! components of e_i / (atol_i + rtol·max(|y0_i|, |y1_i|)) must be ≤ 1. The caller chooses
//! atol per component (for ships: rtol times a characteristic scale of each state), step
//! growth is limited to ×5 and shrinking to ×0.2 per step, with safety factor 0.9.

/// Dormand–Prince 5(4) tableau (Dormand & Prince 1980).
mod dp {
    pub(crate) const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    pub(crate) const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ];
    /// 5th-order weights minus 4th-order weights (error estimator), for k1..k7.
    pub(crate) const E: [f64; 7] = [
        35.0 / 384.0 - 5179.0 / 57600.0,
        0.0,
        500.0 / 1113.0 - 7571.0 / 16695.0,
        125.0 / 192.0 - 393.0 / 640.0,
        -2187.0 / 6784.0 + 92097.0 / 339200.0,
        11.0 / 84.0 - 187.0 / 2100.0,
        -1.0 / 40.0,
    ];
}

/// Bogacki–Shampine 3(2) tableau (Bogacki & Shampine 1989, "A 3(2) pair of Runge–Kutta
/// formulas", Appl. Math. Lett. 2(4), 321–325): the 3rd-order solution is propagated (local
/// extrapolation) and its last stage is f at the end of the step (first-same-as-last).
mod bs {
    pub(crate) const C: [f64; 3] = [0.0, 1.0 / 2.0, 3.0 / 4.0];
    /// Stage coefficients of k2 and k3.
    pub(crate) const A21: f64 = 1.0 / 2.0;
    pub(crate) const A32: f64 = 3.0 / 4.0;
    /// 3rd-order weights of k1, k2, k3.
    pub(crate) const B: [f64; 3] = [2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0];
    /// 3rd-order weights minus the 2nd-order weights (7/24, 1/4, 1/3, 1/8), for k1..k4.
    pub(crate) const E: [f64; 4] = [
        2.0 / 9.0 - 7.0 / 24.0,
        1.0 / 3.0 - 1.0 / 4.0,
        4.0 / 9.0 - 1.0 / 3.0,
        -1.0 / 8.0,
    ];
}

/// Smallest step [s] the adaptive integrator will try; below it a step is accepted whatever
/// its error (the caller then sees the non-finite or diverging state and stops, or its step
/// budget runs out).
pub(crate) const MIN_ADAPTIVE_STEP_S: f64 = 1e-9;

/// One accepted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Step<const N: usize> {
    /// End time [s].
    pub(crate) t: f64,
    /// State at the end.
    pub(crate) y: [f64; N],
    /// f(t, y) at the end.
    pub(crate) dydt: [f64; N],
    /// Steps tried to get there: 1 plus the rejected ones (what a step budget counts, since
    /// every try costs the same right-hand-side evaluations).
    pub(crate) attempts: u64,
}

/// Fixed-step classical RK4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rk4 {
    /// Step [s].
    pub(crate) step_s: f64,
}

/// The step control of an embedded pair: tolerances, step limit, the next step to try and
/// the count of rejected tries. The same for every pair; the pairs differ only in their
/// tableau and the exponent of the step factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepControl<const N: usize> {
    /// Relative tolerance [-].
    pub(crate) rtol: f64,
    /// Absolute tolerance per component (state units).
    pub(crate) atol: [f64; N],
    /// Largest step [s].
    pub(crate) max_step_s: f64,
    /// Next step to try [s].
    pub(crate) proposed_step_s: f64,
    /// Number of rejected steps so far.
    pub(crate) rejected: usize,
}

impl<const N: usize> StepControl<N> {
    /// A new control with the given tolerances, first step and step limit.
    fn new(rtol: f64, atol: [f64; N], first_step_s: f64, max_step_s: f64) -> Self {
        StepControl {
            rtol,
            atol,
            max_step_s,
            proposed_step_s: first_step_s.min(max_step_s),
            rejected: 0,
        }
    }

    /// The length of the next try before it is cut at the step's limit [s].
    pub(crate) fn next_try_s(&self) -> f64 {
        self.proposed_step_s.min(self.max_step_s)
    }
}

/// Adaptive Dormand–Prince 5(4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DormandPrince<const N: usize> {
    /// The step control.
    pub(crate) control: StepControl<N>,
}

/// Adaptive Bogacki–Shampine 3(2): the same error norm, step limits and safety factor as
/// [`DormandPrince`], with the step factor err^(−1/3) of an embedded pair whose lower order is
/// 2 (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4, eq. 4.12). Three new right-hand-side
/// evaluations per try instead of six: cheaper where something other than the error (a
/// sampled pilot's update interval) keeps the steps short.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BogackiShampine<const N: usize> {
    /// The step control.
    pub(crate) control: StepControl<N>,
}

/// The step-size update shared by the adaptive pairs: from the error norm `err` of a try of
/// length `h` (accepted when `err ≤ 1`), the factor `0.9·err^(−exponent)` limited to
/// [0.2, 5].
fn step_factor(err: f64, exponent: f64) -> f64 {
    if err == 0.0 {
        5.0
    } else if err.is_finite() {
        (0.9 * err.powf(-exponent)).clamp(0.2, 5.0)
    } else {
        0.2
    }
}

/// One accepted step of an embedded pair from `(t, y)`, ending at or before `t_limit`:
/// `try_step(h, t1)` takes a step of length h ending at t1 and returns the higher-order
/// solution, f there and the error estimate per component. The RMS over components of
/// e_i / (atol_i + rtol·max(|y0_i|, |y1_i|)) decides: accepted when ≤ 1 (or at the smallest
/// step), else retried shorter, with [`step_factor`] setting the next proposal either way.
fn embedded_step<const N: usize>(
    control: &mut StepControl<N>,
    exponent: f64,
    t: f64,
    y: &[f64; N],
    t_limit: f64,
    mut try_step: impl FnMut(f64, f64) -> ([f64; N], [f64; N], [f64; N]),
) -> Step<N> {
    let mut attempts = 0;
    loop {
        attempts += 1;
        let remaining = t_limit - t;
        let proposal = control.next_try_s();
        let truncated = remaining <= proposal;
        let h = if truncated { remaining } else { proposal };
        // Land exactly on the limit, not a rounding error away from it.
        let t1 = if truncated { t_limit } else { t + h };
        let (y1, f1, error) = try_step(h, t1);
        let mut sum = 0.0;
        for i in 0..N {
            let scale = control.atol[i] + control.rtol * y[i].abs().max(y1[i].abs());
            sum += (error[i] / scale).powi(2);
        }
        let err = (sum / N as f64).sqrt();
        let factor = step_factor(err, exponent);
        if err <= 1.0 || h <= MIN_ADAPTIVE_STEP_S {
            let next = h * factor;
            control.proposed_step_s = if truncated && next > h {
                proposal.max(next)
            } else {
                next.max(MIN_ADAPTIVE_STEP_S)
            };
            return Step {
                t: t1,
                y: y1,
                dydt: f1,
                attempts,
            };
        }
        control.rejected += 1;
        control.proposed_step_s = (h * factor.min(1.0)).max(MIN_ADAPTIVE_STEP_S);
    }
}

fn axpy<const N: usize>(y: &[f64; N], h: f64, terms: &[(&[f64; N], f64)]) -> [f64; N] {
    let mut out = *y;
    for (k, a) in terms {
        if *a != 0.0 {
            let ha = h * a;
            for i in 0..N {
                out[i] += ha * k[i];
            }
        }
    }
    out
}

impl Rk4 {
    /// One step from `(t, y, dydt)`, of length `min(step_s, t_limit − t)`.
    pub(crate) fn step<const N: usize, F: FnMut(f64, &[f64; N]) -> [f64; N]>(
        &self,
        f: &mut F,
        t: f64,
        y: &[f64; N],
        dydt: &[f64; N],
        t_limit: f64,
    ) -> Step<N> {
        let h = self.step_s.min(t_limit - t);
        let k1 = dydt;
        let k2 = f(t + 0.5 * h, &axpy(y, h, &[(k1, 0.5)]));
        let k3 = f(t + 0.5 * h, &axpy(y, h, &[(&k2, 0.5)]));
        let k4 = f(t + h, &axpy(y, h, &[(&k3, 1.0)]));
        let y1 = axpy(
            y,
            h,
            &[
                (k1, 1.0 / 6.0),
                (&k2, 1.0 / 3.0),
                (&k3, 1.0 / 3.0),
                (&k4, 1.0 / 6.0),
            ],
        );
        // Land exactly on the limit, not a rounding error away from it.
        let t1 = if t_limit - t <= self.step_s {
            t_limit
        } else {
            t + h
        };
        Step {
            t: t1,
            y: y1,
            dydt: f(t1, &y1),
            attempts: 1,
        }
    }
}

impl<const N: usize> DormandPrince<N> {
    /// A new integrator with the given tolerances, first step and step limit.
    pub(crate) fn new(rtol: f64, atol: [f64; N], first_step_s: f64, max_step_s: f64) -> Self {
        DormandPrince {
            control: StepControl::new(rtol, atol, first_step_s, max_step_s),
        }
    }

    /// One accepted step from `(t, y, dydt)`, ending at or before `t_limit`.
    pub(crate) fn step<F: FnMut(f64, &[f64; N]) -> [f64; N]>(
        &mut self,
        f: &mut F,
        t: f64,
        y: &[f64; N],
        dydt: &[f64; N],
        t_limit: f64,
    ) -> Step<N> {
        use dp::{A, C, E};
        embedded_step(&mut self.control, 0.2, t, y, t_limit, |h, t1| {
            let k1 = *dydt;
            let k2 = f(t + C[1] * h, &axpy(y, h, &[(&k1, A[1][0])]));
            let k3 = f(t + C[2] * h, &axpy(y, h, &[(&k1, A[2][0]), (&k2, A[2][1])]));
            let k4 = f(
                t + C[3] * h,
                &axpy(y, h, &[(&k1, A[3][0]), (&k2, A[3][1]), (&k3, A[3][2])]),
            );
            let k5 = f(
                t + C[4] * h,
                &axpy(
                    y,
                    h,
                    &[
                        (&k1, A[4][0]),
                        (&k2, A[4][1]),
                        (&k3, A[4][2]),
                        (&k4, A[4][3]),
                    ],
                ),
            );
            let k6 = f(
                t + h,
                &axpy(
                    y,
                    h,
                    &[
                        (&k1, A[5][0]),
                        (&k2, A[5][1]),
                        (&k3, A[5][2]),
                        (&k4, A[5][3]),
                        (&k5, A[5][4]),
                    ],
                ),
            );
            let y1 = axpy(
                y,
                h,
                &[
                    (&k1, A[6][0]),
                    (&k3, A[6][2]),
                    (&k4, A[6][3]),
                    (&k5, A[6][4]),
                    (&k6, A[6][5]),
                ],
            );
            let k7 = f(t1, &y1);
            let error = std::array::from_fn(|i| {
                h * (E[0] * k1[i]
                    + E[2] * k3[i]
                    + E[3] * k4[i]
                    + E[4] * k5[i]
                    + E[5] * k6[i]
                    + E[6] * k7[i])
            });
            (y1, k7, error)
        })
    }
}

impl<const N: usize> BogackiShampine<N> {
    /// A new integrator with the given tolerances, first step and step limit.
    pub(crate) fn new(rtol: f64, atol: [f64; N], first_step_s: f64, max_step_s: f64) -> Self {
        BogackiShampine {
            control: StepControl::new(rtol, atol, first_step_s, max_step_s),
        }
    }

    /// One accepted step from `(t, y, dydt)`, ending at or before `t_limit`.
    pub(crate) fn step<F: FnMut(f64, &[f64; N]) -> [f64; N]>(
        &mut self,
        f: &mut F,
        t: f64,
        y: &[f64; N],
        dydt: &[f64; N],
        t_limit: f64,
    ) -> Step<N> {
        use bs::{A21, A32, B, C, E};
        embedded_step(&mut self.control, 1.0 / 3.0, t, y, t_limit, |h, t1| {
            let k1 = *dydt;
            let k2 = f(t + C[1] * h, &axpy(y, h, &[(&k1, A21)]));
            let k3 = f(t + C[2] * h, &axpy(y, h, &[(&k2, A32)]));
            let y1 = axpy(y, h, &[(&k1, B[0]), (&k2, B[1]), (&k3, B[2])]);
            let k4 = f(t1, &y1);
            let error = std::array::from_fn(|i| {
                h * (E[0] * k1[i] + E[1] * k2[i] + E[2] * k3[i] + E[3] * k4[i])
            });
            (y1, k4, error)
        })
    }
}

/// Cubic Hermite interpolation between (t0, y0, f0) and (t1, y1, f1) at time t.
pub(crate) fn hermite<const N: usize>(
    (t0, y0, f0): (f64, &[f64; N], &[f64; N]),
    (t1, y1, f1): (f64, &[f64; N], &[f64; N]),
    t: f64,
) -> [f64; N] {
    let h = t1 - t0;
    if h <= 0.0 {
        return *y1;
    }
    let s = (t - t0) / h;
    let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
    let h10 = s * (1.0 - s) * (1.0 - s);
    let h01 = s * s * (3.0 - 2.0 * s);
    let h11 = s * s * (s - 1.0);
    let mut out = [0.0; N];
    for i in 0..N {
        out[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    // y'' = −y as a first-order system: exact solution (cos t, −sin t).
    fn oscillator(_t: f64, y: &[f64; 2]) -> [f64; 2] {
        [y[1], -y[0]]
    }

    fn rk4_error(h: f64) -> f64 {
        let rk = Rk4 { step_s: h };
        let mut f = oscillator;
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        let mut d = f(t, &y);
        while t < 10.0 {
            let s = rk.step(&mut f, t, &y, &d, 10.0);
            (t, y, d) = (s.t, s.y, s.dydt);
        }
        // Distance from the exact point on the circle (both components).
        (y[0] - 10f64.cos()).hypot(y[1] + 10f64.sin())
    }

    #[test]
    fn rk4_is_fourth_order() {
        // Halving the step divides the global error by about 2⁴ = 16.
        let ratio = rk4_error(0.1) / rk4_error(0.05);
        assert!((ratio - 16.0).abs() < 1.0, "ratio {ratio}");
    }

    #[test]
    fn rk4_lands_on_the_limit() {
        let rk = Rk4 { step_s: 0.3 };
        let mut f = oscillator;
        let s = rk.step(&mut f, 0.0, &[1.0, 0.0], &[0.0, -1.0], 0.1);
        assert_eq!(s.t, 0.1);
    }

    #[test]
    fn dormand_prince_meets_its_tolerance() {
        for rtol in [1e-6, 1e-9] {
            let mut dp = DormandPrince::new(rtol, [rtol; 2], 0.01, 1.0);
            let mut f = oscillator;
            let (mut t, mut y) = (0.0, [1.0, 0.0]);
            let mut d = f(t, &y);
            let mut steps = 0;
            while t < 10.0 {
                let s = dp.step(&mut f, t, &y, &d, 10.0);
                (t, y, d) = (s.t, s.y, s.dydt);
                steps += 1;
            }
            assert_eq!(t, 10.0);
            let err = (y[0] - 10f64.cos()).abs().max((y[1] + 10f64.sin()).abs());
            // Global error within a modest multiple of the local tolerance over ~1.6 periods.
            assert!(
                err < 100.0 * rtol,
                "rtol {rtol}: err {err} in {steps} steps"
            );
        }
    }

    #[test]
    fn dormand_prince_counts_its_rejected_tries() {
        // A first step of 2 s is far too long for rtol 1e-10 on the oscillator: it is rejected
        // and shrunk until it passes, and every try is counted (a step budget counts them).
        let mut dp = DormandPrince::new(1e-10, [1e-10; 2], 2.0, 2.0);
        let mut f = oscillator;
        let s = dp.step(&mut f, 0.0, &[1.0, 0.0], &[0.0, -1.0], 10.0);
        assert_eq!(s.attempts as usize, dp.control.rejected + 1);
        assert!(s.attempts >= 3, "{}", s.attempts);
        assert_eq!(
            Rk4 { step_s: 0.1 }
                .step(&mut f, 0.0, &[1.0, 0.0], &[0.0, -1.0], 1.0)
                .attempts,
            1
        );
    }

    #[test]
    fn dormand_prince_is_exact_for_zero_derivative() {
        let mut dp = DormandPrince::new(1e-8, [1e-8; 3], 1.0, 100.0);
        let mut f = |_t: f64, _y: &[f64; 3]| [0.0; 3];
        let y = [1.0, -2.0, 3.5];
        let s = dp.step(&mut f, 0.0, &y, &[0.0; 3], 50.0);
        assert_eq!(s.y, y);
    }

    /// Global error at t = 10 of Bogacki–Shampine on the oscillator with the fixed step `h`
    /// (tolerances so loose that every step is accepted at its full length).
    fn bogacki_shampine_error(h: f64) -> f64 {
        let mut bs = BogackiShampine::new(1.0, [1e3; 2], h, h);
        let mut f = oscillator;
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        let mut d = f(t, &y);
        while t < 10.0 {
            let s = bs.step(&mut f, t, &y, &d, 10.0);
            (t, y, d) = (s.t, s.y, s.dydt);
        }
        assert_eq!(bs.control.rejected, 0);
        (y[0] - 10f64.cos()).hypot(y[1] + 10f64.sin())
    }

    #[test]
    fn bogacki_shampine_is_third_order() {
        // Halving the step divides the global error of the propagated 3rd-order solution by
        // about 2³ = 8 (a 2nd-order one would give 4).
        let ratio = bogacki_shampine_error(0.1) / bogacki_shampine_error(0.05);
        assert!((ratio - 8.0).abs() < 0.5, "ratio {ratio}");
    }

    #[test]
    fn bogacki_shampine_meets_its_tolerance_with_three_evaluations_per_try() {
        for rtol in [1e-5, 1e-8] {
            let mut bs = BogackiShampine::new(rtol, [rtol; 2], 0.01, 1.0);
            let mut calls = 0u64;
            let mut f = |t: f64, y: &[f64; 2]| {
                calls += 1;
                oscillator(t, y)
            };
            let (mut t, mut y) = (0.0, [1.0, 0.0]);
            let mut d = oscillator(t, &y);
            let mut tries = 0;
            while t < 10.0 {
                let s = bs.step(&mut f, t, &y, &d, 10.0);
                (t, y, d) = (s.t, s.y, s.dydt);
                tries += s.attempts;
            }
            assert_eq!(t, 10.0);
            // First-same-as-last: f at the end of a step is the next step's first stage.
            assert_eq!(calls, 3 * tries);
            let err = (y[0] - 10f64.cos()).abs().max((y[1] + 10f64.sin()).abs());
            // Global error within a modest multiple of the local tolerance, as for DP5(4).
            assert!(
                err < 100.0 * rtol,
                "rtol {rtol}: err {err} in {tries} tries"
            );
        }
    }

    #[test]
    fn bogacki_shampine_rejects_a_too_long_step_and_lands_on_the_limit() {
        let mut bs = BogackiShampine::new(1e-10, [1e-10; 2], 2.0, 2.0);
        let mut f = oscillator;
        let s = bs.step(&mut f, 0.0, &[1.0, 0.0], &[0.0, -1.0], 10.0);
        assert_eq!(s.attempts as usize, bs.control.rejected + 1);
        assert!(s.attempts >= 3, "{}", s.attempts);
        let mut loose = BogackiShampine::new(1e-3, [1e-3; 2], 1.0, 1.0);
        let s = loose.step(&mut f, 0.0, &[1.0, 0.0], &[0.0, -1.0], 0.3);
        assert_eq!((s.t, s.attempts), (0.3, 1));
        assert_eq!(s.dydt, oscillator(0.3, &s.y));
    }

    #[test]
    fn hermite_reproduces_cubics() {
        // y = t³ − 2t, y' = 3t² − 2 is reproduced exactly by cubic Hermite.
        let y = |t: f64| [t * t * t - 2.0 * t];
        let d = |t: f64| [3.0 * t * t - 2.0];
        let got = hermite((1.0, &y(1.0), &d(1.0)), (3.0, &y(3.0), &d(3.0)), 2.2);
        assert!((got[0] - y(2.2)[0]).abs() < 1e-12);
    }
}
