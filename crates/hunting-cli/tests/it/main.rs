//! Integration tests of the `hunting` binary: snapshots of its output, the shipped designs,
//! an end-to-end run, and a job array's tasks and collection without a cluster.

mod architecture;
mod arrays;
mod car;
mod cooperrider;
mod designs;
mod run;
mod slurm;
mod stability_chart;
mod support;
mod validate;
