//! The numerical kernels the models and the analyses share: the central-difference
//! Jacobian of a right-hand side and damped Newton for its zeros.
//!
//! They work on closures and know no model, so the model layer (`car`, `cooperrider`,
//! `wheelset`) builds its Jacobians and equilibria on them without importing the analysis
//! layer (`linear`, `nonlinear`), which uses them too.

use nalgebra::DMatrix;

use crate::error::DynamicsError;

/// Central-difference Jacobian of `f` (n states) at `x`.
///
/// Step h_j = 1e-7·(1 + |x_j|). Central differences have truncation error
/// ~ (h/L)² with L ≥ 1e-4 m the scale of the contact functions, i.e. ≤ 1e-6
/// relative, and rounding error ~ ε|f|/h ≈ 2e-16·50/1e-7 ≈ 1e-7 (in 1/s² for
/// accelerations of ~50 m/s² per unit state), against entries of 1e2–1e5: the
/// eigenvalues are accurate far beyond the 0.1 km/h asked of the critical speed.
pub fn finite_difference_jacobian(
    n: usize,
    x: &[f64],
    mut f: impl FnMut(&[f64], &mut [f64]) -> Result<(), DynamicsError>,
) -> Result<DMatrix<f64>, DynamicsError> {
    if x.len() != n {
        return Err(DynamicsError::StateLength {
            expected: n,
            found: x.len(),
        });
    }
    let mut jac = DMatrix::zeros(n, n);
    let mut xp = x.to_vec();
    let mut fp = vec![0.0; n];
    let mut fm = vec![0.0; n];
    for j in 0..n {
        let h = 1e-7 * (1.0 + x[j].abs());
        xp[j] = x[j] + h;
        f(&xp, &mut fp)?;
        xp[j] = x[j] - h;
        f(&xp, &mut fm)?;
        xp[j] = x[j];
        for i in 0..n {
            jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    Ok(jac)
}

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
/// iterations used. `speed` only labels the error. The models use it for their
/// equilibria under steady loads (seed §5: Ÿ = Ẏ = 0 in Eq. (3)).
///
/// The Newton Jacobian is built by forward differences with step
/// h = 1e-7·(1 + |u_j|) (m, rad): the residual is smooth on the scale of the
/// contact functions (≥ 0.1 mm), so the truncation error (h / 0.1 mm ≈ 1e-3 relative)
/// only slows quadratic convergence to fast linear convergence, and the residual
/// itself decides convergence. A backtracking line search on ‖r‖₂ guards the steps.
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
