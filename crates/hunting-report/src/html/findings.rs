//! The first screen: the findings (critical speeds per situation, the crosswind's effect,
//! the dominant factors and the best level combination) in compact tables.

use maud::{Markup, html};

use super::{factor_tag, fmt_opt, signed};
use crate::analysis::{Analysis, Counts, ResponseAnalysis};
use crate::findings::{
    CaseSpeed, Confirmation, DOMINANT_FACTORS, Dominant, Findings, SpeedSummary,
};
use crate::results::{Goal, Response, Results};

pub(super) fn section(
    results: &Results,
    analysis: &Analysis,
    findings: &Findings,
    figures: &[crate::figures::Figure],
) -> Markup {
    let d = &results.design;
    html! {
        section #findings {
            h2 { "Findings" }
            (lead(results, findings))
            (speed_table(results, findings))
            (aero_note(results))
            (cycle_safety_table(results))
            (left_out(findings))
            // The tables in a column, the main effects of the dominant factors beside them:
            // the first screen's one picture, no taller than the tables it pictures, so it
            // pushes none of them down (the browser test holds them on the first screen).
            div.beside {
                div {
                    (dominant_table(findings))
                    (best_table(results, analysis, findings))
                }
                @for f in figures.iter().filter(|f| f.group == "main-effects" && f.png.is_some()) {
                    div.side { (super::charts::figure(f)) }
                }
            }
            p.legend {
                "R: range of the level means, km/h (dB for S/N); † not balanced: runs without a number are left out, so the level means mix in other factors' effects (no ANOVA, no prediction). Best level: the level of each factor with the highest mean; predicted: ŷ = ȳ + Σ (ȳ_best − ȳ), to be confirmed by a run."
                br;
                @for (i, f) in d.factors.iter().enumerate() {
                    @if i > 0 { " · " }
                    strong { (factor_tag(i)) } " " (f.label)
                }
            }
            @if !findings.confirmations.is_empty()
                || !findings.signal_noise_confirmations.is_empty()
                || !findings.unconfirmed.is_empty()
            {
                (confirmation_table(results, findings))
            }
            (equilibrium_table(results))
        }
    }
}

/// Where the wind puts the car, per situation with a crosswind: from each job's recorded
/// equilibrium (at the speed its analysis linearised or adopted), the largest wheelset and
/// car-body offsets, the largest bogie unloading ΔQ/Q0 against EN 14067-6's 0.9 (from memory),
/// the jobs with a wheelset on a contact jump, and the wheel lifts.
fn equilibrium_table(results: &Results) -> Markup {
    struct Row {
        jobs: usize,
        wheelset_mm: f64,
        body_mm: f64,
        unloading: f64,
        on_jump: usize,
        lifts: usize,
    }
    let rows: Vec<(String, Row)> = results
        .design
        .situations
        .iter()
        .filter(|s| s.crosswind_ms.is_some())
        .map(|s| {
            let mut row = Row {
                jobs: 0,
                wheelset_mm: 0.0,
                body_mm: 0.0,
                unloading: f64::NEG_INFINITY,
                on_jump: 0,
                lifts: 0,
            };
            for ((_, name, _), rec) in &results.jobs {
                if *name != s.name {
                    continue;
                }
                let Some(result) = &rec.result else { continue };
                let (eq, lift) = match (result.as_linear(), result.as_nonlinear()) {
                    (Some(l), _) => (l.equilibrium.as_ref(), l.wheel_lift_kmh.is_some()),
                    (_, Some(n)) => (n.equilibrium.as_ref(), false),
                    _ => (None, false),
                };
                row.lifts += usize::from(lift);
                let Some(eq) = eq else { continue };
                row.jobs += 1;
                for w in &eq.wheelsets {
                    row.wheelset_mm = row.wheelset_mm.max(w.lateral_mm.abs());
                }
                row.body_mm = row.body_mm.max(eq.car_body_lateral_mm.abs());
                row.unloading = row.unloading.max(eq.max_bogie_unloading);
                row.on_jump += usize::from(eq.wheelsets.iter().any(|w| w.on_jump.is_some()));
            }
            (s.label.clone(), row)
        })
        .filter(|(_, r)| r.jobs > 0 || r.lifts > 0)
        .collect();
    html! {
        @if !rows.is_empty() {
            table #equilibrium {
                caption { "Where the wind puts the car: the equilibrium of each job at its analysis speed (largest over the situation's jobs)" }
                tr {
                    th.l { "situation" } th { "jobs" } th { "wheelset offset, mm" }
                    th { "car body offset, mm" } th { "bogie ΔQ/Q0 (limit " (hunting_results::UNLOADING_LIMIT) ", from memory)" }
                    th { "on a contact jump" } th { "wheel lift" }
                }
                @for (label, r) in &rows {
                    tr {
                        td.l { (label) } td { (r.jobs) }
                        td { (format!("{:.3}", r.wheelset_mm)) }
                        td { (format!("{:.1}", r.body_mm)) }
                        td { @if r.jobs > 0 { (format!("{:.3}", r.unloading)) } @else { "–" } }
                        td { (r.on_jump) } td { (r.lifts) }
                    }
                }
            }
        }
    }
}

