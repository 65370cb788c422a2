//! The `JobSolver` the CLI runs: a design job mapped onto the dynamics crate's linear and
//! nonlinear analyses, and the design's `solver` settings (km/h and mm at this edge, SI inside).
//!
//! The design's `solver` object (all keys optional, unknown keys are errors):
//! ```json
//! { "vehicle": "vehicles/my-car.json",
//!   "linear":    { "speed_min_kmh": 50, "speed_max_kmh": 1600, "speed_step_kmh": 10, "tolerance_kmh": 0.1 },
//!   "nonlinear": { "step_kmh": 10, "resolution_kmh": 1, "min_speed_kmh": 50, "max_speed_kmh": 1500,
//!                  "start_speed_kmh": null, "start_margin": 0.05, "disturbance_mm": 8,
//!                  "integrator": { "rtol": 1e-6, "atol": 1e-8 }, "classify": { "settle_time": 3 },
//!                  "refine": "by_trend", "shooting": { "integrator": { "rtol": 1e-8 } } } }
//! ```
//! `refine` says when the path-following fold is refined by shooting and continuation
//! (`refine_by_shooting`): `by_trend` (default) when a run at the bracket needed the
//! end-of-time trend rule, `always`, or `never`; `shooting` holds `ShootingSettings` (SI).
//! Defaults are those of `LinearSettings::default()` / `NonlinearSettings::default()` in the
//! dynamics crate, which document their reasons.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use anyhow::Context;
use hunting_design::{Analysis, JobInput, JobOutput, JobSolver};
use hunting_dynamics::contact::ContactTable;
use hunting_dynamics::cooperrider::RsgeoTable;
use hunting_dynamics::linear::RootLocus;
use hunting_dynamics::linear::with_crossing_mode;
use hunting_dynamics::nonlinear::{
    AttractorKind, BranchPoint, CarShooting, ClassifySettings, CrossCheck, IntegratorSettings,
    MotionState, NonlinearResult, NonlinearSettings, Outcome, SearchResult, SearchSettings,
    ShootingSettings, cross_check, refine_by_shooting, search_critical,
};
use hunting_dynamics::vehicle::WheelRailParams;
use hunting_dynamics::{
    Aerodynamics, Car, CooperriderCar, HuntingModel, LinearOutcome, LinearResult, LinearSettings,
    VehicleParams, VehicleSpec, linear_critical_speed,
};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

/// km/h → m/s.
const KMH: f64 = 1.0 / 3.6;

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
    pub integrator: Option<IntegratorSettings>,
    pub classify: Option<ClassifySettings>,
    pub refine: Option<Refine>,
    pub shooting: Option<ShootingSettings>,
    pub search: Option<SearchSpec>,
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
        }
    }
}

/// When the path-following fold is refined by shooting.
///
/// Default `by_trend`: where both ends of the bracket settled by the amplitude
/// criterion, path following is converged to its resolution (situation A of the
/// default car: 250.3 km/h against 251.0 by shooting, and the step, tolerance and
/// disturbance tests move it by < 1 km/h); where the trend rule decided, transients
/// outlast the time limit and path following is low by up to 6 km/h (situation C:
/// 304.5 against 310.3 km/h), which shooting does not depend on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Refine {
    #[default]
    ByTrend,
    Always,
    Never,
}

impl SolverSpec {
    /// Parses the design's `solver` object; errors name the field.
    pub fn from_value(value: &Value) -> anyhow::Result<SolverSpec> {
        if value.is_null() {
            return Ok(SolverSpec::default());
        }
        serde_json::from_value(value.clone()).context(
            "field `solver`: expected { vehicle?, linear?: {speed_min_kmh, speed_max_kmh, \
             speed_step_kmh, max_speed_step_kmh, step_safety, scan_past_crossing_kmh, \
             tolerance_kmh}, nonlinear?: {step_kmh, resolution_kmh, min_speed_kmh, \
             max_speed_kmh, start_speed_kmh, start_margin, disturbance_mm, integrator, classify, \
             refine: \"by_trend\" | \"always\" | \"never\", shooting, search: {start_factors, \
             start_speeds_kmh, amplitudes_mm, same_attractor_tolerance, attractor_max_time, \
             cross_check_offset_kmh, cross_check_time}} }",
        )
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
            integrator: n.integrator.clone().unwrap_or(d.integrator.clone()),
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
        if s.min_parameter == f64::NEG_INFINITY {
            s.min_parameter = self.nonlinear_settings().min_parameter;
        }
        s
    }

