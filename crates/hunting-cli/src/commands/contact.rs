//! `hunting contact`: the contact geometry of a wheel/rail pair — Δr(y), contact angles and
//! positions, equivalent conicity (EN 15302) — printed, written as CSV and plotted, so that an
//! engineer can check the geometry before trusting a critical speed.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use hunting_dynamics::contact::{
    ContactTable, RailProfile, TrackGeometry, WheelProfile, contact_report,
};

use crate::charts;
use crate::cli::ContactArgs;

/// What `hunting contact --json` prints.
#[derive(Debug, serde::Serialize)]
struct ContactRecord<'a> {
    /// The pair, e.g. `LMA on 60E1 1:40`.
    name: &'a str,
    gauge_mm: f64,
    flange_back_mm: f64,
    nominal_radius_mm: f64,
    /// Rail inclination 1:N.
    inclination: f64,
    /// Lateral displacements where the contact point jumps, mm.
    jumps_mm: Vec<f64>,
    /// EN 15302 equivalent conicity per wheelset amplitude.
    conicity: Vec<ConicityPoint>,
}

#[derive(Debug, serde::Serialize)]
struct ConicityPoint {
    amplitude_mm: f64,
    equivalent_conicity: f64,
}

pub fn contact(out: &mut impl Write, args: &ContactArgs) -> anyhow::Result<ExitCode> {
    let lma = args.wheel.eq_ignore_ascii_case("lma");
    let track = TrackGeometry {
        gauge: args.gauge_mm * 1e-3,
        rail_inclination: (1.0 / args.inclination).atan(),
        flange_back_spacing: args
            .flange_back_mm
            .unwrap_or(if lma { 1353.0 } else { 1360.0 })
            * 1e-3,
        nominal_radius: args.radius_mm.unwrap_or(if lma { 430.0 } else { 460.0 }) * 1e-3,
        ..TrackGeometry::default()
    };
    track.validate().context(
        "invalid track geometry (--gauge-mm, --flange-back-mm, --radius-mm, --inclination)",
    )?;
    let wheel = wheel_profile(&args.wheel)?;
    let rail = rail_profile(&args.rail, track.rail_inclination)?;
    let table = ContactTable::build(&wheel, &rail, &track)
        .with_context(|| format!("contact table of {} on {}", args.wheel, args.rail))?;
    let amplitudes: Vec<f64> = (1..=14).map(|k| 0.5e-3 * k as f64).collect();
    let report = contact_report(
        &table,
        hunting_dynamics::contact::PAIR_CONICITY_STEP,
        &amplitudes,
    )
    .context("sampling the contact table")?;

    if args.json {
        let record = ContactRecord {
            name: &report.name,
            gauge_mm: args.gauge_mm,
            flange_back_mm: track.flange_back_spacing * 1e3,
            nominal_radius_mm: track.nominal_radius * 1e3,
            inclination: args.inclination,
            jumps_mm: report.jumps.iter().map(|j| j * 1e3).collect(),
            conicity: report
                .conicity
                .amplitude
                .iter()
                .zip(&report.conicity.conicity)
                .map(|(a, c)| ConicityPoint {
                    amplitude_mm: a * 1e3,
                    equivalent_conicity: *c,
                })
                .collect(),
        };
        writeln!(out, "{}", serde_json::to_string(&record)?)?;
        return Ok(ExitCode::SUCCESS);
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    writeln!(
        out,
        "{}  (gauge {} mm, flange back {:.0} mm, r0 {:.0} mm, rail 1:{})",
        report.name,
        args.gauge_mm,
        track.flange_back_spacing * 1e3,
        track.nominal_radius * 1e3,
        args.inclination
    )?;
    // Jumps closer than the printed 0.01 mm (a contact that steps over the gauge corner to the
    // flange in several steps within micrometres) are one entry with their count.
    let mut shown: Vec<(String, usize)> = Vec::new();
    for j in &report.jumps {
        let y = format!("{:+.2}", j * 1e3);
        match shown.last_mut() {
            Some((last, n)) if *last == y => *n += 1,
            _ => shown.push((y, 1)),
        }
    }
    writeln!(
        out,
        "contact jumps at y = {} mm",
        shown
            .iter()
            .map(|(y, n)| if *n > 1 {
                format!("{y} ({n} steps)")
            } else {
                y.clone()
            })
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    writeln!(out, "equivalent conicity (EN 15302):")?;
    writeln!(out, "  amplitude/mm  tan γe")?;
    for (a, c) in report
        .conicity
        .amplitude
        .iter()
        .zip(&report.conicity.conicity)
    {
        writeln!(out, "  {:>12.1}  {:.4}", a * 1e3, c)?;
    }

    let mm = |v: &[f64]| v.iter().map(|x| x * 1e3).collect::<Vec<_>>();
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<_>>();
    let y = mm(&report.lateral_displacement);
    let dr = mm(&report.rolling_radius_difference);
    let (al, ar) = (
        deg(&report.contact_angle_left),
        deg(&report.contact_angle_right),
    );
    let (wl, wr) = (
        mm(&report.wheel_position_left),
        mm(&report.wheel_position_right),
    );
    let (rl, rr) = (
        mm(&report.rail_position_left),
        mm(&report.rail_position_right),
    );
    let roll = report.roll.iter().map(|r| r * 1e3).collect::<Vec<_>>();
    charts::write_csv(
        &args.out.join("contact.csv"),
        &[
            "y_mm",
            "delta_r_mm",
            "contact_angle_left_deg",
            "contact_angle_right_deg",
            "wheel_position_left_mm",
            "wheel_position_right_mm",
            "rail_position_left_mm",
            "rail_position_right_mm",
            "roll_mrad",
        ],
        &[&y, &dr, &al, &ar, &wl, &wr, &rl, &rr, &roll],
    )?;
    let amp = mm(&report.conicity.amplitude);
    charts::write_csv(
        &args.out.join("conicity.csv"),
        &["amplitude_mm", "equivalent_conicity"],
        &[&amp, &report.conicity.conicity],
    )?;
    let markers: Vec<(f64, String)> = report
        .jumps
        .iter()
        .map(|j| (j * 1e3, "jump".to_string()))
        .collect();
    let dir = args.out.as_path();
    let title = &report.name;
    let mut written = vec![
        charts::write(
            dir,
            "delta_r",
            &format!("Rolling radius difference — {title}"),
            "lateral displacement y / mm",
            "Δr = r_L − r_R / mm",
            vec![charts::line("Δr", &y, &dr)],
            markers.clone(),
        )?,
        charts::write(
            dir,
            "contact_angle",
            &format!("Contact angles — {title}"),
            "lateral displacement y / mm",
            "contact angle / deg",
            vec![
                charts::line("left wheel", &y, &al),
                charts::line("right wheel", &y, &ar),
            ],
            markers.clone(),
        )?,
        charts::write(
            dir,
            "contact_position",
            &format!("Contact position on the wheels — {title}"),
            "lateral displacement y / mm",
            "position from taping line / mm",
            vec![
                charts::line("left wheel", &y, &wl),
                charts::line("right wheel", &y, &wr),
            ],
            markers,
        )?,
    ];
    written.push(charts::write(
        dir,
        "conicity",
        &format!("Equivalent conicity (EN 15302) — {title}"),
        "amplitude ŷ / mm",
        "tan γe / -",
        vec![charts::line("tan γe", &amp, &report.conicity.conicity)],
        vec![],
    )?);
    writeln!(
        out,
        "wrote {} and contact.csv, conicity.csv",
        written.join(", ")
    )?;
    Ok(ExitCode::SUCCESS)
}

fn wheel_profile(arg: &str) -> anyhow::Result<WheelProfile> {
    match arg.to_ascii_lowercase().as_str() {
        "lma" => Ok(WheelProfile::lma()),
        "s1002" => Ok(WheelProfile::s1002()),
        _ => {
            let path = Path::new(arg);
            // Profile files measure from the taping line, 70 mm from the flange back (EN 13715).
            let result = if has_ext(path, "prw") {
                WheelProfile::from_simpack(path, 70e-3)
            } else {
                WheelProfile::from_text_file(path, 70e-3)
            };
            result.with_context(|| format!("--wheel {arg}: expected lma, s1002, or a profile file"))
        }
    }
}

fn rail_profile(arg: &str, inclination: f64) -> anyhow::Result<RailProfile> {
    match arg.to_ascii_lowercase().as_str() {
        "60e1" | "uic60" => Ok(RailProfile::uic60()),
        _ => {
            let path = Path::new(arg);
            let result = if has_ext(path, "prr") {
                RailProfile::from_simpack(path, inclination)
            } else {
                // Two-column files give the upright head; the track cants it by --inclination.
                RailProfile::from_text_file(path, 0.0)
            };
            result.with_context(|| format!("--rail {arg}: expected 60e1, or a profile file"))
        }
    }
}

fn has_ext(path: &Path, ext: &str) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case(ext))
}
