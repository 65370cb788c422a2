//! The analyses' detail sections: range analysis, level means, the S/N ratio and the ranking
//! of the factors across situations.

use maud::{Markup, html};

use super::charts::figure;
use super::fmt_opt;
use crate::analysis::{Analysis, ResponseAnalysis};
use crate::figures::Figure;
use crate::results::Results;

fn rank(r: Option<usize>) -> String {
    r.map_or("—".into(), |k| k.to_string())
}

pub(super) fn balance_note(r: &ResponseAnalysis) -> Markup {
    let c = r.counts;
    html! {
        @if !r.balanced {
            p.note {
                (r.analysis) " " (r.situation) ": " (c.excluded()) " of " (c.planned)
                " runs have no critical speed (" (c.stable_to_limit) " stable to the limit, "
                (c.failed) " failed, " (c.missing) " missing) and are excluded; the level means below are "
                strong { "not balanced" }
                " (each level's n is shown), so they mix in other factors' effects."
            }
        }
    }
}

fn figures_of<'a>(figures: &'a [Figure], group: &str) -> impl Iterator<Item = &'a Figure> {
    figures.iter().filter(move |f| f.group == group)
}

pub(super) fn range_section(results: &Results, analysis: &Analysis, figures: &[Figure]) -> Markup {
    let d = &results.design;
    html! {
        section #range {
            h2 { "Range analysis" }
            p { "Range R = max − min of a factor's level means (the seed's Figs. 5 and 10); rank 1 = largest R. A range is “—” when a level has no run with a number." }
            @if !analysis.orthogonal {
                p.note { "The design is not an orthogonal array: level means mix the factors' effects." }
            }
            @for a in d.critical_speed_analyses() {
                h3 { (a) " critical speed" }
                table {
                    tr {
                        th.l { "Factor" }
                        @for s in &d.situations { th { "R " (s.name) " (km/h)" } th { "rank " (s.name) } }
                    }
                    @for (fi, f) in d.factors.iter().enumerate() {
                        tr {
                            td.l { (fi + 1) " " (f.label) }
                            @for s in &d.situations {
                                @let r = analysis.response(a.as_str(), &s.name).map(|r| &r.factors[fi]);
                                td { (fmt_opt(r.and_then(|r| r.range), 1)) }
                                td { (rank(r.and_then(|r| r.rank))) }
                            }
                        }
                    }
                }
                @for s in &d.situations {
                    @if let Some(r) = analysis.response(a.as_str(), &s.name) { (balance_note(r)) }
                }
                @for f in figures_of(figures, &format!("range-{a}")) { (figure(f)) }
            }
        }
    }
}

pub(super) fn level_means_section(
    results: &Results,
    analysis: &Analysis,
    figures: &[Figure],
) -> Markup {
    let d = &results.design;
    let max_levels = d.factors.iter().map(|f| f.levels.len()).max().unwrap_or(0);
    html! {
        section #level-means {
            h2 { "Level means" }
            p { "Average critical speed over the runs at each level of a factor (the seed's Figs. 6–8 and 11–13), km/h, with the number of runs n that have a number (of the planned runs)." }
            @for a in d.critical_speed_analyses() {
                h3 { (a) " critical speed" }
                table {
                    tr {
                        th.l { "Factor" } th { "Situation" }
                        @for l in 1..=max_levels { th { "Level " (l) } }
                    }
                    @for (fi, f) in d.factors.iter().enumerate() {
                        @for s in &d.situations {
                            @if let Some(r) = analysis.response(a.as_str(), &s.name) {
                                tr {
                                    td.l { (fi + 1) " " (f.label) }
                                    td { (s.name) }
                                    @for m in &r.factors[fi].means {
                                        td {
                                            (fmt_opt(m.mean, 1))
                                            @if m.n != m.n_planned { " " small { "(n=" (m.n) "/" (m.n_planned) ")" } }
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
                @for f in figures_of(figures, &format!("level-means-{a}")) { (figure(f)) }
            }
        }
    }
}

pub(super) fn signal_noise_section(results: &Results, analysis: &Analysis) -> Markup {
    let d = &results.design;
    let names: Vec<&str> = d.situations.iter().map(|s| s.name.as_str()).collect();
    let max_levels = d.factors.iter().map(|f| f.levels.len()).max().unwrap_or(0);
    html! {
        section #signal-noise {
            h2 { "Signal-to-noise ratio" }
            p {
                "Larger-is-better S/N of each case over the situations " (names.join(", "))
                " (the wind as noise factor): η = −10 log10((1/k) Σ 1/y²) in dB (Phadke 1989). A case lacking a number in any situation has no η. The level with the largest mean η is the most robust to the wind."
            }
            @for r in &analysis.signal_noise {
                h3 { (r.analysis) " critical speed" }
                (balance_note(r))
                table {
                    tr {
                        th.l { "Factor" }
                        @for l in 1..=max_levels { th { "Level " (l) " (dB)" } }
                        th { "Range (dB)" } th { "rank" } th { "best level" }
                    }
                    @for (fi, fe) in r.factors.iter().enumerate() {
                        tr {
                            td.l { (fi + 1) " " (d.factors[fi].label) }
                            @for m in &fe.means { td { (fmt_opt(m.mean, 2)) } }
                            td { (fmt_opt(fe.range, 2)) }
                            td { (rank(fe.rank)) }
                            td { (rank(fe.best_level)) }
                        }
                    }
                }
            }
        }
    }
}

pub(super) fn ranking_section(results: &Results, analysis: &Analysis) -> Markup {
    let d = &results.design;
    html! {
        section #ranking {
            h2 { "Ranking across situations" }
            p { "Rank of each factor by range in each situation (1 = most influential): how the wind changes which suspension parameter dominates. Spearman's ρ compares two situations' rankings (1: identical, −1: reversed)." }
            @for rc in &analysis.rankings {
                h3 { (rc.analysis) " critical speed" }
                table {
                    tr { th.l { "Factor" } @for s in &rc.situations { th { (s) } } }
                    @for (fi, ranks) in rc.ranks.iter().enumerate() {
                        tr {
                            td.l { (fi + 1) " " (d.factors[fi].label) }
                            @for r in ranks { td { (rank(*r)) } }
                        }
                    }
                }
                ul {
                    @for (a, b, rho) in &rc.spearman { li { "ρ(" (a) ", " (b) ") = " (fmt_opt(*rho, 3)) } }
                }
                p {
                    "Most influential factor — "
                    @for (si, s) in rc.situations.iter().enumerate() {
                        @if si > 0 { "; " }
                        (s) ": "
                        @match rc.ranks.iter().position(|r| r[si] == Some(1)) {
                            Some(f) => { "factor " (f + 1) " (" (d.factors[f].label) ")" }
                            None => "—",
                        }
                    }
                    "."
                }
            }
        }
    }
}
