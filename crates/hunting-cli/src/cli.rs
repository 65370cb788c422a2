//! The command-line interface (clap derive).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// The exit status of every command, as `--help` and the README give it.
pub const EXIT_STATUS: &str = "Exit status:
  0  everything asked for was done (every job of a run solved)
  1  some jobs failed: their records in jobs.jsonl say why, the other jobs were solved
     (also `collect` with jobs still missing)
  2  bad input or usage: the message names the file, field or flag; nothing was solved";

/// Linear and nonlinear hunting critical speeds of a high-speed railway car over orthogonal
/// designs of its suspension parameters, with and without crosswind.
#[derive(Debug, Parser)]
#[command(name = "hunting", version, about, long_about = None, after_help = EXIT_STATUS)]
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
    /// Run every job of a design and write results/<design>/ (here, or on Slurm with --slurm).
    Run(RunArgs),
    /// Solve one task of a job array submitted with `hunting run --slurm` (the batch script
    /// runs it on a node), appending to results/<design>/shards/task-<id>.jsonl.
    RunTask(RunTaskArgs),
    /// Merge a job array's shards into results/<design>/ as a local run writes it; list the
    /// missing and failed jobs and the `sbatch` line that resubmits only their tasks.
    Collect(CollectArgs),
    /// Write the HTML report of a results directory (never runs the solver).
    Report(ReportArgs),
    /// Contact geometry of a wheel/rail pair: Δr(y), contact angles, equivalent conicity.
    Contact(ContactArgs),
    /// The vehicle's parameters.
    Vehicle {
        #[command(subcommand)]
        command: VehicleCommand,
    },
    /// Linear critical speed, hunting mode and root locus of one car in one situation.
    Linear(CarArgs),
    /// Nonlinear critical speed (path following) and bifurcation diagram of one car.
    Nonlinear(CarArgs),
    /// A time history at one speed from an initial disturbance.
    Simulate(SimulateArgs),
    /// The characteristic wind (EN 14067-6, quasi-static): at each running speed, the steady
    /// crosswind at which the windward wheels of one bogie unload to ΔQ/Q0 = 0.9.
    Crosswind(CrosswindArgs),
    /// Track irregularities from a spectrum (German low/high, Chinese high-speed) or a
    /// measured file: the realisation, its spectrum, its rms against the spectrum's.
    Track(TrackArgs),
    /// The EN 14363-type on-track assessment: the car over irregular track at given speeds,
    /// ΣY and bogie-frame acceleration (sliding rms, f0 ± 2 Hz) and Y/Q against their limits.
    Assess(AssessArgs),
}

#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// A results directory written by `hunting run`, e.g. results/l49.
    pub results: PathBuf,
    /// Reports root; the report goes to DIR/<design>/index.html.
    #[arg(long, value_name = "DIR", default_value = "reports")]
    pub reports: PathBuf,
    /// For a Sobol' design: the results of an orthogonal-array study of the same factors
    /// (e.g. results/l49), whose range ranking the report sets beside the total indices.
    #[arg(long, value_name = "DIR")]
    pub beside: Option<PathBuf>,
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
    /// Skip jobs already done with identical inputs (array tasks always skip what their shard
    /// holds, so not with --slurm).
    #[arg(long, conflicts_with = "slurm")]
    pub resume: bool,
    /// Start over where the results directory already holds a run: its files move to
    /// DIR/<design>/previous/<n>/ (nothing is deleted). Without --resume or --fresh such a
    /// directory is refused.
    #[arg(long, conflicts_with_all = ["resume", "slurm"])]
    pub fresh: bool,
    /// After the array, run the Taguchi confirmation: the level combinations the additive
    /// model predicts best and worst for every analysis and situation, into confirm.json and
    /// confirm.jsonl (also on when the design says `"confirm": true`). After a Slurm array,
    /// `hunting collect` and then `hunting run --resume --confirm` run it here.
    #[arg(long, conflicts_with = "slurm")]
    pub confirm: bool,
    /// Results root; the run writes DIR/<design>/.
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub results: PathBuf,
    /// After the run, write the report to DIR/<design>/ (`reports/` when given without DIR).
    #[arg(long, value_name = "DIR", num_args = 0..=1, default_missing_value = "reports")]
    pub report: Option<PathBuf>,
    #[command(flatten)]
    pub slurm: SlurmArgs,
}

