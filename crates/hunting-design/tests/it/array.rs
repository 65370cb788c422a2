//! Job arrays with the analytic solver of `pipeline.rs` (case 3 fails, case 5's nonlinear job
//! panics): the plan keeps chains whole, tasks solve into shards, `collect` gives the table of
//! a local run, lists failed jobs by task, and refuses shards of another build.

use std::collections::BTreeSet;
use std::sync::atomic::Ordering;

use hunting_design::{
    ArrayOptions, ArrayPlan, DesignError, JobStatus, NoProgress, RunOptions, TaskOptions, collect,
    finished_jobs, plan, run, run_task,
};

use crate::common::{parse, small_design};
use crate::pipeline::Analytic;

fn options(code: &str) -> ArrayOptions {
    ArrayOptions {
        chunk: 5,
        threads: 2,
        program: "test".into(),
        version: "0".into(),
        code: code.into(),
    }
}

fn task(task: usize, code: &str) -> TaskOptions {
    TaskOptions {
        task,
        threads: 2,
        code: code.into(),
    }
}

#[test]
fn tasks_and_collect_give_the_local_table_and_name_failed_jobs_by_task() {
    let design = parse(&small_design()).unwrap();
    let chains = plan(&design);
    let array = ArrayPlan::new(&design, &chains, &options("build-1"));
    // 18 chains of 2 jobs (linear, nonlinear); chunk 5 → 2 chains (4 jobs) per task.
    assert_eq!(array.tasks.len(), 9);
    assert_eq!(array.total_jobs, 36);
    let mut seen = BTreeSet::new();
    for t in &array.tasks {
        assert!(t.jobs.len() <= 5);
        for j in &t.jobs {
            assert!(seen.insert(j.job_id.clone()), "{} in two tasks", j.job_id);
            // The nonlinear job sits in the task of its linear job.
            let linear = j.job_id.replace("nonlinear", "linear");
            assert_eq!(array.task_of(&linear), Some(t.task));
        }
    }
    assert_eq!(seen.len(), 36);

    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("array");
    array.write(&dir).unwrap();
    let array = ArrayPlan::read(&dir).unwrap();
    let solver = Analytic::new();
    for t in 0..array.tasks.len() {
        let summary = run_task(
            &design,
            &solver,
            &dir,
            &array,
            &task(t, "build-1"),
            &NoProgress,
        )
        .unwrap();
        assert_eq!(summary.counts.total, 4);
    }
    assert_eq!(solver.calls.load(Ordering::SeqCst), 36);
    assert_eq!(finished_jobs(&dir, &array).unwrap(), 36);

    let collected = collect(&design, &dir, &array).unwrap();
    assert_eq!(
        (
            collected.counts.ok,
            collected.counts.failed,
            collected.counts.missing
        ),
        (30, 6, 0)
    );
    // Case 3 (chains c03-A, c03-B: task 2) fails everywhere; case 5's nonlinear jobs (task 4)
    // panic.
    let failed: BTreeSet<(String, usize)> = collected
        .failed
        .iter()
        .map(|u| (u.job_id.clone(), u.task))
        .collect();
    assert!(failed.contains(&("c03-A-linear".to_string(), 2)));
    assert!(failed.contains(&("c05-B-nonlinear".to_string(), 4)));
    assert_eq!(collected.tasks_to_rerun(), vec![2, 4]);

    let local = tmp.path().join("local");
    let opts = RunOptions {
        threads: 2,
        mode: hunting_design::RunMode::New,
        program: "test".into(),
        version: "0".into(),
        confirm: false,
    };
    run(&design, &Analytic::new(), &local, &opts, &NoProgress).unwrap();
    for file in ["table.csv", "table.parquet"] {
        assert_eq!(
            std::fs::read(dir.join(file)).unwrap(),
            std::fs::read(local.join(file)).unwrap(),
            "{file}"
        );
    }

    // A re-run task solves only its failed jobs again; an all-ok task solves nothing.
    let again = Analytic::new();
    let summary = run_task(
        &design,
        &again,
        &dir,
        &array,
        &task(2, "build-1"),
        &NoProgress,
    )
    .unwrap();
    assert_eq!(summary.counts.skipped, 0);
    run_task(
        &design,
        &again,
        &dir,
        &array,
        &task(0, "build-1"),
        &NoProgress,
    )
    .unwrap();
    assert_eq!(again.calls.load(Ordering::SeqCst), 4);
    let collected = collect(&design, &dir, &array).unwrap();
    assert_eq!(collected.counts.failed, 6);
    let lines = std::fs::read_to_string(dir.join("jobs.jsonl")).unwrap();
    assert_eq!(
        lines.lines().count(),
        36 + 4,
        "a re-run job keeps both records"
    );
    assert_eq!(
        std::fs::read(dir.join("table.csv")).unwrap(),
        std::fs::read(local.join("table.csv")).unwrap()
    );
    assert_eq!(collected.records["c01-A-linear"].status, JobStatus::Ok);
}

