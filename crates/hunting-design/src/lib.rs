//! Orthogonal arrays, JSON design specs, job planning, the parallel scheduler and the results
//! store of the `hunting` tool.
//!
//! A design file ([`DesignSpec`], `docs/design-format.md`) is validated into a [`Design`]
//! against a [`ParameterCatalog`] supplied by the caller; [`run`] plans its jobs
//! (case × situation × analysis), solves them on a rayon pool through a [`JobSolver`], and
//! stores them in a results directory (`docs/results-format.md`). A design's cases come from
//! an orthogonal array or, with a `sampling` block, from a sample ([`Scheme`]: Saltelli's Sobol'
//! scheme, a Latin hypercube, a full factorial; the math in `hunting-sensitivity`).
//!
//! ```
//! use hunting_design::orthogonal_array;
//!
//! let l49 = orthogonal_array::standard("L49").unwrap();
//! assert_eq!((l49.runs(), l49.columns()), (49, 8));
//! // Case 2 of the seed's Table 2: levels 1 2 3 4 5 6 7 2 (0-based here).
//! assert_eq!(l49.rows()[1], vec![0, 1, 2, 3, 4, 5, 6, 1]);
//! ```
//!
//! The same jobs can instead run as the tasks of a job array: [`ArrayPlan`] splits them into
//! chunks, each task solves its chunk with [`run_task`] into its own shard
//! (`shards/task-<id>.jsonl`), and [`collect`] merges the shards into what a local run writes.
//! [`Scheduler`] is the seam: [`LocalPool`] here, the Slurm array in the CLI.
//!
//! This crate never touches the terminal, does not depend on the dynamics crate and knows no
//! batch system.

pub use array::{
    ARRAY_DIR, ArrayOptions, ArrayPlan, DEFAULT_CHUNK, DEFAULT_MAX_ARRAY_SIZE, PlannedRef,
    TaskJobs, array_ranges, chunk_chains, design_hash,
};
pub use catalog::{ParameterCatalog, ParameterMeta, nearest_names};
pub use collect::{Collected, Refusal, ShardReport, Unfinished, collect, finished_jobs};
pub use confirm::{confirmation_chains, plan_confirmation};
pub use design::{Case, DEFAULT_THREADS, Design, Factor, Situation, SolverSettings};
pub use error::DesignError;
pub use galois::GaloisField;
pub use hunting_results::{
    Analysis, ConfirmPlan, Goal, JobCounts, JobFailure, JobOutput, JobRecord, JobStatus, Manifest,
};
pub use hunting_sensitivity::{Range, SaltelliLayout};
pub use job::{Chain, JobInput, JobSolver, PlannedJob, canonical_hash, input_hash, plan};
pub use lock::{DirLock, LOCK_FILE, lock_results_dir};
pub use orthogonal_array::{OrthogonalArray, STANDARD_ARRAYS};
pub use scheduler::{
    ConfirmSummary, LocalPool, NoProgress, Progress, RunOptions, RunSummary, Scheduler,
    TaskOptions, TaskSummary, WORKER_THREAD_PREFIX, Work, run, run_task,
};
pub use scheme::{MAX_CASES, Scheme};
pub use shard::{
    SHARDS_DIR, ShardContents, ShardHeader, ShardRecord, read_shard, shard_path, shard_tasks,
};
pub use spec::{DesignSpec, FactorSpec, SamplingMethod, SamplingSpec, SituationSpec};
pub use store::{
    ExistingRecords, PREVIOUS_DIR, ResultsStore, RunMode, now, prepare_results_dir, results_table,
    table_layout,
};

mod array;
mod catalog;
mod collect;
mod confirm;
mod design;
mod error;
pub mod galois;
mod job;
mod lock;
pub mod orthogonal_array;
mod scheduler;
mod scheme;
mod shard;
mod spec;
mod store;
