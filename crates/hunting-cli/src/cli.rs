//! The command-line interface (clap derive).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Linear and nonlinear hunting critical speeds of a high-speed railway car over orthogonal
/// designs of its suspension parameters, with and without crosswind.
#[derive(Debug, Parser)]
#[command(name = "hunting", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// List or show the standard orthogonal arrays.
    Arrays {
        #[command(subcommand)]
        command: ArraysCommand,
    },
    /// Check a design file and summarise it.
    Validate {
        /// The design file (JSON, see docs/design-format.md).
        file: PathBuf,
    },
    /// Run every job of a design and write results/<design>/.
    Run(RunArgs),
    /// Write the HTML report of a results directory (never runs the solver).
    Report(ReportArgs),
    /// Contact geometry of a wheel/rail pair: Δr(y), contact angles, equivalent conicity.
    Contact(crate::commands::contact::ContactArgs),
    /// The vehicle's parameters.
    Vehicle {
        #[command(subcommand)]
        command: VehicleCommand,
    },
    /// Linear critical speed, hunting mode and root locus of one car in one situation.
    Linear(crate::commands::car::CarArgs),
    /// Nonlinear critical speed (path following) and bifurcation diagram of one car.
    Nonlinear(crate::commands::car::CarArgs),
    /// A time history at one speed from an initial disturbance.
    Simulate(crate::commands::car::SimulateArgs),
}

#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// A results directory written by `hunting run`, e.g. results/l49.
    pub results: PathBuf,
    /// Reports root; the report goes to DIR/<design>/index.html.
    #[arg(long, value_name = "DIR", default_value = "reports")]
    pub reports: PathBuf,
}

#[derive(Debug, Subcommand)]
pub enum VehicleCommand {
    /// Print every parameter with its value, unit and source.
    Show {
        /// A vehicle file (JSON) instead of the built-in CRH2-type car.
        #[arg(long, value_name = "FILE")]
        vehicle: Option<PathBuf>,
        /// Print the whole parameter set as JSON (a starting point for a vehicle file).
        #[arg(long)]
        json: bool,
    },
}

#[derive(Debug, Subcommand)]
pub enum ArraysCommand {
    /// List every standard array with its runs and column levels.
    List,
    /// Print an array's rows (levels 1-based).
    Show {
        /// Array name, e.g. L49 or L16(4^5).
        name: String,
        /// A design whose factor → column assignment to print above the array.
        #[arg(long, value_name = "FILE")]
        design: Option<PathBuf>,
    },
}

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// A design file, or NAME for designs/NAME.json.
    pub design: String,
    /// Worker threads (default: the design's `threads`, else 2).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Skip jobs already done with identical inputs.
    #[arg(long)]
    pub resume: bool,
    /// Results root; the run writes DIR/<design>/.
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub results: PathBuf,
    /// After the run, write the report to DIR/<design>/ (`reports/` when given without DIR).
    #[arg(long, value_name = "DIR", num_args = 0..=1, default_missing_value = "reports")]
    pub report: Option<PathBuf>,
}
