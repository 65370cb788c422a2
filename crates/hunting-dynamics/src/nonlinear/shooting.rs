//! Periodic orbits by single shooting: Newton's method on (x0, T, μ) with a
//! Poincaré-section phase condition, the monodromy matrix by finite
//! differences of the fixed-mesh period map (`flow_map`), and Floquet multipliers.
//!
//! Method (Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed.,
//! §7.3 and §7.5; Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd
//! ed., §10.3.1): a periodic orbit of period T through x0 solves
//! φ(T, x0; μ) − x0 = 0, where φ is the flow. The period is fixed by a phase
//! condition; here a Poincaré section through the equilibrium,
//! g = x0[p] − x_e[p](μ) = 0, with p the primary observable (the orbit is
//! started on an upward crossing of it, so the corrector stays there).
//! Newton's matrix is
//!
//! ```text
//! [ M − I        f(φ)   ∂φ/∂μ      ]
//! [ e_pᵀ         0      −∂x_e[p]/∂μ ]
//! [ last row: e_μᵀ (fixed μ) or the arclength tangent (continuation) ]
//! ```
//!
//! with M = ∂φ/∂x0 the monodromy matrix, here by forward differences (one
//! integration per state component, Seydel §7.5.1, or per direction of its
//! dominant subspace, "Subspace builds" below) of the period map Φ on a
//! mesh adapted once per point (`flow_map`: internal numerical
//! differentiation), so that the differences carry no error-control noise;
//! the columns are integrated in parallel on the current rayon pool. The
//! eigenvalues of M are the Floquet multipliers: one is 1 (the direction
//! along the orbit), and the orbit is stable when all others lie inside the
//! unit circle (Seydel §7.4; Kuznetsov §1.5).
//!
//! **Subspace builds.** Most of the car's 52 multipliers are tiny (measured
//! on the default car in B: 17 of them above 0.01, the rest below 0.004, down
//! to 1e-30; the fast modes die out within a period), so after the first
//! matrix of a continuation, built column by column, the next ones take only
//! the directional derivatives MV along the eigenvectors V of the q largest
//! multipliers (those above `subspace_threshold` and `subspace_guard` more;
//! q = 22 on the car), and set M ≈ (MV) L, with L the matching rows of the
//! inverse of the whole eigenvector basis: the spectral projector P = V L
//! onto the dominant subspace along the others, so (MV) L is M with the small
//! multipliers set to 0. This is the low-rank Newton matrix of the
//! Newton–Picard method (Lust, Roose, Spence & Champneys, SIAM J. Sci.
//! Comput. 19, 1998; there with an orthogonal projection), q + 2
//! integrations instead of n + 2. The projection must be the spectral one:
//! the car's M is far from normal (Frobenius norm 130–230 with every
//! multiplier ≤ 1.2), and measured on the default car in B, the chord
//! iteration with the orthogonal projection VVᵀ onto the same V contracts
//! only by 0.18–0.34 per iteration (the stale V's small tilt is amplified by
//! that norm and by 1/(1 − ρ) of the multipliers near 1), with the spectral
//! projector of the first point by 0.003–0.012 along the whole branch (the
//! column-by-column chord: ≈ 0.1). V and L stay those of the column-by-column
//! build (only its eigenvectors give L); that build is made afresh when the
//! subspace has served `subspace_reuse` builds, when the dominant Ritz values
//! of LMV with the guard no longer fit in q, when MV leaves span V by more
//! than `subspace_residual` (‖MV − V LMV‖_F / ‖MV‖_F), and when a fresh
//! subspace matrix does not reduce the residual. The multipliers of a
//! subspace build are the eigenvalues of LMV (the Ritz values of the oblique
//! projection; the others are 0). Measured against the column-by-column
//! matrix at the same orbits (every subspace build of the default car's A/B/C
//! runs): within 4e-4 up
//! to a residual of 2.5e-2, wrong (residual ≥ 0.5) only on orbits of another
//! branch, where the residual sends the build back to the columns. Near a fold,
//! where the trivial and the radial multiplier nearly coincide, they differ by
//! up to 2.5e-3 (L49 case 40, C, residual 2.6e-3), within the column-by-column
//! values' own uncertainty there (`TRIVIAL_WINDOW` docs). Effect on
//! the default car (`hunting nonlinear`, A/B/C): shooting's rhs evaluations
//! 0.90/0.79/1.10 → 0.52/0.45/0.61 million, the folds within 2e-4 km/h, the
//! same points.
//!
//! To save integrations the Jacobian is kept between Newton iterations and
//! from one continuation point to the next (chord method), with Broyden's
//! rank-one update after every step (`correct`), while the scaled residual
//! falls by at least the factor `chord_contraction` per iteration and that
//! rate reaches the tolerance within `max_newton_iterations`; it is rebuilt
//! otherwise. A correction whose freshly built matrix does not reduce the
//! residual, or whose iterate leaves the continuation step's neighbourhood,
//! stops at once as diverged (the continuation then halves its step).

