//! Sobol's g-function (Saltelli et al. 2008, *Global Sensitivity Analysis: The Primer*, Wiley,
//! Sect. 3.6; Sobol' 1993): g(x) = Π_i (|4 x_i − 2| + a_i) / (1 + a_i) on the unit cube,
//! x_i uniform. The smaller a_i, the more important x_i; every interaction order is present.

use hunting_sensitivity::{Bootstrap, saltelli, sobol_indices};

use crate::common::{all, assert_within, pairs, responses};

/// The coefficients: one dominant factor (a = 0), one of medium weight, one weak, one very
/// weak and four negligible ones (a = 99), as in SALib's `Sobol_G` test problem. (Its comments
/// quote S_1 = 0.7165; the formulas below give 0.71619, checked by quadrature in the first
/// test, so SALib's figure is not used as a reference.)
const COEFFICIENTS: [f64; 8] = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0];

fn g(u: &[f64]) -> f64 {
    u.iter()
        .zip(COEFFICIENTS)
        .map(|(&x, a)| ((4.0 * x - 2.0).abs() + a) / (1.0 + a))
        .product()
}

/// The analytic indices (the Primer, Sect. 3.6): V_i = 1 / (3 (1 + a_i)²),
/// V(Y) = Π_j (1 + V_j) − 1, S_i = V_i / V(Y), S_Ti = V_i Π_{j≠i} (1 + V_j) / V(Y).
/// Returns the first-order indices, the total ones and 1 − Σ S_i, as the estimator orders them.
fn analytic() -> Vec<f64> {
    let v: Vec<f64> = COEFFICIENTS
        .iter()
        .map(|a| 1.0 / (3.0 * (1.0 + a).powi(2)))
        .collect();
    let product: f64 = v.iter().map(|vi| 1.0 + vi).product();
    let variance = product - 1.0;
    let first: Vec<f64> = v.iter().map(|vi| vi / variance).collect();
    let total = v.iter().map(|vi| vi * product / (1.0 + vi) / variance);
    let interaction = 1.0 - first.iter().sum::<f64>();
    first
        .iter()
        .copied()
        .chain(total)
        .chain([interaction])
        .collect()
}

/// Every pair's interaction (Liu & Owen 2006's superset importance of {i, k}): the terms of
/// the product's ANOVA decomposition that hold both are V_i V_k Π_{l∉{i,k}} (1 + V_l)
/// (each term of g − 1's expansion is a product of the factors' centred parts), over V(Y).
fn analytic_pairs() -> Vec<f64> {
    let v: Vec<f64> = COEFFICIENTS
        .iter()
        .map(|a| 1.0 / (3.0 * (1.0 + a).powi(2)))
        .collect();
    let product: f64 = v.iter().map(|vi| 1.0 + vi).product();
    let variance = product - 1.0;
    let k = v.len();
    (0..k)
        .flat_map(|i| (i + 1..k).map(move |l| (i, l)))
        .map(|(i, l)| v[i] * v[l] * product / ((1.0 + v[i]) * (1.0 + v[l])) / variance)
        .collect()
}

#[test]
fn the_partial_variances_agree_with_quadrature() {
    // g is a product of independent factors g_i = (|4x − 2| + a)/(1 + a) of mean 1, so
    // E(g²) = Π E(g_i²) = Π (1 + V_i) and V_i = Var(g_i): the one-dimensional integral
    // ∫ (g_i − 1)² dx, here by the midpoint rule on 2^16 cells (g_i is linear on each half
    // of [0, 1] and the kink at 1/2 is a cell boundary, so the rule's error is
    // h²/24 · ∫ |d²(g_i − 1)²/dx²| dx = h²/24 · 2 (4/(1 + a))² ≤ 3·10⁻¹⁰).
    let cells = 1 << 16;
    let h = 1.0 / f64::from(cells);
    for a in COEFFICIENTS {
        let gi = |x: f64| ((4.0 * x - 2.0).abs() + a) / (1.0 + a);
        let midpoints = (0..cells).map(|c| (f64::from(c) + 0.5) * h);
        let mean: f64 = midpoints.clone().map(gi).sum::<f64>() * h;
        let variance: f64 = midpoints.map(|x| (gi(x) - 1.0).powi(2)).sum::<f64>() * h;
        assert!((mean - 1.0).abs() < 1e-12, "a = {a}: mean {mean}");
        let analytic = 1.0 / (3.0 * (1.0 + a).powi(2));
        assert!(
            (variance - analytic).abs() < 1e-9,
            "a = {a}: V_i {variance} by quadrature, {analytic} by formula"
        );
    }
    // Interactions exist (S_Ti > S_i) but are small beside the main effects here.
    let s = analytic();
    assert!(s[8] > s[0] && s[16] > 0.0 && s[16] < 0.1);
}

#[test]
fn every_index_lies_within_its_interval_at_n_4096() {
    let sample = saltelli(8, 4096, 3).unwrap();
    let y = responses(&sample, g);
    let s = sobol_indices(sample.layout(), &y, &Bootstrap::default()).unwrap();
    assert_within("g-function N=4096", &all(&s), &analytic());
    assert_within("g-function pairs N=4096", &pairs(&s), &analytic_pairs());
    // The ranking the coefficients imply is resolved: the intervals of the four leading
    // factors' total indices do not overlap.
    for i in 0..3 {
        assert!(
            s.total[i].low > s.total[i + 1].high,
            "S_T{i} {:?} against S_T{} {:?}",
            s.total[i],
            i + 1,
            s.total[i + 1]
        );
    }
}
