//! The multi-start search on the three-fold normal form of `normal-forms.md`:
//! a start from one small disturbance near the Hopf point finds the inner fold
//! μ₁ ≈ −15.92 (the wrong, unsafe answer; the branch born at the Hopf point
//! folds there as well); the search must find the outer fold μ₃ = −101.25.

use hunting_dynamics::nonlinear::{
    AttractorKind, ClassifySettings, IntegratorSettings, NonlinearSettings, SearchSettings,
    cross_check, search_critical,
};

use super::normal_form::{Kind, NormalForm, three_fold_p};

/// μ₁ = P(1), the fold of the branch born at the Hopf point.
const MU1: f64 = -191.0 / 12.0;
/// μ₃ = P(9), the fold of the outer branch: the lowest stable cycle.
pub(super) const MU3: f64 = -101.25;

/// Settings in the normal form's time unit (period 1 for ω = 2π). Tolerance of
/// the result: 1e-3 (issue 10); the path-following resolution is 1e-3, so the
/// bracket's midpoint is within 5e-4 of the fold as resolved; near the outer
/// fold the bottleneck passage lasts π / (18·sqrt(20·18 δμ)) ≈ 1.2 time units at
/// δμ = 1e-3 (ṡ ≈ 18 (δμ − 20 (s − 9)²)), far shorter than the windows, so no
/// run there needs the trend rule.
pub(super) fn settings() -> NonlinearSettings {
    NonlinearSettings {
        integrator: IntegratorSettings {
            rtol: 1e-8,
            atol: 1e-10,
            sample_interval: 2e-3,
            ..IntegratorSettings::default()
        },
        classify: ClassifySettings {
            settle_time: 5.0,
            window: 3.0,
            max_time: 200.0,
            steady_tolerance: 1e-3,
            decay_fraction: 0.05,
        },
        step: 5.0,
        resolution: 1e-3,
        min_parameter: -150.0,
        max_parameter: 20.0,
        search: SearchSettings {
            // μ = 5: the middle branch (s ∈ (1, 4)) and the outer one (s > 9) are both
            // stable there, separated by the unstable cycle at s ≈ 5.0 (P(5) = 5.42).
            start_parameters: vec![5.0],
            ..SearchSettings::default()
        },
        ..NonlinearSettings::default()
    }
}

/// One small disturbance (r = 1.5, inside the middle branch's basin) and path
/// following from it: the fold of the middle branch, μ₁, again the wrong answer.
#[test]
fn one_small_disturbance_finds_the_inner_fold_the_wrong_answer() {
    let system = NormalForm::new(Kind::ThreeFolds);
    let gain = system.observable_gain(0);
    let s = NonlinearSettings {
        search: SearchSettings {
            amplitudes: vec![1.5 / gain],
            ..settings().search
        },
        ..settings()
    };
    let result = search_critical(&system, None, &s).expect("search");
    let critical = result.critical().expect("a fold");
    assert!((critical - MU1).abs() < 1e-3, "critical {critical}");
}

/// The equilibrium shift of `NormalForm::shifted` is left out here: path following
/// carries the state across parameter steps of 5, which would move the centre by
/// 5 c1 and throw the start out of the middle basin.
#[test]
fn the_search_finds_the_outer_fold_and_keeps_the_inner_branch() {
    let system = NormalForm::new(Kind::ThreeFolds);
    let gain = system.observable_gain(0);
    // Starts on the primary observable u0: a displacement d of u0 gives the cycle plane
    // r = d · gain (z = Qᵀ d), so d = r / gain puts r at 1.5 (middle basin, s = 2.25
    // between the unstable s = 1 and s ≈ 5.0) and 3.5 (outer basin, s = 12.25 > 5.0).
    let s = NonlinearSettings {
        search: SearchSettings {
            amplitudes: vec![1.5 / gain, 3.5 / gain],
            ..settings().search
        },
        ..settings()
    };
    let result = search_critical(&system, None, &s).expect("search");
    let cycles = result
        .attractors
        .iter()
        .filter(|a| a.kind == AttractorKind::Cycle)
        .count();
    assert_eq!(cycles, result.attractors.len(), "{:?}", result.attractors);
    let folds: Vec<f64> = result.branches.iter().filter_map(|b| b.fold()).collect();
    assert!(
        folds.iter().any(|f| (f - MU1).abs() < 1e-3),
        "the middle branch folds at μ₁: {folds:?}"
    );
    let critical = result.critical().expect("a critical parameter");
    assert!(
        (critical - MU3).abs() < 1e-3,
        "critical {critical}, folds {folds:?}"
    );
    // The adopted branch is the large one: its cycles have s > 9 near the fold.
    let adopted = &result.branches[result.adopted.unwrap()];
    let lowest = adopted.path.lowest_cycle().unwrap();
    let r = lowest.amplitudes[0] / gain;
    assert!((r * r - 9.0).abs() < 0.5, "r² {} at the outer fold", r * r);
    // μ = P(r²) on the branch, within the amplitude sampling (1 − cos(π/500) ≈ 2e-5
    // relative in r) and the classifier's steady tolerance: P′ ≈ 0 at the fold, so a
    // loose bound of 0.1 in μ is quadratic-small there.
    assert!((three_fold_p(r * r) - lowest.parameter).abs() < 0.1);

    // Cross-check on the adopted cycle: sustained 2 units above, decays 2 below.
    let s = NonlinearSettings {
        search: SearchSettings {
            cross_check_offset: 2.0,
            cross_check_time: 20.0,
            ..s.search
        },
        ..s
    };
    let check = cross_check(&system, critical, &lowest.final_state, &s).expect("cross-check");
    assert!(check.above.oscillating, "{check:?}");
    assert!(!check.below.oscillating, "{check:?}");
    assert!(check.agrees);
}

