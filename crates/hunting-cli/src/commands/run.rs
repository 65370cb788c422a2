//! `hunting run FILE|NAME [--threads N] [--resume | --fresh] [--results DIR] [--slurm …]`: the
//! design's jobs go to a [`Scheduler`], this machine's pool or a Slurm job array. A results
//! directory that holds a run is refused unless `--resume` (keep its finished jobs) or
//! `--fresh` (move it to `previous/<n>/`) says what to do with it.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use hunting_design::{LocalPool, RunMode, RunOptions, Scheduler, Work, prepare_results_dir};

use crate::cli::RunArgs;
use crate::loading::{load_design, quiet_worker_panics};
use crate::progress::Reporter;
use crate::slurm::{SlurmArray, SubmissionEnd};

/// Runs a design here, or submits it to Slurm with `--slurm`; exit code 1 when any job failed.
pub fn run(out: &mut impl Write, args: &RunArgs) -> anyhow::Result<ExitCode> {
    let file = design_path(&args.design);
    let (design, solver) = load_design(&file)?;
    let threads = args.threads.map_or(design.threads, usize::from);
    let dir = args.results.join(&design.output);
    // One writer per results directory (issue 43): held until the run, its collect and its
    // report are done; the kernel releases it if the process dies.
    let lock =
        || hunting_design::lock_results_dir(&dir, if args.resume { "run --resume" } else { "run" });
    let work = Work::new(&design, &dir);
    if args.slurm.slurm {
        if args.report.is_some() && !args.slurm.wait {
            anyhow::bail!(
                "--report with --slurm needs --wait (or run `hunting report` after `hunting collect`)"
            );
        }
        if design.confirm {
            eprintln!(
                "note: the design asks for a confirmation run; a job array runs none. After `hunting collect`, `hunting run --resume --confirm` runs it here."
            );
        }
        // The same work, planned the same way, handed to the other scheduler.
        let array = SlurmArray::new(&args.slurm, &file, threads)?;
        let _lock = lock()?;
        hunting_study::solver::write_vehicle_json(solver.base_vehicle(), &dir)?;
        let submission = array.schedule(&work)?;
        let code = match crate::slurm::report_submission(out, &args.slurm, &dir, &submission)? {
            SubmissionEnd::Finished => {
                super::collect::collect_into(out, &dir, &design, &submission.plan)?
            }
            SubmissionEnd::DryRun => {
                super::estimate::estimate_task_time(out, &design, &solver, &submission.plan)?;
                ExitCode::SUCCESS
            }
            SubmissionEnd::Submitted => ExitCode::SUCCESS,
        };
        if let Some(reports) = &args.report {
            super::report::report(out, &dir, reports)?;
        }
        return Ok(code);
    }
    let mode = if args.resume {
        RunMode::Resume
    } else if args.fresh {
        RunMode::Fresh
    } else {
        RunMode::New
    };
    let _lock = lock()?;
    // Before anything is written: refuse a directory holding a run, or move it aside.
    if let Some(previous) = prepare_results_dir(&dir, mode)? {
        writeln!(out, "earlier run moved to {}", previous.display())?;
    }
    let options = RunOptions {
        threads,
        mode,
        program: env!("CARGO_BIN_NAME").to_string(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        confirm: args.confirm || design.confirm,
    };
    hunting_study::solver::write_vehicle_json(solver.base_vehicle(), &dir)?;
    quiet_worker_panics();
    let reporter = Reporter::new();
    let local = LocalPool {
        solver: &solver,
        options: &options,
        progress: &reporter,
    };
    let summary = local
        .schedule(&work)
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
    if let Some(c) = &summary.confirm {
        for skipped in &c.plan.skipped {
            eprintln!(
                "confirmation: no prediction for {} {}: {}",
                skipped.analysis.as_str(),
                skipped.situation,
                skipped.reason
            );
        }
    }
    let failed = summary.counts.failed + summary.confirm.as_ref().map_or(0, |c| c.counts.failed);
    Ok(if failed > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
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
