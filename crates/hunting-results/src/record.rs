//! One line of `jobs.jsonl` (and of a job array's shard): [`JobRecord`], with the typed
//! result of its analysis; what a solver returns for a job ([`JobOutput`], [`JobFailure`]);
//! and what the report analyses of it ([`Response`]).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::ResultsError;
use crate::assessment::{AssessmentOutcome, AssessmentRecord};
use crate::detail::Detail;
use crate::linear::{LinearOutcome, LinearRecord};
use crate::nonlinear::{NonlinearOutcome, NonlinearRecord};
use crate::version::{FORMAT_VERSION, check_version, unversioned};

/// Which stability analysis a job runs. Ordered: linear before nonlinear.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Analysis {
    /// Eigenvalue (root-locus) critical speed.
    Linear,
    /// Bifurcation (limit-cycle) critical speed; may use the linear result.
    Nonlinear,
    /// The EN 14363-type assessment on irregular track at the settings' speeds.
    Assessment,
}

impl Analysis {
    /// Every analysis, in run order.
    pub const ALL: [Analysis; 3] = [Analysis::Linear, Analysis::Nonlinear, Analysis::Assessment];

    /// Whether the analysis answers a critical speed (linear, nonlinear), the response of the
    /// level means, range analysis, ANOVA and Sobol' indices; the on-track assessment answers
    /// a verdict and its ratios to the limits instead (the report tabulates those).
    pub fn is_critical_speed(self) -> bool {
        matches!(self, Self::Linear | Self::Nonlinear)
    }

    /// `linear`, `nonlinear` or `assessment`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::Nonlinear => "nonlinear",
            Self::Assessment => "assessment",
        }
    }
}

impl std::fmt::Display for Analysis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Whether a job succeeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JobStatus {
    /// The solver returned a result.
    Ok,
    /// The solver returned an error or panicked.
    Failed,
}

/// Why a job failed, by whose fault: what a reader can act on without parsing the message.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// The job's inputs are not a valid vehicle (a parameter out of range, for example).
    Input,
    /// The answer lies outside the speed range searched (unstable at its lowest speed, or a
    /// limit cycle that survives below it): widen the range.
    OutOfRange,
    /// A numerical method failed (Newton diverged, the step size collapsed, …).
    Solver,
    /// The solver panicked: a bug.
    Panic,
}

/// A failed job as it crosses the solver seam: what kind of failure, and the message with its
/// numbers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JobFailure {
    /// Whose fault.
    pub kind: FailureKind,
    /// The error, with its numbers.
    pub message: String,
}

impl JobFailure {
    /// A failure of `kind`.
    pub fn new(kind: FailureKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for JobFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// The result of an ok job: the record of its analysis.
// One value per job (a few hundred per run), built once and written: the 600-byte nonlinear
// variant costs nothing worth a `Box` at every construction and match.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum JobResult {
    /// A linear critical speed.
    Linear(LinearRecord),
    /// A nonlinear critical speed.
    Nonlinear(NonlinearRecord),
    /// An on-track assessment.
    Assessment(AssessmentRecord),
}

impl JobResult {
    /// The analysis this result belongs to.
    pub fn analysis(&self) -> Analysis {
        match self {
            JobResult::Linear(_) => Analysis::Linear,
            JobResult::Nonlinear(_) => Analysis::Nonlinear,
            JobResult::Assessment(_) => Analysis::Assessment,
        }
    }

    /// The critical speed, km/h (`None`: stable to the search limit); for an assessment the
    /// lowest speed assessed that is not stable.
    pub fn critical_speed_kmh(&self) -> Option<f64> {
        match self {
            JobResult::Linear(r) => r.critical_speed_kmh,
            JobResult::Nonlinear(r) => r.critical_speed_kmh,
            JobResult::Assessment(r) => r.limit_speed_kmh,
        }
    }

    /// `critical` or `stable_to_limit` (and `unresolved` for a nonlinear job); `stable` or
    /// `not_stable` for an assessment.
    pub fn outcome(&self) -> &'static str {
        match self {
            JobResult::Linear(r) => r.outcome.as_str(),
            JobResult::Nonlinear(r) => r.outcome.as_str(),
            JobResult::Assessment(r) => r.outcome.as_str(),
        }
    }

