//! Integration tests of hunting-dynamics (one binary): contact against published
//! reference data (files in `tests/data/`), the car's invariants, the analytic oracle, and
//! the file parsers fuzzed.

mod assessment;
mod car_invariants;
mod common;
mod conicity;
mod contact_grid;
mod cooperrider;
mod creepage;
mod crosswind_grid;
mod default_car;
mod equivalence;
mod flange;
mod fuzz;
mod manchester;
mod nonlinear;
mod oracle;
mod profiles;
mod table;

use std::path::PathBuf;

/// Path of a file under `tests/data/`.
pub fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(path)
}
