//! Equilibria: the self-propulsion point on a straight course, and the steady turn from the
//! force balance (an independent check of the simulated turning circle).

use crate::math::solve4;
use crate::physics::ship::{Controls, ShipModel};
use crate::physics::state::*;

/// Upper bound of the propeller-rate search [rev/s] (600 rpm; ships turn far slower).
pub const MAX_TRIM_RATE_RPS: f64 = 10.0;

/// The propeller rate [rev/s] at which the ship is in surge equilibrium at `speed_mps` straight
/// ahead with the rudder amidships, or `None` if no rate up to [`MAX_TRIM_RATE_RPS`] gives
/// enough thrust. Found by bisection (the surge force increases with n for n > 0).
pub fn self_propulsion_rate(ship: &ShipModel, speed_mps: f64) -> Option<f64> {
    let surge = |n: f64| {
        ship.evaluate(
            &MotionState::straight_ahead(speed_mps, 0.0)
                .with_propeller_rate(n)
                .to_vector(),
            &Controls {
                rudder_angle_rad: 0.0,
                commanded_rate_rps: n,
            },
        )
        .loads
        .total()
        .surge_n
    };
    if speed_mps <= 0.0 {
        return Some(0.0);
    }
    if surge(MAX_TRIM_RATE_RPS) < 0.0 {
        return None;
    }
    let (mut lo, mut hi) = (0.0, MAX_TRIM_RATE_RPS);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if surge(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// A steady turn: u̇ = v̇ = ṙ = ṗ = 0 at fixed rudder and propeller rate (the commanded rate,
/// held: the shaft equation is not part of the balance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyTurn {
    /// u [m/s].
    pub surge_mps: f64,
    /// v [m/s].
    pub sway_mps: f64,
    /// r [rad/s].
    pub yaw_rate_rad_s: f64,
    /// φ [rad] (0 for 3-DOF).
    pub heel_rad: f64,
}

impl SteadyTurn {
    /// Turning diameter of the midship point, 2U/|r| [m].
    pub fn diameter_m(&self) -> f64 {
        2.0 * self.surge_mps.hypot(self.sway_mps) / self.yaw_rate_rad_s.abs()
    }
}

/// Solves the steady-turn force balance by Newton's method with a finite-difference Jacobian,
/// starting from `guess` (for example the end of a simulated turn). `None` if it does not
/// converge to a relative residual of 1e-10 in 50 iterations.
pub fn steady_turn(ship: &ShipModel, controls: &Controls, guess: SteadyTurn) -> Option<SteadyTurn> {
    let with_roll = ship.has_roll();
    let dim = if with_roll { 4 } else { 3 };
    let to_state = |x: &[f64; 4]| {
        let mut y = [0.0; STATE_DIM];
        y[IX_SURGE] = x[0];
        y[IX_SWAY] = x[1];
        y[IX_YAW_RATE] = x[2];
        y[IX_HEEL] = x[3];
        y[IX_SHAFT_RATE] = controls.commanded_rate_rps;
        y
    };
    // Residual: accelerations, scaled to comparable magnitudes.
    let scale = [1.0, 1.0, ship.lpp_m, ship.lpp_m];
    let residual = |x: &[f64; 4]| -> [f64; 4] {
        let d = ship.derivative(&to_state(x), controls);
        let mut r = [
            d[IX_SURGE] * scale[0],
            d[IX_SWAY] * scale[1],
            d[IX_YAW_RATE] * scale[2],
            d[IX_ROLL_RATE] * scale[3],
        ];
        if !with_roll {
            r[3] = 0.0;
        }
        r
    };
    let mut x = [
        guess.surge_mps,
        guess.sway_mps,
        guess.yaw_rate_rad_s,
        if with_roll { guess.heel_rad } else { 0.0 },
    ];
    let step_sizes = [1e-6, 1e-6, 1e-9, 1e-7];
    for _ in 0..50 {
        let f = residual(&x);
        let norm = f.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm < 1e-10 {
            return Some(SteadyTurn {
                surge_mps: x[0],
                sway_mps: x[1],
                yaw_rate_rad_s: x[2],
                heel_rad: x[3],
            });
        }
        let mut jac = [[0.0; 4]; 4];
        for j in 0..dim {
            let mut xp = x;
            xp[j] += step_sizes[j];
            let mut xm = x;
            xm[j] -= step_sizes[j];
            let (fp, fm) = (residual(&xp), residual(&xm));
            for i in 0..dim {
                jac[i][j] = (fp[i] - fm[i]) / (2.0 * step_sizes[j]);
            }
        }
        if !with_roll {
            // Heel is not a DOF: pin it with an identity row.
            jac[3] = [0.0, 0.0, 0.0, 1.0];
        }
        let dx = solve4(jac, f);
        for j in 0..dim {
            x[j] -= dx[j];
        }
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}