use std::ops::ControlFlow;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use rayon::prelude::*;

use super::flow_map::{self, Mesh};
use super::integrator::{Work, integrate};
use super::{IntegratorSettings, ParametrisedSystem};
use crate::DynamicsError;

/// Default parameter scale of the arclength, as a fraction of |μ_start| (for the car
/// ≈ 30 m/s at 100 m/s). Measured on the default car after issue 10 (`hunting
/// nonlinear`, A/B/C, fold in km/h and rhs evaluations of the continuation from
/// the Hopf point): at 0.1 377.37 / 368.42 / 351.41 with 2.4e6 / 1.5e6 / 4.2e6; at
/// 0.3 377.33 / 368.42 / 351.39 with 1.9e6 / 1.4e6 / 2.1e6; at 0.6 B and C as at
/// 0.3. The larger scale takes longer steps along the nearly flat stable branch
/// and turns the sharp crosswind fold without stalling; the folds move by at most
/// 0.04 km/h, below the 0.1 km/h of the linear search.
pub const DEFAULT_PARAMETER_SCALE: f64 = 0.3;

/// Settings of shooting and of the continuation in the parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShootingSettings {
    /// Integrator that adapts the mesh of the period map (`flow_map`) and
    /// samples the amplitudes. Default DOPRI5 at rtol 1e-7, atol 1e-10 (the
    /// car's displacements are ~1e-3 m, so atol is ~1e-7 of them): the map's
    /// global error, hence the error of the fold, is of the order of rtol.
    /// Measured on the default car after issue 10 (`hunting nonlinear`, A/B/C):
    /// the folds at rtol 1e-7 and 1e-8 agree to 0.01 km/h (377.37/377.37,
    /// 368.42/368.42, 351.41/351.42 km/h), and 1e-7 needs 35–50 % fewer rhs
    /// evaluations (2.4e6 against 3.8e6 in A), so the mesh is accuracy-limited
    /// at 1e-8. The sample interval sets the resolution of the amplitudes.
    pub integrator: IntegratorSettings,
    /// Relative finite-difference step for the monodromy matrix: component j
    /// is perturbed by `fd_step` × (s_x + |x_j|), s_x the size of the start
    /// orbit. Default 1e-7: the period map is smooth, so the forward
    /// difference balances truncation O(h) against rounding O(ε/h) near
    /// h ≈ sqrt(ε) ≈ 1.5e-8 (Seydel §7.5.1); ×7 for the rounding of the
    /// right-hand side, which sums many terms. Measured: the trivial
    /// multiplier of the normal form within 2e-8 of 1.
    pub fd_step: f64,
    /// Newton converges when the scaled max-norm residual is below this.
    /// Scaled: the state by s_x, the period by the start period. Default 1e-7:
    /// the order of the map's own error against the exact flow (the mesh's
    /// global error at `integrator.rtol` 1e-7), so that solving Φ(x) = x more
    /// closely buys nothing; far above the rounding of Φ. Measured on the L49
    /// study (issue 12), against 1e-8 (with `floquet_residual` 1e-4 against
    /// 1e-6): shooting's rhs evaluations 86.4 → 80.3 million; every critical
    /// speed within 0.21 km/h (shooting's sensitivity to its continuation
    /// path, `refine_by_shooting` docs), the same methods and branches.
    pub newton_tolerance: f64,
    /// Most Newton iterations per point. Default 12.
    pub max_newton_iterations: usize,
    /// The Jacobian is reused (with Broyden's update, `correct` docs) while
    /// the residual shrinks by at least this factor per iteration and the
    /// iterations that rate predicts to reach `newton_tolerance` fit in
    /// `max_newton_iterations`; else it is rebuilt. Default 0.7: a rebuild
    /// costs n + 2 integrations, a chord iteration one, so a slow chord that
    /// converges within the budget is far cheaper (measured on the default
    /// car, situation A, continuation from the Hopf point: 0.3 needed 19
    /// rebuilds, most of them to take a residual of 1e-7 below 1e-8).
    pub chord_contraction: f64,
    /// The monodromy matrix for the Floquet multipliers is rebuilt at the
    /// converged orbit unless the chord Jacobian was built where the scaled
    /// residual was below this (its error in M, hence in the multipliers, is
    /// of the order of that residual). Default 1e-4: 100× below the distance
    /// from 1 of the multipliers beside a fold on the car (0.974–0.997 on the
    /// stable side, L49 cases 10, C and 25, B) and far below
    /// `stable_start_margin`. The
    /// chord method's last build before convergence lies near a residual of
    /// 1e-5 (L49 case 25, B), which 1e-6 sent to a fresh build for the
    /// multipliers (measurement at `newton_tolerance`).
    pub floquet_residual: f64,
    /// Newton's matrix is rebuilt on the dominant subspace of the monodromy
    /// matrix when its multipliers above this modulus, with `subspace_guard`
    /// more, span at most half the state (module docs, "Subspace builds").
    /// Default 1e-2. 0 builds every matrix column by column (n + 2
    /// integrations), the method before the subspace builds.
    pub subspace_threshold: f64,
    /// Directions kept beyond those whose multipliers exceed
    /// `subspace_threshold` (subspace iteration's guard vectors: they catch a
    /// multiplier that grows from below the threshold). Default 4.
    pub subspace_guard: usize,
    /// Subspace builds on one subspace before the next matrix is built
    /// column by column again, which finds the dominant multipliers afresh
    /// (a multiplier below the guard's cannot grow past 1 unseen for longer
    /// than this). Default 10.
    pub subspace_reuse: usize,
    /// A subspace build serves for the Floquet multipliers only when its
    /// basis is invariant to this: ‖MV − V(VᵀMV)‖_F / ‖MV‖_F (the Ritz
    /// values' error is of this order, Saad, *Numerical Methods for Large
    /// Eigenvalue Problems*, 2nd ed., §4.3); else the matrix is built column
    /// by column. Default 3e-2: measured against the column-by-column matrix at
    /// the same orbits, the subspace build's multipliers lie within 4e-4 of its
    /// ones up to a residual of 2.5e-2 (module docs, "Subspace builds"), far
    /// below the trivial multiplier's distance from 1 on cycles over the
    /// contact table's kinks (0.04, `TRIVIAL_WINDOW`). (This said 1e-3 before
    /// issue 12's last stop; the value has been 3e-2 since the subspace builds.)
    pub subspace_residual: f64,
    /// Along a continuation the Floquet multipliers are computed at every
    /// `floquet_every`-th point, at the first and last points and at the three
    /// points around the fold; the stability of the points between is
    /// inferred from them, and a change of stability between two computed
    /// points away from the fold is resolved by computing the points between
    /// (bisection). Default 4. Measured on the default car (`hunting
    /// nonlinear`, continuation from the Hopf point, A/B/C): 0.90/0.82/1.32
    /// million rhs evaluations against 1.46/1.35/1.72 at 1 (multipliers at
    /// every point) and 0.83/0.73/1.23 at 8; the folds agree to 0.06 km/h
    /// (377.36/368.42/351.38 against 377.36/368.42/351.44 km/h at 1). 1
    /// computes them at every point. The points are counted at the coarse
    /// cap: one at the fine cap near a fold counts as `fold_step / max_step`
    /// of one (continuation docs, "Floquet multipliers").
    pub floquet_every: usize,
    /// Scale of the parameter in the arclength, in its unit (m/s for the car).
    /// Default `None`: `DEFAULT_PARAMETER_SCALE` × max(|μ_start|, 1).
    pub parameter_scale: Option<f64>,
    /// First continuation step, scaled arclength. Default 0.05.
    pub initial_step: f64,
    /// Smallest step before continuation stops, scaled. Default 1e-4.
    pub min_step: f64,
    /// Largest step, scaled. Default 0.1 (the fold is located by a quadratic
    /// through the three points around it, so its error shrinks with this).
    pub max_step: f64,
    /// Largest step around the fold, scaled (continuation docs). Default 0.01.
    pub fold_step: f64,
    /// Step growth after a point that converged in at most 3 iterations. Default 1.4.
    pub step_growth: f64,
    /// Most points on the branch. Default 200.
    pub max_points: usize,
    /// Points past the fold that must rise, each above the one before, before the
    /// continuation stops (continuation docs, "Wiggles"). Default 3.
    pub points_after_fold: usize,
    /// Continuation stops below this parameter (m/s for the car). Default −∞.
    pub min_parameter: f64,
    /// The first orbit must be stable: its largest nontrivial multiplier below
    /// 1 + this margin, else the start is refused (`UnstableStart`). The
    /// branch followed is then the attractor the start came from. Default
    /// 0.05: above the multiplier error measured on the car (the trivial
    /// multiplier within 0.04 of 1 when the cycle runs over the contact
    /// table's kinks, within 3e-4 otherwise).
    pub stable_start_margin: f64,
    /// Right-hand-side evaluations allowed for one continuation (Jacobians
    /// included); beyond, it stops with `ShootingBudget`. Default 1e7 (≈ 25 s
    /// on one core for the car at 2.4 µs per evaluation; measured: the
    /// default car's crosswind fold takes 2.6e6).
    pub max_rhs_evaluations: u64,
    /// Continuation stops when the primary amplitude falls below this
    /// fraction of the start's (the unstable branch shrinking to the Hopf
    /// point, where the orbit degenerates). Default 0.05.
    pub min_amplitude_fraction: f64,
}

