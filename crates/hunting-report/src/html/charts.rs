//! The charts: one figure (PNG linking to its SVG, or why it was not drawn), the detail-chart
//! section, and the links to the data files.

use maud::{Markup, html};

use crate::figures::Figure;
use crate::results::Results;
use crate::stability::{mode_label, stability_points};

pub(super) fn figure(f: &Figure) -> Markup {
    html! {
        @match (&f.png, &f.svg) {
            (Some(png), Some(svg)) => {
                figure {
                    a href=(svg) { img src=(png) alt=(f.title); }
                    figcaption { (f.title) " (" a href=(svg) { "SVG" } ")" }
                }
            }
            _ => p.note { (f.title) ": " (f.note.as_deref().unwrap_or("not drawn")) },
        }
    }
}

const GROUPS: [(&str, &str); 3] = [
    (
        "per-case",
        "Critical speed of every case (the seed's Fig. 9)",
    ),
    (
        "linear-detail",
        "Root locus and largest real part (the seed's Figs. 4 and 2)",
    ),
    (
        "bifurcation",
        "Bifurcation diagrams (the seed's Fig. 3): limit-cycle amplitude against speed, one colour per situation, every branch of stable cycles found; unstable cycles dashed, decayed motion drawn at zero amplitude",
    ),
];

pub(super) fn section(figures: &[Figure]) -> Markup {
    html! {
        section #charts {
            h2 { "Detail charts" }
            @for (group, title) in GROUPS {
                h3 { (title) }
                @let mut shown = figures.iter().filter(|f| f.group == group).peekable();
                @if shown.peek().is_none() {
                    p.note { "No detail data for these charts in the results directory." }
                }
                @for f in shown { (figure(f)) }
            }
        }
    }
}

pub(super) fn data_section() -> Markup {
    html! {
        section #data {
            h2 { "Data" }
            ul {
                li {
                    a href="table.csv" { "table.csv" } " and " a href="table.parquet" { "table.parquet" }
                    ": one row per case × situation (levels, critical speeds, outcomes, statuses)"
                }
                li {
                    a href="level_means.csv" { "level_means.csv" } " and " a href="level_means.parquet" { "level_means.parquet" }
                    ": every level mean with its n"
                }
            }
        }
    }
}

/// The stability chart per situation, with its points as a table and what it left out.
pub(super) fn stability_section(results: &Results, figures: &[Figure]) -> Markup {
    let d = &results.design;
    html! {
        section #stability {
            h2 { "Stability chart" }
            p {
                "Each case's critical speed against the equivalent conicity of its wheel/rail "
                "pair (EN 15302, 3 mm amplitude, from the case's own contact table). Circles: "
                "linear critical speed; triangles: nonlinear critical speed (the lowest speed "
                "with a stable hunting cycle). Colour: the hunting mode of the case's linear "
                "crossing (car body or bogie); each marker is labelled with its frequency "
                "(linear: the crossing mode; nonlinear: the lowest stable cycle)."
            }
            @match &d.approval {
                Some(a) => p {
                    "Shaded: the approval's conicity range " (format!("{:.2}–{:.2}", a.conicity[0], a.conicity[1]))
                    " (" (a.conicity_source) "). Dashed: the test speed 1.1·v_adm = "
                    (format!("{:.0}", hunting_results::TEST_SPEED_FACTOR * a.max_speed_kmh))
                    " km/h for v_adm = " (format!("{:.0}", a.max_speed_kmh)) " km/h (EN 14363, "
                    "from memory). A car is stable for its approval where every point in the "
                    "shaded range lies above the dashed line."
                },
                None => p.note { "The design gives no approval (approval.max_speed_kmh), so no range is shaded." },
            }
            @for f in figures.iter().filter(|f| f.group == super::STABILITY_GROUP) {
                (figure(f))
            }
            @for s in &d.situations {
                @let pts = stability_points(results, &s.name);
                @if !pts.points.is_empty() {
                    h3 { "Situation " (s.name) " (" (s.label) ")" }
                    table {
                        thead { tr {
                            th { "Case" } th { "Analysis" } th { "Conicity (-)" }
                            th { "Critical speed (km/h)" } th { "Frequency (Hz)" } th { "Mode (linear crossing)" } th { "Note" }
                        } }
                        tbody {
                            @for p in &pts.points {
                                tr {
                                    td { (p.case) }
                                    td { (p.analysis.as_str()) }
                                    td { (format!("{:.3}", p.conicity)) }
                                    td { @if p.above_limit { "> " } (format!("{:.1}", p.speed_kmh)) }
                                    td { @if let Some(f) = p.frequency_hz { (format!("{f:.2}")) } }
                                    td { (mode_label(p.mode.as_deref())) }
                                    td { @if p.unresolved { "unresolved: the cross-check still disagrees; the safe-side speed" } }
                                }
                            }
                        }
                    }
                    @if !pts.left_out.is_empty() {
                        p.note { "Not on the chart: " (pts.left_out.join("; ")) "." }
                    }
                }
            }
        }
    }
}

