//! Dispatches each subcommand to its module.

use std::process::ExitCode;

use crate::cli::{ArraysCommand, Cli, Command, VehicleCommand};

mod arrays;
pub mod car;
mod collect;
pub mod contact;
mod crosswind;
mod estimate;
mod linear;
mod nonlinear;
mod report;
mod run;
mod run_task;
mod simulate;
pub mod track;
mod validate;
mod vehicle;

/// Runs the parsed command; the exit code is non-zero when a run had failed jobs.
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    let mut out = std::io::stdout().lock();
    match cli.command {
        Command::Arrays {
            command: ArraysCommand::List,
        } => arrays::list(&mut out),
        Command::Arrays {
            command: ArraysCommand::Show { name, design },
        } => arrays::show(&mut out, &name, design.as_deref()),
        Command::Validate { file } => validate::validate(&mut out, &file),
        Command::Run(args) => run::run(&mut out, &args),
        Command::RunTask(args) => run_task::run_task(&mut out, &args),
        Command::Collect(args) => collect::collect(&mut out, &args),
        Command::Contact(args) => contact::contact(&mut out, &args),
        Command::Vehicle {
            command: VehicleCommand::Show { vehicle, json },
        } => vehicle::vehicle_show(&mut out, vehicle.as_ref(), json),
        Command::Linear(args) => linear::linear(&mut out, &args),
        Command::Nonlinear(args) => nonlinear::nonlinear(&mut out, &args),
        Command::Simulate(args) => simulate::simulate_cmd(&mut out, &args),
        Command::Crosswind(args) => crosswind::crosswind(&mut out, &args),
        Command::Track(args) => track::track(&mut out, &args),
        Command::Assess(args) => track::assess_cmd(&mut out, &args),
        Command::Report(args) => report::report_cmd(&mut out, &args),
    }
}
