//! Benchmarks: building every standard array (with its strength-2 check), planning the seed's
//! L49 study, and the pipeline's own overhead per job (a solver that does no work).

use std::collections::BTreeMap;

use criterion::{Criterion, criterion_group, criterion_main};
use hunting_design::{
    Design, JobInput, JobOutput, JobSolver, NoProgress, ParameterCatalog, ParameterMeta,
    RunOptions, orthogonal_array, plan, run,
};
use serde_json::json;

struct AnyName;

impl ParameterCatalog for AnyName {
    fn lookup(&self, _: &str) -> Option<ParameterMeta> {
        Some(ParameterMeta {
            unit: "N/m".into(),
            positive: true,
        })
    }
    fn names(&self) -> Vec<&str> {
        Vec::new()
    }
}

struct Instant;

impl JobSolver for Instant {
    fn solve(
        &self,
        job: &JobInput,
        _: Option<&hunting_results::LinearRecord>,
    ) -> Result<JobOutput, hunting_design::JobFailure> {
        let sum: f64 = job.parameters.values().sum();
        Ok(JobOutput {
            result: hunting_results::JobResult::Linear(hunting_results::LinearRecord::critical(
                sum * 1e-5,
                1500.0,
            )),
            detail: None,
            stats: json!({}),
        })
    }
}

fn l49() -> Design {
    let factors: Vec<_> = (0..8)
        .map(|i| {
            json!({ "name": format!("f{i}"), "parameter": format!("p.{i}"), "unit": "N/m",
                         "levels": (1..=7).map(|l| l as f64 * 1e6).collect::<Vec<_>>() })
        })
        .collect();
    let spec = json!({
        "name": "bench", "array": "L49", "factors": factors,
        "situations": [ { "name": "A", "crosswind_ms": null }, { "name": "B", "crosswind_ms": 5.4 },
                        { "name": "C", "crosswind_ms": 10.7 } ],
        "analyses": ["linear", "nonlinear"]
    });
    Design::from_json(
        &spec.to_string(),
        std::path::Path::new("bench.json"),
        &AnyName,
    )
    .unwrap()
}

fn benches(c: &mut Criterion) {
    c.bench_function("build_and_check_all_standard_arrays", |b| {
        b.iter(|| orthogonal_array::all_standard().unwrap())
    });
    let design = l49();
    c.bench_function("plan_l49_294_jobs", |b| b.iter(|| plan(&design)));
    let mut group = c.benchmark_group("run_l49_294_jobs_no_work");
    group.sample_size(10);
    group.bench_function("threads_2", |b| {
        b.iter(|| {
            let dir = tempfile::tempdir().unwrap();
            let options = RunOptions {
                threads: 2,
                mode: hunting_design::RunMode::New,
                program: "bench".into(),
                version: "0".into(),
                confirm: false,
            };
            let summary = run(&design, &Instant, dir.path(), &options, &NoProgress).unwrap();
            let _: BTreeMap<_, _> = summary.records;
        })
    });
    group.finish();
}

criterion_group!(pipeline, benches);
criterion_main!(pipeline);
