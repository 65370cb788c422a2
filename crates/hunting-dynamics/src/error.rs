//! The crate's error type: every failure of the dynamics crate, with the numbers that explain it.

use std::path::PathBuf;

/// Errors of the dynamics crate.
#[derive(Debug, thiserror::Error)]
pub enum DynamicsError {
    // contact
    /// A profile file could not be read at all.
    #[error("cannot read profile file {path}: {source}")]
    ProfileRead {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A line of a profile file is malformed (wrong number of columns, not a number, NaN).
    #[error("{path}:{line}: {expected}")]
    ProfileLine {
        path: PathBuf,
        line: usize,
        expected: String,
    },
    /// The lateral coordinate of a profile file does not increase strictly.
    #[error(
        "{path}:{line}: lateral coordinate {lateral_mm} mm does not increase (previous point {previous_mm} mm)"
    )]
    ProfileNotMonotonic {
        path: PathBuf,
        line: usize,
        lateral_mm: f64,
        previous_mm: f64,
    },
    /// A profile has too few points to interpolate.
    #[error("{path}: profile has {points} points, at least {required} are needed")]
    ProfileTooShort {
        path: PathBuf,
        points: usize,
        required: usize,
    },
    /// A SIMPACK file lacks its point block or has it unterminated.
    #[error("{path}: {expected}")]
    ProfileFormat { path: PathBuf, expected: String },
    /// A track or wheelset parameter is outside its physical range.
    #[error("invalid {field} = {value}: {expected}")]
    InvalidGeometry {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// The wheel does not reach the rail at some lateral position (profiles too short or misplaced).
    #[error(
        "no wheel/rail contact on the {wheel} wheel at lateral displacement {lateral_displacement} m"
    )]
    NoContact {
        wheel: &'static str,
        lateral_displacement: f64,
    },
    /// The roll angle that puts both wheels on their rails was not found.
    #[error(
        "contact search for the wheelset roll did not converge at lateral displacement {lateral_displacement} m after {iterations} iterations (residual {residual} m)"
    )]
    RollSearchDiverged {
        lateral_displacement: f64,
        iterations: usize,
        residual: f64,
    },
    /// A contact table was asked for an unusable grid.
    #[error("invalid contact table grid: half-range {half_range} m, step {step} m")]
    InvalidTableGrid { half_range: f64, step: f64 },
    /// Equivalent conicity asked for an amplitude the Δr data cannot support.
    #[error(
        "equivalent conicity undefined at amplitude {amplitude} m from {points} Δr samples (need increasing y, a restoring Δr and 2·amplitude inside the data)"
    )]
    InvalidConicityInput { points: usize, amplitude: f64 },
}
