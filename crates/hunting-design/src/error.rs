//! The crate's error type: array construction, design validation, running and storing results.

use std::path::PathBuf;

/// Everything that can go wrong in this crate. Validation errors name the field (as a path
/// such as `factors[2].levels`); [`DesignError::InFile`] adds the file they came from.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// GF(q) is not available for this order.
    #[error("no Galois field GF({order}) is available (a prime, or 4, 8 or 9)")]
    UnsupportedField { order: usize },
    /// A row is too short or has a level outside its column's range.
    #[error("array {array}: run {run} does not fit the column levels")]
    RaggedArray { array: String, run: usize },
    /// The strength-2 check failed.
    #[error(
        "array {array} is not orthogonal: columns {} and {} have level pair ({}, {}) {count} times, expected {expected}",
        columns.0, columns.1, levels.0, levels.1
    )]
    NotOrthogonal {
        array: String,
        columns: (usize, usize),
        levels: (usize, usize),
        count: usize,
        expected: usize,
    },
    /// No standard array by this name.
    #[error("unknown array `{name}`; the arrays offered are {known}")]
    UnknownArray { name: String, known: String },
    /// A short name that fits more than one array.
    #[error("array name `{name}` is ambiguous: {candidates}")]
    AmbiguousArray { name: String, candidates: String },
    /// No standard array holds the factors.
    #[error("no standard array holds factors with {levels} levels")]
    NoArrayFits { levels: String },
    /// More factors than the array has columns.
    #[error("{factors} factors do not fit array {array}, which has {columns} columns")]
    TooManyFactors {
        array: String,
        factors: usize,
        columns: usize,
    },
    /// A factor's level count matches no free column of the array.
    #[error(
        "factor `{factor}` has {found} levels, but array {array} has no free column with that many (it offers {expected:?} levels)"
    )]
    LevelCount {
        factor: String,
        found: usize,
        array: String,
        expected: Vec<usize>,
    },
    /// A requested column does not exist.
    #[error(
        "factor `{factor}`: column {column} does not exist in array {array} (columns 1 to {columns})"
    )]
    ColumnOutOfRange {
        factor: String,
        column: usize,
        array: String,
        columns: usize,
    },
    /// Two factors ask for the same column.
    #[error("factor `{factor}`: column {column} is already taken by factor `{other}`")]
    ColumnTaken {
        factor: String,
        other: String,
        column: usize,
    },

    /// The design file could not be read.
    #[error("cannot read {}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Malformed JSON, an unknown field, a missing field or a wrong type.
    #[error("{}:{line}:{column}: {message}", file.display())]
    Json {
        file: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },
    /// A validation error in a file.
    /// The problem is part of this error's message, not its `source()`, so that a report of the
    /// error chain does not print it twice.
    #[error("{}: {problem}", file.display())]
    InFile {
        file: PathBuf,
        problem: Box<DesignError>,
    },
    /// A parameter name the model does not know.
    #[error("{field}: unknown parameter `{parameter}`; nearest valid names: {}", suggestions.join(", "))]
    UnknownParameter {
        field: String,
        parameter: String,
        suggestions: Vec<String>,
    },
    /// A unit that is not the parameter's SI unit.
    #[error("{field}: unit `{found}` is not the unit of `{parameter}`, expected `{expected}`")]
    UnitMismatch {
        field: String,
        parameter: String,
        found: String,
        expected: String,
    },
    /// Zero or a negative value where the parameter must be positive.
    #[error("{field}: {value} is not positive, and `{parameter}` must be")]
    NonPositive {
        field: String,
        parameter: String,
        value: f64,
    },
    /// Two factors (or situations) with the same name, or two factors setting one parameter.
    #[error("{field}: duplicate {what} `{name}`")]
    Duplicate {
        field: String,
        what: &'static str,
        name: String,
    },
    /// A list that must not be empty.
    #[error("{field}: at least one entry is required")]
    Empty { field: String },
    /// A name used as a file name has characters other than letters, digits, `-`, `_`.
    #[error("{field}: `{name}` must be non-empty and contain only letters, digits, `-` and `_`")]
    BadName { field: String, name: String },
    /// A crosswind speed that is not finite or beyond any characteristic wind.
    #[error("{field}: {reason} (null means no aerodynamic load)")]
    BadCrosswind { field: String, reason: String },
    /// An approval figure out of its range.
    #[error("{field}: {value} is not valid: expected {expected}")]
    BadApproval {
        field: String,
        value: f64,
        expected: &'static str,
    },
    /// Zero threads.
    #[error("{field}: the thread count must be at least 1")]
    ZeroThreads { field: String },
    /// A factor with fewer than two levels.
    #[error("{field}: a factor needs at least 2 levels, found {found}")]
    TooFewLevels { field: String, found: usize },
    /// A design that gives both an `array` and a `sampling` block.
    #[error(
        "{field}: a design takes its cases from an `array` or from a `sampling` block, not both"
    )]
    ArrayAndSampling { field: String },
    /// A field the design's scheme needs and the file lacks (`scheme` in words: "sampling
    /// method `sobol`", "an orthogonal-array design").
    #[error("{field}: required by {scheme}: expected {expected}")]
    Required {
        field: String,
        scheme: String,
        expected: &'static str,
    },
    /// A field the design's scheme does not use.
    #[error("{field}: not used by {scheme}: {instead}")]
    NotUsed {
        field: String,
        scheme: String,
        instead: &'static str,
    },
    /// A factor's range, or a sampling design's size, that the sampling methods refuse. The
    /// problem is part of the message, not its `source()`, as for [`DesignError::InFile`].
    #[error("{field}: {problem}")]
    Sampling {
        field: String,
        problem: hunting_sensitivity::SensitivityError,
    },
    /// A sample size outside what its method accepts.
    #[error("{field}: {value} is not a valid sample size: expected {expected}")]
    SampleSize {
        field: String,
        value: usize,
        expected: &'static str,
    },
    /// A seed the method cannot take.
    #[error(
        "{field}: {value} is too large for method `{method}`: expected an integer from 0 to {max}"
    )]
    SeedOutOfRange {
        field: String,
        value: u64,
        max: u64,
        method: &'static str,
    },
    /// A sampling design with more cases than a design may have.
    #[error("{field}: the design would have {cases} cases, more than the {max} a design may have")]
    TooManyCases {
        field: String,
        /// The count, or how it arises where it overflows.
        cases: String,
        max: usize,
    },
    /// The Taguchi confirmation asked of a design that has no level means.
    #[error(
        "{field}: the Taguchi confirmation needs the level means of an orthogonal array or a full factorial, and {scheme} has none"
    )]
    ConfirmWithoutLevels { field: String, scheme: String },

    /// The rayon pool could not be built.
    #[error("cannot start {threads} worker threads")]
    ThreadPool {
        threads: usize,
        #[source]
        source: rayon::ThreadPoolBuildError,
    },
    /// Writing a results file failed.
    #[error("cannot write {}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Serialising a record failed (a non-finite number in a solver result, for example).
    #[error("cannot serialise {what} for {}", path.display())]
    Serialise {
        path: PathBuf,
        what: String,
        #[source]
        source: serde_json::Error,
    },
    /// A results directory with no array plan: it was not submitted as a job array.
    #[error(
        "{} not found: this results directory was not submitted as a job array (`hunting run DESIGN --slurm`)",
        path.display()
    )]
    NotAnArray { path: PathBuf },
    /// The design or the build now is not the one the array was submitted with.
    #[error(
        "{} was submitted with another {what}: hash {planned} there, {found} now; submit the design again (`hunting run DESIGN --slurm`) to solve it with this one",
        path.display()
    )]
    PlanMismatch {
        path: PathBuf,
        what: &'static str,
        planned: String,
        found: String,
    },
    /// A task id the plan does not have.
    #[error("{}: there is no task {task}; the array has tasks 0 to {}", path.display(), tasks.saturating_sub(1))]
    TaskOutOfRange {
        path: PathBuf,
        task: usize,
        tasks: usize,
    },
    /// A job of the plan whose input hash differs now (the design's inputs changed).
    #[error(
        "{}: job {job_id} was planned with input hash {planned}, and has {found} now; submit the design again",
        path.display()
    )]
    InputChanged {
        path: PathBuf,
        job_id: String,
        planned: String,
        found: String,
    },
    /// Another process holds the results directory's lock (`lock.rs`).
    #[error(
        "{} is in use by {holder}: one writer per results directory; wait for it to finish \
         (or stop it), then run again",
        dir.display()
    )]
    Locked { dir: PathBuf, holder: String },
    /// A plain run on a results directory that already holds one.
    #[error(
        "{} already holds a run ({records} job records in jobs.jsonl): run again with `--resume` \
         to keep its finished jobs and solve the rest, or with `--fresh` to move it to \
         {}/previous/<n>/ and start over",
        dir.display(), dir.display()
    )]
    ExistingRun { dir: PathBuf, records: usize },
    /// Reading or writing a results file (records, table, manifest, detail) failed.
    #[error(transparent)]
    Results(#[from] hunting_results::ResultsError),
}
