//! Runs a design's jobs on a rayon pool: one task per (case, situation) running its analyses in
//! order (linear, then nonlinear with the linear result), panics caught and recorded as failed
//! jobs, every finished job stored at once, progress reported through [`Progress`].

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;
use serde_json::Value;

use crate::design::Design;
use crate::error::DesignError;
use crate::job::{Analysis, JobOutput, JobSolver, PlannedJob, plan};
use crate::store::{JobCounts, JobRecord, JobStatus, Manifest, ResultsStore};

/// Worker threads are named with this prefix, so that a caller's panic hook can stay quiet for
/// solver panics (they are caught and recorded as failed jobs) and loud for anything else.
pub const WORKER_THREAD_PREFIX: &str = "hunting-worker-";

/// Receives progress; the CLI draws a bar with it. Called from worker threads.
pub trait Progress: Sync {
    /// Before the first job: jobs in the design and how many are skipped (already done).
    fn start(&self, total: usize, skipped: usize);
    /// After each job is stored.
    fn job_done(&self, record: &JobRecord);
    /// After the table and manifest are written.
    fn finish(&self, counts: &JobCounts);
}

/// A [`Progress`] that reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&self, _: usize, _: usize) {}
    fn job_done(&self, _: &JobRecord) {}
    fn finish(&self, _: &JobCounts) {}
}

/// How to run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunOptions {
    /// Worker threads (≥ 1).
    pub threads: usize,
    /// Skip jobs with an ok record and an identical input hash.
    pub resume: bool,
    /// Program name and version for the manifest.
    pub program: String,
    /// Program version for the manifest.
    pub version: String,
}

/// The outcome of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Job counts, as in the manifest.
    pub counts: JobCounts,
    /// The latest record of every planned job (skipped ones included), by job id.
    pub records: BTreeMap<String, JobRecord>,
    /// Unreadable lines found in an existing `jobs.jsonl` (left in place, ignored).
    pub unreadable_lines: Vec<usize>,
}

/// Runs every job of `design`, storing results in `results_dir`.
pub fn run(
    design: &Design,
    solver: &dyn JobSolver,
    results_dir: &Path,
    options: &RunOptions,
    progress: &dyn Progress,
) -> Result<RunSummary, DesignError> {
    let started_at = now();
    let threads = options.threads.max(1);
    let existing = ResultsStore::read_records(results_dir)?;
    let store = Mutex::new(ResultsStore::open(results_dir, design)?);
    let chains = plan(design);
    let total: usize = chains.iter().map(|c| c.jobs.len()).sum();

    let kept = |job: &PlannedJob| {
        existing
            .latest
            .get(&job.input.job_id)
            .filter(|r| {
                options.resume && r.status == JobStatus::Ok && r.input_hash == job.input_hash
            })
            .cloned()
    };
    let skipped = chains
        .iter()
        .flat_map(|c| &c.jobs)
        .filter(|j| kept(j).is_some())
        .count();
    progress.start(total, skipped);

    let records = Mutex::new(BTreeMap::new());
    let store_error = Mutex::new(None::<DesignError>);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("{WORKER_THREAD_PREFIX}{i}"))
        .build()
        .map_err(|source| DesignError::ThreadPool { threads, source })?;
    pool.install(|| {
        chains.par_iter().for_each(|chain| {
            let mut linear: Option<Value> = None;
            for job in &chain.jobs {
                let record = match kept(job) {
                    Some(record) => record,
                    None => {
                        let record = run_one(solver, job, linear.as_ref(), &store, &store_error);
                        progress.job_done(&record);
                        record
                    }
                };
                if record.analysis == Analysis::Linear {
                    linear = (record.status == JobStatus::Ok)
                        .then(|| record.result.clone())
                        .flatten();
                }
                lock(&records).insert(record.job_id.clone(), record);
            }
        });
    });
    if let Some(e) = lock(&store_error).take() {
        return Err(e);
    }
    let records = records.into_inner().unwrap_or_else(|p| p.into_inner());
    let store = store.into_inner().unwrap_or_else(|p| p.into_inner());
    let failed = records
        .values()
        .filter(|r| r.status == JobStatus::Failed)
        .count();
    let counts = JobCounts {
        total,
        ok: total - failed,
        failed,
        skipped,
    };
    store.write_table(design, &records)?;
    store.write_manifest(&Manifest {
        program: options.program.clone(),
        version: options.version.clone(),
        design: design.name.clone(),
        started_at,
        finished_at: now(),
        threads,
        jobs: counts,
    })?;
    progress.finish(&counts);
    Ok(RunSummary {
        counts,
        records,
        unreadable_lines: existing.unreadable_lines,
    })
}

/// Solves one job, catching a panic, and stores its record.
fn run_one(
    solver: &dyn JobSolver,
    job: &PlannedJob,
    linear: Option<&Value>,
    store: &Mutex<ResultsStore>,
    store_error: &Mutex<Option<DesignError>>,
) -> JobRecord {
    let linear = if job.input.analysis == Analysis::Nonlinear {
        linear
    } else {
        None
    };
    let clock = Instant::now();
    let outcome = catch_unwind(AssertUnwindSafe(|| solver.solve(&job.input, linear)))
        .unwrap_or_else(|payload| {
            Err(format!(
                "solver panicked: {}",
                panic_message(payload.as_ref())
            ))
        })
        .and_then(check_result);
    let wall_time_s = clock.elapsed().as_secs_f64();
    let (status, result, error, stats, detail) = match outcome {
        Ok(out) => (JobStatus::Ok, Some(out.result), None, out.stats, out.detail),
        Err(message) => (
            JobStatus::Failed,
            None,
            Some(message),
            Value::Object(Default::default()),
            None,
        ),
    };
    let record = JobRecord {
        job_id: job.input.job_id.clone(),
        case: job.input.case,
        situation: job.input.situation.name.clone(),
        analysis: job.input.analysis,
        levels: job.input.levels.clone(),
        values: job.input.parameters.clone(),
        input_hash: job.input_hash.clone(),
        status,
        result,
        error,
        stats,
        wall_time_s,
        finished_at: now(),
    };
    if let Err(e) = lock(store).append(&record, detail.as_ref()) {
        lock(store_error).get_or_insert(e);
    }
    record
}

/// The result contract of docs/results-format.md: an object with `critical_speed_kmh`
/// (number or null) and `outcome` (string).
fn check_result(out: JobOutput) -> Result<JobOutput, String> {
    let speed = out.result.get("critical_speed_kmh");
    let outcome = out.result.get("outcome");
    let speed_ok = matches!(speed, Some(Value::Null | Value::Number(_)));
    if speed_ok && matches!(outcome, Some(Value::String(_))) {
        Ok(out)
    } else {
        Err(format!(
            "solver result lacks a numeric-or-null `critical_speed_kmh` and a string `outcome`: {}",
            out.result
        ))
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_string()
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    // A panic while holding the lock cannot leave these maps half-updated (single inserts).
    m.lock().unwrap_or_else(|p| p.into_inner())
}

fn now() -> String {
    chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Millis, true)
}
