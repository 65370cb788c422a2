//! The one-car commands' shared part: the command's car as a job outside a design
//! (`CarArgs::job`, solved by `DynamicsSolver::solve_job` as a run solves one), its vehicle
//! and solver, and what several commands print. Each command has its own file: `vehicle`
//! (`hunting vehicle show`), `linear`, `nonlinear`, `simulate`.

use std::io::Write;
use std::process::ExitCode;

use anyhow::{Context, bail};
use hunting_design::{JobInput, Situation};
use hunting_dynamics::{BuiltCar, VehicleSpec};
use hunting_results::Analysis;
use hunting_study::{DynamicsSolver, SolverSpec};

use crate::cli::CarArgs;

use hunting_dynamics::units::KMH;

impl CarArgs {
    pub(crate) fn spec(&self) -> anyhow::Result<SolverSpec> {
        let mut spec = match &self.settings {
            None => SolverSpec::default(),
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .with_context(|| format!("reading {}", path.display()))?;
                let value: serde_json::Value = serde_json::from_str(&text)
                    .with_context(|| format!("{}: malformed JSON", path.display()))?;
                SolverSpec::from_value(&value).with_context(|| path.display().to_string())?
            }
        };
        if self.vehicle.is_some() {
            spec.vehicle = self.vehicle.clone();
        }
        Ok(spec)
    }

    /// The solver of `--settings` and `--vehicle` for `analyses`: the one every design job
    /// goes through.
    pub(crate) fn solver(
        &self,
        analyses: &[Analysis],
    ) -> anyhow::Result<(SolverSpec, DynamicsSolver)> {
        let spec = self.spec()?;
        // The flag the user typed, not the design field it stands for (issue 43).
        let solver = DynamicsSolver::from_spec(&spec, analyses).map_err(|e| {
            anyhow::anyhow!(
                "{}",
                format!("{e:#}").replace("field `solver.vehicle`", "--vehicle")
            )
        })?;
        Ok((spec, solver))
    }

    /// The `--set NAME=VALUE` overrides, SI, in the order given (a later one of a name wins).
    fn overrides(&self) -> anyhow::Result<Vec<(String, f64)>> {
        self.set
            .iter()
            .map(|item| {
                let Some((name, value)) = item.split_once('=') else {
                    bail!("--set {item}: expected NAME=VALUE");
                };
                let value: f64 = value
                    .trim()
                    .parse()
                    .with_context(|| format!("--set {item}: the value is not a number"))?;
                Ok((name.trim().to_string(), value))
            })
            .collect()
    }

    /// The command's car as a job outside a design (case 0; the `--set` overrides are its
    /// parameters, `--crosswind` its situation), for `analysis`.
    pub(crate) fn job(&self, analysis: Analysis) -> anyhow::Result<JobInput> {
        let name = match self.crosswind {
            None => "no_wind".to_string(),
            Some(u) => format!("crosswind_{u}"),
        };
        Ok(JobInput {
            job_id: format!("{name}-{}", analysis.as_str()),
            case: 0,
            levels: Vec::new(),
            situation: Situation {
                name,
                label: self.situation(),
                crosswind_ms: self.crosswind,
            },
            analysis,
            parameters: self.overrides()?.into_iter().collect(),
            solver: serde_json::Value::Null,
        })
    }

    /// The command's car, built as the solver builds a job's (`DynamicsSolver::car`).
    pub(crate) fn car(&self, solver: &DynamicsSolver) -> anyhow::Result<BuiltCar> {
        let (car, _) = solver
            .car(&self.job(Analysis::Linear)?)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        Ok(car)
    }

    /// The command's vehicle: the base with the `--set` overrides.
    pub(crate) fn vehicle(&self, solver: &DynamicsSolver) -> anyhow::Result<VehicleSpec> {
        solver
            .vehicle(&self.job(Analysis::Linear)?)
            .map_err(|e| anyhow::anyhow!("{e}"))
    }

    pub(crate) fn situation(&self) -> String {
        match self.crosswind {
            None => "no aerodynamic load".to_string(),
            Some(u) => format!("crosswind {u} m/s"),
        }
    }

    pub(crate) fn out_dir(&self) -> anyhow::Result<&std::path::Path> {
        std::fs::create_dir_all(&self.out)
            .with_context(|| format!("creating {}", self.out.display()))?;
        Ok(&self.out)
    }
}

