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

    // A plain run on a directory that holds a run is refused, exit 2, and changes nothing.
    let before = std::fs::read(smoke.join("jobs.jsonl")).unwrap();
    let plain = hunting(&root(), &["run", "smoke", "--results", dir]);
    assert_eq!(plain.code, 2, "{}", plain.stderr);
    for word in ["already holds a run", "--resume", "--fresh"] {
        assert!(plain.stderr.contains(word), "{word}: {}", plain.stderr);
    }
    assert_eq!(std::fs::read(smoke.join("jobs.jsonl")).unwrap(), before);

    // --fresh moves the earlier run aside whole and writes one run's records.
    let fresh = hunting(&root(), &["run", "smoke", "--fresh", "--results", dir]);
    assert_eq!(fresh.code, 0, "{}", fresh.stderr);
    assert!(
        fresh.stdout.contains("earlier run moved to"),
        "{}",
        fresh.stdout
    );
    let previous = smoke.join("previous").join("1");
    assert_eq!(std::fs::read(previous.join("jobs.jsonl")).unwrap(), before);
    assert!(previous.join("vehicle.json").is_file());
    assert!(previous.join("detail").is_dir());
    let lines = std::fs::read_to_string(smoke.join("jobs.jsonl")).unwrap();
    assert_eq!(lines.lines().count(), 18);
}

