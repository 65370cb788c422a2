//! Test support: the reference functions, their responses to a Saltelli sample, and the
//! checks every reference test makes.

use hunting_sensitivity::{Estimate, SaltelliSample, SobolIndices};

/// The responses `f(u)` to every row of `sample`, all present.
pub fn responses(sample: &SaltelliSample, f: impl Fn(&[f64]) -> f64) -> Vec<Option<f64>> {
    sample.rows().map(|u| Some(f(u))).collect()
}

/// The 2k + 1 estimates of `s` in one list: S_0 … S_{k−1}, S_T0 … S_T{k−1}, 1 − Σ S_i.
pub fn all(s: &SobolIndices) -> Vec<Estimate> {
    s.first
        .iter()
        .chain(&s.total)
        .chain([&s.interaction])
        .copied()
        .collect()
}

/// Asserts that every estimate's bootstrap interval holds its analytic value: the only
/// tolerance these tests allow an index (95 % intervals, the estimator's own).
pub fn assert_within(what: &str, estimates: &[Estimate], truth: &[f64]) {
    assert_eq!(estimates.len(), truth.len());
    for (i, (e, &t)) in estimates.iter().zip(truth).enumerate() {
        assert!(
            e.contains(t),
            "{what}[{i}]: analytic {t:.5} outside the interval [{:.5}, {:.5}] (estimate {:.5})",
            e.low,
            e.high,
            e.value
        );
    }
}

/// The pairs' interactions of `s` in its order (0, 1), (0, 2), …, each with an estimate.
pub fn pairs(s: &SobolIndices) -> Vec<Estimate> {
    s.pairs
        .iter()
        .map(|p| p.share.expect("every pair has rows in a complete sample"))
        .collect()
}
