//! `Scheme`: where a design's cases come from — the rows of an orthogonal array, or a sample
//! (Saltelli's Sobol' scheme, a Latin hypercube, a full factorial; issue 31) — and the drawing
//! of a sample's cases from the factors' ranges or levels.
//!
//! A sample's cases take the same form as an array's, so that planning, job ids, the journal,
//! resume, job arrays, collection and the results table work on them unchanged: each factor
//! has a list of values (`Factor::levels`) and each case gives, per factor, the 1-based
//! position of its value there. For a full factorial the list is the factor's levels as
//! written. For `sobol` and `lhs` it is the distinct values the sample gives the factor, in
//! ascending order, so a case's "level" is the rank of its value (for a Latin hypercube
//! exactly its stratum); the values themselves are the cases' parameters, as for an array.

use std::fmt;

use hunting_sensitivity::{
    MAX_BASE_ROWS, Range, SaltelliLayout, SensitivityError, full_factorial, latin_hypercube,
    saltelli,
};

use crate::error::DesignError;
use crate::orthogonal_array::OrthogonalArray;
use crate::spec::{SamplingMethod, SamplingSpec};

/// The most cases a sampling design may have: 2^20. An estimate, not a limit of the method:
/// with three situations and two analyses that is 6.3·10^6 jobs, some 400 times the 15 000
/// of `designs/l49-sobol.json` (a day of a cluster's time); a larger design is a slip (a seed
/// written as `n`, a full factorial of too many levels), refused before its sample is drawn
/// rather than left to exhaust the memory.
pub const MAX_CASES: usize = 1 << 20;

/// Where a design's cases come from.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Scheme {
    /// The rows of an orthogonal array, one case each, in row order.
    Array(OrthogonalArray),
    /// Saltelli's scheme on an Owen-scrambled Sobol' sequence (`hunting_sensitivity::saltelli`):
    /// case c is row c − 1 of `layout`, whose blocks A, B, AB_1 … AB_k of N cases each are
    /// what the Sobol' estimator reads the responses back by.
    Sobol {
        /// The factors k, the base rows N and the row order.
        layout: SaltelliLayout,
        /// The scramble seed.
        seed: u32,
    },
    /// A Latin hypercube (`hunting_sensitivity::latin_hypercube`) of `points` cases.
    LatinHypercube {
        /// The cases.
        points: usize,
        /// The seed of its permutations and offsets.
        seed: u64,
    },
    /// Every combination of the factors' levels, the last factor varying fastest
    /// (`hunting_sensitivity::full_factorial`).
    FullFactorial,
}

impl Scheme {
    /// The orthogonal array, for an array design.
    pub fn array(&self) -> Option<&OrthogonalArray> {
        match self {
            Scheme::Array(array) => Some(array),
            _ => None,
        }
    }

    /// The sampling method, for a sampling design.
    pub fn method(&self) -> Option<SamplingMethod> {
        match self {
            Scheme::Array(_) => None,
            Scheme::Sobol { .. } => Some(SamplingMethod::Sobol),
            Scheme::LatinHypercube { .. } => Some(SamplingMethod::Lhs),
            Scheme::FullFactorial => Some(SamplingMethod::FullFactorial),
        }
    }

    /// The Saltelli layout of a `sobol` design: what `hunting_sensitivity::sobol_indices`
    /// needs to read a response's values back, case c being row c − 1.
    pub fn saltelli_layout(&self) -> Option<&SaltelliLayout> {
        match self {
            Scheme::Sobol { layout, .. } => Some(layout),
            _ => None,
        }
    }

    /// Whether every level of every factor is equally replicated and every level pair
    /// balanced, so that level means, range analysis and the additive model of the Taguchi
    /// confirmation apply: an orthogonal array or a full factorial, not a sample of a range.
    pub fn has_level_means(&self) -> bool {
        matches!(self, Scheme::Array(_) | Scheme::FullFactorial)
    }