    pub fn refine(&self) -> Refine {
        self.nonlinear.refine.unwrap_or_default()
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

/// The vehicle-dynamics solver for design jobs.
#[derive(Debug)]
pub struct DynamicsSolver {
    base: VehicleSpec,
    /// The Cooperrider car's RSGEO table, read once (design factors do not change it).
    rsgeo: Option<Arc<RsgeoTable>>,
    linear: LinearSettings,
    nonlinear: NonlinearSettings,
    refine: Refine,
    shooting: ShootingSettings,
    /// Contact tables by wheel/rail pair: a table takes ~0.5 s to build and the design
    /// factors rarely change the wheel/rail pair, so each is built once per run.
    tables: Mutex<Vec<(WheelRailParams, Arc<ContactTable>)>>,
}

impl DynamicsSolver {
    /// A solver for the design's `solver` object (validated here, before any job runs).
    pub fn new(solver: &Value) -> anyhow::Result<DynamicsSolver> {
        let spec = SolverSpec::from_value(solver)?;
        let base = spec.base_vehicle()?;
        base.validate()
            .context("field `solver.vehicle`: invalid vehicle")?;
        let rsgeo = match &base {
            VehicleSpec::Cooperrider(p) => Some(Arc::new(
                RsgeoTable::from_file(&p.rsgeo_table)
                    .context("field `solver.vehicle`: the RSGEO table")?,
            )),
            VehicleSpec::Crh2(_) => None,
        };
        let linear = spec.linear_settings();
        let nonlinear = spec.nonlinear_settings();
        nonlinear
            .validate()
            .context("field `solver.nonlinear`: invalid settings")?;
        let shooting = spec.shooting_settings();
        shooting
            .validate()
            .context("field `solver.nonlinear.shooting`: invalid settings")?;
        Ok(DynamicsSolver {
            base,
            rsgeo,
            linear,
            nonlinear,
            refine: spec.refine(),
            shooting,
            tables: Mutex::new(Vec::new()),
        })
    }

    /// Every setting a job's result depends on besides its parameters, resolved (defaults
    /// filled in, SI): it replaces the design's `solver` object before the run, so that the
    /// input hash of `--resume` changes when a default or the base vehicle changes, and the
    /// resolved design on disk says exactly what was solved.
    pub fn resolved_settings(&self) -> Value {
        json!({
            "vehicle": self.base,
            "linear": self.linear,
            "nonlinear": self.nonlinear,
            "refine": self.refine,
            "shooting": self.shooting,
            "units": "SI: speeds in m/s, lengths in m, times in s",
        })
    }

    /// The base vehicle every job starts from (before the design's parameters are applied).
    pub fn base_vehicle(&self) -> &VehicleSpec {
        &self.base
    }

    fn car(&self, job: &JobInput) -> Result<Box<dyn HuntingModel>, String> {
        let mut spec = self.base.clone();
        for (name, value) in &job.parameters {
            spec.set(name, *value)
                .map_err(|e| format!("parameter {name} = {value}: {e}"))?;
        }
        spec.validate()
            .map_err(|e| format!("invalid vehicle: {e}"))?;
        match &spec {
            VehicleSpec::Crh2(params) => {
                let table = self.table(params)?;
                Car::with_contact(
                    params,
                    aerodynamics(job.situation.crosswind_ms),
                    table,
                    Car::creep_law(params),
                )
                .map(|car| Box::new(car) as Box<dyn HuntingModel>)
                .map_err(|e| format!("building the car: {e}"))
            }
            VehicleSpec::Cooperrider(params) => {
                if let Some(u) = job.situation.crosswind_ms {
                    return Err(format!(
                        "the cooperrider model has no aerodynamic loads: situation with \
                         crosswind {u} m/s"
                    ));
                }
                let table = self.rsgeo.clone().ok_or("the RSGEO table was not read")?;
                CooperriderCar::with_table(params, table)
                    .map(|car| Box::new(car) as Box<dyn HuntingModel>)
                    .map_err(|e| format!("building the cooperrider car: {e}"))
            }
        }
    }

    fn table(&self, params: &VehicleParams) -> Result<Arc<ContactTable>, String> {
        let mut tables = self.tables.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((_, t)) = tables.iter().find(|(wr, _)| *wr == params.wheel_rail) {
            return Ok(t.clone());
        }
        let table = Car::contact_table(params).map_err(|e| format!("contact table: {e}"))?;
        tables.push((params.wheel_rail.clone(), table.clone()));
        Ok(table)
    }
}

/// The situation's aerodynamics: `None` = no aerodynamic load at all (seed situation A).
pub fn aerodynamics(crosswind_ms: Option<f64>) -> Aerodynamics {
    match crosswind_ms {
        None => Aerodynamics::None,
        Some(u) => Aerodynamics::crosswind(u),
    }
}

impl JobSolver for DynamicsSolver {
    fn solve(&self, job: &JobInput, linear: Option<&Value>) -> Result<JobOutput, String> {
        let car = self.car(job)?;
        let car = car.as_ref();
        match job.analysis {
            Analysis::Linear => {
                let result = linear_critical_speed(car, &self.linear)
                    .and_then(|r| with_crossing_mode(car, r))
                    .map_err(|e| e.to_string())?;
                linear_output(&result, &self.linear)
            }
            Analysis::Nonlinear => {
                let linear_kmh = linear
                    .and_then(|v| v.get("critical_speed_kmh"))
                    .and_then(Value::as_f64);
                let analysis = nonlinear_analysis(
                    car,
                    linear_kmh.map(|v| v * KMH),
                    &self.nonlinear,
                    self.refine,
                    &self.shooting,
                )
                .map_err(|e| e.to_string())?;
                nonlinear_output(&analysis, linear_kmh, &self.nonlinear)
            }
        }
    }
}

/// The job record of a linear result (docs/results-format.md), speeds in km/h.
pub fn linear_output(r: &LinearResult, s: &LinearSettings) -> Result<JobOutput, String> {
    let limit_kmh = s.speed_max / KMH;
    let result = match &r.outcome {
        LinearOutcome::Critical {
            speed,
            bracket,
            mode,
            kinematic,
        } => json!({
            "critical_speed_kmh": speed / KMH,
            "outcome": "critical",
            "search_limit_kmh": limit_kmh,
            "bracket_kmh": [bracket[0] / KMH, bracket[1] / KMH],
            "frequency_hz": mode.frequency_hz,
            "damping_ratio": mode.damping_ratio,
            "mode": mode.kind,
            "participation": mode.participation,
            "kinematic": kinematic,
        }),
        LinearOutcome::StableToLimit {
            speed_max,
            max_real_part,
        } => json!({
            "critical_speed_kmh": null,
            "outcome": "stable_to_limit",
            "search_limit_kmh": speed_max / KMH,
            "max_real_part_at_limit": max_real_part,
        }),
        LinearOutcome::UnstableAtMinimum { speed_min, mode } => {
            return Err(format!(
                "unstable already at the lowest speed searched, {:.1} km/h (mode {:?}, {:.2} Hz, \
                 damping ratio {:.4}): the linear critical speed is below the search range",
                speed_min / KMH,
                mode.kind,
                mode.frequency_hz,
                mode.damping_ratio
            ));
        }
    };
    Ok(JobOutput {
        result,
        detail: Some(linear_detail(&r.root_locus, &r.max_real_part)),
        stats: serde_json::to_value(&r.stats).map_err(|e| e.to_string())?,
    })
}

/// Root locus and largest real part against speed, for the report's Figs. 2 and 4.
pub fn linear_detail(rl: &RootLocus, max_real_part: &[f64]) -> Value {
    let speeds_kmh: Vec<f64> = rl.speeds.iter().map(|v| v / KMH).collect();
    let eigenvalues: Vec<Vec<[f64; 2]>> = rl
        .eigenvalues
        .iter()
        .map(|vs| vs.iter().map(|e| [e.re, e.im]).collect())
        .collect();
    let hunting: Vec<[f64; 2]> = rl.tracked.iter().map(|e| [e.re, e.im]).collect();
    json!({
        "root_locus": { "speeds_kmh": speeds_kmh, "eigenvalues": eigenvalues },
        "max_real_part": { "speeds_kmh": speeds_kmh, "values": max_real_part },
        "hunting": hunting,
    })
}

/// The multi-start search, shooting on its adopted branch when `refine` asks
/// for it, and the cross-check of the adopted speed.
#[derive(Debug, Clone)]
pub struct NonlinearAnalysis {
    /// The adopted branch's path following (the branch with the lowest fold), or
    /// the branch or search outcome that explains why there is none.
    pub path: NonlinearResult,
    /// `None`: not asked for; `Some(Err)`: shooting failed (the message), and
    /// path following's fold stands.
    pub shooting: Option<Result<CarShooting, String>>,
    /// Every brute-force run and every branch (`None` in hand-built analyses).
    pub search: Option<SearchResult>,
    /// Runs at V_n ± 2 km/h from the adopted branch's lowest cycle.
    pub cross_check: Option<Result<CrossCheck, String>>,
}

impl NonlinearAnalysis {
    /// The adopted nonlinear critical speed, m/s, and the method that gave it.
    pub fn critical(&self) -> Option<(f64, &'static str)> {
        if let Some(Ok(r)) = &self.shooting
            && let Some(fold) = r.result.fold
        {
            return Some((fold.parameter, "shooting"));
        }
        self.path.critical().map(|v| (v, "path_following"))
    }
}

/// The multi-start search (`search_critical`: the lowest fold over every stable
/// branch found from large and small starts above the linear critical speed),
/// then shooting on the adopted branch when `refine` says so, then the
/// cross-check. A shooting or cross-check failure does not fail the analysis:
/// path following's fold is kept and the error recorded.
pub fn nonlinear_analysis(
    car: &dyn HuntingModel,
    linear_critical: Option<f64>,
    settings: &NonlinearSettings,
    refine: Refine,
    shooting: &ShootingSettings,
) -> Result<NonlinearAnalysis, hunting_dynamics::DynamicsError> {
    let system = car.system();
    let system = &*system;
    let search = search_critical(system, linear_critical, settings)?;
    let path = match search.adopted_path() {
        Some(p) => p.clone(),
        None => match search.branches.iter().find(|b| b.joins.is_none()) {
            Some(b) => b.path.clone(),
            None => NonlinearResult {
                outcome: Outcome::NoLimitCycle {
                    start_parameter: search.start_parameters.first().copied().unwrap_or(f64::NAN),
                },
                observables: system
                    .observables()
                    .iter()
                    .map(|o| o.name.clone())
                    .collect(),
                bifurcation: Vec::new(),
                stats: search.stats,
            },
        },
    };
    let wanted = match (&path.outcome, refine) {
        (Outcome::Critical { by_trend, .. }, Refine::ByTrend) => *by_trend,
        (Outcome::Critical { .. }, Refine::Always) => true,
        _ => false,
    };
    let shooting = wanted.then(|| {
        refine_by_shooting(car, &path, linear_critical, shooting).map_err(|e| e.to_string())
    });
    let mut analysis = NonlinearAnalysis {
        path,
        shooting,
        search: Some(search),
        cross_check: None,
    };
    if let Some((vn, method)) = analysis.critical()
        && let Some(start) = cross_check_start(&analysis, method)
    {
        analysis.cross_check =
            Some(cross_check(system, vn, &start, settings).map_err(|e| e.to_string()));
    }
    Ok(analysis)
}

/// A state on the adopted cycle near the fold for the cross-check: the stable
/// orbit nearest the shooting fold, or else path following's lowest cycle that
/// settled by the amplitude criterion (one decided by the trend rule may be a
/// slow transient below the fold), or else its lowest cycle.
fn cross_check_start(analysis: &NonlinearAnalysis, method: &str) -> Option<Vec<f64>> {
    if method == "shooting"
        && let Some(Ok(refined)) = &analysis.shooting
        && let Some(orbit) = refined
            .result
            .branch
            .iter()
            .filter(|o| o.stable && !o.state.is_empty())
            .min_by(|a, b| a.parameter.total_cmp(&b.parameter))
    {
        return Some(orbit.state.clone());
    }
    let settled = analysis
        .path
        .bifurcation
        .iter()
        .filter(|p| {
            p.state == MotionState::LimitCycle && !p.final_state.is_empty() && !p.decided_by_trend
        })
        .min_by(|a, b| a.parameter.total_cmp(&b.parameter));
    settled
        .or_else(|| analysis.path.lowest_cycle())
        .map(|p| p.final_state.clone())
}

/// The job record of a nonlinear result, speeds in km/h, amplitudes in m.
pub fn nonlinear_output(
    analysis: &NonlinearAnalysis,
    linear_kmh: Option<f64>,
    s: &NonlinearSettings,
) -> Result<JobOutput, String> {
    let r = &analysis.path;
    let mut result = match &r.outcome {
        Outcome::Critical {
            parameter,
            bracket,
            amplitude,
            frequency,
            by_trend,
        } => json!({
            "critical_speed_kmh": parameter / KMH,
            "outcome": "critical",
            "method": "path_following",
            "path_following_kmh": parameter / KMH,
            // True when a run at the bracket ended undecided at classify.max_time and the
            // amplitude trend decided it: the fold is then less certain than the bracket says.
            "decided_by_trend": by_trend,
            "bracket_kmh": [bracket[0] / KMH, bracket[1] / KMH],
            "amplitude_at_fold_mm": amplitude * 1e3,
            "frequency_hz": frequency,
            "linear_critical_speed_kmh": linear_kmh,
        }),
        Outcome::NoLimitCycle { start_parameter } if linear_kmh.is_none() => json!({
            "critical_speed_kmh": null,
            "outcome": "stable_to_limit",
            "search_limit_kmh": start_parameter / KMH,
            "note": format!(
                "no limit cycle from a {:.1} mm disturbance at {:.0} km/h (linear: stable to its limit)",
                s.disturbance * 1e3, start_parameter / KMH),
        }),
        Outcome::NoLimitCycle { start_parameter } => {
            return Err(format!(
                "no limit cycle at the start speed {:.1} km/h, above the linear critical speed \
                 {:.1} km/h, from a {:.1} mm disturbance",
                start_parameter / KMH,
                linear_kmh.unwrap_or(f64::NAN),
                s.disturbance * 1e3
            ));
        }
        Outcome::CycleBelowRange { lowest_parameter } => {
            return Err(format!(
                "the limit cycle survives down to the lowest speed tried, {:.1} km/h: the \
                 nonlinear critical speed is below the search range",
                lowest_parameter / KMH
            ));
        }
        Outcome::Failed { parameter, error } => {
            return Err(format!(
                "path following failed at {:.1} km/h: {error}",
                parameter / KMH
            ));
        }
    };
    let mut stats = serde_json::to_value(r.stats).map_err(|e| e.to_string())?;
    if let Some(search) = &analysis.search {
        stats = serde_json::to_value(search.stats).map_err(|e| e.to_string())?;
        result["search"] = search_summary(search);
        if let Some(b) = search.adopted {
            let branch = &search.branches[b];
            let start = &search.attractors[branch.attractor];
            let lowest = branch.path.lowest_cycle();
            result["branch"] = json!({
                "index": b,
                "pattern": start.pattern,
                "start_kmh": start.parameter / KMH,
                "start_amplitude_mm": start.start_amplitude * 1e3,
                "amplitude_at_fold_mm": lowest.and_then(|p| p.amplitudes.first()).map(|a| a * 1e3),
                "flange_contact": lowest.map(|p| p.flange_contact),
            });
        }
    }
    match &analysis.cross_check {
        None => {}
        Some(Err(e)) => result["cross_check_error"] = json!(e),
        Some(Ok(c)) => {
            let run = |r: &hunting_dynamics::nonlinear::CheckRun| {
                json!({
                    "speed_kmh": r.parameter / KMH,
                    "first_amplitude_mm": r.first_amplitude * 1e3,
                    "last_amplitude_mm": r.last_amplitude * 1e3,
                    "oscillating": r.oscillating,
                    "derailment": r.derailment,
                })
            };
            result["cross_check"] = json!({
                "above": run(&c.above),
                "below": run(&c.below),
                "agrees": c.agrees,
            });
        }
    }
    match &analysis.shooting {
        None => {}
        Some(Err(e)) => result["shooting_error"] = json!(e),
        Some(Ok(refined)) => {
            let sh = &refined.result;
            stats["shooting"] = serde_json::to_value(sh.stats).map_err(|e| e.to_string())?;
            let candidates: Vec<Value> = refined
                .candidates
                .iter()
                .map(|c| {
                    json!({
                        "start": c.start,
                        "start_kmh": c.start_parameter / KMH,
                        "fold_kmh": c.fold.map(|f| f / KMH),
                        "end": c.end,
                        "error": c.error,
                    })
                })
                .collect();
            let summary = json!({
                "fold_kmh": sh.fold.map(|f| f.parameter / KMH),
                "amplitude_at_fold_mm": sh.fold.map(|f| f.amplitude * 1e3),
                "points": sh.branch.len(),
                "end": sh.end,
                "candidates": candidates,
            });
            result["shooting"] = summary;
            if let Some(fold) = sh.fold {
                // The orbit nearest the fold gives the frequency there.
                let nearest = sh.branch.iter().min_by(|a, b| {
                    (a.parameter - fold.parameter)
                        .abs()
                        .total_cmp(&(b.parameter - fold.parameter).abs())
                });
                result["critical_speed_kmh"] = json!(fold.parameter / KMH);
                result["method"] = json!("shooting");
                result["amplitude_at_fold_mm"] = json!(fold.amplitude * 1e3);
                result["frequency_hz"] = json!(nearest.map(|o| 1.0 / o.period));
            }
        }
    }
    Ok(JobOutput {
        result,
        detail: Some(nonlinear_detail(analysis, linear_kmh)),
        stats,
    })
}

/// The search in brief: the start speeds, the runs by what they ended on, and
/// each branch's start and fold.
fn search_summary(search: &SearchResult) -> Value {
    let count = |f: &dyn Fn(&AttractorKind) -> bool| {
        search.attractors.iter().filter(|a| f(&a.kind)).count()
    };
    let branches: Vec<Value> = search
        .branches
        .iter()
        .map(|b| {
            let a = &search.attractors[b.attractor];
            let lowest = b.path.lowest_cycle();
            json!({
                "pattern": a.pattern,
                "start_kmh": a.parameter / KMH,
                "start_amplitude_mm": a.start_amplitude * 1e3,
                "cycle_amplitude_mm": a.amplitude * 1e3,
                "fold_kmh": b.fold().map(|f| f / KMH),
                "joins": b.joins,
                "outcome": b.path.outcome,
                "amplitude_at_fold_mm": lowest.and_then(|p| p.amplitudes.first()).map(|v| v * 1e3),
                "flange_contact": lowest.map(|p| p.flange_contact),
            })
        })
        .collect();
    json!({
        "start_speeds_kmh": search.start_parameters.iter().map(|v| v / KMH).collect::<Vec<_>>(),
        "runs": search.attractors.len(),
        "cycles": count(&|k| matches!(k, AttractorKind::Cycle)),
        "decayed": count(&|k| matches!(k, AttractorKind::Decayed)),
        "derailed": count(&|k| matches!(k, AttractorKind::Derailed(_))),
        "failed": count(&|k| matches!(k, AttractorKind::Failed(_))),
        "branches": branches,
        "adopted": search.adopted,
    })
}

/// The bifurcation diagram (seed Fig. 3) as the report reads it: the path-following
/// runs, and the shooting branch when there is one.
pub fn nonlinear_detail(analysis: &NonlinearAnalysis, linear_kmh: Option<f64>) -> Value {
    let r = &analysis.path;
    let named = |amplitudes: &[f64]| -> serde_json::Map<String, Value> {
        r.observables
            .iter()
            .zip(amplitudes)
            .map(|(name, a)| (name.clone(), json!(a)))
            .collect()
    };
    // One bifurcation point as the report reads it (docs/results-format.md).
    let point = |p: &BranchPoint| {
        json!({
            "speed_kmh": p.parameter / KMH,
            "amplitudes_m": named(&p.amplitudes),
            "frequency_hz": p.frequency,
            "flange_contact": p.flange_contact,
            "state": match p.state { MotionState::LimitCycle => "limit_cycle", MotionState::Decayed => "decayed" },
            "decided_by_trend": p.decided_by_trend,
            "simulated_time_s": p.stats.simulated_time,
        })
    };
    let points: Vec<Value> = r.bifurcation.iter().map(point).collect();
    let mut detail = json!({ "bifurcation": points, "linear_critical_speed_kmh": linear_kmh });
    if let Some(search) = &analysis.search {
        let branches: Vec<Value> = search
            .branches
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let a = &search.attractors[b.attractor];
                let points: Vec<Value> = b.path.bifurcation.iter().map(point).collect();
                json!({
                    "index": i,
                    "pattern": a.pattern,
                    "start_kmh": a.parameter / KMH,
                    "start_amplitude_mm": a.start_amplitude * 1e3,
                    "fold_kmh": b.fold().map(|f| f / KMH),
                    "joins": b.joins,
                    "adopted": search.adopted == Some(i),
                    "method": "path_following",
                    "points": points,
                })
            })
            .collect();
        detail["branches"] = json!(branches);
        let attractors: Vec<Value> = search
            .attractors
            .iter()
            .map(|a| {
                json!({
                    "speed_kmh": a.parameter / KMH,
                    "pattern": a.pattern,
                    "start_amplitude_mm": a.start_amplitude * 1e3,
                    "kind": a.kind,
                    "amplitude_mm": a.amplitude * 1e3,
                    "frequency_hz": a.frequency,
                    "flange_contact": a.flange_contact,
                    "branch": a.branch,
                })
            })
            .collect();
        detail["attractors"] = json!(attractors);
    }
    if let Some(Ok(refined)) = &analysis.shooting {
        let sh = &refined.result;
        let orbits: Vec<Value> = sh
            .branch
            .iter()
            .map(|o| {
                json!({
                    "speed_kmh": o.parameter / KMH,
                    "amplitudes_m": named(&o.amplitudes),
                    "frequency_hz": 1.0 / o.period,
                    "max_multiplier": o.max_multiplier,
                    "stable": o.stable,
                })
            })
            .collect();
        detail["shooting_branch"] = json!(orbits);
        detail["shooting_fold_kmh"] = json!(sh.fold.map(|f| f.parameter / KMH));
    }
    detail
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
    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))
}

