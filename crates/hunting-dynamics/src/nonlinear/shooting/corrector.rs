//! Newton's corrector for a periodic orbit (module docs of `shooting`): the
//! period map, Newton's matrix by finite differences, the chord method with
//! Broyden's update.

use super::*;

/// Newton's method for a periodic orbit from the guess y = (x, T, μ).
/// Returns the orbit (with its multipliers when `floquet` is set) and the
/// Newton matrix for the next point's chord start.
///
/// The flow is the fixed-mesh map of `flow_map`, its mesh adapted once at
/// the guess, so that the residual and every finite difference of Newton's
/// matrix come from the same smooth map.
///
/// Between rebuilds the map rows of Newton's matrix get Broyden's rank-one
/// update (Broyden 1965; Dennis & Schnabel, *Numerical Methods for
/// Unconstrained Optimization and Nonlinear Equations*, §8.1) in the scaled
/// norm: A ← A + (ΔF − A δ) (W²δ)ᵀ / (δᵀW²δ), which makes the chord matrix
/// satisfy the secant condition of the last step. The phase and closure rows
/// are exact and stay. The finite-difference monodromy matrix is kept as
/// built, for the multipliers.
#[allow(clippy::too_many_arguments)]
pub(crate) fn correct<S: ParametrisedSystem + ?Sized>(
    system: &S,
    guess: (&[f64], f64, f64),
    closure: &Closure<'_>,
    scales: &Scales,
    settings: &ShootingSettings,
    reuse: Option<&Jacobian>,
    floquet: bool,
    work: &mut Work,
) -> Result<(Orbit, Jacobian), DynamicsError> {
    let n = system.dim();
    let p = primary_index(system)?;
    let weights = scales.weights(n);
    let mut x = guess.0.to_vec();
    let (mut period, mut mu) = (guess.1, guess.2);
    check_period(period)?;
    let mesh = Mesh::adapt(system, mu, &x, period, &settings.integrator, work)?;
    // A Jacobian from the previous point starts the chord iteration (it was
    // built at a converged orbit a step away); its closure row is this one's.
    // It never serves for the multipliers (built elsewhere: residual ∞).
    let mut jacobian: Option<Jacobian> = reuse
        .filter(|j| j.with_parameter || matches!(closure, Closure::FixedParameter))
        .map(|j| {
            let mut j = j.clone();
            set_closure_row(&mut j.newton, closure, scales, n);
            j.built_at = f64::INFINITY;
            j
        });
    let mut previous_residual = f64::INFINITY;
    let mut residual = f64::INFINITY;
    // The last Newton step and the residual it started from (for Broyden).
    let mut last_step: Option<(DVector<f64>, DVector<f64>)> = None;
    // The iteration whose state the current matrix was built at.
    let mut built_in: Option<usize> = None;
    // The iterate before the last step, to undo a failed subspace step.
    let mut undo: Option<(Vec<f64>, f64, f64)> = None;
    for iteration in 0..=settings.max_newton_iterations {
        check_period(period)?;
        let eq = system.equilibrium(mu)?;
        let (end, amplitudes) =
            run_map_with_amplitudes(system, mu, &x, period, &mesh, settings, work)?;
        // Residual F = (Φ − x, x_p − x_e,p(μ), closure).
        let mut f = DVector::zeros(n + 2);
        for i in 0..n {
            f[i] = end[i] - x[i];
        }
        f[n] = x[p] - eq[p];
        f[n + 1] = match closure {
            Closure::FixedParameter => 0.0,
            Closure::Arclength {
                tangent, predicted, ..
            } => {
                let y = x.iter().copied().chain([period, mu]);
                y.zip(predicted.iter())
                    .enumerate()
                    .map(|(i, (yi, pi))| tangent[i] * weights[i] * (yi - pi))
                    .sum()
            }
        };
        residual = (0..n + 1)
            .map(|i| (f[i] * weights[i.min(n - 1)]).abs())
            .fold(f[n + 1].abs(), f64::max);
        if residual < settings.newton_tolerance {
            // Amplitudes from this run's dense output (the mesh points alone
            // are too sparse for the extremes).
            let mut orbit = orbit(mu, period, x, amplitudes, iteration, mesh.steps());
            let final_jacobian = match jacobian {
                Some(j)
                    if !floquet
                        || (j.built_at < settings.floquet_residual
                            && j.floquet_ready(settings)) =>
                {
                    j
                }
                other => floquet_matrix(
                    system,
                    (&orbit.state, period, mu),
                    &end,
                    &mesh,
                    closure,
                    scales,
                    settings,
                    other.and_then(|j| j.basis).as_ref(),
                    work,
                )?,
            };
            if floquet {
                set_multipliers(system, &mut orbit, &final_jacobian.monodromy)?;
            }
            return Ok((orbit, final_jacobian));
        }
        if iteration == settings.max_newton_iterations {
            break;
        }
        if let Closure::Arclength {
            predicted, radius, ..
        } = closure
        {
            let d = x
                .iter()
                .copied()
                .chain([period, mu])
                .zip(predicted.iter())
                .zip(&weights)
                .map(|((y, p), w)| ((y - p) * w).powi(2))
                .sum::<f64>()
                .sqrt();
            if d > *radius {
                break;
            }
        }
        // Chord or rebuild (docs of `chord_contraction`): a fresh matrix that
        // did not reduce the residual means Newton diverges from this guess.
        let fresh = built_in == Some(iteration.wrapping_sub(1));
        let contraction = residual / previous_residual;
        if fresh && contraction >= 1.0 {
            // A fresh subspace matrix that failed: its step is undone and taken again
            // with the matrix built column by column where it was built (going on from
            // the worse iterate let Newton wander to another orbit, measured on L49
            // case 30, C: from a start 0.1 % above the fold onto a branch 1.4 % below
            // it); a fresh column-by-column matrix that failed means divergence. So does
            // a failed subspace matrix whose basis was invariant to `subspace_residual`:
            // its step is the columns' step to a few digits, and so is its failure
            // (measured on 15 L49 jobs: in all 10 such retries the columns' step left
            // the residual within 0.3 % of the subspace step's, 0.9 to 536 times the one
            // before, and the correction diverged; each retry cost n + 2 integrations).
            let poor_subspace = jacobian
                .as_ref()
                .is_some_and(|j| j.subspace && j.invariance > settings.subspace_residual);
            match (poor_subspace, undo.take()) {
                (true, Some((x0, t0, m0))) => {
                    (x, period, mu) = (x0, t0, m0);
                    jacobian = None;
                    last_step = None;
                    built_in = None;
                    previous_residual = f64::INFINITY;
                    continue;
                }
                _ => break,
            }
        }
        let predicted_iterations = if contraction < 1.0 {
            (settings.newton_tolerance / residual).ln() / contraction.ln()
        } else {
            f64::INFINITY
        };
        let rebuild = jacobian.is_none()
            || contraction > settings.chord_contraction
            || iteration as f64 + predicted_iterations > settings.max_newton_iterations as f64;
        if rebuild {
            let basis = jacobian.as_ref().and_then(|j| j.basis.clone());
            let mut j = newton_matrix(
                system,
                &x,
                period,
                mu,
                &end,
                &mesh,
                closure,
                scales,
                settings,
                basis.as_ref(),
                work,
            )?;
            j.built_at = residual;
            jacobian = Some(j);
            built_in = Some(iteration);
        } else if let (Some(j), Some((delta, f_prev))) = (jacobian.as_mut(), last_step.as_ref()) {
            broyden_update(&mut j.newton, delta, &f, f_prev, &weights, n);
        }
        previous_residual = residual;
        let j = jacobian.as_ref().expect("built above");
        let lu = j.newton.clone().lu();
        let singular = || DynamicsError::ShootingSingular {
            parameter: mu,
            iteration,
        };
        let delta = lu.solve(&(-&f)).ok_or_else(singular)?;
        undo = Some((x.clone(), period, mu));
        for i in 0..n {
            x[i] += delta[i];
        }
        period += delta[n];
        mu += delta[n + 1];
        if !(delta.iter().all(|d| d.is_finite()) && period > 0.0) {
            break;
        }
        last_step = Some((delta, f));
    }
    Err(DynamicsError::ShootingDiverged {
        parameter: mu,
        iterations: settings.max_newton_iterations,
        residual,
    })
}

