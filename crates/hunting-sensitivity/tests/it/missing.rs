//! Missing responses (failed jobs, no crossing): counted per factor, and the indices of the
//! rows that remain still hold the truth when the responses are missing at random.

use hunting_sensitivity::{Block, Bootstrap, SaltelliLayout, saltelli, sobol_indices};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::{all, assert_within, responses};

/// The linear function of `linear.rs` in short: y = x0 + 2 x1 + 3 x2 on [0, 1]³, whose
/// indices are c_i² / Σ c_j² = 1/14, 4/14, 9/14 with no interaction.
fn linear(u: &[f64]) -> f64 {
    u[0] + 2.0 * u[1] + 3.0 * u[2]
}

/// The counts the estimator must report, worked out here from the pattern of `None`s: a base
/// row is used when f(A) and f(B) are present, and by factor i when f(AB_i) is present too.
fn expected_counts(layout: &SaltelliLayout, y: &[Option<f64>]) -> (usize, Vec<usize>) {
    let present = |block, j| y[layout.row(block, j).unwrap()].is_some();
    let n = layout.base_rows();
    let used = (0..n)
        .filter(|&j| present(Block::A, j) && present(Block::B, j))
        .count();
    let excluded = (0..layout.factors())
        .map(|i| {
            (0..n)
                .filter(|&j| {
                    !(present(Block::A, j) && present(Block::B, j) && present(Block::AB(i), j))
                })
                .count()
        })
        .collect();
    (used, excluded)
}

#[test]
fn missing_responses_are_counted_and_the_estimate_holds_the_truth() {
    let sample = saltelli(3, 4096, 23).unwrap();
    let mut y = responses(&sample, linear);
    // One response in ten missing, at random (a seeded stream, so the test is repeatable).
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    for v in &mut y {
        if rng.random::<f64>() < 0.1 {
            *v = None;
        }
    }
    // Factor 2 loses a further quarter of its AB rows: its count must differ from the others'.
    for j in (0..4096).step_by(4) {
        y[sample.layout().row(Block::AB(2), j).unwrap()] = None;
    }
    let s = sobol_indices(sample.layout(), &y, &Bootstrap::default()).unwrap();
    let (used, excluded) = expected_counts(sample.layout(), &y);
    assert_eq!(s.rows_used, used);
    assert_eq!(s.excluded, excluded);
    // About 1 − 0.9² of the base rows lack f(A) or f(B); factor 2 lacks a quarter more.
    assert!((700..950).contains(&(4096 - used)), "{used} rows used");
    assert!(excluded[2] > excluded[0] + 600, "{excluded:?}");

    let shares = [1.0 / 14.0, 4.0 / 14.0, 9.0 / 14.0];
    let truth: Vec<f64> = shares.iter().chain(&shares).copied().chain([0.0]).collect();
    assert_within("linear, 10 % missing", &all(&s), &truth);
}

#[test]
fn a_response_missing_in_a_only_removes_its_row_everywhere() {
    // f(A)_j missing: base row j is lost to V(Y) and to every factor; f(AB_1)_j missing: to
    // factor 1 only.
    let sample = saltelli(2, 64, 2).unwrap();
    let layout = *sample.layout();
    let mut y = responses(&sample, |u| u[0] + u[1] * u[1]);
    y[layout.row(Block::A, 5).unwrap()] = None;
    y[layout.row(Block::AB(1), 9).unwrap()] = None;
    let s = sobol_indices(&layout, &y, &Bootstrap::default()).unwrap();
    assert_eq!((s.base_rows, s.rows_used), (64, 63));
    assert_eq!(s.excluded, vec![1, 2]);
}
