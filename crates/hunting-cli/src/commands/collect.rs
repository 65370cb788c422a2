//! `hunting collect results/<design> [--wait]`: merges a job array's shards into the results
//! directory as a local run writes it, and says what is missing or failed and how to resubmit
//! only those tasks.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use hunting_design::{ARRAY_DIR, ArrayPlan, Design, Unfinished};

use crate::catalog::Registry;
use crate::cli::CollectArgs;
use crate::slurm;

/// Collects; exit code 1 while any job is missing or failed.
pub fn collect(out: &mut impl Write, args: &CollectArgs) -> anyhow::Result<ExitCode> {
    let dir = &args.results;
    let plan = ArrayPlan::read(dir)?;
    let _lock = hunting_design::lock_results_dir(dir, "collect")?;
    let file = dir.join(ARRAY_DIR).join(slurm::DESIGN_COPY);
    // The table needs the factors, cases and situations only; the solver settings were
    // resolved at submission and are in design.resolved.json already.
    let design = Design::from_file(&file, &Registry).context("invalid design")?;
    if args.wait {
        slurm::wait(dir, &plan)?;
    }
    collect_into(out, dir, &design, &plan)
}

/// Collects `dir` and prints the outcome.
pub fn collect_into(
    out: &mut impl Write,
    dir: &Path,
    design: &Design,
    plan: &ArrayPlan,
) -> anyhow::Result<ExitCode> {
    let collected = hunting_design::collect(design, dir, plan)
        .with_context(|| format!("collecting {}", dir.display()))?;
    for shard in &collected.shards {
        crate::progress::report_shard_lines(
            &shard.path,
            shard.torn_last_line,
            &shard.unreadable_lines,
        );
        for (why, n) in &shard.refused {
            let hashes: Vec<String> = shard
                .refused_hashes
                .iter()
                .map(|(d, c)| format!("design {d}, code {c}"))
                .collect();
            eprintln!(
                "refused: {} records of {}: {} ({}); this submission is design {}, code {}",
                n,
                shard.path.display(),
                why.describe(),
                hashes.join("; "),
                plan.design_hash,
                plan.code
            );
        }
    }
    if let Some(moved) = &collected.moved_jobs_jsonl {
        eprintln!(
            "note: the earlier jobs.jsonl held records these shards do not; it was moved to {}",
            moved.display()
        );
    }
    let c = collected.counts;
    let state = if c.missing > 0 { "partial" } else { "complete" };
    writeln!(
        out,
        "collected {} into {}: {} of {} jobs ok, {} failed, {} missing ({state}; {} shards)",
        dir.join("shards").display(),
        dir.display(),
        c.ok,
        c.total,
        c.failed,
        c.missing,
        collected.shards.len()
    )?;
    print_unfinished(out, "missing", &collected.missing)?;
    print_unfinished(out, "failed", &collected.failed)?;
    let rerun = collected.tasks_to_rerun();
    if !rerun.is_empty() {
        // Tasks Slurm still has are not resubmitted: they may yet finish.
        let queued = slurm::queued_tasks(dir).ok().flatten().unwrap_or_default();
        let (waiting, idle): (Vec<usize>, Vec<usize>) =
            rerun.iter().partition(|t| queued.contains(t));
        if !waiting.is_empty() {
            writeln!(
                out,
                "still queued or running: tasks {}",
                hunting_design::array_ranges(&waiting)
            )?;
        }
        if !idle.is_empty() {
            writeln!(out, "resubmit only those tasks with:")?;
            writeln!(out, "  {}", slurm::resubmit_line(dir, &idle))?;
        }
    }
    Ok(if c.missing + c.failed > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

fn print_unfinished(out: &mut impl Write, what: &str, jobs: &[Unfinished]) -> anyhow::Result<()> {
    if jobs.is_empty() {
        return Ok(());
    }
    writeln!(out, "{what} jobs ({}), by task:", jobs.len())?;
    let mut by_task: BTreeMap<usize, Vec<&Unfinished>> = BTreeMap::new();
    for j in jobs {
        by_task.entry(j.task).or_default().push(j);
    }
    for (task, jobs) in by_task {
        let ids: Vec<String> = jobs
            .iter()
            .map(|j| match &j.error {
                Some(e) => format!("{} ({e})", j.job_id),
                None => j.job_id.clone(),
            })
            .collect();
        writeln!(out, "  task {task}: {}", ids.join(", "))?;
    }
    Ok(())
}