pub(super) fn check_period(period: f64) -> Result<(), DynamicsError> {
    if period.is_finite() && period > 0.0 {
        Ok(())
    } else {
        Err(DynamicsError::InvalidSetting {
            field: "shooting period",
            value: period,
            expected: "a positive period (Newton drove it out of range)",
        })
    }
}

/// Φ on `mesh`, counting the work.
pub(super) fn run_map<S: ParametrisedSystem + ?Sized>(
    system: &S,
    mu: f64,
    x: &[f64],
    period: f64,
    mesh: &Mesh,
    work: &mut Work,
) -> Result<Vec<f64>, DynamicsError> {
    let (end, evaluations) = flow_map::map(system, mu, x, period, mesh, |_| {})?;
    work.rhs_evaluations += evaluations;
    work.steps_accepted += mesh.steps() as u64;
    work.simulated_time += period;
    Ok(end)
}

/// Φ on `mesh` as [`run_map`], and the amplitudes (max − min)/2 of the
/// observables over the period from its dense output, sampled at the
/// integrator's `sample_interval` (`flow_map::Extremes`: the samples an
/// adaptive run with that interval takes; the mesh points alone are too
/// sparse for the extremes). Before issue 12's last step the amplitudes came
/// from one more, adaptive, run at the converged orbit.
pub(super) fn run_map_with_amplitudes<S: ParametrisedSystem + ?Sized>(
    system: &S,
    mu: f64,
    x: &[f64],
    period: f64,
    mesh: &Mesh,
    settings: &ShootingSettings,
    work: &mut Work,
) -> Result<(Vec<f64>, Vec<f64>), DynamicsError> {
    let indices: Vec<usize> = system.observables().iter().map(|o| o.index).collect();
    let mut extremes = flow_map::Extremes::new(&indices, settings.integrator.sample_interval);
    let (end, evaluations) =
        flow_map::map_with_extremes(system, mu, x, period, mesh, &mut extremes)?;
    work.rhs_evaluations += evaluations;
    work.steps_accepted += mesh.steps() as u64;
    work.simulated_time += period;
    let amplitudes = extremes
        .lo
        .iter()
        .zip(&extremes.hi)
        .map(|(l, h)| (h - l) / 2.0)
        .collect();
    Ok((end, amplitudes))
}

