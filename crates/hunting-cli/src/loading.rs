//! Loading a design for a run or an array task (one way for both), and the
//! process setup a run shares with a task.

use std::path::{Path, PathBuf};

use serde_json::Value;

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
    let settings = with_design_relative_paths(file, design.solver.value());
    let solver = DynamicsSolver::new(&settings, &design.analyses)
        .with_context(|| format!("{}: invalid solver settings", file.display()))?;
    design.resolve_solver(solver.resolved_settings());
    Ok((design, solver))
}

/// The design's path of `solver.vehicle` resolved against the design file's folder
/// (docs/design-format.md), as the path the solver reads (issue 43). A relative path that is
/// not there but is relative to the working directory (how designs named their vehicle before)
/// is read from there, with a note.
pub fn design_relative(file: &Path, path: &str) -> PathBuf {
    let written = Path::new(path);
    if written.is_absolute() {
        return written.to_path_buf();
    }
    let folder = file.parent().unwrap_or(Path::new(""));
    let beside = folder.join(written);
    if !beside.exists() && written.exists() {
        eprintln!(
            "note: {}: `solver.vehicle` = {path} is read relative to the working directory; \
             relative paths are read from the design file's folder ({}), so write it as a path \
             from there",
            file.display(),
            folder.display()
        );
        return written.to_path_buf();
    }
    beside
}

/// The solver settings with `vehicle` resolved by [`design_relative`].
pub fn with_design_relative_paths(file: &Path, settings: &Value) -> Value {
    let mut settings = settings.clone();
    if let Some(Value::String(path)) = settings.get("vehicle") {
        let resolved = design_relative(file, path);
        settings["vehicle"] = Value::String(resolved.display().to_string());
    }
    settings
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
