//! The report's charts: the seed's Figs. 2–13 drawn from the results and the analyses.

use std::path::Path;

use crate::ReportError;
use crate::analysis::Analysis;
use crate::chart::bar::{BarChart, write_bar_chart};
use crate::chart::stability::{StabilityChart, write_stability_chart};
use crate::chart::{
    GroupedSeries, LineChart, Panel, PanelledChart, Series, SeriesStyle, write_line_chart,
    write_panelled_chart,
};
use crate::detail::{self, BifurcationPoint, BranchState, ShootingOrbit};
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
    if !d.analyses.contains(&hunting_results::Analysis::Linear) {
        return None;
    }
    let has = |c: usize, s: &str| {
        results
            .job(c, s, hunting_results::Analysis::Linear)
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
    figs.extend(main_effects_figure(results, analysis, dir)?);

    for a in d.critical_speed_analyses() {
        let word = analysis_word(a.as_str());
        // Figs. 5 and 10: range per factor, situations side by side.
        let groups = d
            .situations
            .iter()
            .filter_map(|s| analysis.response(a.as_str(), &s.name))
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
                .filter_map(|s| analysis.response(a.as_str(), &s.name))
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

    figs.extend(stability_figures(results, dir)?);
    figs.extend(sobol_figures(results, dir)?);
    if let Some(case) = root_locus_case(results) {
        figs.extend(linear_detail_figures(results, case, dir)?);
    }
    if d.analyses.contains(&hunting_results::Analysis::Nonlinear) {
        for c in &d.cases {
            if let Some(f) = bifurcation_figure(results, c.case, dir)? {
                figs.push(f);
            }
        }
    }
    Ok(figs)
}

/// Factors in the first screen's main-effects picture: the three with the largest range.
const MAIN_EFFECT_FACTORS: usize = 3;

/// The first screen's picture (issue 29): the level means of the dominant factors of the
/// design's first analysis in its first situation, one line per factor, so that the strongest
/// effects are seen before any table is read. None for a sampling design (its "levels" are
/// sampled values, not levels).
fn main_effects_figure(
    results: &Results,
    analysis: &Analysis,
    dir: &Path,
) -> Result<Option<Figure>, ReportError> {
    let d = &results.design;
    if d.sampling.is_some() {
        return Ok(None);
    }
    let (Some(a), Some(s)) = (d.analyses.first(), d.situations.first()) else {
        return Ok(None);
    };
    let Some(r) = analysis.response(a.as_str(), &s.name) else {
        return Ok(None);
    };
    let mut ranked: Vec<_> = r.factors.iter().filter(|f| f.rank.is_some()).collect();
    ranked.sort_by_key(|f| f.rank);
    let series = ranked
        .iter()
        .take(MAIN_EFFECT_FACTORS)
        .map(|f| Series {
            label: format!(
                "{} {} (R = {:.0} km/h)",
                f.factor + 1,
                d.factors[f.factor].label,
                f.range.unwrap_or(f64::NAN)
            ),
            points: f
                .means
                .iter()
                .filter_map(|m| Some((m.level as f64, m.mean?)))
                .collect(),
            style: SeriesStyle::LineAndPoints,
        })
        .collect();
    let word = analysis_word(a.as_str());
    let title = format!(
        "Main effects of the dominant factors: average {word} critical speed by level, situation {} ({})",
        s.name, s.label
    );
    let chart = LineChart {
        title: format!("Dominant factors, {word}, situation {}", s.name),
        x_label: "Level".into(),
        y_label: format!("Average {word} critical speed (km/h)"),
        series,
        vertical_markers: vec![],
    };
    emit(dir, "main-effects", "main-effects", &title, |p| {
        write_line_chart(&chart, p)
    })
    .map(Some)
}

/// The stability chart of each situation whose cases span enough conicities
/// (`stability::MIN_DISTINCT_CONICITIES`); none for a design of suspension factors alone.
fn stability_figures(results: &Results, dir: &Path) -> Result<Vec<Figure>, ReportError> {
    let mut out = Vec::new();
    for s in &results.design.situations {
        let points = crate::stability::stability_points(results, &s.name);
        if points.distinct_conicities() < crate::stability::MIN_DISTINCT_CONICITIES {
            continue;
        }
        let title = format!(
            "Stability chart, situation {} ({}): critical speed against equivalent conicity",
            s.name, s.label
        );
        let chart = StabilityChart {
            title: format!("Critical speed vs conicity, situation {}", s.name),
            points: points.points,
            approval: results.design.approval.clone(),
        };
        out.push(emit(
            dir,
            "stability-chart",
            &format!("stability-chart-{}", s.name),
            &title,
            |p| write_stability_chart(&chart, p),
        )?);
    }
    Ok(out)
}

/// Sobol' indices per factor of each response of a Sobol' design: S_i and S_Ti side by side
/// (their intervals are in the section's table).
fn sobol_figures(results: &Results, dir: &Path) -> Result<Vec<Figure>, ReportError> {
    let d = &results.design;
    let categories: Vec<String> = (1..=d.factors.len()).map(|i| format!("{i}")).collect();
    let mut out = Vec::new();
    for r in crate::sensitivity::sobol_responses(results) {
        let Ok(ix) = &r.indices else { continue };
        let title = format!(
            "Sobol' indices of the {} critical speed, situation {}",
            r.analysis.as_str(),
            r.situation
        );
        let bar = BarChart {
            title: title.clone(),
            x_label: "Factor".into(),
            y_label: "Share of the variance (-)".into(),
            categories: categories.clone(),
            groups: vec![
                (
                    "first order S_i".into(),
                    ix.first.iter().map(|e| Some(e.value.max(0.0))).collect(),
                ),
                (
                    "total S_Ti".into(),
                    ix.total.iter().map(|e| Some(e.value.max(0.0))).collect(),
                ),
            ],
        };
        out.push(emit(
            dir,
            "sobol",
            &format!("sobol-{}-{}", r.analysis.as_str(), r.situation),
            &title,
            |p| write_bar_chart(&bar, p),
        )?);
        // The strongest pair's interaction plot.
        let Some(pair) = crate::sensitivity::strongest_pair(ix) else {
            continue;
        };
        let [i, l] = pair.factors;
        let Some(lines) =
            crate::sensitivity::interaction_profile(results, r.analysis, &r.situation, [i, l])
        else {
            continue;
        };
        let (fi, fl) = (&d.factors[i], &d.factors[l]);
        let title = format!(
            "Interaction of factors {} and {}: the {} critical speed, situation {}",
            i + 1,
            l + 1,
            r.analysis.as_str(),
            r.situation
        );
        let [below, above] = lines;
        let chart = LineChart {
            title: title.clone(),
            x_label: format!("{} ({})", fi.label, fi.unit),
            y_label: "Critical speed (km/h)".into(),
            series: vec![
                Series {
                    label: format!("{} below its median", fl.label),
                    points: below,
                    style: SeriesStyle::LineAndPoints,
                },
                Series {
                    label: format!("{} above its median", fl.label),
                    points: above,
                    style: SeriesStyle::LineAndPoints,
                },
            ],
            vertical_markers: Vec::new(),
        };
        out.push(emit(
            dir,
            "sobol-pair",
            &format!("sobol-pair-{}-{}", r.analysis.as_str(), r.situation),
            &title,
            |p| write_line_chart(&chart, p),
        )?);
    }
    Ok(out)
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
    match results.job(case, situation, hunting_results::Analysis::Linear) {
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
    match results.job(case, situation, hunting_results::Analysis::Nonlinear) {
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
        if let Some(v) = results
            .response(case, &s.name, hunting_results::Analysis::Linear)
            .speed_kmh()
        {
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
    let Some(chart) = bifurcation_chart(results, case)? else {
        return Ok(None);
    };
    Ok(Some(emit(
        dir,
        "bifurcation",
        &format!("bifurcation-case{case:02}"),
        &chart.title,
        |p| write_panelled_chart(&chart, p),
    )?))
}

/// The bifurcation diagram of one case (seed Fig. 3), one panel per situation, built but not
/// drawn; `None` when no situation has nonlinear detail.
///
/// Every series of a situation is in that situation's colour (its colour group is the
/// situation's place in the design: A 0, B 1, C 2): each branch of stable cycles the search
/// followed that did not join another (or, in files without `branches`, the one path
/// following), the runs the trend rule decided, and the shooting branch, solid where stable
/// and dashed where unstable; a situation without unstable cycles says why in the legend
/// (shooting not run, failed, or found none). Each panel's legend has one entry per kind; its
/// vertical markers are the situation's linear (`Vc`) and nonlinear (`Vn`, the adopted
/// branch's fold) critical speeds. Labels keep the situation's name, so that a panel read
/// alone (or the CSV) still says whose it is.
pub fn bifurcation_chart(
    results: &Results,
    case: usize,
) -> Result<Option<PanelledChart>, ReportError> {
    let d = &results.design;
    let mut panels = Vec::new();
    let mut body = None;
    for (group, s) in d.situations.iter().enumerate() {
        let mut series = Vec::new();
        let mut markers = Vec::new();
        let panel = |series, vertical_markers| Panel {
            title: format!("{} ({})", s.name, s.label),
            series,
            vertical_markers,
        };
        let grouped = |series: Series, legend: bool| GroupedSeries {
            series,
            colour_group: group,
            legend,
        };
        let Some(det) = nonlinear_detail(results, case, &s.name)? else {
            series.push(grouped(no_data(s), true));
            panels.push(panel(series, markers));
            continue;
        };
        let keys: Vec<&String> = det
            .bifurcation
            .iter()
            .chain(det.branches.iter().flat_map(|b| &b.points))
            .flat_map(|p| p.amplitudes_m.keys())
            .collect();
        if body.is_none() {
            body = amplitude_body(&keys);
        }
        let Some(b) = &body else {
            series.push(grouped(no_data(s), true));
            panels.push(panel(series, markers));
            continue;
        };
        // The path-following branches: those that merged into another are that other's
        // continuation and not drawn again; the adopted one first (it names the legend entry).
        let own: Vec<&[BifurcationPoint]> = if det.branches.is_empty() {
            vec![&det.bifurcation]
        } else {
            let mut own: Vec<&crate::detail::CycleBranch> = det.own_branches().collect();
            own.sort_by_key(|br| (!br.adopted, br.index));
            own.iter().map(|br| br.points.as_slice()).collect()
        };
        let mut lines: Vec<Vec<(f64, f64)>> = own
            .iter()
            .map(|pts| branch_line(pts, b))
            .filter(|l| !l.is_empty())
            .collect();
        let label = match lines.len() {
            0 | 1 => format!("{} ({}), path following", s.name, s.label),
            n => format!("{} ({}), path following ({n} branches)", s.name, s.label),
        };
        if lines.is_empty() {
            // Keeps the situation's legend entry when every run was decided by trend.
            lines.push(Vec::new());
        }
        for (k, points) in lines.into_iter().enumerate() {
            let line = Series {
                label: label.clone(),
                points,
                style: SeriesStyle::LineAndPoints,
            };
            series.push(grouped(line, k == 0));
        }
        // Runs the trend rule decided (undecided at the time limit: slow transients near the
        // fold) are drawn as markers of their own, not joined into the branch.
        let by_trend: Vec<(f64, f64)> = own
            .iter()
            .flat_map(|pts| pts.iter())
            .filter(|p| p.decided_by_trend)
            .map(|p| (p.speed_kmh, amplitude_mm(p, b)))
            .collect();
        if !by_trend.is_empty() {
            let markers = Series {
                label: format!("{} path following, decided by trend", s.name),
                points: by_trend,
                style: SeriesStyle::Points,
            };
            series.push(grouped(markers, true));
        }
        for line in shooting_lines(&det.shooting_branch, b, &s.name) {
            series.push(grouped(line, true));
        }
        // Without unstable cycles the diagram says why, in the legend (issue 29: a missing
        // unstable branch is not to be read as none).
        if !det.shooting_branch.iter().any(|o| !o.stable) {
            let why = match results
                .job(case, &s.name, hunting_results::Analysis::Nonlinear)
                .and_then(|j| j.result.as_ref())
                .and_then(|r| r.as_nonlinear())
            {
                Some(r) if r.shooting_error.is_some() => "shooting failed",
                Some(r) if r.shooting.is_some() => "shooting found none",
                _ => "shooting not run",
            };
            let note = Series {
                label: format!("{} shooting: no unstable branch ({why})", s.name),
                points: Vec::new(),
                style: SeriesStyle::Dashed,
            };
            series.push(grouped(note, true));
        }
        let vc = det.linear_critical_speed_kmh.or_else(|| {
            results
                .response(case, &s.name, hunting_results::Analysis::Linear)
                .speed_kmh()
        });
        if let Some(v) = vc {
            markers.push((v, format!("Vc {}", s.name)));
        }
        if let Some(v) = results
            .response(case, &s.name, hunting_results::Analysis::Nonlinear)
            .speed_kmh()
        {
            markers.push((v, format!("Vn {}", s.name)));
        }
        panels.push(panel(series, markers));
    }
    let chart = PanelledChart {
        title: format!("Bifurcation diagram, case {case}"),
        x_label: "Running speed (km/h)".into(),
        y_label: format!(
            "Lateral amplitude of {} (mm)",
            body.unwrap_or_default().replace('_', " ")
        ),
        panels,
    };
    if chart.series().all(|s| s.series.points.is_empty()) {
        return Ok(None);
    }
    Ok(Some(chart))
}

/// The amplitude of `body` at a run in mm: its limit-cycle amplitude, 0 when it decayed
/// (non-finite when the body was not recorded there, so the point is not drawn).
fn amplitude_mm(p: &BifurcationPoint, body: &str) -> f64 {
    match p.state {
        BranchState::LimitCycle => p.amplitudes_m.get(body).copied().unwrap_or(f64::NAN) * 1000.0,
        BranchState::Decayed => 0.0,
    }
}

/// One path-following branch as `(speed km/h, amplitude mm)` in order of speed, without the
/// runs the trend rule decided. The decayed (zero) solution and the limit cycles are separate
/// attractors: a non-finite point breaks the line between them instead of drawing a false jump.
fn branch_line(points: &[BifurcationPoint], body: &str) -> Vec<(f64, f64)> {
    let mut branch: Vec<(f64, f64, BranchState)> = points
        .iter()
        .filter(|p| !p.decided_by_trend)
        .map(|p| (p.speed_kmh, amplitude_mm(p, body), p.state))
        .collect();
    branch.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut pts = Vec::with_capacity(branch.len() + 4);
    for (i, p) in branch.iter().enumerate() {
        if i > 0 && branch[i - 1].2 != p.2 {
            pts.push((f64::NAN, f64::NAN));
        }
        pts.push((p.0, p.1));
    }
    pts
}

/// The shooting branch in continuation order (from the Hopf point the unstable cycles come
/// first, from a simulated cycle the stable ones) as a solid line where stable and a dashed one
/// where unstable; where stability changes the point is in both, so the two lines join, and a
/// non-finite point separates runs of the same kind. Empty without a shooting branch.
fn shooting_lines(orbits: &[ShootingOrbit], body: &str, situation: &str) -> Vec<Series> {
    let point = |o: &ShootingOrbit| {
        (
            o.speed_kmh,
            o.amplitudes_m.get(body).copied().unwrap_or(f64::NAN) * 1000.0,
        )
    };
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
    [
        (stable, "stable", SeriesStyle::Line),
        (unstable, "unstable", SeriesStyle::Dashed),
    ]
    .into_iter()
    .filter(|(points, _, _)| points.iter().any(|p| p.0.is_finite()))
    .map(|(points, word, style)| Series {
        label: format!("{situation} shooting, {word} cycle"),
        points,
        style,
    })
    .collect()
}
