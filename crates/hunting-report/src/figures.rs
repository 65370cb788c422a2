//! The report's charts: the seed's Figs. 2–13 drawn from the results and the analyses.

use std::path::Path;

use crate::ReportError;
use crate::analysis::Analysis;
use crate::chart::bar::{BarChart, write_bar_chart};
use crate::chart::{LineChart, Series, SeriesStyle, write_line_chart};
use crate::detail::{self, BranchState};
use crate::results::{JobStatus, Results, Situation};

/// One chart in the report, or the reason it could not be drawn.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Group heading it belongs to (e.g. `range`, `level-means-linear`).
    pub group: String,
    pub title: String,
    /// Path of the PNG relative to the report directory (`None` when not drawn).
    pub png: Option<String>,
    /// Path of the SVG relative to the report directory.
    pub svg: Option<String>,
    /// Why it was not drawn, when it was not.
    pub note: Option<String>,
}

/// Draws a chart into `charts/<name>.{png,svg}` under `dir`, or records why not.
fn emit(
    dir: &Path,
    group: &str,
    name: &str,
    title: &str,
    draw: impl FnOnce(&Path) -> Result<Vec<std::path::PathBuf>, ReportError>,
) -> Result<Figure, ReportError> {
    let stem = dir.join("charts").join(name);
    match draw(&stem) {
        Ok(_) => Ok(Figure {
            group: group.to_string(),
            title: title.to_string(),
            png: Some(format!("charts/{name}.png")),
            svg: Some(format!("charts/{name}.svg")),
            note: None,
        }),
        Err(ReportError::EmptyChart { .. }) => Ok(Figure {
            group: group.to_string(),
            title: title.to_string(),
            png: None,
            svg: None,
            note: Some("no data to draw (the runs it needs are missing, failed or > limit)".into()),
        }),
        Err(e) => Err(e),
    }
}

fn analysis_word(a: &str) -> &str {
    match a {
        "linear" => "linear",
        "nonlinear" => "nonlinear",
        other => other,
    }
}

/// The case whose root locus is shown: the first case with linear detail in every situation
/// (falling back to the first with any linear detail).
pub fn root_locus_case(results: &Results) -> Option<usize> {
    let d = &results.design;
    if !d.analyses.iter().any(|a| a == "linear") {
        return None;
    }
    let has = |c: usize, s: &str| {
        results
            .job(c, s, "linear")
            .is_some_and(|j| j.status == JobStatus::Ok && results.detail_path(&j.job_id).exists())
    };
    d.cases
        .iter()
        .map(|c| c.case)
        .find(|&c| d.situations.iter().all(|s| has(c, &s.name)))
        .or_else(|| {
            d.cases
                .iter()
                .map(|c| c.case)
                .find(|&c| d.situations.iter().any(|s| has(c, &s.name)))
        })
}

