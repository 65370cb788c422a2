//! `hunting vehicle show`: every parameter of a vehicle with value, unit and source.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use hunting_dynamics::{VehicleParams, VehicleSpec};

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
