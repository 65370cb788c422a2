//! Pseudo-arclength continuation of periodic orbits in the parameter and the
//! fold of limit cycles (the nonlinear critical speed) by shooting.
//!
//! Method (Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed.,
//! §4.4–4.5 and §7.3; Keller 1977): from the orbit at the start, one
//! natural-parameter step down gives a second point; then each step predicts
//! y = (x0, T, μ) along the secant through the last two points (in scaled
//! coordinates, `ShootingSettings`) and corrects it by Newton on the shooting
//! equations plus tangent · (y − y_pred) = 0, which passes the fold where a
//! natural-parameter continuation breaks down. Step control: halve after a
//! failed correction, grow by `step_growth` after one that took ≤ 3 Newton
//! iterations, stop below `min_step`; a corrected point farther than the
//! step from its prediction counts as failed (it jumped to another branch). When the fold is passed with a step
//! cap above `fold_step`, the branch is recomputed from the point before it
//! with the cap set to `fold_step`, so that the three points around the fold
//! are spaced by at most `fold_step` (needed on the car, whose branch turns
//! sharply at the fold). Going there at once rather than in steps of ¼ (as
//! before issue 12) saves one recomputation: on the nine cases of
//! `tests/it/equivalence.rs` 6 % fewer rhs evaluations in all, the folds
//! within 0.01 km/h of the ¼-step values but one (0.17 km/h).
//!
//! The fold is where μ along the branch turns from decreasing to increasing.
//! It is located by the quadratic μ(a) through the three points around the
//! smallest μ (a the primary amplitude); at a fold μ(a) is locally quadratic
//! (Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., §3.3 and
//! §10.2), so the error is O(Δa³) for point spacing Δa.
//!
//! **Wiggles.** Where the branch runs nearly vertically (dμ/da ≈ 0 over a
//! stretch before the fold), μ along the computed points can turn up by a few
//! thousandths of a km/h and fall again. Measured on L49 case 7, situation B
//! (shooting on the mesh of DOPRI5 with PI control): μ rose by 0.006 km/h at
//! 1.87 mm, where the multipliers of the orbits alternate about 1 (0.994,
//! 1.012), and the branch then fell 0.44 km/h further to its fold at
//! 453.80 km/h, past which the orbits are stable (0.89, 0.75). Such a turn is
//! not the fold: when a point after it lies below it, the turn is dropped and
//! the continuation goes on to the next one. It stops only when the last
//! `points_after_fold` points past the turn all rise, each above the one
//! before: a branch that turns down again may still fall below the turn. Measured
//! on the L49 study (issue 12): in 4 of the 147 jobs the three points after a turn
//! rose and fell again without falling below it, and the branch then fell further
//! (case 6, B: the turn at 399.11 km/h, the points after it 399.116, 399.142 and
//! 399.127 km/h with multipliers 0.985, 1.0002 and 1.019, then the fold at
//! 398.83 km/h, past which the multipliers are 0.748): their folds are now
//! 0.03–0.27 km/h lower (cases 6, 17 and 28 in B, 43 in C), the other 143 the
//! same, and shooting's rhs evaluations grew by 0.6 %. The fold reported is then the
//! lowest speed of the branch's stable cycles, as the safety criterion asks,
//! not the first turn. The Floquet
//! multipliers tell the branches apart: above the fold the stable cycle has
//! all nontrivial multipliers inside the unit circle, past it one leaves
//! through +1 (Kuznetsov §1.5, §4.3).
//!
//! **Floquet multipliers** cost one finite-difference monodromy matrix (n + 1
//! integrations of the period map, or q + 1 on the dominant subspace:
//! shooting docs, "Subspace builds") each, more than the Newton corrections of
//! a point, so they are computed only at every `floquet_every`-th orbit, at
//! the first and the last and at the three around the fold. The stability of
//! the orbits between is inferred: where two computed orbits agree, the ones
//! between share their stability; where they disagree away from the fold (a
//! multiplier left the unit circle without a fold: a torus, period-doubling
//! or symmetry-breaking bifurcation of the cycles), the middle orbit is
//! computed, and so on until the change lies between neighbouring orbits
//! (`settle_stability`). So every change of stability on the branch is
//! located to one continuation step, as if all were computed, unless the
//! stability changes twice between two computed orbits (an interval of
//! instability, or of stability, shorter than `floquet_every` continuation
//! steps), which the inference cannot see; `floquet_every = 1` rules that out.
//! The steps are counted at the coarse cap: one taken at the fine cap near the
//! fold counts as `fold_step / max_step` of one, so the computed orbits lie as
//! far apart in arclength there as on the way to it (before issue 12's last
//! stop every 4th fine point had its multipliers, ten times as densely).
//! Measured on the L49 study: shooting's rhs evaluations 74.17 → 70.61 million,
//! every fold within 7e-4 km/h, the same methods, branches and cross-check
//! verdicts; in 12 of the 147 jobs 1 or 2 orbits beside a fold, where the
//! multipliers alternate about 1 (the wiggles above), are now inferred
//! unstable or stable from their neighbours instead of computed.
//!
//! Two starts: a cycle found by time integration ([`fold_by_shooting`]), or
//! the Hopf point itself ([`fold_from_hopf`]), from which the branch of the
//! cycles born there is followed down to the fold.
//!
//! Measured on the default car (default settings: the fixed-mesh period map
//! at rtol 1e-8, fd_step 1e-7; `hunting nonlinear`, release build, idle
//! 2-core machine): situation C, from the Hopf point at 310.54 km/h, fold
//! 310.30 km/h at 1.36 mm (19 orbits, 1.6e6 rhs evaluations, 2.2 s); from
//! path following's settled cycle at 316 km/h, fold 310.29 km/h (11 orbits,
//! 2.6e6 rhs evaluations). Situation B: fold 316.28 km/h, 0.2 km/h below the
//! linear 316.5 km/h (path following 308.2 km/h, by trend). Situation A,
//! from path following's cycles (the start docs of `refine_by_shooting`):
//! fold 251.02 km/h at 3.22 mm against 250.27 km/h by path following. In
//! crosswind the stable branch is nearly flat (1.39 mm from 320 to 310.3 km/h
//! in C) and turns sharply; the unstable branch runs almost vertically down
//! to the Hopf point with multipliers ≈ 1, which is why transients near it
//! are so slow. The trivial multiplier comes out within 3e-4 of 1 on cycles
//! clear of the flange and within 0.04 on cycles that run over the contact
//! table's kinks (situation A, 3.2 mm), where the period map is only
//! piecewise smooth; the largest nontrivial multiplier crosses 1 exactly at
//! the fold in both.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::integrator::Work;
use super::shooting::{
    Closure, Jacobian, Orbit, Scales, ShootingSettings, ShootingStart, Subspace,
    compute_multipliers, correct, primary_index,
};
use super::{ParametrisedSystem, RunStats};
use crate::DynamicsError;
use crate::linear::eigen;
use crate::numerics::finite_difference_jacobian;

