//! The `JobSolver` every run and one-car command goes through: a design job mapped onto the
//! dynamics crate's linear and nonlinear analyses and the on-track assessment, and the design's
//! `solver` settings (km/h and mm at this edge, SI inside).
//!
//! The design's `solver` object (all keys optional, unknown keys are errors):
//! ```json
//! { "vehicle": "vehicles/my-car.json",
//!   "linear":    { "speed_min_kmh": 50, "speed_max_kmh": 1600, "speed_step_kmh": 10, "tolerance_kmh": 0.1 },
//!   "nonlinear": { "step_kmh": 10, "resolution_kmh": 1, "min_speed_kmh": 50, "max_speed_kmh": 1500,
//!                  "start_speed_kmh": null, "start_margin": 0.05, "disturbance_mm": 8,
//!                  "integrator": { "rtol": 1e-4, "atol": 1e-8 }, "classify": { "settle_time": 3 },
//!                  "refine": "by_trend", "shooting": { "integrator": { "rtol": 1e-8 } } } }
//! ```
//! `refine` says when the path-following fold is refined by shooting and continuation
//! (`refine_by_shooting`): `by_trend` (default) when a run at the bracket needed the
//! end-of-time trend rule, `always`, or `never`; `shooting` holds `ShootingSettings` (SI).
//! Defaults are those of `LinearSettings::default()` / `NonlinearSettings::default()` in the
//! dynamics crate, which document their reasons. An `integrator` object may name only some of
//! its keys (`method`, `rtol`, `atol`, `max_step`, `max_steps`, `sample_interval`); the others
//! keep the defaults of the analysis it belongs to: path following's (rtol 1e-4, atol 1e-8)
//! under `nonlinear`, shooting's (rtol 1e-7, atol 1e-10) under `nonlinear.shooting`, not the
//! general `IntegratorSettings::default()`.

use std::path::{Path, PathBuf};

use anyhow::Context;
use hunting_design::{Analysis, JobInput, JobSolver};
use hunting_dynamics::assessment::{AssessmentSettings, assess, branch_safety, run_on_track};
use hunting_dynamics::contact::{PAIR_CONICITY_AMPLITUDE, pair_conicity};
use hunting_dynamics::nonlinear::{
    ClassifySettings, CriticalSpeedSettings, IntegratorSettings, Method, NonlinearAnalysis,
    NonlinearSettings, Refine, SearchSettings, ShootingSettings, critical_speed,
};
use hunting_dynamics::{
    Aerodynamics, BuiltCar, ContactCache, LinearResult, LinearSettings, VehicleParams, VehicleSpec,
    linear_critical_speed,
};
use hunting_results::{Detail, FailureKind, JobFailure, JobOutput, JobResult, LinearRecord};
use serde::Deserialize;
use serde_json::{Value, json};

use crate::assessment::{AssessedTrackRun, AssessmentPlan, AssessmentSpec, assessment_output};
use crate::record::{
    cycle_forces_records, cycle_safety, equilibrium_record, linear_output, nonlinear_output,
};

use hunting_dynamics::units::KMH;

/// The design's `solver` object.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSpec {
    /// A vehicle file (JSON: `VehicleParams`, or a tagged model such as
    /// `"model": "cooperrider"`), relative to the working directory; default the built-in
    /// CRH2-type car.
    pub vehicle: Option<PathBuf>,
    pub linear: LinearSpec,
    pub nonlinear: NonlinearSpec,
    /// The on-track assessment of an `assessment` job (`crate::assessment`).
    pub assessment: AssessmentSpec,
}

/// Linear search settings at the edge (km/h).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinearSpec {
    pub speed_min_kmh: Option<f64>,
    pub speed_max_kmh: Option<f64>,
    pub speed_step_kmh: Option<f64>,
    pub max_speed_step_kmh: Option<f64>,
    pub step_safety: Option<f64>,
    pub scan_past_crossing_kmh: Option<f64>,
    pub tolerance_kmh: Option<f64>,
}