/// Draws every chart and returns them in report order.
pub fn draw_all(
    results: &Results,
    analysis: &Analysis,
    dir: &Path,
) -> Result<Vec<Figure>, ReportError> {
    let d = &results.design;
    let mut figs = Vec::new();
    let categories: Vec<String> = (1..=d.factors.len()).map(|i| format!("{i}")).collect();

    for a in &d.analyses {
        let word = analysis_word(a);
        // Figs. 5 and 10: range per factor, situations side by side.
        let groups = d
            .situations
            .iter()
            .filter_map(|s| analysis.response(a, &s.name))
            .map(|r| {
                (
                    format!("{} ({})", r.situation, short_label(d, &r.situation)),
                    r.factors.iter().map(|f| f.range).collect(),
                )
            })
            .collect();
        let title = format!("Range of the average {word} critical speed");
        let bar = BarChart {
            title: title.clone(),
            x_label: "Factor".into(),
            y_label: "Range R (km/h)".into(),
            categories: categories.clone(),
            groups,
        };
        figs.push(emit(
            dir,
            &format!("range-{a}"),
            &format!("range-{a}"),
            &title,
            |p| write_bar_chart(&bar, p),
        )?);

        // Figs. 6–8, 11–13: level means against level, one line per situation.
        for (fi, f) in d.factors.iter().enumerate() {
            let series = d
                .situations
                .iter()
                .filter_map(|s| analysis.response(a, &s.name))
                .map(|r| Series {
                    label: format!("{} ({})", r.situation, short_label(d, &r.situation)),
                    points: r.factors[fi]
                        .means
                        .iter()
                        .filter_map(|m| Some((m.level as f64, m.mean?)))
                        .collect(),
                    style: SeriesStyle::LineAndPoints,
                })
                .collect();
            let title = format!(
                "Average {word} critical speed vs factor {}: {}",
                fi + 1,
                f.label
            );
            // The chart's own title stays short (long factor labels would overflow it);
            // the label goes on the level axis and the full title into the caption.
            let chart = LineChart {
                title: format!("Average {word} critical speed vs factor {}", fi + 1),
                x_label: format!("Level of factor {}: {}", fi + 1, f.label),
                y_label: format!("Average {word} critical speed (km/h)"),
                series,
                vertical_markers: vec![],
            };
            figs.push(emit(
                dir,
                &format!("level-means-{a}"),
                &format!("level-means-{a}-f{}", fi + 1),
                &title,
                |p| write_line_chart(&chart, p),
            )?);
        }

        // Fig. 9: critical speed of every case, one line per situation.
        let series = d
            .situations
            .iter()
            .map(|s| Series {
                label: format!("{} ({})", s.name, s.label),
                points: d
                    .cases
                    .iter()
                    .filter_map(|c| {
                        Some((
                            c.case as f64,
                            results.response(c.case, &s.name, a).speed_kmh()?,
                        ))
                    })
                    .collect(),
                style: SeriesStyle::LineAndPoints,
            })
            .collect();
        let title = format!("{} critical speed of every case", capitalise(word));
        let chart = LineChart {
            title: title.clone(),
            x_label: "Case".into(),
            y_label: format!("{} critical speed (km/h)", capitalise(word)),
            series,
            vertical_markers: vec![],
        };
        figs.push(emit(
            dir,
            "per-case",
            &format!("per-case-{a}"),
            &title,
            |p| write_line_chart(&chart, p),
        )?);
    }

    if let Some(case) = root_locus_case(results) {
        figs.extend(linear_detail_figures(results, case, dir)?);
    }
    if d.analyses.iter().any(|a| a == "nonlinear") {
        for c in &d.cases {
            if let Some(f) = bifurcation_figure(results, c.case, dir)? {
                figs.push(f);
            }
        }
    }
    Ok(figs)
}

/// The short label of a situation (its crosswind), e.g. "no aerodynamic load".
fn short_label<'a>(d: &'a crate::results::Design, situation: &str) -> &'a str {
    d.situations
        .iter()
        .find(|s| s.name == situation)
        .map_or("", |s| s.label.as_str())
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

/// An empty series that keeps a situation's legend entry and colour when it has no data.
fn no_data(s: &Situation) -> Series {
    Series {
        label: format!("{} ({}): no data", s.name, s.label),
        points: vec![],
        style: SeriesStyle::Line,
    }
}

/// The linear detail of an ok job, `None` when the job or its detail file is absent.
fn linear_detail(
    results: &Results,
    case: usize,
    situation: &str,
) -> Result<Option<detail::LinearDetail>, ReportError> {
    match results.job(case, situation, "linear") {
        Some(job) if job.status == JobStatus::Ok => {
            let path = results.detail_path(&job.job_id);
            if path.exists() {
                detail::read_linear(&path).map(Some)
            } else {
                Ok(None)
            }
        }
        _ => Ok(None),
    }
}

/// The nonlinear detail of an ok job, `None` when the job or its detail file is absent.
fn nonlinear_detail(
    results: &Results,
    case: usize,
    situation: &str,
) -> Result<Option<detail::NonlinearDetail>, ReportError> {
    match results.job(case, situation, "nonlinear") {
        Some(job) if job.status == JobStatus::Ok => {
            let path = results.detail_path(&job.job_id);
            if path.exists() {
                detail::read_nonlinear(&path).map(Some)
            } else {
                Ok(None)
            }
        }
        _ => Ok(None),
    }
}

