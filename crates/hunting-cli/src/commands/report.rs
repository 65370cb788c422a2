//! `hunting report DIR [--reports DIR]`: the HTML report of a results directory.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;

/// Writes `<reports>/<design>/index.html` from the results alone.
pub fn report(out: &mut impl Write, results: &Path, reports: &Path) -> anyhow::Result<ExitCode> {
    let dir = hunting_report::generate(results, reports)
        .with_context(|| format!("writing the report of {}", results.display()))?;
    writeln!(out, "report in {}", dir.join("index.html").display())?;
    Ok(ExitCode::SUCCESS)
}
