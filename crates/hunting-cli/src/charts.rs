//! Small helpers to turn sampled curves into the report crate's line charts (same look everywhere).

use std::path::Path;

use anyhow::Context;
use hunting_report::chart::{LineChart, Series, SeriesStyle, write_line_chart};

/// One curve: label and (x, y) points already in display units.
pub fn line(label: &str, x: &[f64], y: &[f64]) -> Series {
    Series {
        label: label.to_string(),
        points: x
            .iter()
            .copied()
            .zip(y.iter().copied())
            .filter(|(_, v)| v.is_finite())
            .collect(),
        style: SeriesStyle::Line,
    }
}

/// Writes `<dir>/<stem>.png` and `.svg` and returns the PNG path for printing.
pub fn write(
    dir: &Path,
    stem: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: Vec<Series>,
    vertical_markers: Vec<(f64, String)>,
) -> anyhow::Result<String> {
    let chart = LineChart {
        title: title.to_string(),
        x_label: x_label.to_string(),
        y_label: y_label.to_string(),
        series,
        vertical_markers,
    };
    let paths = write_line_chart(&chart, &dir.join(stem))
        .with_context(|| format!("writing chart {stem} in {}", dir.display()))?;
    Ok(paths
        .first()
        .map(|p| p.display().to_string())
        .unwrap_or_default())
}

/// Writes a CSV file from named columns of equal length, through the results tables' atomic
/// writer (`hunting_results::write_columns_csv_atomic`).
pub fn write_csv(path: &Path, header: &[&str], columns: &[&[f64]]) -> anyhow::Result<()> {
    hunting_results::write_columns_csv_atomic(path, header, columns)
        .with_context(|| format!("writing {}", path.display()))
}
