//! The results directory (`docs/results-format.md`): the append-only `jobs.jsonl`, per-job
//! detail files, the results table (CSV and Parquet, via polars), the resolved design and the
//! manifest. Existing results are never truncated or rewritten in place: `jobs.jsonl` is only
//! appended to, and whole-file outputs are written to a temporary file and renamed.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use hunting_results::{
    Detail, JobRecord, Manifest, TableLayout, read_journal, write_json_atomic, write_table_atomic,
};
use polars::prelude::*;

use crate::design::Design;
use crate::error::DesignError;
use crate::shard::{SHARDS_DIR, ShardHeader, shard_path};

/// What a run does with a results directory that already holds one (a non-empty
/// `jobs.jsonl`). A run never appends a second full set to an earlier one's journal.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum RunMode {
    /// Refuse ([`DesignError::ExistingRun`]) when the directory holds a run; else start one.
    #[default]
    New,
    /// Keep the finished jobs whose input hash is unchanged, run the rest, append their records.
    Resume,
    /// Move the earlier run's files into `previous/<n>/` ([`PREVIOUS_DIR`]), then start anew.
    Fresh,
}

/// Where `RunMode::Fresh` keeps earlier runs: `dir/previous/1/`, `dir/previous/2/`, ….
pub const PREVIOUS_DIR: &str = "previous";

/// The files of a run that `RunMode::Fresh` moves aside (the CLI's `vehicle.json` included).
const RUN_FILES: [&str; 9] = [
    "jobs.jsonl",
    hunting_results::CONFIRM_PLAN,
    hunting_results::CONFIRM_JOURNAL,
    "detail",
    "table.csv",
    "table.parquet",
    "manifest.json",
    "design.resolved.json",
    "vehicle.json",
];

/// Makes `dir` ready for a run in `mode`: refuses a directory that holds a run under
/// [`RunMode::New`], moves it aside under [`RunMode::Fresh`] (returning where to), and leaves
/// it as it is under [`RunMode::Resume`]. Call it before writing anything into `dir`.
pub fn prepare_results_dir(dir: &Path, mode: RunMode) -> Result<Option<PathBuf>, DesignError> {
    let jobs = dir.join("jobs.jsonl");
    let held = match std::fs::read(&jobs) {
        Ok(bytes) => bytes.iter().any(|b| !b.is_ascii_whitespace()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => false,
        Err(source) => return Err(DesignError::Read { path: jobs, source }),
    };
    if !held {
        return Ok(None);
    }
    match mode {
        RunMode::Resume => Ok(None),
        RunMode::New => {
            let records = read_journal(&jobs)?.records.len();
            Err(DesignError::ExistingRun {
                dir: dir.to_path_buf(),
                records,
            })
        }
        RunMode::Fresh => {
            let previous = dir.join(PREVIOUS_DIR);
            std::fs::create_dir_all(&previous).map_err(|source| DesignError::Write {
                path: previous.clone(),
                source,
            })?;
            let n = (1..)
                .find(|n| !previous.join(n.to_string()).exists())
                .unwrap_or(usize::MAX);
            let to = previous.join(n.to_string());
            std::fs::create_dir(&to).map_err(|source| DesignError::Write {
                path: to.clone(),
                source,
            })?;
            for name in RUN_FILES {
                let from = dir.join(name);
                if from.exists() {
                    std::fs::rename(&from, to.join(name))
                        .map_err(|source| DesignError::Write { path: from, source })?;
                }
            }
            Ok(Some(to))
        }
    }
}

/// What was found in an existing `jobs.jsonl`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ExistingRecords {
    /// The latest record of each job id.
    pub latest: BTreeMap<String, JobRecord>,
    /// Lines that could not be read (a partial last line after a crash, for example), 1-based.
    pub unreadable_lines: Vec<usize>,
    /// The oldest results format met, when older than this build's (read all the same).
    pub older_format: Option<u32>,
}

/// An open results directory, appending job records to `jobs.jsonl` (a local run) or to one
/// array task's shard `shards/task-<id>.jsonl` ([`ResultsStore::open_shard`]).
#[derive(Debug)]
pub struct ResultsStore {
    dir: PathBuf,
    jobs_path: PathBuf,
    jobs: File,
}

