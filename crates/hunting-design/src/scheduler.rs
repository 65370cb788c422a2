//! Where a design's jobs run: the [`Scheduler`] trait, [`LocalPool`] (this machine's rayon
//! pool, into `jobs.jsonl`) and [`run_task`] (one task of a job array, into its shard). Both
//! solve on a rayon pool: one pool task per (case, situation) running its analyses in order
//! (linear, then nonlinear with the linear result), panics caught and recorded as failed jobs,
//! every finished job stored at once, progress reported through [`Progress`].

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use crate::array::ArrayPlan;
use crate::confirm::{confirmation_chains, plan_confirmation};
use crate::design::Design;
use crate::error::DesignError;
use crate::job::{Chain, JobSolver, PlannedJob, plan};
use crate::shard::{ShardHeader, read_shard, shard_path};
use crate::store::{
    ExistingRecords, ResultsStore, RunMode, now, prepare_results_dir, write_detail,
};
use hunting_results::{
    Analysis, CONFIRM_JOURNAL, ConfirmPlan, FORMAT_VERSION, FailureKind, JobCounts, JobFailure,
    JobMeta, JobOutput, JobRecord, JobResult, JobStatus, LinearRecord, Manifest,
};

/// Worker threads are named with this prefix, so that a caller's panic hook can stay quiet for
/// solver panics (they are caught and recorded as failed jobs) and loud for anything else.
pub const WORKER_THREAD_PREFIX: &str = "hunting-worker-";

/// Receives progress; the CLI draws a bar with it. Called from worker threads.
pub trait Progress: Sync {
    /// Before the first job of a set: its jobs and how many are skipped (already done). Called
    /// once for the array and, when asked for, once more for its confirmation run.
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
    /// What to do with a directory that already holds a run: refuse, resume (skip jobs with
    /// an ok record and an identical input hash) or move it aside.
    pub mode: RunMode,
    /// Program name and version for the manifest.
    pub program: String,
    /// Program version for the manifest.
    pub version: String,
    /// After the array, run the Taguchi confirmation ([`crate::plan_confirmation`]): the
    /// predicted best and worst combination of every analysis × situation, into
    /// `confirm.json` and `confirm.jsonl`.
    pub confirm: bool,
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
    /// The confirmation run, when asked for.
    pub confirm: Option<ConfirmSummary>,
}

/// The outcome of a confirmation run.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfirmSummary {
    /// What was planned (as written to `confirm.json`).
    pub plan: ConfirmPlan,
    /// Its jobs' counts, as in the manifest's `confirm`.
    pub counts: JobCounts,
    /// The latest record of every confirmation job, by job id.
    pub records: BTreeMap<String, JobRecord>,
}

/// A design's planned jobs and the results directory they belong to: what every
/// [`Scheduler`] is given.
#[derive(Debug, Clone)]
pub struct Work<'a> {
    /// The validated design (solver settings resolved).
    pub design: &'a Design,
    /// The results directory, `results/<design>/`.
    pub dir: &'a Path,
    /// Every job, in chains ([`plan`]).
    pub chains: Vec<Chain>,
}

impl<'a> Work<'a> {
    /// Plans every job of `design` for `dir`.
    pub fn new(design: &'a Design, dir: &'a Path) -> Self {
        Self {
            design,
            dir,
            chains: plan(design),
        }
    }

    /// Jobs in the design.
    pub fn total_jobs(&self) -> usize {
        self.chains.iter().map(|c| c.jobs.len()).sum()
    }
}

/// Where a design's jobs are executed. [`LocalPool`] solves them now on this machine's rayon
/// pool; the CLI's Slurm array writes a batch script and submits one array task per chunk
/// ([`crate::ArrayPlan`]), each task then runs [`run_task`] on a node, and [`crate::collect`]
/// gathers their shards into what a local run writes. Both get the same [`Work`], so both
/// plan the same jobs with the same input hashes.
pub trait Scheduler {
    /// What scheduling gives back: a [`RunSummary`] for a local run, the submitted array for a
    /// batch system.
    type Outcome;
    /// Its error.
    type Error: From<DesignError>;
    /// Executes (or submits) the work.
    fn schedule(&self, work: &Work<'_>) -> Result<Self::Outcome, Self::Error>;
}

/// Runs the jobs now, on a rayon pool of `options.threads` threads, into `jobs.jsonl`.
#[derive(Clone, Copy)]
pub struct LocalPool<'a> {
    /// The solver.
    pub solver: &'a dyn JobSolver,
    /// Threads, resume, program.
    pub options: &'a RunOptions,
    /// Progress display.
    pub progress: &'a dyn Progress,
}

