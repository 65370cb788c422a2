//! Reading a results directory (`docs/results-format.md`) into validated, typed results.
//!
//! The raw serde types mirror the JSON; [`Results::read`] validates them against the design
//! (every job's case, situation and analysis must exist in `design.resolved.json`) so that
//! nothing downstream sees the raw form.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::ReportError;

/// One factor of the design: its name, label, unit and level values (in the design's units).
#[derive(Debug, Clone, Deserialize)]
pub struct Factor {
    pub name: String,
    pub label: String,
    #[serde(default)]
    pub parameter: String,
    pub unit: String,
    #[serde(default)]
    pub column: usize,
    pub levels: Vec<f64>,
}

/// One run of the orthogonal array: its 1-based case number and 1-based level of every factor.
#[derive(Debug, Clone, Deserialize)]
pub struct Case {
    pub case: usize,
    pub levels: Vec<usize>,
}

/// An aerodynamic situation (the seed's A, B, C).
#[derive(Debug, Clone, Deserialize)]
pub struct Situation {
    pub name: String,
    pub label: String,
    /// Crosswind speed in m/s; `None` means no aerodynamic load at all.
    pub crosswind_ms: Option<f64>,
}

/// The orthogonal array the design uses.
#[derive(Debug, Clone, Deserialize)]
pub struct ArraySpec {
    pub name: String,
    pub runs: usize,
    pub columns: Vec<usize>,
}

/// `design.resolved.json`.
#[derive(Debug, Clone, Deserialize)]
pub struct Design {
    pub name: String,
    #[serde(default)]
    pub title: String,
    pub array: ArraySpec,
    pub factors: Vec<Factor>,
    pub cases: Vec<Case>,
    pub situations: Vec<Situation>,
    pub analyses: Vec<String>,
    #[serde(default)]
    pub solver: serde_json::Value,
    #[serde(default)]
    pub threads: Option<usize>,
}

/// Job counts of a run (`manifest.json` → `jobs`).
#[derive(Debug, Clone, Copy, Default, Deserialize)]
pub struct JobCounts {
    #[serde(default)]
    pub total: Option<usize>,
    #[serde(default)]
    pub ok: Option<usize>,
    #[serde(default)]
    pub failed: Option<usize>,
    #[serde(default)]
    pub skipped: Option<usize>,
}

/// `manifest.json` (written at the end; absent while a run is still going). Field names as
/// the design runner writes them (`hunting_design::store::Manifest`).
#[derive(Debug, Clone, Deserialize)]
pub struct Manifest {
    #[serde(default)]
    pub program: Option<String>,
    #[serde(default)]
    pub version: Option<String>,
    /// RFC 3339.
    #[serde(default)]
    pub started_at: Option<String>,
    /// RFC 3339.
    #[serde(default)]
    pub finished_at: Option<String>,
    #[serde(default)]
    pub threads: Option<usize>,
    #[serde(default)]
    pub jobs: JobCounts,
}

impl Manifest {
    /// "hunting 0.1.0", from the program name and version.
    pub fn program_version(&self) -> Option<String> {
        match (&self.program, &self.version) {
            (Some(p), Some(v)) => Some(format!("{p} {v}")),
            (None, Some(v)) => Some(v.clone()),
            (Some(p), None) => Some(p.clone()),
            (None, None) => None,
        }
    }
}

/// One vehicle parameter from the optional `vehicle.json`.
#[derive(Debug, Clone, Deserialize)]
pub struct VehicleParameter {
    pub name: String,
    pub value: serde_json::Value,
    #[serde(default)]
    pub unit: String,
    #[serde(default)]
    pub source: String,
}

/// Whether a critical-speed search found a crossing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// A crossing was found at `critical_speed_kmh`.
    Critical,
    /// No crossing up to `search_limit_kmh`: the critical speed is "> limit".
    StableToLimit,
}

/// The `result` object of an ok job.
#[derive(Debug, Clone, Deserialize)]
pub struct JobResult {
    /// Critical speed in km/h (null when `outcome` is `stable_to_limit`).
    pub critical_speed_kmh: Option<f64>,
    pub outcome: Outcome,
    /// Upper end of the speed search in km/h.
    #[serde(default)]
    pub search_limit_kmh: Option<f64>,
    /// Hunting frequency at the critical speed in Hz.
    #[serde(default)]
    pub frequency_hz: Option<f64>,
    /// Nonlinear: `path_following` or `shooting`, the method that gave `critical_speed_kmh`.
    #[serde(default)]
    pub method: Option<String>,
    /// Nonlinear: the fold by path following in km/h (also when shooting refined it).
    #[serde(default)]
    pub path_following_kmh: Option<f64>,
    /// Nonlinear: whether path following needed its end-of-time trend rule.
    #[serde(default)]
    pub decided_by_trend: Option<bool>,
    /// Nonlinear: why shooting failed, when it was tried and path following stands.
    #[serde(default)]
    pub shooting_error: Option<String>,
}

