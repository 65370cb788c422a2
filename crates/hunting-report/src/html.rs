//! The HTML report page, from maud templates (every interpolated value is HTML-escaped):
//! the findings first, then what was run, the run table, the analyses and the charts, and at
//! the end a folded appendix with the solver settings, the vehicle and the run metadata.
//! Plain HTML with inline CSS and relative links only, so it works offline.

mod analyses;
mod anova;
mod appendix;
mod assessment;
mod charts;
mod design;
mod findings;
mod runs;

pub use findings::confirmation;

use maud::{DOCTYPE, Markup, PreEscaped, html};

use crate::analysis::Analysis;
use crate::figures::Figure;
use crate::findings::Findings;
use crate::results::Results;

const CSS: &str = "body{font-family:'DejaVu Sans',Verdana,sans-serif;max-width:1200px;margin:.6em auto;padding:0 1em;color:#222;line-height:1.35}\
h1{font-size:1.45em;margin:.2em 0}h2{border-bottom:2px solid #ccc;padding-bottom:.15em;margin-top:1.6em}h3{margin-top:1.3em}\
#findings h2{margin-top:.5em}\
.sub{margin:.1em 0 .3em;color:#555;font-size:.9em}\
table{border-collapse:collapse;margin:.5em 0;font-size:.88em}th,td{border:1px solid #bbb;padding:.15em .45em;text-align:right}\
th{background:#eee}td.l,th.l{text-align:left}td.failed,td.missing{background:#fdd;color:#900}td.limit{background:#ffd}\
caption{text-align:left;font-weight:bold;padding:.1em 0;font-size:.95em}\
#findings table{font-size:.85em;margin:.3em 0}\
#findings small{color:#555}#findings td{white-space:nowrap}th[colspan]{text-align:center}\
.pair{display:flex;flex-wrap:wrap;gap:0 1.5em;align-items:flex-start}\
.beside{display:flex;gap:0 1.5em;align-items:flex-start}.beside>.side{flex:1 1 0;min-width:300px;max-width:640px}\
.beside figure{margin:.3em 0;display:block}.beside figure img{width:100%;height:auto}.beside figcaption{max-width:none}\
.lead{margin:.3em 0}\
.legend{font-size:.8em;color:#444;margin:.2em 0}\
.note{background:#fff6dd;border-left:4px solid #e0a000;padding:.3em .8em;margin:.4em 0}\
#findings .note{font-size:.85em}\
figure{display:inline-block;margin:.5em;vertical-align:top}figure img{width:560px;border:1px solid #ddd}\
figcaption{font-size:.85em;max-width:560px}pre{background:#f6f6f6;padding:.5em;overflow:auto;font-size:.85em}\
details{margin:.5em 0}summary{cursor:pointer;font-weight:bold}\
nav{font-size:.9em}nav a{margin-right:.9em}";

/// Records image load failures and script errors into the DOM, so that a headless browser
/// dump (the integration test) or a reader can see them.
const CHECK_SCRIPT: &str = "window.__errors=[];window.addEventListener('error',function(e){window.__errors.push(String(e.message||'resource error'))},true);\
window.addEventListener('load',function(){var imgs=Array.prototype.slice.call(document.images);\
var bad=imgs.filter(function(i){return !(i.complete&&i.naturalWidth>0)}).map(function(i){return i.getAttribute('src')});\
var s=document.getElementById('load-check');s.setAttribute('data-images-total',imgs.length);\
s.setAttribute('data-images-failed',bad.length);s.setAttribute('data-errors',window.__errors.length);\
s.textContent=bad.length||window.__errors.length?('Failed images: '+bad.join(', ')+'; errors: '+window.__errors.join('; ')):'';});";

/// Renders the whole page.
pub fn render(results: &Results, analysis: &Analysis, figures: &[Figure]) -> String {
    render_with(results, analysis, figures, None)
}

/// [`render`], with an orthogonal-array study beside a Sobol' design (its ranking goes next to
/// the indices).
pub fn render_with(
    results: &Results,
    analysis: &Analysis,
    figures: &[Figure],
    beside: Option<&crate::Beside>,
) -> String {
    let findings = Findings::new(results, analysis);
    page(results, analysis, &findings, figures, beside).into_string()
}

