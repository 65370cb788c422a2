//! Loading a design for a run or an array task (one way for both), and the
//! process setup a run shares with a task.

use std::path::Path;

use anyhow::Context;
use hunting_design::{Design, WORKER_THREAD_PREFIX};

use crate::catalog::Registry;
use hunting_study::solver::DynamicsSolver;

/// Reads and validates a design file and its solver settings; the design's settings as written
/// are replaced by the resolved ones (`SolverSettings::Resolved`), so that input hashes change when a default or the base
/// vehicle does. `hunting run` and `run-task` load a design this way; `collect` reads the
/// design as written, since its table needs only the factors, cases and situations.
pub fn load_design(file: &Path) -> anyhow::Result<(Design, DynamicsSolver)> {
    let mut design = Design::from_file(file, &Registry).context("invalid design")?;
    let solver = DynamicsSolver::new(design.solver.value(), &design.analyses)
        .with_context(|| format!("{}: invalid solver settings", file.display()))?;
    design.resolve_solver(solver.resolved_settings());
    Ok((design, solver))
}

/// Solver panics on worker threads are caught and recorded in `jobs.jsonl` with their message;
/// printing them as well would break the progress bar. Panics elsewhere still print.
pub fn quiet_worker_panics() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let worker = std::thread::current()
            .name()
            .is_some_and(|n| n.starts_with(WORKER_THREAD_PREFIX));
        if !worker {
            default(info);
        }
    }));
}