impl Default for ShootingSettings {
    fn default() -> Self {
        Self {
            integrator: IntegratorSettings {
                rtol: 1e-7,
                atol: 1e-10,
                ..IntegratorSettings::default()
            },
            fd_step: 1e-7,
            newton_tolerance: 1e-7,
            max_newton_iterations: 12,
            chord_contraction: 0.7,
            floquet_residual: 1e-4,
            subspace_threshold: 1e-2,
            subspace_guard: 4,
            subspace_reuse: 10,
            subspace_residual: 3e-2,
            floquet_every: 4,
            parameter_scale: None,
            initial_step: 0.05,
            min_step: 1e-4,
            max_step: 0.1,
            step_growth: 1.4,
            fold_step: 0.01,
            max_points: 200,
            points_after_fold: 3,
            min_parameter: f64::NEG_INFINITY,
            min_amplitude_fraction: 0.05,
            stable_start_margin: 0.05,
            max_rhs_evaluations: 10_000_000,
        }
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), DynamicsError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(DynamicsError::InvalidSetting {
            field,
            value,
            expected: "a positive finite number",
        })
    }
}

impl ShootingSettings {
    /// Checks the ranges of every field.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        self.integrator.validate()?;
        positive("shooting.fd_step", self.fd_step)?;
        positive("shooting.newton_tolerance", self.newton_tolerance)?;
        positive("shooting.floquet_residual", self.floquet_residual)?;
        if !(self.subspace_threshold.is_finite() && (0.0..1.0).contains(&self.subspace_threshold)) {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.subspace_threshold",
                value: self.subspace_threshold,
                expected: "a modulus in [0, 1) (0: every column)",
            });
        }
        positive("shooting.subspace_residual", self.subspace_residual)?;
        if self.max_newton_iterations == 0 {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.max_newton_iterations",
                value: 0.0,
                expected: "at least one iteration",
            });
        }
        if !(self.chord_contraction > 0.0 && self.chord_contraction < 1.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.chord_contraction",
                value: self.chord_contraction,
                expected: "a factor in (0, 1)",
            });
        }
        if self.floquet_every == 0 {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.floquet_every",
                value: 0.0,
                expected: "at least 1 (every point)",
            });
        }
        if let Some(scale) = self.parameter_scale {
            positive("shooting.parameter_scale", scale)?;
        }
        positive("shooting.initial_step", self.initial_step)?;
        positive("shooting.min_step", self.min_step)?;
        positive("shooting.max_step", self.max_step)?;
        positive("shooting.fold_step", self.fold_step)?;
        if self.min_step > self.initial_step || self.initial_step > self.max_step {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.initial_step",
                value: self.initial_step,
                expected: "min_step <= initial_step <= max_step",
            });
        }
        if !(self.step_growth.is_finite() && self.step_growth >= 1.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.step_growth",
                value: self.step_growth,
                expected: "a factor of at least 1",
            });
        }
        if self.max_points < 3 {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.max_points",
                value: self.max_points as f64,
                expected: "at least 3 points",
            });
        }
        if self.min_parameter.is_nan() {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.min_parameter",
                value: self.min_parameter,
                expected: "a number (or -infinity)",
            });
        }
        if !(self.stable_start_margin.is_finite() && self.stable_start_margin >= 0.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.stable_start_margin",
                value: self.stable_start_margin,
                expected: "a non-negative margin",
            });
        }
        if self.max_rhs_evaluations == 0 {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.max_rhs_evaluations",
                value: 0.0,
                expected: "a positive budget",
            });
        }
        if !(0.0..1.0).contains(&self.min_amplitude_fraction) {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.min_amplitude_fraction",
                value: self.min_amplitude_fraction,
                expected: "a fraction in [0, 1)",
            });
        }
        Ok(())
    }
}