/// Newton's matrix (module docs) and the monodromy matrix M, by forward
/// differences of the fixed-mesh map Φ in x0, T and μ, the columns in
/// parallel on the current rayon pool. With a `basis` V (n × q, orthonormal
/// columns) only the q directional derivatives MV are taken, and M ≈ (MV)Vᵀ
/// (module docs, "Subspace builds"); without, every column of M.
#[allow(clippy::too_many_arguments)]
pub(super) fn newton_matrix<S: ParametrisedSystem + ?Sized>(
    system: &S,
    x: &[f64],
    period: f64,
    mu: f64,
    end: &[f64],
    mesh: &Mesh,
    closure: &Closure<'_>,
    scales: &Scales,
    settings: &ShootingSettings,
    basis: Option<&Subspace>,
    work: &mut Work,
) -> Result<Jacobian, DynamicsError> {
    let n = system.dim();
    let p = primary_index(system)?;
    let arclength = matches!(closure, Closure::Arclength { .. });
    let h_mu = settings.fd_step * (scales.parameter + mu.abs());
    let h_period = settings.fd_step * period;
    // Column j < q: x perturbed along direction j (the unit vector e_j, or
    // the basis column j); q: the period; q + 1: the parameter.
    let q = basis.map_or(n, |b| b.directions.ncols());
    let columns = if arclength { q + 2 } else { q + 1 };
    // Each column: the difference quotient and the rhs evaluations it took.
    let results: Vec<Result<(Vec<f64>, u64), DynamicsError>> = (0..columns)
        .into_par_iter()
        .map(|j| {
            let mut xp = x.to_vec();
            let (mut t, mut m) = (period, mu);
            let h = if j < q {
                match basis {
                    None => {
                        let h = settings.fd_step * (scales.state + x[j].abs());
                        xp[j] += h;
                        h
                    }
                    Some(b) => {
                        perturb(&mut xp, b.directions.column(j).as_slice(), scales, settings)
                    }
                }
            } else if j == q {
                t += h_period;
                h_period
            } else {
                m += h_mu;
                h_mu
            };
            let (e, evaluations) = flow_map::map(system, m, &xp, t, mesh, |_| {})?;
            let column = e.iter().zip(end).map(|(a, b)| (a - b) / h).collect();
            Ok((column, evaluations))
        })
        .collect();
    let mut a = DMatrix::zeros(n + 2, n + 2);
    // M times the directions: M itself without a basis.
    let mut w = DMatrix::zeros(n, q);
    for (j, r) in results.into_iter().enumerate() {
        let (column, evaluations) = r?;
        work.rhs_evaluations += evaluations;
        work.steps_accepted += mesh.steps() as u64;
        work.simulated_time += period;
        for i in 0..n {
            if j < q {
                w[(i, j)] = column[i];
            } else {
                a[(i, n + j - q)] = column[i];
            }
        }
    }
    let (monodromy, next_basis, invariance) = match basis {
        None => {
            let next = Subspace::dominant(&w, settings, mu);
            (w, next, 0.0)
        }
        Some(v) => subspace_monodromy(w, v, settings, mu),
    };
    for i in 0..n {
        for j in 0..n {
            a[(i, j)] = monodromy[(i, j)] - if i == j { 1.0 } else { 0.0 };
        }
    }
    a[(n, p)] = 1.0;
    if arclength {
        let e0 = system.equilibrium(mu)?[p];
        let e1 = system.equilibrium(mu + h_mu)?[p];
        a[(n, n + 1)] = -(e1 - e0) / h_mu;
    }
    set_closure_row(&mut a, closure, scales, n);
    Ok(Jacobian {
        newton: a,
        monodromy,
        built_at: 0.0,
        with_parameter: arclength,
        basis: next_basis,
        subspace: basis.is_some(),
        invariance,
    })
}