impl std::fmt::Debug for LocalPool<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LocalPool")
            .field("options", self.options)
            .finish_non_exhaustive()
    }
}

impl Scheduler for LocalPool<'_> {
    type Outcome = RunSummary;
    type Error = DesignError;

    fn schedule(&self, work: &Work<'_>) -> Result<RunSummary, DesignError> {
        let (design, results_dir, options) = (work.design, work.dir, self.options);
        let started_at = now();
        let threads = options.threads.max(1);
        prepare_results_dir(results_dir, options.mode)?;
        let existing = ResultsStore::read_records(results_dir)?;
        let store = ResultsStore::open(results_dir, design)?;
        let total = work.total_jobs();
        let kept = |job: &PlannedJob| resumed(&existing, options.mode, job);
        let chains: Vec<&Chain> = work.chains.iter().collect();
        let skipped = count_kept(&chains, &kept);
        self.progress.start(total, skipped);
        let (records, store) = execute(&chains, self.solver, store, threads, self.progress, &kept)?;
        let counts = job_counts(&records, total, skipped);
        store.write_table(design, &records)?;
        let confirm = if options.confirm {
            Some(self.confirm(design, results_dir, &records)?)
        } else {
            None
        };
        store.write_manifest(&Manifest {
            format_version: FORMAT_VERSION,
            program: options.program.clone(),
            version: options.version.clone(),
            design: design.name.clone(),
            started_at,
            finished_at: now(),
            threads,
            jobs: counts,
            confirm: confirm.as_ref().map(|c| c.counts),
        })?;
        self.progress
            .finish(&confirm.as_ref().map_or(counts, |c| counts.plus(&c.counts)));
        Ok(RunSummary {
            counts,
            records,
            unreadable_lines: existing.unreadable_lines,
            confirm,
        })
    }
}

impl LocalPool<'_> {
    /// The confirmation run after the array: plans it from the array's `records`, writes
    /// `confirm.json`, and solves its chains into `confirm.jsonl` (resumed as the array is:
    /// an ok record with the same input hash is kept under [`RunMode::Resume`]).
    fn confirm(
        &self,
        design: &Design,
        dir: &Path,
        records: &BTreeMap<String, JobRecord>,
    ) -> Result<ConfirmSummary, DesignError> {
        let plan = plan_confirmation(design, records);
        plan.write(dir)?;
        let existing = ResultsStore::read_journal_records(dir, CONFIRM_JOURNAL)?;
        let store = ResultsStore::open_journal(dir, CONFIRM_JOURNAL)?;
        let kept = |job: &PlannedJob| resumed(&existing, self.options.mode, job);
        let all = confirmation_chains(design, &plan);
        let chains: Vec<&Chain> = all.iter().collect();
        let total = chains.iter().map(|c| c.jobs.len()).sum();
        let skipped = count_kept(&chains, &kept);
        self.progress.start(total, skipped);
        let threads = self.options.threads.max(1);
        let (records, _store) =
            execute(&chains, self.solver, store, threads, self.progress, &kept)?;
        Ok(ConfirmSummary {
            counts: job_counts(&records, total, skipped),
            plan,
            records,
        })
    }
}

/// The record a local run keeps for `job` instead of solving it: under [`RunMode::Resume`],
/// an ok one with the same input hash.
fn resumed(existing: &ExistingRecords, mode: RunMode, job: &PlannedJob) -> Option<JobRecord> {
    existing
        .latest
        .get(&job.input.job_id)
        .filter(|r| {
            mode == RunMode::Resume && r.status == JobStatus::Ok && r.input_hash == job.input_hash
        })
        .cloned()
}

/// The counts of a finished set of jobs: `records` holds the latest record of each.
fn job_counts(records: &BTreeMap<String, JobRecord>, total: usize, skipped: usize) -> JobCounts {
    let failed = records
        .values()
        .filter(|r| r.status == JobStatus::Failed)
        .count();
    JobCounts {
        total,
        ok: total - failed,
        failed,
        skipped,
        missing: 0,
    }
}

/// Runs every job of `design`, storing results in `results_dir`: [`LocalPool`] on
/// [`Work::new`].
pub fn run(
    design: &Design,
    solver: &dyn JobSolver,
    results_dir: &Path,
    options: &RunOptions,
    progress: &dyn Progress,
) -> Result<RunSummary, DesignError> {
    LocalPool {
        solver,
        options,
        progress,
    }
    .schedule(&Work::new(design, results_dir))
}