/// A guess of a periodic orbit: a state near it, on (or near) an upward
/// crossing of the equilibrium by the primary observable, and its period.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShootingStart {
    /// Parameter (for the car: speed, m/s).
    pub parameter: f64,
    /// State near the orbit.
    pub state: Vec<f64>,
    /// Period guess, in the system's time unit (s for the car).
    pub period: f64,
}

impl ShootingStart {
    /// The start from time integration: integrates from `initial` at
    /// `parameter` for `settle_time`, then takes the state at the next upward
    /// crossing of the equilibrium by the primary observable (linear
    /// interpolation between samples) and the time to the crossing after it as
    /// the period. Fails with `NoCycleCrossing` when two crossings are not
    /// seen before `settle_time + search_time` (the motion decayed, or the
    /// period is longer).
    pub fn by_simulation<S: ParametrisedSystem + ?Sized>(
        system: &S,
        parameter: f64,
        initial: &[f64],
        settle_time: f64,
        search_time: f64,
        integrator: &IntegratorSettings,
    ) -> Result<Self, DynamicsError> {
        let p = primary_index(system)?;
        let centre = system.equilibrium(parameter)?[p];
        let mut previous: Option<(f64, Vec<f64>)> = None;
        let mut first: Option<(f64, Vec<f64>)> = None;
        let mut period = None;
        let mut crossings = 0;
        let end = settle_time + search_time;
        integrate(
            system,
            &|_| parameter,
            0.0,
            initial,
            end,
            integrator,
            |t, x| {
                if t >= settle_time
                    && let Some((t0, x0)) = &previous
                {
                    let (d0, d1) = (x0[p] - centre, x[p] - centre);
                    if d0 < 0.0 && d1 >= 0.0 {
                        crossings += 1;
                        let s = -d0 / (d1 - d0);
                        let tc = t0 + s * (t - t0);
                        match &first {
                            None => {
                                let xc = x0.iter().zip(x).map(|(a, b)| a + s * (b - a)).collect();
                                first = Some((tc, xc));
                            }
                            Some((t_first, _)) => {
                                period = Some(tc - t_first);
                                return ControlFlow::Break(());
                            }
                        }
                    }
                }
                previous = Some((t, x.to_vec()));
                ControlFlow::Continue(())
            },
        )?;
        match (first, period) {
            (Some((_, state)), Some(period)) => Ok(Self {
                parameter,
                state,
                period,
            }),
            _ => Err(DynamicsError::NoCycleCrossing {
                parameter,
                crossings,
                settle_time,
                end_time: end,
            }),
        }
    }
}

