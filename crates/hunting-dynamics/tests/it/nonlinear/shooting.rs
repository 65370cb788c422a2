//! Shooting and pseudo-arclength continuation on the subcritical Hopf normal
//! form (fold at μ = −1/4, r = sqrt(1/2)): the fold, both branches against
//! the analytic radius, and the Floquet multipliers against the analytic ones.

use hunting_dynamics::DynamicsError;
use hunting_dynamics::nonlinear::{
    BranchEnd, IntegratorSettings, ShootingSettings, ShootingStart, fold_by_shooting,
    fold_from_hopf,
};

use super::normal_form::{Kind, NormalForm};

/// Settings in the normal form's time unit (period 1 for ω = 2π).
pub(super) fn settings() -> ShootingSettings {
    ShootingSettings {
        integrator: IntegratorSettings {
            rtol: 1e-10,
            atol: 1e-12,
            // 1000 samples per period: peak error < 1 − cos(π/1000) ≈ 5e-6 relative.
            sample_interval: 1e-3,
            ..IntegratorSettings::default()
        },
        // μ runs 0.1 → −0.25 → 0 and r 1.05 → 0.71 → 0.05: comparable in scaled units.
        parameter_scale: Some(0.5),
        // Spacing Δr ≤ 0.03 around the fold: the quadratic's error there is
        // ≈ |μ'''| Δr³ / 6 = 17 · 2.7e-5 / 6 ≈ 8e-5 (μ = r⁴ − r², μ''' = 24 r).
        max_step: 0.03,
        initial_step: 0.02,
        points_after_fold: 40,
        ..ShootingSettings::default()
    }
}

/// How far the fold's μ may lie from −1/4. The fold is the vertex of the quadratic through
/// the three orbits around the turn, spaced Δr ≤ `max_step` = 0.03: its error is
/// ≈ |μ'''| Δr³ / 6 ≈ 8e-5 (`settings` docs); each orbit's μ is converged far below that
/// (Newton to the corrector's tolerance). FOLD_TOLERANCE is that bound with a factor 2.5
/// for the ratio of the actual spacing to the bound and the amplitude sampling (5e-6).
const FOLD_TOLERANCE: f64 = 2e-4;

fn start(system: &NormalForm, mu: f64) -> ShootingStart {
    let mut x = system.centre(mu).to_vec();
    x[0] += 0.3;
    // At μ = 0.1 the cycle attracts at rate |μ + 3r² − 5r⁴| ≈ 2.4 per unit time: 20 units settle it.
    ShootingStart::by_simulation(system, mu, &x, 20.0, 5.0, &settings().integrator)
        .expect("start by simulation")
}

#[test]
fn the_start_by_simulation_has_the_period_of_the_normal_form() {
    let system = NormalForm::shifted(Kind::Subcritical);
    let s = start(&system, 0.1);
    // θ' = ω = 2π: period 1; sampled crossings interpolated linearly, error ≪ the sample interval.
    assert!((s.period - 1.0).abs() < 1e-4, "period {}", s.period);
}