/// How one array task runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TaskOptions {
    /// The array task id (`$SLURM_ARRAY_TASK_ID`).
    pub task: usize,
    /// Worker threads (≥ 1).
    pub threads: usize,
    /// The running build; must be the plan's ([`crate::ArrayPlan::code`]).
    pub code: String,
}

/// The outcome of one array task.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSummary {
    /// Jobs of the task: total, ok (run now or kept), failed now, skipped (already in the
    /// shard with the same input hash, design and build).
    pub counts: JobCounts,
    /// The latest record of every job of the task, by job id.
    pub records: BTreeMap<String, JobRecord>,
    /// The shard's torn last line found at the start, 1-based (a task killed mid-write).
    pub torn_last_line: Option<usize>,
    /// Other unreadable lines of the shard, 1-based (left in place, ignored).
    pub unreadable_lines: Vec<usize>,
}

/// Solves the jobs of array task `options.task` of `plan` into its shard,
/// `dir/shards/task-<id>.jsonl`, flushed per job. The design (validated again on the node,
/// solver settings resolved) and the build must be those the array was submitted with, and
/// every job's input hash the planned one; otherwise nothing is solved. Jobs already ok in the
/// shard, written for the same design by the same build with the same input hash, are skipped:
/// a requeued or re-run task goes on where it stopped.
pub fn run_task(
    design: &Design,
    solver: &dyn JobSolver,
    dir: &Path,
    array: &ArrayPlan,
    options: &TaskOptions,
    progress: &dyn Progress,
) -> Result<TaskSummary, DesignError> {
    let plan_path = ArrayPlan::path(dir);
    array.check(dir, design, &options.code)?;
    let task = array
        .tasks
        .get(options.task)
        .ok_or(DesignError::TaskOutOfRange {
            path: plan_path.clone(),
            task: options.task,
            tasks: array.tasks.len(),
        })?;
    let planned: BTreeMap<&str, &str> = task
        .jobs
        .iter()
        .map(|j| (j.job_id.as_str(), j.input_hash.as_str()))
        .collect();
    let all = plan(design);
    let chains: Vec<&Chain> = all
        .iter()
        .filter(|c| {
            c.jobs
                .iter()
                .any(|j| planned.contains_key(j.input.job_id.as_str()))
        })
        .collect();
    // Every job of the task's chains must be planned in it with the same input hash, and every
    // planned job must still exist: otherwise the design's inputs changed since submission.
    let jobs: BTreeMap<&str, &str> = chains
        .iter()
        .flat_map(|c| &c.jobs)
        .map(|j| (j.input.job_id.as_str(), j.input_hash.as_str()))
        .collect();
    let changed = jobs
        .iter()
        .map(|(&id, &now)| (id, planned.get(id).copied().unwrap_or("(none)"), now))
        .chain(
            planned
                .iter()
                .filter(|(id, _)| !jobs.contains_key(*id))
                .map(|(&id, &then)| (id, then, "(none: no such job in the design now)")),
        )
        .find(|(_, then, now)| then != now);
    if let Some((id, then, now)) = changed {
        return Err(DesignError::InputChanged {
            path: plan_path,
            job_id: id.to_string(),
            planned: then.to_string(),
            found: now.to_string(),
        });
    }

    let shard = read_shard(&shard_path(dir, options.task))?;
    let mut done: BTreeMap<String, JobRecord> = BTreeMap::new();
    for r in &shard.records {
        let ours = r.header.as_ref().is_some_and(|h| {
            h.design_hash == array.design_hash && h.code == array.code && h.task == options.task
        });
        if ours && planned.get(r.record.job_id.as_str()) == Some(&r.record.input_hash.as_str()) {
            done.insert(r.record.job_id.clone(), r.record.clone());
        }
    }
    let kept = |job: &PlannedJob| {
        done.get(&job.input.job_id)
            .filter(|r| r.status == JobStatus::Ok)
            .cloned()
    };
    let header = ShardHeader {
        design: design.name.clone(),
        design_hash: array.design_hash.clone(),
        code: array.code.clone(),
        task: options.task,
        started_at: now(),
    };
    let total = planned.len();
    let skipped = count_kept(&chains, &kept);
    progress.start(total, skipped);
    let store = ResultsStore::open_shard(dir, &header)?;
    let (records, _store) = execute(
        &chains,
        solver,
        store,
        options.threads.max(1),
        progress,
        &kept,
    )?;
    let counts = job_counts(&records, total, skipped);
    progress.finish(&counts);
    Ok(TaskSummary {
        counts,
        records,
        torn_last_line: shard.torn_last_line,
        unreadable_lines: shard.unreadable_lines,
    })
}