    /// A short name for `design.resolved.json`'s `array.name`: the array's (`L49(7^8)`) or
    /// the method with its size and seed (`sobol N=256 seed=1`, `lhs N=64 seed=3`,
    /// `full-factorial 3x3x2`).
    pub fn name(&self, level_counts: &[usize]) -> String {
        match self {
            Scheme::Array(array) => array.name().to_string(),
            Scheme::Sobol { layout, seed } => format!("sobol N={} seed={seed}", layout.base_rows()),
            Scheme::LatinHypercube { points, seed } => format!("lhs N={points} seed={seed}"),
            Scheme::FullFactorial => {
                let counts: Vec<String> = level_counts.iter().map(usize::to_string).collect();
                format!("full-factorial {}", counts.join("x"))
            }
        }
    }
}

/// In words, for messages: `array L9(3^4)`, `sampling sobol (Saltelli, N = 256 base rows, seed
/// 1)`, `sampling lhs (64 points, seed 3)`, `sampling full-factorial`.
impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scheme::Array(array) => write!(f, "array {}", array.name()),
            Scheme::Sobol { layout, seed } => write!(
                f,
                "sampling sobol (Saltelli, N = {} base rows, seed {seed})",
                layout.base_rows()
            ),
            Scheme::LatinHypercube { points, seed } => {
                write!(f, "sampling lhs ({points} points, seed {seed})")
            }
            Scheme::FullFactorial => write!(f, "sampling full-factorial"),
        }
    }
}

/// What a sampling method needs of each factor, in words for messages.
pub(crate) fn method_words(method: Option<SamplingMethod>) -> String {
    match method {
        None => "an orthogonal-array design".into(),
        Some(m) => format!("sampling method `{}`", m.as_str()),
    }
}

/// Whether a method draws from ranges (`min`, `max`) rather than levels.
pub(crate) fn takes_ranges(method: Option<SamplingMethod>) -> bool {
    matches!(method, Some(SamplingMethod::Sobol | SamplingMethod::Lhs))
}

/// A factor's validated values: its levels (full factorial) or its range (`sobol`, `lhs`).
#[derive(Debug, Clone)]
pub(crate) enum FactorValues {
    Levels(Vec<f64>),
    Range(Range),
}

/// A drawn sample: the scheme, each factor's value list and each case's 1-based positions in
/// them.
#[derive(Debug)]
pub(crate) struct Sample {
    pub(crate) scheme: Scheme,
    pub(crate) values: Vec<Vec<f64>>,
    pub(crate) cases: Vec<Vec<usize>>,
}

