//! One-car commands for engineers who are not running a design: `hunting vehicle show`,
//! `hunting linear`, `hunting nonlinear`, `hunting simulate`.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};
use hunting_dynamics::nonlinear::{
    CrossCheck, InitialState, IntegratorSettings, MotionState, Outcome, Resolution, critical_speed,
    running_safety, simulate,
};
use hunting_dynamics::{
    Car, CooperriderCar, HuntingModel, LinearOutcome, VehicleParams, VehicleSpec,
    linear_critical_speed,
};
use hunting_results::Analysis;

use crate::charts;
use crate::cli::{CarArgs, SimulateArgs};
use crate::solver::{SolverSpec, aerodynamics};

use hunting_dynamics::units::KMH;

/// A built car of either model kind.
pub enum BuiltCar {
    Crh2(Box<Car>),
    Cooperrider(Box<CooperriderCar>),
}

impl BuiltCar {
    fn model(&self) -> &dyn HuntingModel {
        match self {
            BuiltCar::Crh2(car) => car.as_ref(),
            BuiltCar::Cooperrider(car) => car.as_ref(),
        }
    }
}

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

    pub(crate) fn params(&self, spec: &SolverSpec) -> anyhow::Result<VehicleSpec> {
        let mut params = spec.base_vehicle()?;
        for (name, value) in self.overrides()? {
            params
                .set(&name, value)
                .with_context(|| format!("--set {name}={value}"))?;
        }
        params.validate().context("invalid vehicle")?;
        Ok(params)
    }

    pub(crate) fn car(&self, spec: &VehicleSpec) -> anyhow::Result<BuiltCar> {
        match spec {
            VehicleSpec::Crh2(params) => Car::new(params, aerodynamics(self.crosswind))
                .map(|car| BuiltCar::Crh2(Box::new(car)))
                .context("building the car"),
            VehicleSpec::Cooperrider(params) => {
                if self.crosswind.is_some() {
                    bail!("--crosswind: the cooperrider model has no aerodynamic loads");
                }
                CooperriderCar::new(params)
                    .map(|car| BuiltCar::Cooperrider(Box::new(car)))
                    .context("building the cooperrider car")
            }
        }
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

/// `hunting vehicle show`: every parameter with value, unit and source.
pub fn vehicle_show(
    out: &mut impl Write,
    vehicle: Option<&PathBuf>,
    json: bool,
) -> anyhow::Result<ExitCode> {
    let spec = match vehicle {
        None => VehicleSpec::Crh2(VehicleParams::crh2_default()),
        Some(path) => VehicleSpec::from_json_file(path)
            .with_context(|| format!("reading {}", path.display()))?,
    };
    let params = match spec {
        VehicleSpec::Crh2(params) => params,
        VehicleSpec::Cooperrider(params) => {
            if json {
                writeln!(out, "{}", serde_json::to_string_pretty(&params)?)?;
                return Ok(ExitCode::SUCCESS);
            }
            writeln!(
                out,
                "model: cooperrider (DYTSI), RSGEO table {}",
                params.rsgeo_table.display()
            )?;
            writeln!(
                out,
                "{:<40} {:>16} {:<8} source",
                "parameter", "value", "unit"
            )?;
            for e in params.entries() {
                writeln!(
                    out,
                    "{:<40} {:>16} {:<8} {}",
                    e.info.name,
                    format!("{}", e.value),
                    e.info.unit,
                    e.source
                )?;
            }
            return Ok(ExitCode::SUCCESS);
        }
    };
    if json {
        writeln!(out, "{}", serde_json::to_string_pretty(&params)?)?;
        return Ok(ExitCode::SUCCESS);
    }
    writeln!(
        out,
        "{:<36} {:>16} {:<8} source",
        "parameter", "value", "unit"
    )?;
    for e in params.entries() {
        writeln!(
            out,
            "{:<36} {:>16} {:<8} {}",
            e.info.name,
            format!("{}", e.value),
            e.info.unit,
            e.source
        )?;
    }
    // The crosswind situations' coefficients (seed Eq. (10)), with what the table is.
    let table = hunting_dynamics::AeroTable::illustrative();
    writeln!(
        out,
        "\naerodynamic coefficients of the crosswind situations: {}",
        table.label()
    )?;
    writeln!(
        out,
        "{:>8} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}",
        "β/deg", "C_D", "C_C", "C_L", "C_Mx", "C_My", "C_Mz"
    )?;
    for &beta in table.yaw_angles() {
        let c = table.at(beta);
        writeln!(
            out,
            "{:>8.1} {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3}",
            beta.to_degrees(),
            c.drag,
            c.side,
            c.lift,
            c.roll + 0.0,
            c.pitch,
            c.yaw
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

/// `hunting linear`: linear critical speed, hunting mode and root locus of one car.
pub fn linear(out: &mut impl Write, args: &CarArgs) -> anyhow::Result<ExitCode> {
    let spec = args.spec()?;
    let params = args.params(&spec)?;
    let built = args.car(&params)?;
    let car = built.model();
    let settings = spec.linear_settings();
    let clock = std::time::Instant::now();
    let r = linear_critical_speed(car, &settings).context("linear critical speed")?;
    if args.json {
        let outcome = crate::record::linear_output(&r, &settings);
        return print_record(out, args, Analysis::Linear, outcome, clock);
    }
    writeln!(out, "situation: {}", args.situation())?;
    if let Some(line) = pair_conicity(&built) {
        writeln!(out, "{line}")?;
    }
    match &r.outcome {
        LinearOutcome::Critical {
            speed,
            mode,
            kinematic,
            ..
        } => {
            writeln!(out, "linear critical speed: {:.1} km/h", speed / KMH)?;
            writeln!(
                out,
                "hunting mode: {:?}, {:.3} Hz, damping ratio {:.2e}",
                mode.kind, mode.frequency_hz, mode.damping_ratio
            )?;
            let shares: Vec<String> = mode
                .participation
                .iter()
                .map(|b| format!("{} {:.0}%", b.body, 100.0 * b.share))
                .collect();
            writeln!(out, "kinetic-energy shares: {}", shares.join(", "))?;
            if let Some(k) = kinematic {
                writeln!(
                    out,
                    "equivalent conicity {:.4}; kinematic bogie frequency {:.3} Hz; ratio {:.3}",
                    k.equivalent_conicity, k.kinematic_frequency_hz, k.ratio
                )?;
            }
        }
        LinearOutcome::StableToLimit { speed_max, .. } => {
            writeln!(
                out,
                "stable up to the top of the search range, {:.0} km/h",
                speed_max / KMH
            )?;
        }
        LinearOutcome::UnstableAtMinimum { speed_min, mode } => {
            writeln!(
                out,
                "unstable already at {:.0} km/h ({:?}, {:.3} Hz)",
                speed_min / KMH,
                mode.kind,
                mode.frequency_hz
            )?;
        }
    }
    let dir = args.out_dir()?;
    let v: Vec<f64> = r.root_locus.speeds.iter().map(|s| s / KMH).collect();
    let re: Vec<f64> = r.root_locus.tracked.iter().map(|e| e.re).collect();
    let im: Vec<f64> = r.root_locus.tracked.iter().map(|e| e.im).collect();
    charts::write_csv(
        &dir.join("root_locus.csv"),
        &[
            "speed_kmh",
            "hunting_re_per_s",
            "hunting_im_rad_per_s",
            "max_real_part_per_s",
        ],
        &[&v, &re, &im, &r.max_real_part],
    )?;
    let marker: Vec<(f64, String)> = r
        .outcome
        .critical_speed()
        .map(|s| (s / KMH, "V_c".to_string()))
        .into_iter()
        .collect();
    let a = charts::write(
        dir,
        "max_real_part",
        "Largest real part of the eigenvalues",
        "running speed / (km/h)",
        "max Re λ / (1/s)",
        vec![charts::line("max Re λ", &v, &r.max_real_part)],
        marker,
    )?;
    let b = charts::write(
        dir,
        "root_locus",
        "Root locus of the hunting eigenvalue",
        "Re λ / (1/s)",
        "Im λ / (rad/s)",
        vec![charts::line("hunting eigenvalue", &re, &im)],
        vec![(0.0, "Re = 0".to_string())],
    )?;
    writeln!(out, "wrote {a}, {b}, root_locus.csv")?;
    Ok(ExitCode::SUCCESS)
}

/// `--json`: the job record as a design run writes it (case 0: not from a design; the
/// values are the `--set` overrides, SI), one line; exit 1 when the job failed.
fn print_record(
    out: &mut impl Write,
    args: &CarArgs,
    analysis: Analysis,
    outcome: Result<hunting_results::JobOutput, hunting_results::JobFailure>,
    clock: std::time::Instant,
) -> anyhow::Result<ExitCode> {
    // The same overrides the car was built with (parsed there first, so they are valid here).
    let values = args.overrides()?.into_iter().collect();
    let situation = match args.crosswind {
        None => "no_wind".to_string(),
        Some(u) => format!("crosswind_{u}"),
    };
    let meta = hunting_results::JobMeta {
        job_id: format!("{situation}-{}", analysis.as_str()),
        case: 0,
        situation,
        analysis,
        levels: Vec::new(),
        values,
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

/// `hunting nonlinear`: nonlinear critical speed by path following (refined by shooting per
/// the settings' `refine`) and the bifurcation diagram.
pub fn nonlinear(out: &mut impl Write, args: &CarArgs) -> anyhow::Result<ExitCode> {
    let spec = args.spec()?;
    let params = args.params(&spec)?;
    let built = args.car(&params)?;
    let car = built.model();
    let linear =
        linear_critical_speed(car, &spec.linear_settings()).context("linear critical speed")?;
    let vc = linear.outcome.critical_speed();
    let clock = std::time::Instant::now();
    let analysis = critical_speed(car, vc, &spec.critical_speed_settings())
        .context("nonlinear critical speed")?;
    if args.json {
        let outcome = crate::record::nonlinear_output(
            &analysis,
            vc.map(|v| v / KMH),
            &spec.nonlinear_settings(),
        );
        return print_record(out, args, Analysis::Nonlinear, outcome, clock);
    }
    let r = &analysis.path;
    writeln!(out, "situation: {}", args.situation())?;
    if let Some(line) = pair_conicity(&built) {
        writeln!(out, "{line}")?;
    }
    match vc {
        Some(v) => writeln!(out, "linear critical speed: {:.1} km/h", v / KMH)?,
        None => writeln!(out, "linear: stable up to the top of the search range")?,
    }
    match &r.outcome {
        Outcome::Critical {
            parameter,
            bracket,
            amplitude,
            frequency,
            by_trend,
        } => {
            let caveat = if *by_trend {
                "; decided by the amplitude trend at the time limit, less certain"
            } else {
                ""
            };
            writeln!(
                out,
                "path following: {:.1} km/h (bracket {:.1}–{:.1} km/h{caveat})",
                parameter / KMH,
                bracket[0] / KMH,
                bracket[1] / KMH
            )?;
            writeln!(
                out,
                "limit cycle at the fold: amplitude {:.2} mm{}",
                amplitude * 1e3,
                frequency
                    .map(|f| format!(", {f:.3} Hz"))
                    .unwrap_or_default()
            )?;
        }
        Outcome::NoLimitCycle { start_parameter } => writeln!(
            out,
            "no limit cycle at the start speed {:.1} km/h",
            start_parameter / KMH
        )?,
        Outcome::CycleBelowRange { lowest_parameter } => writeln!(
            out,
            "the limit cycle survives down to {:.1} km/h",
            lowest_parameter / KMH
        )?,
        Outcome::Failed { parameter, error } => writeln!(
            out,
            "path following failed at {:.1} km/h: {error}",
            parameter / KMH
        )?,
    }
    if let Some(search) = &analysis.search {
        let starts: Vec<String> = search
            .start_parameters
            .iter()
            .map(|v| format!("{:.1}", v / KMH))
            .collect();
        writeln!(
            out,
            "search: {} brute-force runs at {} km/h, {} branches",
            search.attractors.len(),
            starts.join(", "),
            search.branches.len()
        )?;
        for (i, b) in search.branches.iter().enumerate() {
            let a = &search.attractors[b.attractor];
            let fold = match (b.joins, b.fold()) {
                (Some(j), _) => format!("joins branch {j}"),
                (None, Some(f)) => format!("fold {:.1} km/h", f / KMH),
                (None, None) => format!("{:?}", b.path.outcome),
            };
            let lowest = b.path.lowest_cycle();
            writeln!(
                out,
                "  branch {i}{}: from {} {:.1} mm at {:.1} km/h (cycle {:.2} mm{}), {fold}{}",
                if search.adopted == Some(i) {
                    " (adopted)"
                } else {
                    ""
                },
                a.pattern,
                a.start_amplitude * 1e3,
                a.parameter / KMH,
                a.amplitude * 1e3,
                if a.flange_contact {
                    ", flange contact"
                } else {
                    ""
                },
                lowest
                    .map(|p| format!(
                        "; lowest cycle {:.2} mm at {:.1} km/h{}",
                        p.amplitudes.first().copied().unwrap_or(0.0) * 1e3,
                        p.parameter / KMH,
                        if p.flange_contact {
                            ", flange contact"
                        } else {
                            ""
                        }
                    ))
                    .unwrap_or_default()
            )?;
        }
        let derailed = search
            .attractors
            .iter()
            .filter(|a| {
                matches!(
                    a.kind,
                    hunting_dynamics::nonlinear::AttractorKind::Derailed(_)
                )
            })
            .count();
        if derailed > 0 {
            writeln!(out, "  {derailed} brute-force runs derailed")?;
        }
    }
    writeln!(
        out,
        "path-following work: {} rhs evaluations, {} steps, {:.0} s simulated, {:.1} s wall",
        r.stats.rhs_evaluations, r.stats.steps_accepted, r.stats.simulated_time, r.stats.wall_time
    )?;
    match &analysis.shooting {
        None => writeln!(out, "shooting: not run (refine = {:?})", spec.refine())?,
        Some(Err(e)) => writeln!(out, "shooting failed, path following stands: {e}")?,
        Some(Ok(refined)) => {
            let sh = &refined.result;
            for c in &refined.candidates {
                writeln!(
                    out,
                    "shooting start {} at {:.1} km/h: {}",
                    c.start,
                    c.start_parameter / KMH,
                    match (c.fold, &c.error) {
                        (Some(f), None) => format!("fold at {:.2} km/h", f / KMH),
                        (_, Some(e)) => e.clone(),
                        (None, None) => format!("no fold ({:?})", c.end),
                    }
                )?;
            }
            match sh.fold {
                Some(f) => writeln!(
                    out,
                    "shooting: fold at {:.2} km/h, amplitude {:.2} mm ({} orbits, continuation \
                     ended {:?})",
                    f.parameter / KMH,
                    f.amplitude * 1e3,
                    sh.branch.len(),
                    sh.end
                )?,
                None => writeln!(out, "shooting: no fold (continuation ended {:?})", sh.end)?,
            }
            writeln!(
                out,
                "shooting work: {} rhs evaluations, {:.1} s wall",
                sh.stats.rhs_evaluations, sh.stats.wall_time
            )?;
        }
    }
    if let Some(p) = r.lowest_cycle() {
        let amplitudes: Vec<String> = r
            .observables
            .iter()
            .zip(&p.amplitudes)
            .map(|(name, a)| format!("{name} {:.2}", a * 1e3))
            .collect();
        writeln!(
            out,
            "branch at its fold (lowest cycle, {:.1} km/h): amplitudes {} mm; {}; flange \
             contact {}",
            p.parameter / KMH,
            amplitudes.join(", "),
            p.frequency
                .map_or("frequency -".to_string(), |f| format!("{f:.3} Hz")),
            if p.flange_contact { "yes" } else { "no" }
        )?;
    }
    write_cross_check(out, &analysis.cross_check)?;
    for d in &analysis.descents {
        writeln!(
            out,
            "descent from the cycle kept at {:.1} km/h (below {:.1} km/h): {}",
            d.from_parameter / KMH,
            d.above_critical / KMH,
            match (&d.path.outcome, d.critical()) {
                (_, Some((v, m))) => format!("fold at {:.1} km/h ({})", v / KMH, m.as_str()),
                (Outcome::NoLimitCycle { .. }, None) => {
                    "the cycle decays when classified in full (a slow transient)".to_string()
                }
                (Outcome::CycleBelowRange { lowest_parameter }, None) => format!(
                    "the cycle holds down to {:.1} km/h, the lowest speed tried",
                    lowest_parameter / KMH
                ),
                (Outcome::Failed { parameter, error }, None) => {
                    format!("failed at {:.1} km/h: {error}", parameter / KMH)
                }
                (Outcome::Critical { .. }, None) => "no fold".to_string(),
            }
        )?;
        if let Some(Err(e)) = &d.shooting {
            writeln!(out, "  shooting failed: {e}")?;
        }
        write_cross_check(out, &d.cross_check)?;
    }
    if let Some((v, method)) = analysis.critical() {
        writeln!(
            out,
            "nonlinear critical speed: {:.1} km/h ({})",
            v / KMH,
            method.as_str()
        )?;
    }
    if let Some(b) = analysis.bounds() {
        let side = |x: Option<(f64, hunting_dynamics::nonlinear::BoundingRun)>| {
            x.map_or("none".to_string(), |(v, r)| {
                format!("{:.1} km/h ({})", v / KMH, r.as_str())
            })
        };
        writeln!(
            out,
            "bounded by: the highest run that decayed {}, the lowest that kept a settled cycle {}",
            side(b.decayed),
            side(b.cycle)
        )?;
    }
    if let BuiltCar::Crh2(crh2) = &built {
        write_branch_safety(out, crh2, &analysis)?;
    }
    if let Resolution::Unresolved { fold, lowest_cycle } = analysis.resolution() {
        match lowest_cycle {
            Some(lowest_cycle) => writeln!(
                out,
                "UNRESOLVED: the fold at {:.1} km/h and a cycle kept at {:.1} km/h disagree \
                 after {} descents; the lower speed is reported",
                fold / KMH,
                lowest_cycle / KMH,
                analysis.descents.len()
            )?,
            None => writeln!(
                out,
                "UNRESOLVED: the cycle at the fold {:.1} km/h decayed in the cross-check run \
                 above it; the fold is reported",
                fold / KMH
            )?,
        }
    }
    let dir = args.out_dir()?;
    let mut pts: Vec<_> = r.bifurcation.iter().collect();
    pts.sort_by(|a, b| a.parameter.total_cmp(&b.parameter));
    let v: Vec<f64> = pts.iter().map(|p| p.parameter / KMH).collect();
    let mut header = vec![
        "speed_kmh".to_string(),
        "limit_cycle".to_string(),
        "flange_contact".to_string(),
        "frequency_hz".to_string(),
    ];
    header.extend(r.observables.iter().map(|o| format!("{o}_amplitude_mm")));
    let state: Vec<f64> = pts
        .iter()
        .map(|p| f64::from(u8::from(p.state == MotionState::LimitCycle)))
        .collect();
    let flange: Vec<f64> = pts
        .iter()
        .map(|p| f64::from(u8::from(p.flange_contact)))
        .collect();
    let freq: Vec<f64> = pts
        .iter()
        .map(|p| p.frequency.unwrap_or(f64::NAN))
        .collect();
    let amps: Vec<Vec<f64>> = (0..r.observables.len())
        .map(|j| {
            pts.iter()
                .map(|p| p.amplitudes.get(j).copied().unwrap_or(f64::NAN) * 1e3)
                .collect()
        })
        .collect();
    let mut cols: Vec<&[f64]> = vec![&v, &state, &flange, &freq];
    cols.extend(amps.iter().map(|a| a.as_slice()));
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    charts::write_csv(&dir.join("bifurcation.csv"), &header_refs, &cols)?;
    let mut series: Vec<_> = r
        .observables
        .iter()
        .zip(&amps)
        .take(4)
        .map(|(name, a)| {
            let mut s = charts::line(name, &v, a);
            s.style = hunting_report::chart::SeriesStyle::LineAndPoints;
            s
        })
        .collect();
    if let Some(Ok(refined)) = &analysis.shooting {
        let sh = &refined.result;
        let mut orbits: Vec<_> = sh.branch.iter().collect();
        orbits.sort_by(|a, b| a.parameter.total_cmp(&b.parameter));
        let sv: Vec<f64> = orbits.iter().map(|o| o.parameter / KMH).collect();
        let stable: Vec<f64> = orbits
            .iter()
            .map(|o| f64::from(u8::from(o.stable)))
            .collect();
        let freq: Vec<f64> = orbits.iter().map(|o| 1.0 / o.period).collect();
        let rho: Vec<f64> = orbits.iter().map(|o| o.max_multiplier).collect();
        let amp: Vec<Vec<f64>> = (0..r.observables.len())
            .map(|j| {
                orbits
                    .iter()
                    .map(|o| o.amplitudes.get(j).copied().unwrap_or(f64::NAN) * 1e3)
                    .collect()
            })
            .collect();
        let mut header = vec![
            "speed_kmh".to_string(),
            "stable".to_string(),
            "frequency_hz".to_string(),
            "max_floquet_multiplier".to_string(),
        ];
        header.extend(r.observables.iter().map(|o| format!("{o}_amplitude_mm")));
        let mut cols: Vec<&[f64]> = vec![&sv, &stable, &freq, &rho];
        cols.extend(amp.iter().map(|a| a.as_slice()));
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        charts::write_csv(&dir.join("shooting_branch.csv"), &header_refs, &cols)?;
        if let Some(primary) = amp.first() {
            let name = r.observables.first().map_or("primary", String::as_str);
            series.push(charts::line(&format!("{name} (shooting)"), &sv, primary));
        }
    }
    let mut markers = Vec::new();
    if let Some(v) = vc {
        markers.push((v / KMH, "linear V_c".to_string()));
    }
    if let Some((v, _)) = analysis.critical() {
        markers.push((v / KMH, "nonlinear V_n".to_string()));
    }
    let c = charts::write(
        dir,
        "bifurcation",
        &format!("Bifurcation diagram — {}", args.situation()),
        "running speed / (km/h)",
        "lateral amplitude / mm",
        series,
        markers,
    )?;
    writeln!(out, "wrote {c}, bifurcation.csv")?;
    Ok(ExitCode::SUCCESS)
}

/// `hunting simulate`: a time history at one speed from a disturbance.
pub fn simulate_cmd(out: &mut impl Write, args: &SimulateArgs) -> anyhow::Result<ExitCode> {
    let spec = args.car.spec()?;
    let params = args.car.params(&spec)?;
    let built = args.car.car(&params)?;
    let integrator: IntegratorSettings = spec.nonlinear_settings().integrator;
    let system = built.model().system();
    let h = simulate(
        &*system,
        args.speed_kmh * KMH,
        &InitialState::Disturbed {
            size: args.disturbance_mm * 1e-3,
        },
        args.duration_s,
        args.output_interval_s,
        &integrator,
    )
    .with_context(|| {
        format!(
            "simulating {} s at {} km/h",
            args.duration_s, args.speed_kmh
        )
    })?;
    let dir = args.car.out_dir()?;
    let names: Vec<String> = h.observables.iter().map(|o| o.name.clone()).collect();
    let series_mm: Vec<Vec<f64>> = (0..names.len())
        .map(|j| {
            h.observable(j)
                .unwrap_or_default()
                .iter()
                .map(|x| x * 1e3)
                .collect()
        })
        .collect();
    let mut header = vec!["time_s".to_string()];
    header.extend(names.iter().map(|n| format!("{n}_mm")));
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut cols: Vec<&[f64]> = vec![&h.time];
    cols.extend(series_mm.iter().map(|s| s.as_slice()));
    charts::write_csv(&dir.join("time_history.csv"), &header_refs, &cols)?;
    let series = names
        .iter()
        .zip(&series_mm)
        .take(4)
        .map(|(n, s)| charts::line(n, &h.time, s))
        .collect();
    let c = charts::write(
        dir,
        "time_history",
        &format!(
            "Wheelset lateral displacement at {} km/h — {}",
            args.speed_kmh,
            args.car.situation()
        ),
        "time / s",
        "lateral displacement / mm",
        series,
        vec![],
    )?;
    let last: Vec<String> = names
        .iter()
        .zip(&series_mm)
        .map(|(n, s)| format!("{n} {:+.3} mm", s.last().copied().unwrap_or(f64::NAN)))
        .collect();
    let simulated = h.time.last().copied().unwrap_or(0.0);
    writeln!(
        out,
        "simulated {simulated:.3} s of {} s at {} km/h ({}); final: {}",
        args.duration_s,
        args.speed_kmh,
        args.car.situation(),
        last.join(", ")
    )?;
    let car = match &built {
        BuiltCar::Crh2(car) => car.as_ref(),
        BuiltCar::Cooperrider(_) => {
            cooperrider_safety(out, &h)?;
            writeln!(
                out,
                "wrote {c}, time_history.csv ({} rhs evaluations, {:.2} s wall)",
                h.stats.rhs_evaluations, h.stats.wall_time
            )?;
            return Ok(ExitCode::SUCCESS);
        }
    };
    let safety = running_safety(car, &h).context("running safety of the time history")?;
    let max_y: Vec<String> = safety
        .max_lateral
        .iter()
        .enumerate()
        .map(|(i, y)| format!("wheelset{} {:.2} mm", i + 1, y * 1e3))
        .collect();
    writeln!(out, "largest |y|: {}", max_y.join(", "))?;
    match safety.first_flange_contact {
        Some(t) => writeln!(
            out,
            "flange contact: first at t = {t:.3} s, {:.3} s in contact in all",
            safety.flange_contact_time
        )?,
        None => writeln!(out, "flange contact: none")?,
    }
    match safety.first_wheel_lift {
        Some(t) => writeln!(out, "wheel lift: first at t = {t:.3} s")?,
        None => writeln!(out, "wheel lift: none")?,
    }
    writeln!(
        out,
        "derailment quotient: largest 2 m mean Y/Q {:.3} (Nadal limit {:.3} at a {:.1}° flange)",
        safety.max_derailment_quotient,
        safety.nadal_limit,
        safety.flange_angle.to_degrees()
    )?;
    write_derailment(out, safety.derailment.as_ref())?;
    writeln!(
        out,
        "wrote {c}, time_history.csv ({} rhs evaluations, {:.2} s wall)",
        h.stats.rhs_evaluations, h.stats.wall_time
    )?;
    Ok(ExitCode::SUCCESS)
}

/// The derailment line of a simulation's summary.
fn write_derailment(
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

/// The Cooperrider car's running summary: largest |y| per wheelset from the equilibrium,
/// flange contact (contact angle above `cooperrider::FLANGE_CONTACT_ANGLE`) and derailment
/// (a wheelset past its RSGEO table). DYTSI's model has no Y/Q or wheel-lift criterion.
fn cooperrider_safety(
    out: &mut impl Write,
    h: &hunting_dynamics::nonlinear::TimeHistory,
) -> anyhow::Result<()> {
    let max_y: Vec<String> = (0..4)
        .map(|w| {
            let largest = h
                .observable(w)
                .unwrap_or_default()
                .iter()
                .fold(0.0f64, |m, y| m.max(y.abs()));
            format!("wheelset{} {:.2} mm", w + 1, largest * 1e3)
        })
        .collect();
    writeln!(out, "largest |y|: {}", max_y.join(", "))?;
    let dt = match h.time.as_slice() {
        [a, b, ..] => b - a,
        _ => 0.0,
    };
    match h.flange_contact.iter().position(|&f| f) {
        Some(i) => writeln!(
            out,
            "flange contact: first at t = {:.3} s, {:.3} s in contact in all",
            h.time[i],
            dt * h.flange_contact.iter().filter(|&&f| f).count() as f64
        )?,
        None => writeln!(out, "flange contact: none")?,
    }
    write_derailment(out, h.derailment.as_ref())?;
    Ok(())
}

/// The cross-check's two runs and its verdict, one line each.
fn write_cross_check(
    out: &mut impl std::io::Write,
    check: &Option<Result<CrossCheck, String>>,
) -> std::io::Result<()> {
    match check {
        None => {}
        Some(Err(e)) => writeln!(out, "cross-check failed: {e}")?,
        Some(Ok(c)) => {
            for (r, want) in [(&c.above, "oscillate"), (&c.below, "decay")] {
                writeln!(
                    out,
                    "cross-check at {:.1} km/h (must {want}): amplitude {:.2} → {:.2} mm, {}",
                    r.parameter / KMH,
                    r.first_amplitude * 1e3,
                    r.last_amplitude * 1e3,
                    if r.oscillating {
                        "oscillating"
                    } else {
                        "decayed"
                    }
                )?;
            }
            writeln!(
                out,
                "cross-check {}",
                if c.agrees { "agrees" } else { "DISAGREES" }
            )?;
        }
    }
    Ok(())
}

/// The guiding forces of every stable cycle the analysis kept (issue 28: the safety of every
/// branch): ΣY and frame acceleration rms on the cycle against the EN 14363 limits, and the
/// lowest speed at which a stable cycle exceeds the ΣY limit.
fn write_branch_safety(
    out: &mut impl Write,
    car: &Car,
    analysis: &hunting_dynamics::nonlinear::NonlinearAnalysis,
) -> anyhow::Result<()> {
    use hunting_dynamics::assessment::{AssessedCycle, AssessmentSettings, branch_safety};
    let safety = branch_safety(car, analysis, &AssessmentSettings::default());
    writeln!(
        out,
        "safety of the stable cycles (on perfect track, band-passed at the cycle's frequency ± 2 Hz; \
         per branch its lowest cycle and its largest ΣY ratio):"
    )?;
    let line = |c: &AssessedCycle| {
        let f = &c.forces;
        format!(
            "  {} at {:>6.1} km/h: amplitude {:.2} mm, {:.2} Hz; ΣY rms {:>6.2} kN of {:.2} \
             (ratio {:.3}); ÿ+ rms {:.2} m/s² of {:.2} (ratio {:.3}); Y/Q max {:.2}; flange {}",
            c.path,
            f.speed / KMH,
            c.amplitude * 1e3,
            f.frequency,
            f.sum_y_rms * 1e-3,
            f.sum_y_limit * 1e-3,
            f.sum_y_ratio,
            f.frame_rms,
            f.frame_limit,
            f.frame_ratio,
            f.max_quotient,
            if f.flange_contact { "yes" } else { "no" }
        )
    };
    for (path, speed, e) in &safety.failed {
        writeln!(out, "  {path} at {:.1} km/h: {e}", speed / KMH)?;
    }
    // Per path (they are grouped, each by rising speed): its lowest cycle and its largest ratio.
    let mut start = 0;
    while start < safety.cycles.len() {
        let path = &safety.cycles[start].path;
        let end = start
            + safety.cycles[start..]
                .iter()
                .take_while(|c| &c.path == path)
                .count();
        let group = &safety.cycles[start..end];
        let largest = group
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.forces.sum_y_ratio.total_cmp(&b.1.forces.sum_y_ratio))
            .map(|(k, _)| k);
        for (k, c) in group.iter().enumerate() {
            if k == 0 || Some(k) == largest {
                writeln!(out, "{}", line(c))?;
            }
        }
        start = end;
    }
    match (safety.first_sum_y_exceeded(), safety.largest_sum_y()) {
        (Some(c), _) => writeln!(
            out,
            "lowest speed at which a stable cycle exceeds the ΣY limit: {:.1} km/h ({})",
            c.forces.speed / KMH,
            c.path
        )?,
        (None, Some(c)) => writeln!(
            out,
            "no stable cycle found exceeds the ΣY limit ({} cycles; the largest ratio {:.3} \
             at {:.1} km/h, {})",
            safety.cycles.len(),
            c.forces.sum_y_ratio,
            c.forces.speed / KMH,
            c.path
        )?,
        (None, None) => writeln!(out, "no stable cycle to assess")?,
    }
    if let Some(c) = safety.first_frame_exceeded() {
        writeln!(
            out,
            "lowest speed at which a stable cycle exceeds the frame-acceleration limit: {:.1} km/h \
             ({})",
            c.forces.speed / KMH,
            c.path
        )?;
    }
    Ok(())
}

/// The wheel/rail pair of a CRH2-type car and its EN 15302 equivalent conicity at 3 mm
/// (issue 29: printed wherever a pair is named), from Δr(y) of the car's own contact geometry.
fn pair_conicity(built: &BuiltCar) -> Option<String> {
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
