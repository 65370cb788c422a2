//! Reading a results directory (`docs/results-format.md`) into validated, typed results.
//!
//! The job records, detail files and manifest are the results contract's types
//! (`hunting-results`, shared with the runner); the resolved design is read here as the report
//! needs it. [`Results::read`] validates the records against the design (every job's case,
//! situation and analysis must exist in `design.resolved.json`) so that nothing downstream
//! sees a record of another design.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hunting_results::{Analysis, CONFIRM_JOURNAL, CONFIRM_PLAN, read_journal};
pub use hunting_results::{
    ConfirmPlan, ConfirmTarget, Goal, JobRecord, JobStatus, Manifest, Response,
};
use serde::Deserialize;

use crate::ReportError;

/// `design.resolved.json`, its factors, cases, situations and array: the results contract's
/// types, as the runner wrote them.
pub use hunting_results::{ArraySpec, Case, Factor, ResolvedDesign as Design, Situation};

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

/// A validated results directory.
#[derive(Debug, Clone)]
pub struct Results {
    pub dir: PathBuf,
    pub design: Design,
    pub manifest: Option<Manifest>,
    pub vehicle: Option<Vec<VehicleParameter>>,
    /// The latest record per job id, keyed by (case, situation, analysis).
    pub jobs: BTreeMap<(usize, String, Analysis), JobRecord>,
    /// 1-based line of an unreadable, unterminated last line of `jobs.jsonl` (a run killed
    /// while writing), which was skipped.
    pub partial_last_line: Option<usize>,
    /// The oldest results format among the records and the manifest, when older than this
    /// build's (read all the same: the fields kept their names).
    pub older_format: Option<u32>,
    /// The Taguchi confirmation run, when the run had one (`confirm.json`, `confirm.jsonl`).
    pub confirm: Option<ConfirmRun>,
}

/// A confirmation run as the runner wrote it: the plan and the latest record of each job.
#[derive(Debug, Clone)]
pub struct ConfirmRun {
    pub plan: ConfirmPlan,
    /// By job id.
    pub records: BTreeMap<String, JobRecord>,
}

impl ConfirmRun {
    /// What the confirmation job of `target` gave (`Missing` while it has not run).
    pub fn response(&self, target: &ConfirmTarget) -> Response {
        Response::of(self.records.get(&target.job_id))
    }
}

