//! Generic line charts written as PNG and SVG with one consistent look (bundled font).
//!
//! The CLI uses [`write_line_chart`] for `hunting contact`, `linear`, `nonlinear` and
//! `simulate`; the report uses it for every x–y chart and [`bar`] for the range bars.
//! Series take their colour from their place in the chart; a [`GroupedLineChart`] (written by
//! [`write_grouped_line_chart`]) gives them colour groups instead, so that several series (say
//! every branch of one situation) share a colour and only one of them names it in the legend.

pub(crate) mod bar;
pub(crate) mod stability;
pub(crate) mod style;

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::ReportError;
use style::FONT;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A solid line through the points in order.
    Line,
    /// Markers only.
    Points,
    /// A solid line with a marker at every point.
    LineAndPoints,
    /// A dashed line through the points in order.
    Dashed,
}

/// One labelled series of `(x, y)` points (non-finite points are skipped).
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: SeriesStyle,
}

/// A line chart: title, axis labels (with units), series and labelled vertical markers.
#[derive(Debug, Clone)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Vertical lines at `x` with a short label (e.g. a critical speed).
    pub vertical_markers: Vec<(f64, String)>,
}

/// A series drawn in the colour of its group, with or without a legend entry.
#[derive(Debug, Clone)]
pub struct GroupedSeries {
    pub series: Series,
    /// Colour group: every series with the same group has the same colour (group `g` takes
    /// the `g`-th colour of the palette, so situations A, B, C are groups 0, 1, 2 everywhere).
    pub colour_group: usize,
    /// Whether the series has a legend entry (it also needs a non-empty label); `false` for
    /// further series of a group and kind that an earlier series already names.
    pub legend: bool,
}

/// A line chart whose series are coloured by group rather than by their order.
#[derive(Debug, Clone)]
pub struct GroupedLineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<GroupedSeries>,
    /// Vertical lines at `x` with a short label (e.g. a critical speed).
    pub vertical_markers: Vec<(f64, String)>,
}

/// One panel of a [`PanelledChart`]: its own series, legend and vertical markers.
#[derive(Debug, Clone)]
pub struct Panel {
    /// The panel's caption (e.g. the situation).
    pub title: String,
    pub series: Vec<GroupedSeries>,
    /// Vertical lines at `x` with a short label (e.g. a critical speed).
    pub vertical_markers: Vec<(f64, String)>,
}

/// Panels stacked one above the other on one x axis and one y range (so that their
/// amplitudes compare at a glance), each with its own legend: the bifurcation diagram with
/// one panel per situation (issue 29: one legend of a dozen entries covered the data).
#[derive(Debug, Clone)]
pub struct PanelledChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub panels: Vec<Panel>,
}

impl PanelledChart {
    /// Every panel's series, panel by panel.
    pub fn series(&self) -> impl Iterator<Item = &GroupedSeries> {
        self.panels.iter().flat_map(|p| &p.series)
    }

    /// Every panel's vertical markers, panel by panel.
    pub fn vertical_markers(&self) -> impl Iterator<Item = &(f64, String)> {
        self.panels.iter().flat_map(|p| &p.vertical_markers)
    }

    /// Panel `k` as a chart of its own (the panel's caption as title).
    fn panel_chart(&self, k: usize) -> GroupedLineChart {
        let p = &self.panels[k];
        GroupedLineChart {
            title: p.title.clone(),
            x_label: self.x_label.clone(),
            y_label: self.y_label.clone(),
            series: p.series.clone(),
            vertical_markers: p.vertical_markers.clone(),
        }
    }
}

impl From<LineChart> for GroupedLineChart {
    /// Each series its own group (its index) and a legend entry when it has a label.
    fn from(c: LineChart) -> Self {
        GroupedLineChart {
            title: c.title,
            x_label: c.x_label,
            y_label: c.y_label,
            series: c
                .series
                .into_iter()
                .enumerate()
                .map(|(i, series)| GroupedSeries {
                    series,
                    colour_group: i,
                    legend: true,
                })
                .collect(),
            vertical_markers: c.vertical_markers,
        }
    }
}

/// Pixel size of every chart (PNG and SVG alike).
pub(crate) const SIZE: (u32, u32) = (900, 560);

/// Writes `<stem>.png` and `<stem>.svg` and returns their paths (PNG first); series `i` is
/// drawn in the `i`-th colour.
pub fn write_line_chart(chart: &LineChart, path_stem: &Path) -> Result<Vec<PathBuf>, ReportError> {
    write_grouped_line_chart(&GroupedLineChart::from(chart.clone()), path_stem)
}