    /// Whether a crossing (a critical speed) was found.
    fn is_critical(&self) -> bool {
        match self {
            JobResult::Linear(r) => r.outcome == LinearOutcome::Critical,
            // An unresolved job carries the safe-side speed (`NonlinearOutcome::Unresolved`).
            JobResult::Nonlinear(r) => matches!(
                r.outcome,
                NonlinearOutcome::Critical | NonlinearOutcome::Unresolved
            ),
            JobResult::Assessment(r) => r.outcome == AssessmentOutcome::NotStable,
        }
    }

    /// The upper end of the search, km/h, when recorded.
    fn search_limit_kmh(&self) -> Option<f64> {
        match self {
            JobResult::Linear(r) => r.search_limit_kmh,
            JobResult::Nonlinear(r) => r.search_limit_kmh,
            JobResult::Assessment(r) => r.search_limit_kmh,
        }
    }

    /// The method that gave the speed: `shooting` or `path_following` for a nonlinear
    /// result, `None` for a linear one (always the eigenvalue scan).
    pub fn method(&self) -> Option<&'static str> {
        match self {
            JobResult::Linear(_) | JobResult::Assessment(_) => None,
            JobResult::Nonlinear(r) => r.method.map(|m| m.as_str()),
        }
    }

    /// The linear record, if this is one.
    pub fn as_linear(&self) -> Option<&LinearRecord> {
        match self {
            JobResult::Linear(r) => Some(r),
            _ => None,
        }
    }

    /// The nonlinear record, if this is one.
    pub fn as_nonlinear(&self) -> Option<&NonlinearRecord> {
        match self {
            JobResult::Nonlinear(r) => Some(r),
            _ => None,
        }
    }

    /// The assessment record, if this is one.
    pub fn as_assessment(&self) -> Option<&AssessmentRecord> {
        match self {
            JobResult::Assessment(r) => Some(r),
            _ => None,
        }
    }

    /// The contract every result keeps (docs/results-format.md): a critical outcome has a
    /// finite speed, a stable-to-limit one has none, and the record reads back as written (a
    /// NaN or infinity in a field that must hold a number is written as `null`, which the
    /// readers would refuse: the job is failed instead, with the reason).
    pub fn check(&self) -> Result<(), String> {
        match (self.is_critical(), self.critical_speed_kmh()) {
            (true, Some(v)) if v.is_finite() => {}
            (true, v) => {
                return Err(format!(
                    "outcome critical without a finite critical_speed_kmh (found {v:?})"
                ));
            }
            (false, None) => {}
            (false, Some(v)) => {
                return Err(format!(
                    "outcome stable_to_limit with a critical_speed_kmh ({v})"
                ));
            }
        }
        let written = serde_json::to_value(self).map_err(|e| format!("not writable: {e}"))?;
        let read_back = match self {
            JobResult::Linear(_) => serde_json::from_value::<LinearRecord>(written).map(|_| ()),
            JobResult::Nonlinear(_) => {
                serde_json::from_value::<NonlinearRecord>(written).map(|_| ())
            }
            JobResult::Assessment(_) => {
                serde_json::from_value::<AssessmentRecord>(written).map(|_| ())
            }
        };
        read_back.map_err(|e| {
            format!(
                "the {} record does not read back ({e}): a number that must be finite is not",
                self.analysis().as_str()
            )
        })
    }
}

impl Serialize for JobResult {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            JobResult::Linear(r) => r.serialize(s),
            JobResult::Nonlinear(r) => r.serialize(s),
            JobResult::Assessment(r) => r.serialize(s),
        }
    }
}

/// What a solver returns for a finished job.
#[derive(Debug, Clone, PartialEq)]
pub struct JobOutput {
    /// The result record.
    pub result: JobResult,
    /// Bulky data written to `detail/<job_id>.json`, if any.
    pub detail: Option<Detail>,
    /// Solver statistics: work counters of the numerical methods (evaluations, steps,
    /// iterations), free-form because they follow the methods, and read by no program.
    pub stats: Value,
}

/// One line of `jobs.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawRecord")]
pub struct JobRecord {
    /// [`FORMAT_VERSION`] of the program that wrote it.
    pub format_version: u32,
    /// e.g. `c01-A-linear`.
    pub job_id: String,
    /// Case number, 1-based.
    pub case: usize,
    /// Situation name.
    pub situation: String,
    /// The analysis.
    pub analysis: Analysis,
    /// Factor levels, 1-based.
    pub levels: Vec<usize>,
    /// Resolved parameter values, SI units.
    pub values: BTreeMap<String, f64>,
    /// blake3 of the job's inputs (the design crate's `input_hash`).
    pub input_hash: String,
    /// ok or failed.
    pub status: JobStatus,
    /// The result when ok: the record of `analysis`.
    pub result: Option<JobResult>,
    /// The error or panic message when failed.
    pub error: Option<String>,
    /// Whose fault a failure was (absent in version 1 records).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<FailureKind>,
    /// Solver statistics (see [`JobOutput::stats`]).
    pub stats: Value,
    /// Wall time of the job, s.
    pub wall_time_s: f64,
    /// RFC 3339 time the job finished.
    pub finished_at: String,
}