/// Index of the primary observable in the state.
pub(crate) fn primary_index<S: ParametrisedSystem + ?Sized>(
    system: &S,
) -> Result<usize, DynamicsError> {
    system
        .observables()
        .first()
        .map(|o| o.index)
        .ok_or(DynamicsError::InvalidSetting {
            field: "observables",
            value: 0.0,
            expected: "at least one observable (the primary one sets the phase condition)",
        })
}

/// A Floquet multiplier, ρ = re + i·im.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Multiplier {
    pub re: f64,
    pub im: f64,
}

impl Multiplier {
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// A periodic orbit solved by shooting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Orbit {
    /// Parameter (for the car: speed, m/s).
    pub parameter: f64,
    /// Period, s for the car.
    pub period: f64,
    /// State on the Poincaré section x[p] = x_e[p](μ), moving upward.
    pub state: Vec<f64>,
    /// (max − min)/2 of each observable over one period (sampled at the
    /// integrator's `sample_interval`), same order as the system's observables.
    pub amplitudes: Vec<f64>,
    /// The multiplier nearest 1 (the trivial one; its distance from 1 measures
    /// the finite-difference error of M).
    pub trivial_multiplier: Multiplier,
    /// Largest modulus among the other multipliers: < 1 for a stable orbit.
    pub max_multiplier: f64,
    /// All other multipliers < 1 in modulus.
    pub stable: bool,
    /// Whether the multipliers were computed at this orbit. When false,
    /// `trivial_multiplier` and `max_multiplier` are NaN and `stable` is
    /// inferred from the computed orbits on either side of it on the branch
    /// (continuation module docs, "Floquet multipliers").
    #[serde(default = "computed")]
    pub multipliers_computed: bool,
    /// Newton iterations used.
    pub newton_iterations: usize,
    /// Steps of the fixed mesh the orbit was solved on (`flow_map`).
    pub mesh_steps: usize,
}

fn computed() -> bool {
    true
}