#[test]
fn shooting_finds_the_fold_and_both_branches_of_the_subcritical_normal_form() {
    let system = NormalForm::shifted(Kind::Subcritical);
    let result = fold_by_shooting(&system, &start(&system, 0.1), &settings()).expect("shooting");
    let fold = result.fold.expect("a fold");
    let gain = system.observable_gain(0);
    eprintln!(
        "fold μ = {:.6}, r = {:.5}, {} points, end {:?}, {} rhs evaluations",
        fold.parameter,
        fold.amplitude / gain,
        result.branch.len(),
        result.end,
        result.stats.rhs_evaluations
    );
    // Kuznetsov §8.3: the cycles fold at μ = −1/4, r = sqrt(1/2).
    assert!(
        (fold.parameter + 0.25).abs() < FOLD_TOLERANCE,
        "fold at {}",
        fold.parameter
    );
    assert!((fold.amplitude / gain - 0.5f64.sqrt()).abs() < 1e-2);
    // Past the fold the unstable branch shrinks toward the Hopf point at μ = 0.
    assert!(
        matches!(result.end, BranchEnd::PastFold | BranchEnd::Collapsed),
        "{:?}",
        result.end
    );

    let mut unstable = 0;
    let mut computed = 0;
    for orbit in &result.branch {
        let mu = orbit.parameter;
        let r = orbit.amplitudes[0] / gain;
        // Every point lies on μ = r⁴ − r² (cycles of r' = μr + r³ − r⁵);
        // error budget: amplitude sampling 5e-6 relative, Newton 1e-8.
        assert!((mu - (r.powi(4) - r * r)).abs() < 2e-5, "μ {mu}, r {r}");
        // The other observables carry the same r times their gains.
        for (k, gain_k) in [
            (1, system.observable_gain(1)),
            (2, system.observable_gain(3)),
        ] {
            assert!((orbit.amplitudes[k] / gain_k - r).abs() < 1e-4 * r.max(0.1));
        }
        // Period 2π/ω = 1 on every cycle of the normal form.
        assert!((orbit.period - 1.0).abs() < 1e-7, "period {}", orbit.period);
        // r(μ) of the branch the point is on (skipping the fold, where r(μ) is ill-conditioned).
        if (mu + 0.25).abs() > 0.01 {
            let root = (1.0 + 4.0 * mu).sqrt();
            let analytic = if r * r > 0.5 {
                ((1.0 + root) / 2.0).sqrt()
            } else {
                ((1.0 - root) / 2.0).sqrt()
            };
            assert!((r - analytic).abs() < 1e-4, "μ {mu}: r {r} vs {analytic}");
        }
        // Floquet multipliers: the trivial one is 1 to the error of M, which
        // is the fixed-mesh map's global error (rtol 1e-10 → ≈ 1e-9) plus
        // the forward difference's truncation, ≈ fd_step × (s_x + |x|) / s_x
        // ≈ 1e-7 × 3 (flow_map docs): 1e-5 leaves a factor 30. The radial
        // one is exp(λ T) with λ = μ + 3r² − 5r⁴, T = 1, the transverse ones e^−2 and e^−5.
        if (r * r - 0.5).abs() > 0.01 {
            assert_eq!(orbit.stable, r * r > 0.5, "μ {mu}, r {r}");
        }
        if !orbit.stable {
            unstable += 1;
        }
        // Multipliers are computed at every `floquet_every`-th point and around
        // the fold; the stability of the others is inferred (checked above).
        if !orbit.multipliers_computed {
            assert!(orbit.max_multiplier.is_nan());
            continue;
        }
        computed += 1;
        let t = orbit.trivial_multiplier;
        assert!(
            (t.re - 1.0).abs() < 1e-5 && t.im.abs() < 1e-5,
            "μ {mu}, r {r}, it {}: {t:?}, max {}",
            orbit.newton_iterations,
            orbit.max_multiplier
        );
        let lambda = mu + 3.0 * r * r - 5.0 * r.powi(4);
        let expected = lambda.exp().max((-2.0f64).exp());
        assert!(
            (orbit.max_multiplier - expected).abs() < 1e-5,
            "μ {mu}, r {r}: multiplier {} vs {expected}",
            orbit.max_multiplier
        );
    }
    assert!(unstable >= 10, "{unstable} unstable points");
    // First, last, the three around the fold, and every 4th point (default settings),
    // a point at the fine cap near the fold counting as fold_step / max_step of one: so
    // no more than 4 × max_step / fold_step − 1 points in a row go without.
    let s = settings();
    assert!(computed >= 5, "{computed} orbits with multipliers");
    let longest_gap = result
        .branch
        .split(|o| o.multipliers_computed)
        .map(|gap| gap.len())
        .max()
        .unwrap_or(0);
    let allowed = (s.floquet_every as f64 * s.max_step / s.fold_step).round() as usize - 1;
    assert!(
        longest_gap <= allowed,
        "{longest_gap} orbits in a row without multipliers (at most {allowed}), {computed} of {}",
        result.branch.len()
    );
}

#[test]
fn a_change_of_stability_away_from_the_fold_is_found_between_computed_orbits() {
    // The stable cycles r² = (1 + sqrt(1 + 4μ))/2 lose stability at μc = −0.1,
    // before the fold at μ = −1/4, through the transverse multiplier
    // exp(4 (μc − μ)) (normal_form.rs docs): no fold marks it, so the
    // multipliers computed at every 4th orbit must bracket it and the orbits
    // between be computed until the change lies between neighbours.
    let mc = -0.1;
    let system = NormalForm {
        transverse_crossing: Some(mc),
        ..NormalForm::shifted(Kind::Subcritical)
    };
    let result = fold_by_shooting(&system, &start(&system, 0.1), &settings()).expect("shooting");
    assert!(result.fold.is_some());
    let gain = system.observable_gain(0);
    let mut changes = 0;
    for (k, orbit) in result.branch.iter().enumerate() {
        let (mu, r) = (orbit.parameter, orbit.amplitudes[0] / gain);
        // Stable: on the outer branch (r² > 1/2) and above μc. Skipped within
        // 0.01 of either boundary, where a multiplier is within ~4 % of 1.
        if (mu - mc).abs() > 0.01 && (r * r - 0.5).abs() > 0.01 {
            assert_eq!(
                orbit.stable,
                r * r > 0.5 && mu > mc,
                "orbit {k}: μ {mu}, r {r}, computed {}",
                orbit.multipliers_computed
            );
        }
        if k > 0 && result.branch[k - 1].stable != orbit.stable {
            changes += 1;
            // Every change of stability lies between two computed orbits.
            assert!(
                orbit.multipliers_computed && result.branch[k - 1].multipliers_computed,
                "change at orbit {k} not between computed orbits"
            );
        }
    }
    assert_eq!(
        changes, 1,
        "one change of stability, at μc (the fold adds none)"
    );
}

