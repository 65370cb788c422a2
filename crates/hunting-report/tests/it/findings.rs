//! The findings recover the fixture's numbers: situation means, lowest and highest cases, the
//! crosswind effect and the dominant factors, computed here from the fixture's model.

use hunting_report::{Findings, Results, analyse};

use crate::fixture::{self, ANALYSES, Fixture, N_FACTORS, N_LEVELS, SITUATIONS};

/// Means of ≤ 49 values of ~500 km/h round at ~1e-13 relative in f64: 1e-9 km/h is far
/// above that and far below any model effect (≥ 0.3 km/h).
const TOL: f64 = 1e-9;

#[test]
fn findings_recover_the_fixture_with_its_failures_left_out() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("fixture");
    Fixture::with_failures().write(&dir);
    let results = Results::read(&dir).unwrap();
    let findings = Findings::new(&results, &analyse(&results).unwrap());
    assert_eq!(findings.reference.as_deref(), Some("A"));
    for (ai, a) in ANALYSES.iter().enumerate() {
        let reference = fixture::speeds_with_failures(ai, 0);
        for (si, s) in SITUATIONS.iter().enumerate() {
            let ys = fixture::speeds_with_failures(ai, si);
            let f = findings.speed(a, s).unwrap();
            assert_eq!(f.counts.numeric, ys.len(), "{a} {s}");
            assert_eq!(f.counts.excluded(), 49 - ys.len(), "{a} {s}");
            let mean = ys.iter().map(|y| y.1).sum::<f64>() / ys.len() as f64;
            assert!((f.mean_kmh.unwrap() - mean).abs() < TOL, "{a} {s}");
            let low = ys
                .iter()
                .copied()
                .reduce(|x, y| if y.1 < x.1 { y } else { x })
                .unwrap();
            let high = ys
                .iter()
                .copied()
                .reduce(|x, y| if y.1 > x.1 { y } else { x })
                .unwrap();
            let (fl, fh) = (f.lowest.unwrap(), f.highest.unwrap());
            assert_eq!((fl.case, fh.case), (low.0, high.0), "{a} {s}");
            assert!((fl.speed_kmh - low.1).abs() < TOL && (fh.speed_kmh - high.1).abs() < TOL);
            if si == 0 {
                assert_eq!(f.wind_effect, None, "the reference has no wind effect");
                continue;
            }
            let pairs: Vec<(f64, f64)> = ys
                .iter()
                .filter_map(|&(c, y)| reference.iter().find(|r| r.0 == c).map(|r| (r.1, y)))
                .collect();
            let delta = pairs.iter().map(|(b, w)| w - b).sum::<f64>() / pairs.len() as f64;
            let base = pairs.iter().map(|(b, _)| b).sum::<f64>() / pairs.len() as f64;
            let e = f.wind_effect.unwrap();
            assert_eq!(e.pairs, pairs.len());
            assert!((e.delta_kmh - delta).abs() < TOL, "{a} {s}");
            assert!((e.percent - 100.0 * delta / base).abs() < 1e-9, "{a} {s}");
            if ys.len() == 49 {
                // Complete and the model additive: Δ is the difference of the grand means.
                let want = fixture::grand_mean(ai, si) - fixture::grand_mean(ai, 0);
                assert!((e.delta_kmh - want).abs() < TOL, "{a} {s}");
            }
        }
    }
}

#[test]
fn dominant_factors_are_the_largest_model_amplitudes() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("fixture");
    Fixture::complete().write(&dir);
    let results = Results::read(&dir).unwrap();
    let findings = Findings::new(&results, &analyse(&results).unwrap());
    for (ai, a) in ANALYSES.iter().enumerate() {
        for (si, s) in SITUATIONS.iter().enumerate() {
            let mut ranges: Vec<(usize, f64)> = (0..N_FACTORS)
                .map(|f| {
                    let e: Vec<f64> = (1..=N_LEVELS)
                        .map(|l| fixture::effect(ai, si, f, l))
                        .collect();
                    (
                        f,
                        e.iter().copied().fold(f64::MIN, f64::max)
                            - e.iter().copied().fold(f64::MAX, f64::min),
                    )
                })
                .collect();
            ranges.sort_by(|x, y| y.1.total_cmp(&x.1));
            let d = findings
                .dominant
                .iter()
                .find(|d| d.analysis == *a && d.situation == *s)
                .unwrap();
            assert!(d.balanced);
            assert_eq!(d.factors.len(), hunting_report::findings::DOMINANT_FACTORS);
            for (k, df) in d.factors.iter().enumerate() {
                assert_eq!(df.factor, ranges[k].0, "{a} {s} rank {}", k + 1);
                assert!((df.range - ranges[k].1).abs() < TOL);
                // The dominant factors are never pooled: they carry a contribution and a p.
                assert!(
                    df.contribution_percent.is_some() && df.p.is_some(),
                    "{a} {s}"
                );
            }
        }
    }
}
