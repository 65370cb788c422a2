//! A design's jobs split into the tasks of a job array: [`ArrayPlan`] (written to
//! `slurm/plan.json` when the array is submitted), the chunking rule, and the design hash that
//! tasks and `collect` check shards against. Nothing here knows which batch system runs the
//! tasks; the CLI's Slurm module writes the batch script and submits it.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::design::Design;
use crate::error::DesignError;
use crate::job::{Chain, canonical_hash};
use hunting_results::write_json_atomic;

/// The folder of a results directory that holds the array's plan and batch script.
pub const ARRAY_DIR: &str = "slurm";

/// Default jobs per array task. Chosen from measured job times on the built-in car (results of
/// `designs/l49.json`: a linear job 0.16 s, a nonlinear one 7.3 s on average and 22 s at most on
/// one thread): 100 jobs of a linear + nonlinear design are about 6 CPU-minutes, so a task on
/// 2 CPUs runs for minutes, long next to what Slurm spends to schedule and start it (seconds) and
/// to the task's own start (validating the design, a 0.5 s contact table, hashing the binary).
/// A study of 10 000 jobs then is an array of 100 tasks, a tenth of Slurm's default
/// `MaxArraySize` (1001). Smaller chunks buy nothing on a re-run: a task flushes every job to its
/// shard and a re-run skips what is there, so a cancelled task loses at most its running jobs.
pub const DEFAULT_CHUNK: usize = 100;

/// Slurm's default `MaxArraySize` is 1001, so array task ids 0 to 1000; a larger array is
/// refused by a default-configured controller (`slurm.conf(5)`).
pub const DEFAULT_MAX_ARRAY_SIZE: usize = 1001;

/// One planned job as the plan records it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlannedRef {
    /// e.g. `c01-A-linear`.
    pub job_id: String,
    /// Its input hash at submission ([`crate::input_hash`]).
    pub input_hash: String,
}

/// The jobs of one array task, in plan order.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TaskJobs {
    /// The array task id, 0-based (`$SLURM_ARRAY_TASK_ID`).
    pub task: usize,
    /// Its jobs.
    pub jobs: Vec<PlannedRef>,
}

/// `slurm/plan.json`: which jobs each array task solves, for which design and which build.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ArrayPlan {
    /// Program name.
    pub program: String,
    /// Program version.
    pub version: String,
    /// The build that submitted the array; tasks refuse to run with another, and `collect`
    /// refuses shard records written by another (a hash of the executable, from the CLI).
    pub code: String,
    /// The design's name.
    pub design: String,
    /// [`design_hash`] of the validated design with its resolved solver settings.
    pub design_hash: String,
    /// Jobs per task asked for (`--chunk`).
    pub chunk: usize,
    /// Worker threads per task (`--cpus-per-task`).
    pub threads: usize,
    /// RFC 3339 time of submission.
    pub submitted_at: String,
    /// Jobs in the design.
    pub total_jobs: usize,
    /// The tasks; `tasks[i].task == i`.
    pub tasks: Vec<TaskJobs>,
}

/// What identifies a design's results in a job array: the resolved design (factors, cases,
/// fixed parameters, situations, analyses, resolved solver settings, name and title) without the
/// thread count, which changes no result.
pub fn design_hash(design: &Design) -> String {
    let mut value = design.resolved_json();
    if let Value::Object(map) = &mut value {
        map.remove("threads");
    }
    canonical_hash(&value)
}

/// Splits chains into tasks of at most `chunk` jobs each, in plan order. A chain (the analyses
/// of one case and situation: the nonlinear job needs the linear result) is never split, so a
/// task holds at least one chain even when the chain is longer than `chunk`. Returns the chain
/// indices of each task.
pub fn chunk_chains(chains: &[Chain], chunk: usize) -> Vec<Vec<usize>> {
    let chunk = chunk.max(1);
    let mut tasks: Vec<Vec<usize>> = Vec::new();
    let mut jobs_in_last = 0;
    for (i, chain) in chains.iter().enumerate() {
        let n = chain.jobs.len();
        match tasks.last_mut() {
            Some(last) if jobs_in_last + n <= chunk => {
                last.push(i);
                jobs_in_last += n;
            }
            _ => {
                tasks.push(vec![i]);
                jobs_in_last = n;
            }
        }
    }
    tasks
}

/// How a plan is made.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArrayOptions {
    /// Jobs per task (≥ 1).
    pub chunk: usize,
    /// Worker threads per task.
    pub threads: usize,
    /// Program name.
    pub program: String,
    /// Program version.
    pub version: String,
    /// The build, see [`ArrayPlan::code`].
    pub code: String,
}

impl ArrayPlan {
    /// Plans the array of `design` whose jobs are `chains` ([`crate::plan`]).
    pub fn new(design: &Design, chains: &[Chain], options: &ArrayOptions) -> Self {
        let tasks = chunk_chains(chains, options.chunk)
            .into_iter()
            .enumerate()
            .map(|(task, members)| TaskJobs {
                task,
                jobs: members
                    .into_iter()
                    .flat_map(|c| &chains[c].jobs)
                    .map(|j| PlannedRef {
                        job_id: j.input.job_id.clone(),
                        input_hash: j.input_hash.clone(),
                    })
                    .collect(),
            })
            .collect();
        Self {
            program: options.program.clone(),
            version: options.version.clone(),
            code: options.code.clone(),
            design: design.name.clone(),
            design_hash: design_hash(design),
            chunk: options.chunk.max(1),
            threads: options.threads,
            submitted_at: crate::store::now(),
            total_jobs: chains.iter().map(|c| c.jobs.len()).sum(),
            tasks,
        }
    }

