//! Hopf normal forms embedded in four dimensions: the test systems with known answers.
//!
//! In polar coordinates of the plane (a, b) the normal forms are
//! - subcritical: r' = μ r + r³ − r⁵, θ' = ω — Hopf at μ = 0, cycles
//!   r² = (1 ± sqrt(1 + 4μ))/2 fold at μ = −1/4, r = sqrt(1/2)
//!   (Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., §8.3, the
//!   Bautin normal form with l₁ > 0);
//! - supercritical: r' = μ r − r³, θ' = ω — Hopf at μ = 0, cycle r = sqrt(μ),
//!   no fold (Kuznetsov §3.4).
//!
//! - three folds (`normal-forms.md`): r' = r (μ − P(r²)),
//!   P(s) = s⁴/4 − 14 s³/3 + 49 s²/2 − 36 s, P'(s) = (s − 1)(s − 4)(s − 9):
//!   Hopf at μ = 0 (subcritical), folds at μ₁ = P(1) = −191/12 (the branch from
//!   the Hopf point turns stable), μ₂ = P(4) = 40/3 (the middle branch turns
//!   unstable) and μ₃ = P(9) = −101.25 (the outer branch, stable for every larger
//!   amplitude): the lowest stable cycle hides on the outer branch.
//!
//! - a wiggle: the subcritical form less a bump, r' = r (μ + r² − r⁴ − B(r²)),
//!   B(s) = 0.05 exp(−((s − 0.3)/0.05)²): μ along the branch from the Hopf
//!   point falls, turns up at μ = −0.17061 (r = 0.4874), falls again from
//!   μ = −0.15784 (r = 0.5375) and folds at μ = −1/4, r = sqrt(1/2), as the
//!   subcritical form (B(1/2) = 5.6e-9); between the two turns the cycles are
//!   stable, so the lowest μ with a stable cycle is still −1/4 (the extrema by
//!   a scan of μ = s² − s + B(s) in steps of 1e-5).
//!
//! Two more states decay linearly (s1' = −2 s1, s2' = s1 − 5 s2), and the
//! observed coordinates are u = c(μ) + Q z with z = (a, b, s1, s2), Q a fixed
//! rotation mixing all four and c(μ) a shift of the equilibrium. On the cycle
//! s = 0, so u_i oscillates about c_i with amplitude r·sqrt(Q_i0² + Q_i1²).
//!
//! With `transverse_crossing = Some(μc)` the first decaying state has the rate
//! 4 (μc − μ) instead of −2: its Floquet multiplier exp(4 (μc − μ) T) crosses
//! 1 at μ = μc on every cycle, a change of stability away from any fold.

use hunting_dynamics::DynamicsError;
use hunting_dynamics::nonlinear::{Observable, ParametrisedSystem};

/// Which normal form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Subcritical,
    Supercritical,
    ThreeFolds,
    Wiggle,
}

/// B(s) of the wiggle (module docs).
fn wiggle_bump(s: f64) -> f64 {
    0.05 * (-((s - 0.3) / 0.05).powi(2)).exp()
}

/// P(s) of the three-fold normal form.
pub fn three_fold_p(s: f64) -> f64 {
    s.powi(4) / 4.0 - 14.0 * s.powi(3) / 3.0 + 49.0 * s * s / 2.0 - 36.0 * s
}

#[derive(Debug, Clone)]
pub struct NormalForm {
    pub kind: Kind,
    /// Angular frequency ω, rad per time unit.
    pub omega: f64,
    /// Equilibrium shift c(μ) = c0 + c1·μ.
    pub shift: ([f64; 4], [f64; 4]),
    /// Rotation Q (rows).
    pub q: [[f64; 4]; 4],
    pub observables: Vec<Observable>,
    /// `rhs` fails with `StateOutOfDomain` when |u_0 − c_0| exceeds this.
    pub domain: f64,
    /// μc where the transverse multiplier crosses 1 (module docs), if any.
    pub transverse_crossing: Option<f64>,
    /// ε of the slow variant: r' = ε r g(μ, r²) (1 for the forms above). The cycles and
    /// their folds are those of ε = 1; every radial Floquet exponent is ε times as large,
    /// so near a fold the transients are 1/ε times as slow.
    pub radial_rate: f64,
}