#[test]
fn from_the_hopf_point_the_subcritical_branch_runs_down_to_the_fold() {
    // Started at the Hopf point μ = 0 with r = 0.05: the unstable cycles r² = (1 − sqrt(1 + 4μ))/2
    // lie below it and fold at μ = −1/4 (Kuznetsov §8.3), then the stable branch rises.
    let system = NormalForm::shifted(Kind::Subcritical);
    let gain = system.observable_gain(0);
    let result = fold_from_hopf(&system, 0.0, 0.05 * gain, &settings()).expect("shooting");
    let fold = result.fold.expect("a fold");
    assert!(
        (fold.parameter + 0.25).abs() < FOLD_TOLERANCE,
        "fold at {}",
        fold.parameter
    );
    assert!((fold.amplitude / gain - 0.5f64.sqrt()).abs() < 1e-2);
    let first = &result.branch[0];
    let r = first.amplitudes[0] / gain;
    // On the branch μ = r⁴ − r², within the amplitude sampling error (as above).
    assert!(
        (first.parameter - (r.powi(4) - r * r)).abs() < 2e-5,
        "{first:?}"
    );
    assert!(
        !first.stable,
        "cycles born at a subcritical Hopf point are unstable"
    );
    assert!((first.period - 1.0).abs() < 1e-7);
}

#[test]
fn a_wiggle_of_the_branch_from_the_hopf_point_is_not_taken_for_its_fold() {
    // μ along the branch turns up at μ = −0.1706 and falls again to the fold at −1/4
    // (normal_form docs, the wiggle). A continuation that stopped at the first turn would
    // report −0.17: above the lowest μ with a stable cycle, the unsafe side.
    let system = NormalForm::shifted(Kind::Wiggle);
    let gain = system.observable_gain(0);
    let result = fold_from_hopf(&system, 0.0, 0.05 * gain, &settings()).expect("shooting");
    // The continuation did see the wiggle: μ rose between two orbits inside it.
    let turned_up = result.branch.windows(2).any(|w| {
        let r = w[1].amplitudes[0] / gain;
        w[1].parameter > w[0].parameter && (0.48..0.55).contains(&r)
    });
    assert!(turned_up, "the branch stepped over the wiggle");
    let fold = result.fold.expect("a fold");
    // The same bound as the subcritical form's (the bump is 5.6e-9 at the fold).
    assert!(
        (fold.parameter + 0.25).abs() < FOLD_TOLERANCE,
        "fold at {}",
        fold.parameter
    );
    assert!((fold.amplitude / gain - 0.5f64.sqrt()).abs() < 1e-2);
}

#[test]
fn from_a_supercritical_hopf_point_the_branch_rises_and_has_no_fold() {
    // r' = μ r − r³: cycles r = sqrt(μ) above μ = 0 only.
    let system = NormalForm::shifted(Kind::Supercritical);
    let gain = system.observable_gain(0);
    let result = fold_from_hopf(&system, 0.0, 0.05 * gain, &settings()).expect("shooting");
    assert_eq!(result.end, BranchEnd::Supercritical);
    assert!(result.fold.is_none());
    for o in &result.branch {
        let r = o.amplitudes[0] / gain;
        assert!(
            (o.parameter - r * r).abs() < 2e-5,
            "μ {} r {r}",
            o.parameter
        );
        assert!(
            o.stable,
            "supercritical cycles are stable: {}",
            o.max_multiplier
        );
    }
}

#[test]
fn shooting_rejects_a_start_of_the_wrong_length_and_bad_settings() {
    let system = NormalForm::new(Kind::Subcritical);
    let bad = ShootingStart {
        parameter: 0.1,
        state: vec![1.0; 3],
        period: 1.0,
    };
    assert!(matches!(
        fold_by_shooting(&system, &bad, &settings()),
        Err(DynamicsError::StateLength {
            expected: 4,
            found: 3
        })
    ));
    let s = ShootingSettings {
        fd_step: -1.0,
        ..settings()
    };
    assert!(matches!(
        fold_by_shooting(&system, &start(&system, 0.1), &s),
        Err(DynamicsError::InvalidSetting {
            field: "shooting.fd_step",
            ..
        })
    ));
}

#[test]
fn a_wiggle_is_not_taken_for_the_fold_when_the_branch_turns_down_within_the_points_after_it() {
    // The wiggle form with fewer points after the fold than the default test's 40. With
    // these settings the branch rises for 14 points past its first turn (−0.17061, to
    // −0.15784 at r = 0.538) and falls below that turn 7 points later. Stopping after
    // `points_after_fold` points, whatever they did, reports −0.1706 (the unsafe side)
    // for any count up to 20; the continuation goes on while the last
    // `points_after_fold` points do not all rise, so from 15 points on (a window longer
    // than the rise) it sees the branch turn down, follows it below the turn and finds
    // the lowest fold, −1/4 (normal_form docs). The tolerance is the default test's.
    let system = NormalForm::shifted(Kind::Wiggle);
    let gain = system.observable_gain(0);
    for points_after_fold in 15..=20 {
        let settings = ShootingSettings {
            points_after_fold,
            ..settings()
        };
        let result = fold_from_hopf(&system, 0.0, 0.05 * gain, &settings).expect("shooting");
        let fold = result.fold.expect("a fold");
        assert!(
            (fold.parameter + 0.25).abs() < FOLD_TOLERANCE,
            "{points_after_fold} points after the fold: fold at {}",
            fold.parameter
        );
    }
}
