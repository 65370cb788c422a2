//! `hunting track` (a track-irregularity realisation and its spectrum) and `hunting assess`
//! (the EN 14363-type on-track assessment of one car at one or more speeds).

use std::io::Write;
use std::process::ExitCode;

use anyhow::{Context, bail};
use hunting_dynamics::BuiltCar;
use hunting_dynamics::assessment::{Assessment, AssessmentSettings, run_on_track};
use hunting_dynamics::track::{Band, Component, Spectrum, TrackIrregularity, welch};
use hunting_results::Analysis;
use hunting_study::{AssessedTrackRun, AssessmentSpec, DynamicsSolver, SolvedAnalysis};

use crate::charts;
use crate::cli::{AssessArgs, SimulateArgs, TrackArgs, TrackSource};

use hunting_dynamics::units::KMH;

impl TrackSource {
    fn band(&self) -> anyhow::Result<[f64; 2]> {
        let parts: Vec<&str> = self.band.split(',').collect();
        let parse = |s: &str| -> anyhow::Result<f64> {
            s.trim()
                .parse::<f64>()
                .with_context(|| format!("--band {}: expected MIN,MAX in m", self.band))
        };
        match parts.as_slice() {
            [a, b] => Ok([parse(a)?, parse(b)?]),
            _ => bail!("--band {}: expected MIN,MAX in m, e.g. 3,150", self.band),
        }
    }

    /// The track as a design's `solver.assessment` names it (the one way to a track for the
    /// runner and the commands), with `speeds_kmh` and `f0_hz`.
    pub fn spec(&self, speeds_kmh: Vec<f64>, f0_hz: Option<f64>) -> anyhow::Result<AssessmentSpec> {
        Ok(AssessmentSpec {
            track: self.track.clone(),
            band_m: self.band()?,
            length_km: self.length_km,
            seed: self.seed,
            speeds_kmh,
            f0_hz,
        })
    }

    /// The irregularity: a realisation of the named spectrum, or the measured file.
    pub fn irregularity(&self) -> anyhow::Result<(TrackIrregularity, Option<(Spectrum, Band)>)> {
        self.spec(Vec::new(), None)?
            .irregularity()
            .map_err(|e| anyhow::anyhow!("{}", cli_words(&format!("{e:#}"))))
    }
}

/// An assessment spec's error in the command's words (`field `length_km`` → `--length-km`).
fn cli_words(message: &str) -> String {
    message
        .replace("field `solver.assessment`: ", "")
        .replace("field `track`", "--track")
        .replace("field `length_km`", "--length-km")
        .replace("field `speeds_kmh`:", "--speed-kmh")
        .replace("field `f0_hz`", "--f0-hz")
}

