//! The full-factorial design: every combination of every factor's levels.

use crate::SensitivityError;

/// Every combination of the factors' levels, `levels_per_factor[f]` levels for factor f, as
/// 1-based level indices, one run per row.
///
/// Order: the last factor varies fastest, like the digits of a mixed-radix number counting up
/// (levels [2, 3] give (1,1) (1,2) (1,3) (2,1) (2,2) (2,3)). Montgomery, *Design and Analysis of
/// Experiments*, lists its 2^k designs in the reverse ("standard", first factor fastest) order;
/// this one is the order of nested loops, the one a reader of a results table expects.
///
/// A factor with no levels, or no factors at all, is an error rather than an empty design, and
/// so is a run count that overflows `usize`.
pub fn full_factorial(levels_per_factor: &[usize]) -> Result<Vec<Vec<usize>>, SensitivityError> {
    if levels_per_factor.is_empty() {
        return Err(SensitivityError::NoFactors);
    }
    if let Some(factor) = levels_per_factor.iter().position(|&l| l == 0) {
        return Err(SensitivityError::FactorWithoutLevels { factor });
    }
    let runs = levels_per_factor
        .iter()
        .try_fold(1usize, |runs, &l| runs.checked_mul(l))
        .ok_or_else(|| SensitivityError::TooManyRuns {
            levels: levels_per_factor.to_vec(),
        })?;
    let mut design = Vec::with_capacity(runs);
    let mut run = vec![1; levels_per_factor.len()];
    for _ in 0..runs {
        design.push(run.clone());
        // Count up in mixed radix, the last digit first.
        for (digit, &levels) in run.iter_mut().zip(levels_per_factor).rev() {
            if *digit < levels {
                *digit += 1;
                break;
            }
            *digit = 1;
        }
    }
    Ok(design)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_levels_are_typed_errors() {
        assert_eq!(full_factorial(&[]), Err(SensitivityError::NoFactors));
        assert_eq!(
            full_factorial(&[3, 0, 2]),
            Err(SensitivityError::FactorWithoutLevels { factor: 1 })
        );
        assert!(matches!(
            full_factorial(&[usize::MAX, 2]),
            Err(SensitivityError::TooManyRuns { .. })
        ));
    }
}
