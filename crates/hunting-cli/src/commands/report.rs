//! `hunting report DIR [--reports DIR] [--beside DIR]`: the HTML report of a results directory.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use hunting_report::ReportOptions;

use crate::cli::ReportArgs;

/// `hunting report`.
pub fn report_cmd(out: &mut impl Write, args: &ReportArgs) -> anyhow::Result<ExitCode> {
    // One writer per results directory: no report while a run or collect writes it.
    let _lock = args
        .results
        .is_dir()
        .then(|| hunting_design::lock_results_dir(&args.results, "report"))
        .transpose()?;
    let options = ReportOptions {
        beside: args.beside.clone(),
    };
    report_with(out, &args.results, &args.reports, &options)
}

/// Writes `<reports>/<design>/index.html` from the results alone.
pub fn report(out: &mut impl Write, results: &Path, reports: &Path) -> anyhow::Result<ExitCode> {
    report_with(out, results, reports, &ReportOptions::default())
}

/// [`report`], with the other study of `--beside`.
fn report_with(
    out: &mut impl Write,
    results: &Path,
    reports: &Path,
    options: &ReportOptions,
) -> anyhow::Result<ExitCode> {
    let dir = hunting_report::generate_with(results, reports, options)
        .with_context(|| format!("writing the report of {}", results.display()))?;
    writeln!(out, "report in {}", dir.join("index.html").display())?;
    Ok(ExitCode::SUCCESS)
}