/// The Taguchi confirmation run: for every response, the combinations predicted best and
/// worst, the prediction, what the run gave and the additive model's error.
fn confirmation_table(results: &Results, findings: &Findings) -> Markup {
    let d = &results.design;
    html! {
        table #confirmation {
            caption { "Confirmation runs: the additive model's predicted best and worst combinations, run" }
            tr {
                th.l { "Response" } th.l { "goal" }
                @for i in 0..d.factors.len() { th { (factor_tag(i)) } }
                th { "predicted" } th { "run" } th { "error" } th.l { "in the array" }
            }
            @for c in &findings.confirmations {
                tr {
                    th.l { (response_name(&c.analysis, &c.situation)) }
                    td.l { (c.goal.as_str()) }
                    @for l in &c.levels { td { (l) } }
                    td { (format!("{:.1}", c.predicted_kmh)) }
                    td { (c.computed.display()) }
                    td {
                        @match c.error_kmh() {
                            Some(e) => {
                                (signed(e, 1)) " " small {
                                    "km/h (" (signed(100.0 * e / c.predicted_kmh, 1)) " %)"
                                }
                            }
                            None => "—",
                        }
                    }
                    td.l {
                        @match c.tested_in_case { Some(k) => { "case " (k) }, None => small { "no" } }
                    }
                }
            }
            @for c in &findings.signal_noise_confirmations {
                tr {
                    th.l { (response_name(&c.analysis, "S/N")) }
                    td.l { (c.goal.as_str()) }
                    @for l in &c.levels { td { (l) } }
                    td { (format!("{:.2}", c.predicted_db)) " " small { "dB" } }
                    td {
                        @match c.computed_db() {
                            Some(v) => { (format!("{v:.2}")) " " small { "dB" } }
                            None => {
                                small { @for (i, r) in c.computed.iter().enumerate() { @if i > 0 { " / " } (r.display()) } }
                            }
                        }
                    }
                    td {
                        @match c.error_db() {
                            Some(e) => { (signed(e, 2)) " " small { "dB" } }
                            None => "—",
                        }
                    }
                    td.l {
                        @match c.tested_in_case { Some(k) => { "case " (k) }, None => small { "no" } }
                    }
                }
            }
            @for u in &findings.unconfirmed {
                tr {
                    th.l { (response_name(&u.analysis, &u.situation)) }
                    td.l.missing colspan=(d.factors.len() + 5) { "not predicted: " (u.reason) }
                }
            }
        }
        p.legend {
            "Error = run − prediction, km/h (dB for S/N: the run's η = −10 log10((1/k) Σ 1/y²) over its k situations). The additive main-effects model ŷ = ȳ + Σ (ȳ_level − ȳ) is exact when the factors act independently; the error is the interactions and curvature the array cannot separate (Ross 1988, §5.4). A run in the array repeats that case and gives its number again."
        }
    }
}

/// The one sentence a reader should take away: the lowest critical speed of each analysis,
/// over all situations.
fn lead(results: &Results, findings: &Findings) -> Markup {
    let d = &results.design;
    let lowest: Vec<(&str, &str, CaseSpeed)> = d
        .analyses
        .iter()
        .filter_map(|a| {
            findings
                .speeds
                .iter()
                .filter(|s| s.analysis == a.as_str())
                .filter_map(|s| {
                    s.lowest
                        .map(|l| (s.analysis.as_str(), s.situation.as_str(), l))
                })
                .reduce(|x, y| if y.2.speed_kmh < x.2.speed_kmh { y } else { x })
        })
        .collect();
    html! {
        @if !lowest.is_empty() {
            p.lead {
                "Lowest critical speed over all cases and situations: "
                @for (i, (a, s, l)) in lowest.iter().enumerate() {
                    @if i > 0 { "; " }
                    (a) " " strong { (format!("{:.1} km/h", l.speed_kmh)) }
                    " (case " (l.case) ", situation " (s) ")"
                }
                "."
                @let below = below_the_array(&lowest, findings);
                @if !below.is_empty() {
                    " Lower still, the confirmation run of the predicted worst combination: "
                    @for (i, (a, s, c)) in below.iter().enumerate() {
                        @if i > 0 { "; " }
                        (a) " " strong { (c.computed.display()) " km/h" } " (levels "
                        @for (k, l) in c.levels.iter().enumerate() { @if k > 0 { " " } (l) }
                        ", situation " (s) ")"
                    }
                    "."
                }
            }
        }
    }
}