/// Path-following settings at the edge (km/h, mm); integrator and classifier in SI (s).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NonlinearSpec {
    pub step_kmh: Option<f64>,
    pub resolution_kmh: Option<f64>,
    pub min_speed_kmh: Option<f64>,
    pub max_speed_kmh: Option<f64>,
    pub start_speed_kmh: Option<f64>,
    pub start_margin: Option<f64>,
    pub disturbance_mm: Option<f64>,
    pub integrator: Option<IntegratorSpec>,
    pub classify: Option<ClassifySettings>,
    pub refine: Option<Refine>,
    pub shooting: Option<ShootingSettings>,
    pub search: Option<SearchSpec>,
    /// Assess the guiding forces of every stable cycle found (EN 14363 ΣY and frame
    /// acceleration on the cycle, the record's `cycle_safety`); default `true`. About 0.1 s
    /// of CPU per cycle (`docs/performance.md`); `false` leaves the record without it.
    pub cycle_safety: Option<bool>,
    /// `shooting.integrator`, taken out of `shooting` before it is read (`SolverSpec::from_value`)
    /// so that the keys it leaves out keep shooting's defaults.
    #[serde(skip)]
    pub shooting_integrator: Option<IntegratorSpec>,
}

/// An integrator object at the edge: every key optional, the rest from the analysis's
/// defaults (module docs).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorSpec {
    pub method: Option<Method>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    pub max_step: Option<f64>,
    pub max_steps: Option<usize>,
    pub sample_interval: Option<f64>,
}

impl IntegratorSpec {
    /// `base` with the keys this object names.
    fn over(&self, base: &IntegratorSettings) -> IntegratorSettings {
        IntegratorSettings {
            method: self.method.unwrap_or(base.method),
            rtol: self.rtol.unwrap_or(base.rtol),
            atol: self.atol.unwrap_or(base.atol),
            max_step: self.max_step.unwrap_or(base.max_step),
            max_steps: self.max_steps.unwrap_or(base.max_steps),
            sample_interval: self.sample_interval.unwrap_or(base.sample_interval),
        }
    }
}

/// The multi-start search at the edge (km/h, mm); see `SearchSettings` for the defaults.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchSpec {
    /// Start speeds as factors of the linear critical speed, -.
    pub start_factors: Option<Vec<f64>>,
    /// Explicit start speeds, km/h (replace the factors).
    pub start_speeds_kmh: Option<Vec<f64>>,
    /// Start amplitudes of the wheelsets' lateral displacement, mm.
    pub amplitudes_mm: Option<Vec<f64>>,
    pub same_attractor_tolerance: Option<f64>,
    /// Longest brute-force run, s.
    pub attractor_max_time: Option<f64>,
    pub cross_check_offset_kmh: Option<f64>,
    /// Length of each cross-check run, s.
    pub cross_check_time: Option<f64>,
    /// Take a mirrored start's run as its twin's mirror image on a symmetric car.
    pub skip_mirror_images: Option<bool>,
}

impl SearchSpec {
    fn settings(&self) -> SearchSettings {
        let d = SearchSettings::default();
        SearchSettings {
            start_factors: self.start_factors.clone().unwrap_or(d.start_factors),
            start_parameters: self
                .start_speeds_kmh
                .as_ref()
                .map_or(d.start_parameters, |v| v.iter().map(|s| s * KMH).collect()),
            amplitudes: self
                .amplitudes_mm
                .as_ref()
                .map_or(d.amplitudes, |v| v.iter().map(|a| a * 1e-3).collect()),
            same_attractor_tolerance: self
                .same_attractor_tolerance
                .unwrap_or(d.same_attractor_tolerance),
            attractor_max_time: self.attractor_max_time.unwrap_or(d.attractor_max_time),
            cross_check_offset: self
                .cross_check_offset_kmh
                .map_or(d.cross_check_offset, |v| v * KMH),
            cross_check_time: self.cross_check_time.unwrap_or(d.cross_check_time),
            skip_mirror_images: self.skip_mirror_images.unwrap_or(d.skip_mirror_images),
        }
    }
}