/// The three-fold normal form about the origin is odd, f(μ, −x) = −f(μ, x): mirror
/// symmetric with M = −I and x_e = 0 = M x_e.
struct Odd(NormalForm);

impl hunting_dynamics::nonlinear::ParametrisedSystem for Odd {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(
        &self,
        mu: f64,
        x: &[f64],
        dx: &mut [f64],
    ) -> Result<(), hunting_dynamics::DynamicsError> {
        self.0.rhs(mu, x, dx)
    }
    fn equilibrium(&self, mu: f64) -> Result<Vec<f64>, hunting_dynamics::DynamicsError> {
        self.0.equilibrium(mu)
    }
    fn observables(&self) -> &[hunting_dynamics::nonlinear::Observable] {
        self.0.observables()
    }
    fn mirror(&self, x: &[f64]) -> Option<Vec<f64>> {
        Some(x.iter().map(|v| -v).collect())
    }
}

#[test]
fn a_mirror_image_start_is_taken_from_its_twin_and_gives_the_same_fold() {
    let system = Odd(NormalForm::new(Kind::ThreeFolds));
    assert_eq!(system.0.centre(5.0), [0.0; 4], "about the origin");
    let gain = system.0.observable_gain(0);
    let with = |skip: bool| NonlinearSettings {
        search: SearchSettings {
            amplitudes: vec![1.5 / gain, 3.5 / gain],
            skip_mirror_images: skip,
            ..settings().search
        },
        ..settings()
    };
    let skipped = search_critical(&system, None, &with(true)).expect("search");
    let all = search_critical(&system, None, &with(false)).expect("search");
    // Patterns primary+ then primary−, two amplitudes each: the two − runs mirror the + runs.
    assert_eq!(skipped.attractors.len(), 4);
    let mirrored: Vec<Option<usize>> = skipped.attractors.iter().map(|a| a.mirror_of).collect();
    assert_eq!(mirrored, [None, None, Some(0), Some(1)]);
    for (a, b) in skipped.attractors.iter().zip(&all.attractors) {
        assert_eq!(a.pattern, b.pattern);
        assert_eq!(a.kind, b.kind);
        assert!(b.mirror_of.is_none());
        // The run made from the mirrored start ends on the mirror image of its twin's
        // cycle: the same amplitude to the classifier's steady tolerance (1e-3).
        assert!(
            (a.amplitude - b.amplitude).abs() <= 1e-3 * b.amplitude,
            "{a:?} vs {b:?}"
        );
        assert_eq!(a.branch, b.branch, "{a:?} vs {b:?}");
    }
    for a in &skipped.attractors[2..] {
        let twin = &skipped.attractors[a.mirror_of.unwrap()];
        assert_eq!((a.amplitude, a.frequency), (twin.amplitude, twin.frequency));
    }
    let (c_skip, c_all) = (skipped.critical().unwrap(), all.critical().unwrap());
    assert!(
        (c_skip - MU3).abs() < 1e-3 && (c_all - MU3).abs() < 1e-3,
        "{c_skip} {c_all}"
    );
    assert!(skipped.stats.rhs_evaluations < all.stats.rhs_evaluations);
    // Not symmetric (the default `mirror`): every start is run.
    let plain = search_critical(&system.0, None, &with(true)).expect("search");
    assert!(plain.attractors.iter().all(|a| a.mirror_of.is_none()));
}