fn page(
    results: &Results,
    analysis: &Analysis,
    findings: &Findings,
    figures: &[Figure],
    beside: Option<&crate::Beside>,
) -> Markup {
    let d = &results.design;
    let title = if d.title.is_empty() {
        &d.name
    } else {
        &d.title
    };
    let situations: Vec<&str> = d.situations.iter().map(|s| s.name.as_str()).collect();
    let has_stability = figures.iter().any(|f| f.group == STABILITY_GROUP);
    // A design of on-track assessments only has no critical speed to analyse: its findings,
    // range analysis, level means, ANOVA, S/N and ranking are left out, not shown empty.
    let speeds = d.critical_speed_analyses().next().is_some();
    let has_sobol = d.sampling.as_ref().is_some_and(|s| s.method == "sobol");
    html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                title { "Hunting report: " (title) }
                style { (PreEscaped(CSS)) }
                script { (PreEscaped(CHECK_SCRIPT)) }
            }
            body {
                h1 { "Hunting stability report: " (title) }
                p.sub {
                    "Design " code { (d.name) } ", " (d.array.name) ", " (d.cases.len()) " cases × "
                    (d.situations.len()) " situations (" (situations.join(", ")) ") × "
                    (lead_analyses(d)) "."
                }
                div #load-check {}
                nav {
                    @for (id, name) in NAV {
                        @if speeds || !CRITICAL_SPEED_SECTIONS.contains(&id) { a href={ "#" (id) } { (name) } }
                    }
                    @if has_stability { a href="#stability" { "Stability chart" } }
                    @if d.analyses.contains(&hunting_results::Analysis::Assessment) { a href="#assessment" { "On-track assessment" } }
                    @if has_sobol { a href="#sobol" { "Sobol' indices" } }
                }
                (charts::sobol_lead(results))
                @if let Some(lead) = assessment::lead(results) { (lead) }
                @if speeds { (findings::section(results, analysis, findings, figures)) }
                (assessment::section(results))
                @if has_stability { (charts::stability_section(results, figures)) }
                @if has_sobol { (charts::sobol_section(results, figures, beside)) }
                (design::section(results))
                @if speeds { (runs::results_section(results)) }
                (runs::methods_section(results))
                @if speeds {
                    (analyses::range_section(results, analysis, figures))
                    (analyses::level_means_section(results, analysis, figures))
                    (anova::section(results, analysis))
                    (analyses::signal_noise_section(results, analysis))
                    (analyses::ranking_section(results, analysis))
                }
                (charts::section(figures))
                (charts::data_section())
                (appendix::section(results))
                p { small { "Generated by hunting-report " (env!("CARGO_PKG_VERSION")) " from " code { (d.name) } "." } }
            }
        }
    }
}

/// The figure group of the stability chart (`figures::stability_figures`).
pub(crate) const STABILITY_GROUP: &str = "stability-chart";

/// The sections about critical speeds (left out of a design of on-track assessments only).
const CRITICAL_SPEED_SECTIONS: [&str; 8] = [
    "findings",
    "results",
    "methods",
    "range",
    "level-means",
    "anova",
    "signal-noise",
    "ranking",
];

/// What the design answers, for the subtitle: `linear and nonlinear critical speed`, with
/// `on-track assessment` where it runs one.
fn lead_analyses(d: &hunting_results::ResolvedDesign) -> String {
    let speeds: Vec<&str> = d.critical_speed_analyses().map(|a| a.as_str()).collect();
    let mut parts = Vec::new();
    if !speeds.is_empty() {
        parts.push(format!("{} critical speed", speeds.join(" and ")));
    }
    if d.analyses.contains(&hunting_results::Analysis::Assessment) {
        parts.push("on-track assessment".to_owned());
    }
    parts.join(", ")
}

const NAV: [(&str, &str); 12] = [
    ("findings", "Findings"),
    ("run", "What was run"),
    ("results", "Results"),
    ("methods", "Nonlinear methods"),
    ("range", "Range analysis"),
    ("level-means", "Level means"),
    ("anova", "ANOVA"),
    ("signal-noise", "S/N"),
    ("ranking", "Ranking across situations"),
    ("charts", "Detail charts"),
    ("data", "Data"),
    ("appendix", "Appendix"),
];

/// A number with `prec` decimals, or "—".
fn fmt_opt(v: Option<f64>, prec: usize) -> String {
    v.map_or_else(|| "—".to_string(), |v| format!("{v:.prec$}"))
}

/// A signed number with a real minus sign, e.g. "−42.1" or "+3.0".
fn signed(v: f64, prec: usize) -> String {
    if v < 0.0 {
        format!("−{:.prec$}", -v)
    } else {
        format!("+{v:.prec$}")
    }
}

/// "F4", the short name of a factor (1-based) used in the compact tables.
fn factor_tag(factor: usize) -> String {
    format!("F{}", factor + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_numbers_use_a_real_minus() {
        assert_eq!(signed(-42.06, 1), "−42.1");
        assert_eq!(signed(3.0, 1), "+3.0");
    }
}