#[cfg(test)]
mod tests {
    use hunting_dynamics::nonlinear::{
        BranchEnd, Fold, Multiplier, Orbit, RunStats, ShootingCandidate, ShootingResult,
    };

    use super::*;

    fn path(by_trend: bool) -> NonlinearResult {
        NonlinearResult {
            outcome: Outcome::Critical {
                parameter: 300.0 * KMH,
                bracket: [299.5 * KMH, 300.5 * KMH],
                amplitude: 1e-3,
                frequency: Some(1.4),
                by_trend,
            },
            observables: vec!["wheelset1.y".into()],
            bifurcation: Vec::new(),
            stats: RunStats::default(),
        }
    }

    fn orbit(speed_kmh: f64, stable: bool) -> Orbit {
        Orbit {
            parameter: speed_kmh * KMH,
            period: 0.8,
            state: Vec::new(),
            amplitudes: vec![1.2e-3],
            trivial_multiplier: Multiplier { re: 1.0, im: 0.0 },
            max_multiplier: if stable { 0.9 } else { 1.1 },
            stable,
            multipliers_computed: true,
            newton_iterations: 2,
            mesh_steps: 200,
        }
    }

    fn shooting(fold_kmh: f64) -> ShootingResult {
        ShootingResult {
            fold: Some(Fold {
                parameter: fold_kmh * KMH,
                amplitude: 1.2e-3,
                lowest_computed: (fold_kmh + 0.01) * KMH,
            }),
            end: BranchEnd::PastFold,
            observables: vec!["wheelset1.y".into()],
            branch: vec![
                orbit(306.0, true),
                orbit(fold_kmh + 0.01, true),
                orbit(fold_kmh + 0.02, false),
            ],
            stats: RunStats::default(),
        }
    }

