//! The ANOVA tables, with each factor's F, p-value and contribution.

use maud::{Markup, html};

use super::fmt_opt;
use crate::analysis::Analysis;
use crate::analysis::anova::{Anova, AnovaRow, POOL_BELOW_PERCENT};
use crate::results::Results;

/// A p-value as printed: three decimals, or two significant figures below 0.001.
pub(super) fn fmt_p(p: f64) -> String {
    if p >= 0.001 {
        format!("{p:.3}")
    } else {
        format!("{p:.1e}")
    }
}

/// The F and p cells of a row: "pooled", the values, or why they are not defined.
fn f_and_p(row: &AnovaRow, t: &Anova) -> (String, String) {
    if row.pooled {
        return ("pooled".into(), "pooled".into());
    }
    match (row.f, row.p) {
        (Some(f), Some(p)) => (format!("{f:.2}"), fmt_p(p)),
        (Some(f), None) => (format!("{f:.2}"), "not defined".into()),
        (None, _) if t.dof_error == 0 => (
            "not defined".into(),
            "not defined (no error degrees of freedom)".into(),
        ),
        (None, _) => ("not defined".into(), "not defined (zero error)".into()),
    }
}

pub(super) fn section(results: &Results, analysis: &Analysis) -> Markup {
    let d = &results.design;
    html! {
        section #anova {
            h2 { "Analysis of variance" }
            p {
                "SS_f = Σ n_l (ȳ_l − ȳ)², dof = levels − 1, MS = SS/dof, F = MS/MS_error, contribution = SS_f/SS_T; p = P(F(dof, dof_error) > F), from the F distribution (Montgomery §3.3.1). An L49(7^8) array is saturated (8 × 6 = 48 = N − 1 degrees of freedom), so the error comes from pooling: "
                strong {
                    "every factor contributing less than " (POOL_BELOW_PERCENT) " % is pooled into the error; if that leaves no error degrees of freedom, the factor with the smallest SS is pooled too"
                }
                " (after Ross 1988, §5.9). Pooled factors have no F. Because the pooled factors were chosen for being small, the p-values are optimistic. Only balanced responses (every run with a number) are analysed."
            }
            @for r in &analysis.responses {
                h3 { (r.analysis) " critical speed, situation " (r.situation) }
                @match &r.anova {
                    Err(why) => p.note { "ANOVA " (why.to_string()) "." },
                    Ok(t) => {
                        table {
                            tr {
                                th.l { "Source" } th { "SS ((km/h)²)" } th { "dof" } th { "MS" }
                                th { "F" } th { "p" } th { "contribution (%)" }
                            }
                            @for row in &t.rows {
                                @let (f, p) = f_and_p(row, t);
                                tr {
                                    td.l { (row.factor + 1) " " (d.factors[row.factor].label) }
                                    td { (format!("{:.1}", row.ss)) }
                                    td { (row.dof) }
                                    td { (format!("{:.1}", row.ms)) }
                                    td { (f) }
                                    td { (p) }
                                    td { (format!("{:.1}", row.contribution_percent)) }
                                }
                            }
                            tr {
                                td.l { "Residual (before pooling)" } td { (format!("{:.3}", t.ss_residual)) }
                                td { (t.dof_residual) } td {} td {} td {} td {}
                            }
                            tr {
                                td.l { "Error (pooled)" } td { (format!("{:.1}", t.ss_error)) }
                                td { (t.dof_error) } td { (fmt_opt(t.ms_error, 1)) } td {} td {} td {}
                            }
                            tr {
                                td.l { "Total" } td { (format!("{:.1}", t.ss_total)) }
                                td { (t.dof_total) } td {} td {} td {} td { "100" }
                            }
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_p_values_keep_two_significant_figures() {
        assert_eq!(fmt_p(0.0234), "0.023");
        assert_eq!(fmt_p(3.21e-9), "3.2e-9");
    }
}
