//! Integration tests of the dynamics crate (one binary).

mod car_invariants;
mod common;
mod nonlinear;
mod oracle;
mod report;
