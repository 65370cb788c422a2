//! Reads a results directory (`docs/results-format.md`) and writes the analyses, charts and
//! an offline HTML report to `reports/<design>/`. It never calls the solver.
//!
//! ```no_run
//! use std::path::Path;
//! let dir = hunting_report::generate(Path::new("results/l49"), Path::new("reports"))?;
//! println!("report in {}", dir.join("index.html").display());
//! # Ok::<(), hunting_report::ReportError>(())
//! ```
//!
//! The report directory holds `index.html`, `charts/*.png|svg`, `table.csv|parquet` (the run
//! table) and `level_means.csv|parquet`. The page ([`html`], maud templates) opens with the
//! [`Findings`] and ends with a folded appendix (solver settings, vehicle, run metadata).

pub use analysis::{Analysis, analyse};
pub use error::ReportError;
pub use findings::Findings;
pub use results::{ConfirmRun, Goal, Response, Results};
pub use sensitivity::Beside;

pub mod analysis;
pub mod chart;
pub mod detail;
mod error;
pub mod figures;
pub mod findings;
pub mod html;
pub mod results;
pub mod sensitivity;
pub mod stability;
pub mod table;

use std::path::{Path, PathBuf};

use polars::prelude::*;

/// What a report draws on besides its own results.
#[derive(Debug, Clone, Default)]
pub struct ReportOptions {
    /// The results directory of an orthogonal-array study of the same factors: the Sobol'
    /// section of a sampling design sets its range ranking beside the total indices.
    pub beside: Option<PathBuf>,
}

/// Writes `reports_root/<design>/index.html` with its charts and data, returns that directory.
pub fn generate(results_dir: &Path, reports_root: &Path) -> Result<PathBuf, ReportError> {
    generate_with(results_dir, reports_root, &ReportOptions::default())
}

/// [`generate`] with [`ReportOptions`].
pub fn generate_with(
    results_dir: &Path,
    reports_root: &Path,
    options: &ReportOptions,
) -> Result<PathBuf, ReportError> {
    let results = Results::read(results_dir)?;
    let beside = match &options.beside {
        Some(other) => {
            let results = Results::read(other)?;
            let analysis = analyse(&results)?;
            Some(sensitivity::Beside { results, analysis })
        }
        None => None,
    };
    let dir = reports_root.join(&results.design.name);
    std::fs::create_dir_all(dir.join("charts")).map_err(|e| ReportError::io(&dir, e))?;

    let df = table::run_table(&results)?;
    table::write_table(&df, &dir)?;
    let analysis = analyse(&results)?;
    write_level_means(&results, &analysis, &dir)?;
    write_sobol_indices(&results, &dir)?;
    let figures = figures::draw_all(&results, &analysis, &dir)?;
    let page = html::render_with(&results, &analysis, &figures, beside.as_ref());
    let index = dir.join("index.html");
    hunting_results::write_text_atomic(&index, &page)?;
    Ok(dir)
}

/// `sobol_indices.json`, for a Sobol' design only: per analysis × situation the indices of
/// `sensitivity::sobol_responses` (S_i, S_Ti, the interaction share, every pair's interaction,
/// each with its interval), or why they could not be estimated; factors in the design's order.
fn write_sobol_indices(results: &Results, dir: &Path) -> Result<(), ReportError> {
    let responses = sensitivity::sobol_responses(results);
    if responses.is_empty() {
        return Ok(());
    }
    let factors: Vec<&str> = results
        .design
        .factors
        .iter()
        .map(|f| f.name.as_str())
        .collect();
    let entries: Vec<serde_json::Value> = responses
        .iter()
        .map(|r| {
            let mut entry = serde_json::json!({
                "analysis": r.analysis,
                "situation": r.situation,
                "jobs_without_a_number": r.missing,
            });
            match &r.indices {
                Ok(ix) => entry["indices"] = serde_json::json!(ix),
                Err(e) => entry["error"] = serde_json::json!(e),
            }
            entry
        })
        .collect();
    let text = serde_json::to_string_pretty(&serde_json::json!({
        "factors": factors,
        "responses": entries,
    }))
    .expect("the indices serialise");
    hunting_results::write_text_atomic(&dir.join("sobol_indices.json"), &(text + "\n"))?;
    Ok(())
}

/// `level_means.csv` / `.parquet`: analysis, situation, factor, level, value, mean, n, planned.
fn write_level_means(
    results: &Results,
    analysis: &Analysis,
    dir: &Path,
) -> Result<(), ReportError> {
    let mut an = Vec::new();
    let mut sit = Vec::new();
    let mut factor = Vec::new();
    let mut level = Vec::new();
    let mut value = Vec::new();
    let mut mean = Vec::new();
    let mut unit = Vec::new();
    let mut n = Vec::new();
    let mut planned = Vec::new();
    for r in analysis.responses.iter().chain(&analysis.signal_noise) {
        for fe in &r.factors {
            for m in &fe.means {
                an.push(r.analysis.clone());
                sit.push(r.situation.clone());
                factor.push(results.design.factors[fe.factor].name.clone());
                level.push(m.level as i64);
                value.push(m.value);
                mean.push(m.mean);
                unit.push(r.unit.to_string());
                n.push(m.n as i64);
                planned.push(m.n_planned as i64);
            }
        }
    }
    let path = dir.join("level_means.csv");
    let df = DataFrame::new_infer_height(vec![
        Column::new("analysis".into(), an),
        Column::new("situation".into(), sit),
        Column::new("factor".into(), factor),
        Column::new("level".into(), level),
        Column::new("level_value".into(), value),
        Column::new("mean".into(), mean),
        Column::new("unit".into(), unit),
        Column::new("n".into(), n),
        Column::new("n_planned".into(), planned),
    ])
    .map_err(|source| ReportError::Table {
        path: path.clone(),
        source,
    })?;
    hunting_results::write_table_atomic(dir, "level_means", &df)?;
    Ok(())
}