/// Writes `<stem>.png` and `<stem>.svg` of a chart coloured by group and returns their paths
/// (PNG first).
pub fn write_grouped_line_chart(
    chart: &GroupedLineChart,
    path_stem: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    style::ensure_font()?;
    let (png, svg) = style::stem_paths(path_stem);
    let Some((xr, yr)) = bounds(chart) else {
        return Err(ReportError::EmptyChart {
            path: png,
            title: chart.title.clone(),
        });
    };
    if let Some(parent) = png.parent() {
        std::fs::create_dir_all(parent).map_err(|e| ReportError::io(parent, e))?;
    }
    let chart_err = |path: &Path, message: String| ReportError::Chart {
        path: path.to_path_buf(),
        message,
    };
    draw(
        BitMapBackend::new(&png, SIZE).into_drawing_area(),
        chart,
        xr.clone(),
        yr.clone(),
    )
    .map_err(|m| chart_err(&png, m))?;
    draw(
        SVGBackend::new(&svg, SIZE).into_drawing_area(),
        chart,
        xr,
        yr,
    )
    .map_err(|m| chart_err(&svg, m))?;
    Ok(vec![png, svg])
}

/// Height of one panel of a [`PanelledChart`], px (the width is [`SIZE`]'s).
const PANEL_HEIGHT: u32 = 330;
/// Height of a panelled chart's title band, px.
const PANELLED_TITLE_HEIGHT: u32 = 40;

/// Writes `<stem>.png` and `<stem>.svg` of a panelled chart and returns their paths (PNG
/// first). Every panel spans the x range and y range of all panels' data and markers; empty
/// panels (no finite point) are drawn with their caption and legend, so a situation without
/// data still says so.
pub fn write_panelled_chart(
    chart: &PanelledChart,
    path_stem: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    style::ensure_font()?;
    let (png, svg) = style::stem_paths(path_stem);
    let panels: Vec<GroupedLineChart> = (0..chart.panels.len())
        .map(|k| chart.panel_chart(k))
        .collect();
    let ranges: Vec<_> = panels.iter().filter_map(bounds).collect();
    let Some(first) = ranges.first().cloned() else {
        return Err(ReportError::EmptyChart {
            path: png,
            title: chart.title.clone(),
        });
    };
    let union =
        |a: &std::ops::Range<f64>, b: &std::ops::Range<f64>| a.start.min(b.start)..a.end.max(b.end);
    let (xr, yr) = ranges
        .iter()
        .skip(1)
        .fold(first, |(x, y), (bx, by)| (union(&x, bx), union(&y, by)));
    if let Some(parent) = png.parent() {
        std::fs::create_dir_all(parent).map_err(|e| ReportError::io(parent, e))?;
    }
    let size = (
        SIZE.0,
        PANELLED_TITLE_HEIGHT + PANEL_HEIGHT * chart.panels.len() as u32,
    );
    let chart_err = |path: &Path, message: String| ReportError::Chart {
        path: path.to_path_buf(),
        message,
    };
    draw_panels(
        BitMapBackend::new(&png, size).into_drawing_area(),
        &chart.title,
        &panels,
        &xr,
        &yr,
    )
    .map_err(|m| chart_err(&png, m))?;
    draw_panels(
        SVGBackend::new(&svg, size).into_drawing_area(),
        &chart.title,
        &panels,
        &xr,
        &yr,
    )
    .map_err(|m| chart_err(&svg, m))?;
    Ok(vec![png, svg])
}

