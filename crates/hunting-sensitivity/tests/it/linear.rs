//! A linear function of the factors: no interaction at all, so Σ S_i = 1 and S_i = S_Ti, and
//! with Var(Y) = Σ c_i² Var(x_i) the indices are known in closed form. One factor is
//! log-uniform, so the geometric map of `Range` is checked end to end.

use hunting_sensitivity::{Bootstrap, Range, saltelli, sobol_indices};

use crate::common::{all, assert_within, pairs, responses};

/// y = Σ c_i x_i.
const COEFFICIENTS: [f64; 4] = [1.0, -2.0, 0.5, 3.0];

fn ranges() -> [Range; 4] {
    [
        Range::new(0.0, 1.0, false).unwrap(),
        Range::new(-1.0, 2.0, false).unwrap(),
        // A stiffness-like factor over a decade, log-uniform.
        Range::new(1.0, 10.0, true).unwrap(),
        Range::new(5.0, 5.5, false).unwrap(),
    ]
}

/// The variance of x = min^(1−u) max^u, u uniform (a log-uniform x): with L = ln(max/min),
/// E x = (max − min)/L and E x² = (max² − min²)/(2L); of a uniform x, (max − min)²/12.
fn variance(r: &Range) -> f64 {
    let (lo, hi) = (r.min(), r.max());
    if r.is_log() {
        let l = (hi / lo).ln();
        let mean = (hi - lo) / l;
        (hi * hi - lo * lo) / (2.0 * l) - mean * mean
    } else {
        (hi - lo).powi(2) / 12.0
    }
}

#[test]
fn indices_of_a_linear_function_sum_to_one_and_equal_the_totals() {
    let ranges = ranges();
    let sample = saltelli(4, 2048, 17).unwrap();
    let y = responses(&sample, |u| {
        u.iter()
            .zip(&ranges)
            .zip(COEFFICIENTS)
            .map(|((&u, r), c)| c * r.map(u))
            .sum()
    });
    let s = sobol_indices(sample.layout(), &y, &Bootstrap::default()).unwrap();

    let parts: Vec<f64> = ranges
        .iter()
        .zip(COEFFICIENTS)
        .map(|(r, c)| c * c * variance(r))
        .collect();
    let total: f64 = parts.iter().sum();
    let shares: Vec<f64> = parts.iter().map(|p| p / total).collect();
    // S_i = S_Ti = the factor's share of the variance, and 1 − Σ S_i = 0.
    let truth: Vec<f64> = shares.iter().chain(&shares).copied().chain([0.0]).collect();
    assert_within("linear", &all(&s), &truth);
    // No pair interacts: each of the six pairs' shares is 0.
    assert_within("linear pairs", &pairs(&s), &[0.0; 6]);
    for i in 0..4 {
        assert!(
            s.total[i].contains(s.first[i].value) && s.first[i].contains(s.total[i].value),
            "factor {i}: S_i {:?} and S_Ti {:?} disagree",
            s.first[i],
            s.total[i]
        );
    }
}
