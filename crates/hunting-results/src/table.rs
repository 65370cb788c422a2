//! The results table (`table.csv` / `table.parquet`, docs/results-format.md): one row per
//! case × situation in design order, with each factor's level and, per analysis, the critical
//! speed, outcome, method and status. The runner writes it at the end of a run and the report
//! beside its page; both build it here, from the job records, so the two files are the same.

use std::collections::BTreeMap;

use polars::prelude::*;

use crate::record::{Analysis, JobRecord, Response};

/// The shape of the table: what the design says, in its order.
#[derive(Debug, Clone, PartialEq)]
pub struct TableLayout {
    /// Factor names, in factor order (one level column each).
    pub factors: Vec<String>,
    /// (case number, 1-based levels in factor order), in case order.
    pub cases: Vec<(usize, Vec<usize>)>,
    /// Situation names, in order.
    pub situations: Vec<String>,
    /// The analyses the design runs.
    pub analyses: Vec<Analysis>,
}

/// Column name of the speed an analysis answers: the critical speed of the linear and
/// nonlinear analyses (`linear` → `linear_critical_speed_kmh`), the lowest speed assessed that
/// is not stable for the on-track assessment (`assessment_limit_speed_kmh`).
pub fn speed_column(analysis: Analysis) -> String {
    match analysis {
        Analysis::Linear | Analysis::Nonlinear => {
            format!("{}_critical_speed_kmh", analysis.as_str())
        }
        Analysis::Assessment => "assessment_limit_speed_kmh".to_owned(),
    }
}

/// The on-track assessment's largest ratios to their limits, in column order (the `_ratio`
/// columns of an assessment design's table).
pub const ASSESSMENT_RATIO_COLUMNS: [&str; 3] = [
    "assessment_max_sum_y_ratio",
    "assessment_max_frame_acceleration_ratio",
    "assessment_max_y_over_q_ratio",
];

