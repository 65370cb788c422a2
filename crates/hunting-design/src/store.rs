//! The results directory (`docs/results-format.md`): the append-only `jobs.jsonl`, per-job
//! detail files, the results table (CSV and Parquet, via polars), the resolved design and the
//! manifest. Existing results are never truncated or rewritten in place: `jobs.jsonl` is only
//! appended to, and whole-file outputs are written to a temporary file and renamed.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use polars::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::design::Design;
use crate::error::DesignError;
use crate::job::Analysis;
use crate::shard::{SHARDS_DIR, ShardHeader, shard_path};

/// Whether a job succeeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JobStatus {
    /// The solver returned a result.
    Ok,
    /// The solver returned an error or panicked.
    Failed,
}

/// One line of `jobs.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobRecord {
    /// e.g. `c01-A-linear`.
    pub job_id: String,
    /// Case number, 1-based.
    pub case: usize,
    /// Situation name.
    pub situation: String,
    /// The analysis.
    pub analysis: Analysis,
    /// Factor levels, 1-based.
    pub levels: Vec<usize>,
    /// Resolved parameter values, SI units.
    pub values: BTreeMap<String, f64>,
    /// See [`crate::job::input_hash`].
    pub input_hash: String,
    /// ok or failed.
    pub status: JobStatus,
    /// The solver's result (`critical_speed_kmh`, `outcome`, …) when ok.
    pub result: Option<Value>,
    /// The error or panic message when failed.
    pub error: Option<String>,
    /// Solver statistics.
    pub stats: Value,
    /// Wall time of the job, s.
    pub wall_time_s: f64,
    /// RFC 3339 time the job finished.
    pub finished_at: String,
}

/// `manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Program name.
    pub program: String,
    /// Program version.
    pub version: String,
    /// Design name.
    pub design: String,
    /// RFC 3339.
    pub started_at: String,
    /// RFC 3339.
    pub finished_at: String,
    /// Worker threads.
    pub threads: usize,
    /// Job counts.
    pub jobs: JobCounts,
}