impl SolverSpec {
    /// Parses the design's `solver` object; errors name the field.
    pub fn from_value(value: &Value) -> anyhow::Result<SolverSpec> {
        if value.is_null() {
            return Ok(SolverSpec::default());
        }
        let mut value = value.clone();
        let shooting_integrator = match value
            .pointer_mut("/nonlinear/shooting")
            .and_then(Value::as_object_mut)
            .and_then(|shooting| shooting.remove("integrator"))
        {
            Some(v) => Some(serde_json::from_value::<IntegratorSpec>(v).context(
                "field `solver.nonlinear.shooting.integrator`: expected { method?: \"dopri5\" | \
                 \"dop853\", rtol?, atol?, max_step?, max_steps?, sample_interval? }",
            )?),
            None => None,
        };
        let mut spec: SolverSpec = serde_json::from_value(value).context(
            "field `solver`: expected { vehicle?, linear?: {speed_min_kmh, speed_max_kmh, \
             speed_step_kmh, max_speed_step_kmh, step_safety, scan_past_crossing_kmh, \
             tolerance_kmh}, nonlinear?: {step_kmh, resolution_kmh, min_speed_kmh, \
             max_speed_kmh, start_speed_kmh, start_margin, disturbance_mm, integrator, classify, \
             refine: \"by_trend\" | \"always\" | \"never\", shooting, search: {start_factors, \
             start_speeds_kmh, amplitudes_mm, same_attractor_tolerance, attractor_max_time, \
             cross_check_offset_kmh, cross_check_time, skip_mirror_images}}, assessment?: \
             {track, band_m, length_km, seed, speeds_kmh, f0_hz} }",
        )?;
        spec.nonlinear.shooting_integrator = shooting_integrator;
        Ok(spec)
    }

    pub fn linear_settings(&self) -> LinearSettings {
        let d = LinearSettings::default();
        let l = &self.linear;
        LinearSettings {
            speed_min: l.speed_min_kmh.map_or(d.speed_min, |v| v * KMH),
            speed_max: l.speed_max_kmh.map_or(d.speed_max, |v| v * KMH),
            speed_step: l.speed_step_kmh.map_or(d.speed_step, |v| v * KMH),
            max_speed_step: l.max_speed_step_kmh.map_or(d.max_speed_step, |v| v * KMH),
            step_safety: l.step_safety.unwrap_or(d.step_safety),
            scan_past_crossing: l
                .scan_past_crossing_kmh
                .map_or(d.scan_past_crossing, |v| v * KMH),
            tolerance: l.tolerance_kmh.map_or(d.tolerance, |v| v * KMH),
            ..d
        }
    }

    pub fn nonlinear_settings(&self) -> NonlinearSettings {
        let d = NonlinearSettings::default();
        let n = &self.nonlinear;
        NonlinearSettings {
            integrator: n
                .integrator
                .as_ref()
                .map_or(d.integrator.clone(), |i| i.over(&d.integrator)),
            classify: n.classify.clone().unwrap_or(d.classify.clone()),
            start_parameter: n.start_speed_kmh.map(|v| v * KMH).or(d.start_parameter),
            start_margin: n.start_margin.unwrap_or(d.start_margin),
            disturbance: n.disturbance_mm.map_or(d.disturbance, |v| v * 1e-3),
            step: n.step_kmh.map_or(d.step, |v| v * KMH),
            resolution: n.resolution_kmh.map_or(d.resolution, |v| v * KMH),
            min_parameter: n.min_speed_kmh.map_or(d.min_parameter, |v| v * KMH),
            max_parameter: n.max_speed_kmh.map_or(d.max_parameter, |v| v * KMH),
            search: n
                .search
                .as_ref()
                .map_or(d.search.clone(), SearchSpec::settings),
        }
    }

