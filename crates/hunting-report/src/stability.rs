//! The stability chart (issue 29): every case's linear and nonlinear critical speed (and the
//! on-track assessment's limit speed, where the design runs it) against the equivalent conicity of its wheel/rail pair (EN 15302, at 3 mm amplitude, recorded by the
//! runner with each job), with the hunting mode of each case and the vehicle's approval.
//!
//! Vehicle engineers draw critical speed against conicity because the contact decides the
//! critical speed more than any suspension parameter, and the contact changes in service
//! (wear, rail inclination, gauge); `../shared/reference/stability-assessment.md`, "common
//! outputs" 2. The chart is drawn for a design whose cases span at least
//! [`MIN_DISTINCT_CONICITIES`] conicities; an L49 of suspension factors has one.

use hunting_results::{Analysis, JobResult, Response};

use crate::results::Results;

/// Distinct conicities (to [`CONICITY_RESOLUTION`]) a design needs for its stability chart:
/// three points are the fewest that show a trend rather than a difference.
pub const MIN_DISTINCT_CONICITIES: usize = 3;

/// Conicities closer than this are one contact condition on the chart (−): the third
/// decimal, the precision EN 15302 quotes a pair's conicity with.
pub const CONICITY_RESOLUTION: f64 = 5e-4;

/// One case's point on the chart.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartPoint {
    pub case: usize,
    pub analysis: Analysis,
    /// EN 15302 equivalent conicity at 3 mm, −.
    pub conicity: f64,
    /// The critical speed, km/h, or the search limit when stable to it (`above_limit`).
    pub speed_kmh: f64,
    /// Stable up to the search limit: the critical speed is above `speed_kmh`.
    pub above_limit: bool,
    /// A nonlinear job whose cross-check still disagreed after its descents
    /// (`NonlinearOutcome::Unresolved`): `speed_kmh` is the safe side of the disagreement.
    pub unresolved: bool,
    /// The hunting mode of the case's linear crossing (`car_body`, `bogie`), when known.
    pub mode: Option<String>,
    /// Frequency of the crossing mode (linear) or of the lowest stable cycle (nonlinear), Hz.
    pub frequency_hz: Option<f64>,
}

/// The chart's points of one situation, and what could not be drawn.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StabilityPoints {
    pub points: Vec<ChartPoint>,
    /// Jobs with no point: failed, missing, or without a recorded conicity.
    pub left_out: Vec<String>,
}

impl StabilityPoints {
    /// The distinct conicities among the points.
    pub fn distinct_conicities(&self) -> usize {
        let mut c: Vec<f64> = self.points.iter().map(|p| p.conicity).collect();
        c.sort_by(f64::total_cmp);
        c.dedup_by(|a, b| (*a - *b).abs() < CONICITY_RESOLUTION);
        c.len()
    }
}

/// The chart's points for one situation, every analysis of the design.
pub fn stability_points(results: &Results, situation: &str) -> StabilityPoints {
    let mut out = StabilityPoints::default();
    for c in &results.design.cases {
        let linear = results.job(c.case, situation, Analysis::Linear);
        let linear_record = linear.and_then(|j| match &j.result {
            Some(JobResult::Linear(r)) => Some(r),
            _ => None,
        });
        for &analysis in &results.design.analyses {
            let Some(job) = results.job(c.case, situation, analysis) else {
                out.left_out
                    .push(format!("case {} {}: not run", c.case, analysis.as_str()));
                continue;
            };
            let (conicity, frequency_hz) = match &job.result {
                Some(JobResult::Linear(r)) => (r.equivalent_conicity, r.frequency_hz),
                Some(JobResult::Nonlinear(r)) => (r.equivalent_conicity, r.frequency_hz),
                // The f0 of the lowest run that is not stable (else of the highest run).
                Some(JobResult::Assessment(r)) => (
                    r.equivalent_conicity,
                    r.runs
                        .iter()
                        .find(|run| !run.stable)
                        .or(r.runs.last())
                        .map(|run| run.f0_hz),
                ),
                None => (None, None),
            };
            let (speed_kmh, above_limit) = match job.response() {
                Response::Critical { speed_kmh } => (speed_kmh, false),
                Response::StableToLimit {
                    limit_kmh: Some(limit),
                } => (limit, true),
                Response::StableToLimit { limit_kmh: None } => {
                    out.left_out.push(format!(
                        "case {} {}: stable, with no search limit recorded",
                        c.case,
                        analysis.as_str()
                    ));
                    continue;
                }
                Response::Failed { error } => {
                    out.left_out.push(format!(
                        "case {} {}: failed ({error})",
                        c.case,
                        analysis.as_str()
                    ));
                    continue;
                }
                Response::Missing => {
                    out.left_out
                        .push(format!("case {} {}: not run", c.case, analysis.as_str()));
                    continue;
                }
            };
            let Some(conicity) = conicity.filter(|v| v.is_finite()) else {
                out.left_out.push(format!(
                    "case {} {}: no equivalent conicity recorded (a car without profile \
                     contact, or results older than the chart)",
                    c.case,
                    analysis.as_str()
                ));
                continue;
            };
            out.points.push(ChartPoint {
                case: c.case,
                analysis,
                conicity,
                speed_kmh,
                above_limit,
                unresolved: matches!(
                    &job.result,
                    Some(JobResult::Nonlinear(r))
                        if r.outcome == hunting_results::NonlinearOutcome::Unresolved
                ),
                mode: linear_record.and_then(|r| r.mode.clone()),
                frequency_hz,
            });
        }
    }
    out
}

/// A mode word as the chart's legend says it.
pub fn mode_label(mode: Option<&str>) -> &'static str {
    match mode {
        Some("car_body") => "car-body mode",
        Some("bogie") => "bogie mode",
        Some("wheelset") => "wheelset mode",
        _ => "mode not identified",
    }
}
