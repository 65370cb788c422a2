//! The error type of the dynamics crate: every failure carries the numbers that explain it,
//! and every failure of an input names its file, line or field.
//!
//! One enum for the crate (STYLE.md: one `thiserror` enum per library crate), its variants
//! grouped below by the layer that raises them. Enums per layer (contact, model, solver)
//! wrapped by this one were weighed and not adopted:
//! - a failure does not stay in its layer: a solver's failure carries the model's failure
//!   that caused it (`SystemFailed` and `ContinuationStalled` box the right-hand side's
//!   error, e.g. a `Derailment` met by the integrator), and the analyses' traits
//!   (`StabilityModel`, `ParametrisedSystem`) need one error type that any model can raise.
//!   So nearly every public function would still return the union, and the per-layer
//!   enums would only add a level of wrapping;
//! - callers match on few variants and would read them two levels deep: the integrating
//!   callers turn a `Derailment` inside `SystemFailed` into an outcome
//!   (`nonlinear::DerailmentEvent::from_error`), the tests pick out the failure they
//!   provoke, and the CLI only shows the message, which a split would not change;
//! - some variants belong to more than one layer: `StateLength` (the models, `numerics`,
//!   the analyses) and `Io` (vehicle files, aerodynamic tables, RSGEO contact tables).

use std::path::PathBuf;

/// Everything that can go wrong in the dynamics crate.
#[derive(Debug, thiserror::Error)]
pub enum DynamicsError {
    // Input files and parameters (`vehicle`, `cooperrider::params`, `aero`, `model`).
    /// A parameter name not in the registry.
    #[error("unknown parameter `{name}`")]
    UnknownParameter { name: String },