/// Figs. 4 and 2 for one case: hunting-eigenvalue root locus and largest real part vs speed.
fn linear_detail_figures(
    results: &Results,
    case: usize,
    dir: &Path,
) -> Result<Vec<Figure>, ReportError> {
    let d = &results.design;
    let mut locus = Vec::new();
    let mut max_re = Vec::new();
    let mut markers = Vec::new();
    for s in &d.situations {
        // A situation without detail keeps its place (and colour) with an empty series.
        let Some(det) = linear_detail(results, case, &s.name)? else {
            locus.push(no_data(s));
            max_re.push(no_data(s));
            continue;
        };
        let label = format!("{} ({})", s.name, s.label);
        if let Some(h) = &det.hunting {
            locus.push(Series {
                label: label.clone(),
                points: h.iter().map(|[re, im]| (*re, *im)).collect(),
                style: SeriesStyle::LineAndPoints,
            });
        } else if let Some(rl) = &det.root_locus {
            locus.push(Series {
                label: format!("{label}, all eigenvalues"),
                points: rl
                    .eigenvalues
                    .iter()
                    .flatten()
                    .map(|[re, im]| (*re, *im))
                    .collect(),
                style: SeriesStyle::Points,
            });
        } else {
            locus.push(no_data(s));
        }
        if let Some(m) = &det.max_real_part {
            max_re.push(Series {
                label: label.clone(),
                points: m
                    .speeds_kmh
                    .iter()
                    .copied()
                    .zip(m.values.iter().copied())
                    .collect(),
                style: SeriesStyle::Line,
            });
        } else {
            max_re.push(no_data(s));
        }
        if let Some(v) = results.response(case, &s.name, "linear").speed_kmh() {
            markers.push((v, format!("Vc {} = {v:.0} km/h", s.name)));
        }
    }
    let mut out = Vec::new();
    let title = format!("Root locus of the hunting eigenvalue, case {case}");
    let chart = LineChart {
        title: title.clone(),
        x_label: "Real part (1/s)".into(),
        y_label: "Imaginary part (rad/s)".into(),
        series: locus,
        vertical_markers: vec![(0.0, "Re = 0".into())],
    };
    out.push(emit(
        dir,
        "linear-detail",
        &format!("root-locus-case{case:02}"),
        &title,
        |p| write_line_chart(&chart, p),
    )?);
    let title = format!("Largest real part of the eigenvalues vs speed, case {case}");
    let chart = LineChart {
        title: title.clone(),
        x_label: "Running speed (km/h)".into(),
        y_label: "Largest real part (1/s)".into(),
        series: max_re,
        vertical_markers: markers,
    };
    out.push(emit(
        dir,
        "linear-detail",
        &format!("max-real-part-case{case:02}"),
        &title,
        |p| write_line_chart(&chart, p),
    )?);
    Ok(out)
}

/// Which body's amplitude the bifurcation diagram shows: the leading wheelset when recorded
/// (`wheelset1.y` from the runner, `wheelset_1` in older files), as in the seed's Fig. 3.
fn amplitude_body(keys: &[&String]) -> Option<String> {
    keys.iter()
        .find(|k| matches!(k.as_str(), "wheelset1.y" | "wheelset_1"))
        .or_else(|| keys.first())
        .map(|k| k.to_string())
}