/// `hunting run --slurm`: submit the design as a Slurm job array instead of running it here.
#[derive(Debug, Clone, Default, clap::Args)]
#[command(next_help_heading = "Slurm")]
pub struct SlurmArgs {
    /// Submit the jobs as a Slurm job array, one task per chunk, instead of running them here;
    /// writes DIR/<design>/slurm/submit.sbatch and prints the array job id.
    #[arg(long)]
    pub slurm: bool,
    /// Jobs per array task (a case's linear and nonlinear jobs stay in one task) [default: 100].
    #[arg(long, value_name = "N", requires = "slurm", value_parser = clap::value_parser!(u32).range(1..))]
    pub chunk: Option<u32>,
    /// Only write the batch script and the plan, print the script, and submit nothing.
    #[arg(long, requires = "slurm")]
    pub dry_run: bool,
    /// The Slurm partition (`sbatch --partition`); the cluster's default when not given.
    #[arg(long, value_name = "P", requires = "slurm")]
    pub partition: Option<String>,
    /// Time limit per task (`sbatch --time`, e.g. 30:00 or 1-00:00:00).
    #[arg(long, value_name = "T", requires = "slurm")]
    pub time: Option<String>,
    /// CPUs per task, the worker threads of each task (default: the design's `threads`).
    #[arg(long, value_name = "C", requires = "slurm", value_parser = clap::value_parser!(u16).range(1..))]
    pub cpus_per_task: Option<u16>,
    /// At most K tasks at once (`--array=0-(M-1)%K`); no limit when not given.
    #[arg(long, value_name = "K", requires = "slurm", value_parser = clap::value_parser!(u32).range(1..))]
    pub max_parallel: Option<u32>,
    /// A further `#SBATCH` option for the site, e.g. --sbatch-arg=--account=rail (repeatable).
    #[arg(
        long,
        value_name = "ARG",
        requires = "slurm",
        allow_hyphen_values = true
    )]
    pub sbatch_arg: Vec<String>,
    /// After submitting, wait for the array's tasks to leave the queue (polling `squeue`) with a
    /// bar of finished jobs, then collect.
    #[arg(long, requires = "slurm", conflicts_with = "dry_run")]
    pub wait: bool,
}

#[derive(Debug, clap::Args)]
pub struct RunTaskArgs {
    /// The results directory of the submitted design, e.g. results/l49.
    pub results: PathBuf,
    /// The array task id ($SLURM_ARRAY_TASK_ID).
    #[arg(long, value_name = "ID")]
    pub task: usize,
    /// Worker threads (default: $SLURM_CPUS_PER_TASK, else the plan's threads per task).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
}

#[derive(Debug, clap::Args)]
pub struct CollectArgs {
    /// The results directory of the submitted design, e.g. results/l49.
    pub results: PathBuf,
    /// First wait until none of the array's tasks is queued or running (polling `squeue`).
    #[arg(long)]
    pub wait: bool,
}

/// Arguments of `hunting contact`.
#[derive(Debug, clap::Args)]
pub struct ContactArgs {
    /// Wheel profile: `lma`, `s1002`, or a file (SIMPACK `.prw`, or two columns y z in mm
    /// with y from the taping line, positive toward the field side, z the radius increase).
    #[arg(long, default_value = "lma")]
    pub wheel: String,
    /// Rail profile: `60e1` (UIC60, upright head, inclined by --inclination), or a file
    /// (SIMPACK `.prr` already canted by --inclination, or two columns y z in mm of the
    /// upright head, origin at the crown, z up).
    #[arg(long, default_value = "60e1")]
    pub rail: String,
    /// Rail inclination 1:N.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 40.0,
        allow_hyphen_values = true
    )]
    pub inclination: f64,
    /// Track gauge, mm (measured 14 mm below the top of rail).
    #[arg(long, default_value_t = 1435.0, allow_hyphen_values = true)]
    pub gauge_mm: f64,
    /// Flange-back spacing, mm (1353 CRH, 1360 European). Default: 1353 for LMA, 1360 otherwise.
    #[arg(long, allow_hyphen_values = true)]
    pub flange_back_mm: Option<f64>,
    /// Nominal rolling radius, mm. Default: 430 for LMA, 460 otherwise.
    #[arg(long, allow_hyphen_values = true)]
    pub radius_mm: Option<f64>,
    /// Output folder for the CSV files and charts.
    #[arg(long, default_value = "reports/contact")]
    pub out: PathBuf,
    /// Print the result as one JSON line (mm; the contact jumps and the EN 15302 equivalent
    /// conicity per amplitude) instead of the text, and write no files.
    #[arg(long)]
    pub json: bool,
}