/// Builds the table from the records (the latest per (case, situation, analysis) counts;
/// records not in the layout are left out; a job without a record is `missing`).
pub fn results_table<'a>(
    layout: &TableLayout,
    records: impl IntoIterator<Item = &'a JobRecord>,
) -> PolarsResult<DataFrame> {
    let mut by_key: BTreeMap<(usize, &str, Analysis), &JobRecord> = BTreeMap::new();
    for r in records {
        by_key.insert((r.case, r.situation.as_str(), r.analysis), r);
    }
    let n_an = layout.analyses.len();
    let mut case = Vec::new();
    let mut situation = Vec::new();
    let mut levels: Vec<Vec<u32>> = vec![Vec::new(); layout.factors.len()];
    let mut speed: Vec<Vec<Option<f64>>> = vec![Vec::new(); n_an];
    let mut outcome: Vec<Vec<Option<&str>>> = vec![Vec::new(); n_an];
    let mut method: Vec<Vec<Option<&str>>> = vec![Vec::new(); n_an];
    let mut status: Vec<Vec<&str>> = vec![Vec::new(); n_an];
    // The nonlinear jobs' cycle safety (issue 28): the lowest speed at which a stable cycle
    // exceeds the ΣY limit, and the largest ΣY ratio of any cycle.
    let mut exceeded: Vec<Option<f64>> = Vec::new();
    let mut max_ratio: Vec<Option<f64>> = Vec::new();
    // The assessment jobs' largest ratios (ΣY, frame acceleration, Y/Q).
    let mut ratios: [Vec<Option<f64>>; 3] = Default::default();
    for (c, case_levels) in &layout.cases {
        for s in &layout.situations {
            case.push(*c as u32);
            situation.push(s.as_str());
            for (f, &l) in case_levels.iter().enumerate().take(layout.factors.len()) {
                levels[f].push(l as u32);
            }
            for (a, &analysis) in layout.analyses.iter().enumerate() {
                let record = by_key.get(&(*c, s.as_str(), analysis)).copied();
                let response = Response::of(record);
                speed[a].push(response.speed_kmh());
                // An assessment's own words (`stable`, `not_stable`) rather than the critical
                // speeds' (`critical`, `stable_to_limit`); a nonlinear job's own word too, so that
                // an `unresolved` one (its speed the safe side of a disagreement) is not
                // printed as `critical`.
                outcome[a].push(match analysis {
                    Analysis::Assessment | Analysis::Nonlinear => record
                        .filter(|_| response.status() == "ok")
                        .and_then(|r| r.result.as_ref())
                        .map(|r| r.outcome()),
                    Analysis::Linear => response.outcome(),
                });
                method[a].push(
                    record
                        .filter(|_| response.status() == "ok")
                        .and_then(|r| r.result.as_ref())
                        .and_then(|r| r.method()),
                );
                status[a].push(response.status());
                if analysis == Analysis::Nonlinear {
                    let safety =
                        record.filter(|_| response.status() == "ok").and_then(|r| {
                            match &r.result {
                                Some(crate::JobResult::Nonlinear(n)) => n.cycle_safety.as_ref(),
                                _ => None,
                            }
                        });
                    exceeded.push(safety.and_then(|s| s.sum_y_exceeded_kmh));
                    max_ratio.push(safety.and_then(|s| s.max_sum_y_ratio));
                }
                if analysis == Analysis::Assessment {
                    let assessed = record
                        .filter(|_| response.status() == "ok")
                        .and_then(|r| r.result.as_ref())
                        .and_then(|r| r.as_assessment());
                    ratios[0].push(assessed.map(|a| a.max_sum_y_ratio));
                    ratios[1].push(assessed.map(|a| a.max_frame_acceleration_ratio));
                    ratios[2].push(assessed.map(|a| a.max_y_over_q_ratio));
                }
            }
        }
    }
    let height = case.len();
    let mut columns = vec![
        Column::new("case".into(), case),
        Column::new("situation".into(), situation),
    ];
    for (f, l) in layout.factors.iter().zip(levels) {
        columns.push(Column::new(f.as_str().into(), l));
    }
    for (a, &analysis) in layout.analyses.iter().enumerate() {
        let prefix = analysis.as_str();
        columns.push(Column::new(
            speed_column(analysis).into(),
            std::mem::take(&mut speed[a]),
        ));
        columns.push(Column::new(
            format!("{prefix}_outcome").into(),
            std::mem::take(&mut outcome[a]),
        ));
        columns.push(Column::new(
            format!("{prefix}_method").into(),
            std::mem::take(&mut method[a]),
        ));
        columns.push(Column::new(
            format!("{prefix}_status").into(),
            std::mem::take(&mut status[a]),
        ));
        if analysis == Analysis::Nonlinear {
            columns.push(Column::new(
                "nonlinear_sum_y_exceeded_kmh".into(),
                std::mem::take(&mut exceeded),
            ));
            columns.push(Column::new(
                "nonlinear_max_sum_y_ratio".into(),
                std::mem::take(&mut max_ratio),
            ));
        }
        if analysis == Analysis::Assessment {
            for (name, values) in ASSESSMENT_RATIO_COLUMNS.iter().zip(&mut ratios) {
                columns.push(Column::new((*name).into(), std::mem::take(values)));
            }
        }
    }
    DataFrame::new(height, columns)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{JobResult, JobStatus, LinearRecord, NonlinearMethod, NonlinearRecord};

    #[test]
    fn the_latest_record_counts_and_a_job_without_one_is_missing() {
        let layout = TableLayout {
            factors: vec!["k".into()],
            cases: vec![(1, vec![1]), (2, vec![2])],
            situations: vec!["A".into()],
            analyses: Analysis::ALL.to_vec(),
        };
        let old = JobRecord::ok(
            "c1-A-linear",
            1,
            "A",
            Analysis::Linear,
            JobResult::Linear(LinearRecord::critical(300.0, 1600.0)),
        );
        let new = JobRecord::ok(
            "c1-A-linear",
            1,
            "A",
            Analysis::Linear,
            JobResult::Linear(LinearRecord::critical(310.0, 1600.0)),
        );
        let mut nonlinear = NonlinearRecord::critical(250.0, NonlinearMethod::Shooting);
        nonlinear.cycle_safety = Some(crate::CycleSafety {
            cycles: 3,
            failed: 0,
            sum_y_limit_kn: 25.6,
            sum_y_exceeded_kmh: Some(420.0),
            max_sum_y_ratio: Some(1.3),
            max_sum_y_ratio_kmh: Some(480.0),
            frame_exceeded_kmh: None,
            max_frame_ratio: Some(0.4),
        });
        let nl = JobRecord::ok(
            "c1-A-nonlinear",
            1,
            "A",
            Analysis::Nonlinear,
            JobResult::Nonlinear(nonlinear),
        );
        let mut failed = JobRecord::ok(
            "c2-A-linear",
            2,
            "A",
            Analysis::Linear,
            JobResult::Linear(LinearRecord::critical(1.0, 1600.0)),
        );
        failed.status = JobStatus::Failed;
        failed.result = None;
        let df = results_table(&layout, [&old, &new, &nl, &failed]).unwrap();
        assert_eq!(df.height(), 2);
        let speed = df
            .column("linear_critical_speed_kmh")
            .unwrap()
            .f64()
            .unwrap();
        assert_eq!(speed.get(0), Some(310.0));
        assert_eq!(speed.get(1), None);
        let st = df.column("linear_status").unwrap().str().unwrap();
        assert_eq!((st.get(0), st.get(1)), (Some("ok"), Some("failed")));
        let nst = df.column("nonlinear_status").unwrap().str().unwrap();
        assert_eq!(nst.get(1), Some("missing"));
        let m = df.column("nonlinear_method").unwrap().str().unwrap();
        assert_eq!(m.get(0), Some("shooting"));
        // The cycles' safety of an ok nonlinear job; nothing for a missing one.
        let ex = df
            .column("nonlinear_sum_y_exceeded_kmh")
            .unwrap()
            .f64()
            .unwrap();
        assert_eq!((ex.get(0), ex.get(1)), (Some(420.0), None));
        let ratio = df
            .column("nonlinear_max_sum_y_ratio")
            .unwrap()
            .f64()
            .unwrap();
        assert_eq!((ratio.get(0), ratio.get(1)), (Some(1.3), None));
        let outcome = df.column("nonlinear_outcome").unwrap().str().unwrap();
        assert_eq!((outcome.get(0), outcome.get(1)), (Some("critical"), None));
    }

    #[test]
    fn an_unresolved_nonlinear_job_says_so_with_its_safe_side_speed() {
        let layout = TableLayout {
            factors: vec!["k".into()],
            cases: vec![(1, vec![1])],
            situations: vec!["A".into()],
            analyses: vec![Analysis::Nonlinear],
        };
        let mut r = NonlinearRecord::critical(543.6, NonlinearMethod::PathFollowing);
        r.outcome = crate::NonlinearOutcome::Unresolved;
        let nl = JobRecord::ok(
            "c1-A-nonlinear",
            1,
            "A",
            Analysis::Nonlinear,
            JobResult::Nonlinear(r),
        );
        let df = results_table(&layout, [&nl]).unwrap();
        let outcome = df.column("nonlinear_outcome").unwrap().str().unwrap();
        assert_eq!(outcome.get(0), Some("unresolved"));
        let speed = df
            .column("nonlinear_critical_speed_kmh")
            .unwrap()
            .f64()
            .unwrap();
        assert_eq!(speed.get(0), Some(543.6));
    }
}