    /// Shooting settings: the design's, else the defaults, with the continuation
    /// stopped at the path-following range's lowest speed.
    pub fn shooting_settings(&self) -> ShootingSettings {
        let mut s = self.nonlinear.shooting.clone().unwrap_or_default();
        if let Some(i) = &self.nonlinear.shooting_integrator {
            s.integrator = i.over(&ShootingSettings::default().integrator);
        }
        if s.min_parameter == f64::NEG_INFINITY {
            s.min_parameter = self.nonlinear_settings().min_parameter;
        }
        s
    }

    pub fn refine(&self) -> Refine {
        self.nonlinear.refine.unwrap_or_default()
    }

    /// Everything the nonlinear critical speed is set by.
    pub fn critical_speed_settings(&self) -> CriticalSpeedSettings {
        CriticalSpeedSettings {
            nonlinear: self.nonlinear_settings(),
            refine: self.refine(),
            shooting: self.shooting_settings(),
        }
    }

    /// The base vehicle: the file named by `vehicle` (either model kind), or the built-in
    /// CRH2-type car.
    pub fn base_vehicle(&self) -> anyhow::Result<VehicleSpec> {
        match &self.vehicle {
            None => Ok(VehicleSpec::Crh2(VehicleParams::crh2_default())),
            Some(path) => VehicleSpec::from_json_file(path)
                .with_context(|| format!("field `solver.vehicle`: reading {}", path.display())),
        }
    }
}

/// The vehicle-dynamics solver for design jobs and for the one-car commands: every way to a
/// solved job goes through [`DynamicsSolver::solve_job`].
#[derive(Debug)]
pub struct DynamicsSolver {
    base: VehicleSpec,
    linear: LinearSettings,
    critical: CriticalSpeedSettings,
    /// Whether a nonlinear job assesses the forces of its stable cycles.
    cycle_safety: bool,
    /// Contact tables by wheel/rail pair and the RSGEO table, built once per run.
    contact: ContactCache,
    /// The on-track assessment with its track realised, where the run has assessment jobs.
    assessment: Option<AssessmentPlan>,
}

/// A solved job: the record the runner writes, with the car it was solved on and the dynamics
/// results it was converted from (the one-car commands print and chart those).
#[derive(Debug)]
pub struct SolvedJob {
    /// The job's car.
    pub car: BuiltCar,
    /// The EN 15302 equivalent conicity at 3 mm of the car's wheel/rail pair (`None` for the
    /// Cooperrider car, whose RSGEO table is not a profile pair's geometry, and where Klingel's
    /// equation has no 3 mm solution).
    pub conicity: Option<f64>,
    /// The analysis's dynamics result.
    pub analysis: SolvedAnalysis,
    /// What the runner writes: the record, its detail and statistics.
    pub output: JobOutput,
}

/// The dynamics result a job's record was converted from.
#[derive(Debug)]
pub enum SolvedAnalysis {
    /// The linear critical speed.
    Linear(Box<LinearResult>),
    /// The nonlinear analysis (the forces of its stable cycles, where assessed, are in the
    /// output: the record's `cycle_safety` and the detail's `cycle_forces`).
    Nonlinear(Box<NonlinearAnalysis>),
    /// The runs on irregular track and their assessments, by rising speed.
    Assessment(Vec<AssessedTrackRun>),
}

impl DynamicsSolver {
    /// A solver for the design's `solver` object and the analyses it runs (validated here,
    /// before any job runs; the assessment's track is realised only where `analyses` holds
    /// the assessment).
    pub fn new(solver: &Value, analyses: &[Analysis]) -> anyhow::Result<DynamicsSolver> {
        Self::from_spec(&SolverSpec::from_value(solver)?, analyses)
    }

