//! The run table in the layout of the seed's Table 2, and how each nonlinear critical speed
//! was obtained (path following, refined by shooting).

use maud::{Markup, html};

use super::fmt_opt;
use crate::results::{JobStatus, Response, Results};

fn cell_class(r: &Response) -> Option<&'static str> {
    match r {
        Response::Critical { .. } => None,
        Response::StableToLimit { .. } => Some("limit"),
        Response::Failed { .. } => Some("failed"),
        Response::Missing => Some("missing"),
    }
}

pub(super) fn results_section(results: &Results) -> Markup {
    let d = &results.design;
    let mut problems = Vec::new();
    for c in &d.cases {
        for a in &d.analyses {
            for s in &d.situations {
                match results.response(c.case, &s.name, *a) {
                    Response::Failed { error } => {
                        problems.push(format!("case {} {} {}: failed: {error}", c.case, s.name, a))
                    }
                    Response::Missing => problems.push(format!(
                        "case {} {} {}: missing (no job record)",
                        c.case, s.name, a
                    )),
                    _ => {}
                }
            }
        }
    }
    html! {
        section #results {
            h2 { "Results" }
            p {
                "Critical speeds in km/h, in the layout of the seed's Table 2. “> N”: stable up to the search limit N km/h (no crossing found); such runs are excluded from every mean. “failed”/“missing”: no result (hover for the error)."
            }
            @if let Some(line) = results.partial_last_line {
                p.note {
                    "jobs.jsonl line " (line) " is an incomplete last record (the run was interrupted while writing it); it was skipped and its job counts as missing."
                }
            }
            table {
                tr {
                    th rowspan="2" { "Case" }
                    th colspan=(d.factors.len()) { "Factor levels" }
                    @for a in d.critical_speed_analyses() {
                        th colspan=(d.situations.len()) { (a) " critical speed (km/h)" }
                    }
                }
                tr {
                    @for i in 1..=d.factors.len() { th { (i) } }
                    @for _ in d.critical_speed_analyses() { @for s in &d.situations { th { (s.name) } } }
                }
                @for c in &d.cases {
                    tr {
                        td { (c.case) }
                        @for l in &c.levels { td { (l) } }
                        @for a in d.critical_speed_analyses() {
                            @for s in &d.situations {
                                @let r = results.response(c.case, &s.name, a);
                                @let tip = match &r { Response::Failed { error } => Some(error.clone()), _ => None };
                                td class=[cell_class(&r)] title=[tip] { (r.display()) }
                            }
                        }
                    }
                }
            }
            @if problems.is_empty() {
                p { "Every job finished." }
            } @else {
                h3 { "Failed and missing runs (" (problems.len()) ")" }
                ul { @for p in &problems { li { (p) } } }
            }
        }
    }
}

/// One situation's row of the methods table.
#[derive(Default)]
struct MethodCounts {
    with_speed: usize,
    path: usize,
    trend: usize,
    shot: usize,
    failed: usize,
    /// Jobs whose first cross-check disagreed, that went lower (issue 33), that stayed unresolved.
    disagreed: usize,
    descended: usize,
    unresolved: usize,
    /// Shooting − path following, km/h.
    deltas: Vec<f64>,
}

