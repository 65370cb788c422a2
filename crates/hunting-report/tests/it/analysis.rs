//! The analyses recover a known additive model exactly (orthogonality makes this exact).

use hunting_report::analysis::AnovaUnavailable;
use hunting_report::{Results, analyse};

use crate::fixture::{self, ANALYSES, Fixture, N_FACTORS, N_LEVELS, SITUATIONS};

/// Sums of 7–49 values of ~500 km/h in f64 round at ~1e-13 relative; 1e-9 km/h (and 1e-6
/// (km/h)² for sums of squares of ~1e5) is far above that and far below any model effect
/// (≥ 0.3 km/h), so a wrong formula cannot pass.
const TOL: f64 = 1e-9;
const TOL_SS: f64 = 1e-6;

fn read(f: Fixture) -> (tempfile::TempDir, Results) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("fixture");
    f.write(&dir);
    let r = Results::read(&dir).unwrap();
    (tmp, r)
}

#[test]
fn level_means_ranges_and_ranks_recover_the_model() {
    let (_t, results) = read(Fixture::complete());
    let a = analyse(&results).unwrap();
    assert!(a.orthogonal);
    for (ai, an) in ANALYSES.iter().enumerate() {
        for (si, s) in SITUATIONS.iter().enumerate() {
            let r = a.response(an, s).unwrap();
            assert!(r.balanced, "{an} {s}");
            assert!((r.grand_mean.unwrap() - fixture::grand_mean(ai, si)).abs() < TOL);
            let mut model_ranges = Vec::new();
            for f in 0..N_FACTORS {
                let fe = &r.factors[f];
                for m in &fe.means {
                    let want = fixture::grand_mean(ai, si) + fixture::effect(ai, si, f, m.level);
                    assert!(
                        (m.mean.unwrap() - want).abs() < TOL,
                        "{an} {s} f{f} l{}",
                        m.level
                    );
                    assert_eq!((m.n, m.n_planned), (7, 7));
                }
                let e: Vec<f64> = (1..=N_LEVELS)
                    .map(|l| fixture::effect(ai, si, f, l))
                    .collect();
                let range = e.iter().copied().fold(f64::MIN, f64::max)
                    - e.iter().copied().fold(f64::MAX, f64::min);
                assert!((fe.range.unwrap() - range).abs() < TOL);
                model_ranges.push((f, range));
            }
            model_ranges.sort_by(|x, y| y.1.total_cmp(&x.1));
            for (rank, (f, _)) in model_ranges.iter().enumerate() {
                assert_eq!(r.factors[*f].rank, Some(rank + 1), "{an} {s} factor {f}");
            }
        }
    }
}

#[test]
fn anova_sums_of_squares_recover_the_model_and_pooling_follows_the_rule() {
    let (_t, results) = read(Fixture::complete());
    let a = analyse(&results).unwrap();
    for (ai, an) in ANALYSES.iter().enumerate() {
        for (si, s) in SITUATIONS.iter().enumerate() {
            let t = a.response(an, s).unwrap().anova.as_ref().unwrap();
            // Each level appears 7 times, so SS_f = 7 Σ_l e_f(l)²; the model is additive, so
            // the factors account for all of SS_T and the residual of the saturated array is 0.
            let want: Vec<f64> = (0..N_FACTORS)
                .map(|f| {
                    7.0 * (1..=N_LEVELS)
                        .map(|l| fixture::effect(ai, si, f, l).powi(2))
                        .sum::<f64>()
                })
                .collect();
            let total: f64 = want.iter().sum();
            assert!((t.ss_total - total).abs() < TOL_SS);
            assert_eq!((t.dof_total, t.dof_residual), (48, 0));
            assert!(t.ss_residual.abs() < TOL_SS);
            for row in &t.rows {
                assert!(
                    (row.ss - want[row.factor]).abs() < TOL_SS,
                    "{an} {s} f{}",
                    row.factor
                );
                assert_eq!(row.dof, 6);
                let pct = 100.0 * want[row.factor] / total;
                assert!((row.contribution_percent - pct).abs() < 1e-9);
                assert_eq!(
                    row.pooled,
                    pct < hunting_report::analysis::anova::POOL_BELOW_PERCENT,
                    "{an} {s} f{}",
                    row.factor
                );
            }
            let pooled_ss: f64 = t.rows.iter().filter(|r| r.pooled).map(|r| r.ss).sum();
            assert!((t.ss_error - pooled_ss).abs() < TOL_SS);
            let ms_e = t.ms_error.unwrap();
            for row in t.rows.iter().filter(|r| !r.pooled) {
                assert!((row.f.unwrap() - row.ms / ms_e).abs() < 1e-9 * row.f.unwrap());
            }
        }
    }
}