    /// A solver for parsed settings (`hunting linear --settings FILE` and the design's).
    pub fn from_spec(spec: &SolverSpec, analyses: &[Analysis]) -> anyhow::Result<DynamicsSolver> {
        let base = spec.base_vehicle()?;
        base.validate()
            .context("field `solver.vehicle`: invalid vehicle")?;
        let contact = ContactCache::default();
        if let VehicleSpec::Cooperrider(p) = &base {
            contact
                .rsgeo_table(&p.rsgeo_table)
                .context("field `solver.vehicle`: the RSGEO table")?;
        }
        let linear = spec.linear_settings();
        let nonlinear = spec.nonlinear_settings();
        nonlinear
            .validate()
            .context("field `solver.nonlinear`: invalid settings")?;
        let cycle_safety = spec.nonlinear.cycle_safety.unwrap_or(true);
        let shooting = spec.shooting_settings();
        shooting
            .validate()
            .context("field `solver.nonlinear.shooting`: invalid settings")?;
        let assessment = if analyses.contains(&Analysis::Assessment) {
            Some(AssessmentPlan::new(&spec.assessment).context("field `solver.assessment`")?)
        } else {
            None
        };
        Ok(DynamicsSolver {
            base,
            linear,
            critical: CriticalSpeedSettings {
                nonlinear,
                refine: spec.refine(),
                shooting,
            },
            cycle_safety,
            contact,
            assessment,
        })
    }

    /// Every setting a job's result depends on besides its parameters, resolved (defaults
    /// filled in, SI): it replaces the design's `solver` object before the run, so that the
    /// input hash of `--resume` changes when a default or the base vehicle changes, and the
    /// resolved design on disk says exactly what was solved.
    /// The assessment's settings appear only where the run has assessment jobs, so that the
    /// hashes of a design without them do not change with them.
    pub fn resolved_settings(&self) -> Value {
        let mut settings = json!({
            "vehicle": self.base,
            "linear": self.linear,
            "nonlinear": self.critical.nonlinear,
            "refine": self.critical.refine,
            "shooting": self.critical.shooting,
            "cycle_safety": self.cycle_safety,
            "units": "SI: speeds in m/s, lengths in m, times in s",
        });
        if let (Some(plan), Some(map)) = (&self.assessment, settings.as_object_mut()) {
            map.insert("assessment".to_owned(), plan.resolved());
        }
        settings
    }

    /// The on-track assessment, where the solver was built for it.
    pub fn assessment(&self) -> Option<&AssessmentPlan> {
        self.assessment.as_ref()
    }

    /// The base vehicle every job starts from (before the design's parameters are applied).
    pub fn base_vehicle(&self) -> &VehicleSpec {
        &self.base
    }

    /// The linear search settings.
    pub fn linear_settings(&self) -> &LinearSettings {
        &self.linear
    }

    /// Everything the nonlinear critical speed is set by.
    pub fn critical_settings(&self) -> &CriticalSpeedSettings {
        &self.critical
    }

    /// The job's vehicle: the base with the job's parameters, validated.
    pub fn vehicle(&self, job: &JobInput) -> Result<VehicleSpec, JobFailure> {
        let input = |message: String| JobFailure::new(FailureKind::Input, message);
        let mut spec = self.base.clone();
        for (name, value) in &job.parameters {
            spec.set(name, *value)
                .map_err(|e| input(format!("parameter {name} = {value}: {e}")))?;
        }
        spec.validate()
            .map_err(|e| input(format!("invalid vehicle: {e}")))?;
        Ok(spec)
    }

    /// The job's car (`VehicleSpec::build` in the job's situation) and the EN 15302 equivalent
    /// conicity at 3 mm of its wheel/rail pair.
    pub fn car(&self, job: &JobInput) -> Result<(BuiltCar, Option<f64>), JobFailure> {
        let spec = self.vehicle(job)?;
        let input = |message: String| JobFailure::new(FailureKind::Input, message);
        let car = spec
            .build(aerodynamics(job.situation.crosswind_ms), &self.contact)
            .map_err(|e| input(format!("building the car: {e}")))?;
        let conicity = match &spec {
            // A diagnostic of the pair: where Klingel's equation has no 3 mm solution (a
            // table narrower than 6 mm) the record goes without it, the job does not fail.
            VehicleSpec::Crh2(params) => self
                .contact
                .contact_table(params)
                .ok()
                .and_then(|t| pair_conicity(t.as_ref(), PAIR_CONICITY_AMPLITUDE).ok()),
            VehicleSpec::Cooperrider(_) => None,
        };
        Ok((car, conicity))
    }