/// The Sobol' indices of a sampling design: per response a chart and a table of S_i and S_Ti
/// with their 95 % bootstrap intervals, the interaction share and how missing jobs were
/// treated.
pub(super) fn sobol_section(
    results: &Results,
    figures: &[Figure],
    beside: Option<&crate::Beside>,
) -> Markup {
    let d = &results.design;
    let responses = crate::sensitivity::sobol_responses(results);
    html! {
        section #sobol {
            h2 { "Global sensitivity (Sobol' indices)" }
            p {
                "Variance-based indices from Saltelli's sampling scheme: S_i, the share of the "
                "critical speed's variance due to factor i alone (Saltelli et al. 2010, Table 2 (b)); "
                "S_Ti, its share with every interaction it takes part in (Jansen 1999); 1 − Σ S_i, "
                "the share that is interaction. Brackets: 95 % bootstrap percentile intervals over the "
                "base rows (1000 resamples). A job without a number (failed, missing, or stable to "
                "the search limit) is a missing response: each factor's indices drop the base rows "
                "whose f(A), f(B) or f(AB_i) is missing."
            }
            @for r in &responses {
                h3 { (r.analysis.as_str()) " critical speed, situation " (r.situation) }
                @match &r.indices {
                    Err(e) => p.note { "Not estimated: " (e) },
                    Ok(ix) => {
                        p {
                            "Interaction share 1 − Σ S_i = " (format!("{:.3}", ix.interaction.value))
                            " [" (format!("{:.3}", ix.interaction.low)) ", " (format!("{:.3}", ix.interaction.high)) "]; "
                            (ix.rows_used) " of " (ix.base_rows) " base rows usable; " (r.missing) " jobs without a number."
                        }
                        table {
                            thead { tr { th.l { "Factor" } th { "S_i" } th { "interval" } th { "S_Ti" } th { "interval" } th { "rows left out" } } }
                            tbody {
                                @for (i, f) in d.factors.iter().enumerate() {
                                    tr {
                                        td.l { (i + 1) " " (f.label) }
                                        td { (format!("{:.3}", ix.first[i].value)) }
                                        td { (format!("[{:.3}, {:.3}]", ix.first[i].low, ix.first[i].high)) }
                                        td { (format!("{:.3}", ix.total[i].value)) }
                                        td { (format!("[{:.3}, {:.3}]", ix.total[i].low, ix.total[i].high)) }
                                        td { (ix.excluded[i]) }
                                    }
                                }
                            }
                        }
                        @for f in figures.iter().filter(|f| f.group == "sobol" && f.title.contains(&format!("{} critical speed, situation {}", r.analysis.as_str(), r.situation))) {
                            (figure(f))
                        }
                        @if let Some(pair) = crate::sensitivity::strongest_pair(ix) {
                            @if let Some(share) = pair.share {
                                p {
                                    "The strongest pair: factors " (pair.factors[0] + 1) " (" (d.factors[pair.factors[0]].label) ") and "
                                    (pair.factors[1] + 1) " (" (d.factors[pair.factors[1]].label) "), "
                                    (format!("{:.3}", share.value)) " [" (format!("{:.3}", share.low)) ", " (format!("{:.3}", share.high)) "]"
                                    " of the variance in the terms that hold both (Liu & Owen 2006's superset importance, "
                                    "from the same runs: (1/N) Σ (f(A) − f(AB_i))(f(A) − f(AB_k)) / V(Y)), on " (pair.rows) " base rows. "
                                    "Its plot: the mean speed over five bins of the first factor, one line per half of the second; "
                                    "lines that are not parallel are the interaction."
                                }
                            }
                        }
                        @if let Some(b) = beside {
                            (ranking_beside(results, r.analysis, &r.situation, ix, b))
                        }
                        @for f in figures.iter().filter(|f| f.group == "sobol-pair" && f.title.ends_with(&format!("{} critical speed, situation {}", r.analysis.as_str(), r.situation))) {
                            (figure(f))
                        }
                    }
                }
            }
        }
    }
}

