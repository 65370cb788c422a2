//! The folded appendix at the end of the page: the run's metadata (manifest), the solver
//! settings as JSON and the vehicle parameters.

use maud::{Markup, html};

use crate::results::Results;

pub(super) fn section(results: &Results) -> Markup {
    let d = &results.design;
    let threads = results.manifest.as_ref().map(|m| m.threads).or(d.threads);
    let solver = serde_json::to_string_pretty(&d.solver).unwrap_or_default();
    let n = |v: Option<usize>| v.map_or("—".to_string(), |v| v.to_string());
    html! {
        section #appendix {
            h2 { "Appendix" }
            details #run-metadata {
                summary { "Run metadata" }
                table {
                    tr { th.l { "Design" } td.l { (d.name) } }
                    tr { th.l { "Threads" } td.l { (n(threads)) } }
                    @match &results.manifest {
                        Some(m) => {
                            tr { th.l { "Program version" } td.l { (m.program_version()) } }
                            tr { th.l { "Results format" } td.l { (m.format_version) } }
                            tr { th.l { "Start" } td.l { (m.started_at) } }
                            tr { th.l { "End" } td.l { (m.finished_at) } }
                            tr { th.l { "Run time" } td.l { (run_time(Some(&m.started_at), Some(&m.finished_at))) } }
                            tr {
                                th.l { "Jobs total / ok / failed / skipped" }
                                td.l { (m.jobs.total) " / " (m.jobs.ok) " / " (m.jobs.failed) " / " (m.jobs.skipped) }
                            }
                        }
                        None => {
                            tr {
                                th.l { "Manifest" }
                                td.l.failed { "manifest.json absent: the run has not finished (or was interrupted)" }
                            }
                        }
                    }
                }
            }
            details #solver-settings {
                summary { "Solver settings" }
                pre { (solver) }
            }
            details #vehicle {
                summary { "Vehicle parameters" }
                @match &results.vehicle {
                    Some(v) => {
                        table {
                            tr { th.l { "Parameter" } th { "Value" } th { "Unit" } th.l { "Source" } }
                            @for p in v {
                                tr {
                                    td.l { (p.name) }
                                    td {
                                        @match &p.value {
                                            serde_json::Value::String(s) => (s),
                                            other => (other.to_string()),
                                        }
                                    }
                                    td { (p.unit) }
                                    td.l { (p.source) }
                                }
                            }
                        }
                    }
                    None => p.note { "The results directory has no " code { "vehicle.json" } "; the vehicle parameters are not listed." },
                }
            }
        }
    }
}

/// Run time from RFC 3339 start and end, e.g. "1 h 02 min 03 s".
fn run_time(start: Option<&str>, end: Option<&str>) -> String {
    let (Some(s), Some(e)) = (start, end) else {
        return "—".into();
    };
    match (
        chrono::DateTime::parse_from_rfc3339(s),
        chrono::DateTime::parse_from_rfc3339(e),
    ) {
        (Ok(s), Ok(e)) => {
            let secs = (e - s).num_milliseconds() as f64 / 1000.0;
            let whole = secs.floor() as i64;
            format!(
                "{} h {:02} min {:02} s ({secs:.1} s)",
                whole / 3600,
                (whole / 60) % 60,
                whole % 60
            )
        }
        _ => "— (start or end time is not RFC 3339)".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_time_of_rfc3339_times() {
        let t = run_time(Some("2026-01-01T10:00:00Z"), Some("2026-01-01T11:02:03Z"));
        assert!(t.starts_with("1 h 02 min 03 s"), "{t}");
        assert!(run_time(Some("yesterday"), Some("2026-01-01T11:02:03Z")).contains("not RFC 3339"));
    }
}
