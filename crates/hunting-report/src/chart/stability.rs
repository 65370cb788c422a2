//! The stability chart drawn: critical speed against equivalent conicity, the approval's
//! conicity range shaded and its test speed marked, one marker per case and analysis (circle
//! linear, triangle nonlinear; colour the case's hunting mode; hollow = stable to the search
//! limit, drawn at the limit), each labelled with its frequency.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::style::{self, FONT};
use crate::ReportError;
use crate::stability::{ChartPoint, mode_label};
use hunting_results::{Analysis, Approval, TEST_SPEED_FACTOR};

/// The chart's content.
#[derive(Debug, Clone)]
pub(crate) struct StabilityChart {
    pub title: String,
    pub points: Vec<ChartPoint>,
    pub approval: Option<Approval>,
}

/// The colour of a mode: car body blue, bogie red, anything else green (the palette's).
fn mode_colour(mode: Option<&str>) -> RGBColor {
    match mode {
        Some("car_body") => style::colour(2),
        Some("bogie") => style::colour(1),
        _ => style::colour(3),
    }
}

/// Light fill of the approval's conicity range.
const BAND: RGBColor = RGBColor(60, 170, 90);
const BAND_OPACITY: f64 = 0.13;

/// A frequency label's extent as a share of the axes (≈ 60 × 16 px of the ≈ 800 × 480 px
/// plot area), inside which a second label is not drawn.
const LABEL_WIDTH_SHARE: f64 = 0.075;
const LABEL_HEIGHT_SHARE: f64 = 0.035;

/// Share of the plot height one legend entry takes (≈ 22 px of ≈ 480 px), and the share
/// of the legend's margins: six entries take 0.33 of the plot.
const LEGEND_ENTRY_SHARE: f64 = 0.046;
const LEGEND_MARGIN_SHARE: f64 = 0.05;

/// Legend entries of `chart`: the approval's two, one per analysis and per mode present,
/// and the hollow and ringed markers' when some point is drawn so.
fn legend_entries(chart: &StabilityChart) -> usize {
    let mut analyses: Vec<&str> = chart.points.iter().map(|p| p.analysis.as_str()).collect();
    analyses.sort();
    analyses.dedup();
    let mut modes: Vec<Option<&str>> = chart.points.iter().map(|p| p.mode.as_deref()).collect();
    modes.sort();
    modes.dedup();
    2 * usize::from(chart.approval.is_some())
        + analyses.len()
        + modes.len()
        + usize::from(chart.points.iter().any(|p| p.above_limit))
        + usize::from(chart.points.iter().any(|p| p.unresolved))
}