/// How each nonlinear critical speed was obtained: path following alone, or refined by
/// shooting (and by how much), per situation; shooting failures listed.
pub(super) fn methods_section(results: &Results) -> Markup {
    let d = &results.design;
    if !d.analyses.contains(&hunting_results::Analysis::Nonlinear) {
        return html! {};
    }
    let mut failures = Vec::new();
    let mut unresolved = Vec::new();
    let mut rows = Vec::new();
    for s in &d.situations {
        let mut m = MethodCounts::default();
        for c in &d.cases {
            let Some(job) = results.job(c.case, &s.name, hunting_results::Analysis::Nonlinear)
            else {
                continue;
            };
            let Some(r) = job
                .result
                .as_ref()
                .filter(|_| job.status == JobStatus::Ok)
                .and_then(|r| r.as_nonlinear())
            else {
                continue;
            };
            let Some(v) = r.critical_speed_kmh else {
                continue;
            };
            m.with_speed += 1;
            if r.decided_by_trend == Some(true) {
                m.trend += 1;
            }
            match r.method.map(|m| m.as_str()) {
                Some("shooting") => {
                    m.shot += 1;
                    if let Some(p) = r.path_following_kmh {
                        m.deltas.push(v - p);
                    }
                }
                _ => m.path += 1,
            }
            if let Some(e) = &r.shooting_error {
                m.failed += 1;
                failures.push(format!("case {}, situation {}: {e}", c.case, s.name));
            }
            if r.cross_check.as_ref().is_some_and(|c| !c.agrees) {
                m.disagreed += 1;
            }
            if !r.descents.is_empty() {
                m.descended += 1;
            }
            if r.outcome == hunting_results::NonlinearOutcome::Unresolved {
                m.unresolved += 1;
                let [cycle, fold] = r.unresolved_kmh.unwrap_or([None, None]);
                let fold = fold.unwrap_or(f64::NAN);
                unresolved.push(match cycle {
                    Some(cycle) => format!(
                        "case {}, situation {}: fold {fold:.1} km/h, yet a cross-check run kept \
                         its cycle at {cycle:.1} km/h; {v:.1} km/h reported",
                        c.case, s.name
                    ),
                    None => format!(
                        "case {}, situation {}: fold {fold:.1} km/h, yet the cross-check run \
                         above it decayed; {v:.1} km/h (the fold, the lower speed) reported",
                        c.case, s.name
                    ),
                });
            }
        }
        rows.push((s.name.as_str(), m));
    }
    html! {
        section #methods {
            h2 { "Nonlinear methods" }
            p {
                "Each nonlinear critical speed comes from path following by time integration (the seed's §5). Where a run at the bracket ended undecided at the time limit and the amplitude trend decided it (“by trend”: the fold lies close to the Hopf point and transients outlast the simulation), the fold is refined by shooting and pseudo-arclength continuation of the periodic orbits, which does not depend on transients; the shooting fold is then the reported speed. Δ = shooting − path following."
            }
            table {
                tr {
                    th { "Situation" } th { "Jobs with a speed" } th { "Path following" } th { "By trend" }
                    th { "Refined by shooting" } th { "Shooting failed" } th { "Δ mean" } th { "Δ min" } th { "Δ max" }
                    th { "Cross-check disagreed" } th { "Went lower" } th { "Unresolved" }
                }
                @for (s, m) in &rows {
                    @let n = m.deltas.len();
                    tr {
                        td { (s) } td { (m.with_speed) } td { (m.path) } td { (m.trend) } td { (m.shot) } td { (m.failed) }
                        td { (fmt_opt((n > 0).then(|| m.deltas.iter().sum::<f64>() / n as f64), 2)) }
                        td { (fmt_opt(m.deltas.iter().copied().reduce(f64::min), 2)) }
                        td { (fmt_opt(m.deltas.iter().copied().reduce(f64::max), 2)) }
                        td { (m.disagreed) } td { (m.descended) } td { (m.unresolved) }
                    }
                }
            }
            p {
                "The cross-check runs 2 km/h either side of each answer from the cycle at its fold: above it the cycle must be kept, below it the motion must decay. Where the run below kept its cycle, the analysis went lower (path following down from that cycle, shooting where by trend, and the check again). An answer that still disagrees is “unresolved”: the lower of the two speeds is reported."
            }
            @if !unresolved.is_empty() {
                h3 .warning { "Unresolved answers (" (unresolved.len()) ")" }
                ul { @for u in &unresolved { li { (u) } } }
            }
            @if !failures.is_empty() {
                h3 { "Shooting failures (" (failures.len()) "): path following stands" }
                ul { @for f in &failures { li { (f) } } }
            }
        }
    }
}