/// Jobs of `chains` that `kept` keeps.
fn count_kept(
    chains: &[&Chain],
    kept: &(dyn Fn(&PlannedJob) -> Option<JobRecord> + Sync),
) -> usize {
    chains
        .iter()
        .flat_map(|c| &c.jobs)
        .filter(|j| kept(j).is_some())
        .count()
}

/// Solves `chains` on a pool of `threads` threads, one chain per task in analysis order (the
/// nonlinear job gets the linear result), except the jobs `kept` returns a record for; every
/// finished job goes to `store` at once. Returns the latest record of every job.
fn execute(
    chains: &[&Chain],
    solver: &dyn JobSolver,
    store: ResultsStore,
    threads: usize,
    progress: &dyn Progress,
    kept: &(dyn Fn(&PlannedJob) -> Option<JobRecord> + Sync),
) -> Result<(BTreeMap<String, JobRecord>, ResultsStore), DesignError> {
    let detail_dir = store.detail_dir();
    let store = Mutex::new(store);
    let records = Mutex::new(BTreeMap::new());
    let store_error = Mutex::new(None::<DesignError>);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("{WORKER_THREAD_PREFIX}{i}"))
        .build()
        .map_err(|source| DesignError::ThreadPool { threads, source })?;
    pool.install(|| {
        if chains
            .iter()
            .any(|c| c.jobs.iter().any(|j| kept(j).is_none()))
        {
            // A panic here is the jobs' to report (each job catches its own).
            let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| solver.warm_up()));
        }
        // One task per chain: rayon's default splitting hands each worker runs of
        // several chains, which it works through in order while the other worker,
        // once out of work, cannot take them (measured on the L49 run: 12 s at the end
        // of the array with one worker idle).
        chains.par_iter().with_max_len(1).for_each(|chain| {
            let mut linear: Option<LinearRecord> = None;
            for job in &chain.jobs {
                // A results file could not be written (a full disk, an I/O error): the run
                // stops here, solving nothing more that it could not keep (issue 43); the jobs
                // left are what `--resume` solves once the fault is cleared.
                if lock(&store_error).is_some() {
                    return;
                }
                let record = match kept(job) {
                    Some(record) => record,
                    None => {
                        let record = run_one(
                            solver,
                            job,
                            linear.as_ref(),
                            (&detail_dir, &store),
                            &store_error,
                        );
                        progress.job_done(&record);
                        record
                    }
                };
                if record.analysis == Analysis::Linear {
                    linear = match (&record.status, &record.result) {
                        (JobStatus::Ok, Some(JobResult::Linear(r))) => Some(r.clone()),
                        _ => None,
                    };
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
    Ok((records, store))
}

/// Solves one job, catching a panic, and stores its record.
fn run_one(
    solver: &dyn JobSolver,
    job: &PlannedJob,
    linear: Option<&LinearRecord>,
    (detail_dir, store): (&Path, &Mutex<ResultsStore>),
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
            Err(JobFailure::new(
                FailureKind::Panic,
                format!("solver panicked: {}", panic_message(payload.as_ref())),
            ))
        })
        .and_then(|out| check_result(out, job.input.analysis));
    let wall_time_s = clock.elapsed().as_secs_f64();
    let meta = JobMeta {
        job_id: job.input.job_id.clone(),
        case: job.input.case,
        situation: job.input.situation.name.clone(),
        analysis: job.input.analysis,
        levels: job.input.levels.clone(),
        values: job.input.parameters.clone(),
        input_hash: job.input_hash.clone(),
    };
    let (record, detail) = JobRecord::finished(meta, outcome, wall_time_s, now());
    // The detail file outside the journal's lock (an fsync: the other workers go on), then
    // the journal line under it.
    let written = match &detail {
        Some(d) => write_detail(detail_dir, &record.job_id, d),
        None => Ok(()),
    };
    if let Err(e) = written.and_then(|()| lock(store).append_record(&record)) {
        lock(store_error).get_or_insert(e);
    }
    record
}

/// The result contract of docs/results-format.md: the result belongs to the job's analysis,
/// and a critical outcome has a finite speed while a stable-to-limit one has none.
fn check_result(out: JobOutput, analysis: Analysis) -> Result<JobOutput, JobFailure> {
    let broken = |why: String| {
        JobFailure::new(
            FailureKind::Panic,
            format!("solver broke the results contract: {why}"),
        )
    };
    if out.result.analysis() != analysis {
        return Err(broken(format!(
            "a {} result for a {} job",
            out.result.analysis().as_str(),
            analysis.as_str()
        )));
    }
    out.result.check().map_err(broken)?;
    Ok(out)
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
