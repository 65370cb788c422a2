//! One path from a vehicle and a job to a solved, recorded result.
//!
//! `hunting run`, `hunting run-task` and the one-car commands (`hunting linear`, `hunting
//! nonlinear`, `hunting simulate`, `hunting assess`) all reach the dynamics crate's analyses
//! through [`DynamicsSolver`]: [`SolverSpec`] reads the design's (or `--settings`') `solver`
//! object at the edge (km/h, mm) into SI settings, [`DynamicsSolver::solve_job`] builds the job's
//! car (`hunting_dynamics::VehicleSpec::build`), runs its analysis, assesses its cycles' forces and
//! converts the results into the results contract (`record`). The CLI is left with its arguments,
//! the terminal and files.
//!
//! A crate of its own rather than a module of the CLI or of the design crate: the design crate
//! knows nothing of vehicles (its `JobSolver` is a trait the runner calls), the dynamics crate
//! knows nothing of designs or records (ARCHITECTURE.md's invariant), and the CLI should hold no
//! domain policy; this is the one crate that sees all three.

pub mod assessment;
pub mod crosswind;
pub mod record;
pub mod solver;

pub use assessment::{AssessedTrackRun, AssessmentPlan, AssessmentSpec, TRACK_DX};
pub use solver::{
    AERO_TABLE_ENTRY, DynamicsSolver, SolvedAnalysis, SolvedJob, SolverSpec, aerodynamics,
    write_vehicle_json,
};
