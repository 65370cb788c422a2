//! The on-track assessment section (issue 28, item 5): per case and situation, the verdict of
//! the EN 14363-type assessment on irregular track and the largest ratio of ΣY, the bogie-frame
//! acceleration and Y/Q to their limits, with the speed and place of the worst ΣY window. The
//! assessment answers a verdict, not a critical speed, so it takes no part in the level means,
//! range analysis or ANOVA.

use hunting_results::{Analysis, AssessmentOutcome, AssessmentRecord, JobRecord, Response};
use maud::{Markup, html};

use crate::results::Results;

/// The assessment record of one job, or what stands in its place.
enum Cell<'a> {
    Assessed(&'a AssessmentRecord),
    Other(Response),
}

fn cell<'a>(results: &'a Results, case: usize, situation: &str) -> Cell<'a> {
    let job: Option<&JobRecord> = results.job(case, situation, Analysis::Assessment);
    match job
        .filter(|j| j.response().status() == "ok")
        .and_then(|j| j.result.as_ref())
        .and_then(|r| r.as_assessment())
    {
        Some(a) => Cell::Assessed(a),
        None => Cell::Other(Response::of(job)),
    }
}

/// The sentence for the first screen: how many runs are stable, and the worst ΣY ratio.
pub(super) fn lead(results: &Results) -> Option<Markup> {
    let d = &results.design;
    if !d.analyses.contains(&Analysis::Assessment) {
        return None;
    }
    let mut assessed = Vec::new();
    let mut planned = 0;
    for c in &d.cases {
        for s in &d.situations {
            planned += 1;
            if let Cell::Assessed(a) = cell(results, c.case, &s.name) {
                assessed.push((c.case, s.name.as_str(), a));
            }
        }
    }
    let stable = assessed
        .iter()
        .filter(|(_, _, a)| a.outcome == AssessmentOutcome::Stable)
        .count();
    let worst = assessed
        .iter()
        .max_by(|x, y| x.2.max_sum_y_ratio.total_cmp(&y.2.max_sum_y_ratio));
    Some(html! {
        p.lead {
            "On-track assessment (EN 14363-type, " a href="#assessment" { "section" } "): "
            b { (stable) " of " (assessed.len()) } " assessed runs stable"
            @if assessed.len() < planned { " (" (planned - assessed.len()) " of " (planned) " not assessed: failed or missing)" }
            @if let Some((case, situation, a)) = worst {
                "; the largest ΣY ratio to its limit is " b { (format!("{:.2}", a.max_sum_y_ratio)) }
                " (case " (case) ", situation " (situation) ")."
            }
        }
    })
}

pub(super) fn section(results: &Results) -> Markup {
    let d = &results.design;
    if !d.analyses.contains(&Analysis::Assessment) {
        return html! {};
    }
    // The track and speeds of the first assessed run describe every run of the design (one
    // `solver.assessment` per design).
    let first = d.cases.iter().find_map(|c| {
        d.situations
            .iter()
            .find_map(|s| match cell(results, c.case, &s.name) {
                Cell::Assessed(a) => Some(a),
                Cell::Other(_) => None,
            })
    });
    html! {
        section #assessment {
            h2 { "On-track assessment" }
            p {
                "Each case's car over irregular track at the assessed speeds, in each situation's crosswind: the sliding rms (100 m windows, 10 m steps) of ΣY per wheelset and of the bogie-frame lateral acceleration, both band-passed at f0 ± 2 Hz, against (ΣY)rms,lim = (10 + 2Q0/3)/2 kN and (ÿ+)rms,lim = (12 − m+/5)/2 m/s² (EN 14363, see "
                code { "stability-assessment.md" } "); Y/Q on every wheel (2 m mean) for completeness. A ratio above 1 exceeds its limit; the verdict is “not stable” when ΣY or ÿ+ does, or the car derailed."
            }
            @if let Some(a) = first {
                p.sub {
                    "Track: " (a.track) ", " (format!("{:.2}", a.track_length_m * 1e-3)) " km; speeds: "
                    (a.runs.iter().map(|r| format!("{:.0}", r.speed_kmh)).collect::<Vec<_>>().join(", ")) " km/h."
                }
            }
            table {
                tr {
                    th rowspan="2" { "Case" }
                    @for s in &d.situations { th colspan="5" { (s.name) } }
                }
                tr {
                    @for _ in &d.situations {
                        th { "verdict" }
                        th title="largest ΣY rms over its limit, and at which speed and wheelset" { "ΣY" }
                        th title="largest bogie-frame acceleration rms over its limit" { "ÿ+" }
                        th title="largest 2 m mean Y/Q over its limit" { "Y/Q" }
                        th title="the ΣY ratio's speed (km/h) and wheelset" { "at" }
                    }
                }
                @for c in &d.cases {
                    tr {
                        td { (c.case) }
                        @for s in &d.situations {
                            @match cell(results, c.case, &s.name) {
                                Cell::Assessed(a) => {
                                    @let worst = a.runs.iter().max_by(|x, y| x.sum_y.ratio.total_cmp(&y.sum_y.ratio));
                                    td class=[(a.outcome == AssessmentOutcome::NotStable).then_some("failed")] {
                                        @match a.limit_speed_kmh {
                                            Some(v) => { "not stable at " (format!("{v:.0}")) }
                                            None => "stable",
                                        }
                                    }
                                    td { (format!("{:.2}", a.max_sum_y_ratio)) }
                                    td { (format!("{:.2}", a.max_frame_acceleration_ratio)) }
                                    td { (format!("{:.2}", a.max_y_over_q_ratio)) }
                                    td.l {
                                        @if let Some(w) = worst {
                                            (format!("{:.0}", w.speed_kmh)) " km/h, " (w.sum_y.at)
                                        }
                                    }
                                }
                                Cell::Other(r) => {
                                    @let tip = match &r { Response::Failed { error } => Some(error.clone()), _ => None };
                                    td class=[Some(r.status())] title=[tip] colspan="5" { (r.status()) }
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}
