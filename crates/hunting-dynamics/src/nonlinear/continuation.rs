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
//! with the cap divided by 4, until the three points around the fold are
//! spaced by at most `fold_step` (needed on the car, whose branch turns
//! sharply at the fold).
//!
//! The fold is where μ along the branch turns from decreasing to increasing.
//! It is located by the quadratic μ(a) through the three points around the
//! smallest μ (a the primary amplitude); at a fold μ(a) is locally quadratic
//! (Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., §3.3 and
//! §10.2), so the error is O(Δa³) for point spacing Δa. The Floquet
//! multipliers tell the branches apart: above the fold the stable cycle has
//! all nontrivial multipliers inside the unit circle, past it one leaves
//! through +1 (Kuznetsov §1.5, §4.3).
//!
//! Measured on the default car (tests/it/nonlinear/shooting_car.rs, rtol
//! 1e-8, fd_step 1e-5, 2-core machine with two such runs at once):
//! situation A, fold 251.02 km/h at 3.22 mm (path following 250.27 km/h),
//! 26 points, 4.9e7 rhs evaluations, 534 s; situation C, fold 310.29 km/h at
//! 1.38 mm, 0.25 km/h below the linear 310.54 km/h (path following 304.50
//! km/h, decided by trend), 15 points, 6.2e6 rhs evaluations, 69 s. In C the
//! stable branch is nearly flat (1.39 mm from 320 to 310.3 km/h) and turns
//! sharply; the unstable branch runs almost vertically at 310.3–310.5 km/h
//! down to the Hopf point with multipliers ≈ 1, which is why transients near
//! it are so slow. On the car the finite-difference M is noisy (the trivial
//! multiplier comes out 0.92–1.18 instead of 1), so `stable` is unreliable
//! where the largest multiplier is within ≈ 0.2 of 1; the fold itself comes
//! from the turn in μ, not from the multipliers.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::integrator::Work;
use super::shooting::{Closure, Orbit, Scales, ShootingSettings, ShootingStart, correct};
use super::{ParametrisedSystem, RunStats};
use crate::DynamicsError;

/// Where the continuation stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchEnd {
    /// `points_after_fold` points past the fold were computed.
    PastFold,
    /// The parameter fell below `min_parameter`.
    MinParameter,
    /// The amplitude fell below `min_amplitude_fraction` of the start's.
    Collapsed,
    /// `max_points` reached.
    MaxPoints,
    /// The step fell below `min_step` after the fold was found.
    Stalled,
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
        parameter: settings.parameter_scale.unwrap_or(0.1 * mu0.abs().max(1.0)),
    };
    let weights = scales.weights(n);
    let mut work = Work::default();

    let first = correct(
        system,
        (&start.state, start.period, mu0),
        &Closure::FixedParameter,
        &scales,
        settings,
        &mut work,
    )?;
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
            &mut work,
        ) {
            Ok(orbit) => break orbit,
            Err(e) => {
                ds /= 2.0;
                if ds < settings.min_step {
                    return Err(stalled(mu, 1, ds, e));
                }
            }
        }
    };
    let mut branch = vec![first, second];
    let mut fold_index: Option<usize> = None;
    // Largest step now: `max_step`, cut by 4 each time a fold is passed with
    // a step above `fold_step` (the branch is then recomputed from the point
    // before the fold, so the three points around it are close).
    let mut step_cap = settings.max_step;
    let end = loop {
        let k = branch.len();
        if let Some(i) = fold_index
            && k - 1 - i >= settings.points_after_fold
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
        while ds >= settings.min_step {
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
            };
            match correct(system, guess, &closure, &scales, settings, &mut work) {
                // Accepted only near the prediction: a corrector that moved
                // farther than the step itself has jumped to another branch
                // (measured on the car in crosswind: past the sharp fold a
                // long step converged onto the equilibrium, which satisfies
                // the shooting equations with any period). Seydel §4.6.
                Ok(orbit) if distance(&scaled(&orbit, &weights), &predicted, &weights) <= ds => {
                    accepted = Some(orbit);
                    break;
                }
                Ok(orbit) => {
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
        branch.push(orbit);
        if fold_index.is_none() && falling_before && rising_now {
            if step_cap > settings.fold_step && k >= 3 {
                // Back to the point before the fold, finer steps.
                branch.truncate(k - 1);
                step_cap = (step_cap / 4.0).max(settings.min_step);
                ds = ds.min(step_cap);
            } else {
                fold_index = Some(k - 1);
            }
        }
    };
    let fold = fold_index.map(|i| locate_fold(&branch[i - 1], &branch[i], &branch[i + 1]));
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
            newton_iterations: 1,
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