/// The record as it is on disk, before its result is typed by its analysis. Its fields mirror
/// [`JobRecord`]'s on purpose: serde cannot choose `result`'s type from the value of another
/// field (`analysis`; an untagged `JobResult` would guess from the fields present, and both
/// results have optional fields), so the record is read with `result` as JSON and typed in
/// [`TryFrom`]. A generic `Record<R>` would still need one field-by-field conversion.
#[derive(Deserialize)]
struct RawRecord {
    #[serde(default = "unversioned")]
    format_version: u32,
    job_id: String,
    case: usize,
    situation: String,
    analysis: Analysis,
    #[serde(default)]
    levels: Vec<usize>,
    #[serde(default)]
    values: BTreeMap<String, f64>,
    #[serde(default)]
    input_hash: String,
    status: JobStatus,
    #[serde(default)]
    result: Option<Value>,
    #[serde(default)]
    error: Option<String>,
    #[serde(default)]
    failure: Option<FailureKind>,
    #[serde(default)]
    stats: Value,
    #[serde(default)]
    wall_time_s: f64,
    #[serde(default)]
    finished_at: String,
}

impl TryFrom<RawRecord> for JobRecord {
    type Error = String;

    fn try_from(raw: RawRecord) -> Result<Self, String> {
        let result = match raw.result {
            None | Some(Value::Null) => None,
            Some(value) => Some(match raw.analysis {
                Analysis::Linear => JobResult::Linear(
                    serde_json::from_value(value).map_err(|e| format!("linear result: {e}"))?,
                ),
                Analysis::Nonlinear => JobResult::Nonlinear(
                    serde_json::from_value(value).map_err(|e| format!("nonlinear result: {e}"))?,
                ),
                Analysis::Assessment => JobResult::Assessment(
                    serde_json::from_value(value).map_err(|e| format!("assessment result: {e}"))?,
                ),
            }),
        };
        Ok(JobRecord {
            format_version: raw.format_version,
            job_id: raw.job_id,
            case: raw.case,
            situation: raw.situation,
            analysis: raw.analysis,
            levels: raw.levels,
            values: raw.values,
            input_hash: raw.input_hash,
            status: raw.status,
            result,
            error: raw.error,
            failure: raw.failure,
            stats: raw.stats,
            wall_time_s: raw.wall_time_s,
            finished_at: raw.finished_at,
        })
    }
}

/// Who a job is: everything of a record but its outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct JobMeta {
    /// e.g. `c01-A-linear`.
    pub job_id: String,
    /// Case number, 1-based (0 for a job outside a design, e.g. `hunting linear --json`).
    pub case: usize,
    /// Situation name.
    pub situation: String,
    /// The analysis.
    pub analysis: Analysis,
    /// Factor levels, 1-based.
    pub levels: Vec<usize>,
    /// Resolved parameter values, SI units.
    pub values: BTreeMap<String, f64>,
    /// blake3 of the job's inputs.
    pub input_hash: String,
}

impl JobRecord {
    /// The record of a finished job, and its detail to write beside it: what the runner
    /// appends to `jobs.jsonl` and what `hunting linear|nonlinear --json` prints.
    pub fn finished(
        meta: JobMeta,
        outcome: Result<JobOutput, JobFailure>,
        wall_time_s: f64,
        finished_at: String,
    ) -> (JobRecord, Option<Detail>) {
        let (status, result, error, failure, stats, detail) = match outcome {
            Ok(out) => (
                JobStatus::Ok,
                Some(out.result),
                None,
                None,
                out.stats,
                out.detail,
            ),
            Err(f) => (
                JobStatus::Failed,
                None,
                Some(f.message),
                Some(f.kind),
                Value::Object(Default::default()),
                None,
            ),
        };
        let record = JobRecord {
            format_version: FORMAT_VERSION,
            job_id: meta.job_id,
            case: meta.case,
            situation: meta.situation,
            analysis: meta.analysis,
            levels: meta.levels,
            values: meta.values,
            input_hash: meta.input_hash,
            status,
            result,
            error,
            failure,
            stats,
            wall_time_s,
            finished_at,
        };
        (record, detail)
    }