/// Checks the `sampling` block against the factors' validated values and draws the cases.
/// Errors name the field of `sampling` they concern (`factors` for the factor count of
/// Saltelli's scheme).
pub(crate) fn draw(spec: &SamplingSpec, factors: &[FactorValues]) -> Result<Sample, DesignError> {
    let method = spec.method;
    let k = factors.len();
    let words = method_words(Some(method));
    let required = |field: &str, expected: &'static str| DesignError::Required {
        field: format!("sampling.{field}"),
        scheme: words.clone(),
        expected,
    };
    let sized = |n: usize| {
        if n < 2 {
            return Err(DesignError::SampleSize {
                field: "sampling.n".into(),
                value: n,
                expected: "at least 2 (two rows are the fewest from which a variance follows)",
            });
        }
        Ok(n)
    };
    let ranges = || -> Vec<Range> {
        factors
            .iter()
            .filter_map(|f| match f {
                FactorValues::Range(r) => Some(*r),
                FactorValues::Levels(_) => None,
            })
            .collect()
    };
    match method {
        SamplingMethod::Sobol => {
            let n = sized(spec.n.ok_or_else(|| {
                required(
                    "n",
                    "the base rows N, a power of two such as 256 ((k + 2)·N cases)",
                )
            })?)?;
            let seed = spec.seed.ok_or_else(|| {
                required(
                    "seed",
                    "the scramble seed, an integer that fixes the sample",
                )
            })?;
            let seed = u32::try_from(seed).map_err(|_| DesignError::SeedOutOfRange {
                field: "sampling.seed".into(),
                value: seed,
                max: u32::MAX.into(),
                method: method.as_str(),
            })?;
            let layout = SaltelliLayout::new(k, n).map_err(|problem| DesignError::Sampling {
                field: match problem {
                    SensitivityError::TooManyFactors { .. } => "factors".into(),
                    _ => "sampling.n".into(),
                },
                problem,
            })?;
            check_cases(layout.rows(), || layout.rows().to_string())?;
            let sample = saltelli(k, n, seed).map_err(|problem| DesignError::Sampling {
                field: "sampling".into(),
                problem,
            })?;
            let points: Vec<&[f64]> = sample.rows().collect();
            let (values, cases) = map_points(&points, &ranges());
            Ok(Sample {
                scheme: Scheme::Sobol { layout, seed },
                values,
                cases,
            })
        }
        SamplingMethod::Lhs => {
            let n = sized(
                spec.n
                    .ok_or_else(|| required("n", "the number of points (cases)"))?,
            )?;
            let seed = spec.seed.ok_or_else(|| {
                required(
                    "seed",
                    "the seed of the permutations, an integer that fixes the sample",
                )
            })?;
            // The same bound as Saltelli's base rows: far past any design here, and it keeps
            // the check before the draw.
            if n > MAX_BASE_ROWS {
                return Err(DesignError::SampleSize {
                    field: "sampling.n".into(),
                    value: n,
                    expected: "at most 65536 points",
                });
            }
            check_cases(n, || n.to_string())?;
            let design = latin_hypercube(k, n, seed).map_err(|problem| DesignError::Sampling {
                field: "sampling".into(),
                problem,
            })?;
            let points: Vec<&[f64]> = design.iter().map(Vec::as_slice).collect();
            let (values, cases) = map_points(&points, &ranges());
            Ok(Sample {
                scheme: Scheme::LatinHypercube { points: n, seed },
                values,
                cases,
            })
        }
        SamplingMethod::FullFactorial => {
            let not_used = |field: &str| DesignError::NotUsed {
                field: format!("sampling.{field}"),
                scheme: words.clone(),
                instead: "a full factorial has one case per combination of the factors' levels \
                          and draws nothing at random; leave it out",
            };
            if spec.n.is_some() {
                return Err(not_used("n"));
            }
            if spec.seed.is_some() {
                return Err(not_used("seed"));
            }
            let levels: Vec<Vec<f64>> = factors
                .iter()
                .filter_map(|f| match f {
                    FactorValues::Levels(l) => Some(l.clone()),
                    FactorValues::Range(_) => None,
                })
                .collect();
            let counts: Vec<usize> = levels.iter().map(Vec::len).collect();
            let runs = counts
                .iter()
                .try_fold(1usize, |runs, &l| runs.checked_mul(l));
            let product: Vec<String> = counts.iter().map(usize::to_string).collect();
            check_cases(runs.unwrap_or(usize::MAX), || {
                let count = runs.map_or_else(|| "over 2^64".to_string(), |r| r.to_string());
                format!("{count} ({} levels)", product.join(" × "))
            })?;
            let cases = full_factorial(&counts).map_err(|problem| DesignError::Sampling {
                field: "factors".into(),
                problem,
            })?;
            Ok(Sample {
                scheme: Scheme::FullFactorial,
                values: levels,
                cases,
            })
        }
    }
}

/// Refuses more than [`MAX_CASES`] cases; `count` says how many, for the message.
fn check_cases(cases: usize, count: impl FnOnce() -> String) -> Result<(), DesignError> {
    if cases > MAX_CASES {
        return Err(DesignError::TooManyCases {
            field: "sampling".into(),
            cases: count(),
            max: MAX_CASES,
        });
    }
    Ok(())
}

/// Maps unit-cube points onto the factors' ranges: per factor the distinct values in
/// ascending order, and per point the 1-based position of each of its values there.
fn map_points(points: &[&[f64]], ranges: &[Range]) -> (Vec<Vec<f64>>, Vec<Vec<usize>>) {
    let mapped: Vec<Vec<f64>> = points
        .iter()
        .map(|u| u.iter().zip(ranges).map(|(&u, r)| r.map(u)).collect())
        .collect();
    let values: Vec<Vec<f64>> = (0..ranges.len())
        .map(|f| {
            let mut column: Vec<f64> = mapped.iter().map(|p| p[f]).collect();
            column.sort_by(f64::total_cmp);
            column.dedup_by(|a, b| a.total_cmp(b).is_eq());
            column
        })
        .collect();
    let cases = mapped
        .iter()
        .map(|p| {
            p.iter()
                .zip(&values)
                .map(|(x, column)| {
                    let position = column.binary_search_by(|v| v.total_cmp(x));
                    position.expect("every value is in its factor's column, put there above") + 1
                })
                .collect()
        })
        .collect();
    (values, cases)
}
