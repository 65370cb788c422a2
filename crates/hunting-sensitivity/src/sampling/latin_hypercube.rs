//! Latin hypercube sampling (McKay, Beckman & Conover 1979, "A comparison of three methods for
//! selecting values of input variables in the analysis of output from a computer code",
//! Technometrics 21(2)): N points of [0, 1)^k with exactly one point in each of the N equal
//! strata of every coordinate.

use rand::Rng;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::SensitivityError;

/// N = `points` points of the unit cube [0, 1)^k, k = `factors`, as a Latin hypercube
/// (McKay et al. 1979, Sect. 2.3): for each dimension d an independent random permutation π_d
/// of 0 … N − 1, and point j's coordinate d is (π_d(j) + U) / N with U uniform on [0, 1), a
/// random position within stratum π_d(j).
///
/// Stratum s is [s/N, (s + 1)/N) as f64 computes its bounds; a coordinate that rounds up onto
/// the next stratum's lower bound is moved down to the float below it, so that every stratum
/// holds exactly one point per dimension.
///
/// The random stream is ChaCha8 seeded with `seed` (`rand_chacha`, a portable generator: the
/// same seed gives the same points bit for bit on every machine for a given `rand` 0.9; one
/// thread draws them all). Points are returned one per row, k coordinates each; dimension d is
/// drawn whole (its permutation, then its N offsets) before dimension d + 1.
pub fn latin_hypercube(
    factors: usize,
    points: usize,
    seed: u64,
) -> Result<Vec<Vec<f64>>, SensitivityError> {
    if factors == 0 {
        return Err(SensitivityError::NoFactors);
    }
    if points == 0 {
        return Err(SensitivityError::NoPoints);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = points as f64;
    let mut design = vec![vec![0.0; factors]; points];
    let mut strata: Vec<usize> = (0..points).collect();
    for d in 0..factors {
        strata.shuffle(&mut rng);
        for (point, &s) in design.iter_mut().zip(&strata) {
            let u: f64 = rng.random();
            let upper = (s + 1) as f64 / n;
            let x = (s as f64 + u) / n;
            point[d] = if x < upper { x } else { upper.next_down() };
        }
    }
    Ok(design)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_designs_are_typed_errors() {
        assert_eq!(latin_hypercube(0, 4, 1), Err(SensitivityError::NoFactors));
        assert_eq!(latin_hypercube(2, 0, 1), Err(SensitivityError::NoPoints));
    }

    #[test]
    fn one_point_is_anywhere_in_the_cube() {
        let design = latin_hypercube(3, 1, 9).unwrap();
        assert_eq!(design.len(), 1);
        assert!(design[0].iter().all(|&x| (0.0..1.0).contains(&x)));
    }
}
