//! The `hunting` binary: parses arguments, calls `run()`, maps errors to an exit code.

use std::process::ExitCode;

use clap::Parser;

mod catalog;
mod charts;
mod cli;
mod commands;
mod cpu;
mod loading;
mod progress;
mod slurm;

fn main() -> ExitCode {
    // Before anything that may use the build's CPU features (issue 43).
    if let Some(reason) = cpu::refusal() {
        eprintln!("error: {reason}");
        return ExitCode::from(2);
    }
    let args = cli::Cli::parse();
    match commands::run(args) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}