    /// `dir/slurm/plan.json`.
    pub fn path(dir: &Path) -> PathBuf {
        dir.join(ARRAY_DIR).join("plan.json")
    }

    /// Writes `dir/slurm/plan.json` (replacing an earlier submission's).
    pub fn write(&self, dir: &Path) -> Result<(), DesignError> {
        let path = Self::path(dir);
        let parent = dir.join(ARRAY_DIR);
        std::fs::create_dir_all(&parent).map_err(|source| DesignError::Write {
            path: parent,
            source,
        })?;
        let value = serde_json::to_value(self).map_err(|source| DesignError::Serialise {
            path: path.clone(),
            what: "the array plan".into(),
            source,
        })?;
        Ok(write_json_atomic(&path, &value)?)
    }

    /// Reads `dir/slurm/plan.json`.
    pub fn read(dir: &Path) -> Result<Self, DesignError> {
        let path = Self::path(dir);
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(DesignError::NotAnArray { path });
            }
            Err(source) => return Err(DesignError::Read { path, source }),
        };
        let plan: Self = serde_json::from_str(&text).map_err(|e| DesignError::Json {
            file: path.clone(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        if plan.tasks.iter().enumerate().any(|(i, t)| t.task != i) {
            return Err(DesignError::Json {
                file: path,
                line: 0,
                column: 0,
                message: "`tasks` must list task 0, 1, 2, … in order".into(),
            });
        }
        Ok(plan)
    }

    /// The array task that solves `job_id`.
    pub fn task_of(&self, job_id: &str) -> Option<usize> {
        self.tasks
            .iter()
            .find(|t| t.jobs.iter().any(|j| j.job_id == job_id))
            .map(|t| t.task)
    }

    /// Checks that `design` (validated now, solver settings resolved) and the running build
    /// `code` are what the array was submitted with.
    pub fn check(&self, dir: &Path, design: &Design, code: &str) -> Result<(), DesignError> {
        let path = Self::path(dir);
        let found = design_hash(design);
        if found != self.design_hash {
            return Err(DesignError::PlanMismatch {
                path,
                what: "design (its factors, cases, situations, analyses or solver settings, the vehicle file included)",
                planned: self.design_hash.clone(),
                found,
            });
        }
        if code != self.code {
            return Err(DesignError::PlanMismatch {
                path,
                what: "build of the program",
                planned: self.code.clone(),
                found: code.to_string(),
            });
        }
        Ok(())
    }
}

/// Array task ids as Slurm's `--array` writes them: ascending, runs of consecutive ids as
/// ranges, e.g. `0-3,7,9-10`.
pub fn array_ranges(ids: &[usize]) -> String {
    let mut ids = ids.to_vec();
    ids.sort_unstable();
    ids.dedup();
    let mut parts = Vec::new();
    let mut i = 0;
    while i < ids.len() {
        let start = ids[i];
        let mut end = start;
        while i + 1 < ids.len() && ids[i + 1] == end + 1 {
            i += 1;
            end = ids[i];
        }
        parts.push(if end == start {
            start.to_string()
        } else {
            format!("{start}-{end}")
        });
        i += 1;
    }
    parts.join(",")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Situation;
    use crate::job::{JobInput, PlannedJob};
    use hunting_results::Analysis;

    fn chain(case: usize, n: usize) -> Chain {
        let jobs = (0..n)
            .map(|a| PlannedJob {
                input: JobInput {
                    job_id: format!("c{case}-A-{a}"),
                    case,
                    levels: vec![1],
                    situation: Situation {
                        name: "A".into(),
                        label: "A".into(),
                        crosswind_ms: None,
                    },
                    analysis: if a == 0 {
                        Analysis::Linear
                    } else {
                        Analysis::Nonlinear
                    },
                    parameters: Default::default(),
                    solver: Value::Null,
                },
                input_hash: format!("h{case}{a}"),
            })
            .collect();
        Chain { jobs }
    }

    #[test]
    fn chunks_hold_whole_chains_and_at_most_chunk_jobs() {
        let one: Vec<Chain> = (1..=7).map(|c| chain(c, 1)).collect();
        assert_eq!(
            chunk_chains(&one, 3),
            vec![vec![0, 1, 2], vec![3, 4, 5], vec![6]]
        );
        let two: Vec<Chain> = (1..=5).map(|c| chain(c, 2)).collect();
        // 3 jobs per task with chains of 2: one chain (2 jobs) per task.
        assert_eq!(chunk_chains(&two, 3).len(), 5);
        assert_eq!(chunk_chains(&two, 4), vec![vec![0, 1], vec![2, 3], vec![4]]);
        // A chunk smaller than a chain still takes the whole chain.
        assert_eq!(chunk_chains(&two, 1).len(), 5);
        assert_eq!(chunk_chains(&two, 0).len(), 5);
        let every: Vec<usize> = chunk_chains(&two, 4).into_iter().flatten().collect();
        assert_eq!(every, (0..5).collect::<Vec<_>>());
    }

    #[test]
    fn ranges_are_written_as_slurm_reads_them() {
        assert_eq!(array_ranges(&[]), "");
        assert_eq!(array_ranges(&[5]), "5");
        assert_eq!(array_ranges(&[9, 0, 1, 2, 3, 7, 10, 3]), "0-3,7,9-10");
    }
}
