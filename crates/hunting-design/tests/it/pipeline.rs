//! The run pipeline with small solvers of known behaviour: an analytic "critical speed", one
//! that fails for some cases, one that panics.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use hunting_design::{
    Analysis, Design, DesignError, JobFailure, JobInput, JobOutput, JobSolver, JobStatus,
    NoProgress, RunMode, RunOptions, RunSummary, run,
};
use hunting_results::{
    Detail, FailureKind, JobResult, LinearDetail, LinearRecord, MaxRealPart, NonlinearMethod,
    NonlinearRecord,
};
use serde_json::{Value, json};

use crate::common::{parse, small_design};

/// Linear "critical speed" v = 100 + k1/1e5 + c4/1e4 km/h (+ crosswind·2 km/h per m/s, just to
/// make situations differ); nonlinear = 0.8 × the linear result it is given. Case 3 fails with
/// an error in every analysis; case 5 panics in the nonlinear analysis.
pub(crate) struct Analytic {
    pub(crate) calls: AtomicUsize,
}

impl Analytic {
    pub(crate) fn new() -> Self {
        Self {
            calls: AtomicUsize::new(0),
        }
    }
}

pub(crate) fn expected_linear(p: &BTreeMap<String, f64>, wind: Option<f64>) -> f64 {
    100.0
        + p["primary.longitudinal_stiffness"] / 1e5
        + p["yaw_damper.damping"] / 1e4
        + 2.0 * wind.unwrap_or(0.0)
}

impl JobSolver for Analytic {
    fn solve(
        &self,
        job: &JobInput,
        linear: Option<&LinearRecord>,
    ) -> Result<JobOutput, JobFailure> {
        self.calls.fetch_add(1, Ordering::SeqCst);
        let fail = |m: &str| JobFailure::new(FailureKind::Solver, m);
        if job.case == 3 {
            return Err(fail(&format!("no convergence for case {}", job.case)));
        }
        let result = match job.analysis {
            Analysis::Linear => JobResult::Linear(LinearRecord::critical(
                expected_linear(&job.parameters, job.situation.crosswind_ms),
                1500.0,
            )),
            Analysis::Nonlinear => {
                if job.case == 5 {
                    panic!("index out of bounds in case 5");
                }
                let linear = linear.ok_or_else(|| fail("nonlinear job given no linear result"))?;
                let v = linear
                    .critical_speed_kmh
                    .ok_or_else(|| fail("linear speed missing"))?;
                JobResult::Nonlinear(NonlinearRecord::critical(
                    0.8 * v,
                    NonlinearMethod::PathFollowing,
                ))
            }
            Analysis::Assessment => return Err(fail("the test solver has no assessment")),
        };
        let speed = result.critical_speed_kmh().unwrap_or(f64::NAN);
        // A detail file that carries the speed, so the test can find it there.
        let detail = Detail::Linear(LinearDetail {
            root_locus: None,
            max_real_part: Some(MaxRealPart {
                speeds_kmh: vec![speed],
                values: vec![0.0],
            }),
            hunting: None,
        });
        Ok(JobOutput {
            result,
            detail: Some(detail),
            stats: json!({ "iterations": job.case }),
        })
    }
}

fn options(threads: usize, resume: bool) -> RunOptions {
    RunOptions {
        threads,
        mode: if resume {
            RunMode::Resume
        } else {
            RunMode::New
        },
        program: "test".into(),
        version: "0".into(),
        confirm: false,
    }
}

fn go(design: &Design, solver: &Analytic, dir: &Path, threads: usize, resume: bool) -> RunSummary {
    run(design, solver, dir, &options(threads, resume), &NoProgress).unwrap()
}

fn lines(dir: &Path) -> Vec<Value> {
    std::fs::read_to_string(dir.join("jobs.jsonl"))
        .unwrap()
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect()
}