/// Per analysis, the lowest confirmation run when it lies below the array's lowest case:
/// a combination no row of the array ran that hunts earlier than every one that did.
fn below_the_array<'a>(
    lowest: &[(&'a str, &'a str, CaseSpeed)],
    findings: &'a Findings,
) -> Vec<(&'a str, &'a str, &'a Confirmation)> {
    lowest
        .iter()
        .filter_map(|&(a, _, l)| {
            findings
                .confirmations
                .iter()
                .filter(|c| c.analysis == a && c.goal == Goal::Worst)
                .filter_map(|c| Some((c, c.computed.speed_kmh()?)))
                .filter(|&(_, v)| v < l.speed_kmh)
                .reduce(|x, y| if y.1 < x.1 { y } else { x })
                .map(|(c, _)| (a, c.situation.as_str(), c))
        })
        .collect()
}

fn situation_label(results: &Results, name: &str) -> String {
    match results.design.situations.iter().find(|s| s.name == name) {
        Some(s) => format!("{} · {}", s.name, s.label),
        None => name.to_string(),
    }
}

fn case_speed(c: Option<CaseSpeed>) -> Markup {
    html! {
        @match c {
            Some(c) => { (format!("{:.1}", c.speed_kmh)) " " small { "case " (c.case) } }
            None => "—",
        }
    }
}

fn speed_table(results: &Results, findings: &Findings) -> Markup {
    let d = &results.design;
    let reference = findings.reference.as_deref();
    html! {
        table #speeds {
            caption { "Critical speed per situation (km/h)" }
            tr {
                th.l rowspan="2" { "Situation" }
                @for a in d.critical_speed_analyses() { th colspan="4" { (a) } }
            }
            tr {
                @for _ in d.critical_speed_analyses() {
                    th title="mean over the cases with a critical speed" { "mean" }
                    th title="the lowest critical speed and its case" { "lowest (worst)" }
                    th title="the highest critical speed and its case" { "highest (best)" }
                    th title={ "change of the mean from the situation without wind, paired over the cases with a number in both" } {
                        @match reference { Some(r) => { "Δ mean vs " (r) }, None => "Δ mean vs no wind" }
                    }
                }
            }
            @for s in &d.situations {
                tr {
                    th.l { (situation_label(results, &s.name)) }
                    @for a in d.critical_speed_analyses() {
                        @match findings.speed(a.as_str(), &s.name) {
                            Some(sp) => (speed_cells(sp, reference)),
                            None => { td colspan="4" { "—" } }
                        }
                    }
                }
            }
        }
    }
}

fn speed_cells(sp: &SpeedSummary, reference: Option<&str>) -> Markup {
    let c = sp.counts;
    html! {
        td data-value=[sp.mean_kmh.map(|m| format!("{m:.1}"))] {
            (fmt_opt(sp.mean_kmh, 1))
            @if c.excluded() > 0 { " " small { "n=" (c.numeric) "/" (c.planned) } }
        }
        td { (case_speed(sp.lowest)) }
        td { (case_speed(sp.highest)) }
        td {
            @match (sp.wind_effect, reference == Some(sp.situation.as_str())) {
                (_, true) => small { "reference" },
                (Some(e), false) => {
                    (signed(e.delta_kmh, 1)) " " small { "(" (signed(e.percent, 1)) " %)" }
                    @if e.pairs < c.planned { " " small { "n=" (e.pairs) } }
                }
                (None, false) => "—",
            }
        }
    }
}

/// Which runs the statistics leave out, and why.
fn left_out(findings: &Findings) -> Markup {
    let parts: Vec<String> = findings
        .speeds
        .iter()
        .filter(|s| s.counts.excluded() > 0)
        .map(|s| format!("{} {}: {}", s.analysis, s.situation, why(s.counts)))
        .collect();
    let total: usize = findings.speeds.iter().map(|s| s.counts.excluded()).sum();
    html! {
        @if total > 0 {
            p.note {
                (total) " of " (findings.speeds.iter().map(|s| s.counts.planned).sum::<usize>())
                " jobs have no critical speed and are left out of these statistics ("
                (parts.join("; ")) "). Stable to the search limit means the critical speed lies above it."
            }
        }
    }
}

