//! The format version of the results directory and the check every reader makes.
//!
//! Version 1: the untyped records written before this crate existed (no `format_version`
//! field; a missing field reads as 1). Version 2: the same field names, written from the typed
//! contract, with `format_version`, `failure` on failed records and the manifest's version.

use std::path::Path;

use crate::ResultsError;

/// The version this build writes, and the newest it reads.
pub const FORMAT_VERSION: u32 = 2;

/// The version of a record that does not say (written before versions were recorded).
pub(crate) fn unversioned() -> u32 {
    1
}

/// `Ok(true)` for the current version, `Ok(false)` for an older one (readable: field names are
/// unchanged since version 1), an error naming the file and line for a newer one.
pub fn check_version(found: u32, path: &Path, line: Option<usize>) -> Result<bool, ResultsError> {
    if found > FORMAT_VERSION {
        return Err(ResultsError::NewerFormat {
            path: path.to_path_buf(),
            line,
            found,
            supported: FORMAT_VERSION,
        });
    }
    Ok(found == FORMAT_VERSION)
}