/// Where the continuation stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchEnd {
    /// `points_after_fold` points past the fold were computed, each above the one before.
    PastFold,
    /// The parameter fell below `min_parameter`.
    MinParameter,
    /// The amplitude fell below `min_amplitude_fraction` of the start's.
    Collapsed,
    /// `max_points` reached.
    MaxPoints,
    /// The step fell below `min_step` after the fold was found.
    Stalled,
    /// From a Hopf start ([`fold_from_hopf`]) the parameter rose with the
    /// amplitude: the Hopf bifurcation is supercritical, its cycles exist
    /// only above the Hopf point and this branch has no fold below it.
    Supercritical,
}

/// The fold of limit cycles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fold {
    /// Parameter at the fold (for the car: the nonlinear critical speed, m/s),
    /// from the quadratic through the three points around it.
    pub parameter: f64,
    /// Primary amplitude at the fold (m for the car).
    pub amplitude: f64,
    /// Smallest parameter among the computed points: the quadratic's vertex
    /// lies at or below it.
    pub lowest_computed: f64,
}

/// What shooting and continuation produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShootingResult {
    /// The fold, `None` if the continuation stopped before it.
    pub fold: Option<Fold>,
    pub end: BranchEnd,
    /// Names of the observables, in the order of `Orbit::amplitudes`.
    pub observables: Vec<String>,
    /// The orbits in continuation order (stable branch first).
    pub branch: Vec<Orbit>,
    /// Integration work in total (wall time included).
    pub stats: RunStats,
}

