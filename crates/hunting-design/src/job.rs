//! Job planning: case × situation × analysis, the solver interface and the input hash.

use std::collections::BTreeMap;

use hunting_results::{Analysis, JobFailure, JobOutput, LinearRecord};
use serde::Serialize;
use serde_json::{Value, json};

use crate::design::{Design, Situation};

/// Everything a solver needs for one job.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JobInput {
    /// e.g. `c01-A-linear`.
    pub job_id: String,
    /// Case number, 1-based.
    pub case: usize,
    /// Factor levels of the case, 1-based, in factor order.
    pub levels: Vec<usize>,
    /// The situation.
    pub situation: Situation,
    /// The analysis.
    pub analysis: Analysis,
    /// Resolved parameters (registry names → SI values): the design's fixed ones and factors.
    pub parameters: BTreeMap<String, f64>,
    /// The design's free-form solver settings.
    pub solver: Value,
}

/// The solver the pipeline calls. Implementations must be deterministic for the results to be
/// identical with any thread count.
pub trait JobSolver: Sync {
    /// Solves one job. `linear` is the finished linear result of the same case and situation
    /// when the job is nonlinear and the linear job succeeded (`None` otherwise).
    fn solve(&self, job: &JobInput, linear: Option<&LinearRecord>)
    -> Result<JobOutput, JobFailure>;

    /// Work that every job needs, done once before the first job starts, on the run's
    /// thread pool so that it can use all its threads (for the CLI's solver: the base
    /// vehicle's contact table, which the first job would otherwise build on one thread
    /// while the other workers wait for it). A failure is left for the jobs to report.
    /// Default: nothing.
    fn warm_up(&self) {}
}

/// A planned job with its input hash.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedJob {
    /// The solver input.
    pub input: JobInput,
    /// blake3 hex of the resolved parameters, situation, analysis and solver settings.
    pub input_hash: String,
}

/// The jobs of one (case, situation), in analysis order: they run in sequence in one task.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The jobs, linear first.
    pub jobs: Vec<PlannedJob>,
}

/// Plans every job of a design, in case, situation, analysis order.
pub fn plan(design: &Design) -> Vec<Chain> {
    let width = design.cases.len().to_string().len().max(2);
    let mut chains = Vec::new();
    for case in &design.cases {
        let parameters = design.parameters(case);
        for situation in &design.situations {
            chains.push(Chain::new(
                design,
                case.case,
                &case.levels,
                situation,
                &parameters,
                |analysis| {
                    format!(
                        "c{:0width$}-{}-{}",
                        case.case,
                        situation.name,
                        analysis.as_str()
                    )
                },
            ));
        }
    }
    chains
}

impl Chain {
    /// The chain of one level combination in one situation: a job per analysis of the design,
    /// in order, each with its input hash; `job_id` names each.
    pub(crate) fn new(
        design: &Design,
        case: usize,
        levels: &[usize],
        situation: &Situation,
        parameters: &BTreeMap<String, f64>,
        job_id: impl Fn(Analysis) -> String,
    ) -> Chain {
        let jobs = design
            .analyses
            .iter()
            .map(|&analysis| {
                let input = JobInput {
                    job_id: job_id(analysis),
                    case,
                    levels: levels.to_vec(),
                    situation: situation.clone(),
                    analysis,
                    parameters: parameters.clone(),
                    solver: design.solver.value().clone(),
                };
                let input_hash = input_hash(&input);
                PlannedJob { input, input_hash }
            })
            .collect();
        Chain { jobs }
    }
}

/// blake3 of the canonical JSON (keys sorted, shortest round-trip floats) of the resolved
/// parameters, the situation's name and crosswind, the analysis and the solver settings.
/// The label, case number and job id are not inputs to the physics and are left out.
pub fn input_hash(job: &JobInput) -> String {
    let value = json!({
        "parameters": job.parameters,
        "situation": { "name": job.situation.name, "crosswind_ms": job.situation.crosswind_ms },
        "analysis": job.analysis,
        "solver": job.solver,
    });
    canonical_hash(&value)
}

/// blake3 hex of `value`'s canonical JSON (object keys sorted at every level): equal for equal
/// values whatever their key order. The input hash and the design hash of a job array
/// ([`crate::ArrayPlan`]) are made with it.
pub fn canonical_hash(value: &Value) -> String {
    let mut text = String::new();
    canonical(value, &mut text);
    blake3::hash(text.as_bytes()).to_hex().to_string()
}

/// JSON with object keys sorted at every level, independent of serde_json's map ordering.
fn canonical(v: &Value, out: &mut String) {
    match v {
        Value::Object(map) => {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            out.push('{');
            for (i, k) in keys.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String((*k).clone()).to_string());
                out.push(':');
                canonical(&map[*k], out);
            }
            out.push('}');
        }
        Value::Array(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                canonical(item, out);
            }
            out.push(']');
        }
        other => out.push_str(&other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job(solver: Value, wind: Option<f64>) -> JobInput {
        JobInput {
            job_id: "c01-A-linear".into(),
            case: 1,
            levels: vec![1],
            situation: Situation {
                name: "A".into(),
                label: "x".into(),
                crosswind_ms: wind,
            },
            analysis: Analysis::Linear,
            parameters: BTreeMap::from([("a.b".to_string(), 1.5)]),
            solver,
        }
    }

    #[test]
    fn hash_ignores_key_order_but_not_values() {
        let a = input_hash(&job(json!({"x": 1, "y": {"p": 2, "q": 3}}), None));
        let b = input_hash(&job(
            serde_json::from_str(r#"{"y": {"q": 3, "p": 2}, "x": 1}"#).unwrap(),
            None,
        ));
        assert_eq!(a, b);
        assert_ne!(
            a,
            input_hash(&job(json!({"x": 2, "y": {"p": 2, "q": 3}}), None))
        );
        // No aerodynamic load and a zero crosswind are different inputs.
        assert_ne!(
            input_hash(&job(json!({}), None)),
            input_hash(&job(json!({}), Some(0.0)))
        );
        assert_eq!(a.len(), 64);
    }
}
