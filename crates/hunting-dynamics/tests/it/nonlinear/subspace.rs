//! Shooting's subspace builds (shooting.rs docs, "Subspace builds") on the
//! subcritical Hopf normal form driven into twelve strongly damped states.
//!
//! The extra states obey y_k' = a_k y_k + b_k (u_0 − c_0(μ)), a_k < 0: they
//! are driven by the normal form and do not act back on it, so the cycles,
//! their periods and the fold are the normal form's (μ = −1/4, r = sqrt(1/2))
//! and the Jacobian is block triangular: the Floquet multipliers are the
//! normal form's together with exp(a_k T) (T = 1). Large gains b_k make the
//! monodromy matrix far from normal, as the car's is (its norm ~150 with
//! every multiplier ≤ 1.2): the case where an orthogonal projection onto the
//! dominant subspace fails and the spectral projector is needed.
//!
//! Dominant multipliers (above the default threshold 1e-2): the trivial one,
//! the radial exp(λ), the transverse e^−2 (and, with a crossing, that state's
//! exp(a T) where it is above 1e-2); with the guard of 4 the subspace has at
//! most 8 of the 16 directions, so the subspace builds are taken.

use hunting_dynamics::DynamicsError;
use hunting_dynamics::nonlinear::{
    Observable, ParametrisedSystem, ShootingResult, ShootingSettings, ShootingStart,
    fold_by_shooting,
};

use super::normal_form::{Kind, NormalForm};

const EXTRA: usize = 12;

struct Driven {
    base: NormalForm,
    /// Decay rates a_k < 0 of the driven states, per time unit.
    rates: [f64; EXTRA],
    /// Gains b_k.
    gains: [f64; EXTRA],
    /// State 4 gets the rate slope · (μc − μ) instead (μc, slope), and no
    /// drive, if set: its mode is then invisible to the other columns of M.
    crossing: Option<(f64, f64)>,
}

impl Driven {
    fn new() -> Self {
        Self {
            base: NormalForm::shifted(Kind::Subcritical),
            // Multipliers e^−6 ≈ 2.5e-3 down to e^−28: all below the threshold.
            rates: std::array::from_fn(|k| -6.0 - 2.0 * k as f64),
            gains: std::array::from_fn(|k| {
                40.0 * (1.0 + k as f64) * if k % 2 == 0 { 1.0 } else { -1.0 }
            }),
            crossing: None,
        }
    }

    fn rate(&self, k: usize, mu: f64) -> f64 {
        match self.crossing {
            Some((mc, slope)) if k == 0 => slope * (mc - mu),
            _ => self.rates[k],
        }
    }
}

impl ParametrisedSystem for Driven {
    fn dim(&self) -> usize {
        4 + EXTRA
    }

    fn rhs(&self, mu: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        self.base.rhs(mu, &x[..4], &mut dx[..4])?;
        let drive = x[0] - self.base.centre(mu)[0];
        for k in 0..EXTRA {
            let gain = if k == 0 && self.crossing.is_some() {
                0.0
            } else {
                self.gains[k]
            };
            dx[4 + k] = self.rate(k, mu) * x[4 + k] + gain * drive;
        }
        Ok(())
    }

    fn equilibrium(&self, mu: f64) -> Result<Vec<f64>, DynamicsError> {
        let mut e = self.base.centre(mu).to_vec();
        e.resize(4 + EXTRA, 0.0);
        Ok(e)
    }

    fn observables(&self) -> &[Observable] {
        self.base.observables()
    }
}

/// The normal-form test's settings (shooting.rs), with the subspace threshold given.
fn settings(threshold: f64) -> ShootingSettings {
    ShootingSettings {
        subspace_threshold: threshold,
        ..super::shooting::settings()
    }
}

fn run(system: &Driven, threshold: f64) -> ShootingResult {
    let mut x = system.equilibrium(0.1).unwrap();
    x[0] += 0.3;
    let s = settings(threshold);
    // As in shooting.rs: 20 time units settle the cycle (the driven states
    // decay at least at rate 6, faster than the cycle's 2.4).
    let start = ShootingStart::by_simulation(system, 0.1, &x, 20.0, 5.0, &s.integrator)
        .expect("start by simulation");
    fold_by_shooting(system, &start, &s).expect("shooting")
}