/// The fold of the branch of limit cycles through `start`, by shooting and
/// pseudo-arclength continuation toward lower parameter (module docs).
///
/// `start` is a guess of an orbit, e.g. from [`ShootingStart::by_simulation`]
/// at a parameter where the hunting cycle is the attractor. The start must
/// converge; later failures shorten the step, and a stall before the fold is
/// an error (`ContinuationStalled`, with the last Newton error).
pub fn fold_by_shooting<S: ParametrisedSystem + ?Sized>(
    system: &S,
    start: &ShootingStart,
    settings: &ShootingSettings,
) -> Result<ShootingResult, DynamicsError> {
    settings.validate()?;
    let clock = Instant::now();
    let n = system.dim();
    if start.state.len() != n {
        return Err(DynamicsError::StateLength {
            expected: n,
            found: start.state.len(),
        });
    }
    let mu0 = start.parameter;
    let eq0 = system.equilibrium(mu0)?;
    let size = start
        .state
        .iter()
        .zip(&eq0)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    if !(size > 0.0 && start.period > 0.0) {
        return Err(DynamicsError::InvalidSetting {
            field: "shooting start",
            value: size.min(start.period),
            expected: "a state away from the equilibrium and a positive period",
        });
    }
    let scales = Scales {
        state: size,
        period: start.period,
        parameter: settings
            .parameter_scale
            .unwrap_or(super::shooting::DEFAULT_PARAMETER_SCALE * mu0.abs().max(1.0)),
    };
    let mut work = Work::default();

    let (first, mut jacobian) = correct(
        system,
        (&start.state, start.period, mu0),
        &Closure::FixedParameter,
        &scales,
        settings,
        None,
        true,
        &mut work,
    )?;
    if first.max_multiplier >= 1.0 + settings.stable_start_margin {
        return Err(DynamicsError::UnstableStart {
            parameter: first.parameter,
            multiplier: first.max_multiplier,
        });
    }
    let amplitude0 = first.amplitudes.first().copied().unwrap_or(0.0);
    // Second point: a natural-parameter step down, halved until it converges.
    let mut ds = settings.initial_step;
    let second = loop {
        let mu = first.parameter - ds * scales.parameter;
        match correct(
            system,
            (&first.state, first.period, mu),
            &Closure::FixedParameter,
            &scales,
            settings,
            Some(&jacobian),
            false,
            &mut work,
        ) {
            Ok((orbit, j)) => {
                jacobian = j;
                break orbit;
            }
            Err(e) => {
                ds /= 2.0;
                if ds < settings.min_step {
                    return Err(stalled(mu, 1, ds, e));
                }
            }
        }
    };
    run_branch(
        system,
        vec![first, second],
        jacobian,
        &scales,
        amplitude0,
        ds,
        settings,
        work,
        clock,
    )
}