    /// Solves one job: the one path from a job to its record, for `hunting run`, `hunting
    /// run-task` (through [`JobSolver::solve`]) and the one-car commands.
    pub fn solve_job(
        &self,
        job: &JobInput,
        linear: Option<&LinearRecord>,
    ) -> Result<SolvedJob, JobFailure> {
        let (car, conicity) = self.car(job)?;
        let model = car.model();
        let solver_failed = |e: hunting_dynamics::DynamicsError| {
            JobFailure::new(FailureKind::Solver, e.to_string())
        };
        let (analysis, output) = match job.analysis {
            Analysis::Linear => {
                let result = linear_critical_speed(model, &self.linear).map_err(solver_failed)?;
                let mut output = linear_output(&result, &self.linear)?;
                if let (Some(crh2), JobResult::Linear(r)) = (car.as_crh2(), &mut output.result) {
                    let speed = match &result.outcome {
                        hunting_dynamics::LinearOutcome::Critical { speed, .. } => Some(*speed),
                        hunting_dynamics::LinearOutcome::StableToLimit { speed_max, .. } => {
                            Some(*speed_max)
                        }
                        hunting_dynamics::LinearOutcome::WheelLift { stable_to, .. } => *stable_to,
                        hunting_dynamics::LinearOutcome::UnstableAtMinimum { .. } => None,
                    };
                    r.equilibrium = speed.and_then(|v| equilibrium_record(crh2, v).ok());
                }
                (SolvedAnalysis::Linear(Box::new(result)), output)
            }
            Analysis::Nonlinear => {
                let linear_kmh = linear.and_then(|r| r.critical_speed_kmh);
                let analysis = critical_speed(model, linear_kmh.map(|v| v * KMH), &self.critical)
                    .map_err(solver_failed)?;
                let mut output = nonlinear_output(&analysis, linear_kmh, &self.critical.nonlinear)?;
                // Whether a stable cycle matters is decided by its guiding forces (EN 14363),
                // not by its amplitude: every cycle found is assessed.
                if let (Some(crh2), JobResult::Nonlinear(r)) = (car.as_crh2(), &mut output.result) {
                    let speed = r.critical_speed_kmh.or(linear_kmh).map(|v| v * KMH);
                    r.equilibrium = speed.and_then(|v| equilibrium_record(crh2, v).ok());
                }
                let safety = match (self.cycle_safety, car.as_crh2()) {
                    (true, Some(crh2)) => Some(branch_safety(
                        crh2,
                        &analysis,
                        &AssessmentSettings::default(),
                    )),
                    _ => None,
                };
                if let Some(safety) = &safety {
                    if let JobResult::Nonlinear(r) = &mut output.result {
                        r.cycle_safety = Some(cycle_safety(safety));
                    }
                    if let Some(Detail::Nonlinear(d)) = &mut output.detail {
                        d.cycle_forces = cycle_forces_records(safety);
                        d.cycle_forces_failed = safety
                            .failed
                            .iter()
                            .map(|(path, speed, e)| (path.clone(), speed / KMH, e.clone()))
                            .collect();
                    }
                }
                let analysis = SolvedAnalysis::Nonlinear(Box::new(analysis));
                (analysis, output)
            }
            Analysis::Assessment => {
                let runs = self.assess(&car)?;
                let output = assessment_output(self.plan()?, &runs);
                (SolvedAnalysis::Assessment(runs), output)
            }
        };
        Ok(SolvedJob {
            car,
            conicity,
            analysis,
            output: with_conicity(output, conicity),
        })
    }
}

