//! The charts: one figure (PNG linking to its SVG, or why it was not drawn), the detail-chart
//! section, and the links to the data files.

use maud::{Markup, html};

use crate::figures::Figure;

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