    /// A situation with a crosswind for a model that has no aerodynamic loads.
    #[error(
        "the {model} model has no aerodynamic loads: situation with crosswind {wind_speed} m/s"
    )]
    NoAerodynamicModel {
        model: &'static str,
        wind_speed: f64,
    },

    /// A parameter value outside its physical range.
    #[error("parameter `{name}` = {value} is invalid: expected {expected}")]
    InvalidParameter {
        name: String,
        value: f64,
        expected: &'static str,
    },

    /// A vehicle or table file could not be read or written.
    #[error("cannot access {}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },

    /// A vehicle or table file is not valid JSON for its type (serde names the field, line and column).
    #[error("invalid file {}: {source}", path.display())]
    Json {
        path: PathBuf,
        source: serde_json::Error,
    },

    /// An aerodynamic coefficient table is unusable.
    #[error("aerodynamic coefficient table row {row}: expected {expected}")]
    InvalidAeroTable { row: usize, expected: &'static str },

    /// A vehicle file whose `model` field names no known model.
    #[error("{}: field `model` = {found}: expected \"cooperrider\" (or no `model` field for the default car)", path.display())]
    InvalidVehicleModel { path: PathBuf, found: String },

    // Contact (`contact`: profiles, profile files, geometry, tables, conicity;
    // `cooperrider::rsgeo`: DYTSI's contact table files).
    /// A wheel or rail profile name that has no built-in profile.
    #[error("`{field}` = `{name}` is not a known profile: expected {expected}")]
    UnknownProfile {
        field: &'static str,
        name: String,
        expected: &'static str,
    },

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

    /// A line of a measured track-irregularity file that cannot be used.
    #[error("{}:{line}: column {column}: {expected}", path.display())]
    TrackLine {
        path: PathBuf,
        line: usize,
        column: usize,
        expected: String,
    },

    /// A measured track-irregularity file that is not usable as a whole.
    #[error("{}: {expected}", path.display())]
    TrackFormat { path: PathBuf, expected: String },

    /// A line of an RSGEO contact table (DYTSI format) that cannot be used.
    #[error("{}:{line}: field `{field}`: {expected}", path.display())]
    RsgeoLine {
        path: PathBuf,
        line: usize,
        field: String,
        expected: String,
    },

    /// An RSGEO contact table that is not usable as a whole (no rows, no header).
    #[error("{}: {expected}", path.display())]
    RsgeoFormat { path: PathBuf, expected: String },

    // The equations of motion: a model's right-hand side (`car`, `cooperrider`, `wheelset`,
    // and any `StabilityModel` or `ParametrisedSystem`).
    /// A state vector of the wrong length was passed.
    #[error("state vector has {found} entries, expected {expected}")]
    StateLength { expected: usize, found: usize },

    /// A state entry is NaN or infinite.
    #[error("state entry {index} is not finite ({value})")]
    NonFiniteState { index: usize, value: f64 },

    /// The running speed must be positive and finite.
    #[error("running speed {speed} m/s is not positive and finite")]
    InvalidSpeed { speed: f64 },

    /// A wheelset has left the lateral range of the contact geometry: its wheel
    /// has climbed past the tabulated flange. An outcome of a simulation
    /// (`nonlinear::DerailmentEvent`), which the time integrators stop on.
    #[error(
        "derailment: wheelset {wheelset} at y = {:.2} mm is past the contact geometry's \
         {:.2} mm (its wheel has climbed the flange)",
        lateral_displacement * 1e3,
        limit * 1e3
    )]
    Derailment {
        wheelset: usize,
        lateral_displacement: f64,
        limit: f64,
    },

    /// The steady loads (a crosswind) lift a wheel: its vertical load Q reaches zero at the
    /// equilibrium, so the car has no equilibrium in contact (crosswind-and-robust-design.md
    /// §1: an outcome, not a numerical failure).
    #[error(
        "wheel lift at {:.1} km/h: the {side} wheel of wheelset {wheelset} carries no load \
         (Q per wheel, left/right from the leading wheelset: {} kN)",
        speed * 3.6,
        loads.iter().map(|q| format!("{:.1}", q / 1e3)).collect::<Vec<_>>().join(", ")
    )]
    WheelLift {
        speed: f64,
        wheelset: usize,
        side: &'static str,
        loads: Vec<f64>,
    },

    /// No equilibrium under the steady loads: every stage of `car::equilibrium` failed.
    #[error(
        "no equilibrium at {:.1} km/h: the continuation in the aerodynamic load reached {:.1} % \
         of it (wheel loads there, left/right from the leading wheelset: {} kN) and Newton, the \
         non-smooth Newton and the settling in time failed beyond it (residual {residual:.3e}; \
         {cause})",
        speed * 3.6,
        load_fraction * 100.0,
        loads.iter().map(|q| format!("{:.1}", q / 1e3)).collect::<Vec<_>>().join(", ")
    )]
    NoEquilibrium {
        speed: f64,
        load_fraction: f64,
        residual: f64,
        loads: Vec<f64>,
        cause: String,
    },

    /// A state component left the domain in which the model is valid.
    #[error("state component {index} = {value} is outside the model's domain (|x| <= {limit})")]
    StateOutOfDomain {
        index: usize,
        value: f64,
        limit: f64,
    },

    // Solvers: settings, Newton for the equilibrium (`numerics`), eigenvalues (`linear`).
    /// A setting of an analysis is out of range.
    #[error("setting `{field}` = {value} is invalid: expected {expected}")]
    InvalidSetting {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },

    /// Newton iteration for the equilibrium did not converge.
    #[error(
        "equilibrium Newton iteration diverged at {speed:.3} m/s after {iterations} iterations (residual {residual:.3e})"
    )]
    NewtonDiverged {
        speed: f64,
        iterations: usize,
        residual: f64,
    },

    /// The eigenvalue solver failed.
    #[error("eigenvalue decomposition failed at {speed:.3} m/s")]
    EigenFailed { speed: f64 },

    // Time integration (`nonlinear`): failures carry the time, the parameter (for the car:
    // speed, m/s) and the largest state component.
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

    // Shooting and continuation of periodic orbits (`nonlinear::shooting`, `continuation`).
    /// Newton's method for a periodic orbit did not converge.
    #[error(
        "shooting Newton iteration for a periodic orbit diverged at parameter {parameter} \
         after {iterations} iterations (scaled residual {residual:.3e})"
    )]
    ShootingDiverged {
        parameter: f64,
        iterations: usize,
        residual: f64,
    },

    /// The shooting Jacobian [M − I, f, ∂φ/∂μ; phase; arclength] was singular.
    #[error("shooting Jacobian singular at parameter {parameter}, Newton iteration {iteration}")]
    ShootingSingular { parameter: f64, iteration: usize },

    /// No two upward crossings of the equilibrium by the primary observable were seen.
    #[error(
        "no periodic orbit to start from at parameter {parameter}: {crossings} upward \
         crossings of the equilibrium between t = {settle_time} s and {end_time} s"
    )]
    NoCycleCrossing {
        parameter: f64,
        crossings: usize,
        settle_time: f64,
        end_time: f64,
    },

    /// The orbit shooting started from is not stable, so it is not the
    /// attractor that time integration found there.
    #[error(
        "shooting start at parameter {parameter} is not a stable periodic orbit (largest \
         Floquet multiplier {multiplier:.4}): the motion there is not a stable periodic cycle"
    )]
    UnstableStart { parameter: f64, multiplier: f64 },

    /// The continuation used up its budget of right-hand-side evaluations.
    #[error(
        "shooting continuation stopped at parameter {parameter} after {points} points: \
         {evaluations} right-hand-side evaluations exceed the budget (shooting.max_rhs_evaluations)"
    )]
    ShootingBudget {
        parameter: f64,
        points: usize,
        evaluations: u64,
    },

    /// Path following settled a cycle below the lowest fold shooting found.
    #[error(
        "shooting found no fold at or below the cycle path following settled at parameter \
         {settled} (lowest fold {fold}); starts: {candidates}"
    )]
    ShootingMissedBranch {
        fold: f64,
        settled: f64,
        candidates: String,
    },

    /// No complex pair to start the Hopf branch from.
    #[error(
        "no complex eigenvalue pair of the Jacobian at parameter {parameter} to start a Hopf branch"
    )]
    NoHopfPair { parameter: f64 },

    /// The fold shooting found is not the hunting fold below the linear critical speed.
    #[error(
        "shooting fold at parameter {fold} lies above the linear critical speed {linear} \
         (margin {margin}): not the fold of the hunting cycle born at the Hopf point"
    )]
    FoldAboveHopf { fold: f64, linear: f64, margin: f64 },

    /// Continuation ended without passing a fold of the branch.
    #[error(
        "no fold of limit cycles on the branch from parameter {start_parameter}: continuation \
         ended ({end}) with the lowest parameter {lowest_parameter}"
    )]
    NoFold {
        start_parameter: f64,
        end: String,
        lowest_parameter: f64,
    },

    /// Continuation could not make a step of at least the minimum size.
    #[error(
        "continuation stalled at parameter {parameter} after {points} points \
         (step {step:.3e} below the minimum): {source}"
    )]
    ContinuationStalled {
        parameter: f64,
        points: usize,
        step: f64,
        source: Box<DynamicsError>,
    },
}
