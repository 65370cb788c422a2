//! `DynamicsError`: every failure of the dynamics crate, with the numbers that explain it.

use thiserror::Error;

/// Errors of the dynamics crate. Numerical failures carry the time, the
/// parameter (for the car: the running speed, m/s) and a summary of the state
/// at which they happened, so that a failed job can be reproduced.
#[derive(Debug, Error)]
pub enum DynamicsError {
    /// A setting is outside its valid range.
    #[error("invalid setting `{field}` = {value}: expected {expected}")]
    InvalidSetting {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },

    /// A state vector has the wrong length for the system.
    #[error("state vector has {found} entries, expected {expected}")]
    StateLength { expected: usize, found: usize },

    /// A state component left the domain in which the model is valid.
    #[error("state component {index} = {value} is outside the model's domain (|x| <= {limit})")]
    StateOutOfDomain {
        index: usize,
        value: f64,
        limit: f64,
    },

    /// The adaptive integrator's step size collapsed (step below its floor).
    #[error(
        "integration step size collapsed at t = {time} s, parameter {parameter} \
         (largest state component {largest_index} = {largest_value})"
    )]
    StepSizeTooSmall {
        time: f64,
        parameter: f64,
        largest_index: usize,
        largest_value: f64,
    },

    /// The integrator needed more steps than allowed for one run.
    #[error(
        "integration exceeded {steps} steps at t = {time} s, parameter {parameter} \
         (largest state component {largest_index} = {largest_value})"
    )]
    TooManySteps {
        time: f64,
        parameter: f64,
        steps: usize,
        largest_index: usize,
        largest_value: f64,
    },

    /// The explicit integrator detected stiffness (Hairer's test in DOP853/DOPRI5).
    #[error(
        "explicit integrator detected stiffness at t = {time} s, parameter {parameter} \
         (step size limited by stability, not accuracy)"
    )]
    Stiff { time: f64, parameter: f64 },

    /// The state or its derivative became NaN or infinite.
    #[error("non-finite {what} component {index} at t = {time} s, parameter {parameter}")]
    NonFinite {
        what: &'static str,
        time: f64,
        parameter: f64,
        index: usize,
    },

    /// The system's right-hand side failed (e.g. a wheel lifted) during integration.
    #[error(
        "the equations of motion failed at t = {time} s, parameter {parameter} \
         (largest state component {largest_index} = {largest_value}): {source}"
    )]
    SystemFailed {
        time: f64,
        parameter: f64,
        largest_index: usize,
        largest_value: f64,
        source: Box<DynamicsError>,
    },

    /// The integrator library reported a failure not covered above
    /// (bad input, dense output outside the last step).
    #[error("integrator failed at t = {time} s, parameter {parameter}: {message}")]
    Integrator {
        time: f64,
        parameter: f64,
        message: String,
    },
}
