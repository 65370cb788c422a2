//! The estimator at cluster scale (issue 31): Sobol' indices of one response from 15 000
//! results (8 factors, N = 1 500 base rows, (8 + 2) × 1 500 rows) with 1 000 bootstrap
//! resamples. The issue asks for under 1 s. `designs/l49-sobol.json` (N = 256) has 15 000
//! jobs in all but 2 560 per response (analysis × situation): one estimate here has about the
//! rows of all six of its responses together (6 × 2 560 = 15 360), and the time is linear in
//! the rows.

use criterion::{Criterion, criterion_group, criterion_main};
use hunting_sensitivity::{Bootstrap, saltelli, sobol_indices};
use std::hint::black_box;

fn ishigami_like(u: &[f64]) -> f64 {
    // A smooth response with interactions, on the unit cube.
    let x: Vec<f64> = u
        .iter()
        .map(|v| std::f64::consts::PI * (2.0 * v - 1.0))
        .collect();
    x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin() + 0.3 * x[3] * x[4]
}

fn bench_sobol(c: &mut Criterion) {
    let factors = 8;
    let base_rows = 1500; // (8 + 2) × 1500 = 15 000 responses
    let sample = saltelli(factors, base_rows, 1).expect("sample within the limits");
    let responses: Vec<Option<f64>> = sample.rows().map(|u| Some(ishigami_like(u))).collect();
    let bootstrap = Bootstrap::default();
    c.bench_function("sobol_indices 15000 responses, 1000 resamples", |b| {
        b.iter(|| {
            sobol_indices(
                black_box(sample.layout()),
                black_box(&responses),
                &bootstrap,
            )
            .expect("indices")
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench_sobol
}
criterion_main!(benches);
