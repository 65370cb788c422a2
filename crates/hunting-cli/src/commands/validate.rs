//! `hunting validate FILE`: checks a design and prints what it would run.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use hunting_design::Design;

use crate::catalog::Registry;

/// Validates the design file and summarises it.
pub fn validate(out: &mut impl Write, file: &Path) -> anyhow::Result<ExitCode> {
    let design = Design::from_file(file, &Registry).context("invalid design")?;
    let settings = crate::loading::with_design_relative_paths(file, design.solver.value());
    hunting_study::solver::DynamicsSolver::new(&settings, &design.analyses)
        .with_context(|| format!("{}: invalid solver settings", file.display()))?;
    summarise(out, file, &design)?;
    Ok(ExitCode::SUCCESS)
}

/// A short description of a validated design.
pub fn summarise(out: &mut impl Write, file: &Path, design: &Design) -> anyhow::Result<()> {
    let jobs = design.cases.len() * design.situations.len() * design.analyses.len();
    writeln!(out, "{}: valid design `{}`", file.display(), design.name)?;
    // `array L9(3^4)` or the sampling method (`hunting_design::Scheme`'s Display).
    writeln!(out, "  {}, {} cases", design.scheme, design.cases.len())?;
    for f in &design.factors {
        // A sampled factor has a range, not levels: its values are the sample's.
        let values = match &f.range {
            Some(r) => format!(
                "range {}–{}{}, {} sampled values",
                r.min(),
                r.max(),
                if r.is_log() { " (log)" } else { "" },
                f.levels.len()
            ),
            None => format!("{} levels", f.levels.len()),
        };
        writeln!(
            out,
            "  column {:>2}: {} ({}, {values}, {})",
            f.column, f.name, f.parameter, f.unit
        )?;
    }
    let unused = design.unused_columns();
    if !unused.is_empty() {
        let list: Vec<String> = unused.iter().map(usize::to_string).collect();
        writeln!(out, "  unused columns: {}", list.join(", "))?;
    }
    let situations: Vec<&str> = design.situations.iter().map(|s| s.name.as_str()).collect();
    let analyses: Vec<&str> = design.analyses.iter().map(|a| a.as_str()).collect();
    writeln!(
        out,
        "  situations: {}; analyses: {}",
        situations.join(", "),
        analyses.join(", ")
    )?;
    writeln!(out, "  {jobs} jobs on {} threads", design.threads)?;
    Ok(())
}
