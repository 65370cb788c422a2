//! The crate's one error type: bad design arguments and responses from which no index can be
//! estimated, each carrying the numbers that make it so.

/// A sampling design could not be built, or Sobol' indices could not be estimated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensitivityError {
    /// A range bound is NaN or infinite.
    #[error("range [{min}, {max}]: both bounds must be finite")]
    RangeNotFinite { min: f64, max: f64 },
    /// A range whose lower bound is not below its upper bound.
    #[error("range [{min}, {max}]: min must be less than max")]
    RangeEmpty { min: f64, max: f64 },
    /// A logarithmic range that reaches zero or below.
    #[error("logarithmic range [{min}, {max}]: both bounds must be greater than zero")]
    LogRangeNotPositive { min: f64, max: f64 },
    /// A design with no factors.
    #[error("a design needs at least one factor")]
    NoFactors,
    /// More factors than the Sobol' sequence has dimensions for (Saltelli needs 2k of them).
    #[error(
        "{factors} factors: Saltelli's scheme needs 2k Sobol' dimensions, at most {max} factors"
    )]
    TooManyFactors { factors: usize, max: usize },
    /// A design with no points (N = 0).
    #[error("a design needs at least one point")]
    NoPoints,
    /// More base rows than the Sobol' sequence has points.
    #[error("{points} base rows: the Sobol' sequence has at most {max} points")]
    TooManyPoints { points: usize, max: usize },
    /// A full-factorial factor with no levels.
    #[error("factor {factor} (0-based) has no levels")]
    FactorWithoutLevels { factor: usize },
    /// A full-factorial design whose number of runs overflows.
    #[error("the full-factorial design has more runs than can be counted ({levels:?} levels)")]
    TooManyRuns { levels: Vec<usize> },
    /// The responses do not match the sample they are said to come from.
    #[error("{found} responses for a Saltelli sample of {expected} rows")]
    ResponseCount { expected: usize, found: usize },
    /// A response that is NaN or infinite: a solver bug, not a missing result (use `None`).
    #[error(
        "response of row {row} is {value}: a missing result must be `None`, not a non-finite number"
    )]
    NonFiniteResponse { row: usize, value: f64 },
    /// Too few base rows with both f(A) and f(B) to estimate the variance.
    #[error("{usable} of {base_rows} base rows have both f(A) and f(B); at least 2 are needed")]
    TooFewRows { usable: usize, base_rows: usize },
    /// A factor none of whose rows f(AB_i) came back, so neither of its indices can be estimated.
    #[error("factor {factor} (0-based): no base row has f(A), f(B) and f(AB_i) all present")]
    FactorWithoutRows { factor: usize },
    /// All usable responses are equal: the indices are 0/0.
    #[error("the {values} usable responses have zero variance; no index can be estimated")]
    ZeroVariance { values: usize },
    /// Every bootstrap resample left an index undefined (0/0): too few usable rows to resample.
    #[error(
        "every one of the {resamples} bootstrap resamples left an index undefined; too few usable rows"
    )]
    BootstrapDegenerate { resamples: usize },
    /// A bootstrap with no resamples.
    #[error("the bootstrap needs at least one resample")]
    NoResamples,
    /// A confidence level outside (0, 1).
    #[error("confidence level {confidence}: it must lie strictly between 0 and 1")]
    Confidence { confidence: f64 },
}