/// Writes `<stem>.png` and `<stem>.svg`.
pub(crate) fn write_stability_chart(
    chart: &StabilityChart,
    stem: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    style::ensure_font()?;
    let (png, svg) = style::stem_paths(stem);
    if chart.points.is_empty() {
        return Err(ReportError::EmptyChart {
            path: png,
            title: chart.title.clone(),
        });
    }
    let x_hi = chart
        .points
        .iter()
        .map(|p| p.conicity)
        .chain(chart.approval.iter().map(|a| a.conicity[1]))
        .fold(0.0, f64::max);
    let y_hi = chart
        .points
        .iter()
        .map(|p| p.speed_kmh)
        .chain(
            chart
                .approval
                .iter()
                .map(|a| TEST_SPEED_FACTOR * a.max_speed_kmh),
        )
        .fold(0.0, f64::max);
    // From zero on both axes: a stability chart is read against the origin. The headroom
    // keeps the top of the plot free for the legend (a third for six entries), so that it
    // never hides a point.
    let share = (LEGEND_MARGIN_SHARE + LEGEND_ENTRY_SHARE * legend_entries(chart) as f64).min(0.6);
    let xr = 0.0..x_hi * 1.12;
    let yr = 0.0..y_hi / (1.0 - share);
    for (path, result) in [
        (
            &png,
            draw(
                BitMapBackend::new(&png, super::SIZE).into_drawing_area(),
                chart,
                xr.clone(),
                yr.clone(),
            ),
        ),
        (
            &svg,
            draw(
                SVGBackend::new(&svg, super::SIZE).into_drawing_area(),
                chart,
                xr.clone(),
                yr.clone(),
            ),
        ),
    ] {
        result.map_err(|message| ReportError::Chart {
            path: path.clone(),
            message,
        })?;
    }
    Ok(vec![png, svg])
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    chart: &StabilityChart,
    xr: std::ops::Range<f64>,
    yr: std::ops::Range<f64>,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (x_end, y_end) = (xr.end, yr.end);
    let legend_at = style::emptiest_corner(
        chart.points.iter().map(|p| (p.conicity, p.speed_kmh)),
        &xr,
        &yr,
    );
    let mut c = ChartBuilder::on(&root)
        .caption(&chart.title, (FONT, 22))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(xr, yr)
        .map_err(e)?;
    c.configure_mesh()
        .x_desc("Equivalent conicity at 3 mm, EN 15302 (-)")
        .y_desc("Critical speed (km/h)")
        .x_label_formatter(&|v| style::tidy(*v))
        .y_label_formatter(&|v| style::tidy(*v))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .bold_line_style(style::GRID)
        .light_line_style(style::LIGHT_GRID)
        .draw()
        .map_err(e)?;

    if let Some(a) = &chart.approval {
        let [lo, hi] = a.conicity;
        c.draw_series(std::iter::once(Rectangle::new(
            [(lo, 0.0), (hi.min(x_end), y_end)],
            BAND.mix(BAND_OPACITY).filled(),
        )))
        .map_err(e)?
        .label(format!("approval range {lo:.2}–{hi:.2}"))
        .legend(|(x, y)| {
            Rectangle::new([(x, y - 5), (x + 20, y + 5)], BAND.mix(0.3).filled()).into_dyn()
        });
        let v = TEST_SPEED_FACTOR * a.max_speed_kmh;
        c.draw_series(DashedLineSeries::new(
            vec![(0.0, v), (x_end, v)],
            8,
            5,
            style::MARKER.stroke_width(2),
        ))
        .map_err(e)?
        .label(format!("1.1·v_adm = {v:.0} km/h (test speed)"))
        .legend(|(x, y)| {
            DashedPathElement::new(
                vec![(x, y), (x + 20, y)],
                6,
                3,
                style::MARKER.stroke_width(2),
            )
            .into_dyn()
        });
    }

    // Legend: the marker of each analysis present (grey), the colour of each mode present.
    for (analysis, what) in [
        (Analysis::Linear, "linear critical speed"),
        (
            Analysis::Nonlinear,
            "nonlinear critical speed (lowest stable cycle)",
        ),
        (
            Analysis::Assessment,
            "on-track assessment: lowest speed not stable",
        ),
    ] {
        if chart.points.iter().any(|p| p.analysis == analysis) {
            c.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(e)?
                .label(what)
                .legend(move |(x, y)| match analysis {
                    Analysis::Linear => {
                        Circle::new((x + 10, y), 5, style::AXIS.filled()).into_dyn()
                    }
                    Analysis::Nonlinear => {
                        TriangleMarker::new((x + 10, y), 7, style::AXIS.filled()).into_dyn()
                    }
                    Analysis::Assessment => {
                        Cross::new((x + 10, y), 6, style::AXIS.stroke_width(2)).into_dyn()
                    }
                });
        }
    }
    let mut modes: Vec<Option<String>> = Vec::new();
    for p in &chart.points {
        if !modes.contains(&p.mode) {
            modes.push(p.mode.clone());
        }
    }
    for mode in &modes {
        let colour = mode_colour(mode.as_deref());
        c.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(e)?
            .label(format!(
                "colour: {} of the linear crossing",
                mode_label(mode.as_deref())
            ))
            .legend(move |(x, y)| {
                Rectangle::new([(x + 4, y - 5), (x + 16, y + 5)], colour.filled()).into_dyn()
            });
    }

    // Frequency labels, each skipped where it would overlap one already placed (the table
    // beside the chart has every point's frequency).
    let mut placed: Vec<(f64, f64)> = Vec::new();
    let (label_w, label_h) = (LABEL_WIDTH_SHARE * x_end, LABEL_HEIGHT_SHARE * y_end);
    for p in &chart.points {
        let colour = mode_colour(p.mode.as_deref());
        let style = if p.above_limit {
            colour.stroke_width(2)
        } else {
            colour.filled()
        };
        let at = (p.conicity, p.speed_kmh);
        if p.analysis == Analysis::Nonlinear && p.above_limit {
            // plotters' TriangleMarker is always filled: a hollow one is its outline.
            c.draw_series(std::iter::once(
                EmptyElement::at(at)
                    + PathElement::new(vec![(0, -7), (-6, 4), (6, 4), (0, -7)], style),
            ))
            .map_err(e)?;
        } else {
            let marker: DynElement<DB, (f64, f64)> = match p.analysis {
                Analysis::Linear => Circle::new(at, 5, style).into_dyn(),
                Analysis::Nonlinear => TriangleMarker::new(at, 7, style).into_dyn(),
                Analysis::Assessment => Cross::new(at, 6, style).into_dyn(),
            };
            c.draw_series(std::iter::once(marker)).map_err(e)?;
        }
        if p.unresolved {
            c.draw_series(std::iter::once(Circle::new(at, 11, colour.stroke_width(1))))
                .map_err(e)?;
        }
        let label = match (p.frequency_hz, p.above_limit) {
            (_, true) => "> limit".to_string(),
            (Some(f), false) => format!("{f:.1} Hz"),
            (None, false) => String::new(),
        };
        let free = placed
            .iter()
            .all(|q| (q.0 - at.0).abs() > label_w || (q.1 - at.1).abs() > label_h);
        if !label.is_empty() && free {
            placed.push(at);
            c.draw_series(std::iter::once(Text::new(
                format!("  {label}"),
                at,
                (FONT, 12).into_font().color(&style::AXIS),
            )))
            .map_err(e)?;
        }
    }
    if chart.points.iter().any(|p| p.above_limit) {
        c.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(e)?
            .label("hollow: stable to the search limit (drawn at it)")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, style::AXIS.stroke_width(2)).into_dyn());
    }

    if chart.points.iter().any(|p| p.unresolved) {
        c.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(e)?
            .label("ringed: unresolved (cross-check disagrees; the safe-side speed)")
            .legend(|(x, y)| Circle::new((x + 10, y), 8, style::AXIS.stroke_width(1)).into_dyn());
    }

    c.configure_series_labels()
        .position(legend_at)
        .background_style(WHITE.mix(style::LEGEND_OPACITY))
        .border_style(style::AXIS)
        .label_font((FONT, 13))
        .draw()
        .map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}