    /// An ok record of the current format with empty bookkeeping (levels, values, hash,
    /// stats, times): for tests and examples.
    pub fn ok(
        job_id: &str,
        case: usize,
        situation: &str,
        analysis: Analysis,
        result: JobResult,
    ) -> Self {
        Self {
            format_version: FORMAT_VERSION,
            job_id: job_id.to_string(),
            case,
            situation: situation.to_string(),
            analysis,
            levels: Vec::new(),
            values: BTreeMap::new(),
            input_hash: String::new(),
            status: JobStatus::Ok,
            result: Some(result),
            error: None,
            failure: None,
            stats: Value::Object(Default::default()),
            wall_time_s: 0.0,
            finished_at: String::new(),
        }
    }

    /// Parses one line (no version check: see [`JobRecord::from_line_in`]).
    pub fn from_line(line: &str) -> Result<Self, serde_json::Error> {
        serde_json::from_str(line)
    }

    /// Parses one line of `path` and checks its format version: a newer one is an error
    /// naming the file and line; the `bool` says whether it is the current version.
    pub fn from_line_in(line: &str, path: &Path, number: usize) -> Result<(Self, bool), LineError> {
        let record: JobRecord = serde_json::from_str(line).map_err(LineError::Json)?;
        let current =
            check_version(record.format_version, path, Some(number)).map_err(LineError::Version)?;
        Ok((record, current))
    }

    /// One line of JSON (no newline).
    pub fn to_line(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }

    /// What the report analyses of this record.
    pub fn response(&self) -> Response {
        match (self.status, &self.result) {
            (JobStatus::Failed, _) => Response::Failed {
                error: self.error.clone().unwrap_or_default(),
            },
            (JobStatus::Ok, None) => Response::Failed {
                error: "status ok but no result recorded".to_string(),
            },
            (JobStatus::Ok, Some(r)) => match r.check() {
                Err(e) => Response::Failed { error: e },
                Ok(()) => match r.critical_speed_kmh() {
                    Some(speed_kmh) => Response::Critical { speed_kmh },
                    None => Response::StableToLimit {
                        limit_kmh: r.search_limit_kmh(),
                    },
                },
            },
        }
    }
}

/// Why one line is not a usable record.
#[derive(Debug)]
pub enum LineError {
    /// Not a job record.
    Json(serde_json::Error),
    /// A record of a newer format.
    Version(ResultsError),
}

/// The response of one (case, situation, analysis): what the analyses may use.
#[derive(Debug, Clone, PartialEq)]
pub enum Response {
    /// A critical speed in km/h.
    Critical { speed_kmh: f64 },
    /// Stable up to the search limit (km/h, when recorded): shown as "> limit", never a number.
    StableToLimit { limit_kmh: Option<f64> },
    /// The job ran and failed, with its error message.
    Failed { error: String },
    /// No record (not run yet, or the run was interrupted).
    Missing,
}

impl Response {
    /// The response of an optional record: [`Response::Missing`] when there is none.
    pub fn of(record: Option<&JobRecord>) -> Response {
        record.map_or(Response::Missing, JobRecord::response)
    }

    /// The critical speed in km/h when there is one.
    pub fn speed_kmh(&self) -> Option<f64> {
        match self {
            Response::Critical { speed_kmh } => Some(*speed_kmh),
            _ => None,
        }
    }

