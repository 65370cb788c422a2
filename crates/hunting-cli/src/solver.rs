//! The `JobSolver` the CLI runs: the dynamics crate's linear and nonlinear analyses.
//! Until the dynamics lands, every job fails with a clear message (the lead wires it).

use hunting_design::{JobInput, JobOutput, JobSolver};

/// The vehicle-dynamics solver.
#[derive(Debug, Clone, Copy, Default)]
pub struct DynamicsSolver;

impl JobSolver for DynamicsSolver {
    fn solve(
        &self,
        _job: &JobInput,
        _linear: Option<&serde_json::Value>,
    ) -> Result<JobOutput, String> {
        Err("dynamics solver not wired yet".to_string())
    }
}