/// The extra equation closing Newton's system.
pub(crate) enum Closure<'a> {
    /// μ fixed at the current value.
    FixedParameter,
    /// Pseudo-arclength: tangent · W (y − predicted) = 0 with y = (x, T, μ),
    /// W the diagonal of `weights`, `tangent` a unit vector in scaled coordinates.
    /// An iterate farther than `radius` (scaled) from the prediction ends the
    /// correction as diverged: it is on its way to another branch (the
    /// continuation accepts a point only within its step of the prediction).
    Arclength {
        tangent: &'a [f64],
        predicted: &'a [f64],
        radius: f64,
    },
}

/// Scales of (x, T, μ) in the arclength and the residual norm.
#[derive(Debug, Clone)]
pub(crate) struct Scales {
    /// Size of the start orbit: Euclidean norm of x0 − x_e(μ0).
    pub state: f64,
    pub period: f64,
    pub parameter: f64,
}

impl Scales {
    /// Weights w_i with ŷ_i = w_i y_i for y = (x, T, μ).
    pub fn weights(&self, n: usize) -> Vec<f64> {
        let mut w = vec![1.0 / self.state; n];
        w.push(1.0 / self.period);
        w.push(1.0 / self.parameter);
        w
    }
}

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

fn check_period(period: f64) -> Result<(), DynamicsError> {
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
fn run_map<S: ParametrisedSystem + ?Sized>(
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
fn run_map_with_amplitudes<S: ParametrisedSystem + ?Sized>(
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
fn newton_matrix<S: ParametrisedSystem + ?Sized>(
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
fn perturb(x: &mut [f64], d: &[f64], scales: &Scales, settings: &ShootingSettings) -> f64 {
    let size: f64 = d.iter().zip(x.iter()).map(|(a, b)| a.abs() * b.abs()).sum();
    let h = settings.fd_step * (scales.state + size);
    for (xi, di) in x.iter_mut().zip(d) {
        *xi += h * di;
    }
    h
}

/// The number of basis directions for multipliers of moduli `moduli`: those
/// above `subspace_threshold` plus `subspace_guard`.
fn dominant_count(moduli: impl Iterator<Item = f64>, settings: &ShootingSettings) -> usize {
    moduli.filter(|m| *m > settings.subspace_threshold).count() + settings.subspace_guard
}

/// The dominant invariant subspace of a monodromy matrix M built column by
/// column, and its spectral projector P = V L (module docs, "Subspace
/// builds"): V holds the real and imaginary parts of the eigenvectors of the
/// largest multipliers (unit columns), L the matching rows of the inverse of
/// the whole real eigenvector basis, so that L V = I and L vanishes on the
/// other eigenvectors. Then M P = (MV) L is M with the small multipliers set
/// to 0.
#[derive(Debug, Clone)]
pub(crate) struct Subspace {
    /// V, n × q.
    directions: DMatrix<f64>,
    /// L, q × n.
    coefficients: DMatrix<f64>,
    /// Subspace builds made on it so far.
    uses: usize,
}

impl Subspace {
    /// The subspace of `m`'s multipliers above the threshold, with the guard
    /// (a complex pair is taken whole). `None` (build column by column
    /// again) when the threshold is 0, the eigenvectors fail or are
    /// singular, or the subspace would span more than half the state (no
    /// saving worth the approximation).
    fn dominant(m: &DMatrix<f64>, settings: &ShootingSettings, mu: f64) -> Option<Self> {
        if settings.subspace_threshold == 0.0 {
            return None;
        }
        let n = m.nrows();
        let (values, vectors) = crate::linear::eigen(m, mu).ok()?;
        let modulus = |k: usize| values[k].re.hypot(values[k].im);
        let wanted = dominant_count((0..n).map(modulus), settings);
        if 2 * wanted > n {
            return None;
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| modulus(b).total_cmp(&modulus(a)));
        // The real eigenvector basis, largest multipliers first; one of each
        // conjugate pair gives its real and imaginary parts.
        let mut columns: Vec<DVector<f64>> = Vec::with_capacity(n);
        let mut q = 0;
        for k in order {
            if values[k].im < 0.0 {
                continue;
            }
            columns.push(DVector::from_iterator(n, vectors[k].iter().map(|c| c.0)));
            if values[k].im > 0.0 {
                columns.push(DVector::from_iterator(n, vectors[k].iter().map(|c| c.1)));
            }
            if q == 0 && columns.len() >= wanted {
                q = columns.len();
            }
        }
        if columns.len() != n || q == 0 {
            return None;
        }
        for c in &mut columns {
            let norm = c.norm();
            if !(norm > 0.0 && norm.is_finite()) {
                return None;
            }
            *c /= norm;
        }
        let basis = DMatrix::from_columns(&columns);
        let inverse = basis.clone().try_inverse()?;
        if !inverse.iter().all(|v| v.is_finite()) {
            return None;
        }
        Some(Self {
            directions: basis.columns(0, q).into_owned(),
            coefficients: inverse.rows(0, q).into_owned(),
            uses: 0,
        })
    }
}

/// M ≈ W L from W = MV on `subspace`, whether the subspace still serves the
/// next build (the dominant eigenvalues of LW with the guard fit in it), and
/// the invariance residual ‖W − V LW‖_F / ‖W‖_F.
fn subspace_monodromy(
    w: DMatrix<f64>,
    subspace: &Subspace,
    settings: &ShootingSettings,
    mu: f64,
) -> (DMatrix<f64>, Option<Subspace>, f64) {
    let (v, l) = (&subspace.directions, &subspace.coefficients);
    let reduced = l * &w;
    let residual = (&w - v * &reduced).norm() / w.norm();
    let invariance = if residual.is_finite() {
        residual
    } else {
        f64::INFINITY
    };
    let next = crate::linear::eigenvalues(&reduced, mu)
        .ok()
        .filter(|values| {
            invariance <= settings.subspace_residual
                && subspace.uses + 1 < settings.subspace_reuse
                && dominant_count(values.iter().map(|e| e.re.hypot(e.im)), settings) <= v.ncols()
        })
        .map(|_| Subspace {
            uses: subspace.uses + 1,
            ..subspace.clone()
        });
    (&w * l, next, invariance)
}

/// The last row of Newton's matrix: e_μ (fixed parameter) or the weighted tangent.
fn set_closure_row(a: &mut DMatrix<f64>, closure: &Closure<'_>, scales: &Scales, n: usize) {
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

/// Newton's matrix and the monodromy matrix, as built at one orbit.
#[derive(Debug, Clone)]
pub(crate) struct Jacobian {
    newton: DMatrix<f64>,
    monodromy: DMatrix<f64>,
    /// Scaled residual where it was built (∞: taken over from another point).
    built_at: f64,
    /// Whether the ∂Φ/∂μ column is there (built for an arclength closure).
    with_parameter: bool,
    /// The subspace the next build uses (`None`: column by column).
    basis: Option<Subspace>,
    /// Whether this matrix was built on a subspace basis.
    subspace: bool,
    /// Its basis's invariance residual (0 when built column by column).
    invariance: f64,
}

impl Jacobian {
    /// Whether its monodromy matrix serves for the Floquet multipliers
    /// (`ShootingSettings::subspace_residual`).
    fn floquet_ready(&self, settings: &ShootingSettings) -> bool {
        !self.subspace || self.invariance <= settings.subspace_residual
    }
}

/// Multipliers farther than this from 1 are never taken as the trivial one.
/// Measured on the default car with the fixed-mesh map (`flow_map`): the
/// trivial multiplier lies within 3e-4 of 1 on cycles clear of the flange and
/// within 0.04 on cycles over the contact table's kinks; 0.25 keeps the
/// factor of 6 above the worst that the window had with the earlier adaptive
/// differences (0.92–1.18), where it was set.
const TRIVIAL_WINDOW: f64 = 0.25;

/// The trivial multiplier's index: among the multipliers within
/// `TRIVIAL_WINDOW` of 1, the one whose eigenvector is most nearly parallel
/// to the flow direction f(x0) (Seydel §7.4); the one nearest 1 if none is
/// that close. (Near a fold the radial multiplier approaches 1 too, so
/// "nearest 1" alone is ambiguous there; the eigenvector alone picked wrong
/// ones on the car, where f(x0) mixes components of different units.)
fn trivial_index(
    multipliers: &[crate::linear::Eigenvalue],
    vectors: &[crate::linear::Eigenvector],
    velocity: &[f64],
) -> usize {
    let distance = |e: &crate::linear::Eigenvalue| (e.re - 1.0).hypot(e.im);
    let f_norm = velocity.iter().map(|v| v * v).sum::<f64>().sqrt();
    let alignment = |v: &crate::linear::Eigenvector| {
        let (re, im) = v
            .iter()
            .zip(velocity)
            .fold((0.0, 0.0), |(r, i), (c, f)| (r + c.0 * f, i + c.1 * f));
        let v_norm = v.iter().map(|c| c.0 * c.0 + c.1 * c.1).sum::<f64>().sqrt();
        re.hypot(im) / (v_norm * f_norm)
    };
    let nearest = (0..multipliers.len())
        .min_by(|&a, &b| distance(&multipliers[a]).total_cmp(&distance(&multipliers[b])))
        .unwrap_or(0);
    (0..multipliers.len())
        .filter(|&k| distance(&multipliers[k]) < TRIVIAL_WINDOW)
        .max_by(|&a, &b| alignment(&vectors[a]).total_cmp(&alignment(&vectors[b])))
        .unwrap_or(nearest)
}

/// Broyden's update of the map rows (0..n) of Newton's matrix `a` after the
/// step `delta` took the residual from `f_prev` to `f` (`correct` docs).
fn broyden_update(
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

/// Sets the multipliers of `orbit` from the monodromy matrix `m` built at it:
/// the trivial one (`trivial_index`) split off, the largest of the others and
/// the stability.
fn set_multipliers<S: ParametrisedSystem + ?Sized>(
    system: &S,
    orbit: &mut Orbit,
    m: &DMatrix<f64>,
) -> Result<(), DynamicsError> {
    let (multipliers, vectors) = crate::linear::eigen(m, orbit.parameter)?;
    let mut velocity = vec![0.0; orbit.state.len()];
    system.rhs(orbit.parameter, &orbit.state, &mut velocity)?;
    let trivial = trivial_index(&multipliers, &vectors, &velocity);
    let max_multiplier = multipliers
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != trivial)
        .map(|(_, e)| e.re.hypot(e.im))
        .fold(0.0, f64::max);
    let t = multipliers.get(trivial);
    orbit.trivial_multiplier = Multiplier {
        re: t.map_or(f64::NAN, |e| e.re),
        im: t.map_or(f64::NAN, |e| e.im),
    };
    orbit.max_multiplier = max_multiplier;
    orbit.stable = max_multiplier < 1.0;
    orbit.multipliers_computed = true;
    Ok(())
}

/// Computes the multipliers of an orbit solved earlier (without them): the
/// mesh adapted at it, then the finite-difference monodromy matrix of the
/// fixed-mesh map, as at the end of `correct`. Returns the subspace the next
/// build may use (as [`Jacobian::basis`]: the same one used once more, or the
/// dominant subspace of a matrix built column by column, `None` when spent).
pub(crate) fn compute_multipliers<S: ParametrisedSystem + ?Sized>(
    system: &S,
    orbit: &mut Orbit,
    scales: &Scales,
    settings: &ShootingSettings,
    basis: Option<&Subspace>,
    work: &mut Work,
) -> Result<Option<Subspace>, DynamicsError> {
    let (mu, period) = (orbit.parameter, orbit.period);
    let mesh = Mesh::adapt(system, mu, &orbit.state, period, &settings.integrator, work)?;
    let end = run_map(system, mu, &orbit.state, period, &mesh, work)?;
    let j = floquet_matrix(
        system,
        (&orbit.state, period, mu),
        &end,
        &mesh,
        &Closure::FixedParameter,
        scales,
        settings,
        basis,
        work,
    )?;
    set_multipliers(system, orbit, &j.monodromy)?;
    Ok(j.basis)
}

/// Newton's matrix at the orbit (x, T, μ) for its Floquet multipliers: on `basis` when
/// the build there meets `subspace_residual`, else column by column.
#[allow(clippy::too_many_arguments)]
fn floquet_matrix<S: ParametrisedSystem + ?Sized>(
    system: &S,
    (x, period, mu): (&[f64], f64, f64),
    end: &[f64],
    mesh: &Mesh,
    closure: &Closure<'_>,
    scales: &Scales,
    settings: &ShootingSettings,
    basis: Option<&Subspace>,
    work: &mut Work,
) -> Result<Jacobian, DynamicsError> {
    let build = |basis: Option<&Subspace>, work: &mut Work| {
        newton_matrix(
            system, x, period, mu, end, mesh, closure, scales, settings, basis, work,
        )
    };
    let j = build(basis, work)?;
    if j.floquet_ready(settings) {
        Ok(j)
    } else {
        build(None, work)
    }
}

impl Jacobian {
    /// The subspace the next build uses, if any.
    pub(crate) fn basis(&self) -> Option<&Subspace> {
        self.basis.as_ref()
    }
}

/// The orbit record; multipliers NaN until `set_multipliers`.
fn orbit(
    mu: f64,
    period: f64,
    state: Vec<f64>,
    amplitudes: Vec<f64>,
    newton_iterations: usize,
    mesh_steps: usize,
) -> Orbit {
    Orbit {
        parameter: mu,
        period,
        state,
        amplitudes,
        trivial_multiplier: Multiplier {
            re: f64::NAN,
            im: f64::NAN,
        },
        max_multiplier: f64::NAN,
        stable: false,
        multipliers_computed: false,
        newton_iterations,
        mesh_steps,
    }
}