/// The continuation loop from the first two points of a branch (module docs).
#[allow(clippy::too_many_arguments)]
fn run_branch<S: ParametrisedSystem + ?Sized>(
    system: &S,
    mut branch: Vec<Orbit>,
    mut jacobian: Jacobian,
    scales: &Scales,
    amplitude0: f64,
    mut ds: f64,
    settings: &ShootingSettings,
    mut work: Work,
    clock: Instant,
) -> Result<ShootingResult, DynamicsError> {
    let n = system.dim();
    let weights = scales.weights(n);
    let mut fold_index: Option<usize> = None;
    // Largest step now: `max_step`, then `fold_step` once a fold was passed
    // with a larger step (the branch is then recomputed from the point before
    // the fold, so the three points around it are close).
    let mut step_cap = settings.max_step;
    // The index from which the points are computed at the fine cap.
    let mut fine_from: Option<usize> = None;
    let end = loop {
        let k = branch.len();
        // Past the fold once `points_after_fold` points rise after it, each above the
        // one before: a branch that turns down again may still fall below the turn (a
        // wiggle, module docs), so the continuation goes on while it does.
        if let Some(i) = fold_index
            && k - 1 - i >= settings.points_after_fold
            && branch[k - 1 - settings.points_after_fold..]
                .windows(2)
                .all(|w| w[1].parameter > w[0].parameter)
        {
            break BranchEnd::PastFold;
        }
        if k >= settings.max_points {
            break BranchEnd::MaxPoints;
        }
        let (a, b) = (&branch[k - 2], &branch[k - 1]);
        if b.parameter < settings.min_parameter {
            break BranchEnd::MinParameter;
        }
        if b.amplitudes.first().copied().unwrap_or(0.0)
            < settings.min_amplitude_fraction * amplitude0
        {
            break BranchEnd::Collapsed;
        }
        let ya = scaled(a, &weights);
        let yb = scaled(b, &weights);
        let chord: Vec<f64> = yb.iter().zip(&ya).map(|(b, a)| b - a).collect();
        let norm = chord.iter().map(|c| c * c).sum::<f64>().sqrt();
        let tangent: Vec<f64> = chord.iter().map(|c| c / norm).collect();
        let mut accepted = None;
        let mut last_error = None;
        let last_computed = branch.iter().rposition(|o| o.multipliers_computed);
        // Points since the last one with multipliers, each step at the fine cap counted
        // as fold_step / max_step of one (`ShootingSettings::floquet_every`). The count
        // is compared with 1e-9 to spare: ten fine steps of 0.1 sum to 1 − 1e-16.
        let steps_since = |i: usize| -> f64 {
            (i + 1..=k)
                .map(|j| match fine_from {
                    Some(f) if j >= f => settings.fold_step / settings.max_step,
                    _ => 1.0,
                })
                .sum()
        };
        let floquet = settings.floquet_every == 1
            || last_computed.is_none_or(|i| steps_since(i) >= settings.floquet_every as f64 - 1e-9);
        while ds >= settings.min_step {
            if work.rhs_evaluations > settings.max_rhs_evaluations {
                return Err(DynamicsError::ShootingBudget {
                    parameter: b.parameter,
                    points: k,
                    evaluations: work.rhs_evaluations,
                });
            }
            let predicted: Vec<f64> = yb
                .iter()
                .zip(&tangent)
                .zip(&weights)
                .map(|((y, t), w)| (y + ds * t) / w)
                .collect();
            let guess = (&predicted[..n], predicted[n], predicted[n + 1]);
            let closure = Closure::Arclength {
                tangent: &tangent,
                predicted: &predicted,
                radius: 2.0 * ds,
            };
            match correct(
                system,
                guess,
                &closure,
                scales,
                settings,
                Some(&jacobian),
                floquet,
                &mut work,
            ) {
                // Accepted only near the prediction: a corrector that moved
                // farther than the step itself has jumped to another branch
                // (measured on the car in crosswind: past the sharp fold a
                // long step converged onto the equilibrium, which satisfies
                // the shooting equations with any period). Seydel §4.6.
                Ok((orbit, j))
                    if distance(&scaled(&orbit, &weights), &predicted, &weights) <= ds =>
                {
                    accepted = Some(orbit);
                    jacobian = j;
                    break;
                }
                Ok((orbit, _)) => {
                    last_error = Some(DynamicsError::ShootingDiverged {
                        parameter: orbit.parameter,
                        iterations: orbit.newton_iterations,
                        residual: distance(&scaled(&orbit, &weights), &predicted, &weights),
                    });
                    ds /= 2.0;
                }
                Err(e) => {
                    last_error = Some(e);
                    ds /= 2.0;
                }
            }
        }
        let Some(orbit) = accepted else {
            let e = last_error.expect("a failed correction");
            if fold_index.is_some() {
                break BranchEnd::Stalled;
            }
            return Err(stalled(b.parameter, k, ds, e));
        };
        if orbit.newton_iterations <= 3 {
            ds = (ds * settings.step_growth).min(step_cap);
        }
        let falling_before = b.parameter < a.parameter;
        let rising_now = orbit.parameter > b.parameter;
        // A turn that the branch falls below again within the points after it was a
        // wiggle, not the fold (module docs, "Wiggles"): the continuation goes on to the
        // next turn.
        if let Some(i) = fold_index
            && orbit.parameter < branch[i].parameter
        {
            fold_index = None;
        }
        branch.push(orbit);
        if fold_index.is_none() && falling_before && rising_now {
            if step_cap > settings.fold_step && k >= 3 {
                // Back to the point before the fold, finer steps.
                branch.truncate(k - 1);
                fine_from = Some(k - 1);
                step_cap = settings.fold_step.max(settings.min_step);
                ds = ds.min(step_cap);
            } else {
                fold_index = Some(k - 1);
            }
        }
    };
    let fold = fold_index.map(|i| locate_fold(&branch[i - 1], &branch[i], &branch[i + 1]));
    settle_stability(
        system,
        &mut branch,
        fold_index,
        scales,
        settings,
        jacobian.basis(),
        &mut work,
    )?;
    Ok(ShootingResult {
        fold,
        end,
        observables: system
            .observables()
            .iter()
            .map(|o| o.name.clone())
            .collect(),
        branch,
        stats: RunStats::from_work(&work, clock.elapsed().as_secs_f64()),
    })
}