    /// Short status word, as in `table.csv`: `ok`, `failed` or `missing`.
    pub fn status(&self) -> &'static str {
        match self {
            Response::Critical { .. } | Response::StableToLimit { .. } => "ok",
            Response::Failed { .. } => "failed",
            Response::Missing => "missing",
        }
    }

    /// Outcome word, as in `table.csv` (`None` when the job did not finish ok).
    pub fn outcome(&self) -> Option<&'static str> {
        match self {
            Response::Critical { .. } => Some("critical"),
            Response::StableToLimit { .. } => Some("stable_to_limit"),
            _ => None,
        }
    }

    /// How the report prints it: a number, "> limit", "failed" or "missing".
    pub fn display(&self) -> String {
        match self {
            Response::Critical { speed_kmh } => format!("{speed_kmh:.1}"),
            Response::StableToLimit { limit_kmh: Some(l) } => format!("> {l:.0}"),
            Response::StableToLimit { limit_kmh: None } => "> limit".to_string(),
            Response::Failed { .. } => "failed".to_string(),
            Response::Missing => "missing".to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A NaN where the contract needs a number is written as `null`, and the readers refuse
    /// that record (the way 4c5c306's NaN `sum_y_limit_kn` broke a report): `check` fails
    /// such a result before it reaches the journal, and passes the same record when finite.
    #[test]
    fn a_result_that_would_not_read_back_fails_its_check() {
        let mut r = LinearRecord::critical(400.0, 1600.0);
        r.kinematic = Some(crate::KinematicCheck {
            equivalent_conicity: 0.05,
            kinematic_frequency_hz: 1.6,
            ratio: 1.0,
        });
        assert_eq!(JobResult::Linear(r.clone()).check(), Ok(()));
        r.kinematic.as_mut().unwrap().ratio = f64::NAN;
        let e = JobResult::Linear(r).check().unwrap_err();
        assert!(e.contains("does not read back"), "{e}");
    }

    /// A version-1 line as 397c5e3's runner wrote it (copied from a results directory).
    const V1: &str = r#"{"job_id":"c01-A-linear","case":1,"situation":"A","analysis":"linear","levels":[1],"values":{"a.b":1.5},"input_hash":"x","status":"ok","result":{"critical_speed_kmh":300.0,"outcome":"critical","search_limit_kmh":1600.0,"bracket_kmh":[299.95,300.05],"frequency_hz":6.1,"damping_ratio":-0.0001,"mode":"bogie_hunting","participation":[],"kinematic":null},"error":null,"stats":{},"wall_time_s":0.1,"finished_at":"2026-01-01T00:00:01Z"}"#;

    #[test]
    fn a_version_1_line_reads_as_an_older_format_and_round_trips_as_the_current_one() {
        let (r, current) = JobRecord::from_line_in(V1, Path::new("jobs.jsonl"), 1).unwrap();
        assert!(!current);
        assert_eq!(r.format_version, 1);
        let lin = r.result.as_ref().and_then(JobResult::as_linear).unwrap();
        assert_eq!(lin.bracket_kmh, Some([299.95, 300.05]));
        assert_eq!(r.response(), Response::Critical { speed_kmh: 300.0 });
        let mut again = r.clone();
        again.format_version = FORMAT_VERSION;
        let line = again.to_line().unwrap();
        assert_eq!(JobRecord::from_line(&line).unwrap(), again);
    }

    #[test]
    fn a_newer_format_is_refused_naming_file_line_and_versions() {
        let line = V1.replacen(
            '{',
            &format!("{{\"format_version\":{},", FORMAT_VERSION + 1),
            1,
        );
        let err = JobRecord::from_line_in(&line, Path::new("r/jobs.jsonl"), 7).unwrap_err();
        let LineError::Version(e) = err else {
            panic!("expected a version error, got {err:?}")
        };
        let text = e.to_string();
        assert!(text.contains("r/jobs.jsonl line 7"), "{text}");
        assert!(
            text.contains(&format!("version {}", FORMAT_VERSION + 1)),
            "{text}"
        );
    }

    #[test]
    fn a_result_of_the_wrong_shape_for_its_analysis_is_an_error_naming_it() {
        let line = V1.replace(r#""outcome":"critical""#, r#""outcome":"sideways""#);
        let err = JobRecord::from_line(&line).unwrap_err().to_string();
        assert!(err.contains("linear result"), "{err}");
        assert!(err.contains("sideways"), "{err}");
    }

    #[test]
    fn responses_follow_the_contract() {
        let stable = JobResult::Linear(LinearRecord::stable_to_limit(1600.0));
        let r = JobRecord::ok("c1-A-linear", 1, "A", Analysis::Linear, stable);
        assert_eq!(
            r.response(),
            Response::StableToLimit {
                limit_kmh: Some(1600.0)
            }
        );
        assert_eq!(r.response().display(), "> 1600");
        let mut bad = LinearRecord::critical(1.0, 1600.0);
        bad.critical_speed_kmh = Some(f64::NAN);
        let r = JobRecord::ok(
            "c1-A-linear",
            1,
            "A",
            Analysis::Linear,
            JobResult::Linear(bad),
        );
        assert!(matches!(r.response(), Response::Failed { .. }));
        assert_eq!(Response::of(None), Response::Missing);
    }
}