#[test]
fn subspace_builds_find_the_fold_and_the_multipliers_among_damped_states() {
    let system = Driven::new();
    let sub = run(&system, 1e-2);
    let full = run(&system, 0.0);
    // The subspace builds are taken: the same continuation for fewer
    // evaluations (each of the full builds' 16 + 2 columns is one integration;
    // a subspace build takes 8 + 2).
    assert!(
        sub.stats.rhs_evaluations < full.stats.rhs_evaluations,
        "{} against {}",
        sub.stats.rhs_evaluations,
        full.stats.rhs_evaluations
    );
    let gain = system.base.observable_gain(0);
    for result in [&sub, &full] {
        let fold = result.fold.as_ref().expect("a fold");
        // Kuznetsov §8.3, tolerances as in shooting.rs (the quadratic's error
        // ≈ 8e-5 at this spacing).
        assert!(
            (fold.parameter + 0.25).abs() < 1e-3,
            "fold at {}",
            fold.parameter
        );
        assert!((fold.amplitude / gain - 0.5f64.sqrt()).abs() < 1e-2);
    }
    let mut computed = 0;
    for orbit in &sub.branch {
        let (mu, r) = (orbit.parameter, orbit.amplitudes[0] / gain);
        assert!((mu - (r.powi(4) - r * r)).abs() < 2e-5, "μ {mu}, r {r}");
        if (r * r - 0.5).abs() > 0.01 {
            assert_eq!(orbit.stable, r * r > 0.5, "μ {mu}, r {r}");
        }
        if !orbit.multipliers_computed {
            continue;
        }
        computed += 1;
        // The largest nontrivial multiplier: the radial exp(λ) or the
        // transverse e^−2 (the driven states' are below e^−6). Tolerance as
        // for the column-by-column matrix in shooting.rs (the map's global
        // error and the forward difference's truncation, 1e-5 with a factor
        // 30); the subspace builds must not add to it.
        let lambda = mu + 3.0 * r * r - 5.0 * r.powi(4);
        let expected = lambda.exp().max((-2.0f64).exp());
        assert!(
            (orbit.max_multiplier - expected).abs() < 1e-5,
            "μ {mu}, r {r}: multiplier {} vs {expected}",
            orbit.max_multiplier
        );
        let t = orbit.trivial_multiplier;
        assert!((t.re - 1.0).abs() < 1e-5 && t.im.abs() < 1e-5, "{t:?}");
    }
    assert!(computed >= 5, "{computed} orbits with multipliers");
}

#[test]
fn a_multiplier_rising_from_below_the_threshold_is_caught() {
    // The first driven state's multiplier exp(40 (μc − μ)) is e^−8 ≈ 3e-4 at
    // the start μ = 0.1, below the threshold, and crosses 1 at μc = −0.1 on
    // the stable branch, before the fold. Undriven, its mode leaves the other
    // columns of M as they are, so no subspace build's columns see it; the
    // column-by-column builds that renew the subspace (its expiry, a guard
    // Ritz value above the threshold, or the invariance residual of the
    // branch's own change) must, and every orbit below μc be unstable.
    let mc = -0.1;
    let system = Driven {
        crossing: Some((mc, 40.0)),
        ..Driven::new()
    };
    let result = run(&system, 1e-2);
    assert!(result.fold.is_some());
    let gain = system.base.observable_gain(0);
    let mut changes = 0;
    for (k, orbit) in result.branch.iter().enumerate() {
        let (mu, r) = (orbit.parameter, orbit.amplitudes[0] / gain);
        // Skipped within 0.005 of μc (the multiplier within e^±0.2 of 1) and
        // near the fold.
        if (mu - mc).abs() > 0.005 && (r * r - 0.5).abs() > 0.01 {
            assert_eq!(
                orbit.stable,
                r * r > 0.5 && mu > mc,
                "orbit {k}: μ {mu}, r {r}, computed {}, max {}",
                orbit.multipliers_computed,
                orbit.max_multiplier
            );
        }
        if k > 0 && result.branch[k - 1].stable != orbit.stable {
            changes += 1;
        }
    }
    assert_eq!(changes, 1, "one change of stability, at μc");
}