/// The branch of periodic orbits born at the Hopf point `hopf` (for the car:
/// the linear critical speed, m/s) and its fold, by shooting and continuation.
///
/// Method (Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed.,
/// §7.6.3; Kuznetsov §3.4 and §10.2): at the Hopf point the Jacobian has the
/// pair λ = ±iω with eigenvector v, and the small cycles are
/// x ≈ x_e + ε Re(v e^{iωt}), period 2π/ω. The first two orbits are the ones
/// whose deviation from x_e, projected on u = Re(v e^{iθ}) (the phase θ puts
/// the primary observable on its upward crossing), equals ε = `amplitude` and
/// 2 `amplitude` — a pseudo-arclength closure along u with the parameter free,
/// so the corrector finds where on the branch that amplitude is, below the
/// Hopf point (subcritical) or above it (supercritical). If the parameter
/// rises from the first orbit to the second, the branch is supercritical
/// (`BranchEnd::Supercritical`, no fold); else the continuation goes on as in
/// [`fold_by_shooting`] to the fold, where the unstable cycles born at the
/// Hopf point meet the stable hunting cycles.
///
/// Why this start: it does not need a stable cycle from time integration, the
/// small cycles near the Hopf point stay clear of the flange and the contact
/// table's kinks (short meshes, accurate multipliers), and it follows exactly
/// the branch that the linear instability belongs to. `amplitude` is the
/// primary amplitude of the first orbit; the state scale of the continuation
/// is 10 × that (the fold's amplitude is expected a few times larger).
pub fn fold_from_hopf<S: ParametrisedSystem + ?Sized>(
    system: &S,
    hopf: f64,
    amplitude: f64,
    settings: &ShootingSettings,
) -> Result<ShootingResult, DynamicsError> {
    settings.validate()?;
    if !(amplitude.is_finite() && amplitude > 0.0) {
        return Err(DynamicsError::InvalidSetting {
            field: "hopf amplitude",
            value: amplitude,
            expected: "a positive amplitude",
        });
    }
    let clock = Instant::now();
    let n = system.dim();
    let p = primary_index(system)?;
    let xe = system.equilibrium(hopf)?;
    let jac = finite_difference_jacobian(n, &xe, |x, dx| system.rhs(hopf, x, dx))?;
    let (values, vectors) = eigen(&jac, hopf)?;
    let Some(k) = (0..values.len())
        .filter(|&k| values[k].im > 0.0)
        .max_by(|&a, &b| values[a].re.total_cmp(&values[b].re))
    else {
        return Err(DynamicsError::NoHopfPair { parameter: hopf });
    };
    let omega = values[k].im;
    let v = &vectors[k];
    // x_p − x_e,p = |v_p| cos(ωt + θ + arg v_p): zero and rising at t = 0 for
    // θ + arg v_p = −π/2.
    let (vp_re, vp_im) = v[p];
    let vp = vp_re.hypot(vp_im);
    if vp == 0.0 {
        return Err(DynamicsError::NoHopfPair { parameter: hopf });
    }
    let theta = -std::f64::consts::FRAC_PI_2 - vp_im.atan2(vp_re);
    let (sin, cos) = theta.sin_cos();
    // u = Re(v e^{iθ}), scaled to unit primary amplitude.
    let u: Vec<f64> = v
        .iter()
        .map(|(re, im)| (re * cos - im * sin) / vp)
        .collect();
    let u_norm = u.iter().map(|c| c * c).sum::<f64>().sqrt();
    let period = 2.0 * std::f64::consts::PI / omega;
    let scales = Scales {
        state: 10.0 * amplitude * u_norm,
        period,
        parameter: settings
            .parameter_scale
            .unwrap_or(super::shooting::DEFAULT_PARAMETER_SCALE * hopf.abs().max(1.0)),
    };
    let weights = scales.weights(n);
    let mut tangent: Vec<f64> = u.iter().zip(&weights).map(|(c, w)| c * w).collect();
    tangent.extend([0.0, 0.0]);
    let t_norm = tangent.iter().map(|c| c * c).sum::<f64>().sqrt();
    tangent.iter_mut().for_each(|c| *c /= t_norm);
    let mut work = Work::default();
    let mut jacobian: Option<Jacobian> = None;
    let mut orbits = Vec::new();
    for eps in [amplitude, 2.0 * amplitude] {
        let mut predicted: Vec<f64> = xe.iter().zip(&u).map(|(e, c)| e + eps * c).collect();
        predicted.extend([period, hopf]);
        let closure = Closure::Arclength {
            tangent: &tangent,
            predicted: &predicted,
            radius: f64::INFINITY,
        };
        let (orbit, j) = correct(
            system,
            (&predicted[..n], period, hopf),
            &closure,
            &scales,
            settings,
            jacobian.as_ref(),
            false,
            &mut work,
        )?;
        // A corrector that fell onto the equilibrium (amplitude ≈ 0) has not
        // found the branch.
        let a = orbit.amplitudes.first().copied().unwrap_or(0.0);
        if a.is_nan() || a <= 0.5 * eps {
            return Err(DynamicsError::ShootingDiverged {
                parameter: orbit.parameter,
                iterations: orbit.newton_iterations,
                residual: a / eps,
            });
        }
        jacobian = Some(j);
        orbits.push(orbit);
    }
    let jacobian = jacobian.expect("two orbits");
    let observables = system
        .observables()
        .iter()
        .map(|o| o.name.clone())
        .collect();
    if orbits[1].parameter > orbits[0].parameter {
        settle_stability(
            system,
            &mut orbits,
            None,
            &scales,
            settings,
            jacobian.basis(),
            &mut work,
        )?;
        return Ok(ShootingResult {
            fold: None,
            end: BranchEnd::Supercritical,
            observables,
            branch: orbits,
            stats: RunStats::from_work(&work, clock.elapsed().as_secs_f64()),
        });
    }
    run_branch(
        system,
        orbits,
        jacobian,
        &scales,
        0.0,
        settings.initial_step,
        settings,
        work,
        clock,
    )
}