/// The first screen's line on interaction: the largest interaction share over the responses.
pub(super) fn sobol_lead(results: &Results) -> Markup {
    let shares: Vec<(String, f64)> = crate::sensitivity::sobol_responses(results)
        .into_iter()
        .filter_map(|r| {
            r.indices.ok().map(|ix| {
                (
                    format!("{} {}", r.analysis.as_str(), r.situation),
                    ix.interaction.value,
                )
            })
        })
        .collect();
    html! {
        @if !shares.is_empty() {
            p.lead #sobol-lead {
                "Interaction (1 − Σ S_i, Sobol' indices): "
                (shares.iter().map(|(n, v)| format!("{n} {:.0} %", (100.0 * v).round() + 0.0)).collect::<Vec<_>>().join(", "))
                " of the variance; "
                a href="#sobol" { "the indices" } "."
            }
        }
    }
}

/// The total indices' ranking beside the range ranking of an orthogonal-array study of the
/// same factors (`hunting report --beside`).
fn ranking_beside(
    results: &Results,
    analysis: hunting_results::Analysis,
    situation: &str,
    ix: &hunting_sensitivity::SobolIndices,
    beside: &crate::Beside,
) -> Markup {
    let d = &results.design;
    let other = &beside.results.design;
    html! {
        @match crate::sensitivity::ranking_beside(results, analysis, situation, ix, beside) {
            Err(e) => p.note.beside { "No ranking beside: " (e) "." },
            Ok((rows, rho)) => {
                p.beside {
                    "Beside the " (other.array.name) " study " code { (other.name) } " (its own levels of the same parameters): "
                    "the factors both vary, ranked by S_Ti here and by the range R there. "
                    @match rho {
                        Some(rho) => { "Spearman's ρ of the two rankings: " (format!("{rho:.2}")) "." }
                        None => { "The range ranking is incomplete, so no ρ." }
                    }
                    " The range analysis assumes the factors act one by one; S_Ti counts every interaction a factor takes part in, so where the ranks differ the interactions decide."
                }
                table.beside {
                    thead { tr { th.l { "Factor" } th { "S_Ti" } th { "rank" } th { "range R (km/h), " (other.name) } th { "rank" } } }
                    tbody {
                        @for row in &rows {
                            tr {
                                td.l { (row.factor + 1) " " (d.factors[row.factor].label) }
                                td { (format!("{:.3}", row.total)) }
                                td { (row.total_rank) }
                                td { (row.range.map_or("–".to_string(), |v| format!("{v:.1}"))) }
                                td { (row.range_rank.map_or("–".to_string(), |v| v.to_string())) }
                            }
                        }
                    }
                }
            }
        }
    }
}