/// Writes the realisation and its spectrum, and prints each quantity's rms against the
/// spectrum's integral over the band.
pub fn track(out: &mut impl Write, args: &TrackArgs) -> anyhow::Result<ExitCode> {
    let (track, spectrum) = args.source.irregularity()?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    writeln!(
        out,
        "track: {}, {:.3} km, every {} m",
        track.source,
        track.length() * 1e-3,
        track.dx
    )?;
    writeln!(
        out,
        "{:<12} {:>10} {:>16}",
        "quantity", "rms (mm)", "spectrum (mm)"
    )?;
    for c in Component::ALL {
        let v = track.component(c);
        let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        let want = spectrum
            .map(|(s, b)| {
                format!(
                    "{:.3}",
                    s.band_variance(c, b.lambda_min, b.lambda_max).sqrt() * 1e3
                )
            })
            .unwrap_or_else(|| "-".to_string());
        writeln!(out, "{:<12} {:>10.3} {:>16}", c.as_str(), rms * 1e3, want)?;
    }
    let distance: Vec<f64> = (0..track.values[0].len())
        .map(|k| k as f64 * track.dx)
        .collect();
    let mm: Vec<Vec<f64>> = Component::ALL
        .iter()
        .map(|&c| track.component(c).iter().map(|v| v * 1e3).collect())
        .collect();
    let csv = args.out.join("track.csv");
    charts::write_csv(
        &csv,
        &[
            "distance_m",
            "alignment_mm",
            "vertical_mm",
            "cross_level_mm",
            "gauge_mm",
        ],
        &[&distance, &mm[0], &mm[1], &mm[2], &mm[3]],
    )?;
    // Spectrum: Welch estimate against the target, log10 of both (segments of 1024 m).
    let segment = (1024.0 / track.dx) as usize;
    let mut series = Vec::new();
    for c in Component::ALL {
        let est = welch(
            track.component(c),
            track.dx,
            segment.min(track.values[0].len()),
        );
        // Inside the band only: outside it a realisation holds nothing but rounding.
        let in_band = |w: f64| {
            spectrum.is_none_or(|(_, b)| {
                w >= 2.0 * std::f64::consts::PI / b.lambda_max
                    && w <= 2.0 * std::f64::consts::PI / b.lambda_min
            })
        };
        let (x, y): (Vec<f64>, Vec<f64>) = est
            .iter()
            .filter(|(w, s)| *w > 0.0 && *s > 0.0 && in_band(*w))
            .map(|(w, s)| (w.log10(), (s * 1e6).log10()))
            .unzip();
        series.push(charts::line(&format!("{} (Welch)", c.as_str()), &x, &y));
        if let Some((s, b)) = spectrum {
            let omegas: Vec<f64> = est
                .iter()
                .map(|(w, _)| *w)
                .filter(|w| {
                    *w >= 2.0 * std::f64::consts::PI / b.lambda_max
                        && *w <= 2.0 * std::f64::consts::PI / b.lambda_min
                })
                .collect();
            let x: Vec<f64> = omegas.iter().map(|w| w.log10()).collect();
            let y: Vec<f64> = omegas
                .iter()
                .map(|w| (s.psd(c, *w) * 1e6).log10())
                .collect();
            series.push(charts::line(
                &format!("{} ({})", c.as_str(), s.as_str()),
                &x,
                &y,
            ));
        }
    }
    let chart = charts::write(
        &args.out,
        "spectrum",
        &format!("Track irregularity spectra: {}", track.source),
        "log10 Ω (rad/m)",
        "log10 S (mm²/(rad/m))",
        series,
        Vec::new(),
    )?;
    let lines: Vec<_> = Component::ALL
        .iter()
        .zip(&mm)
        .map(|(c, v)| charts::line(c.as_str(), &distance, v))
        .collect();
    let realisation = charts::write(
        &args.out,
        "track",
        &format!("Track irregularities: {}", track.source),
        "distance (m)",
        "irregularity (mm)",
        lines,
        Vec::new(),
    )?;
    writeln!(out, "wrote {}, {chart}, {realisation}", csv.display())?;
    Ok(ExitCode::SUCCESS)
}

