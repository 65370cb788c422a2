//! One writer per results directory: `run`, `run --resume`, `collect` and `report` hold an OS
//! file lock on `<dir>/.lock` while they work (issue 43).
//!
//! The lock is `flock(2)` (std's `File::try_lock`): advisory, held by the open file, and released
//! by the kernel when the process ends however it ends, so a run killed by SIGKILL leaves no stale
//! lock. A second writer is refused before it writes anything, with the holder's process id, host
//! and command, which the holder writes into the file once it has the lock.
//!
//! On a shared file system: Linux maps `flock` on NFS (v3 with the lock manager, v4 natively)
//! to a byte-range lock the server holds, so the lock excludes writers on other nodes too; on a
//! mount without lock support (NFS mounted `nolock`, Lustre without `flock`) the lock is only
//! local to each node, or taking it fails and the command says so. Job-array tasks write only
//! their own shards (`shards/task-<id>.jsonl`) and take no lock.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::error::DesignError;

/// The lock file inside a results directory.
pub const LOCK_FILE: &str = ".lock";

/// A held lock on a results directory; released when dropped (or when the process ends).
#[derive(Debug)]
pub struct DirLock {
    _file: File,
    path: PathBuf,
}

impl DirLock {
    /// The lock file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// This host's name, for the holder line (`/proc/sys/kernel/hostname`, else `$HOSTNAME`).
fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_owned())
        .ok()
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown host".to_owned())
}

/// Takes the lock on `dir` (created if missing) for `command` (e.g. `run`), or refuses with
/// [`DesignError::Locked`] naming the holder.
pub fn lock_results_dir(dir: &Path, command: &str) -> Result<DirLock, DesignError> {
    let write_err = |path: &Path, source| DesignError::Write {
        path: path.to_path_buf(),
        source,
    };
    std::fs::create_dir_all(dir).map_err(|e| write_err(dir, e))?;
    let path = dir.join(LOCK_FILE);
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| write_err(&path, e))?;
    match file.try_lock() {
        Ok(()) => {
            let holder = format!(
                "process {} on {} ({command}) since {}\n",
                std::process::id(),
                host(),
                crate::now()
            );
            file.set_len(0).map_err(|e| write_err(&path, e))?;
            file.seek(SeekFrom::Start(0))
                .map_err(|e| write_err(&path, e))?;
            file.write_all(holder.as_bytes())
                .and_then(|()| file.flush())
                .map_err(|e| write_err(&path, e))?;
            Ok(DirLock { _file: file, path })
        }
        Err(TryLockError::WouldBlock) => {
            let mut holder = String::new();
            // The holder writes its line right after taking the lock; an empty one is a holder
            // that has not written it yet.
            let _ = file.read_to_string(&mut holder);
            let holder = holder.trim();
            Err(DesignError::Locked {
                dir: dir.to_path_buf(),
                holder: if holder.is_empty() {
                    "another process (it has not yet written its name)".to_owned()
                } else {
                    holder.to_owned()
                },
            })
        }
        Err(TryLockError::Error(e)) => Err(write_err(&path, e)),
    }
}
