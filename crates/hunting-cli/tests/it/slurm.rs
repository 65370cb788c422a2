//! A job array without a cluster: `run --slurm --dry-run` writes the plan and the batch script,
//! each task is run by hand with `run-task` as the script would, and `collect` must give
//! exactly the table of a local run. Faults: a torn shard line, shards of another build,
//! a changed design, no `sbatch` on PATH. (The real cluster is `.ci/slurm-e2e`.)

use std::path::{Path, PathBuf};

use crate::support::{Output, hunting, hunting_with_env, root};

const TASKS: usize = 6; // the smoke design's 18 linear jobs in chunks of 3

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn run_task(dir: &Path, task: usize) -> Output {
    let out = hunting(&root(), &["run-task", s(dir), "--task", &task.to_string()]);
    assert_eq!(out.code, 0, "task {task}: {}", out.stderr);
    out
}

fn collect(dir: &Path) -> Output {
    hunting(&root(), &["collect", s(dir)])
}

fn read(path: PathBuf) -> String {
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Submits the smoke design with --dry-run into `tmp/array` and returns its results dir.
fn dry_run(tmp: &Path) -> PathBuf {
    let results = tmp.join("array");
    let out = hunting(
        &root(),
        &[
            "run",
            "smoke",
            "--slurm",
            "--dry-run",
            "--chunk",
            "3",
            "--max-parallel",
            "2",
            "--partition",
            "rail",
            "--sbatch-arg=--account=dyn",
            "--results",
            s(&results),
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    for line in [
        "#SBATCH --array=0-5%2",
        "#SBATCH --partition=rail",
        "#SBATCH --account=dyn",
        "dry run: nothing submitted",
        "expected CPU time per task:",
        "--chunk ",
    ] {
        assert!(out.stdout.contains(line), "{line} in {}", out.stdout);
    }
    let dir = results.join("smoke");
    assert!(dir.join("slurm/submit.sbatch").is_file());
    assert!(dir.join("slurm/plan.json").is_file());
    dir
}

#[test]
fn tasks_run_by_hand_collect_to_exactly_the_local_table_and_rerun_tasks_skip() {
    let tmp = tempfile::tempdir().unwrap();
    let local = tmp.path().join("local");
    let out = hunting(&root(), &["run", "smoke", "--results", s(&local)]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let reference = read(local.join("smoke/table.csv"));

    let dir = dry_run(tmp.path());
    // Before any task: everything missing, every task to resubmit.
    let out = collect(&dir);
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert!(
        out.stdout.contains("0 of 18 jobs ok, 0 failed, 18 missing"),
        "{}",
        out.stdout
    );
    assert!(
        out.stdout.contains("sbatch --array=0-5%2 "),
        "{}",
        out.stdout
    );

    for task in 0..TASKS {
        let out = run_task(&dir, task);
        assert!(
            out.stdout.contains("3 ok, 0 failed, 0 skipped"),
            "{}",
            out.stdout
        );
    }
    // Collecting while task 5 "still runs": partial, counted as such, its task named.
    let shard5 = dir.join("shards/task-5.jsonl");
    let full5 = read(shard5.clone());
    std::fs::write(&shard5, "").unwrap();
    let out = collect(&dir);
    assert_eq!(out.code, 1);
    assert!(
        out.stdout
            .contains("15 of 18 jobs ok, 0 failed, 3 missing (partial"),
        "{}",
        out.stdout
    );
    assert!(
        out.stdout.contains("  task 5: c09-A-linear, c09-C-linear")
            || out.stdout.contains("  task 5: "),
        "{}",
        out.stdout
    );
    assert!(out.stdout.contains("sbatch --array=5%2 "), "{}", out.stdout);
    let manifest: serde_json::Value =
        serde_json::from_str(&read(dir.join("manifest.json"))).unwrap();
    assert_eq!(manifest["jobs"]["missing"], 3);
    std::fs::write(&shard5, &full5).unwrap();

    let out = collect(&dir);
    assert_eq!(out.code, 0, "{}\n{}", out.stdout, out.stderr);
    assert!(
        out.stdout
            .contains("18 of 18 jobs ok, 0 failed, 0 missing (complete"),
        "{}",
        out.stdout
    );
    assert_eq!(
        read(dir.join("table.csv")),
        reference,
        "byte-identical to the local run"
    );
    assert_eq!(
        std::fs::read(dir.join("table.parquet")).unwrap().len(),
        std::fs::read(local.join("smoke/table.parquet"))
            .unwrap()
            .len()
    );
    let jobs = read(dir.join("jobs.jsonl"));
    assert_eq!(jobs.lines().count(), 18);
    let manifest: serde_json::Value =
        serde_json::from_str(&read(dir.join("manifest.json"))).unwrap();
    assert_eq!(
        manifest["jobs"],
        serde_json::json!({ "total": 18, "ok": 18, "failed": 0, "skipped": 0 })
    );
    assert_eq!(
        read(dir.join("design.resolved.json")),
        read(local.join("smoke/design.resolved.json"))
    );

    // Idempotent.
    assert_eq!(collect(&dir).code, 0);
    assert_eq!(read(dir.join("jobs.jsonl")), jobs);
    assert!(!std::fs::read_dir(&dir).unwrap().any(|e| {
        e.unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with("jobs.jsonl.before-collect")
    }));

    // A re-run (requeued) task skips what its shard has.
    let out = run_task(&dir, 2);
    assert!(
        out.stdout.contains("3 ok, 0 failed, 3 skipped"),
        "{}",
        out.stdout
    );

    // The report reads the collected directory as a local run's.
    let reports = tmp.path().join("reports");
    let out = hunting(&root(), &["report", s(&dir), "--reports", s(&reports)]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(reports.join("smoke/index.html").is_file());
}

#[test]
fn torn_lines_are_tolerated_and_shards_of_another_build_or_design_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = dry_run(tmp.path());
    for task in [0, 1] {
        run_task(&dir, task);
    }

    // A task killed while writing its last record: reported, that job not done.
    let shard0 = dir.join("shards/task-0.jsonl");
    let text = read(shard0.clone());
    let last_start = text.trim_end().rfind('\n').unwrap() + 1;
    // The task's jobs run on its thread pool, so which one finished last varies.
    let last: serde_json::Value = serde_json::from_str(text[last_start..].trim_end()).unwrap();
    let torn_job = last["job_id"].as_str().unwrap().to_owned();
    let cut = last_start + 39;
    std::fs::write(&shard0, &text[..cut]).unwrap();
    let out = collect(&dir);
    assert_eq!(out.code, 1);
    assert!(
        out.stderr
            .contains("task-0.jsonl line 4 is a torn last line"),
        "{}",
        out.stderr
    );
    assert!(out.stdout.contains("5 of 18 jobs ok"), "{}", out.stdout);
    assert!(
        out.stdout.contains(&format!("  task 0: {torn_job}")),
        "{}",
        out.stdout
    );
    // Re-running the task solves only the torn job; the torn line, reported once more, moves
    // to task-0.jsonl.torn, so the collection after it warns about nothing.
    let out = run_task(&dir, 0);
    assert!(
        out.stdout.contains("3 ok, 0 failed, 2 skipped"),
        "{}",
        out.stdout
    );
    assert!(out.stderr.contains("torn last line"), "{}", out.stderr);
    assert_eq!(
        read(dir.join("shards/task-0.jsonl.torn")),
        format!("{}\n", &text[last_start..cut])
    );
    let out = collect(&dir);
    assert!(out.stdout.contains("6 of 18 jobs ok"), "{}", out.stdout);
    assert!(
        !out.stderr.contains("unreadable") && !out.stderr.contains("torn"),
        "{}",
        out.stderr
    );

    // Records written by another build: refused by their header's code hash.
    let shard1 = dir.join("shards/task-1.jsonl");
    let text = read(shard1.clone());
    let plan: serde_json::Value = serde_json::from_str(&read(dir.join("slurm/plan.json"))).unwrap();
    let code = plan["code"].as_str().unwrap();
    std::fs::write(&shard1, text.replace(code, "hunting 0.0.9 blake3:0123")).unwrap();
    let out = collect(&dir);
    assert!(
        out.stderr.contains("refused: 3 records of")
            && out.stderr.contains("different build of the program"),
        "{}",
        out.stderr
    );
    assert!(out.stdout.contains("3 of 18 jobs ok"), "{}", out.stdout);
    // …and the task solves them again rather than skipping them.
    let out = run_task(&dir, 1);
    assert!(
        out.stdout.contains("3 ok, 0 failed, 0 skipped"),
        "{}",
        out.stdout
    );
    // Records for another design: refused by the design hash.
    let design_hash = plan["design_hash"].as_str().unwrap();
    std::fs::write(
        &shard1,
        read(shard1.clone()).replace(design_hash, "feedface"),
    )
    .unwrap();
    let out = collect(&dir);
    assert!(
        out.stderr.contains("different design (design hash)"),
        "{}",
        out.stderr
    );

    // A task whose design changed since submission refuses to run, naming the plan.
    let copy = dir.join("slurm/design.json");
    let original = read(copy.clone());
    std::fs::write(&copy, original.replace("12878000.0", "12000000.0")).unwrap();
    let out = hunting(&root(), &["run-task", s(&dir), "--task", "3"]);
    assert_eq!(out.code, 2);
    assert!(
        out.stderr
            .contains("plan.json was submitted with another design"),
        "{}",
        out.stderr
    );
    std::fs::write(&copy, &original).unwrap();
    // So does a task under another build than the one that submitted.
    let plan_path = dir.join("slurm/plan.json");
    let plan_text = read(plan_path.clone());
    std::fs::write(
        &plan_path,
        plan_text.replace(code, "hunting 0.0.9 blake3:0123"),
    )
    .unwrap();
    let out = hunting(&root(), &["run-task", s(&dir), "--task", "3"]);
    assert_eq!(out.code, 2);
    assert!(
        out.stderr.contains("another build of the program"),
        "{}",
        out.stderr
    );
    std::fs::write(&plan_path, plan_text).unwrap();
    let out = hunting(&root(), &["run-task", s(&dir), "--task", "6"]);
    assert_eq!(out.code, 2);
    assert!(
        out.stderr
            .contains("there is no task 6; the array has tasks 0 to 5"),
        "{}",
        out.stderr
    );
}

#[test]
fn without_sbatch_on_path_the_error_names_it_and_nothing_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let empty = tmp.path().join("bin");
    std::fs::create_dir(&empty).unwrap();
    let results = tmp.path().join("results");
    let out = hunting_with_env(
        &root(),
        &["run", "smoke", "--slurm", "--results", s(&results)],
        &[("PATH", s(&empty))],
    );
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(
        out.stderr.contains("`sbatch` was not found on PATH"),
        "{}",
        out.stderr
    );
    assert!(!results.exists());
    // And a directory that was never submitted is not collected.
    let out = collect(&tmp.path().join("nothing"));
    assert_eq!(out.code, 2);
    assert!(
        out.stderr.contains("was not submitted as a job array"),
        "{}",
        out.stderr
    );
}
