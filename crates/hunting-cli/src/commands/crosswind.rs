//! `hunting crosswind`: the characteristic wind of one car (EN 14067-6, quasi-static), printed,
//! written as CSV and drawn (PNG and SVG).

use std::io::Write;
use std::process::ExitCode;

use anyhow::{Context, bail};
use hunting_dynamics::units::KMH;
use hunting_results::{MAX_CROSSWIND, UNLOADING_LIMIT, UNLOADING_LIMIT_SOURCE};
use hunting_study::crosswind::{WIND_RESOLUTION, characteristic_wind, unloading_at};

use crate::charts;
use crate::cli::{CarArgs, CrosswindArgs};

/// The fastest running speed accepted, km/h: the linear analysis's default search range.
const MAX_SPEED_KMH: f64 = 1600.0;

/// `hunting crosswind`: the characteristic wind at each `--speed-kmh`.
pub fn crosswind(out: &mut impl Write, args: &CrosswindArgs) -> anyhow::Result<ExitCode> {
    for &v in &args.speed_kmh {
        if !(v.is_finite() && v > 0.0 && v <= MAX_SPEED_KMH) {
            bail!(
                "--speed-kmh {v}: expected a running speed above 0 and at most {MAX_SPEED_KMH} km/h"
            );
        }
    }
    let car_args = CarArgs {
        vehicle: args.vehicle.clone(),
        set: args.set.clone(),
        crosswind: Some(0.0),
        settings: None,
        out: args.out.clone(),
        json: false,
    };
    let (_, solver) = car_args.solver(&[hunting_results::Analysis::Linear])?;
    let built = car_args.car(&solver)?;
    let Some(car) = built.as_crh2() else {
        bail!(
            "--vehicle: the characteristic wind needs the CRH2-type car (the Cooperrider car has no aerodynamic model)"
        );
    };
    writeln!(
        out,
        "characteristic wind: the steady crosswind at which a bogie's windward wheels unload to \
         ΔQ/Q0 = {UNLOADING_LIMIT} (quasi-static; to {WIND_RESOLUTION} m/s)"
    )?;
    writeln!(out, "  limit: {UNLOADING_LIMIT_SOURCE}")?;
    writeln!(
        out,
        "  aerodynamic coefficients: {} (a curve drawn from the built-in table is ILLUSTRATIVE too)",
        match car.aerodynamics() {
            hunting_dynamics::Aerodynamics::Crosswind { table, .. } => table.label().to_owned(),
            hunting_dynamics::Aerodynamics::None => "none".to_owned(),
        }
    )?;
    let mut speeds = Vec::new();
    let mut winds = Vec::new();
    for &v_kmh in &args.speed_kmh {
        let w = characteristic_wind(car, v_kmh * KMH)
            .with_context(|| format!("the characteristic wind at {v_kmh} km/h"))?;
        match w.wind {
            Some(u) => {
                writeln!(out, "  {v_kmh:7.1} km/h: {u:6.2} m/s")?;
                speeds.push(v_kmh);
                winds.push(u);
            }
            None => writeln!(
                out,
                "  {v_kmh:7.1} km/h: above {MAX_CROSSWIND} m/s (ΔQ/Q0 {:.3} at {MAX_CROSSWIND} m/s)",
                w.unloading
            )?,
        }
    }
    let dir = &args.out;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    charts::write_csv(
        &dir.join("characteristic_wind.csv"),
        &["speed_kmh", "wind_ms"],
        &[&speeds, &winds],
    )?;
    // The unloading against the crosswind at each running speed, with the limit: the picture
    // that shows how far from the limit the car is even where the curve is not reached.
    let winds_grid: Vec<f64> = (0..=24).map(|k| 2.5 * f64::from(k)).collect();
    let mut series = Vec::new();
    for &v_kmh in &args.speed_kmh {
        let unloading = winds_grid
            .iter()
            .map(|&w| unloading_at(car, v_kmh * KMH, w))
            .collect::<Result<Vec<f64>, _>>()
            .with_context(|| format!("the wheel unloading at {v_kmh} km/h"))?;
        series.push(charts::line(
            &format!("{v_kmh} km/h"),
            &winds_grid,
            &unloading,
        ));
    }
    let limit = vec![UNLOADING_LIMIT; winds_grid.len()];
    series.push(charts::line("limit 0.9 (from memory)", &winds_grid, &limit));
    let unloading_chart = charts::write(
        dir,
        "wheel_unloading",
        "Bogie wheel unloading ΔQ/Q0 against the crosswind (ILLUSTRATIVE coefficients)",
        "crosswind / (m/s)",
        "largest bogie-side mean ΔQ/Q0 / -",
        series,
        Vec::new(),
    )?;
    if speeds.is_empty() {
        writeln!(
            out,
            "wrote {unloading_chart}, characteristic_wind.csv (no characteristic wind to draw: the \
             limit is not reached below {MAX_CROSSWIND} m/s at any speed asked)"
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    let chart = charts::write(
        dir,
        "characteristic_wind",
        "Characteristic wind (ΔQ/Q0 = 0.9; ILLUSTRATIVE coefficients)",
        "running speed / (km/h)",
        "crosswind / (m/s)",
        vec![charts::line("characteristic wind", &speeds, &winds)],
        Vec::new(),
    )?;
    writeln!(
        out,
        "wrote {chart}, {unloading_chart}, characteristic_wind.csv"
    )?;
    Ok(ExitCode::SUCCESS)
}
