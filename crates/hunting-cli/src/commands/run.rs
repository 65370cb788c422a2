//! `hunting run FILE|NAME [--threads N] [--resume] [--results DIR]`.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use hunting_design::{Design, RunOptions, WORKER_THREAD_PREFIX};

use crate::catalog::Registry;
use crate::cli::RunArgs;
use crate::progress::Reporter;
use crate::solver::DynamicsSolver;

/// Runs a design; exit code 1 when any job failed.
pub fn run(out: &mut impl Write, args: &RunArgs) -> anyhow::Result<ExitCode> {
    let file = design_path(&args.design);
    let mut design = Design::from_file(&file, &Registry).context("invalid design")?;
    let threads = args.threads.map_or(design.threads, usize::from);
    let dir = args.results.join(&design.output);
    let options = RunOptions {
        threads,
        resume: args.resume,
        program: env!("CARGO_BIN_NAME").to_string(),
        version: env!("CARGO_PKG_VERSION").to_string(),
    };
    let solver = DynamicsSolver::new(&design.solver)
        .with_context(|| format!("{}: invalid solver settings", file.display()))?;
    design.solver = solver.resolved_settings();
    crate::solver::write_vehicle_json(solver.base_vehicle(), &dir)?;
    quiet_worker_panics();
    let summary = hunting_design::run(&design, &solver, &dir, &options, &Reporter::new())
        .with_context(|| format!("running design {} into {}", file.display(), dir.display()))?;
    if !summary.unreadable_lines.is_empty() {
        eprintln!(
            "warning: {} has unreadable lines {:?} (left in place, ignored)",
            dir.join("jobs.jsonl").display(),
            summary.unreadable_lines
        );
    }
    writeln!(out, "results in {}", dir.display())?;
    if let Some(reports) = &args.report {
        // The report is written even when some jobs failed: it shows them as failed.
        super::report::report(out, &dir, reports)?;
    }
    Ok(if summary.counts.failed > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

/// Solver panics on worker threads are caught and recorded in `jobs.jsonl` with their message;
/// printing them as well would break the progress bar. Panics elsewhere still print.
fn quiet_worker_panics() {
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

/// A path as given if it names a file or ends in `.json`; otherwise `designs/NAME.json`.
fn design_path(arg: &str) -> PathBuf {
    let path = PathBuf::from(arg);
    if path.extension().is_some_and(|e| e == "json") || path.is_file() {
        path
    } else {
        PathBuf::from("designs").join(format!("{arg}.json"))
    }
}
