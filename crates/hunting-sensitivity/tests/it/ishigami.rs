//! The Ishigami function (Ishigami & Homma 1990, "An importance quantification technique in
//! uncertainty analysis for computer models", ISUMA '90), the standard test of Sobol'
//! estimators: f(x) = sin x1 + a sin² x2 + b x3⁴ sin x1, x uniform on [−π, π]³, a = 7, b = 0.1
//! (the values of Saltelli et al. 2010, Sect. 4, and of issue 31). x3 acts only through its
//! interaction with x1, so S3 = 0 while S_T3 > 0.

use std::f64::consts::PI;

use hunting_sensitivity::{Bootstrap, Range, saltelli, sobol_indices};

use crate::common::{all, assert_within, pairs, responses};

const A: f64 = 7.0;
const B: f64 = 0.1;

/// f(x) at unit-cube point `u`, each coordinate mapped onto [−π, π].
fn ishigami(u: &[f64]) -> f64 {
    let range = Range::new(-PI, PI, false).unwrap();
    let x: Vec<f64> = u.iter().map(|&v| range.map(v)).collect();
    x[0].sin() + A * x[1].sin().powi(2) + B * x[2].powi(4) * x[0].sin()
}

/// The analytic partial variances (Sobol' & Levitan 1999, Comput. Phys. Commun. 117, Sect. 4;
/// Saltelli et al. 2000, *Sensitivity Analysis*, Wiley, p. 179):
/// V = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2, V1 = (1 + bπ⁴/5)²/2, V2 = a²/8, V3 = 0,
/// V13 = b²π⁸ (1/18 − 1/50) = 8b²π⁸/225, and no other term.
/// Returns (S1, S2, S3, S_T1, S_T2, S_T3, 1 − Σ S_i); the interaction share is V13/V.
fn analytic() -> [f64; 7] {
    let (pi4, pi8) = (PI.powi(4), PI.powi(8));
    let v = A * A / 8.0 + B * pi4 / 5.0 + B * B * pi8 / 18.0 + 0.5;
    let v1 = (1.0 + B * pi4 / 5.0).powi(2) / 2.0;
    let v2 = A * A / 8.0;
    let v13 = 8.0 * B * B * pi8 / 225.0;
    [
        v1 / v,
        v2 / v,
        0.0,
        (v1 + v13) / v,
        v2 / v,
        v13 / v,
        v13 / v,
    ]
}

#[test]
fn the_analytic_indices_are_those_the_issue_quotes() {
    // Issue 31 quotes them to four places; the formulas above must give the same.
    let quoted = [0.3139, 0.4424, 0.0, 0.5576, 0.4424, 0.2437];
    for (i, (&s, q)) in analytic().iter().zip(quoted).enumerate() {
        assert!((s - q).abs() < 0.5e-4, "index {i}: {s:.6} against {q}");
    }
}

#[test]
fn every_index_lies_within_its_interval_at_n_4096() {
    let sample = saltelli(3, 4096, 1).unwrap();
    let y = responses(&sample, ishigami);
    let s = sobol_indices(sample.layout(), &y, &Bootstrap::default()).unwrap();
    assert_within("ishigami N=4096", &all(&s), &analytic());
    // The pairs (1, 2), (1, 3), (2, 3): only x1 and x3 interact, by V13 (`analytic` docs), so
    // their pair holds the whole interaction share and the others none.
    let v13 = analytic()[6];
    assert_within("ishigami pairs N=4096", &pairs(&s), &[0.0, v13, 0.0]);
    assert_eq!(
        s.pairs.iter().map(|p| p.factors).collect::<Vec<_>>(),
        vec![[0, 1], [0, 2], [1, 2]]
    );
    assert_eq!((s.rows_used, s.excluded.clone()), (4096, vec![0, 0, 0]));
    assert_eq!((s.resamples, s.confidence), (1000, 0.95));
}

/// The relative standard deviation of a percentile interval's width from `resamples`
/// bootstrap draws, for a normal bootstrap distribution at 95 %: the sample p-quantile of B
/// draws has variance p(1 − p) / (B φ(z_p)²) σ², the p- and (1 − p)-quantiles covariance
/// p² / (B φ(z_p)²) σ² (Serfling 1980, *Approximation Theorems of Mathematical Statistics*,
/// Sect. 2.3.3), so the width w = 2 z σ has Var(w) = 2p(1 − 2p) / (B φ²) σ².
fn width_noise_of_the_resampling(resamples: usize) -> f64 {
    let p = 0.025;
    let z: f64 = 1.959_963_984_540_054; // Φ⁻¹(0.975)
    let density = (-z * z / 2.0).exp() / (2.0 * PI).sqrt();
    (2.0 * p * (1.0 - 2.0 * p) / resamples as f64).sqrt() / density / (2.0 * z)
}

