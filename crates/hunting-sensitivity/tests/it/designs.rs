//! The sampling designs' defining properties (a Latin hypercube's strata, a full factorial's
//! runs, Saltelli's A / B / AB_i), and determinism: the same seed gives the same numbers bit
//! for bit, another seed others.

use std::collections::BTreeSet;

use hunting_sensitivity::{
    Block, Bootstrap, SobolIndices, full_factorial, latin_hypercube, saltelli, sobol_indices,
};

use crate::common::{all, responses};

#[test]
fn every_column_of_a_latin_hypercube_has_one_point_per_stratum() {
    // Stratum s of N is [s/N, (s + 1)/N). Sorted, column d's j-th value must lie in stratum j:
    // that holds exactly when every stratum holds one point. N = 37 is no power of two, and
    // N = 1000 has strata whose bounds f64 does not represent exactly.
    for (factors, points, seed) in [(5, 37, 1), (3, 1000, 2), (1, 2, 3)] {
        let design = latin_hypercube(factors, points, seed).unwrap();
        assert_eq!(design.len(), points);
        let n = points as f64;
        for d in 0..factors {
            let mut column: Vec<f64> = design.iter().map(|p| p[d]).collect();
            assert!(design.iter().all(|p| p.len() == factors));
            column.sort_by(f64::total_cmp);
            for (s, &x) in column.iter().enumerate() {
                assert!(
                    s as f64 / n <= x && x < (s + 1) as f64 / n,
                    "N = {points}, column {d}: the {s}-th value {x} is outside stratum {s}"
                );
            }
        }
    }
}

#[test]
fn a_latin_hypercube_is_not_the_diagonal() {
    // The permutations are random: the columns are not in step (a design with π_d the
    // identity for every d would pass the strata test and be useless).
    let design = latin_hypercube(2, 64, 4).unwrap();
    let stratum = |x: f64| (x * 64.0) as usize;
    let same = design
        .iter()
        .filter(|p| stratum(p[0]) == stratum(p[1]))
        .count();
    assert!(same < 8, "{same} of 64 points on the diagonal");
}

#[test]
fn a_full_factorial_has_every_combination_once() {
    let levels = [2, 3, 1, 4];
    let design = full_factorial(&levels).unwrap();
    assert_eq!(design.len(), 2 * 3 * 4);
    let distinct: BTreeSet<&Vec<usize>> = design.iter().collect();
    assert_eq!(distinct.len(), design.len(), "a run appears twice");
    for run in &design {
        assert_eq!(run.len(), levels.len());
        for (&l, &count) in run.iter().zip(&levels) {
            assert!((1..=count).contains(&l), "level {l} of {count}");
        }
    }
    // The documented order: the last factor fastest, as nested loops.
    assert_eq!(design[0], vec![1, 1, 1, 1]);
    assert_eq!(design[1], vec![1, 1, 1, 2]);
    assert_eq!(design[4], vec![1, 2, 1, 1]);
    assert_eq!(design[23], vec![2, 3, 1, 4]);
}

#[test]
fn saltelli_blocks_are_a_b_and_a_with_one_column_of_b() {
    let (k, n) = (4, 100);
    let sample = saltelli(k, n, 9).unwrap();
    assert_eq!(sample.rows().count(), (k + 2) * n);
    for j in 0..n {
        let a = sample.point(Block::A, j).unwrap();
        let b = sample.point(Block::B, j).unwrap();
        assert!(a.iter().chain(b).all(|x| (0.0..1.0).contains(x)));
        assert!(
            a.iter().zip(b).all(|(x, y)| x != y),
            "row {j}: A and B share a value"
        );
        for i in 0..k {
            let ab = sample.point(Block::AB(i), j).unwrap();
            for d in 0..k {
                let from = if d == i { b[d] } else { a[d] };
                assert_eq!(
                    ab[d].to_bits(),
                    from.to_bits(),
                    "AB({i}) row {j} column {d}"
                );
            }
        }
    }
    // Each coordinate of A is stratified as a Sobol' sequence's is: the first 2^m points put
    // one point in each of the 2^m equal intervals (Owen's scrambling keeps this).
    let column: BTreeSet<usize> = (0..64)
        .map(|j| (sample.point(Block::A, j).unwrap()[2] * 64.0) as usize)
        .collect();
    assert_eq!(column.len(), 64);
}

fn bits(s: &SobolIndices) -> Vec<u64> {
    all(s)
        .iter()
        .flat_map(|e| [e.value.to_bits(), e.low.to_bits(), e.high.to_bits()])
        .collect()
}

#[test]
fn the_same_seed_gives_the_same_bits_and_another_seed_other_ones() {
    let flat = |rows: &[Vec<f64>]| {
        rows.iter()
            .flatten()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(
        flat(&latin_hypercube(3, 50, 8).unwrap()),
        flat(&latin_hypercube(3, 50, 8).unwrap())
    );
    assert_ne!(
        flat(&latin_hypercube(3, 50, 8).unwrap()),
        flat(&latin_hypercube(3, 50, 9).unwrap())
    );

    let f = |u: &[f64]| u[0] * u[1] + u[2];
    let (one, again, other) = (
        saltelli(3, 256, 4).unwrap(),
        saltelli(3, 256, 4).unwrap(),
        saltelli(3, 256, 5).unwrap(),
    );
    let sample_bits = |s: &hunting_sensitivity::SaltelliSample| {
        s.rows().flatten().map(|x| x.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(sample_bits(&one), sample_bits(&again));
    assert_ne!(sample_bits(&one), sample_bits(&other));

    let y = responses(&one, f);
    let boot = Bootstrap::default();
    let s = sobol_indices(one.layout(), &y, &boot).unwrap();
    let t = sobol_indices(again.layout(), &responses(&again, f), &boot).unwrap();
    assert_eq!(bits(&s), bits(&t));
    // Another bootstrap seed moves the intervals, not the point estimates.
    let reseeded = Bootstrap { seed: 1, ..boot };
    let u = sobol_indices(one.layout(), &y, &reseeded).unwrap();
    assert!(all(&s).iter().zip(all(&u)).all(|(a, b)| a.value == b.value));
    assert_ne!(bits(&s), bits(&u));
}