impl Results {
    /// Reads and validates `dir` (see `docs/results-format.md`).
    pub fn read(dir: &Path) -> Result<Results, ReportError> {
        let design_path = dir.join(hunting_results::RESOLVED_DESIGN);
        let design: Design = read_json(&design_path, "the resolved design")?;
        validate_design(&design, &design_path)?;

        let manifest_path = dir.join("manifest.json");
        let mut older_format = None;
        let manifest = if manifest_path.exists() {
            let (m, current) = Manifest::read(&manifest_path)?;
            if !current {
                older_format = Some(m.format_version);
            }
            Some(m)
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
        let journal = read_journal(&jobs_path)?;
        // A run killed mid-write leaves a partial last line without its newline: that job is
        // simply not finished. Anywhere else a line that is not a record is corrupt input.
        if let Some(&(line, _)) = journal.unreadable.first() {
            // Parse that line again for serde's own error, with its column.
            let text =
                std::fs::read_to_string(&jobs_path).map_err(|e| ReportError::io(&jobs_path, e))?;
            let bad = text.lines().nth(line - 1).unwrap_or_default();
            if let Err(source) = JobRecord::from_line(bad) {
                return Err(ReportError::Json {
                    path: jobs_path,
                    line: Some(line),
                    expected: "a job record (docs/results-format.md)",
                    source,
                });
            }
        }
        if let Some(v) = journal.older_format {
            older_format = Some(older_format.map_or(v, |o: u32| o.min(v)));
        }
        let mut jobs = BTreeMap::new();
        for (line, record) in journal.records {
            validate_job(&record, &design, &jobs_path, line)?;
            // A later record for the same job supersedes an earlier one.
            jobs.insert(
                (record.case, record.situation.clone(), record.analysis),
                record,
            );
        }
        let confirm = read_confirm(dir, &design)?;
        Ok(Results {
            dir: dir.to_path_buf(),
            design,
            manifest,
            vehicle,
            jobs,
            partial_last_line: journal.torn_last_line,
            older_format,
            confirm,
        })
    }

    /// The response of one (case, situation, analysis).
    pub fn response(&self, case: usize, situation: &str, analysis: Analysis) -> Response {
        Response::of(self.job(case, situation, analysis))
    }

    /// The job record of one (case, situation, analysis), if any.
    pub fn job(&self, case: usize, situation: &str, analysis: Analysis) -> Option<&JobRecord> {
        self.jobs.get(&(case, situation.to_string(), analysis))
    }

    /// Path of the detail file of a job (it may not exist).
    pub fn detail_path(&self, job_id: &str) -> PathBuf {
        self.dir.join("detail").join(format!("{job_id}.json"))
    }
}

/// The contract's JSON reader (`hunting_results::read_json`), with the report's error kinds.
pub(crate) fn read_json<T: serde::de::DeserializeOwned>(
    path: &Path,
    expected: &'static str,
) -> Result<T, ReportError> {
    hunting_results::read_json(path, expected).map_err(ReportError::from)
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

/// Reads and checks the confirmation run: the plan must be this design's, each target's
/// response must exist in it and its levels be the design's; a record in `confirm.jsonl` must
/// be one of the plan's jobs' (a torn last line is a job not finished).
fn read_confirm(dir: &Path, design: &Design) -> Result<Option<ConfirmRun>, ReportError> {
    let Some(plan) = ConfirmPlan::read(dir)? else {
        return Ok(None);
    };
    let plan_path = dir.join(CONFIRM_PLAN);
    if plan.design != design.name {
        return Err(invalid(
            &plan_path,
            "design",
            format!(
                "the plan is design `{}`'s, not `{}`'s",
                plan.design, design.name
            ),
        ));
    }
    for (i, t) in plan.targets.iter().enumerate() {
        let at = |field: &str| format!("targets[{i}].{field}");
        if !design.situations.iter().any(|s| s.name == t.situation)
            || !design.analyses.contains(&t.analysis)
        {
            return Err(invalid(
                &plan_path,
                at("situation"),
                format!(
                    "{} {} is not a response of design.resolved.json",
                    t.analysis.as_str(),
                    t.situation
                ),
            ));
        }
        if !fits_levels(&t.levels, design) {
            return Err(invalid(
                &plan_path,
                at("levels"),
                format!(
                    "{:?} is not a level of each of the design's {} factors",
                    t.levels,
                    design.factors.len()
                ),
            ));
        }
    }
    for (i, t) in plan.signal_noise.iter().enumerate() {
        let at = |field: &str| format!("signal_noise[{i}].{field}");
        if !design.analyses.contains(&t.analysis) {
            return Err(invalid(
                &plan_path,
                at("analysis"),
                format!(
                    "`{}` is not an analysis of design.resolved.json",
                    t.analysis.as_str()
                ),
            ));
        }
        if !fits_levels(&t.levels, design) || t.job_ids.len() != design.situations.len() {
            return Err(invalid(
                &plan_path,
                at("levels"),
                format!(
                    "{:?} with {} jobs is not a level of each of the design's {} factors run in its {} situations",
                    t.levels,
                    t.job_ids.len(),
                    design.factors.len(),
                    design.situations.len()
                ),
            ));
        }
    }
    let journal_path = dir.join(CONFIRM_JOURNAL);
    let journal = read_journal(&journal_path)?;
    if let Some(&(line, ref why)) = journal.unreadable.first() {
        return Err(invalid(
            &journal_path,
            format!("line {line}"),
            format!("not a job record: {why}"),
        ));
    }
    let mut records = BTreeMap::new();
    for (line, record) in journal.records {
        if !design.situations.iter().any(|s| s.name == record.situation)
            || record.levels.len() != design.factors.len()
        {
            return Err(invalid(
                &journal_path,
                format!("line {line}"),
                format!(
                    "job {} is not a combination of this design's factors in one of its situations",
                    record.job_id
                ),
            ));
        }
        records.insert(record.job_id.clone(), record);
    }
    Ok(Some(ConfirmRun { plan, records }))
}

/// Whether `levels` names a level of each of the design's factors.
fn fits_levels(levels: &[usize], design: &Design) -> bool {
    levels.len() == design.factors.len()
        && levels
            .iter()
            .zip(&design.factors)
            .all(|(&l, f)| (1..=f.levels.len()).contains(&l))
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
            format!(
                "analysis `{}` is not in design.resolved.json",
                job.analysis.as_str()
            ),
        ));
    }
    Ok(())
}
