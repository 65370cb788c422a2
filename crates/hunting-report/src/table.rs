//! The run table as a polars `DataFrame`: one row per case × situation (the columns of
//! `table.csv` in `docs/results-format.md`), built from the design and `jobs.jsonl`.
//!
//! It is built from the job records rather than read from the runner's `table.csv`, so that a
//! report can be made from an interrupted run too (the table is only written at the end).

use std::path::Path;

use polars::prelude::*;

use crate::ReportError;
use crate::results::Results;

/// Column name of the critical speed of an analysis (`linear` → `linear_critical_speed_kmh`).
pub fn speed_column(analysis: &str) -> String {
    format!("{analysis}_critical_speed_kmh")
}

/// Builds the run table.
pub fn run_table(results: &Results) -> Result<DataFrame, ReportError> {
    let d = &results.design;
    let mut case = Vec::new();
    let mut situation = Vec::new();
    let mut levels: Vec<Vec<i64>> = vec![Vec::new(); d.factors.len()];
    let mut speed: Vec<Vec<Option<f64>>> = vec![Vec::new(); d.analyses.len()];
    let mut outcome: Vec<Vec<String>> = vec![Vec::new(); d.analyses.len()];
    let mut status: Vec<Vec<String>> = vec![Vec::new(); d.analyses.len()];
    for c in &d.cases {
        for s in &d.situations {
            case.push(c.case as i64);
            situation.push(s.name.clone());
            for (j, l) in c.levels.iter().enumerate() {
                levels[j].push(*l as i64);
            }
            for (a, analysis) in d.analyses.iter().enumerate() {
                let r = results.response(c.case, &s.name, analysis);
                speed[a].push(r.speed_kmh());
                outcome[a].push(r.outcome().to_string());
                status[a].push(r.status().to_string());
            }
        }
    }
    let mut cols = vec![
        Column::new("case".into(), case),
        Column::new("situation".into(), situation),
    ];
    for (f, l) in d.factors.iter().zip(levels) {
        cols.push(Column::new(f.name.as_str().into(), l));
    }
    for (a, analysis) in d.analyses.iter().enumerate() {
        cols.push(Column::new(speed_column(analysis).into(), speed[a].clone()));
        cols.push(Column::new(
            format!("{analysis}_outcome").into(),
            outcome[a].clone(),
        ));
        cols.push(Column::new(
            format!("{analysis}_status").into(),
            status[a].clone(),
        ));
    }
    DataFrame::new_infer_height(cols).map_err(|source| ReportError::Table {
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
    analysis: &str,
) -> PolarsResult<ResponseColumn> {
    let mask = df.column("situation")?.str()?.equal(situation);
    let rows = df.filter(&mask)?;
    let cases: Vec<usize> = rows
        .column("case")?
        .i64()?
        .iter()
        .map(|c| c.unwrap_or(0) as usize)
        .collect();
    let mut levels = vec![Vec::with_capacity(factor_names.len()); rows.height()];
    for name in factor_names {
        for (r, l) in rows.column(name)?.i64()?.iter().enumerate() {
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

/// Writes `table.csv` and `table.parquet` into `dir`.
pub fn write_table(df: &DataFrame, dir: &Path) -> Result<(), ReportError> {
    let mut df = df.clone();
    let csv = dir.join("table.csv");
    let file = std::fs::File::create(&csv).map_err(|e| ReportError::io(&csv, e))?;
    CsvWriter::new(file)
        .include_header(true)
        .finish(&mut df)
        .map_err(|source| ReportError::Table { path: csv, source })?;
    let pq = dir.join("table.parquet");
    let file = std::fs::File::create(&pq).map_err(|e| ReportError::io(&pq, e))?;
    ParquetWriter::new(file)
        .finish(&mut df)
        .map_err(|source| ReportError::Table { path: pq, source })?;
    Ok(())
}