/// The influence values of the 2k + 1 estimates at each base row of a complete Saltelli
/// sample: for an estimate R = n̄ / d̄ (a ratio of row means), ψ_j = (n_j − R d_j) / d̄ (the
/// delta method; Efron & Tibshirani 1993, ch. 21), with d_j = ((f(A)_j − c)² + (f(B)_j − c)²)/2
/// the rows' share of V(Y), n_j = (f(B)_j − c)(f(AB_i)_j − f(A)_j) for S_i (Saltelli et al.
/// 2010, Table 2 (b)) and n_j = (f(A)_j − f(AB_i)_j)²/2 for S_Ti (Jansen 1999); the
/// interaction share's is −Σ_i ψ(S_i). The bootstrap's spread of an estimate is sd(ψ)/√M.
fn influence(y: &[Option<f64>], k: usize, n: usize) -> Vec<Vec<f64>> {
    let f = |block: usize, j: usize| y[block * n + j].unwrap();
    let c = (0..n).map(|j| f(0, j) + f(1, j)).sum::<f64>() / (2 * n) as f64;
    let d: Vec<f64> = (0..n)
        .map(|j| ((f(0, j) - c).powi(2) + (f(1, j) - c).powi(2)) / 2.0)
        .collect();
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let variance = mean(&d);
    let ratio_influence = |numerator: Vec<f64>| {
        let r = mean(&numerator) / variance;
        numerator
            .iter()
            .zip(&d)
            .map(|(nj, dj)| (nj - r * dj) / variance)
            .collect::<Vec<f64>>()
    };
    let mut psi: Vec<Vec<f64>> = (0..k)
        .map(|i| {
            ratio_influence(
                (0..n)
                    .map(|j| (f(1, j) - c) * (f(2 + i, j) - f(0, j)))
                    .collect(),
            )
        })
        .collect();
    psi.extend((0..k).map(|i| {
        ratio_influence(
            (0..n)
                .map(|j| (f(0, j) - f(2 + i, j)).powi(2) / 2.0)
                .collect(),
        )
    }));
    psi.push(
        (0..n)
            .map(|j| -(0..k).map(|i| psi[i][j]).sum::<f64>())
            .collect(),
    );
    psi
}

/// The standard deviation of `x`.
fn spread(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
}

#[test]
fn the_intervals_narrow_as_one_over_the_root_of_n() {
    // A percentile interval of an asymptotically normal estimate has the width
    // w ≈ 2 z_0.975 sd(ψ)/√M, ψ its influence values (`influence`). From N = 1024 to N = 4096
    // (all rows present, M = N) the width should therefore shrink by
    // √(4096/1024) · sd_1024(ψ)/sd_4096(ψ) = 2 × (how far the two samples' own spreads differ).
    // That factor is measured on the samples, not assumed; what remains is the resampling
    // noise of both widths (B = 1000 draws each), whose three standard deviations are the
    // tolerance: 2 · 3 √2 · 0.030 = 0.26 on the ratio of 2.
    let bootstrap = Bootstrap::default();
    let measure = |n: usize| {
        let sample = saltelli(3, n, 0).unwrap();
        let y = responses(&sample, ishigami);
        let s = sobol_indices(sample.layout(), &y, &bootstrap).unwrap();
        let sd: Vec<f64> = influence(&y, 3, n).iter().map(|p| spread(p)).collect();
        (all(&s).iter().map(|e| e.width()).collect::<Vec<_>>(), sd)
    };
    let (narrow, sd_narrow) = measure(4096);
    let (wide, sd_wide) = measure(1024);
    let tolerance = 2.0 * 3.0 * 2f64.sqrt() * width_noise_of_the_resampling(bootstrap.resamples);
    // The test must tell 1/√N from N^(−1/4) (ratio √2) and 1/N (ratio 4).
    assert!(tolerance < 2.0 - 2f64.sqrt(), "tolerance {tolerance:.3}");
    for t in 0..wide.len() {
        let ratio = wide[t] / narrow[t];
        let spreads = sd_wide[t] / sd_narrow[t];
        assert!(
            (ratio / spreads - 2.0).abs() <= tolerance,
            "estimate {t}: widths {:.4} → {:.4}, ratio {ratio:.3}, over the spreads' ratio \
             {spreads:.3}: {:.3}, expected 2 ± {tolerance:.3}",
            wide[t],
            narrow[t],
            ratio / spreads
        );
    }
}

#[test]
fn shifting_the_response_leaves_the_indices() {
    // Indices are invariant under y → y + β. The first-order sum uses f(B) − c (module
    // comment of `sobol`), so a mean of β = 10⁶ (a speed in mm/s, say) moves them only by
    // rounding: each response carries an error of ε·β, against a spread σ_Y ≈ 3.7; 10³ ε β / σ_Y
    // (≈ 6·10⁻⁸) bounds the accumulated effect with room. Without the centring the term
    // β · mean(f(AB_i) − f(A)) / V(Y) would move S_i by the quasi-Monte Carlo error of that
    // mean times 7·10⁴.
    let sample = saltelli(3, 1024, 5).unwrap();
    let y = responses(&sample, ishigami);
    let beta = 1.0e6;
    let shifted: Vec<_> = y.iter().map(|v| v.map(|v| v + beta)).collect();
    let bootstrap = Bootstrap::default();
    let s = sobol_indices(sample.layout(), &y, &bootstrap).unwrap();
    let t = sobol_indices(sample.layout(), &shifted, &bootstrap).unwrap();
    let sd = {
        let v: Vec<f64> = y.iter().flatten().copied().collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
    };
    let tolerance = 1.0e3 * f64::EPSILON * beta / sd;
    for (a, b) in all(&s).iter().zip(all(&t)) {
        for (x, z) in [(a.value, b.value), (a.low, b.low), (a.high, b.high)] {
            assert!(
                (x - z).abs() < tolerance,
                "{x} against {z} (±{tolerance:.1e})"
            );
        }
    }
}