fn draw_panels<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    panels: &[GroupedLineChart],
    xr: &std::ops::Range<f64>,
    yr: &std::ops::Range<f64>,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let body = root.titled(title, (FONT, 22)).map_err(e)?;
    for (area, panel) in body.split_evenly((panels.len(), 1)).into_iter().zip(panels) {
        draw_plot(&area, panel, xr.clone(), yr.clone(), 17)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

fn finite(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// Axis ranges covering every finite point and marker, padded by 5 % (at least ±1 when flat).
fn bounds(chart: &GroupedLineChart) -> Option<(std::ops::Range<f64>, std::ops::Range<f64>)> {
    let pts: Vec<(f64, f64)> = chart
        .series
        .iter()
        .flat_map(|s| s.series.points.iter().copied())
        .filter(finite)
        .collect();
    if pts.is_empty() {
        return None;
    }
    let mut x0 = pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let mut x1 = pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    for (x, _) in chart.vertical_markers.iter().filter(|m| m.0.is_finite()) {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
    }
    let y0 = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let y1 = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let yr = style::pad(y0, y1);
    // Headroom for a long legend: each entry takes ≈ 22 px of the ≈ 480 px plot area
    // (14 px font plus spacing), so with more than four entries the top of the y range
    // is raised until the legend fits above the data instead of over it.
    let entries = chart
        .series
        .iter()
        .filter(|s| s.legend && !s.series.label.is_empty())
        .count();
    let yr = if entries > LEGEND_ENTRIES_WITHOUT_HEADROOM {
        let share = (0.05 + LEGEND_ENTRY_SHARE * entries as f64).min(0.55);
        let span = yr.end - yr.start;
        yr.start..yr.start + span / (1.0 - share)
    } else {
        yr
    };
    Some((style::pad(x0, x1), yr))
}

/// Legend entries that fit in a plot corner beside the data.
const LEGEND_ENTRIES_WITHOUT_HEADROOM: usize = 4;
/// Share of the plot height one legend entry takes (≈ 22 px of ≈ 480 px).
const LEGEND_ENTRY_SHARE: f64 = 0.046;

/// Splits a series into runs of finite points: a non-finite point breaks the line there.
fn runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for p in points {
        if finite(p) {
            out.last_mut().expect("never empty").push(*p);
        } else if !out.last().expect("never empty").is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    chart: &GroupedLineChart,
    xr: std::ops::Range<f64>,
    yr: std::ops::Range<f64>,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    draw_plot(&root, chart, xr, yr, 22)?;
    root.present().map_err(e)?;
    Ok(())
}

/// One plot of `chart` on `root` (already filled), its title in `title_size` px.
fn draw_plot<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &GroupedLineChart,
    xr: std::ops::Range<f64>,
    yr: std::ops::Range<f64>,
    title_size: u32,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (y_lo, y_hi) = (yr.start, yr.end);
    let legend_at = style::emptiest_corner(
        chart
            .series
            .iter()
            .flat_map(|s| s.series.points.iter().copied())
            .filter(finite),
        &xr,
        &yr,
    );
    let mut c = ChartBuilder::on(root)
        .caption(&chart.title, (FONT, title_size))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(xr, yr)
        .map_err(e)?;
    c.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .x_label_formatter(&|v| style::tidy(*v))
        .y_label_formatter(&|v| style::tidy(*v))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .bold_line_style(style::GRID)
        .light_line_style(style::LIGHT_GRID)
        .draw()
        .map_err(e)?;

    let mut any_label = false;
    for g in &chart.series {
        let s = &g.series;
        let color = style::colour(g.colour_group);
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(finite).collect();
        let pieces = runs(&s.points);
        let line = color.stroke_width(2);
        let points = || pts.iter().map(move |&p| Circle::new(p, 4, color.filled()));
        let anno = match s.style {
            SeriesStyle::Line => c
                .draw_series(pieces.iter().map(|r| PathElement::new(r.clone(), line)))
                .map_err(e)?,
            SeriesStyle::Dashed => c
                .draw_series(
                    pieces
                        .iter()
                        .map(|r| DashedPathElement::new(r.clone(), 8, 5, line)),
                )
                .map_err(e)?,
            SeriesStyle::Points => c.draw_series(points()).map_err(e)?,
            SeriesStyle::LineAndPoints => {
                c.draw_series(pieces.iter().map(|r| PathElement::new(r.clone(), line)))
                    .map_err(e)?;
                c.draw_series(points()).map_err(e)?
            }
        };
        if g.legend && !s.label.is_empty() {
            any_label = true;
            let st = s.style;
            anno.label(&s.label).legend(move |(x, y)| match st {
                SeriesStyle::Points => Circle::new((x + 10, y), 4, color.filled()).into_dyn(),
                SeriesStyle::Dashed => {
                    DashedPathElement::new(vec![(x, y), (x + 20, y)], 6, 3, color.stroke_width(2))
                        .into_dyn()
                }
                SeriesStyle::Line | SeriesStyle::LineAndPoints => {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)).into_dyn()
                }
            });
        }
    }

    // Marker lines under the legend, their labels over it (a legend in the corner where a
    // marker's label would sit must not hide which critical speed the line is).
    for x in chart
        .vertical_markers
        .iter()
        .map(|m| m.0)
        .filter(|x| x.is_finite())
    {
        c.draw_series(DashedLineSeries::new(
            vec![(x, y_lo), (x, y_hi)],
            6,
            4,
            style::MARKER.stroke_width(1),
        ))
        .map_err(e)?;
    }

    if any_label {
        c.configure_series_labels()
            .position(legend_at)
            .background_style(WHITE.mix(style::LEGEND_OPACITY))
            .border_style(style::AXIS)
            .label_font((FONT, 14))
            .draw()
            .map_err(e)?;
    }
    for (k, (x, label)) in chart.vertical_markers.iter().enumerate() {
        if !x.is_finite() {
            continue;
        }
        // Stagger the labels downwards so that markers close together stay readable.
        let y = y_hi - (y_hi - y_lo) * (0.03 + 0.05 * k as f64);
        c.draw_series(std::iter::once(Text::new(
            format!(" {label}"),
            (*x, y),
            (FONT, 13).into_font().color(&style::MARKER),
        )))
        .map_err(e)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_points_break_the_line() {
        let r = runs(&[
            (0.0, 1.0),
            (1.0, 2.0),
            (2.0, f64::NAN),
            (3.0, 1.0),
            (f64::NAN, 0.0),
        ]);
        assert_eq!(r, vec![vec![(0.0, 1.0), (1.0, 2.0)], vec![(3.0, 1.0)]]);
    }
}
