//! End-to-end `hunting run` through the real binary.

use crate::support::{hunting, root};

#[test]
fn run_smoke_writes_every_output_and_resume_skips_finished_jobs() {
    let results = tempfile::tempdir().unwrap();
    let dir = results.path().to_str().unwrap();
    let reports = results.path().join("reports");
    let out = hunting(
        &root(),
        &[
            "run",
            "smoke",
            "--threads",
            "2",
            "--results",
            dir,
            "--report",
            reports.to_str().unwrap(),
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(
        out.stderr.contains("[18/18]"),
        "plain progress lines when stderr is not a terminal: {}",
        out.stderr
    );
    let smoke = results.path().join("smoke");
    let jobs = std::fs::read_to_string(smoke.join("jobs.jsonl")).unwrap();
    assert_eq!(jobs.lines().count(), 18);
    for line in jobs.lines() {
        let r: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(r["status"], "ok", "{line}");
        // A linear critical speed is inside the search range (50-1600 km/h by default) or
        // reported as stable to the limit, never a number outside it.
        match r["result"]["outcome"].as_str() {
            Some("critical") => {
                let v = r["result"]["critical_speed_kmh"].as_f64().unwrap();
                assert!((50.0..=1600.0).contains(&v), "{line}");
            }
            Some("stable_to_limit") => assert!(r["result"]["critical_speed_kmh"].is_null()),
            other => panic!("unexpected outcome {other:?}: {line}"),
        }
        let detail = smoke
            .join("detail")
            .join(format!("{}.json", r["job_id"].as_str().unwrap()));
        assert!(detail.is_file(), "detail file of {}", r["job_id"]);
    }
    let csv = std::fs::read_to_string(smoke.join("table.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 18);
    assert!(smoke.join("table.parquet").is_file());
    assert!(smoke.join("vehicle.json").is_file());
    assert!(reports.join("smoke").join("index.html").is_file());
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(smoke.join("manifest.json")).unwrap())
            .unwrap();
    assert_eq!(manifest["jobs"]["ok"], 18);
    assert_eq!(manifest["version"], env!("CARGO_PKG_VERSION"));
    let resumed = hunting(
        &root(),
        &["run", "designs/smoke.json", "--resume", "--results", dir],
    );
    assert_eq!(resumed.code, 0, "{}", resumed.stderr);
    assert_eq!(
        std::fs::read_to_string(smoke.join("jobs.jsonl"))
            .unwrap()
            .lines()
            .count(),
        18,
        "finished jobs with identical inputs are skipped"
    );
}

#[test]
fn bad_solver_settings_are_rejected_before_any_job_runs() {
    let dir = tempfile::tempdir().unwrap();
    let design = dir.path().join("bad.json");
    let text = std::fs::read_to_string(root().join("designs/smoke.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["solver"] = serde_json::json!({ "linear": { "speed_max": 2000 } });
    std::fs::write(&design, v.to_string()).unwrap();
    let results = dir.path().join("results");
    let out = hunting(
        &root(),
        &[
            "run",
            design.to_str().unwrap(),
            "--results",
            results.to_str().unwrap(),
        ],
    );
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(
        out.stderr.contains("unknown field `speed_max`"),
        "{}",
        out.stderr
    );
    assert!(out.stderr.contains("bad.json"), "{}", out.stderr);
    assert!(!results.join("smoke").join("jobs.jsonl").exists());
}

#[test]
fn help_for_each_subcommand() {
    for args in [
        &["--help"][..],
        &["run", "--help"],
        &["validate", "--help"],
        &["arrays", "show", "--help"],
        &["report", "--help"],
        &["run-task", "--help"],
        &["collect", "--help"],
        &["contact", "--help"],
        &["linear", "--help"],
        &["nonlinear", "--help"],
        &["simulate", "--help"],
        &["vehicle", "show", "--help"],
    ] {
        let out = hunting(&root(), args);
        assert_eq!(out.code, 0);
        assert!(out.stdout.contains("Usage: hunting"), "{}", out.stdout);
    }
}
