//! `hunting run-task results/<design> --task ID [--threads N]`: one task of a job array, run by
//! the batch script on a node; solves its chunk into `shards/task-<id>.jsonl`.

use std::io::Write;
use std::process::ExitCode;

use anyhow::Context;
use hunting_design::{ARRAY_DIR, ArrayPlan, TaskOptions, shard_path};

use crate::cli::RunTaskArgs;
use crate::progress::Reporter;

/// Runs one task; exit code 1 when any of its jobs failed.
pub fn run_task(out: &mut impl Write, args: &RunTaskArgs) -> anyhow::Result<ExitCode> {
    let dir = &args.results;
    let array = ArrayPlan::read(dir)?;
    let file = dir.join(ARRAY_DIR).join(crate::slurm::DESIGN_COPY);
    let (design, solver) = crate::loading::load_design(&file)?;
    let threads = match args.threads {
        Some(n) => usize::from(n),
        None => cpus_per_task().unwrap_or(array.threads),
    };
    let options = TaskOptions {
        task: args.task,
        threads,
        code: crate::slurm::code_id()?,
    };
    crate::loading::quiet_worker_panics();
    let shard = shard_path(dir, args.task);
    let summary =
        hunting_design::run_task(&design, &solver, dir, &array, &options, &Reporter::new())
            .with_context(|| format!("task {} of {}", args.task, dir.display()))?;
    crate::progress::report_shard_lines(&shard, summary.torn_last_line, &summary.unreadable_lines);
    let c = summary.counts;
    writeln!(
        out,
        "task {}: {} jobs, {} ok, {} failed, {} skipped (already in {}), {} threads",
        args.task,
        c.total,
        c.ok,
        c.failed,
        c.skipped,
        shard.display(),
        threads
    )?;
    Ok(if c.failed > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

/// `$SLURM_CPUS_PER_TASK`, when Slurm set it.
fn cpus_per_task() -> Option<usize> {
    std::env::var("SLURM_CPUS_PER_TASK")
        .ok()?
        .parse()
        .ok()
        .filter(|&n| n >= 1)
}
