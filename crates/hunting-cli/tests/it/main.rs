//! Integration tests of the `hunting` binary: snapshots of its output, the shipped designs,
//! and an end-to-end run.

mod arrays;
mod car;
mod designs;
mod run;
mod support;
mod validate;