/// Product of Givens rotations in the planes (0,2), (1,3), (0,1), (2,3): orthogonal by construction.
fn rotation() -> [[f64; 4]; 4] {
    let mut q = [[0.0; 4]; 4];
    for (i, row) in q.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for (i, j, angle) in [(0, 2, 0.4), (1, 3, -0.7), (0, 1, 0.3), (2, 3, 1.1)] {
        let (s, c) = (f64::sin(angle), f64::cos(angle));
        for row in q.iter_mut() {
            let (x, y) = (row[i], row[j]);
            row[i] = c * x - s * y;
            row[j] = s * x + c * y;
        }
    }
    q
}

impl NormalForm {
    pub fn new(kind: Kind) -> Self {
        Self {
            kind,
            omega: 2.0 * std::f64::consts::PI,
            shift: ([0.0; 4], [0.0; 4]),
            q: rotation(),
            observables: vec![
                Observable::new("u0", 0),
                Observable::new("u1", 1),
                Observable::new("u3", 3),
            ],
            domain: f64::INFINITY,
            transverse_crossing: None,
            radial_rate: 1.0,
        }
    }

    /// Equilibrium shifted to c(μ) = (2, −1, 0.5, 3) + μ·(1, 0.5, 0, −2).
    pub fn shifted(kind: Kind) -> Self {
        Self {
            shift: ([2.0, -1.0, 0.5, 3.0], [1.0, 0.5, 0.0, -2.0]),
            ..Self::new(kind)
        }
    }

    pub fn centre(&self, mu: f64) -> [f64; 4] {
        std::array::from_fn(|i| self.shift.0[i] + self.shift.1[i] * mu)
    }

    /// Amplitude of the stable cycle, analytic, or `None` where there is none.
    pub fn cycle_radius(&self, mu: f64) -> Option<f64> {
        match self.kind {
            Kind::Subcritical if mu >= -0.25 => {
                Some(((1.0 + (1.0 + 4.0 * mu).sqrt()) / 2.0).sqrt())
            }
            Kind::Supercritical if mu > 0.0 => Some(mu.sqrt()),
            _ => None,
        }
    }

    /// Radial Floquet exponent dr'/dr at the stable cycle (its rate of attraction).
    pub fn cycle_exponent(&self, mu: f64) -> Option<f64> {
        let r = self.cycle_radius(mu)?;
        Some(match self.kind {
            Kind::Subcritical => mu + 3.0 * r * r - 5.0 * r.powi(4),
            Kind::Supercritical => mu - 3.0 * r * r,
            Kind::ThreeFolds | Kind::Wiggle => return None,
        })
    }

    /// Factor from r to the amplitude of observable u_i.
    pub fn observable_gain(&self, i: usize) -> f64 {
        self.q[i][0].hypot(self.q[i][1])
    }
}

impl ParametrisedSystem for NormalForm {
    fn dim(&self) -> usize {
        4
    }

    fn rhs(&self, mu: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        let c = self.centre(mu);
        let d: [f64; 4] = std::array::from_fn(|i| x[i] - c[i]);
        if d[0].abs() > self.domain {
            return Err(DynamicsError::StateOutOfDomain {
                index: 0,
                value: x[0],
                limit: self.domain,
            });
        }
        // z = Qᵀ d
        let z: [f64; 4] = std::array::from_fn(|j| (0..4).map(|i| self.q[i][j] * d[i]).sum());
        let r2 = z[0] * z[0] + z[1] * z[1];
        let g = match self.kind {
            Kind::Subcritical => mu + r2 - r2 * r2,
            Kind::Supercritical => mu - r2,
            Kind::ThreeFolds => mu - three_fold_p(r2),
            Kind::Wiggle => mu + r2 - r2 * r2 - wiggle_bump(r2),
        } * self.radial_rate;
        let fz = [
            g * z[0] - self.omega * z[1],
            g * z[1] + self.omega * z[0],
            self.transverse_crossing.map_or(-2.0, |c| 4.0 * (c - mu)) * z[2],
            z[2] - 5.0 * z[3],
        ];
        for i in 0..4 {
            dx[i] = (0..4).map(|j| self.q[i][j] * fz[j]).sum();
        }
        Ok(())
    }

    fn equilibrium(&self, mu: f64) -> Result<Vec<f64>, DynamicsError> {
        Ok(self.centre(mu).to_vec())
    }

    fn observables(&self) -> &[Observable] {
        &self.observables
    }
}
