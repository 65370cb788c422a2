//! Integration tests of hunting-dynamics against published reference data (files in `tests/data/`).

mod conicity;
mod manchester;
mod profiles;
mod table;

use std::path::PathBuf;

/// Path of a file under `tests/data/`.
pub fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(path)
}
