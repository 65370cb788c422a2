//! End-to-end `hunting run` through the real binary.

use crate::support::{hunting, root};

#[test]
fn run_smoke_writes_every_output_and_fails_while_the_solver_is_not_wired() {
    let results = tempfile::tempdir().unwrap();
    let dir = results.path().to_str().unwrap();
    let out = hunting(
        &root(),
        &["run", "smoke", "--threads", "2", "--results", dir],
    );
    // Every job fails with the placeholder solver, so the exit code is non-zero.
    assert_eq!(out.code, 1, "{}", out.stderr);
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
        assert_eq!(r["status"], "failed");
        assert_eq!(r["error"], "dynamics solver not wired yet");
    }
    let csv = std::fs::read_to_string(smoke.join("table.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 18);
    assert!(smoke.join("table.parquet").is_file());
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(smoke.join("manifest.json")).unwrap())
            .unwrap();
    assert_eq!(manifest["jobs"]["failed"], 18);
    assert_eq!(manifest["version"], env!("CARGO_PKG_VERSION"));
    let resumed = hunting(
        &root(),
        &["run", "designs/smoke.json", "--resume", "--results", dir],
    );
    assert_eq!(resumed.code, 1);
    assert_eq!(
        std::fs::read_to_string(smoke.join("jobs.jsonl"))
            .unwrap()
            .lines()
            .count(),
        36,
        "failed jobs rerun"
    );
}

#[test]
fn help_for_each_subcommand() {
    for args in [
        &["--help"][..],
        &["run", "--help"],
        &["validate", "--help"],
        &["arrays", "show", "--help"],
    ] {
        let out = hunting(&root(), args);
        assert_eq!(out.code, 0);
        assert!(out.stdout.contains("Usage: hunting"), "{}", out.stdout);
    }
}