    fn close(value: &Value, expected: f64) -> bool {
        value.as_f64().is_some_and(|v| (v - expected).abs() < 1e-9)
    }

    #[test]
    fn a_shooting_fold_is_the_reported_speed_and_path_following_is_kept_beside_it() {
        let analysis = NonlinearAnalysis {
            search: None,
            cross_check: None,
            path: path(true),
            shooting: Some(Ok(CarShooting {
                result: shooting(305.0),
                candidates: vec![ShootingCandidate {
                    start: "hopf".into(),
                    start_parameter: 310.0 * KMH,
                    fold: Some(305.0 * KMH),
                    end: Some(BranchEnd::PastFold),
                    error: None,
                }],
            })),
        };
        assert_eq!(analysis.critical().map(|c| c.1), Some("shooting"));
        let out = nonlinear_output(&analysis, Some(310.0), &NonlinearSettings::default()).unwrap();
        let r = &out.result;
        assert_eq!(r["method"], "shooting");
        assert!(close(&r["critical_speed_kmh"], 305.0), "{r}");
        assert!(close(&r["path_following_kmh"], 300.0), "{r}");
        assert_eq!(r["decided_by_trend"], true);
        assert_eq!(r["shooting"]["points"], 3);
        assert_eq!(r["shooting"]["candidates"][0]["start"], "hopf");
        assert!(close(&r["frequency_hz"], 1.0 / 0.8), "{r}");
        let detail = out.detail.unwrap();
        let stable: Vec<bool> = detail["shooting_branch"]
            .as_array()
            .unwrap()
            .iter()
            .map(|o| o["stable"].as_bool().unwrap())
            .collect();
        assert_eq!(stable, [true, true, false]);
        assert!(close(&detail["shooting_fold_kmh"], 305.0));
    }

    #[test]
    fn a_failed_shooting_keeps_path_following_and_records_why() {
        let analysis = NonlinearAnalysis {
            search: None,
            cross_check: None,
            path: path(true),
            shooting: Some(Err("continuation stalled".into())),
        };
        let out = nonlinear_output(&analysis, Some(310.0), &NonlinearSettings::default()).unwrap();
        let r = &out.result;
        assert_eq!(r["method"], "path_following");
        assert!(close(&r["critical_speed_kmh"], 300.0), "{r}");
        assert_eq!(r["shooting_error"], "continuation stalled");
        assert!(out.detail.unwrap().get("shooting_branch").is_none());
    }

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
}
