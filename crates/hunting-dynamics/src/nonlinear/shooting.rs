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
//! values' own uncertainty there (`TRIVIAL_WINDOW` docs). What the builds
//! save on the default car is in `docs/performance.md` ("Earlier steps").
//!
//! The files: this one holds the orbit, its guess and the scales; Newton's
//! corrector is in `shooting/corrector.rs`, the Newton–Picard subspace in
//! `shooting/subspace.rs`, the Floquet multipliers in `shooting/floquet.rs`,
//! the settings with their defaults in `settings.rs`.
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

mod corrector;
mod floquet;
mod subspace;

pub use super::settings::{DEFAULT_PARAMETER_SCALE, ShootingSettings};
pub(crate) use corrector::*;
pub(crate) use floquet::*;
pub(crate) use subspace::*;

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