impl DynamicsSolver {
    fn plan(&self) -> Result<&AssessmentPlan, JobFailure> {
        self.assessment.as_ref().ok_or_else(|| {
            JobFailure::new(
                FailureKind::Input,
                "an assessment job on a solver built without the assessment (its analyses did \
                 not name it): nothing was run"
                    .to_owned(),
            )
        })
    }

    /// The car over the plan's track at each of its speeds, each run assessed.
    fn assess(&self, car: &BuiltCar) -> Result<Vec<AssessedTrackRun>, JobFailure> {
        let plan = self.plan()?;
        let Some(crh2) = car.as_crh2() else {
            return Err(JobFailure::new(
                FailureKind::Input,
                "the on-track assessment runs the CRH2-type car only: the Cooperrider model has \
                 no track inputs"
                    .to_owned(),
            ));
        };
        plan.speeds
            .iter()
            .map(|&v| {
                let run = run_on_track(crh2, v, &plan.track, &plan.settings).map_err(|e| {
                    JobFailure::new(
                        FailureKind::Solver,
                        format!(
                            "the run at {:.1} km/h over {}: {e}",
                            v / KMH,
                            plan.track.source
                        ),
                    )
                })?;
                let assessment = assess(crh2, &run, &plan.settings);
                Ok(AssessedTrackRun { run, assessment })
            })
            .collect()
    }
}

/// The output with the pair's equivalent conicity in its record.
fn with_conicity(mut output: JobOutput, conicity: Option<f64>) -> JobOutput {
    match &mut output.result {
        JobResult::Linear(r) => r.equivalent_conicity = conicity,
        JobResult::Nonlinear(r) => r.equivalent_conicity = conicity,
        JobResult::Assessment(r) => r.equivalent_conicity = conicity,
    }
    output
}

/// The situation's aerodynamics: `None` = no aerodynamic load at all (seed situation A).
pub fn aerodynamics(crosswind_ms: Option<f64>) -> Aerodynamics {
    match crosswind_ms {
        None => Aerodynamics::None,
        Some(u) => Aerodynamics::crosswind(u),
    }
}

impl JobSolver for DynamicsSolver {
    fn solve(
        &self,
        job: &JobInput,
        linear: Option<&LinearRecord>,
    ) -> Result<JobOutput, JobFailure> {
        self.solve_job(job, linear).map(|solved| solved.output)
    }

    /// Builds the base vehicle's contact table on the run's pool before the jobs start:
    /// built by the first job (under the cache's lock) it ran on one core while the other
    /// workers waited, the serial part of a run of short jobs (issue 12, the linear half).
    fn warm_up(&self) {
        if let VehicleSpec::Crh2(params) = &self.base {
            // An error is the jobs' to report: each asks for the table again.
            let _ = self.contact.contact_table(params);
        }
    }
}

/// `vehicle.json` for the results directory: every parameter with value, unit and source.
pub fn write_vehicle_json(spec: &VehicleSpec, dir: &Path) -> anyhow::Result<()> {
    let entries: Vec<Value> = match spec {
        VehicleSpec::Crh2(params) => params
            .entries()
            .iter()
            .map(|e| {
                json!({ "name": e.info.name, "value": e.value, "unit": e.info.unit,
                        "description": e.info.description, "source": e.source })
            })
            // The crosswind situations' loads come from this table: its label says what it is.
            .chain(std::iter::once(json!({
                "name": AERO_TABLE_ENTRY,
                "value": hunting_dynamics::AeroTable::illustrative().label(),
                "unit": "table",
                "description": "aerodynamic coefficients against yaw angle of the crosswind situations",
                "source": "hunting_dynamics::aero::AeroTable::illustrative (vehicle.md §4)",
            })))
            .collect(),
        VehicleSpec::Cooperrider(params) => params
            .entries()
            .iter()
            .map(|e| {
                json!({ "name": e.info.name, "value": e.value, "unit": e.info.unit,
                        "description": e.info.description, "source": e.source })
            })
            .chain(std::iter::once(json!({
                "name": "cooperrider.rsgeo_table",
                "value": params.rsgeo_table.display().to_string(),
                "unit": "file",
                "description": "RSGEO contact table (S1002 / UIC60 1:40)",
                "source": "DYTSI RSGEO/1o40/RSGEO.dat (LGPL-3.0)",
            })))
            .collect(),
    };
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join("vehicle.json");
    let text = serde_json::to_string_pretty(&entries)?;
    hunting_results::write_text_atomic(&path, &text)
        .with_context(|| format!("writing {}", path.display()))
}