/// The car and situation shared by the one-car commands.
#[derive(Debug, clap::Args)]
pub struct CarArgs {
    /// A vehicle file (JSON; `hunting vehicle show --json` prints the default one to edit).
    #[arg(long, value_name = "FILE")]
    pub vehicle: Option<PathBuf>,
    /// Override a parameter, e.g. `--set yaw_damper.damping=200900` (SI units; repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Crosswind speed, m/s (toward +y; negative: a wind from the other side, at most 60 either
    /// way). Omitted: no aerodynamic load at all (situation A).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true, value_parser = crosswind_speed)]
    pub crosswind: Option<f64>,
    /// Solver settings as in a design's `solver` object (JSON file; see docs/design-format.md).
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
    /// Output folder for CSV files and charts.
    #[arg(long, value_name = "DIR", default_value = "reports/car")]
    pub out: PathBuf,
    /// Print the job record a design run writes to jobs.jsonl (one JSON line,
    /// docs/results-format.md) instead of the text, and write no files (`linear`, `nonlinear`).
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `hunting crosswind`.
#[derive(Debug, clap::Args)]
pub struct CrosswindArgs {
    /// Running speeds, km/h, comma-separated (e.g. 200,250,300,350).
    #[arg(
        long,
        value_name = "KM/H,...",
        value_delimiter = ',',
        required = true,
        allow_hyphen_values = true
    )]
    pub speed_kmh: Vec<f64>,
    /// A vehicle file (JSON) instead of the built-in CRH2-type car.
    #[arg(long, value_name = "FILE")]
    pub vehicle: Option<PathBuf>,
    /// Override a parameter, e.g. `--set car_body.mass=30000` (SI units; repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Output folder for the CSV file and the chart.
    #[arg(long, value_name = "DIR", default_value = "reports/car")]
    pub out: PathBuf,
}

/// Arguments of `hunting simulate` beyond the car.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub car: CarArgs,
    /// Running speed, km/h.
    #[arg(long, allow_hyphen_values = true)]
    pub speed_kmh: f64,
    /// Initial lateral displacement of every wheelset from the equilibrium, mm.
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    pub disturbance_mm: f64,
    /// Simulated time, s.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub duration_s: f64,
    /// Output interval, s.
    #[arg(long, default_value_t = 0.005, allow_hyphen_values = true)]
    pub output_interval_s: f64,
    /// Run over irregular track instead: a spectrum (german-low, german-high,
    /// chinese-high-speed) or a measured file, as `hunting assess --track`. The car starts
    /// from its equilibrium with the leading wheelset at the track's start and runs until
    /// the last wheelset has left it; `--disturbance-mm`, `--duration-s` and
    /// `--output-interval-s` do not apply (samples every 2 ms).
    #[arg(long, value_name = "SPECTRUM|FILE")]
    pub track: Option<String>,
    /// With `--track` a spectrum: the realisation's length, km.
    #[arg(
        long,
        default_value_t = 5.0,
        requires = "track",
        allow_hyphen_values = true
    )]
    pub length_km: f64,
    /// With `--track` a spectrum: the seed of its random phases.
    #[arg(long, default_value_t = 1, requires = "track")]
    pub seed: u64,
    /// With `--track` a spectrum: its wavelength band, m: shortest,longest.
    #[arg(
        long,
        value_name = "MIN,MAX",
        default_value = "3,150",
        requires = "track"
    )]
    pub band: String,
}

impl SimulateArgs {
    /// The track of `--track`, as `hunting assess` names one.
    pub fn track_source(&self) -> Option<TrackSource> {
        self.track.as_ref().map(|track| TrackSource {
            track: track.clone(),
            length_km: self.length_km,
            seed: self.seed,
            band: self.band.clone(),
        })
    }
}

/// Where the track irregularities come from.
#[derive(Debug, clap::Args)]
pub struct TrackSource {
    /// A spectrum: german-low, german-high, chinese-high-speed; or a measured file (distance
    /// in m and alignment, vertical, cross level, gauge in mm, or the two rails with a
    /// header; see `hunting_dynamics::track::measured`).
    #[arg(long, value_name = "SPECTRUM|FILE")]
    pub track: String,
    /// Length of a realisation, km.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub length_km: f64,
    /// Seed of the random phases.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Wavelength band of a realisation, m: shortest,longest.
    #[arg(long, value_name = "MIN,MAX", default_value = "3,150")]
    pub band: String,
}

/// `hunting track`.
#[derive(Debug, clap::Args)]
pub struct TrackArgs {
    #[command(flatten)]
    pub source: TrackSource,
    /// Output folder for the realisation (CSV) and its spectrum chart.
    #[arg(long, value_name = "DIR", default_value = "reports/track")]
    pub out: PathBuf,
}

/// `hunting assess`.
#[derive(Debug, clap::Args)]
pub struct AssessArgs {
    #[command(flatten)]
    pub car: CarArgs,
    #[command(flatten)]
    pub source: TrackSource,
    /// Running speeds, km/h (comma-separated, e.g. 300,330,350,385).
    #[arg(
        long,
        value_name = "V[,V…]",
        value_delimiter = ',',
        required = true,
        allow_hyphen_values = true
    )]
    pub speed_kmh: Vec<f64>,
    /// The instability frequency f0, Hz (default: the peak of the run's own ΣY spectrum).
    #[arg(long, value_name = "HZ")]
    pub f0_hz: Option<f64>,
}

/// `--crosswind`: a finite speed within ±[`hunting_results::MAX_CROSSWIND`], m/s.
fn crosswind_speed(text: &str) -> Result<f64, String> {
    let u: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number (m/s)"))?;
    match hunting_results::crosswind_problem(u) {
        Some(reason) => Err(reason),
        None => Ok(u),
    }
}