impl ResultsStore {
    /// Opens (creating it if needed) `dir`, writes `design.resolved.json` and opens `jobs.jsonl`
    /// for appending. If the file's last line is partial, a newline is appended first so the next
    /// record starts on its own line; the partial line itself is left as it is.
    pub fn open(dir: &Path, design: &Design) -> Result<Self, DesignError> {
        let write_err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| DesignError::Write { path, source }
        };
        std::fs::create_dir_all(dir.join("detail")).map_err(write_err(dir))?;
        write_json_atomic(
            &dir.join(hunting_results::RESOLVED_DESIGN),
            &design.resolved(),
        )?;
        let jobs_path = dir.join("jobs.jsonl");
        let jobs = open_jsonl_for_append(&jobs_path)?;
        Ok(Self {
            dir: dir.to_path_buf(),
            jobs_path,
            jobs,
        })
    }

    /// Opens array task `header.task`'s shard `dir/shards/task-<id>.jsonl` for appending (a
    /// partial last line is ended first, as in [`ResultsStore::open`]) and appends `header`,
    /// which the records that follow it belong to (docs/results-format.md, "Shards"). Detail
    /// files go to `dir/detail/` as in a local run: each job belongs to one task, so no file
    /// is written by two tasks.
    pub fn open_shard(dir: &Path, header: &ShardHeader) -> Result<Self, DesignError> {
        let shards = dir.join(SHARDS_DIR);
        for d in [dir.join("detail"), shards.clone()] {
            std::fs::create_dir_all(&d).map_err(|source| DesignError::Write { path: d, source })?;
        }
        let jobs_path = shard_path(dir, header.task);
        let mut jobs = open_jsonl_for_append(&jobs_path)?;
        let line = header.to_line().map_err(|source| DesignError::Serialise {
            path: jobs_path.clone(),
            what: "the shard header".into(),
            source,
        })?;
        append_line(&mut jobs, &jobs_path, line)?;
        Ok(Self {
            dir: dir.to_path_buf(),
            jobs_path,
            jobs,
        })
    }

    /// The results directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Opens (creating it if needed) the journal `dir/<name>` for appending, as
    /// [`ResultsStore::open`] does `jobs.jsonl`, without writing anything else: the
    /// confirmation run's `confirm.jsonl`. Detail files go to `dir/detail/`.
    pub fn open_journal(dir: &Path, name: &str) -> Result<Self, DesignError> {
        let detail = dir.join("detail");
        std::fs::create_dir_all(&detail).map_err(|source| DesignError::Write {
            path: detail,
            source,
        })?;
        let jobs_path = dir.join(name);
        let jobs = open_jsonl_for_append(&jobs_path)?;
        Ok(Self {
            dir: dir.to_path_buf(),
            jobs_path,
            jobs,
        })
    }

    /// Reads `dir/jobs.jsonl` if it exists; later records of a job id supersede earlier ones.
    /// A record of a newer results format is an error (this build does not know its fields).
    pub fn read_records(dir: &Path) -> Result<ExistingRecords, DesignError> {
        Self::read_journal_records(dir, "jobs.jsonl")
    }

    /// Reads the journal `dir/<name>` as [`ResultsStore::read_records`] does `jobs.jsonl`.
    pub fn read_journal_records(dir: &Path, name: &str) -> Result<ExistingRecords, DesignError> {
        let journal = read_journal(&dir.join(name))?;
        let mut unreadable_lines: Vec<usize> = journal.unreadable.iter().map(|u| u.0).collect();
        unreadable_lines.extend(journal.torn_last_line);
        unreadable_lines.sort_unstable();
        Ok(ExistingRecords {
            latest: journal.latest(),
            unreadable_lines,
            older_format: journal.older_format,
        })
    }

    /// The folder of the per-job detail files (`detail/<job>.json`).
    pub fn detail_dir(&self) -> PathBuf {
        self.dir.join("detail")
    }

    /// Appends the record to the journal as one line, at once: a crash loses only jobs still
    /// running. Its detail file, if any, is written before, by [`write_detail`] (outside the
    /// journal's lock), so a record's detail exists when its line does.
    pub fn append_record(&mut self, record: &JobRecord) -> Result<(), DesignError> {
        let line = record.to_line().map_err(|source| DesignError::Serialise {
            path: self.jobs_path.clone(),
            what: format!("job {}", record.job_id),
            source,
        })?;
        append_line(&mut self.jobs, &self.jobs_path, line)
    }

    /// Writes `table.csv` and `table.parquet`: one row per case × situation, in design order,
    /// with each factor's level and each analysis's speed, outcome and status.
    pub fn write_table(
        &self,
        design: &Design,
        records: &BTreeMap<String, JobRecord>,
    ) -> Result<(), DesignError> {
        write_table(&self.dir, design, records)
    }

    /// Writes `manifest.json`.
    pub fn write_manifest(&self, manifest: &Manifest) -> Result<(), DesignError> {
        write_manifest(&self.dir, manifest)
    }
}

/// Writes the detail file of job `job_id` into `detail_dir` (atomically: a reader never sees
/// half of it). Called before the job's journal line is appended, so that a record in the
/// journal always has its detail on disk; a crash between the two leaves an unreferenced
/// detail file, which the next write of that job replaces.
pub fn write_detail(detail_dir: &Path, job_id: &str, detail: &Detail) -> Result<(), DesignError> {
    write_json_atomic(&detail_dir.join(format!("{job_id}.json")), detail)?;
    Ok(())
}