/// The name under which `vehicle.json` lists the aerodynamic coefficient table (the report
/// shows its label beside the crosswind findings).
pub const AERO_TABLE_ENTRY: &str = "aerodynamics.coefficient_table";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refine_setting_reads_its_three_words_and_rejects_others() {
        for (word, refine) in [
            ("by_trend", Refine::ByTrend),
            ("always", Refine::Always),
            ("never", Refine::Never),
        ] {
            let spec = SolverSpec::from_value(&json!({ "nonlinear": { "refine": word } })).unwrap();
            assert_eq!(spec.refine(), refine);
        }
        let err =
            SolverSpec::from_value(&json!({ "nonlinear": { "refine": "sometimes" } })).unwrap_err();
        assert!(format!("{err:#}").contains("sometimes"), "{err:#}");
        let spec =
            SolverSpec::from_value(&json!({ "nonlinear": { "min_speed_kmh": 72 } })).unwrap();
        assert!((spec.shooting_settings().min_parameter - 20.0).abs() < 1e-12);
    }

    /// An integrator object that names some keys keeps the others from its own analysis's
    /// defaults: path following's under `nonlinear`, shooting's under `nonlinear.shooting`
    /// (before, a shooting `{"rtol": 1e-8}` silently took the general atol 1e-8 for
    /// shooting's 1e-10).
    #[test]
    fn a_partial_integrator_keeps_the_defaults_of_its_analysis() {
        let path = NonlinearSettings::default().integrator;
        let shooting = ShootingSettings::default().integrator;
        assert_ne!(path.rtol, IntegratorSettings::default().rtol);
        assert_ne!(shooting.atol, IntegratorSettings::default().atol);
        let spec = SolverSpec::from_value(&json!({ "nonlinear": {
            "integrator": { "atol": 1e-9 },
            "shooting": { "integrator": { "rtol": 1e-8 }, "fd_step": 2e-7 } } }))
        .unwrap();
        let n = spec.nonlinear_settings().integrator;
        assert_eq!((n.rtol, n.atol), (path.rtol, 1e-9));
        assert_eq!(n.sample_interval, path.sample_interval);
        let s = spec.shooting_settings();
        assert_eq!(
            (s.integrator.rtol, s.integrator.atol),
            (1e-8, shooting.atol)
        );
        assert_eq!(s.fd_step, 2e-7);
        // Nothing given: the analyses' own defaults.
        let none = SolverSpec::from_value(&json!({})).unwrap();
        assert_eq!(none.nonlinear_settings().integrator, path);
        assert_eq!(none.shooting_settings().integrator, shooting);
        // An unknown key is refused with the field named.
        let err = SolverSpec::from_value(&json!({ "nonlinear": {
            "shooting": { "integrator": { "rtoll": 1e-8 } } } }))
        .unwrap_err();
        let msg = format!("{err:#}");
        assert!(
            msg.contains("solver.nonlinear.shooting.integrator") && msg.contains("rtoll"),
            "{msg}"
        );
        let err =
            SolverSpec::from_value(&json!({ "nonlinear": { "integrator": { "rtoll": 1e-8 } } }))
                .unwrap_err();
        assert!(format!("{err:#}").contains("rtoll"), "{err:#}");
    }
}