/// Job counts of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct JobCounts {
    /// Jobs in the design.
    pub total: usize,
    /// Jobs ok (run now or kept from before).
    pub ok: usize,
    /// Jobs failed in this run.
    pub failed: usize,
    /// Jobs skipped because an ok record with the same input hash existed (`--resume`).
    pub skipped: usize,
    /// Jobs with no record yet: a collected job array whose tasks have not all finished
    /// (`hunting collect`). Left out of the manifest when zero, as in every local run.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub missing: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// What was found in an existing `jobs.jsonl`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ExistingRecords {
    /// The latest record of each job id.
    pub latest: BTreeMap<String, JobRecord>,
    /// Lines that could not be read (a partial last line after a crash, for example), 1-based.
    pub unreadable_lines: Vec<usize>,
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
        write_json_atomic(&dir.join("design.resolved.json"), &design.resolved_json())?;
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

    /// Reads `dir/jobs.jsonl` if it exists; later records of a job id supersede earlier ones.
    pub fn read_records(dir: &Path) -> Result<ExistingRecords, DesignError> {
        let path = dir.join("jobs.jsonl");
        let text = match std::fs::read(&path) {
            Ok(bytes) => String::from_utf8_lossy(&bytes).into_owned(),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Ok(ExistingRecords::default());
            }
            Err(source) => return Err(DesignError::Read { path, source }),
        };
        let mut found = ExistingRecords::default();
        for (i, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            match serde_json::from_str::<JobRecord>(line) {
                Ok(record) => {
                    found.latest.insert(record.job_id.clone(), record);
                }
                Err(_) => found.unreadable_lines.push(i + 1),
            }
        }
        Ok(found)
    }

    /// Writes the detail file (if any) and then appends the record as one line, at once: a
    /// crash loses only jobs still running, and a record's detail exists when its line does.
    pub fn append(
        &mut self,
        record: &JobRecord,
        detail: Option<&Value>,
    ) -> Result<(), DesignError> {
        if let Some(detail) = detail {
            let path = self
                .dir
                .join("detail")
                .join(format!("{}.json", record.job_id));
            write_json_atomic(&path, detail)?;
        }
        let line = serde_json::to_string(record).map_err(|source| DesignError::Serialise {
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
            file.write_all(b"\n").map_err(write_err)?;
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
    file.write_all(line.as_bytes()).map_err(write_err)?;
    file.flush().map_err(write_err)
}

/// Writes `dir/table.csv` and `dir/table.parquet` (see [`ResultsStore::write_table`]).
pub(crate) fn write_table(
    dir: &Path,
    design: &Design,
    records: &BTreeMap<String, JobRecord>,
) -> Result<(), DesignError> {
    let mut df = results_table(design, records).map_err(|source| DesignError::Table {
        path: dir.join("table.csv"),
        source,
    })?;
    for (file, parquet) in [("table.csv", false), ("table.parquet", true)] {
        let path = dir.join(file);
        let tmp = dir.join(tmp_name(file));
        let table_err = |source| DesignError::Table {
            path: path.clone(),
            source,
        };
        let mut out = File::create(&tmp).map_err(|source| DesignError::Write {
            path: tmp.clone(),
            source,
        })?;
        if parquet {
            ParquetWriter::new(&mut out)
                .finish(&mut df)
                .map_err(table_err)?;
        } else {
            CsvWriter::new(&mut out)
                .finish(&mut df)
                .map_err(table_err)?;
        }
        out.sync_all().map_err(|source| DesignError::Write {
            path: tmp.clone(),
            source,
        })?;
        std::fs::rename(&tmp, &path).map_err(|source| DesignError::Write { path, source })?;
    }
    Ok(())
}

/// Writes `dir/manifest.json`.
pub(crate) fn write_manifest(dir: &Path, manifest: &Manifest) -> Result<(), DesignError> {
    let path = dir.join("manifest.json");
    let value = serde_json::to_value(manifest).map_err(|source| DesignError::Serialise {
        path: path.clone(),
        what: "the manifest".into(),
        source,
    })?;
    write_json_atomic(&path, &value)
}

/// A temporary name beside `file` for a write-and-rename: hidden, and with the process id in
/// it, so that two processes writing the same file (a task and its re-run on another node of
/// a shared file system) never write into each other's temporary file.
fn tmp_name(file: &str) -> String {
    format!(".{file}.{}.tmp", std::process::id())
}

/// The results table as a polars frame (docs/results-format.md, "table.csv").
pub fn results_table(
    design: &Design,
    records: &BTreeMap<String, JobRecord>,
) -> PolarsResult<DataFrame> {
    let mut by_key: BTreeMap<(usize, &str, Analysis), &JobRecord> = BTreeMap::new();
    for r in records.values() {
        by_key.insert((r.case, r.situation.as_str(), r.analysis), r);
    }
    let mut case = Vec::new();
    let mut situation = Vec::new();
    let mut levels: Vec<Vec<u32>> = vec![Vec::new(); design.factors.len()];
    let mut speed: [Vec<Option<f64>>; 2] = [Vec::new(), Vec::new()];
    let mut outcome: [Vec<Option<String>>; 2] = [Vec::new(), Vec::new()];
    let mut method: [Vec<Option<String>>; 2] = [Vec::new(), Vec::new()];
    let mut status: [Vec<&str>; 2] = [Vec::new(), Vec::new()];
    for c in &design.cases {
        for s in &design.situations {
            case.push(c.case as u32);
            situation.push(s.name.clone());
            for (f, &l) in c.levels.iter().enumerate() {
                levels[f].push(l as u32);
            }
            for (a, analysis) in [Analysis::Linear, Analysis::Nonlinear]
                .into_iter()
                .enumerate()
            {
                let record = by_key.get(&(c.case, s.name.as_str(), analysis));
                let ok = record.and_then(|r| {
                    (r.status == JobStatus::Ok)
                        .then_some(r.result.as_ref())
                        .flatten()
                });
                speed[a].push(
                    ok.and_then(|v| v.get("critical_speed_kmh"))
                        .and_then(Value::as_f64),
                );
                outcome[a].push(
                    ok.and_then(|v| v.get("outcome"))
                        .and_then(Value::as_str)
                        .map(str::to_string),
                );
                // Which method gave the speed, when the solver says (optional field).
                method[a].push(
                    ok.and_then(|v| v.get("method"))
                        .and_then(Value::as_str)
                        .map(str::to_string),
                );
                status[a].push(match record.map(|r| r.status) {
                    Some(JobStatus::Ok) => "ok",
                    Some(JobStatus::Failed) => "failed",
                    None => "missing",
                });
            }
        }
    }
    let height = case.len();
    let mut columns = vec![
        Column::new("case".into(), case),
        Column::new("situation".into(), situation),
    ];
    for (f, l) in design.factors.iter().zip(levels) {
        columns.push(Column::new(f.name.as_str().into(), l));
    }
    for (a, prefix) in ["linear", "nonlinear"].into_iter().enumerate() {
        columns.push(Column::new(
            format!("{prefix}_critical_speed_kmh").into(),
            std::mem::take(&mut speed[a]),
        ));
        columns.push(Column::new(
            format!("{prefix}_outcome").into(),
            std::mem::take(&mut outcome[a]),
        ));
        columns.push(Column::new(
            format!("{prefix}_method").into(),
            std::mem::take(&mut method[a]),
        ));
        columns.push(Column::new(
            format!("{prefix}_status").into(),
            std::mem::take(&mut status[a]),
        ));
    }
    DataFrame::new(height, columns)
}

/// Writes pretty JSON to a temporary file beside `path` and renames it into place.
pub(crate) fn write_json_atomic(path: &Path, value: &Value) -> Result<(), DesignError> {
    let text = serde_json::to_string_pretty(value).map_err(|source| DesignError::Serialise {
        path: path.to_path_buf(),
        what: "JSON".into(),
        source,
    })?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(tmp_name(&name));
    std::fs::write(&tmp, text + "\n").map_err(|source| DesignError::Write {
        path: tmp.clone(),
        source,
    })?;
    std::fs::rename(&tmp, path).map_err(|source| DesignError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// The time now, RFC 3339 with milliseconds, UTC.
pub(crate) fn now() -> String {
    chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Millis, true)
}