/// Opens a JSON-lines file for appending, creating it if needed. If its last line is partial
/// (a crash mid-write), a newline is appended first so the next record starts on its own line;
/// the partial line itself is left as it is.
fn open_jsonl_for_append(path: &Path) -> Result<File, DesignError> {
    let write_err = |source| DesignError::Write {
        path: path.to_path_buf(),
        source,
    };
    let mut file = OpenOptions::new()
        .create(true)
        .read(true)
        .append(true)
        .open(path)
        .map_err(write_err)?;
    let len = file.metadata().map_err(write_err)?.len();
    if len > 0 {
        let mut last = [0u8; 1];
        file.seek(SeekFrom::Start(len - 1)).map_err(write_err)?;
        file.read_exact(&mut last).map_err(write_err)?;
        if last[0] != b'\n' {
            // An unterminated last line. If it is not JSON it is torn (a process killed while
            // writing it; its job counts as not done and runs again): it moves to
            // `<file>.torn`, so that it neither stays in the journal's middle nor is warned
            // about by every later run; a complete record that only lacks its newline stays.
            let mut text = Vec::new();
            file.seek(SeekFrom::Start(0)).map_err(write_err)?;
            file.read_to_end(&mut text).map_err(write_err)?;
            let start = text.iter().rposition(|&b| b == b'\n').map_or(0, |k| k + 1);
            let tail = &text[start..];
            if serde_json::from_slice::<serde_json::Value>(tail).is_err() {
                let torn_path = PathBuf::from(format!("{}.torn", path.display()));
                let mut torn = OpenOptions::new()
                    .create(true)
                    .append(true)
                    .open(&torn_path)
                    .map_err(|source| DesignError::Write {
                        path: torn_path.clone(),
                        source,
                    })?;
                torn.write_all(tail)
                    .and_then(|()| torn.write_all(b"\n"))
                    .and_then(|()| torn.sync_all())
                    .map_err(|source| DesignError::Write {
                        path: torn_path,
                        source,
                    })?;
                file.set_len(start as u64).map_err(write_err)?;
            } else {
                file.write_all(b"\n").map_err(write_err)?;
            }
        }
    }
    Ok(file)
}

/// Appends one line in one write to a file opened for appending, and flushes it.
fn append_line(file: &mut File, path: &Path, mut line: String) -> Result<(), DesignError> {
    line.push('\n');
    let write_err = |source| DesignError::Write {
        path: path.to_path_buf(),
        source,
    };
    // A write that fails part-way (ENOSPC, EFBIG, EIO) would leave a torn line: the journal is
    // cut back to its last whole record, so it holds only whole records (issue 43).
    let before = file.metadata().map(|m| m.len()).ok();
    let written = file.write_all(line.as_bytes()).and_then(|()| file.flush());
    if let Err(source) = written {
        if let Some(len) = before {
            let _ = file.set_len(len);
        }
        return Err(write_err(source));
    }
    Ok(())
}

/// Writes `dir/table.csv` and `dir/table.parquet` (see [`ResultsStore::write_table`]).
pub(crate) fn write_table(
    dir: &Path,
    design: &Design,
    records: &BTreeMap<String, JobRecord>,
) -> Result<(), DesignError> {
    let df = results_table(design, records).map_err(|source| {
        DesignError::Results(hunting_results::ResultsError::Table {
            path: dir.join("table.csv"),
            source,
        })
    })?;
    Ok(write_table_atomic(dir, "table", &df)?)
}

/// Writes `dir/manifest.json`.
pub(crate) fn write_manifest(dir: &Path, manifest: &Manifest) -> Result<(), DesignError> {
    Ok(write_json_atomic(&dir.join("manifest.json"), manifest)?)
}

/// The design's table layout (docs/results-format.md, "table.csv").
pub fn table_layout(design: &Design) -> TableLayout {
    TableLayout {
        factors: design.factors.iter().map(|f| f.name.clone()).collect(),
        cases: design
            .cases
            .iter()
            .map(|c| (c.case, c.levels.clone()))
            .collect(),
        situations: design.situations.iter().map(|s| s.name.clone()).collect(),
        analyses: design.analyses.clone(),
    }
}

/// The results table as a polars frame (docs/results-format.md, "table.csv").
pub fn results_table(
    design: &Design,
    records: &BTreeMap<String, JobRecord>,
) -> PolarsResult<DataFrame> {
    hunting_results::results_table(&table_layout(design), records.values())
}

/// The time now, RFC 3339 with milliseconds, UTC.
pub fn now() -> String {
    chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Millis, true)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 30: a torn last line moves to `<file>.torn` when the journal is opened for
    /// appending, so it is gone from the journal; a complete last record without its newline
    /// stays and gets one.
    #[test]
    fn a_torn_last_line_leaves_the_journal_and_a_complete_one_stays() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("jobs.jsonl");
        std::fs::write(&path, "{\"a\":1}\n{\"b\":").unwrap();
        drop(open_jsonl_for_append(&path).unwrap());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "{\"a\":1}\n");
        let torn = std::fs::read_to_string(dir.path().join("jobs.jsonl.torn")).unwrap();
        assert_eq!(torn, "{\"b\":\n");
        std::fs::write(&path, "{\"a\":1}\n{\"b\":2}").unwrap();
        drop(open_jsonl_for_append(&path).unwrap());
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "{\"a\":1}\n{\"b\":2}\n"
        );
    }
}