/// Fig. 3 style bifurcation diagram of one case (all situations), `None` without detail.
fn bifurcation_figure(
    results: &Results,
    case: usize,
    dir: &Path,
) -> Result<Option<Figure>, ReportError> {
    let d = &results.design;
    let mut series = Vec::new();
    let mut markers = Vec::new();
    let mut body = None;
    for s in &d.situations {
        let Some(det) = nonlinear_detail(results, case, &s.name)? else {
            series.push(no_data(s));
            continue;
        };
        let keys: Vec<&String> = det
            .bifurcation
            .iter()
            .flat_map(|p| p.amplitudes_m.keys())
            .collect();
        if body.is_none() {
            body = amplitude_body(&keys);
        }
        let Some(b) = &body else {
            series.push(no_data(s));
            continue;
        };
        // Runs the trend rule decided (undecided at the time limit: slow transients near the
        // fold) are drawn as markers of their own, not joined into the branch.
        let amplitude = |p: &crate::detail::BifurcationPoint| match p.state {
            BranchState::LimitCycle => p.amplitudes_m.get(b).copied().unwrap_or(f64::NAN),
            BranchState::Decayed => 0.0,
        } * 1000.0;
        let mut branch: Vec<(f64, f64, BranchState)> = det
            .bifurcation
            .iter()
            .filter(|p| !p.decided_by_trend)
            .map(|p| (p.speed_kmh, amplitude(p), p.state))
            .collect();
        branch.sort_by(|a, b| a.0.total_cmp(&b.0));
        // The decayed (zero) solution and the limit-cycle branch are separate attractors: a
        // non-finite point breaks the line between them instead of drawing a false jump.
        let mut pts = Vec::with_capacity(branch.len() + 4);
        for (i, p) in branch.iter().enumerate() {
            if i > 0 && branch[i - 1].2 != p.2 {
                pts.push((f64::NAN, f64::NAN));
            }
            pts.push((p.0, p.1));
        }
        series.push(Series {
            label: format!("{} ({})", s.name, s.label),
            points: pts,
            style: SeriesStyle::LineAndPoints,
        });
        let by_trend: Vec<(f64, f64)> = det
            .bifurcation
            .iter()
            .filter(|p| p.decided_by_trend)
            .map(|p| (p.speed_kmh, amplitude(p)))
            .collect();
        if !by_trend.is_empty() {
            series.push(Series {
                label: format!("{} path following, decided by trend", s.name),
                points: by_trend,
                style: SeriesStyle::Points,
            });
        }
        // The shooting branch in continuation order (from the Hopf point the unstable cycles
        // come first, from a simulated cycle the stable ones): solid where stable, dashed where
        // unstable; where stability changes the point is in both, so the two lines join, and a
        // non-finite point separates runs of the same kind.
        if !det.shooting_branch.is_empty() {
            let point = |o: &crate::detail::ShootingOrbit| {
                (
                    o.speed_kmh,
                    o.amplitudes_m.get(b).copied().unwrap_or(f64::NAN) * 1000.0,
                )
            };
            let orbits = &det.shooting_branch;
            let mut lines = [Vec::new(), Vec::new()]; // [stable, unstable]
            for (i, o) in orbits.iter().enumerate() {
                let kind = usize::from(!o.stable);
                if i > 0 && orbits[i - 1].stable != o.stable {
                    // Close the previous run at this point and open this run at the previous one.
                    lines[1 - kind].push(point(o));
                    lines[1 - kind].push((f64::NAN, f64::NAN));
                    lines[kind].push(point(&orbits[i - 1]));
                }
                lines[kind].push(point(o));
            }
            let [stable, unstable] = lines;
            for (points, word, style) in [
                (stable, "stable", SeriesStyle::Line),
                (unstable, "unstable", SeriesStyle::Dashed),
            ] {
                if points.iter().any(|p| p.0.is_finite()) {
                    series.push(Series {
                        label: format!("{} shooting, {word} cycle", s.name),
                        points,
                        style,
                    });
                }
            }
        }
        let vc = det
            .linear_critical_speed_kmh
            .or_else(|| results.response(case, &s.name, "linear").speed_kmh());
        if let Some(v) = vc {
            markers.push((v, format!("Vc {}", s.name)));
        }
        if let Some(v) = results.response(case, &s.name, "nonlinear").speed_kmh() {
            markers.push((v, format!("Vn {}", s.name)));
        }
    }
    if series.iter().all(|s| s.points.is_empty()) {
        return Ok(None);
    }
    let body = body.unwrap_or_default();
    let title = format!("Bifurcation diagram, case {case}");
    let chart = LineChart {
        title: title.clone(),
        x_label: "Running speed (km/h)".into(),
        y_label: format!("Lateral amplitude of {} (mm)", body.replace('_', " ")),
        series,
        vertical_markers: markers,
    };
    Ok(Some(emit(
        dir,
        "bifurcation",
        &format!("bifurcation-case{case:02}"),
        &title,
        |p| write_line_chart(&chart, p),
    )?))
}