fn why(c: Counts) -> String {
    let mut w = Vec::new();
    for (n, what) in [
        (c.stable_to_limit, "stable to the search limit"),
        (c.failed, "failed"),
        (c.missing, "missing"),
    ] {
        if n > 0 {
            w.push(format!("{n} {what}"));
        }
    }
    w.join(", ")
}

fn response_name(analysis: &str, situation: &str) -> String {
    format!("{analysis} {situation}")
}

fn dominant_table(findings: &Findings) -> Markup {
    html! {
        table #dominant {
            caption { "Dominant factors: range R · ANOVA contribution" }
            tr { th.l { "Response" } th { "1st" } th { "2nd" } th { "3rd" } }
            @for dm in &findings.dominant {
                tr {
                    th.l {
                        (response_name(&dm.analysis, &dm.situation))
                        @if !dm.balanced { sup title="not balanced" { "†" } }
                    }
                    (dominant_cells(dm))
                }
            }
        }
    }
}

fn dominant_cells(dm: &Dominant) -> Markup {
    html! {
        @for f in &dm.factors {
            td.l title=(format!("rank {}", f.rank)) {
                strong { (factor_tag(f.factor)) } " " (format!("{:.1}", f.range))
                @if let Some(c) = f.contribution_percent { " " small { "· " (format!("{c:.0}")) " %" } }
            }
        }
        @for _ in dm.factors.len()..DOMINANT_FACTORS { td { "—" } }
    }
}

fn best_table(results: &Results, analysis: &Analysis, findings: &Findings) -> Markup {
    let d = &results.design;
    let with_confirmation =
        !findings.confirmations.is_empty() || !findings.signal_noise_confirmations.is_empty();
    html! {
        table #best {
            caption { "Best level combination and the additive model's prediction" }
            tr {
                th.l { "Response" }
                @for i in 0..d.factors.len() { th { (factor_tag(i)) } }
                th { "predicted" } th.l { "run as" }
                @if with_confirmation { th.l { "confirmation" } }
            }
            @for r in analysis.responses.iter().chain(&analysis.signal_noise) {
                tr { (best_row(results, r, findings, with_confirmation)) }
            }
        }
    }
}

fn best_row(
    results: &Results,
    r: &ResponseAnalysis,
    findings: &Findings,
    with_confirmation: bool,
) -> Markup {
    let n_factors = results.design.factors.len();
    let confirmed = findings
        .confirmations
        .iter()
        .find(|c| c.goal == Goal::Best && c.analysis == r.analysis && c.situation == r.situation);
    let confirmed_sn = findings
        .signal_noise_confirmations
        .iter()
        .find(|c| c.goal == Goal::Best && c.analysis == r.analysis && r.situation == "S/N");
    html! {
        th.l { (response_name(&r.analysis, &r.situation)) }
        @match &r.best {
            Some(b) => {
                @for l in &b.levels { td { (l) } }
                td { (format!("{:.1}", b.predicted)) " " small { (r.unit) } }
                td.l { @match b.tested_in_case { Some(c) => { "case " (c) }, None => small { "not in the design" } } }
            }
            None => {
                td.l.missing colspan=(n_factors + 2) {
                    "not computed: " (r.counts.excluded()) " of " (r.counts.planned) " runs without a number"
                }
            }
        }
        @if with_confirmation {
            td.l {
                @match (confirmed, confirmed_sn) {
                    (Some(c), _) => (confirmation(c.predicted_kmh, &c.computed)),
                    (None, Some(c)) => {
                        @match (c.computed_db(), c.error_db()) {
                            (Some(v), Some(e)) => {
                                (format!("{v:.2}")) " " small {
                                    "dB (" (signed(e, 2)) " dB from " (format!("{:.2}", c.predicted_db)) ")"
                                }
                            }
                            _ => small { "no S/N: not every situation has a number" },
                        }
                    }
                    (None, None) => "—",
                }
            }
        }
    }
}

/// The confirmation of a predicted combination: the run's critical speed beside the additive
/// model's prediction (both km/h) and the difference, or why the run has no number.
pub fn confirmation(predicted_kmh: f64, computed: &Response) -> Markup {
    html! {
        @match computed.speed_kmh() {
            Some(v) => {
                (format!("{v:.1}")) " " small {
                    "(" (signed(v - predicted_kmh, 1)) " km/h, "
                    (signed(100.0 * (v - predicted_kmh) / predicted_kmh, 1)) " % from "
                    (format!("{predicted_kmh:.1}")) ")"
                }
            }
            None => { (computed.display()) " " small { "(predicted " (format!("{predicted_kmh:.1}")) ")" } }
        }
    }
}

