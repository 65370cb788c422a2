//! The crate's error type: every way reading results or writing the report can fail.

use std::path::PathBuf;

/// Everything that can go wrong while reading a results directory or writing a report.
///
/// Input errors name the file (and line or field) and what was expected.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A JSON file (or one line of a JSON Lines file) does not match the results format.
    #[error("{path}{}: expected {expected}: {source}", line.map(|l| format!(" line {l}")).unwrap_or_default())]
    Json {
        path: PathBuf,
        /// 1-based line number for `jobs.jsonl`, `None` for whole-file JSON.
        line: Option<usize>,
        /// What the file should contain, e.g. "a job record (docs/results-format.md)".
        expected: &'static str,
        #[source]
        source: serde_json::Error,
    },
    /// A file parsed but one of its fields is inconsistent with the rest of the results.
    #[error("{path}: field `{field}`: {problem}")]
    Invalid {
        path: PathBuf,
        field: String,
        problem: String,
    },
    /// Building or writing a data table failed inside polars.
    #[error("{path}: data table: {source}")]
    Table {
        path: PathBuf,
        #[source]
        source: polars::error::PolarsError,
    },
    /// A results file (record, detail, manifest) of a newer format, or a failed write.
    #[error(transparent)]
    Results(hunting_results::ResultsError),
    /// Drawing a chart failed (the plotters backend reported an error).
    #[error("{path}: chart: {message}")]
    Chart { path: PathBuf, message: String },
    /// The bundled font could not be registered with plotters.
    #[error("bundled font assets/DejaVuSans.ttf could not be loaded")]
    Font,
    /// A chart was asked for with nothing in it to draw.
    #[error("{path}: chart `{title}` has no finite points to draw")]
    EmptyChart { path: PathBuf, title: String },
}

/// The contract's reading errors as the report's own kinds (a file that cannot be read is
/// `Io`, one that does not parse `Json`, one that breaks a rule `Invalid`); the rest as they are.
impl From<hunting_results::ResultsError> for ReportError {
    fn from(e: hunting_results::ResultsError) -> Self {
        use hunting_results::ResultsError as R;
        match e {
            R::Read { path, source } => ReportError::Io { path, source },
            R::Json {
                path,
                line,
                expected,
                source,
            } => ReportError::Json {
                path,
                line,
                expected,
                source,
            },
            R::Invalid {
                path,
                field,
                problem,
            } => ReportError::Invalid {
                path,
                field,
                problem,
            },
            other => ReportError::Results(other),
        }
    }
}

impl ReportError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        ReportError::Io {
            path: path.into(),
            source,
        }
    }
}