/// Job status as the runner records it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JobStatus {
    Ok,
    Failed,
}

/// One record of `jobs.jsonl`.
#[derive(Debug, Clone, Deserialize)]
pub struct JobRecord {
    pub job_id: String,
    pub case: usize,
    pub situation: String,
    pub analysis: String,
    pub status: JobStatus,
    pub result: Option<JobResult>,
    #[serde(default)]
    pub error: Option<String>,
    #[serde(default)]
    pub wall_time_s: Option<f64>,
}

/// The response of one (case, situation, analysis): what the analysis may use.
#[derive(Debug, Clone, PartialEq)]
pub enum Response {
    /// A critical speed in km/h.
    Critical { speed_kmh: f64 },
    /// Stable up to the search limit (km/h, when recorded): shown as "> limit", never a number.
    StableToLimit { limit_kmh: Option<f64> },
    /// The job ran and failed, with its error message.
    Failed { error: String },
    /// No record in `jobs.jsonl` (not run yet, or the run was interrupted).
    Missing,
}

impl Response {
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

    /// Outcome word, as in `table.csv` (empty when the job did not finish ok).
    pub fn outcome(&self) -> &'static str {
        match self {
            Response::Critical { .. } => "critical",
            Response::StableToLimit { .. } => "stable_to_limit",
            _ => "",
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

/// A validated results directory.
#[derive(Debug, Clone)]
pub struct Results {
    pub dir: PathBuf,
    pub design: Design,
    pub manifest: Option<Manifest>,
    pub vehicle: Option<Vec<VehicleParameter>>,
    /// The latest record per job id, keyed by (case, situation, analysis).
    pub jobs: BTreeMap<(usize, String, String), JobRecord>,
    /// 1-based line of an unreadable, unterminated last line of `jobs.jsonl` (a run killed
    /// while writing), which was skipped.
    pub partial_last_line: Option<usize>,
}

impl Results {
    /// Reads and validates `dir` (see `docs/results-format.md`).
    pub fn read(dir: &Path) -> Result<Results, ReportError> {
        let design_path = dir.join("design.resolved.json");
        let design: Design = read_json(&design_path, "the resolved design")?;
        validate_design(&design, &design_path)?;

        let manifest_path = dir.join("manifest.json");
        let manifest = if manifest_path.exists() {
            Some(read_json(&manifest_path, "the run manifest")?)
        } else {
            None
        };
        let vehicle_path = dir.join("vehicle.json");
        let vehicle = if vehicle_path.exists() {
            Some(read_json(
                &vehicle_path,
                "a list of {name, value, unit, source}",
            )?)
        } else {
            None
        };

        let jobs_path = dir.join("jobs.jsonl");
        let mut jobs = BTreeMap::new();
        let mut partial_last_line = None;
        if jobs_path.exists() {
            let text =
                std::fs::read_to_string(&jobs_path).map_err(|e| ReportError::io(&jobs_path, e))?;
            let n_lines = text.lines().count();
            for (i, line) in text.lines().enumerate() {
                if line.trim().is_empty() {
                    continue;
                }
                let record: JobRecord = match serde_json::from_str(line) {
                    Ok(r) => r,
                    // A run killed mid-write leaves a partial last line without its newline:
                    // that job is simply not finished. Anywhere else it is corrupt input.
                    Err(_) if i + 1 == n_lines && !text.ends_with('\n') => {
                        partial_last_line = Some(i + 1);
                        continue;
                    }
                    Err(source) => {
                        return Err(ReportError::Json {
                            path: jobs_path.clone(),
                            line: Some(i + 1),
                            expected: "a job record (docs/results-format.md)",
                            source,
                        });
                    }
                };
                validate_job(&record, &design, &jobs_path, i + 1)?;
                // A later record for the same job supersedes an earlier one.
                jobs.insert(
                    (
                        record.case,
                        record.situation.clone(),
                        record.analysis.clone(),
                    ),
                    record,
                );
            }
        }
        Ok(Results {
            dir: dir.to_path_buf(),
            design,
            manifest,
            vehicle,
            jobs,
            partial_last_line,
        })
    }

    /// The response of one (case, situation, analysis).
    pub fn response(&self, case: usize, situation: &str, analysis: &str) -> Response {
        let Some(job) = self
            .jobs
            .get(&(case, situation.to_string(), analysis.to_string()))
        else {
            return Response::Missing;
        };
        match (job.status, &job.result) {
            (JobStatus::Failed, _) => Response::Failed {
                error: job.error.clone().unwrap_or_default(),
            },
            (JobStatus::Ok, None) => Response::Failed {
                error: "status ok but no result recorded".to_string(),
            },
            (JobStatus::Ok, Some(r)) => match (r.outcome, r.critical_speed_kmh) {
                (Outcome::Critical, Some(v)) if v.is_finite() => {
                    Response::Critical { speed_kmh: v }
                }
                (Outcome::Critical, _) => Response::Failed {
                    error: "outcome critical without a finite critical_speed_kmh".to_string(),
                },
                (Outcome::StableToLimit, _) => Response::StableToLimit {
                    limit_kmh: r.search_limit_kmh,
                },
            },
        }
    }

    /// The job record of one (case, situation, analysis), if any.
    pub fn job(&self, case: usize, situation: &str, analysis: &str) -> Option<&JobRecord> {
        self.jobs
            .get(&(case, situation.to_string(), analysis.to_string()))
    }

    /// Path of the detail file of a job (it may not exist).
    pub fn detail_path(&self, job_id: &str) -> PathBuf {
        self.dir.join("detail").join(format!("{job_id}.json"))
    }
}

pub(crate) fn read_json<T: serde::de::DeserializeOwned>(
    path: &Path,
    expected: &'static str,
) -> Result<T, ReportError> {
    let text = std::fs::read_to_string(path).map_err(|e| ReportError::io(path, e))?;
    serde_json::from_str(&text).map_err(|source| ReportError::Json {
        path: path.to_path_buf(),
        line: None,
        expected,
        source,
    })
}

fn invalid(path: &Path, field: impl Into<String>, problem: impl Into<String>) -> ReportError {
    ReportError::Invalid {
        path: path.to_path_buf(),
        field: field.into(),
        problem: problem.into(),
    }
}

fn validate_design(design: &Design, path: &Path) -> Result<(), ReportError> {
    if design.factors.is_empty() {
        return Err(invalid(path, "factors", "expected at least one factor"));
    }
    if design.situations.is_empty() {
        return Err(invalid(
            path,
            "situations",
            "expected at least one situation",
        ));
    }
    for (i, f) in design.factors.iter().enumerate() {
        if f.levels.is_empty() {
            return Err(invalid(
                path,
                format!("factors[{i}].levels"),
                "expected at least one level",
            ));
        }
    }
    for (i, c) in design.cases.iter().enumerate() {
        if c.levels.len() != design.factors.len() {
            return Err(invalid(
                path,
                format!("cases[{i}].levels"),
                format!(
                    "expected {} levels (one per factor), found {}",
                    design.factors.len(),
                    c.levels.len()
                ),
            ));
        }
        for (j, &l) in c.levels.iter().enumerate() {
            let n = design.factors[j].levels.len();
            if l == 0 || l > n {
                return Err(invalid(
                    path,
                    format!("cases[{i}].levels[{j}]"),
                    format!("expected a 1-based level in 1..={n}, found {l}"),
                ));
            }
        }
    }
    Ok(())
}

fn validate_job(
    job: &JobRecord,
    design: &Design,
    path: &Path,
    line: usize,
) -> Result<(), ReportError> {
    let at = |field: &str| format!("line {line}: {field}");
    if !design.cases.iter().any(|c| c.case == job.case) {
        return Err(invalid(
            path,
            at("case"),
            format!("case {} is not in design.resolved.json", job.case),
        ));
    }
    if !design.situations.iter().any(|s| s.name == job.situation) {
        return Err(invalid(
            path,
            at("situation"),
            format!(
                "situation `{}` is not in design.resolved.json",
                job.situation
            ),
        ));
    }
    if !design.analyses.contains(&job.analysis) {
        return Err(invalid(
            path,
            at("analysis"),
            format!("analysis `{}` is not in design.resolved.json", job.analysis),
        ));
    }
    Ok(())
}
