//! `hunting arrays list` and `hunting arrays show NAME [--design FILE]`.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use hunting_design::{Design, orthogonal_array};

use crate::catalog::Registry;

/// Lists the standard arrays.
pub fn list(out: &mut impl Write) -> anyhow::Result<ExitCode> {
    writeln!(
        out,
        "{:<15} {:>4} {:>7}  column levels",
        "array", "runs", "columns"
    )?;
    for array in orthogonal_array::all_standard().context("building the standard arrays")? {
        writeln!(
            out,
            "{:<15} {:>4} {:>7}  {}",
            array.name(),
            array.runs(),
            array.columns(),
            level_summary(array.column_levels())
        )?;
    }
    writeln!(
        out,
        "every array is checked for strength 2 when built; a design may leave columns unused"
    )?;
    Ok(ExitCode::SUCCESS)
}

/// Prints an array, with a design's column assignment if one is given.
pub fn show(out: &mut impl Write, name: &str, design: Option<&Path>) -> anyhow::Result<ExitCode> {
    let (array, labels) = match design {
        Some(path) => {
            let design = Design::from_file(path, &Registry).context("invalid design")?;
            let Some(array) = design.array().cloned() else {
                anyhow::bail!(
                    "design {} has no orthogonal array: it draws its cases by {}",
                    path.display(),
                    design.scheme
                );
            };
            if !name.eq_ignore_ascii_case("auto")
                && orthogonal_array::standard(name)?.name() != array.name()
            {
                anyhow::bail!(
                    "design {} uses array {}, not {name}",
                    path.display(),
                    array.name()
                );
            }
            let mut labels = vec![None; array.columns()];
            for f in &design.factors {
                labels[f.column - 1] = Some(f.name.clone());
            }
            (array, labels)
        }
        None => {
            let array =
                orthogonal_array::standard(name).with_context(|| format!("array `{name}`"))?;
            let labels = vec![None; array.columns()];
            (array, labels)
        }
    };
    writeln!(
        out,
        "{}: {} runs, {} columns ({})",
        array.name(),
        array.runs(),
        array.columns(),
        level_summary(array.column_levels())
    )?;
    if design.is_some() {
        for (c, label) in labels.iter().enumerate() {
            writeln!(
                out,
                "  column {:>2}: {}",
                c + 1,
                label.as_deref().unwrap_or("(unused)")
            )?;
        }
    }
    let width = array.runs().to_string().len().max(4);
    write!(out, "{:>width$}", "case")?;
    for c in 1..=array.columns() {
        write!(out, " {c:>2}")?;
    }
    writeln!(out)?;
    for (r, row) in array.rows().iter().enumerate() {
        write!(out, "{:>width$}", r + 1)?;
        for level in row {
            write!(out, " {:>2}", level + 1)?;
        }
        writeln!(out)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// `2^1 3^7` from the column level counts.
fn level_summary(levels: &[usize]) -> String {
    let mut parts: Vec<(usize, usize)> = Vec::new();
    for &l in levels {
        match parts.last_mut() {
            Some((s, n)) if *s == l => *n += 1,
            _ => parts.push((l, 1)),
        }
    }
    parts
        .iter()
        .map(|(s, n)| format!("{s}^{n}"))
        .collect::<Vec<_>>()
        .join(" ")
}