/// Moves `x` along the unit direction `d` by the unit vectors' difference
/// step, fd_step × (s_x + Σ|d_i||x_i|) (for d = e_j: fd_step × (s_x +
/// |x_j|)), and returns the step.
pub(super) fn perturb(
    x: &mut [f64],
    d: &[f64],
    scales: &Scales,
    settings: &ShootingSettings,
) -> f64 {
    let size: f64 = d.iter().zip(x.iter()).map(|(a, b)| a.abs() * b.abs()).sum();
    let h = settings.fd_step * (scales.state + size);
    for (xi, di) in x.iter_mut().zip(d) {
        *xi += h * di;
    }
    h
}

/// The number of basis directions for multipliers of moduli `moduli`: those
/// above `subspace_threshold` plus `subspace_guard`.
pub(super) fn dominant_count(
    moduli: impl Iterator<Item = f64>,
    settings: &ShootingSettings,
) -> usize {
    moduli.filter(|m| *m > settings.subspace_threshold).count() + settings.subspace_guard
}

/// The last row of Newton's matrix: e_μ (fixed parameter) or the weighted tangent.
pub(super) fn set_closure_row(
    a: &mut DMatrix<f64>,
    closure: &Closure<'_>,
    scales: &Scales,
    n: usize,
) {
    match closure {
        Closure::FixedParameter => {
            for j in 0..n + 2 {
                a[(n + 1, j)] = 0.0;
            }
            a[(n + 1, n + 1)] = 1.0;
        }
        Closure::Arclength { tangent, .. } => {
            let weights = scales.weights(n);
            for j in 0..n + 2 {
                a[(n + 1, j)] = tangent[j] * weights[j];
            }
        }
    }
}

/// Broyden's update of the map rows (0..n) of Newton's matrix `a` after the
/// step `delta` took the residual from `f_prev` to `f` (`correct` docs).
pub(super) fn broyden_update(
    a: &mut DMatrix<f64>,
    delta: &DVector<f64>,
    f: &DVector<f64>,
    f_prev: &DVector<f64>,
    weights: &[f64],
    n: usize,
) {
    let w2d: Vec<f64> = delta.iter().zip(weights).map(|(d, w)| d * w * w).collect();
    let denom: f64 = delta.iter().zip(&w2d).map(|(d, e)| d * e).sum();
    if !(denom.is_finite() && denom > 0.0) {
        return;
    }
    let ad = &*a * delta;
    for i in 0..n {
        let r = (f[i] - f_prev[i] - ad[i]) / denom;
        if r == 0.0 {
            continue;
        }
        for (j, e) in w2d.iter().enumerate() {
            a[(i, j)] += r * e;
        }
    }
}