/// The stability of every orbit on the branch (module docs, "Floquet
/// multipliers"): multipliers at the first and last orbits and the three
/// around the fold; where two computed orbits disagree with uncomputed ones
/// between them, the middle one is computed, until every disagreement is
/// between neighbours; the rest inherit the stability of the computed orbits
/// on either side, which then agree.
fn settle_stability<S: ParametrisedSystem + ?Sized>(
    system: &S,
    branch: &mut [Orbit],
    fold_index: Option<usize>,
    scales: &Scales,
    settings: &ShootingSettings,
    basis: Option<&Subspace>,
    work: &mut Work,
) -> Result<(), DynamicsError> {
    let Some(last) = branch.len().checked_sub(1) else {
        return Ok(());
    };
    let mut must = vec![0, last];
    if let Some(f) = fold_index {
        must.extend([f.saturating_sub(1), f, (f + 1).min(last)]);
    }
    // Every build here uses the continuation's last subspace; where that was spent
    // (`subspace_reuse`), the first build here is made column by column and its fresh
    // subspace serves the others. Before, each of them took the n + 1 columns then
    // (L49 case 39, B: five column builds, 221 k of shooting's 541 k rhs evaluations).
    let mut basis = basis.cloned();
    let mut multipliers = |orbit: &mut Orbit, work: &mut Work| -> Result<(), DynamicsError> {
        let next = compute_multipliers(system, orbit, scales, settings, basis.as_ref(), work)?;
        if basis.is_none() {
            basis = next;
        }
        Ok(())
    };
    for i in must {
        if !branch[i].multipliers_computed {
            multipliers(&mut branch[i], work)?;
        }
    }
    loop {
        let computed: Vec<usize> = (0..=last)
            .filter(|&i| branch[i].multipliers_computed)
            .collect();
        let split = computed
            .windows(2)
            .find(|w| w[1] > w[0] + 1 && branch[w[0]].stable != branch[w[1]].stable);
        let Some(w) = split else {
            break;
        };
        let middle = (w[0] + w[1]) / 2;
        multipliers(&mut branch[middle], work)?;
    }
    let mut previous = 0;
    for i in 1..=last {
        if branch[i].multipliers_computed {
            for k in previous + 1..i {
                branch[k].stable = branch[previous].stable;
            }
            previous = i;
        }
    }
    Ok(())
}

