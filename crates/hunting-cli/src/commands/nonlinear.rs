//! `hunting nonlinear`: the nonlinear critical speed of one car (the multi-start search, path
//! following, shooting where the trend rule decided, the cross-check), its bifurcation diagram
//! and the guiding forces of every stable cycle. The critical speed, the CSV files and the
//! chart come from the job's output (the record and detail `--json` prints and a run writes);
//! the lines on the search, the work and each cycle's forces are the analysis' own diagnostics,
//! which the record keeps only in summary.

use std::io::Write;
use std::process::ExitCode;

use anyhow::bail;
use hunting_dynamics::nonlinear::{CrossCheck, Outcome, Resolution};
use hunting_results::{Analysis, BranchState, Detail};
use hunting_study::SolvedAnalysis;

use crate::charts;
use crate::cli::CarArgs;

use super::car::{pair_conicity, print_record};
use hunting_dynamics::units::KMH;

/// `hunting nonlinear`: nonlinear critical speed by path following (refined by shooting per
/// the settings' `refine`) and the bifurcation diagram.
pub fn nonlinear(out: &mut impl Write, args: &CarArgs) -> anyhow::Result<ExitCode> {
    let (spec, solver) = args.solver(&[Analysis::Linear, Analysis::Nonlinear])?;
    args.vehicle(&solver)?;
    // The linear job first, as the runner chains them: its record's speed starts the search.
    let linear = solver
        .solve_job(&args.job(Analysis::Linear)?, None)
        .map_err(|e| anyhow::anyhow!("linear critical speed: {e}"))?;
    let linear_record = linear.output.result.as_linear();
    let vc = linear_record
        .and_then(|r| r.critical_speed_kmh)
        .map(|v| v * KMH);
    let job = args.job(Analysis::Nonlinear)?;
    let clock = std::time::Instant::now();
    let solved = solver.solve_job(&job, linear_record);
    if args.json {
        return print_record(out, &job, solved.map(|s| s.output), clock);
    }
    let solved = solved.map_err(|e| anyhow::anyhow!("nonlinear critical speed: {e}"))?;
    let SolvedAnalysis::Nonlinear { analysis, safety } = &solved.analysis else {
        bail!(
            "a nonlinear job returned a {} result",
            solved.output.result.analysis()
        );
    };
    let r = &analysis.path;
    writeln!(out, "situation: {}", args.situation())?;
    if let Some(line) = pair_conicity(&solved.car) {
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
    if let Some(rec) = solved.output.result.as_nonlinear()
        && let (Some(v), Some(method)) = (rec.critical_speed_kmh, rec.method)
    {
        writeln!(
            out,
            "nonlinear critical speed: {v:.1} km/h ({})",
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
    if let Some(safety) = safety {
        write_branch_safety(out, safety)?;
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
    // The files and the chart come from the job's output (the detail a run writes), the
    // columns in the car's order of observables.
    let Some(Detail::Nonlinear(detail)) = &solved.output.detail else {
        bail!("the nonlinear job's output has no bifurcation diagram");
    };
    let record = solved.output.result.as_nonlinear();
    let dir = args.out_dir()?;
    let amplitudes_mm = |map: &std::collections::BTreeMap<String, f64>, name: &str| {
        map.get(name).map_or(f64::NAN, |a| a * 1e3)
    };
    let mut pts: Vec<_> = detail.bifurcation.iter().collect();
    pts.sort_by(|a, b| a.speed_kmh.total_cmp(&b.speed_kmh));
    let v: Vec<f64> = pts.iter().map(|p| p.speed_kmh).collect();
    let mut header = vec![
        "speed_kmh".to_string(),
        "limit_cycle".to_string(),
        "flange_contact".to_string(),
        "frequency_hz".to_string(),
    ];
    header.extend(r.observables.iter().map(|o| format!("{o}_amplitude_mm")));
    let state: Vec<f64> = pts
        .iter()
        .map(|p| f64::from(u8::from(p.state == BranchState::LimitCycle)))
        .collect();
    let flange: Vec<f64> = pts
        .iter()
        .map(|p| f64::from(u8::from(p.flange_contact)))
        .collect();
    let freq: Vec<f64> = pts
        .iter()
        .map(|p| p.frequency_hz.unwrap_or(f64::NAN))
        .collect();
    let amps: Vec<Vec<f64>> = r
        .observables
        .iter()
        .map(|name| {
            pts.iter()
                .map(|p| amplitudes_mm(&p.amplitudes_m, name))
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
    if !detail.shooting_branch.is_empty() {
        let mut orbits: Vec<_> = detail.shooting_branch.iter().collect();
        orbits.sort_by(|a, b| a.speed_kmh.total_cmp(&b.speed_kmh));
        let sv: Vec<f64> = orbits.iter().map(|o| o.speed_kmh).collect();
        let stable: Vec<f64> = orbits
            .iter()
            .map(|o| f64::from(u8::from(o.stable)))
            .collect();
        let freq: Vec<f64> = orbits
            .iter()
            .map(|o| o.frequency_hz.unwrap_or(f64::NAN))
            .collect();
        let rho: Vec<f64> = orbits
            .iter()
            .map(|o| o.max_multiplier.unwrap_or(f64::NAN))
            .collect();
        let amp: Vec<Vec<f64>> = r
            .observables
            .iter()
            .map(|name| {
                orbits
                    .iter()
                    .map(|o| amplitudes_mm(&o.amplitudes_m, name))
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
    if let Some(v) = detail.linear_critical_speed_kmh {
        markers.push((v, "linear V_c".to_string()));
    }
    if let Some(v) = record.and_then(|r| r.critical_speed_kmh) {
        markers.push((v, "nonlinear V_n".to_string()));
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
    safety: &hunting_dynamics::assessment::BranchSafety,
) -> anyhow::Result<()> {
    use hunting_dynamics::assessment::AssessedCycle;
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
