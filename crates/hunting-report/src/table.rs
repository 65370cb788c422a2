//! The run table as a polars `DataFrame`: one row per case × situation (the columns of
//! `table.csv` in `docs/results-format.md`), built from the design and `jobs.jsonl`.
//!
//! It is built from the job records rather than read from the runner's `table.csv`, so that a
//! report can be made from an interrupted run too (the table is only written at the end),
//! with the same builder as the runner's (`hunting_results::results_table`).

use std::path::Path;

use hunting_results::{Analysis, TableLayout, results_table, speed_column, write_table_atomic};
use polars::prelude::*;

use crate::ReportError;
use crate::results::Results;

/// Builds the run table: the same builder, and so the same columns, as the runner's
/// `results/<design>/table.csv`.
pub fn run_table(results: &Results) -> Result<DataFrame, ReportError> {
    let d = &results.design;
    let layout = TableLayout {
        factors: d.factors.iter().map(|f| f.name.clone()).collect(),
        cases: d.cases.iter().map(|c| (c.case, c.levels.clone())).collect(),
        situations: d.situations.iter().map(|s| s.name.clone()).collect(),
        analyses: d.analyses.clone(),
    };
    results_table(&layout, results.jobs.values()).map_err(|source| ReportError::Table {
        path: results.dir.join("jobs.jsonl"),
        source,
    })
}

/// The rows of one situation, in case order: the level matrix and one response column.
#[derive(Debug, Clone)]
pub struct ResponseColumn {
    /// 1-based case numbers.
    pub cases: Vec<usize>,
    /// `levels[run][factor]`, 1-based.
    pub levels: Vec<Vec<usize>>,
    /// Critical speed in km/h; `None` when failed, missing or stable to the limit.
    pub values: Vec<Option<f64>>,
}

/// Selects one situation's rows and one analysis's critical speed from the run table.
pub fn response_column(
    df: &DataFrame,
    factor_names: &[String],
    situation: &str,
    analysis: Analysis,
) -> PolarsResult<ResponseColumn> {
    let mask = df.column("situation")?.str()?.equal(situation);
    let rows = df.filter(&mask)?;
    let cases: Vec<usize> = rows
        .column("case")?
        .u32()?
        .iter()
        .map(|c| c.unwrap_or(0) as usize)
        .collect();
    let mut levels = vec![Vec::with_capacity(factor_names.len()); rows.height()];
    for name in factor_names {
        for (r, l) in rows.column(name)?.u32()?.iter().enumerate() {
            levels[r].push(l.unwrap_or(0) as usize);
        }
    }
    let values = rows
        .column(&speed_column(analysis))?
        .f64()?
        .iter()
        .collect();
    Ok(ResponseColumn {
        cases,
        levels,
        values,
    })
}

/// Writes `table.csv` and `table.parquet` into `dir` (atomically, as the runner does).
pub fn write_table(df: &DataFrame, dir: &Path) -> Result<(), ReportError> {
    Ok(write_table_atomic(dir, "table", df)?)
}
