//! Equilibrium under steady loads by Newton iteration on the static equations
//! (seed §5: Ÿ = Ẏ = 0 in Eq. (3)).
//!
//! The unknowns are the positions and the series-damper nodes; velocities are
//! zero. The residual is the right-hand side itself (accelerations, node rates),
//! so an equilibrium satisfies `rhs(x) = 0` exactly to the tolerance.
//!
//! The Newton Jacobian is built by forward differences with step
//! h = 1e-7·(1 + |u_j|) (m, rad): the residual is smooth on the scale of the
//! contact functions (≥ 0.1 mm), so the truncation error (h / 0.1 mm ≈ 1e-3 relative)
//! only slows quadratic convergence to fast linear convergence, and the residual
//! itself decides convergence. A backtracking line search on ‖r‖₂ guards the steps.

use crate::car::{Car, state};
use crate::error::DynamicsError;

/// Newton settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Maximum iterations.
    pub max_iterations: usize,
    /// Convergence: max |residual| (m/s², rad/s², m/s).
    pub tolerance: f64,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        // 1e-8 m/s² is ~2e-5 N on a wheelset, far below any load of interest
        // and ~20× the rounding level of the residual (forces ~1e5 N × 1e-16 / 2200 kg).
        NewtonSettings {
            max_iterations: 40,
            tolerance: 1e-8,
        }
    }
}

/// Solves residual(u) = 0 from `u` (in place) by damped Newton; returns the
/// iterations used. `speed` only labels the error.
pub fn newton(
    speed: f64,
    u: &mut [f64],
    settings: &NewtonSettings,
    mut residual: impl FnMut(&[f64], &mut [f64]) -> Result<(), DynamicsError>,
) -> Result<usize, DynamicsError> {
    let n = u.len();
    let mut r = vec![0.0; n];
    let mut r_trial = vec![0.0; n];
    let mut trial = vec![0.0; n];
    let mut jac = nalgebra::DMatrix::<f64>::zeros(n, n);
    residual(u, &mut r)?;
    let norm = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>().sqrt();
    let max_abs = |r: &[f64]| r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for iteration in 0..settings.max_iterations {
        if max_abs(&r) < settings.tolerance {
            return Ok(iteration);
        }
        for j in 0..n {
            let h = 1e-7 * (1.0 + u[j].abs());
            trial.copy_from_slice(u);
            trial[j] += h;
            residual(&trial, &mut r_trial)?;
            for i in 0..n {
                jac[(i, j)] = (r_trial[i] - r[i]) / h;
            }
        }
        let rhs = nalgebra::DVector::from_iterator(n, r.iter().map(|v| -v));
        let Some(step) = jac.clone().lu().solve(&rhs) else {
            return Err(DynamicsError::NewtonDiverged {
                speed,
                iterations: iteration,
                residual: max_abs(&r),
            });
        };
        let r_norm = norm(&r);
        let mut alpha = 1.0;
        loop {
            for j in 0..n {
                trial[j] = u[j] + alpha * step[j];
            }
            let ok = residual(&trial, &mut r_trial).is_ok();
            if ok && norm(&r_trial) < r_norm {
                break;
            }
            alpha *= 0.5;
            if alpha < 1e-6 {
                return Err(DynamicsError::NewtonDiverged {
                    speed,
                    iterations: iteration,
                    residual: max_abs(&r),
                });
            }
        }
        u.copy_from_slice(&trial);
        r.copy_from_slice(&r_trial);
    }
    if max_abs(&r) < settings.tolerance {
        return Ok(settings.max_iterations);
    }
    Err(DynamicsError::NewtonDiverged {
        speed,
        iterations: settings.max_iterations,
        residual: max_abs(&r),
    })
}

/// Equilibrium of the car at `speed` from `guess` (a full state; the centred
/// reference when `None`). Returns the full 52-state equilibrium and the iterations.
pub fn car_equilibrium(
    car: &Car,
    speed: f64,
    guess: Option<&[f64]>,
) -> Result<(Vec<f64>, usize), DynamicsError> {
    use state::{NODES, POSITIONS, STATES};
    let mut u = vec![0.0; POSITIONS + NODES];
    if let Some(g) = guess {
        if g.len() != STATES {
            return Err(DynamicsError::StateLength {
                expected: STATES,
                found: g.len(),
            });
        }
        u[..POSITIONS].copy_from_slice(&g[..POSITIONS]);
        u[POSITIONS..].copy_from_slice(&g[2 * POSITIONS..]);
    }
    let mut x = [0.0; STATES];
    let mut dx = [0.0; STATES];
    let iterations = newton(speed, &mut u, &NewtonSettings::default(), |u, r| {
        x[..POSITIONS].copy_from_slice(&u[..POSITIONS]);
        x[2 * POSITIONS..].copy_from_slice(&u[POSITIONS..]);
        car.rhs(speed, &x, &mut dx)?;
        r[..POSITIONS].copy_from_slice(&dx[POSITIONS..2 * POSITIONS]);
        r[POSITIONS..].copy_from_slice(&dx[2 * POSITIONS..]);
        Ok(())
    })?;
    let mut full = vec![0.0; STATES];
    full[..POSITIONS].copy_from_slice(&u[..POSITIONS]);
    full[2 * POSITIONS..].copy_from_slice(&u[POSITIONS..]);
    Ok((full, iterations))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_solves_a_nonlinear_system_and_reports_failure() {
        // x² = 2, y = x³ − 1.
        let mut u = [1.0, 0.0];
        let it = newton(1.0, &mut u, &NewtonSettings::default(), |u, r| {
            r[0] = u[0] * u[0] - 2.0;
            r[1] = u[1] - u[0].powi(3) + 1.0;
            Ok(())
        })
        .unwrap();
        assert!(it > 0 && (u[0] - 2f64.sqrt()).abs() < 1e-9);
        // x² = −1 has no real root.
        let mut u = [1.0];
        let err = newton(7.0, &mut u, &NewtonSettings::default(), |u, r| {
            r[0] = u[0] * u[0] + 1.0;
            Ok(())
        })
        .unwrap_err();
        assert!(matches!(err, DynamicsError::NewtonDiverged { speed, .. } if speed == 7.0));
    }
}