fn stalled(parameter: f64, points: usize, step: f64, source: DynamicsError) -> DynamicsError {
    DynamicsError::ContinuationStalled {
        parameter,
        points,
        step,
        source: Box::new(source),
    }
}

/// Euclidean distance between scaled `a` and raw `b` (scaled by `weights`).
fn distance(a: &[f64], b: &[f64], weights: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(weights)
        .map(|((a, b), w)| (a - b * w).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// y = (x, T, μ) of an orbit in scaled coordinates.
fn scaled(orbit: &Orbit, weights: &[f64]) -> Vec<f64> {
    orbit
        .state
        .iter()
        .copied()
        .chain([orbit.period, orbit.parameter])
        .zip(weights)
        .map(|(y, w)| y * w)
        .collect()
}

/// Vertex of the quadratic μ(a) through three points (Lagrange form), or the
/// middle point when the amplitudes do not separate them.
fn locate_fold(p0: &Orbit, p1: &Orbit, p2: &Orbit) -> Fold {
    let a = [p0, p1, p2].map(|p| p.amplitudes.first().copied().unwrap_or(0.0));
    let m = [p0, p1, p2].map(|p| p.parameter);
    let lowest_computed = m.iter().copied().fold(f64::INFINITY, f64::min);
    let fallback = Fold {
        parameter: p1.parameter,
        amplitude: a[1],
        lowest_computed,
    };
    // μ = c0 + c1 a + c2 a² by divided differences.
    let (d01, d12, d02) = (a[1] - a[0], a[2] - a[1], a[2] - a[0]);
    if d01 == 0.0 || d12 == 0.0 || d02 == 0.0 {
        return fallback;
    }
    let f01 = (m[1] - m[0]) / d01;
    let f12 = (m[2] - m[1]) / d12;
    let c2 = (f12 - f01) / d02;
    if c2 == 0.0 || !c2.is_finite() {
        return fallback;
    }
    // Newton form: μ = m0 + f01 (a − a0) + c2 (a − a0)(a − a1); dμ/da = 0 at
    let vertex = (c2 * (a[0] + a[1]) - f01) / (2.0 * c2);
    let (lo, hi) = (
        a.iter().copied().fold(f64::INFINITY, f64::min),
        a.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    if !(lo..=hi).contains(&vertex) {
        return fallback;
    }
    let parameter = m[0] + f01 * (vertex - a[0]) + c2 * (vertex - a[0]) * (vertex - a[1]);
    Fold {
        parameter,
        amplitude: vertex,
        lowest_computed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nonlinear::shooting::Multiplier;

    fn point(parameter: f64, amplitude: f64) -> Orbit {
        Orbit {
            parameter,
            period: 1.0,
            state: vec![],
            amplitudes: vec![amplitude],
            trivial_multiplier: Multiplier { re: 1.0, im: 0.0 },
            max_multiplier: 0.5,
            stable: true,
            multipliers_computed: true,
            newton_iterations: 1,
            mesh_steps: 1,
        }
    }

    #[test]
    fn the_fold_of_a_parabola_is_its_vertex() {
        // μ = 2 (a − 0.7)² − 0.25: vertex at a = 0.7, μ = −0.25, exact for a quadratic.
        let mu = |a: f64| 2.0 * (a - 0.7) * (a - 0.7) - 0.25;
        let fold = locate_fold(
            &point(mu(0.9), 0.9),
            &point(mu(0.75), 0.75),
            &point(mu(0.6), 0.6),
        );
        assert!((fold.parameter + 0.25).abs() < 1e-14, "{fold:?}");
        assert!((fold.amplitude - 0.7).abs() < 1e-14, "{fold:?}");
        assert_eq!(fold.lowest_computed, mu(0.75));
    }
}