/// `--json`: the job record as a design run writes it (case 0: not from a design; the
/// values are the `--set` overrides, SI), one line; exit 1 when the job failed.
pub(crate) fn print_record(
    out: &mut impl Write,
    job: &JobInput,
    outcome: Result<hunting_results::JobOutput, hunting_results::JobFailure>,
    clock: std::time::Instant,
) -> anyhow::Result<ExitCode> {
    let meta = hunting_results::JobMeta {
        job_id: job.job_id.clone(),
        case: job.case,
        situation: job.situation.name.clone(),
        analysis: job.analysis,
        levels: job.levels.clone(),
        values: job.parameters.clone(),
        input_hash: String::new(),
    };
    let (record, _) = hunting_results::JobRecord::finished(
        meta,
        outcome,
        clock.elapsed().as_secs_f64(),
        hunting_design::now(),
    );
    writeln!(out, "{}", record.to_line()?)?;
    Ok(if record.status == hunting_results::JobStatus::Ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// The derailment line of a simulation's summary.
pub(crate) fn write_derailment(
    out: &mut impl Write,
    derailment: Option<&hunting_dynamics::nonlinear::DerailmentEvent>,
) -> anyhow::Result<()> {
    match derailment {
        Some(d) => writeln!(
            out,
            "DERAILED at t = {:.3} s, {:.1} km/h: {} ({})",
            d.time,
            d.parameter / KMH,
            d.criterion,
            d.detail
        )?,
        None => writeln!(out, "derailment: none")?,
    }
    Ok(())
}

/// The wheel/rail pair of a CRH2-type car and its EN 15302 equivalent conicity at 3 mm
/// (issue 29: printed wherever a pair is named), from Δr(y) of the car's own contact geometry.
pub(crate) fn pair_conicity(built: &BuiltCar) -> Option<String> {
    let BuiltCar::Crh2(car) = built else {
        return None;
    };
    let wr = &car.params().wheel_rail;
    let conicity = hunting_dynamics::contact::pair_conicity(
        car.geometry().as_ref(),
        hunting_dynamics::contact::PAIR_CONICITY_AMPLITUDE,
    )
    .ok()?;
    Some(format!(
        "wheel/rail: {} on {} 1:{:.0}, gauge {:.1} mm, flange back {:.1} mm: equivalent conicity \
         {conicity:.3} at 3 mm (EN 15302)",
        wr.wheel_profile,
        wr.rail_profile,
        1.0 / wr.rail_inclination.tan(),
        wr.track_gauge * 1e3,
        wr.back_to_back * 1e3
    ))
}

/// The equilibrium lines of a record: where each wheelset sits, its wheel loads and unloading,
/// the car body, the contact jumps it rests on, and the wheel unloading against EN 14067-6.
pub(crate) fn write_equilibrium(
    out: &mut impl Write,
    eq: &hunting_results::EquilibriumRecord,
) -> std::io::Result<()> {
    writeln!(
        out,
        "equilibrium at {:.1} km/h ({}): car body {:+.3} mm, roll {:+.3} mrad",
        eq.speed_kmh,
        eq.method.replace('_', " "),
        eq.car_body_lateral_mm,
        eq.car_body_roll_mrad
    )?;
    for (i, w) in eq.wheelsets.iter().enumerate() {
        let conicity = w
            .local_conicity
            .map(|c| format!(", local conicity {c:.4}"))
            .unwrap_or_default();
        let jump = w
            .on_jump
            .map(|j| {
                format!(
                    ", on the contact jump at {:+.4} mm ({:.0}% of the contact below it)",
                    j.jump_mm,
                    100.0 * j.share_below
                )
            })
            .unwrap_or_default();
        writeln!(
            out,
            "  wheelset {}: y {:+.4} mm, yaw {:+.4} mrad, Q {:.1} / {:.1} kN (ΔQ/Q0 {:+.3} / {:+.3}){conicity}{jump}",
            i + 1,
            w.lateral_mm,
            w.yaw_mrad,
            w.loads_kn[0],
            w.loads_kn[1],
            w.unloading[0],
            w.unloading[1],
        )?;
    }
    writeln!(
        out,
        "wheel unloading: largest bogie-side mean ΔQ/Q0 {:.3} against the limit {} ({}); largest single wheel {:.3}",
        eq.max_bogie_unloading,
        hunting_results::UNLOADING_LIMIT,
        if eq.unloading_exceeded {
            "EXCEEDED"
        } else {
            "within"
        },
        eq.max_wheel_unloading
    )?;
    writeln!(
        out,
        "  (limit: {})",
        hunting_results::UNLOADING_LIMIT_SOURCE
    )
}
