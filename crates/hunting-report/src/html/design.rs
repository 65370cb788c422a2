//! "What was run": the design, its situations and its factors with their levels.

use maud::{Markup, html};

use crate::results::Results;

pub(super) fn section(results: &Results) -> Markup {
    let d = &results.design;
    let max_levels = d.factors.iter().map(|f| f.levels.len()).max().unwrap_or(0);
    html! {
        section #run {
            h2 { "What was run" }
            p {
                "Design " code { (d.name) } " on the orthogonal array " (d.array.name) " ("
                (d.array.runs) " runs). The solver settings, the vehicle parameters and the run's metadata are in the "
                a href="#appendix" { "appendix" } "."
            }
            h3 { "Situations" }
            table {
                tr { th { "Situation" } th.l { "Description" } th { "Crosswind (m/s)" } }
                @for s in &d.situations {
                    tr {
                        td { (s.name) }
                        td.l { (s.label) }
                        td { @match s.crosswind_ms { None => "no aerodynamic load", Some(w) => (format!("{w:.1}")) } }
                    }
                }
            }
            h3 { "Factors and levels" }
            table {
                tr {
                    th { "Factor" } th.l { "Parameter" } th { "Unit" }
                    @for l in 1..=max_levels { th { "Level " (l) } }
                }
                @for (i, f) in d.factors.iter().enumerate() {
                    tr {
                        td { (i + 1) }
                        td.l { (f.label) br; small { code { (f.parameter) } } }
                        td { (f.unit) }
                        @for l in 0..max_levels {
                            td { @if let Some(v) = f.levels.get(l) { (v) } }
                        }
                    }
                }
            }
        }
    }
}
