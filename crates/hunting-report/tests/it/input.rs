//! Bad input gets a clear error naming the file and the line or field; it never panics.

use hunting_report::{ReportError, Results};

use crate::fixture::Fixture;

fn fixture_dir() -> (tempfile::TempDir, std::path::PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("fixture");
    Fixture::complete().write(&dir);
    (tmp, dir)
}

#[test]
fn missing_design_names_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let err = Results::read(tmp.path()).unwrap_err();
    assert!(matches!(err, ReportError::Io { .. }));
    assert!(err.to_string().contains("design.resolved.json"), "{err}");
}

#[test]
fn malformed_job_line_names_file_and_line() {
    let (_t, dir) = fixture_dir();
    let jobs = dir.join("jobs.jsonl");
    let mut text = std::fs::read_to_string(&jobs).unwrap();
    text.insert_str(text.find('\n').unwrap() + 1, "{\"job_id\": 3}\n");
    std::fs::write(&jobs, text).unwrap();
    let err = Results::read(&dir).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("jobs.jsonl line 2"), "{msg}");
    assert!(msg.contains("job record"), "{msg}");
}

#[test]
fn job_of_an_unknown_situation_is_rejected_with_its_line() {
    let (_t, dir) = fixture_dir();
    let jobs = dir.join("jobs.jsonl");
    let text = std::fs::read_to_string(&jobs).unwrap();
    let first = text
        .lines()
        .next()
        .unwrap()
        .replace("\"situation\":\"A\"", "\"situation\":\"Z\"");
    std::fs::write(&jobs, format!("{first}\n{text}")).unwrap();
    let err = Results::read(&dir).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, ReportError::Invalid { .. }), "{msg}");
    assert!(
        msg.contains("line 1: situation") && msg.contains("`Z`"),
        "{msg}"
    );
}

#[test]
fn level_out_of_range_in_design_names_the_field() {
    let (_t, dir) = fixture_dir();
    let path = dir.join("design.resolved.json");
    let mut design: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    design["cases"][4]["levels"][2] = serde_json::json!(9);
    std::fs::write(&path, design.to_string()).unwrap();
    let msg = Results::read(&dir).unwrap_err().to_string();
    assert!(
        msg.contains("cases[4].levels[2]") && msg.contains("1..=7"),
        "{msg}"
    );
}

#[test]
fn interrupted_run_without_manifest_or_jobs_still_reads() {
    let (_t, dir) = fixture_dir();
    std::fs::remove_file(dir.join("manifest.json")).unwrap();
    std::fs::remove_file(dir.join("jobs.jsonl")).unwrap();
    let r = Results::read(&dir).unwrap();
    assert!(r.manifest.is_none());
    assert_eq!(
        r.response(1, "A", hunting_results::Analysis::Linear),
        hunting_report::Response::Missing
    );
}

#[test]
fn partial_last_line_of_an_interrupted_run_is_skipped_not_fatal() {
    let (_t, dir) = fixture_dir();
    let jobs = dir.join("jobs.jsonl");
    let mut text = std::fs::read_to_string(&jobs).unwrap();
    let n = text.lines().count();
    text.push_str("{\"job_id\": \"c49-C-nonl");
    std::fs::write(&jobs, &text).unwrap();
    let r = Results::read(&dir).unwrap();
    assert_eq!(r.partial_last_line, Some(n + 1));
    // The same text with its newline is a complete (corrupt) line: an error.
    text.push('\n');
    std::fs::write(&jobs, &text).unwrap();
    assert!(
        Results::read(&dir)
            .unwrap_err()
            .to_string()
            .contains(&format!("line {}", n + 1))
    );
}
