//! `hunting nonlinear`: the nonlinear critical speed of one car (the multi-start search, path
//! following, shooting where the trend rule decided, the cross-check), its bifurcation diagram
//! and the guiding forces of every stable cycle. The critical speed, the CSV files and the
//! chart come from the job's output (the record and detail `--json` prints and a run writes).

use std::io::Write;
use std::process::ExitCode;

use anyhow::bail;
use hunting_results::{
    Analysis, BranchOutcome, BranchState, CrossCheckRecord, CycleForcesRecord, Detail,
};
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
    let job = args.job(Analysis::Nonlinear)?;
    let clock = std::time::Instant::now();
    let solved = solver.solve_job(&job, linear_record);
    if args.json {
        return print_record(out, &job, solved.map(|s| s.output), clock);
    }
    let solved = solved.map_err(|e| anyhow::anyhow!("nonlinear critical speed: {e}"))?;
    let SolvedAnalysis::Nonlinear(analysis) = &solved.analysis else {
        bail!(
            "a nonlinear job returned a {} result",
            solved.output.result.analysis()
        );
    };
    // The text is the job's record and detail, as `--json` prints them and a run writes them
    // (the names of the car's observables aside, from the analysis).
    let Some(rec) = solved.output.result.as_nonlinear() else {
        bail!("the nonlinear job's record is missing");
    };
    let Some(Detail::Nonlinear(detail)) = &solved.output.detail else {
        bail!("the nonlinear job's output has no bifurcation diagram");
    };
    let observables = &analysis.path.observables;
    writeln!(out, "situation: {}", args.situation())?;
    if let Some(line) = pair_conicity(&solved.car) {
        writeln!(out, "{line}")?;
    }
    match rec.linear_critical_speed_kmh {
        Some(v) => writeln!(out, "linear critical speed: {v:.1} km/h")?,
        None => writeln!(out, "linear: stable up to the top of the search range")?,
    }
    if let Some(eq) = &rec.equilibrium {
        super::car::write_equilibrium(out, eq)?;
    }
    match (rec.path_following_kmh, rec.bracket_kmh) {
        (Some(v), Some([lo, hi])) => {
            let caveat = if rec.decided_by_trend == Some(true) {
                "; decided by the amplitude trend at the time limit, less certain"
            } else {
                ""
            };
            writeln!(
                out,
                "path following: {v:.1} km/h (bracket {lo:.1}–{hi:.1} km/h{caveat})"
            )?;
            // Path following's lowest cycle: the diagram's lowest point on a cycle.
            if let Some(p) = lowest_cycle(detail) {
                writeln!(
                    out,
                    "limit cycle at the fold: amplitude {:.2} mm{}",
                    observables
                        .first()
                        .and_then(|name| p.amplitudes_m.get(name))
                        .map_or(f64::NAN, |a| a * 1e3),
                    p.frequency_hz
                        .map(|f| format!(", {f:.3} Hz"))
                        .unwrap_or_default()
                )?;
            }
        }
        _ => writeln!(
            out,
            "path following: no fold ({})",
            rec.note.as_deref().unwrap_or(rec.outcome.as_str())
        )?,
    }
    if let Some(search) = &rec.search {
        let starts: Vec<String> = search
            .start_speeds_kmh
            .iter()
            .map(|v| format!("{v:.1}"))
            .collect();
        writeln!(
            out,
            "search: {} brute-force runs at {} km/h, {} branches",
            search.runs,
            starts.join(", "),
            search.branches.len()
        )?;
        for (i, b) in search.branches.iter().enumerate() {
            let fold = match (b.joins, b.fold_kmh) {
                (Some(j), _) => format!("joins branch {j}"),
                (None, Some(f)) => format!("fold {f:.1} km/h"),
                (None, None) => format!("no fold ({})", branch_end(&b.outcome)),
            };
            writeln!(
                out,
                "  branch {i}{}: from {} {:.1} mm at {:.1} km/h (cycle {:.2} mm), {fold}{}",
                if search.adopted == Some(i) {
                    " (adopted)"
                } else {
                    ""
                },
                b.pattern,
                b.start_amplitude_mm,
                b.start_kmh,
                b.cycle_amplitude_mm,
                b.amplitude_at_fold_mm
                    .map(|a| format!(
                        "; lowest cycle {a:.2} mm{}",
                        if b.flange_contact == Some(true) {
                            ", flange contact"
                        } else {
                            ""
                        }
                    ))
                    .unwrap_or_default()
            )?;
        }
        if search.derailed > 0 {
            writeln!(out, "  {} brute-force runs derailed", search.derailed)?;
        }
    }
    writeln!(
        out,
        "search and path-following work: {}",
        work(&solved.output.stats)
    )?;
    match (&rec.shooting, &rec.shooting_error) {
        (_, Some(e)) => writeln!(out, "shooting failed, path following stands: {e}")?,
        (None, None) => writeln!(out, "shooting: not run (refine = {:?})", spec.refine())?,
        (Some(sh), None) => {
            for c in &sh.candidates {
                writeln!(
                    out,
                    "shooting start {} at {:.1} km/h: {}",
                    c.start,
                    c.start_kmh,
                    match (c.fold_kmh, &c.error) {
                        (Some(f), None) => format!("fold at {f:.2} km/h"),
                        (_, Some(e)) => e.clone(),
                        (None, None) => format!("no fold ({})", c.end.as_deref().unwrap_or("-")),
                    }
                )?;
            }
            match sh.fold_kmh {
                Some(f) => writeln!(
                    out,
                    "shooting: fold at {f:.2} km/h, amplitude {:.2} mm ({} orbits, continuation \
                     ended {})",
                    sh.amplitude_at_fold_mm.unwrap_or(f64::NAN),
                    sh.points,
                    sh.end
                )?,
                None => writeln!(out, "shooting: no fold (continuation ended {})", sh.end)?,
            }
            if let Some(w) = solved.output.stats.get("shooting") {
                writeln!(out, "shooting work: {}", work(w))?;
            }
        }
    }
    // The adopted branch at its fold: the lowest cycle of the diagram, every observable.
    if let Some(p) = lowest_cycle(detail) {
        let amplitudes: Vec<String> = observables
            .iter()
            .map(|name| {
                format!(
                    "{name} {:.2}",
                    p.amplitudes_m.get(name).map_or(f64::NAN, |a| a * 1e3)
                )
            })
            .collect();
        writeln!(
            out,
            "branch at its fold (lowest cycle, {:.1} km/h): amplitudes {} mm; {}; flange \
             contact {}",
            p.speed_kmh,
            amplitudes.join(", "),
            p.frequency_hz
                .map_or("frequency -".to_string(), |f| format!("{f:.3} Hz")),
            if p.flange_contact { "yes" } else { "no" }
        )?;
    }
    write_cross_check(
        out,
        rec.cross_check.as_ref(),
        rec.cross_check_error.as_deref(),
    )?;
    for d in &rec.descents {
        writeln!(
            out,
            "descent from the cycle kept at {:.1} km/h (below {:.1} km/h): {}",
            d.from_kmh,
            d.below_kmh,
            match (d.fold_kmh, d.method) {
                (Some(v), Some(m)) => format!("fold at {v:.1} km/h ({})", m.as_str()),
                (Some(v), None) => format!("fold at {v:.1} km/h"),
                (None, _) => match d.outcome.as_str() {
                    "no_limit_cycle" => {
                        "the cycle decays when classified in full (a slow transient)".to_string()
                    }
                    "cycle_below_range" => {
                        "the cycle holds down to the lowest speed tried".to_string()
                    }
                    other => other.replace('_', " "),
                },
            }
        )?;
        if let Some(e) = &d.shooting_error {
            writeln!(out, "  shooting failed: {e}")?;
        }
        write_cross_check(out, d.cross_check.as_ref(), None)?;
    }
    if let (Some(v), Some(method)) = (rec.critical_speed_kmh, rec.method) {
        writeln!(
            out,
            "nonlinear critical speed: {v:.1} km/h ({})",
            method.as_str()
        )?;
    }
    if let Some(b) = &rec.bounds {
        let side = |v: Option<f64>, by: &Option<String>| {
            v.map_or("none".to_string(), |v| {
                format!("{v:.1} km/h ({})", by.as_deref().unwrap_or("-"))
            })
        };
        writeln!(
            out,
            "bounded by: the highest run that decayed {}, the lowest that kept a settled cycle {}",
            side(b.decayed_kmh, &b.decayed_by),
            side(b.cycle_kmh, &b.cycle_by)
        )?;
    }
    if let Some(summary) = &rec.cycle_safety {
        write_branch_safety(out, summary, detail)?;
    }
    if let Some([lowest_cycle, fold]) = rec.unresolved_kmh {
        match lowest_cycle {
            Some(lowest_cycle) => writeln!(
                out,
                "UNRESOLVED: the fold at {:.1} km/h and a cycle kept at {lowest_cycle:.1} km/h \
                 disagree after {} descents; the lower speed is reported",
                fold.unwrap_or(f64::NAN),
                rec.descents.len()
            )?,
            None => writeln!(
                out,
                "UNRESOLVED: the cycle at the fold {:.1} km/h decayed in the cross-check run \
                 above it; the fold is reported",
                fold.unwrap_or(f64::NAN)
            )?,
        }
    }
    // The files and the chart come from the job's output (the detail a run writes), the
    // columns in the car's order of observables.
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
    header.extend(observables.iter().map(|o| format!("{o}_amplitude_mm")));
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
    let amps: Vec<Vec<f64>> = observables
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
    let mut series: Vec<_> = observables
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
        let amp: Vec<Vec<f64>> = observables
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
        header.extend(observables.iter().map(|o| format!("{o}_amplitude_mm")));
        let mut cols: Vec<&[f64]> = vec![&sv, &stable, &freq, &rho];
        cols.extend(amp.iter().map(|a| a.as_slice()));
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        charts::write_csv(&dir.join("shooting_branch.csv"), &header_refs, &cols)?;
        if let Some(primary) = amp.first() {
            let name = observables.first().map_or("primary", String::as_str);
            series.push(charts::line(&format!("{name} (shooting)"), &sv, primary));
        }
    }
    let mut markers = Vec::new();
    if let Some(v) = detail.linear_critical_speed_kmh {
        markers.push((v, "linear V_c".to_string()));
    }
    if let Some(v) = rec.critical_speed_kmh {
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

/// The cross-check's two runs and its verdict, one line each, from the record.
fn write_cross_check(
    out: &mut impl std::io::Write,
    check: Option<&CrossCheckRecord>,
    error: Option<&str>,
) -> std::io::Result<()> {
    if let Some(e) = error {
        writeln!(out, "cross-check failed: {e}")?;
    }
    if let Some(c) = check {
        for (r, want) in [(&c.above, "oscillate"), (&c.below, "decay")] {
            writeln!(
                out,
                "cross-check at {:.1} km/h (must {want}): amplitude {:.2} → {:.2} mm, {}",
                r.speed_kmh,
                r.first_amplitude_mm,
                r.last_amplitude_mm,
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
    Ok(())
}

/// The adopted branch's lowest cycle: the bifurcation diagram's lowest point on a cycle.
fn lowest_cycle(
    detail: &hunting_results::NonlinearDetail,
) -> Option<&hunting_results::BifurcationPoint> {
    detail
        .bifurcation
        .iter()
        .filter(|p| p.state == BranchState::LimitCycle)
        .min_by(|a, b| a.speed_kmh.total_cmp(&b.speed_kmh))
}

/// How a branch's path following ended, in words and km/h.
fn branch_end(o: &BranchOutcome) -> String {
    match o {
        BranchOutcome::Critical { parameter, .. } => {
            format!("critical at {:.1} km/h", parameter / KMH)
        }
        BranchOutcome::NoLimitCycle { start_parameter } => {
            format!("no limit cycle at {:.1} km/h", start_parameter / KMH)
        }
        BranchOutcome::CycleBelowRange { lowest_parameter } => {
            format!("the cycle holds down to {:.1} km/h", lowest_parameter / KMH)
        }
        BranchOutcome::Failed { parameter, error } => {
            format!("failed at {:.1} km/h: {error}", parameter / KMH)
        }
    }
}

/// A method's work counters from the record's `stats` (free-form JSON: the integrator's
/// counters as the dynamics crate writes them).
fn work(stats: &serde_json::Value) -> String {
    let n = |k: &str| stats.get(k).and_then(serde_json::Value::as_f64);
    let mut parts = Vec::new();
    if let Some(v) = n("rhs_evaluations") {
        parts.push(format!("{v:.0} rhs evaluations"));
    }
    if let Some(v) = n("steps_accepted") {
        parts.push(format!("{v:.0} steps"));
    }
    if let Some(v) = n("simulated_time") {
        parts.push(format!("{v:.0} s simulated"));
    }
    if let Some(v) = n("wall_time") {
        parts.push(format!("{v:.1} s wall"));
    }
    if parts.is_empty() {
        "-".to_string()
    } else {
        parts.join(", ")
    }
}

/// The guiding forces of every stable cycle the analysis kept (issue 28: the safety of every
/// branch), from the detail's `cycle_forces` and the record's `cycle_safety`: ΣY and frame acceleration rms on the cycle
/// against the EN 14363 limits, and the lowest speed at which a stable cycle exceeds the ΣY
/// limit.
fn write_branch_safety(
    out: &mut impl Write,
    summary: &hunting_results::CycleSafety,
    detail: &hunting_results::NonlinearDetail,
) -> anyhow::Result<()> {
    writeln!(
        out,
        "safety of the stable cycles (on perfect track, band-passed at the cycle's frequency ± 2 Hz; \
         per branch its lowest cycle and its largest ΣY ratio):"
    )?;
    let line = |c: &CycleForcesRecord| {
        format!(
            "  {} at {:>6.1} km/h: amplitude {:.2} mm, {:.2} Hz; ΣY rms {:>6.2} kN of {:.2} \
             (ratio {:.3}); ÿ+ rms {:.2} m/s² of {:.2} (ratio {:.3}); Y/Q max {:.2}; flange {}",
            c.path,
            c.speed_kmh,
            c.amplitude_mm,
            c.frequency_hz,
            c.sum_y_rms_kn,
            c.sum_y_limit_kn,
            c.sum_y_ratio,
            c.frame_rms_ms2,
            c.frame_limit_ms2,
            c.frame_ratio,
            c.max_quotient,
            if c.flange_contact { "yes" } else { "no" }
        )
    };
    for (path, speed, e) in &detail.cycle_forces_failed {
        writeln!(out, "  {path} at {speed:.1} km/h: {e}")?;
    }
    let cycles = &detail.cycle_forces;
    // Per path (they are grouped, each by rising speed): its lowest cycle and its largest ratio.
    let mut start = 0;
    while start < cycles.len() {
        let path = &cycles[start].path;
        let end = start
            + cycles[start..]
                .iter()
                .take_while(|c| &c.path == path)
                .count();
        let group = &cycles[start..end];
        let largest = group
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.sum_y_ratio.total_cmp(&b.1.sum_y_ratio))
            .map(|(k, _)| k);
        for (k, c) in group.iter().enumerate() {
            if k == 0 || Some(k) == largest {
                writeln!(out, "{}", line(c))?;
            }
        }
        start = end;
    }
    // The summary is the record's `cycle_safety`; the detail names the path of the cycle it
    // means (several branches hold cycles at the same start speed: the one that has the
    // figure, not the first at that speed, issue 43).
    let path_at =
        |speed: f64, has: &dyn Fn(&CycleForcesRecord) -> bool| path_of(cycles, speed, has);
    match (summary.sum_y_exceeded_kmh, summary.max_sum_y_ratio) {
        (Some(v), _) => writeln!(
            out,
            "lowest speed at which a stable cycle exceeds the ΣY limit: {v:.1} km/h ({})",
            path_at(v, &|c| c.sum_y_ratio > 1.0)
        )?,
        (None, Some(ratio)) => {
            let v = summary.max_sum_y_ratio_kmh.unwrap_or(f64::NAN);
            writeln!(
                out,
                "no stable cycle found exceeds the ΣY limit ({} cycles; the largest ratio \
                 {ratio:.3} at {v:.1} km/h, {})",
                summary.cycles,
                path_at(v, &|c| c.sum_y_ratio == ratio)
            )?
        }
        (None, None) => writeln!(out, "no stable cycle to assess")?,
    }
    if let Some(v) = summary.frame_exceeded_kmh {
        writeln!(
            out,
            "lowest speed at which a stable cycle exceeds the frame-acceleration limit: {v:.1} km/h \
             ({})",
            path_at(v, &|c| c.frame_ratio > 1.0)
        )?;
    }
    Ok(())
}

/// The path of the cycle at `speed` (km/h) that `has` the figure a summary line names; `-` when
/// none.
fn path_of<'a>(
    cycles: &'a [CycleForcesRecord],
    speed: f64,
    has: &dyn Fn(&CycleForcesRecord) -> bool,
) -> &'a str {
    cycles
        .iter()
        .find(|c| c.speed_kmh == speed && has(c))
        .map_or("-", |c| c.path.as_str())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cycle(path: &str, speed_kmh: f64, sum_y_ratio: f64, frame_ratio: f64) -> CycleForcesRecord {
        CycleForcesRecord {
            path: path.to_owned(),
            speed_kmh,
            amplitude_mm: 1.0,
            frequency_hz: 7.0,
            sum_y_rms_kn: 10.0 * sum_y_ratio,
            sum_y_limit_kn: 10.0,
            sum_y_ratio,
            frame_rms_ms2: 5.0 * frame_ratio,
            frame_limit_ms2: 5.0,
            frame_ratio,
            max_quotient: 0.1,
            flange_contact: false,
        }
    }

    /// The S1002 car's case (issue 43): branches 2 and 3 both hold cycles at 1209.4 km/h, and
    /// branch 0 at 575.9 km/h beside branch 3's 18 Hz cycle that exceeds the frame limit. The
    /// summary names the branch whose cycle has the figure, not the first at that speed.
    #[test]
    fn the_summary_names_the_branch_whose_cycle_has_the_figure() {
        let cycles = [
            cycle("branch 0", 575.9, 0.40, 0.60),
            cycle("branch 3", 575.9, 0.45, 1.90),
            cycle("branch 2", 1209.4, 0.70, 0.80),
            cycle("branch 3", 1209.4, 0.831, 0.90),
        ];
        assert_eq!(
            path_of(&cycles, 1209.4, &|c| c.sum_y_ratio == 0.831),
            "branch 3"
        );
        assert_eq!(
            path_of(&cycles, 575.9, &|c| c.frame_ratio > 1.0),
            "branch 3"
        );
        assert_eq!(path_of(&cycles, 575.9, &|c| c.sum_y_ratio > 1.0), "-");
    }
}
