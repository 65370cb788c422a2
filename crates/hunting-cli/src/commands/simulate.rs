//! `hunting simulate`: a time history of one car at one speed, from a disturbance on perfect
//! track or over irregular track (`--track`, in `track.rs`).

use std::io::Write;
use std::process::ExitCode;

use anyhow::Context;
use hunting_dynamics::BuiltCar;
use hunting_dynamics::nonlinear::{InitialState, IntegratorSettings, running_safety, simulate};

use crate::charts;
use crate::cli::SimulateArgs;

use super::car::write_derailment;
use hunting_dynamics::units::KMH;

/// `hunting simulate`: a time history at one speed from a disturbance.
pub fn simulate_cmd(out: &mut impl Write, args: &SimulateArgs) -> anyhow::Result<ExitCode> {
    check_duration(args.duration_s, args.output_interval_s)?;
    let (spec, solver) = args.car.solver(&[])?;
    let built = args.car.car(&solver)?;
    if let Some(source) = args.track_source() {
        return crate::commands::track::simulate_on_track(out, args, &source, &built);
    }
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

/// The longest time history, s: an hour of running is 100–400 km, far beyond any transient a
/// hunting study watches (an estimate; each simulated second costs about 0.1 s of CPU).
const MAX_DURATION_S: f64 = 3600.0;
/// The most output samples: each holds the car's observables and the state (about 70 numbers,
/// 560 bytes), so 2e6 samples are about 1.1 GB, a twentieth of a 24 GiB machine.
const MAX_SAMPLES: f64 = 2e6;

/// `--duration-s` and `--output-interval-s` within what the run and its memory allow.
fn check_duration(duration: f64, interval: f64) -> anyhow::Result<()> {
    if !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION_S) {
        anyhow::bail!(
            "--duration-s {duration}: expected a positive time of at most {MAX_DURATION_S} s (an \
             hour of running)"
        );
    }
    if !(interval.is_finite() && interval > 0.0) {
        anyhow::bail!("--output-interval-s {interval}: expected a positive finite time in s");
    }
    if duration / interval > MAX_SAMPLES {
        anyhow::bail!(
            "--duration-s {duration} with --output-interval-s {interval} asks for {:.0} samples: \
             at most {MAX_SAMPLES} (about 560 bytes each, 1.1 GB in all); take a longer interval",
            duration / interval
        );
    }
    Ok(())
}