#[test]
fn another_build_is_refused_by_tasks_and_by_collect() {
    let design = parse(&small_design()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let old = ArrayPlan::new(&design, &plan(&design), &options("build-1"));
    old.write(dir).unwrap();
    run_task(
        &design,
        &Analytic::new(),
        dir,
        &old,
        &task(0, "build-1"),
        &NoProgress,
    )
    .unwrap();
    assert_eq!(collect(&design, dir, &old).unwrap().counts.ok, 4);

    // A task started by another build does not run.
    let err = run_task(
        &design,
        &Analytic::new(),
        dir,
        &old,
        &task(1, "build-2"),
        &NoProgress,
    )
    .unwrap_err();
    assert!(
        matches!(err, DesignError::PlanMismatch { what, .. } if what.contains("build")),
        "{err}"
    );
    // Nor one for a design that changed after submission.
    let mut changed = small_design();
    changed["factors"][0]["levels"][0] = serde_json::json!(1.1e7);
    let changed = parse(&changed).unwrap();
    let err = run_task(
        &changed,
        &Analytic::new(),
        dir,
        &old,
        &task(1, "build-1"),
        &NoProgress,
    )
    .unwrap_err();
    assert!(err.to_string().contains("another design"), "{err}");
    // No such task.
    let err = run_task(
        &design,
        &Analytic::new(),
        dir,
        &old,
        &task(9, "build-1"),
        &NoProgress,
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            DesignError::TaskOutOfRange {
                task: 9,
                tasks: 9,
                ..
            }
        ),
        "{err}"
    );

    // A plan whose input hash is not the job's (edited by hand, or made by other code).
    let mut edited = old.clone();
    edited.tasks[1].jobs[0].input_hash = "0123".into();
    let err = run_task(
        &design,
        &Analytic::new(),
        dir,
        &edited,
        &task(1, "build-1"),
        &NoProgress,
    )
    .unwrap_err();
    assert!(
        matches!(&err, DesignError::InputChanged { planned, .. } if planned == "0123"),
        "{err}"
    );

    // Resubmitted by a new build: the old shard's records are refused, not mixed in, and the
    // task solves its jobs again.
    let new = ArrayPlan::new(&design, &plan(&design), &options("build-2"));
    new.write(dir).unwrap();
    let collected = collect(&design, dir, &new).unwrap();
    assert_eq!(collected.counts.missing, 36);
    assert_eq!(collected.shards[0].refused.values().sum::<usize>(), 4);
    // The old build's collected jobs.jsonl is moved aside, not lost.
    let aside = collected.moved_jobs_jsonl.clone().expect("moved aside");
    assert_eq!(std::fs::read_to_string(aside).unwrap().lines().count(), 4);
    let solver = Analytic::new();
    run_task(
        &design,
        &solver,
        dir,
        &new,
        &task(0, "build-2"),
        &NoProgress,
    )
    .unwrap();
    assert_eq!(solver.calls.load(Ordering::SeqCst), 4);
    let collected = collect(&design, dir, &new).unwrap();
    assert_eq!(collected.counts.missing, 32);
    assert!(
        collected.moved_jobs_jsonl.is_none(),
        "nothing lost this time"
    );
}
