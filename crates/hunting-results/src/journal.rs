//! Reading `jobs.jsonl` (and any file of job records): every record with its line, the lines
//! that are not records, a torn last line, and whether any record is of an older format.

use std::path::Path;

use crate::ResultsError;
use crate::record::{JobRecord, LineError};

/// What a journal holds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Journal {
    /// Every record, in file order, with its 1-based line number.
    pub records: Vec<(usize, JobRecord)>,
    /// Lines, 1-based, that are not job records, with why (other than a torn last line).
    pub unreadable: Vec<(usize, String)>,
    /// The last line, 1-based, when it is unterminated and does not parse: a run killed
    /// while writing it. That job is simply not finished.
    pub torn_last_line: Option<usize>,
    /// The oldest format version met, when older than the current one.
    pub older_format: Option<u32>,
}

/// Reads a journal; a missing file reads as empty. A record of a newer format is an error
/// naming the file and line (this build does not know its fields).
pub fn read_journal(path: &Path) -> Result<Journal, ResultsError> {
    let text = match std::fs::read(path) {
        Ok(bytes) => String::from_utf8_lossy(&bytes).into_owned(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Journal::default()),
        Err(source) => {
            return Err(ResultsError::Read {
                path: path.to_path_buf(),
                source,
            });
        }
    };
    let n_lines = text.lines().count();
    let mut journal = Journal::default();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        match JobRecord::from_line_in(line, path, i + 1) {
            Ok((record, current)) => {
                if !current {
                    let v = record.format_version;
                    journal.older_format = Some(journal.older_format.map_or(v, |o| o.min(v)));
                }
                journal.records.push((i + 1, record));
            }
            Err(LineError::Version(e)) => return Err(e),
            Err(LineError::Json(_)) if i + 1 == n_lines && !text.ends_with('\n') => {
                journal.torn_last_line = Some(i + 1);
            }
            Err(LineError::Json(e)) => journal.unreadable.push((i + 1, e.to_string())),
        }
    }
    Ok(journal)
}

impl Journal {
    /// The latest record of each job id (a later record supersedes an earlier one).
    pub fn latest(&self) -> std::collections::BTreeMap<String, JobRecord> {
        self.records
            .iter()
            .map(|(_, r)| (r.job_id.clone(), r.clone()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Analysis, FORMAT_VERSION, JobResult, LinearRecord};

    fn line(speed: f64) -> String {
        JobRecord::ok(
            "c1-A-linear",
            1,
            "A",
            Analysis::Linear,
            JobResult::Linear(LinearRecord::critical(speed, 1600.0)),
        )
        .to_line()
        .unwrap()
    }

    #[test]
    fn a_torn_last_line_is_reported_and_a_corrupt_middle_line_is_listed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("jobs.jsonl");
        let text = format!(
            "{}\nnot json\n{}\n{}",
            line(1.0),
            line(2.0),
            &line(3.0)[..20]
        );
        std::fs::write(&path, text).unwrap();
        let j = read_journal(&path).unwrap();
        assert_eq!(j.records.len(), 2);
        assert_eq!(j.unreadable.iter().map(|u| u.0).collect::<Vec<_>>(), [2]);
        assert_eq!(j.torn_last_line, Some(4));
        assert_eq!(j.older_format, None);
        assert_eq!(
            j.latest()["c1-A-linear"]
                .result
                .as_ref()
                .unwrap()
                .critical_speed_kmh(),
            Some(2.0)
        );
    }

    #[test]
    fn a_newer_record_anywhere_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("jobs.jsonl");
        let newer = line(1.0).replace(
            &format!("\"format_version\":{FORMAT_VERSION}"),
            &format!("\"format_version\":{}", FORMAT_VERSION + 1),
        );
        std::fs::write(&path, format!("{}\n{newer}\n", line(1.0))).unwrap();
        let err = read_journal(&path).unwrap_err().to_string();
        assert!(err.contains("line 2"), "{err}");
    }
}