#[test]
fn jobs_jsonl_holds_every_job_with_the_analytic_answer() {
    let design = parse(&small_design()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let solver = Analytic::new();
    let summary = go(&design, &solver, tmp.path(), 2, false);
    // 9 cases × 2 situations × 2 analyses.
    assert_eq!(summary.counts.total, 36);
    // Case 3: 2 situations × 2 analyses fail; case 5: 2 nonlinear panics.
    assert_eq!(summary.counts.failed, 6);
    let records = lines(tmp.path());
    assert_eq!(records.len(), 36);
    for r in &records {
        let case = r["case"].as_u64().unwrap() as usize;
        let values: BTreeMap<String, f64> = serde_json::from_value(r["values"].clone()).unwrap();
        let wind = if r["situation"] == "A" {
            None
        } else {
            Some(5.4)
        };
        let c = &design.cases[case - 1];
        assert_eq!(r["levels"], json!(c.levels));
        assert_eq!(values, design.parameters(c));
        match (case, r["analysis"].as_str().unwrap()) {
            (3, _) => {
                assert_eq!(r["status"], "failed");
                assert_eq!(r["error"], "no convergence for case 3");
                assert!(r["result"].is_null());
            }
            (5, "nonlinear") => {
                assert_eq!(r["status"], "failed");
                assert!(
                    r["error"]
                        .as_str()
                        .unwrap()
                        .contains("panicked: index out of bounds in case 5")
                );
            }
            (_, analysis) => {
                assert_eq!(r["status"], "ok");
                let v = expected_linear(&values, wind)
                    * if analysis == "nonlinear" { 0.8 } else { 1.0 };
                assert_eq!(r["result"]["critical_speed_kmh"].as_f64().unwrap(), v);
                let detail: Value = serde_json::from_str(
                    &std::fs::read_to_string(
                        tmp.path()
                            .join("detail")
                            .join(format!("{}.json", r["job_id"].as_str().unwrap())),
                    )
                    .unwrap(),
                )
                .unwrap();
                assert_eq!(
                    detail["max_real_part"]["speeds_kmh"][0].as_f64().unwrap(),
                    v
                );
            }
        }
        assert_eq!(r["input_hash"].as_str().unwrap().len(), 64);
        assert!(r["wall_time_s"].as_f64().unwrap() >= 0.0);
        chrono::DateTime::parse_from_rfc3339(r["finished_at"].as_str().unwrap()).unwrap();
    }
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("manifest.json")).unwrap())
            .unwrap();
    assert_eq!(
        manifest["jobs"],
        json!({ "total": 36, "ok": 30, "failed": 6, "skipped": 0 })
    );
    assert_eq!(manifest["threads"], 2);
    let resolved: Value = serde_json::from_str(
        &std::fs::read_to_string(tmp.path().join("design.resolved.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(resolved["array"]["name"], "L9(3^4)");
    assert_eq!(resolved["cases"].as_array().unwrap().len(), 9);
    assert_eq!(resolved["situations"][0]["crosswind_ms"], Value::Null);
}

#[test]
fn resume_skips_identical_jobs_and_recomputes_changed_or_failed_ones() {
    let design = parse(&small_design()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    go(&design, &Analytic::new(), tmp.path(), 2, false);

    // Same design: only the 6 failed jobs are run again.
    let solver = Analytic::new();
    let summary = go(&design, &solver, tmp.path(), 2, true);
    assert_eq!(solver.calls.load(Ordering::SeqCst), 6);
    assert_eq!(summary.counts.skipped, 30);

    // Changing level 3 of k1 changes the inputs of the 3 cases at that level (7, 8, 9 in L9):
    // 3 cases × 2 situations × 2 analyses = 12 jobs, plus the 6 failing ones.
    let mut changed = small_design();
    changed["factors"][0]["levels"][2] = json!(1.5e7);
    let changed = parse(&changed).unwrap();
    let solver = Analytic::new();
    let summary = go(&changed, &solver, tmp.path(), 2, true);
    assert_eq!(solver.calls.load(Ordering::SeqCst), 18);
    assert_eq!(summary.counts.skipped, 18);
    let r = &summary.records["c07-A-linear"];
    assert_eq!(r.values["primary.longitudinal_stiffness"], 1.5e7);
    assert_eq!(
        r.result.as_ref().unwrap().critical_speed_kmh().unwrap(),
        expected_linear(&r.values, None)
    );

    // Changing the solver settings changes every job.
    let mut settings = small_design();
    settings["factors"][0]["levels"][2] = json!(1.5e7);
    settings["solver"] = json!({ "tolerance": 1e-8 });
    let solver = Analytic::new();
    go(&parse(&settings).unwrap(), &solver, tmp.path(), 2, true);
    assert_eq!(solver.calls.load(Ordering::SeqCst), 36);

    // Without --resume a run on a directory that holds one is refused: nothing is solved and
    // nothing on disk changes.
    let before = std::fs::read(tmp.path().join("jobs.jsonl")).unwrap();
    let solver = Analytic::new();
    let err = run(
        &design,
        &solver,
        tmp.path(),
        &options(1, false),
        &NoProgress,
    )
    .unwrap_err();
    assert!(
        matches!(err, DesignError::ExistingRun { records: 96, .. }),
        "{err}"
    );
    let text = err.to_string();
    assert!(
        text.contains("--resume") && text.contains("--fresh"),
        "{text}"
    );
    assert_eq!(solver.calls.load(Ordering::SeqCst), 0);
    assert_eq!(
        std::fs::read(tmp.path().join("jobs.jsonl")).unwrap(),
        before
    );
}

#[test]
fn a_fresh_run_moves_the_earlier_one_aside_whole_and_never_mixes_them() {
    let design = parse(&small_design()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    go(&design, &Analytic::new(), tmp.path(), 2, false);
    let first = std::fs::read(tmp.path().join("jobs.jsonl")).unwrap();
    let fresh = || RunOptions {
        mode: RunMode::Fresh,
        ..options(2, false)
    };
    let solver = Analytic::new();
    run(&design, &solver, tmp.path(), &fresh(), &NoProgress).unwrap();
    assert_eq!(
        solver.calls.load(Ordering::SeqCst),
        36,
        "everything solved again"
    );
    assert_eq!(lines(tmp.path()).len(), 36, "the new journal holds one run");
    let kept = tmp.path().join("previous/1");
    assert_eq!(std::fs::read(kept.join("jobs.jsonl")).unwrap(), first);
    for f in ["table.csv", "manifest.json", "design.resolved.json"] {
        assert!(kept.join(f).is_file(), "{f}");
    }
    assert!(kept.join("detail/c01-A-linear.json").is_file());
    // A second fresh run keeps the first one's archive and adds another.
    run(&design, &Analytic::new(), tmp.path(), &fresh(), &NoProgress).unwrap();
    assert_eq!(std::fs::read(kept.join("jobs.jsonl")).unwrap(), first);
    assert!(tmp.path().join("previous/2/jobs.jsonl").is_file());
}

#[test]
fn nonlinear_runs_with_the_stored_linear_result_when_only_it_is_missing() {
    let design = parse(&small_design()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    go(&design, &Analytic::new(), tmp.path(), 2, false);
    // Drop the nonlinear records: the resumed nonlinear jobs must get the skipped linear result.
    let path = tmp.path().join("jobs.jsonl");
    let kept: String = std::fs::read_to_string(&path)
        .unwrap()
        .lines()
        .filter(|l| !l.contains("\"analysis\":\"nonlinear\""))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&path, kept).unwrap();
    let summary = go(&design, &Analytic::new(), tmp.path(), 2, true);
    let r = &summary.records["c02-B-nonlinear"];
    assert_eq!(r.status, JobStatus::Ok);
    assert_eq!(
        r.result.as_ref().unwrap().critical_speed_kmh().unwrap(),
        0.8 * expected_linear(&r.values, Some(5.4))
    );
}

#[test]
fn one_and_two_threads_give_identical_results_bit_for_bit() {
    let design = parse(&small_design()).unwrap();
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let one = go(&design, &Analytic::new(), a.path(), 1, false);
    let two = go(&design, &Analytic::new(), b.path(), 2, false);
    let strip = |s: &RunSummary| -> Vec<(String, Option<JobResult>, Option<String>, String)> {
        s.records
            .values()
            .map(|r| {
                (
                    r.job_id.clone(),
                    r.result.clone(),
                    r.error.clone(),
                    r.input_hash.clone(),
                )
            })
            .collect()
    };
    assert_eq!(strip(&one), strip(&two));
    for file in ["table.csv", "table.parquet"] {
        assert_eq!(
            std::fs::read(a.path().join(file)).unwrap(),
            std::fs::read(b.path().join(file)).unwrap(),
            "{file}"
        );
    }
}

#[test]
fn table_has_one_row_per_case_and_situation_with_the_documented_columns() {
    let design = parse(&small_design()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    go(&design, &Analytic::new(), tmp.path(), 2, false);
    let csv = std::fs::read_to_string(tmp.path().join("table.csv")).unwrap();
    let mut rows = csv.lines();
    assert_eq!(
        rows.next().unwrap(),
        "case,situation,k1,c4,c6,linear_critical_speed_kmh,linear_outcome,linear_method,\
         linear_status,nonlinear_critical_speed_kmh,nonlinear_outcome,nonlinear_method,\
         nonlinear_status,nonlinear_sum_y_exceeded_kmh,nonlinear_max_sum_y_ratio"
    );
    let rows: Vec<Vec<&str>> = rows.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 18);
    // Case 3 failed in every analysis; case 5's nonlinear panicked.
    assert_eq!(rows[4][..3], ["3", "A", "1"]);
    assert_eq!(
        (rows[4][5], rows[4][8], rows[4][12]),
        ("", "failed", "failed")
    );
    assert_eq!((rows[8][8], rows[8][12]), ("ok", "failed"));
    // A linear result has no `method` (always the eigenvalue scan): its column is empty; the
    // nonlinear one names its method.
    assert_eq!((rows[0][7], rows[0][11]), ("", "path_following"));
    assert_eq!(rows[0][6], "critical");

    let file = std::fs::File::open(tmp.path().join("table.parquet")).unwrap();
    use polars::prelude::SerReader;
    let df = polars::prelude::ParquetReader::new(file).finish().unwrap();
    assert_eq!(df.height(), 18);
    assert_eq!(df.width(), 15);
    let speeds = df
        .column("linear_critical_speed_kmh")
        .unwrap()
        .f64()
        .unwrap()
        .clone();
    assert_eq!(speeds.null_count(), 2);
}

#[test]
fn a_partial_last_line_is_tolerated_and_moved_aside() {
    let design = parse(&small_design()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    go(&design, &Analytic::new(), tmp.path(), 2, false);
    let path = tmp.path().join("jobs.jsonl");
    let complete = std::fs::read(&path).unwrap();
    let mut before = complete.clone();
    // A crash in the middle of a write leaves a truncated line without a newline.
    let torn = b"{\"job_id\":\"c01-A-lin";
    before.extend_from_slice(torn);
    std::fs::write(&path, &before).unwrap();
    let solver = Analytic::new();
    let summary = go(&design, &solver, tmp.path(), 2, true);
    // Reported once, and its job solved again ...
    assert_eq!(summary.unreadable_lines, vec![37]);
    assert_eq!(solver.calls.load(Ordering::SeqCst), 6);
    // ... and moved to jobs.jsonl.torn (issue 30): the complete records stay byte for byte,
    // the new ones follow them, and a later run has nothing to warn about.
    let after = std::fs::read(&path).unwrap();
    assert_eq!(
        &after[..complete.len()],
        complete.as_slice(),
        "complete records unchanged"
    );
    assert_eq!(lines(tmp.path()).len(), 36 + 6);
    let aside = std::fs::read(tmp.path().join("jobs.jsonl.torn")).unwrap();
    assert_eq!(&aside[..torn.len()], torn);
    let again = go(&design, &Analytic::new(), tmp.path(), 2, true);
    assert!(
        again.unreadable_lines.is_empty(),
        "{:?}",
        again.unreadable_lines
    );
}

#[test]
fn the_resolved_design_on_disk_is_the_contracts_type_and_reads_back_whole() {
    let design = parse(&small_design()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    go(&design, &Analytic::new(), tmp.path(), 2, false);
    let text = std::fs::read_to_string(tmp.path().join(hunting_results::RESOLVED_DESIGN)).unwrap();
    let back: hunting_results::ResolvedDesign = serde_json::from_str(&text).unwrap();
    assert_eq!(back, design.resolved());
    // What the report needs from it: the array's rows as cases, the factors' SI levels.
    assert_eq!(back.cases.len(), 9);
    assert_eq!(back.factors[0].levels, vec![1.0e7, 1.2e7, 1.4e7]);
    assert_eq!(back.analyses, vec![Analysis::Linear, Analysis::Nonlinear]);
    assert_eq!(back.threads, Some(2));
}

/// A solver that never fails and counts its warm-ups, and the jobs that started before one.
struct Warming {
    warm_ups: AtomicUsize,
    on_pool: AtomicUsize,
    cold_jobs: AtomicUsize,
    calls: AtomicUsize,
}

impl JobSolver for Warming {
    fn solve(
        &self,
        job: &JobInput,
        _linear: Option<&LinearRecord>,
    ) -> Result<JobOutput, JobFailure> {
        self.calls.fetch_add(1, Ordering::SeqCst);
        if self.warm_ups.load(Ordering::SeqCst) == 0 {
            self.cold_jobs.fetch_add(1, Ordering::SeqCst);
        }
        let result = match job.analysis {
            Analysis::Linear => JobResult::Linear(LinearRecord::critical(300.0, 1500.0)),
            Analysis::Nonlinear => JobResult::Nonlinear(NonlinearRecord::critical(
                250.0,
                NonlinearMethod::PathFollowing,
            )),
            Analysis::Assessment => {
                return Err(JobFailure::new(
                    FailureKind::Solver,
                    "the test solver has no assessment",
                ));
            }
        };
        Ok(JobOutput {
            result,
            detail: None,
            stats: json!({}),
        })
    }

    fn warm_up(&self) {
        self.warm_ups.fetch_add(1, Ordering::SeqCst);
        let worker = std::thread::current()
            .name()
            .is_some_and(|n| n.starts_with(hunting_design::WORKER_THREAD_PREFIX));
        if worker {
            self.on_pool.fetch_add(1, Ordering::SeqCst);
        }
    }
}

/// `JobSolver::warm_up` runs once per run with work to do, on the run's pool, before any job;
/// a resumed run with nothing left to solve does not run it.
#[test]
fn the_warm_up_runs_once_on_the_pool_before_the_jobs_and_not_when_nothing_is_left() {
    let design = parse(&small_design()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let solver = Warming {
        warm_ups: AtomicUsize::new(0),
        on_pool: AtomicUsize::new(0),
        cold_jobs: AtomicUsize::new(0),
        calls: AtomicUsize::new(0),
    };
    run(
        &design,
        &solver,
        tmp.path(),
        &options(2, false),
        &NoProgress,
    )
    .unwrap();
    assert_eq!(solver.warm_ups.load(Ordering::SeqCst), 1);
    assert_eq!(solver.on_pool.load(Ordering::SeqCst), 1);
    assert_eq!(solver.cold_jobs.load(Ordering::SeqCst), 0);
    assert_eq!(solver.calls.load(Ordering::SeqCst), 36);
    let summary = run(&design, &solver, tmp.path(), &options(2, true), &NoProgress).unwrap();
    assert_eq!(summary.counts.skipped, 36);
    assert_eq!(
        solver.warm_ups.load(Ordering::SeqCst),
        1,
        "nothing left: no warm-up"
    );
    assert_eq!(solver.calls.load(Ordering::SeqCst), 36);
}
