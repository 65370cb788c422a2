//! `hunting linear`: the linear critical speed, hunting mode and root locus of one car, printed
//! and drawn from the job's output (the record and detail that `--json` prints and a run writes).

use std::io::Write;
use std::process::ExitCode;

use anyhow::bail;
use hunting_results::{Analysis, Detail, LinearOutcome};

use crate::charts;
use crate::cli::CarArgs;

use super::car::{pair_conicity, print_record, write_equilibrium};

/// `hunting linear`: linear critical speed, hunting mode and root locus of one car.
pub fn linear(out: &mut impl Write, args: &CarArgs) -> anyhow::Result<ExitCode> {
    let (_, solver) = args.solver(&[Analysis::Linear])?;
    // An input error (an unknown `--set` name, an invalid value) is the command's error, not a
    // failed record.
    args.vehicle(&solver)?;
    let job = args.job(Analysis::Linear)?;
    let clock = std::time::Instant::now();
    let solved = solver.solve_job(&job, None);
    if args.json {
        return print_record(out, &job, solved.map(|s| s.output), clock);
    }
    let solved = solved.map_err(|e| anyhow::anyhow!("linear critical speed: {e}"))?;
    // Everything below is read from the job's output, the record and detail a run writes.
    let output = &solved.output;
    let Some(record) = output.result.as_linear() else {
        bail!(
            "a linear job returned a {} result",
            output.result.analysis()
        );
    };
    let Some(Detail::Linear(detail)) = &output.detail else {
        bail!("the linear job's output has no root locus");
    };
    writeln!(out, "situation: {}", args.situation())?;
    if let Some(line) = pair_conicity(&solved.car) {
        writeln!(out, "{line}")?;
    }
    match (record.outcome, record.critical_speed_kmh) {
        (LinearOutcome::Critical, Some(speed_kmh)) => {
            writeln!(out, "linear critical speed: {speed_kmh:.1} km/h")?;
            writeln!(
                out,
                "hunting mode: {}, {:.3} Hz, damping ratio {:.2e}",
                record.mode.as_deref().unwrap_or("unclassified"),
                record.frequency_hz.unwrap_or(f64::NAN),
                record.damping_ratio.unwrap_or(f64::NAN)
            )?;
            let shares: Vec<String> = record
                .participation
                .iter()
                .map(|b| format!("{} {:.0}%", b.body, 100.0 * b.share))
                .collect();
            writeln!(out, "kinetic-energy shares: {}", shares.join(", "))?;
            if let Some(k) = &record.kinematic {
                writeln!(
                    out,
                    "equivalent conicity {:.4}; kinematic bogie frequency {:.3} Hz; ratio {:.3}",
                    k.equivalent_conicity, k.kinematic_frequency_hz, k.ratio
                )?;
            }
        }
        (LinearOutcome::WheelLift, _) => writeln!(
            out,
            "no linear critical speed: the crosswind lifts a wheel at {:.1} km/h{} (crosswind \
             safety, not hunting, limits this car)",
            record.wheel_lift_kmh.unwrap_or(f64::NAN),
            match detail.root_locus.as_ref().and_then(|l| l.speeds_kmh.last()) {
                Some(v) => format!("; the equilibrium is stable up to {v:.1} km/h"),
                None => ", the lowest speed searched".to_owned(),
            }
        )?,
        _ => writeln!(
            out,
            "stable up to the top of the search range, {:.0} km/h",
            record.search_limit_kmh.unwrap_or(f64::NAN)
        )?,
    }
    if let Some(eq) = &record.equilibrium {
        write_equilibrium(out, eq)?;
    }
    let dir = args.out_dir()?;
    let (Some(locus), Some(max_re), Some(hunting)) =
        (&detail.root_locus, &detail.max_real_part, &detail.hunting)
    else {
        bail!("the linear job's detail lacks its root locus");
    };
    let v = &locus.speeds_kmh;
    if v.is_empty() {
        writeln!(
            out,
            "no root locus to draw: no speed searched has an equilibrium in contact"
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    let re: Vec<f64> = hunting.iter().map(|e| e[0]).collect();
    let im: Vec<f64> = hunting.iter().map(|e| e[1]).collect();
    charts::write_csv(
        &dir.join("root_locus.csv"),
        &[
            "speed_kmh",
            "hunting_re_per_s",
            "hunting_im_rad_per_s",
            "max_real_part_per_s",
        ],
        &[v, &re, &im, &max_re.values],
    )?;
    let marker: Vec<(f64, String)> = record
        .critical_speed_kmh
        .map(|s| (s, "V_c".to_string()))
        .into_iter()
        .collect();
    let a = charts::write(
        dir,
        "max_real_part",
        "Largest real part of the eigenvalues",
        "running speed / (km/h)",
        "max Re λ / (1/s)",
        vec![charts::line("max Re λ", &max_re.speeds_kmh, &max_re.values)],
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
