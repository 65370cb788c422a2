//! `manifest.json`: what program made the run, when, with how many threads, and how its jobs
//! ended. Written at the end of a run (absent while one is still going).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::ResultsError;
use crate::detail::read_json;
use crate::version::{FORMAT_VERSION, check_version, unversioned};

/// `manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`FORMAT_VERSION`] of the program that wrote it.
    #[serde(default = "unversioned")]
    pub format_version: u32,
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
    /// Job counts of the array.
    pub jobs: JobCounts,
    /// Job counts of the confirmation run (`confirm.json`), when there was one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub confirm: Option<JobCounts>,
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

impl JobCounts {
    /// Two sets of jobs counted together (the array and its confirmation, for a run's total).
    pub fn plus(&self, other: &JobCounts) -> JobCounts {
        JobCounts {
            total: self.total + other.total,
            ok: self.ok + other.ok,
            failed: self.failed + other.failed,
            skipped: self.skipped + other.skipped,
            missing: self.missing + other.missing,
        }
    }
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

impl Manifest {
    /// A manifest of the current format.
    pub fn new(
        program: &str,
        version: &str,
        design: &str,
        started_at: String,
        finished_at: String,
        threads: usize,
        jobs: JobCounts,
    ) -> Self {
        Self {
            format_version: FORMAT_VERSION,
            program: program.into(),
            version: version.into(),
            design: design.into(),
            started_at,
            finished_at,
            threads,
            jobs,
            confirm: None,
        }
    }

    /// Reads `path`; a newer format is an error, an older one reads (its fields are the
    /// same) and the `bool` says whether it is current.
    pub fn read(path: &Path) -> Result<(Self, bool), ResultsError> {
        let m: Manifest = read_json(path, "the run manifest (docs/results-format.md)")?;
        let current = check_version(m.format_version, path, None)?;
        Ok((m, current))
    }

    /// "hunting 0.1.0".
    pub fn program_version(&self) -> String {
        format!("{} {}", self.program, self.version)
    }
}
