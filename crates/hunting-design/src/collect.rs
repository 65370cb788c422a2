//! Gathers the shards of a job array into a results directory: `jobs.jsonl`, `table.csv` /
//! `table.parquet` and `manifest.json`, as a local run of the same design writes them. Only
//! records written for the submitted design by the submitting build, with the planned input
//! hash, are taken; the rest are refused and reported. Collecting again gives the same files,
//! and collecting while tasks still run gives the partial results, counted as such.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::array::ArrayPlan;
use crate::design::Design;
use crate::error::DesignError;
use crate::shard::{ShardRecord, read_shard, shard_path, shard_tasks};
use crate::store::{write_manifest, write_table};
use hunting_results::{FORMAT_VERSION, JobCounts, JobRecord, JobStatus, Manifest};

/// Why a shard record was not collected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Refusal {
    /// It follows no shard header.
    NoHeader,
    /// Written for another design (the header's design hash is not the plan's).
    OtherDesign,
    /// Written by another build of the program (the header's code is not the plan's).
    OtherBuild,
    /// A job the plan does not have, or the same job id with another input hash.
    OtherInputs,
}

impl Refusal {
    /// A phrase for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Self::NoHeader => "no shard header before them",
            Self::OtherDesign => "written for a different design (design hash)",
            Self::OtherBuild => "written by a different build of the program (code hash)",
            Self::OtherInputs => "input hashes that are not this design's",
        }
    }
}

/// What was found in one shard.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShardReport {
    /// The shard file.
    pub path: PathBuf,
    /// The task id in its name.
    pub task: usize,
    /// Records collected.
    pub accepted: usize,
    /// Records refused, by reason.
    pub refused: BTreeMap<Refusal, usize>,
    /// The design and code hashes of the refused records' headers (for the message).
    pub refused_hashes: BTreeSet<(String, String)>,
    /// A torn (unterminated, unreadable) last line, 1-based: a task killed while writing it.
    pub torn_last_line: Option<usize>,
    /// Other unreadable lines, 1-based.
    pub unreadable_lines: Vec<usize>,
}

/// A job with no ok record, and the task that solves it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unfinished {
    /// The job id.
    pub job_id: String,
    /// Its array task.
    pub task: usize,
    /// The error of a failed job; `None` for a missing one.
    pub error: Option<String>,
}

/// The outcome of [`collect`].
#[derive(Debug, Clone, PartialEq)]
pub struct Collected {
    /// total, ok, failed, missing (skipped is 0: the tasks' skips are their own business).
    pub counts: JobCounts,
    /// The latest collected record of every job that has one, by job id.
    pub records: BTreeMap<String, JobRecord>,
    /// Jobs whose latest record failed.
    pub failed: Vec<Unfinished>,
    /// Jobs with no record.
    pub missing: Vec<Unfinished>,
    /// Every shard read, ascending by task.
    pub shards: Vec<ShardReport>,
    /// Where an earlier `jobs.jsonl` that held lines this collection does not was moved.
    pub moved_jobs_jsonl: Option<PathBuf>,
}

impl Collected {
    /// The tasks to run again: those of failed and missing jobs, ascending.
    pub fn tasks_to_rerun(&self) -> Vec<usize> {
        let tasks: BTreeSet<usize> = self
            .failed
            .iter()
            .chain(&self.missing)
            .map(|u| u.task)
            .collect();
        tasks.into_iter().collect()
    }
}

