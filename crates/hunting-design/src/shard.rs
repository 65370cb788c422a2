//! Shards: the per-task record files of a job array, `shards/task-<id>.jsonl`. Each time a
//! task starts it appends a [`ShardHeader`] line (which design, which build, which task) and
//! then one [`JobRecord`] line per finished job, flushed at once; [`read_shard`] reads them
//! back, tolerating a torn last line as `jobs.jsonl` does (docs/results-format.md, "Shards").

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::DesignError;
use hunting_results::JobRecord;

/// The folder of a results directory that holds the shards.
pub const SHARDS_DIR: &str = "shards";

/// The shard of array task `task`: `dir/shards/task-<task>.jsonl`.
pub fn shard_path(dir: &Path, task: usize) -> PathBuf {
    dir.join(SHARDS_DIR).join(format!("task-{task}.jsonl"))
}

/// The first line a task appends each time it starts: the records after it, up to the next
/// header, were solved for this design by this build. Written as `{"shard": { … }}`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardHeader {
    /// The design's name.
    pub design: String,
    /// [`crate::ArrayPlan::design_hash`] of the design the task solved.
    pub design_hash: String,
    /// The build of the program that solved them ([`crate::ArrayPlan::code`]).
    pub code: String,
    /// The array task id.
    pub task: usize,
    /// RFC 3339 time the task started.
    pub started_at: String,
}

#[derive(Serialize, Deserialize)]
struct HeaderLine {
    shard: ShardHeader,
}

impl ShardHeader {
    /// The header as one JSON line (no newline).
    pub fn to_line(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(&HeaderLine {
            shard: self.clone(),
        })
    }
}

/// One job record read from a shard, with the header it follows.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardRecord {
    /// The record.
    pub record: JobRecord,
    /// The line exactly as written (collected into `jobs.jsonl` verbatim).
    pub line: String,
    /// 1-based line number in the shard.
    pub line_number: usize,
    /// The header the record follows; `None` for a record before any header.
    pub header: Option<ShardHeader>,
}

/// What [`read_shard`] found in one shard.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ShardContents {
    /// Every header, in file order.
    pub headers: Vec<ShardHeader>,
    /// Every job record, in file order.
    pub records: Vec<ShardRecord>,
    /// The last line, 1-based, when it is an unterminated line that does not parse: a task
    /// killed while writing it. That job is simply not finished.
    pub torn_last_line: Option<usize>,
    /// Other lines that parse neither as a header nor as a record, 1-based.
    pub unreadable_lines: Vec<usize>,
}

/// Reads a shard. A missing file reads as empty.
pub fn read_shard(path: &Path) -> Result<ShardContents, DesignError> {
    let text = match std::fs::read(path) {
        Ok(bytes) => String::from_utf8_lossy(&bytes).into_owned(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Ok(ShardContents::default());
        }
        Err(source) => {
            return Err(DesignError::Read {
                path: path.to_path_buf(),
                source,
            });
        }
    };
    let mut found = ShardContents::default();
    let n_lines = text.lines().count();
    let mut header: Option<ShardHeader> = None;
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        if let Ok(record) = serde_json::from_str::<JobRecord>(line) {
            // A record of a newer results format: this build does not know its fields.
            hunting_results::check_version(record.format_version, path, Some(i + 1))?;
            found.records.push(ShardRecord {
                record,
                line: line.to_string(),
                line_number: i + 1,
                header: header.clone(),
            });
        } else if let Ok(h) = serde_json::from_str::<HeaderLine>(line) {
            found.headers.push(h.shard.clone());
            header = Some(h.shard);
        } else if i + 1 == n_lines && !text.ends_with('\n') {
            found.torn_last_line = Some(i + 1);
        } else {
            found.unreadable_lines.push(i + 1);
        }
    }
    Ok(found)
}

/// The task ids of the shards present in `dir/shards/`, ascending (files named otherwise are
/// ignored).
pub fn shard_tasks(dir: &Path) -> Result<Vec<usize>, DesignError> {
    let shards = dir.join(SHARDS_DIR);
    let entries = match std::fs::read_dir(&shards) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(source) => {
            return Err(DesignError::Read {
                path: shards,
                source,
            });
        }
    };
    let mut tasks = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|source| DesignError::Read {
            path: shards.clone(),
            source,
        })?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if let Some(task) = name
            .strip_prefix("task-")
            .and_then(|n| n.strip_suffix(".jsonl"))
            .and_then(|n| n.parse::<usize>().ok())
        {
            tasks.push(task);
        }
    }
    tasks.sort_unstable();
    Ok(tasks)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(task: usize) -> ShardHeader {
        ShardHeader {
            design: "d".into(),
            design_hash: "h".into(),
            code: "c".into(),
            task,
            started_at: "2026-01-01T00:00:00Z".into(),
        }
    }

    const RECORD: &str = r#"{"job_id":"c1-A-linear","case":1,"situation":"A","analysis":"linear","levels":[1],"values":{},"input_hash":"x","status":"ok","result":{"critical_speed_kmh":300.0,"outcome":"critical"},"error":null,"stats":{},"wall_time_s":0.1,"finished_at":"2026-01-01T00:00:01Z"}"#;

    #[test]
    fn records_belong_to_the_header_before_them_and_a_torn_last_line_is_reported() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("task-3.jsonl");
        let text = format!(
            "{}\n{RECORD}\nnot json\n{}\n{RECORD}\n{}",
            header(3).to_line().unwrap(),
            header(4).to_line().unwrap(),
            &RECORD[..40]
        );
        std::fs::write(&path, text).unwrap();
        let found = read_shard(&path).unwrap();
        assert_eq!(found.headers, vec![header(3), header(4)]);
        assert_eq!(found.records.len(), 2);
        assert_eq!(found.records[0].header, Some(header(3)));
        assert_eq!(found.records[1].header, Some(header(4)));
        assert_eq!(found.records[1].line, RECORD);
        assert_eq!(found.records[1].line_number, 5);
        assert_eq!(found.unreadable_lines, vec![3]);
        assert_eq!(found.torn_last_line, Some(6));
    }

    #[test]
    fn a_missing_shard_is_empty_and_only_task_files_are_listed() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(
            read_shard(&dir.path().join("nope.jsonl")).unwrap(),
            ShardContents::default()
        );
        assert!(shard_tasks(dir.path()).unwrap().is_empty());
        let shards = dir.path().join(SHARDS_DIR);
        std::fs::create_dir_all(&shards).unwrap();
        for name in ["task-10.jsonl", "task-2.jsonl", "task-x.jsonl", "notes.txt"] {
            std::fs::write(shards.join(name), "").unwrap();
        }
        assert_eq!(shard_tasks(dir.path()).unwrap(), vec![2, 10]);
    }
}