/// The three exit codes of `--help`: 0 all done, 1 some jobs failed, 2 bad input or usage.
#[test]
fn exit_codes_are_0_when_done_1_when_jobs_failed_2_for_bad_input() {
    let help = hunting(&root(), &["--help"]);
    assert_eq!(help.code, 0);
    for line in [
        "Exit status:",
        "0  everything",
        "1  some jobs failed",
        "2  bad input",
    ] {
        assert!(help.stdout.contains(line), "{line}: {}", help.stdout);
    }
    // 1: a linear search range that starts above the critical speed fails every job there
    // with an out-of-range failure (the default car's is ~ 400-500 km/h).
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("designs/smoke.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["solver"] = serde_json::json!({ "linear": { "speed_min_kmh": 1000, "speed_max_kmh": 1100 } });
    v["situations"] =
        serde_json::json!([{ "name": "A", "label": "no wind", "crosswind_ms": null }]);
    let design = dir.path().join("high.json");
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
    assert_eq!(out.code, 1, "{}", out.stderr);
    let jobs = std::fs::read_to_string(results.join("smoke/jobs.jsonl")).unwrap();
    assert_eq!(jobs.lines().count(), 9);
    for line in jobs.lines() {
        let r: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(r["status"], "failed", "{line}");
        assert_eq!(r["failure"], "out_of_range", "{line}");
    }
    // 2: usage (an unknown flag) and bad input (a missing design file).
    assert_eq!(
        hunting(&root(), &["run", "smoke", "--no-such-flag"]).code,
        2
    );
    let missing = hunting(&root(), &["run", "designs/no-such-design.json"]);
    assert_eq!(missing.code, 2, "{}", missing.stderr);
    assert!(
        missing.stderr.contains("no-such-design.json"),
        "{}",
        missing.stderr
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

/// One writer per results directory (issue 43): while a run holds the folder's lock a second
/// run, a `--resume` and a `report` are refused with exit 2, naming the holder's process id, and
/// write nothing; the journal then has each job once. A run killed with SIGKILL leaves no lock
/// behind (the kernel drops it with the process): `--resume` goes on at once.
#[test]
fn a_second_writer_is_refused_and_a_killed_run_leaves_no_lock() {
    use std::process::{Command, Stdio};
    let results = tempfile::tempdir().unwrap();
    let dir = results.path().to_str().unwrap();
    let folder = results.path().join("smoke-nonlinear");
    let lock = folder.join(hunting_design::LOCK_FILE);
    let start = || {
        Command::new(env!("CARGO_BIN_EXE_hunting"))
            .args(["run", "smoke-nonlinear", "--threads", "1", "--results", dir])
            .current_dir(root())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap()
    };
    let wait_for_lock = || {
        let t0 = std::time::Instant::now();
        while !std::fs::read_to_string(&lock).is_ok_and(|s| s.contains("process")) {
            assert!(t0.elapsed().as_secs() < 60, "the run never took its lock");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
    };
    let mut first = start();
    wait_for_lock();
    for args in [
        vec!["run", "smoke-nonlinear", "--results", dir],
        vec!["run", "smoke-nonlinear", "--resume", "--results", dir],
    ] {
        let out = hunting(&root(), &args);
        assert_eq!(out.code, 2, "{args:?}: {}", out.stderr);
        assert!(
            out.stderr.contains("is in use by process")
                && out.stderr.contains(&first.id().to_string()),
            "{args:?}: {}",
            out.stderr
        );
    }
    let out = hunting(
        &root(),
        &["report", folder.to_str().unwrap(), "--reports", dir],
    );
    assert_eq!(out.code, 2, "report: {}", out.stderr);
    assert!(first.wait().unwrap().success());
    let journal = std::fs::read_to_string(folder.join("jobs.jsonl")).unwrap();
    let mut ids: Vec<String> = journal
        .lines()
        .map(|l| hunting_results::JobRecord::from_line(l).unwrap().job_id)
        .collect();
    let n = ids.len();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), n, "a job recorded twice:\n{journal}");

    // A run killed mid-way leaves its lock file but not its lock.
    let out = hunting(
        &root(),
        &[
            "run",
            "smoke-nonlinear",
            "--fresh",
            "--threads",
            "1",
            "--results",
            dir,
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    let _ = std::fs::remove_file(&lock);
    let mut killed = Command::new(env!("CARGO_BIN_EXE_hunting"))
        .args([
            "run",
            "smoke-nonlinear",
            "--fresh",
            "--threads",
            "1",
            "--results",
            dir,
        ])
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for_lock();
    killed.kill().unwrap();
    killed.wait().unwrap();
    let out = hunting(
        &root(),
        &["run", "smoke-nonlinear", "--resume", "--results", dir],
    );
    assert_eq!(out.code, 0, "after a SIGKILL: {}", out.stderr);
}

/// A command line that never crashes (issue 43): every numeric flag of every one-car
/// subcommand, given NaN, ±inf, 0, a negative number or 1e300, ends with exit 0, 1 or 2 and a
/// message, never a panic, an abort or a signal. Negative numbers reach the range check, not the
/// argument parser's "unexpected argument".
#[test]
fn numeric_flags_never_crash_the_command_line() {
    let out_dir = tempfile::tempdir().unwrap();
    let o = out_dir.path().to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["linear", "--out", o], "--crosswind"),
        (
            vec!["simulate", "--duration-s", "0.05", "--out", o],
            "--speed-kmh",
        ),
        (
            vec![
                "simulate",
                "--speed-kmh",
                "300",
                "--duration-s",
                "0.05",
                "--out",
                o,
            ],
            "--disturbance-mm",
        ),
        (
            vec!["simulate", "--speed-kmh", "300", "--out", o],
            "--duration-s",
        ),
        (
            vec![
                "simulate",
                "--speed-kmh",
                "300",
                "--duration-s",
                "0.05",
                "--out",
                o,
            ],
            "--output-interval-s",
        ),
        (
            vec!["track", "--track", "german-low", "--out", o],
            "--length-km",
        ),
        (
            vec![
                "assess",
                "--track",
                "german-low",
                "--length-km",
                "0.3",
                "--out",
                o,
            ],
            "--speed-kmh",
        ),
        (vec!["contact", "--out", o], "--inclination"),
        (vec!["contact", "--out", o], "--gauge-mm"),
        (vec!["contact", "--out", o], "--flange-back-mm"),
        (vec!["contact", "--out", o], "--radius-mm"),
        (vec!["crosswind", "--out", o], "--speed-kmh"),
    ];
    for (base, flag) in &cases {
        for value in ["nan", "inf", "-inf", "0", "-5", "1e300"] {
            let mut args = base.clone();
            args.push(flag);
            args.push(value);
            let out = hunting(&root(), &args);
            assert!(
                (0..=2).contains(&out.code),
                "{args:?}: exit {} (a signal or an abort)\n{}",
                out.code,
                out.stderr
            );
            assert!(
                !out.stderr.contains("panicked") && !out.stderr.contains("unexpected argument"),
                "{args:?}: {}",
                out.stderr
            );
            if out.code == 2 {
                assert!(out.stderr.contains("error"), "{args:?}: {}", out.stderr);
            }
        }
    }
}

/// A design's `solver.vehicle` is read relative to the design file's folder (issue 43), from
/// any working directory: the shipped S1002 design validates from the repository root and from
/// a folder elsewhere.
#[test]
fn a_designs_vehicle_path_is_relative_to_the_design_file() {
    let design = root().join("designs/stability-chart-s1002.json");
    let elsewhere = tempfile::tempdir().unwrap();
    for dir in [root(), elsewhere.path().to_path_buf()] {
        let out = hunting(&dir, &["validate", design.to_str().unwrap()]);
        assert_eq!(out.code, 0, "from {}: {}", dir.display(), out.stderr);
        assert!(!out.stderr.contains("working directory"), "{}", out.stderr);
    }
}

/// A full disk loses nothing (issue 43). The run is given a file-size limit (`ulimit -f`, with
/// SIGXFSZ ignored, so a write past it fails with EFBIG as one past a full disk fails with
/// ENOSPC: the same failed `write`) above every detail file and below the whole journal. The
/// run stops with an error naming the journal, which holds only whole records; `--resume`
/// without the limit then completes with the table of an undisturbed run, byte for byte.
#[test]
fn a_write_that_fails_stops_the_run_and_resume_completes_it() {
    let results = tempfile::tempdir().unwrap();
    let plain = results.path().join("plain");
    let limited = results.path().join("limited");
    let out = hunting(
        &root(),
        &[
            "run",
            "smoke",
            "--threads",
            "1",
            "--results",
            plain.to_str().unwrap(),
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    let journal = std::fs::metadata(plain.join("smoke/jobs.jsonl"))
        .unwrap()
        .len();
    let largest_detail = std::fs::read_dir(plain.join("smoke/detail"))
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len())
        .max()
        .unwrap();
    // dash's and POSIX's `ulimit -f` counts 512-byte blocks.
    let blocks = (largest_detail + journal) / 2 / 512;
    assert!(
        largest_detail < blocks * 512 && blocks * 512 < journal,
        "{largest_detail} {journal}"
    );
    let status = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f {blocks}; exec \"$0\" run smoke --threads 1 --results \"$1\""
        ))
        .arg(env!("CARGO_BIN_EXE_hunting"))
        .arg(&limited)
        .current_dir(root())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&status.stderr);
    assert_eq!(status.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("cannot write") && stderr.contains("jobs.jsonl"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(limited.join("smoke/jobs.jsonl")).unwrap();
    assert!(text.is_empty() || text.ends_with('\n'), "a torn last line");
    let mut whole = 0;
    for line in text.lines() {
        hunting_results::JobRecord::from_line(line).expect("a whole record");
        whole += 1;
    }
    assert!(whole < 18, "the limit stopped nothing: {whole} records");
    let out = hunting(
        &root(),
        &[
            "run",
            "smoke",
            "--resume",
            "--results",
            limited.to_str().unwrap(),
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(
        std::fs::read(limited.join("smoke/table.csv")).unwrap(),
        std::fs::read(plain.join("smoke/table.csv")).unwrap(),
        "the resumed table differs from the undisturbed one"
    );
}
