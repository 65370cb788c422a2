//! Integration tests of the report crate: one binary, modules per concept.

mod analysis;
mod bifurcation;
mod browser;
mod chart;
mod confirm;
mod findings;
mod fixture;
mod input;
mod report;
