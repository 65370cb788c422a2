//! Errors of reading and writing a results directory: each names the file (and the line or
//! field) and what was expected.

use std::path::PathBuf;

/// A results file could not be read, parsed, versioned or written.
#[derive(Debug, thiserror::Error)]
pub enum ResultsError {
    /// Reading a file failed.
    #[error("reading {path}: {source}")]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Writing (or renaming into place) a file failed.
    #[error("writing {path}: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file (or one line of a JSON-lines file) is not the JSON expected.
    #[error("{path}{}: expected {expected}: {source}", line.map(|l| format!(" line {l}")).unwrap_or_default())]
    Json {
        path: PathBuf,
        line: Option<usize>,
        expected: &'static str,
        #[source]
        source: serde_json::Error,
    },
    /// Serialising a value failed (a non-finite number in a map key, for example).
    #[error("serialising {what} for {path}: {source}")]
    Serialise {
        path: PathBuf,
        what: String,
        #[source]
        source: serde_json::Error,
    },
    /// A record written by a newer program: this one does not know its fields.
    #[error(
        "{path}{}: results format version {found}, written by a newer hunting; this one reads \
         versions up to {supported}: use the newer build, or re-run with `--fresh`",
        line.map(|l| format!(" line {l}")).unwrap_or_default()
    )]
    NewerFormat {
        path: PathBuf,
        line: Option<usize>,
        found: u32,
        supported: u32,
    },
    /// A file parses but breaks a rule of the contract.
    #[error("{path}: field `{field}`: {problem}")]
    Invalid {
        path: PathBuf,
        field: String,
        problem: String,
    },
    /// Building or writing the results table failed.
    #[error("results table {path}: {source}")]
    Table {
        path: PathBuf,
        #[source]
        source: polars::error::PolarsError,
    },
}