#[test]
fn best_combination_and_prediction_match_the_model_optimum() {
    let (_t, results) = read(Fixture::complete());
    let a = analyse(&results).unwrap();
    for (ai, an) in ANALYSES.iter().enumerate() {
        for (si, s) in SITUATIONS.iter().enumerate() {
            let b = a.response(an, s).unwrap().best.as_ref().unwrap();
            let mut best = [0usize; N_FACTORS];
            for f in 0..N_FACTORS {
                best[f] = (1..=N_LEVELS)
                    .max_by(|&x, &y| {
                        fixture::effect(ai, si, f, x).total_cmp(&fixture::effect(ai, si, f, y))
                    })
                    .unwrap();
            }
            assert_eq!(b.levels, best.to_vec());
            // The model is additive, so the main-effects prediction is the model value there.
            assert!((b.predicted - fixture::model(ai, si, &best)).abs() < TOL);
        }
    }
}

#[test]
fn signal_noise_level_means_match_the_model() {
    let (_t, results) = read(Fixture::complete());
    let a = analyse(&results).unwrap();
    let runs = fixture::l49();
    for (ai, an) in ANALYSES.iter().enumerate() {
        let sn = a.signal_noise.iter().find(|r| r.analysis == *an).unwrap();
        assert!(sn.balanced);
        for f in 0..N_FACTORS {
            for l in 1..=N_LEVELS {
                let etas: Vec<f64> = runs
                    .iter()
                    .filter(|r| r[f] == l)
                    .map(|r| {
                        let inv: f64 = (0..3)
                            .map(|s| 1.0 / fixture::model(ai, s, r).powi(2))
                            .sum::<f64>()
                            / 3.0;
                        -10.0 * inv.log10()
                    })
                    .collect();
                let want = etas.iter().sum::<f64>() / etas.len() as f64;
                assert!((sn.factors[f].means[l - 1].mean.unwrap() - want).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn ranking_comparison_sees_the_wind_promote_a_factor() {
    let (_t, results) = read(Fixture::complete());
    let a = analyse(&results).unwrap();
    let lin = a.rankings.iter().find(|r| r.analysis == "linear").unwrap();
    // The linear amplitudes only scale with the situation: identical rankings, ρ = 1.
    for (_, _, rho) in &lin.spearman {
        assert!((rho.unwrap() - 1.0).abs() < 1e-12);
    }
    assert!(
        lin.ranks[3].iter().all(|r| *r == Some(1)),
        "factor 4 leads the linear ranking"
    );
    let non = a
        .rankings
        .iter()
        .find(|r| r.analysis == "nonlinear")
        .unwrap();
    // Factor 7 (index 6) is minor in A and C but second in B.
    assert_eq!(non.ranks[6][1], Some(2));
    assert!(non.ranks[6][0].unwrap() > 4 && non.ranks[6][2].unwrap() > 4);
    let ab = non
        .spearman
        .iter()
        .find(|(x, y, _)| x == "A" && y == "B")
        .unwrap();
    assert!(ab.2.unwrap() < 1.0);
}

#[test]
fn failed_missing_and_limit_runs_are_excluded_counted_and_unbalance_the_analysis() {
    let (_t, results) = read(Fixture::with_failures());
    let a = analyse(&results).unwrap();
    let runs = fixture::l49();

    // Untouched responses stay balanced and exact.
    let lin_a = a.response("linear", "A").unwrap();
    assert!(
        lin_a.balanced,
        "the superseding ok record replaces the failed one"
    );
    assert!(lin_a.anova.is_ok());

    for (ai, si, case, failed, missing, limit) in [
        (0, 2, fixture::FAILED_LINEAR_C_CASE, 1, 0, 0),
        (1, 1, fixture::MISSING_NONLINEAR_B_CASE, 0, 1, 0),
        (1, 2, fixture::LIMIT_NONLINEAR_C_CASE, 0, 0, 1),
    ] {
        let r = a.response(ANALYSES[ai], SITUATIONS[si]).unwrap();
        assert_eq!(
            (r.counts.failed, r.counts.missing, r.counts.stable_to_limit),
            (failed, missing, limit)
        );
        assert_eq!(r.counts.numeric, 48);
        assert!(!r.balanced);
        assert_eq!(
            r.anova,
            Err(AnovaUnavailable::RunsWithoutNumber {
                excluded: 1,
                planned: 49
            })
        );
        assert!(r.best.is_none());
        // The level holding the excluded run averages the other six runs, n = 6 of 7.
        let excluded = runs[case - 1];
        for f in 0..N_FACTORS {
            let m = &r.factors[f].means[excluded[f] - 1];
            assert_eq!((m.n, m.n_planned), (6, 7));
            let others: Vec<f64> = runs
                .iter()
                .enumerate()
                .filter(|(i, row)| row[f] == excluded[f] && i + 1 != case)
                .map(|(_, row)| fixture::model(ai, si, row))
                .collect();
            let want = others.iter().sum::<f64>() / 6.0;
            assert!((m.mean.unwrap() - want).abs() < TOL);
        }
    }
    // S/N needs every situation: both analyses lose a case.
    for sn in &a.signal_noise {
        assert!(!sn.balanced);
        assert!(sn.best.is_none());
    }
}
