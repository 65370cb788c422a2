//! Linear stability (seed §5, Eq. (16)): the Jacobian at the equilibrium, its
//! eigenvalues and eigenvectors (faer), hunting-mode identification and the
//! linear critical speed with root-locus data.
//!
//! The analysis works on any `StabilityModel`, so that the car and the
//! single-wheelset oracle go through the same code. The crate's models are
//! `StabilityModel`s in `models.rs`: they give their right-hand sides, Jacobians and
//! equilibria themselves and do not import this module.

mod critical;
mod hqr;
mod mode;
mod models;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

pub use critical::{
    KinematicCheck, LinearOutcome, LinearResult, LinearSettings, LinearStats, RootLocus,
    linear_critical_speed,
};
pub use mode::{BodyShare, ModeBody, ModeKind, ModeShape};

use crate::error::DynamicsError;
use crate::numerics::finite_difference_jacobian;

/// A dynamical system whose linear stability the analysis can judge.
pub trait StabilityModel: Sync {
    /// Number of first-order states.
    fn state_count(&self) -> usize;
    /// dx = f(x) at `speed`.
    fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError>;
    /// Equilibrium at `speed` starting from `guess`; returns it and the Newton iterations.
    fn equilibrium_near(
        &self,
        speed: f64,
        guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, usize), DynamicsError>;
    /// The bodies and their velocity states with inertias, for mode identification.
    fn bodies(&self) -> Vec<ModeBody>;
    /// The kinematic reference frequency (bogie or wheelset) at the equilibrium `x`, if defined.
    fn kinematic_reference(&self, _speed: f64, _x: &[f64]) -> Option<KinematicCheck> {
        None
    }
    /// The states in which to linearise at the equilibrium `x`: `x` itself by default. A model
    /// whose right-hand side jumps near `x` (a contact jump within the Jacobian's step) gives
    /// one state on each side of the jump; the analysis takes the less stable linearisation
    /// (the one of larger largest real part), so a two-point contact never hides an unstable
    /// side ([`crate::car::equilibrium`]).
    fn linearisation_states(&self, x: &[f64]) -> Vec<Vec<f64>> {
        vec![x.to_vec()]
    }
    /// ∂f/∂x at `x` (central differences by default, [`finite_difference_jacobian`]).
    fn jacobian(&self, speed: f64, x: &[f64]) -> Result<DMatrix<f64>, DynamicsError> {
        finite_difference_jacobian(self.state_count(), x, |x, dx| self.rhs(speed, x, dx))
    }
}

/// An eigenvalue λ = re + i·im, 1/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Eigenvalue {
    pub re: f64,
    pub im: f64,
}

impl Eigenvalue {
    /// Damped frequency |im| / 2π, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.im.abs() / (2.0 * std::f64::consts::PI)
    }
    /// Damping ratio −re / |λ| (1 for a zero eigenvalue).
    pub fn damping_ratio(&self) -> f64 {
        let m = self.re.hypot(self.im);
        if m == 0.0 { 1.0 } else { -self.re / m }
    }
}

fn to_faer(a: &DMatrix<f64>) -> faer::Mat<f64> {
    faer::Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// Most QR sweeps of the Schur decomposition before it counts as failed:
/// Francis double-shift QR needs about 2 per eigenvalue (Golub & Van Loan,
/// *Matrix Computations*, 4th ed., §7.5.6), so 1000 is far above the 52×52
/// Jacobian's ~100.
const SCHUR_MAX_SWEEPS: usize = 1000;

/// Eigenvalues of `a`: nalgebra's Hessenberg reduction, then Francis double-shift QR
/// without Schur vectors (`linear/hqr.rs`, which says why our own); where that does not
/// converge, nalgebra's real Schur decomposition, and faer's where neither does. `speed`
/// labels a failure.
///
/// Why not faer here (it gives the eigenvectors, `eigen`): for the car's 52×52 Jacobian its
/// eigenvalues take 1.5× nalgebra's Schur time and 3× the Q-free QR's (criterion
/// `benches/linear.rs`), and the scan needs eigenvalues only.
pub fn eigenvalues(a: &DMatrix<f64>, speed: f64) -> Result<Vec<Eigenvalue>, DynamicsError> {
    if a.nrows() == a.ncols()
        && a.iter().all(|v| v.is_finite())
        && let Some(values) =
            hqr::hessenberg_eigenvalues(nalgebra::linalg::Hessenberg::new(a.clone()).h())
        && values
            .iter()
            .all(|(re, im)| re.is_finite() && im.is_finite())
    {
        return Ok(values
            .into_iter()
            .map(|(re, im)| Eigenvalue { re, im })
            .collect());
    }
    schur_eigenvalues(a, speed)
}

/// Eigenvalues of `a` by nalgebra's real Schur decomposition, faer's where that does not
/// converge (the fallback of [`eigenvalues`]).
fn schur_eigenvalues(a: &DMatrix<f64>, speed: f64) -> Result<Vec<Eigenvalue>, DynamicsError> {
    let Some(schur) = nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, SCHUR_MAX_SWEEPS)
    else {
        // nalgebra's QR does not converge on 68 % of the Cooperrider car's 66×66
        // Jacobians (entries 1e-3 … 3e6, two undamped double pairs) where faer's does
        // (measured over 2000 speeds, 14–114 m/s).
        return faer_eigenvalues(a, speed);
    };
    let values = schur.complex_eigenvalues();
    if values
        .iter()
        .any(|c| !(c.re.is_finite() && c.im.is_finite()))
    {
        return Err(DynamicsError::EigenFailed { speed });
    }
    Ok(values
        .iter()
        .map(|c| Eigenvalue { re: c.re, im: c.im })
        .collect())
}

/// Eigenvalues of `a` by faer (the fallback of [`eigenvalues`]).
fn faer_eigenvalues(a: &DMatrix<f64>, speed: f64) -> Result<Vec<Eigenvalue>, DynamicsError> {
    let values = to_faer(a)
        .eigenvalues()
        .map_err(|_| DynamicsError::EigenFailed { speed })?;
    Ok(values
        .iter()
        .map(|c| Eigenvalue { re: c.re, im: c.im })
        .collect())
}

/// An eigenvector, entries as (re, im).
pub type Eigenvector = Vec<(f64, f64)>;

/// Eigenvalues and eigenvectors (faer).
pub fn eigen(
    a: &DMatrix<f64>,
    speed: f64,
) -> Result<(Vec<Eigenvalue>, Vec<Eigenvector>), DynamicsError> {
    let evd = to_faer(a)
        .eigen()
        .map_err(|_| DynamicsError::EigenFailed { speed })?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let n = a.nrows();
    let values = (0..n)
        .map(|k| Eigenvalue {
            re: s[k].re,
            im: s[k].im,
        })
        .collect();
    let vectors = (0..n)
        .map(|k| (0..n).map(|i| (u[(i, k)].re, u[(i, k)].im)).collect())
        .collect();
    Ok((values, vectors))
}

/// Largest real part.
pub fn max_real_part(values: &[Eigenvalue]) -> f64 {
    values.iter().fold(f64::NEG_INFINITY, |m, v| m.max(v.re))
}
