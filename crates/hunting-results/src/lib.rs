//! The results contract of `hunting`: what a run writes to `results/<design>/` and what the
//! report reads back (`docs/results-format.md`). One set of serde types, used by the runner
//! (`hunting-design`), the CLI (which converts the dynamics crate's SI results into them, in
//! km/h and mm) and the report (`hunting-report`, which never calls the solver).
//!
//! ```
//! use hunting_results::{Analysis, JobRecord, JobResult, JobStatus, LinearOutcome, LinearRecord};
//! let record = JobRecord::ok(
//!     "c01-A-linear", 1, "A", Analysis::Linear,
//!     JobResult::Linear(LinearRecord::critical(512.3, 1500.0)),
//! );
//! let line = serde_json::to_string(&record)?;
//! let back = JobRecord::from_line(&line).unwrap();
//! assert_eq!(back.status, JobStatus::Ok);
//! assert_eq!(back.response().speed_kmh(), Some(512.3));
//! # let _ = LinearOutcome::Critical;
//! # Ok::<(), serde_json::Error>(())
//! ```
//!
//! Every record and manifest carries `format_version` ([`FORMAT_VERSION`]); a reader meeting
//! a newer one refuses it with [`ResultsError::NewerFormat`], one meeting an older one reads it
//! (the fields kept their names) and says so ([`Journal::older_format`]).

pub use approval::{
    Approval, TEST_SPEED_FACTOR, TSI_CONICITY_SOURCE, TSI_MAX_DESIGN_CONICITY_FROM_MEMORY,
    max_design_conicity,
};
pub use assessment::{AssessedQuantity, AssessedRun, AssessmentOutcome, AssessmentRecord};
pub use confirm::{
    CONFIRM_CASE, CONFIRM_JOURNAL, CONFIRM_PLAN, ConfirmPlan, ConfirmSkipped, ConfirmTarget, Goal,
    Prediction, SIGNAL_NOISE, SignalNoiseTarget, additive_prediction, confirm_job_id,
    larger_is_better, level_means,
};
pub use detail::{
    Attractor, AttractorKind, BifurcationPoint, BranchState, CycleBranch, CycleForcesRecord,
    Detail, LinearDetail, MaxRealPart, NonlinearDetail, RootLocus, ShootingOrbit, read_json,
};
pub use equilibrium::{
    EquilibriumRecord, JumpContact, UNLOADING_LIMIT, UNLOADING_LIMIT_SOURCE, WheelsetEquilibrium,
};
pub use error::ResultsError;
pub use journal::{Journal, read_journal};
pub use linear::{KinematicCheck, LinearOutcome, LinearRecord};
pub use manifest::{JobCounts, Manifest};
pub use nonlinear::{
    AdoptedBranch, BranchOutcome, CheckRun, CrossCheckRecord, CycleSafety, DerailmentRecord,
    DescentRecord, FoldBoundsRecord, NonlinearMethod, NonlinearOutcome, NonlinearRecord,
    SearchBranch, SearchSummary, ShootingCandidateRecord, ShootingSummary,
};
pub use record::{
    Analysis, FailureKind, JobFailure, JobMeta, JobOutput, JobRecord, JobResult, JobStatus,
    LineError, Response,
};
pub use resolved::{ArraySpec, Case, Factor, RESOLVED_DESIGN, ResolvedDesign, Sampling, Situation};
pub use resolved::{MAX_CROSSWIND, crosswind_problem};
pub use table::{ASSESSMENT_RATIO_COLUMNS, TableLayout, results_table, speed_column};
pub use write::{
    write_columns_csv_atomic, write_frame_atomic, write_json_atomic, write_table_atomic,
    write_text_atomic,
};

pub mod approval;
pub mod assessment;
pub mod confirm;
pub mod detail;
pub mod equilibrium;
mod error;
mod journal;
pub mod linear;
mod manifest;
pub mod nonlinear;
mod record;
pub mod resolved;
mod table;
mod version;
mod write;

pub use version::{FORMAT_VERSION, check_version};