/// Merges the shards of `dir` (a results directory submitted as the array `plan` of `design`)
/// into `dir/jobs.jsonl`, `dir/table.csv`, `dir/table.parquet` and `dir/manifest.json`
/// (`design.resolved.json`, `vehicle.json` and the detail files are there from the submission
/// and the tasks).
///
/// `jobs.jsonl` gets every collected record, verbatim, ordered by the time it finished, as a
/// local run appends them; a job solved twice (a failed job re-run) keeps both, the later one
/// superseding. It is replaced whole (written beside it and renamed); if the old one held lines
/// the new one does not (a local run into the same directory, or shards of an earlier
/// submission), it is first moved to `jobs.jsonl.before-collect-<time>`, never lost. The table
/// has one row per case × situation, in design order, like a local run's; jobs with no record
/// are `missing` there.
pub fn collect(design: &Design, dir: &Path, plan: &ArrayPlan) -> Result<Collected, DesignError> {
    let planned = planned_jobs(plan);

    let mut accepted: Vec<ShardRecord> = Vec::new();
    let mut shards = Vec::new();
    for task in shard_tasks(dir)? {
        let path = shard_path(dir, task);
        let contents = read_shard(&path)?;
        let mut report = ShardReport {
            path,
            task,
            accepted: 0,
            refused: BTreeMap::new(),
            refused_hashes: BTreeSet::new(),
            torn_last_line: contents.torn_last_line,
            unreadable_lines: contents.unreadable_lines,
        };
        for r in contents.records {
            match refusal(plan, &planned, &r) {
                None => {
                    report.accepted += 1;
                    accepted.push(r);
                }
                Some(why) => {
                    *report.refused.entry(why).or_default() += 1;
                    if let Some(h) = &r.header {
                        report
                            .refused_hashes
                            .insert((h.design_hash.clone(), h.code.clone()));
                    }
                }
            }
        }
        shards.push(report);
    }

    // Finishing order, as a local run appends; ties (same millisecond) by shard and line.
    accepted.sort_by(|a, b| a.record.finished_at.cmp(&b.record.finished_at));
    let mut records: BTreeMap<String, JobRecord> = BTreeMap::new();
    for r in &accepted {
        records.insert(r.record.job_id.clone(), r.record.clone());
    }
    let moved_jobs_jsonl = write_jobs_jsonl(dir, &accepted)?;

    let mut failed = Vec::new();
    let mut missing = Vec::new();
    for t in &plan.tasks {
        for j in &t.jobs {
            match records.get(&j.job_id) {
                Some(r) if r.status == JobStatus::Ok => {}
                Some(r) => failed.push(Unfinished {
                    job_id: j.job_id.clone(),
                    task: t.task,
                    error: r.error.clone(),
                }),
                None => missing.push(Unfinished {
                    job_id: j.job_id.clone(),
                    task: t.task,
                    error: None,
                }),
            }
        }
    }
    let ok = plan.total_jobs - failed.len() - missing.len();
    let counts = JobCounts {
        total: plan.total_jobs,
        ok,
        failed: failed.len(),
        skipped: 0,
        missing: missing.len(),
    };
    write_table(dir, design, &records)?;
    let finished_at = records
        .values()
        .map(|r| r.finished_at.clone())
        .max()
        .unwrap_or_else(|| plan.submitted_at.clone());
    write_manifest(
        dir,
        &Manifest {
            format_version: FORMAT_VERSION,
            program: plan.program.clone(),
            version: plan.version.clone(),
            design: design.name.clone(),
            started_at: plan.submitted_at.clone(),
            finished_at,
            threads: plan.threads,
            jobs: counts,
            // A job array runs no confirmation; `hunting run --resume --confirm` after
            // collecting does, locally.
            confirm: None,
        },
    )?;
    Ok(Collected {
        counts,
        records,
        failed,
        missing,
        shards,
        moved_jobs_jsonl,
    })
}

/// The planned jobs by id: (input hash, task).
type Planned<'a> = BTreeMap<&'a str, (&'a str, usize)>;

fn planned_jobs(plan: &ArrayPlan) -> Planned<'_> {
    plan.tasks
        .iter()
        .flat_map(|t| {
            t.jobs
                .iter()
                .map(move |j| (j.job_id.as_str(), (j.input_hash.as_str(), t.task)))
        })
        .collect()
}

/// Why `r` is not collected, if it is not.
fn refusal(plan: &ArrayPlan, planned: &Planned<'_>, r: &ShardRecord) -> Option<Refusal> {
    match &r.header {
        None => Some(Refusal::NoHeader),
        Some(h) if h.design_hash != plan.design_hash => Some(Refusal::OtherDesign),
        Some(h) if h.code != plan.code => Some(Refusal::OtherBuild),
        Some(_) => match planned.get(r.record.job_id.as_str()) {
            Some((hash, _)) if *hash == r.record.input_hash => None,
            _ => Some(Refusal::OtherInputs),
        },
    }
}

/// How many planned jobs have a record that [`collect`] would take (ok or failed), without
/// writing anything: the progress of a running array.
pub fn finished_jobs(dir: &Path, plan: &ArrayPlan) -> Result<usize, DesignError> {
    let planned = planned_jobs(plan);
    let mut done = BTreeSet::new();
    for task in shard_tasks(dir)? {
        for r in read_shard(&shard_path(dir, task))?.records {
            if refusal(plan, &planned, &r).is_none() {
                done.insert(r.record.job_id);
            }
        }
    }
    Ok(done.len())
}

/// Replaces `dir/jobs.jsonl` with `records`' lines; moves the old file aside first when it
/// holds a line the new one does not. Returns where it was moved.
fn write_jobs_jsonl(dir: &Path, records: &[ShardRecord]) -> Result<Option<PathBuf>, DesignError> {
    let path = dir.join("jobs.jsonl");
    let mut text = String::new();
    for r in records {
        text.push_str(&r.line);
        text.push('\n');
    }
    let old = match std::fs::read_to_string(&path) {
        Ok(old) => Some(old),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(source) => return Err(DesignError::Read { path, source }),
    };
    if old.as_deref() == Some(text.as_str()) {
        return Ok(None);
    }
    let mut moved = None;
    if let Some(old) = &old {
        let new_lines: BTreeSet<&str> = text.lines().collect();
        let lost = old
            .lines()
            .any(|l| !l.trim().is_empty() && !new_lines.contains(l));
        if lost {
            let stamp = chrono::Utc::now().format("%Y%m%dT%H%M%S%.3fZ");
            let aside = dir.join(format!("jobs.jsonl.before-collect-{stamp}"));
            std::fs::rename(&path, &aside).map_err(|source| DesignError::Write {
                path: aside.clone(),
                source,
            })?;
            moved = Some(aside);
        }
    }
    // The shared atomic writer (temporary file, sync, rename), as for every whole file.
    hunting_results::write_text_atomic(&path, &text)?;
    Ok(moved)
}
