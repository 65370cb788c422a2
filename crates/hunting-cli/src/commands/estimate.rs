//! The CPU time a job array's task will take, measured from a sample of its jobs on a dry
//! run (`hunting run --slurm --dry-run`, issue 31): a cluster study is sized before it is
//! submitted.

use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::time::Instant;

use hunting_design::{ArrayPlan, Design, JobSolver, plan};
use hunting_results::{Analysis, LinearRecord};

/// Chains (a case in a situation, its analyses in order) solved for the estimate, spread
/// evenly over the plan: enough to average the spread of the nonlinear jobs (0.3–2.5 s each on
/// the built-in car), few enough to take seconds.
pub const SAMPLE_CHAINS: usize = 4;

/// The CPU time a task should take, s: the target `--chunk` is suggested for (issue 31: tasks
/// of about ten minutes, long next to Slurm's scheduling and a task's start, short enough that
/// a cancelled task loses little).
pub const TARGET_TASK_SECONDS: f64 = 600.0;

/// Solves a sample of the design's chains on this thread and prints the expected CPU time
/// per task of `array`, with the chunk that gives tasks of about [`TARGET_TASK_SECONDS`].
pub fn estimate_task_time(
    out: &mut impl Write,
    design: &Design,
    solver: &dyn JobSolver,
    array: &ArrayPlan,
) -> anyhow::Result<()> {
    let chains = plan(design);
    if chains.is_empty() || array.tasks.is_empty() {
        return Ok(());
    }
    solver.warm_up();
    let step = (chains.len() / SAMPLE_CHAINS).max(1);
    // Seconds and job count per analysis over the sample.
    let mut sampled: BTreeMap<Analysis, (f64, usize)> = BTreeMap::new();
    for chain in chains.iter().step_by(step).take(SAMPLE_CHAINS) {
        let mut linear: Option<LinearRecord> = None;
        for job in &chain.jobs {
            let started = Instant::now();
            let result = solver.solve(&job.input, linear.as_ref());
            let seconds = started.elapsed().as_secs_f64();
            if let Some(l) = result.as_ref().ok().and_then(|o| o.result.as_linear()) {
                linear = Some(l.clone());
            }
            let entry = sampled.entry(job.input.analysis).or_default();
            entry.0 += seconds;
            entry.1 += 1;
        }
    }
    let mean: BTreeMap<Analysis, f64> = sampled
        .iter()
        .map(|(a, (s, n))| (*a, s / *n as f64))
        .collect();
    let analysis_of: HashMap<&str, Analysis> = chains
        .iter()
        .flat_map(|c| &c.jobs)
        .map(|j| (j.input.job_id.as_str(), j.input.analysis))
        .collect();
    let mut per_task: Vec<f64> = array
        .tasks
        .iter()
        .map(|t| {
            t.jobs
                .iter()
                .filter_map(|j| analysis_of.get(j.job_id.as_str()))
                .map(|a| mean.get(a).copied().unwrap_or(0.0))
                .sum()
        })
        .collect();
    per_task.sort_by(f64::total_cmp);
    let median = per_task[per_task.len() / 2];
    let largest = per_task[per_task.len() - 1];
    let jobs: usize = sampled.values().map(|(_, n)| n).sum();
    let means: Vec<String> = mean
        .iter()
        .map(|(a, s)| format!("{} {:.3} s", a.as_str(), s))
        .collect();
    writeln!(
        out,
        "expected CPU time per task: {:.1} min (median), {:.1} min (largest), from {jobs} jobs \
         of {} chains solved here on one thread ({} per job); on {} threads a task takes about \
         {:.1} min",
        median / 60.0,
        largest / 60.0,
        SAMPLE_CHAINS.min(chains.len()),
        means.join(", "),
        array.threads,
        median / 60.0 / array.threads.max(1) as f64
    )?;
    let per_job = per_task.iter().sum::<f64>() / array.total_jobs.max(1) as f64;
    if per_job > 0.0 {
        let chunk = (TARGET_TASK_SECONDS / per_job).round().max(1.0) as usize;
        writeln!(
            out,
            "for tasks of about {:.0} CPU-minutes: --chunk {chunk} (now {})",
            TARGET_TASK_SECONDS / 60.0,
            array.chunk
        )?;
    }
    Ok(())
}