/// Runs the car over the track at each speed and prints the EN 14363-type assessment: an
/// assessment job of the command's car, solved as a design's (`DynamicsSolver::solve_job`).
pub fn assess_cmd(out: &mut impl Write, args: &AssessArgs) -> anyhow::Result<ExitCode> {
    let mut spec = args.car.spec()?;
    spec.assessment = args.source.spec(args.speed_kmh.clone(), args.f0_hz)?;
    let solver = DynamicsSolver::from_spec(&spec, &[Analysis::Assessment])
        .map_err(|e| anyhow::anyhow!("{}", cli_words(&format!("{e:#}"))))?;
    let params = args.car.vehicle(&solver)?;
    let Some(plan) = solver.assessment() else {
        bail!("hunting assess: the solver holds no assessment");
    };
    let track = plan.track.clone();
    let dir = args.car.out_dir()?;
    writeln!(out, "car: {}; {}", params.kind(), args.car.situation())?;
    writeln!(
        out,
        "track: {}, {:.3} km",
        track.source,
        track.length() * 1e-3
    )?;
    let started = std::time::Instant::now();
    let solved = solver
        .solve_job(&args.car.job(Analysis::Assessment)?, None)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let wall = started.elapsed().as_secs_f64() / plan.speeds.len() as f64;
    let SolvedAnalysis::Assessment(runs) = solved.analysis else {
        bail!("hunting assess: the solver answered another analysis");
    };
    let mut all_stable = true;
    let mut results: Vec<Assessment> = Vec::new();
    for AssessedTrackRun { run, assessment: a } in runs {
        let v = run.speed / KMH;
        {
            let (kn, mm) = signals_kn_mm(&run);
            charts::write_csv(
                &dir.join(format!("assess_{v:.0}kmh_signals.csv")),
                &[
                    "car_distance_m",
                    "sum_y1_kn",
                    "sum_y2_kn",
                    "sum_y3_kn",
                    "sum_y4_kn",
                    "y1_rel_mm",
                    "y2_rel_mm",
                    "y3_rel_mm",
                    "y4_rel_mm",
                ],
                &[
                    &run.distance,
                    &kn[0],
                    &kn[1],
                    &kn[2],
                    &kn[3],
                    &mm[0],
                    &mm[1],
                    &mm[2],
                    &mm[3],
                ],
            )?;
        }
        writeln!(
            out,
            "\nat {v:.1} km/h ({wall:.2} s per speed, building the car included): f0 = {:.2} Hz ({})",
            a.f0,
            if a.f0_given {
                "given"
            } else {
                "from the ΣY spectrum"
            }
        )?;
        writeln!(
            out,
            "  ΣY rms (f0 ± 2 Hz, 100 m):     {:>7.2} kN against {:>6.2} kN (2Q0 = {:.1} kN): ratio {:.3} at {}, {:.0} m",
            a.sum_y.max * 1e-3,
            a.sum_y.limit * 1e-3,
            a.axle_load * 1e-3,
            a.sum_y.ratio,
            a.sum_y.at,
            a.sum_y.distance
        )?;
        writeln!(
            out,
            "  frame ÿ+ rms (f0 ± 2 Hz, 100 m): {:>5.2} m/s² against {:>5.2} m/s² (m+ = {:.1} t): ratio {:.3} at {}, {:.0} m",
            a.frame_acceleration.max,
            a.frame_acceleration.limit,
            a.bogie_mass * 1e-3,
            a.frame_acceleration.ratio,
            a.frame_acceleration.at,
            a.frame_acceleration.distance
        )?;
        writeln!(
            out,
            "  Y/Q (2 m mean):                {:>7.3}    against {:>6.2}: ratio {:.3} at {}, {:.0} m",
            a.quotient.max, a.quotient.limit, a.quotient.ratio, a.quotient.at, a.quotient.distance
        )?;
        writeln!(
            out,
            "  largest wheelset displacement relative to the track: {:.2} mm",
            a.max_lateral * 1e3
        )?;
        if let Some(d) = &a.derailment {
            writeln!(
                out,
                "  DERAILED at {:.2} s: {} ({})",
                d.time, d.criterion, d.detail
            )?;
        }
        writeln!(
            out,
            "  verdict: {}",
            if a.stable {
                "stable (ΣY and ÿ+ within their limits)"
            } else {
                "NOT STABLE"
            }
        )?;
        all_stable &= a.stable;
        let stem = format!("assess_{:.0}kmh", v);
        for (name, q, unit, scale) in [
            ("sum_y", &a.sum_y, "kN", 1e-3),
            ("frame_acceleration", &a.frame_acceleration, "m/s²", 1.0),
            ("y_over_q", &a.quotient, "-", 1.0),
        ] {
            let mut series: Vec<_> = q
                .series
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    let label = if q.series.len() == 8 {
                        format!(
                            "wheelset {} {}",
                            i / 2 + 1,
                            if i % 2 == 0 { "left" } else { "right" }
                        )
                    } else {
                        format!("wheelset {}", i + 1)
                    };
                    let (x, y): (Vec<f64>, Vec<f64>) =
                        s.iter().map(|(d, v)| (*d, v * scale)).unzip();
                    charts::line(&label, &x, &y)
                })
                .collect();
            series.push(charts::line(
                "limit",
                &[0.0, track.length()],
                &[q.limit * scale; 2],
            ));
            charts::write(
                dir,
                &format!("{stem}_{name}"),
                &format!("{name} at {v:.0} km/h ({})", track.source),
                "distance (m)",
                unit,
                series,
                Vec::new(),
            )?;
        }
        results.push(a);
    }
    let json = dir.join("assessment.json");
    let text = serde_json::to_string_pretty(&results).context("assessment as JSON")?;
    hunting_results::write_text_atomic(&json, &text)
        .with_context(|| format!("writing {}", json.display()))?;
    if args.speed_kmh.len() > 1 {
        writeln!(
            out,
            "\n{:>8} {:>8} {:>8} {:>8}  verdict",
            "km/h", "ΣY", "ÿ+", "Y/Q"
        )?;
        for a in &results {
            writeln!(
                out,
                "{:>8.1} {:>8.3} {:>8.3} {:>8.3}  {}",
                a.speed / KMH,
                a.sum_y.ratio,
                a.frame_acceleration.ratio,
                a.quotient.ratio,
                if a.stable { "stable" } else { "NOT STABLE" }
            )?;
        }
    }
    writeln!(
        out,
        "wrote charts and {} in {}",
        json.display(),
        dir.display()
    )?;
    Ok(if all_stable {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// `hunting simulate --track`: the car over irregular track at one speed, from its
/// equilibrium until the last wheelset has left the track; writes the wheelsets' lateral
/// displacement relative to the track and their ΣY against distance (no assessment: that is
/// `hunting assess`).
pub fn simulate_on_track(
    out: &mut impl Write,
    args: &SimulateArgs,
    source: &TrackSource,
    built: &BuiltCar,
) -> anyhow::Result<ExitCode> {
    let BuiltCar::Crh2(car) = built else {
        bail!(
            "hunting simulate --track: the CRH2-type car only (the Cooperrider car has no track inputs)"
        );
    };
    if !(args.speed_kmh.is_finite() && args.speed_kmh > 0.0) {
        bail!("--speed-kmh {}: expected a positive speed", args.speed_kmh);
    }
    let (track, _) = source.irregularity()?;
    let settings = AssessmentSettings::default();
    let started = std::time::Instant::now();
    let run = run_on_track(car, args.speed_kmh * KMH, &track, &settings)
        .with_context(|| format!("the run at {} km/h over {}", args.speed_kmh, track.source))?;
    let wall = started.elapsed().as_secs_f64();
    let dir = args.car.out_dir()?;
    let (kn, mm) = signals_kn_mm(&run);
    let time: Vec<f64> = (0..run.distance.len()).map(|k| k as f64 * run.dt).collect();
    charts::write_csv(
        &dir.join("track_run.csv"),
        &[
            "time_s",
            "car_distance_m",
            "y1_rel_mm",
            "y2_rel_mm",
            "y3_rel_mm",
            "y4_rel_mm",
            "sum_y1_kn",
            "sum_y2_kn",
            "sum_y3_kn",
            "sum_y4_kn",
        ],
        &[
            &time,
            &run.distance,
            &mm[0],
            &mm[1],
            &mm[2],
            &mm[3],
            &kn[0],
            &kn[1],
            &kn[2],
            &kn[3],
        ],
    )?;
    let lines = mm
        .iter()
        .enumerate()
        .map(|(i, y)| charts::line(&format!("wheelset {}", i + 1), &run.distance, y))
        .collect();
    let chart = charts::write(
        dir,
        "track_run",
        &format!(
            "Wheelset lateral displacement relative to the track at {} km/h ({}; {})",
            args.speed_kmh,
            track.source,
            args.car.situation()
        ),
        "car distance (m)",
        "lateral displacement / mm",
        lines,
        Vec::new(),
    )?;
    let largest = |v: &[Vec<f64>]| v.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    writeln!(
        out,
        "ran {:.3} km of {} at {} km/h ({}) in {wall:.2} s: largest |y| relative to the track \
         {:.2} mm, largest |ΣY| {:.2} kN",
        track.length() * 1e-3,
        track.source,
        args.speed_kmh,
        args.car.situation(),
        largest(&mm),
        largest(&kn)
    )?;
    if let Some(d) = &run.derailment {
        writeln!(
            out,
            "DERAILED at {:.2} s: {} ({})",
            d.time, d.criterion, d.detail
        )?;
    }
    writeln!(out, "wrote {chart}, track_run.csv in {}", dir.display())?;
    Ok(if run.derailment.is_some() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// A run's ΣY per wheelset in kN and its wheelsets' displacements relative to the track in mm,
/// for the CSV files.
fn signals_kn_mm(run: &hunting_dynamics::assessment::TrackRun) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let scaled = |rows: &[Vec<f64>], k: f64| -> Vec<Vec<f64>> {
        rows.iter()
            .map(|v| v.iter().map(|x| x * k).collect())
            .collect()
    };
    (scaled(&run.signals.sum_y, 1e-3), scaled(&run.lateral, 1e3))
}