/// The guiding forces of the stable cycles (issue 28), per situation over every case's
/// nonlinear job: the largest ΣY ratio to the EN 14363 limit and the lowest speed at which a
/// cycle exceeds it. Nothing when no record carries the cycles' safety.
fn cycle_safety_table(results: &Results) -> Markup {
    use hunting_results::{Analysis, JobResult};
    let d = &results.design;
    let rows: Vec<_> = d
        .situations
        .iter()
        .map(|s| {
            let mut cases = 0;
            let mut cycles = 0;
            let mut largest: Option<(f64, f64, usize)> = None;
            let mut lowest: Option<(f64, usize)> = None;
            for c in &d.cases {
                let Some(JobResult::Nonlinear(r)) = results
                    .job(c.case, &s.name, Analysis::Nonlinear)
                    .and_then(|j| j.result.as_ref())
                else {
                    continue;
                };
                let Some(cs) = &r.cycle_safety else { continue };
                cases += 1;
                cycles += cs.cycles;
                if let (Some(ratio), Some(v)) = (cs.max_sum_y_ratio, cs.max_sum_y_ratio_kmh)
                    && largest.is_none_or(|l| ratio > l.0)
                {
                    largest = Some((ratio, v, c.case));
                }
                if let Some(v) = cs.sum_y_exceeded_kmh
                    && lowest.is_none_or(|l| v < l.0)
                {
                    lowest = Some((v, c.case));
                }
            }
            (s, cases, cycles, largest, lowest)
        })
        .filter(|r| r.1 > 0)
        .collect();
    html! {
        @if !rows.is_empty() {
            table #cycle-safety {
                caption { "Do the hunting cycles matter? The guiding forces of every stable cycle found (EN 14363 ΣY, on perfect track)" }
                tr {
                    th.l { "Situation" } th { "cases" } th { "cycles" }
                    th { "largest ΣY / limit" } th.l { "at" }
                    th.l { "lowest speed at which a stable cycle exceeds the ΣY limit" }
                }
                @for (s, cases, cycles, largest, lowest) in &rows {
                    tr {
                        td.l { (s.name) " (" (s.label) ")" }
                        td { (cases) } td { (cycles) }
                        @match largest {
                            Some((ratio, v, case)) => {
                                td { (format!("{ratio:.3}")) }
                                td.l { (format!("{v:.1} km/h, case {case}")) }
                            }
                            None => { td { "–" } td.l { "" } }
                        }
                        td.l {
                            @match lowest {
                                Some((v, case)) => { (format!("{v:.1} km/h (case {case})")) }
                                None => { "none: every cycle found stays under the limit" }
                            }
                        }
                    }
                }
            }
        }
    }
}

/// The name under which the runner's `vehicle.json` lists the aerodynamic coefficient table.
const AERO_TABLE_ENTRY: &str = "aerodynamics.coefficient_table";

/// Where the crosswind situations' loads come from, beside the crosswind's effect: the
/// coefficient table's label as the run recorded it (the built-in one says it is illustrative,
/// not measured), so that no one reads the effect's decimals as more than that table.
fn aero_note(results: &Results) -> Markup {
    let windy = results
        .design
        .situations
        .iter()
        .any(|s| s.crosswind_ms.is_some());
    let label = results.vehicle.as_ref().and_then(|v| {
        v.iter().find(|p| p.name == AERO_TABLE_ENTRY).map(|p| {
            p.value
                .as_str()
                .map_or_else(|| p.value.to_string(), str::to_string)
        })
    });
    html! {
        @if windy {
            p.note #aero-table {
                "Crosswind loads: "
                @match &label {
                    Some(l) => { strong { (l) } }
                    None => { "the run did not record its aerodynamic coefficient table" }
                }
                ". The crosswind's effect on the critical speeds is only as good as these coefficients."
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn confirmation_shows_the_run_and_its_difference_from_the_prediction() {
        let m = confirmation(400.0, &Response::Critical { speed_kmh: 390.0 }).into_string();
        assert_eq!(
            m, "390.0 <small>(−10.0 km/h, −2.5 % from 400.0)</small>",
            "{m}"
        );
        let m = confirmation(400.0, &Response::Missing).into_string();
        assert!(m.starts_with("missing"), "{m}");
    }
}
