//! Planning the Taguchi confirmation run from a finished array (`hunting_results::confirm`):
//! for every analysis × situation whose runs all have a critical speed, the combination the
//! additive model predicts best and the one it predicts worst, each to be solved as a chain of
//! the design's analyses in that situation (linear, then nonlinear from the linear result, as
//! for the array's cases); and for each analysis's larger-is-better S/N over the situations
//! (the robust design's response), its best and worst combination, run in every situation.

use std::collections::{BTreeMap, BTreeSet};

use hunting_results::{
    CONFIRM_CASE, ConfirmPlan, ConfirmSkipped, ConfirmTarget, Goal, JobRecord, Prediction,
    SIGNAL_NOISE, SignalNoiseTarget, additive_prediction, confirm_job_id, larger_is_better,
    level_means,
};

use crate::design::Design;
use crate::job::{Chain, plan};

/// One run of a response: its levels and its critical speed, if it has one.
type Run = (Vec<usize>, Option<f64>);

/// Plans the confirmation from the array's records (`records` by job id, as a run returns
/// them). A response with a run lacking a critical speed (stable to the search limit, failed,
/// missing) gets no prediction: its level means would not be balanced (the report says the
/// same), and the plan says so in `skipped`.
pub fn plan_confirmation(design: &Design, records: &BTreeMap<String, JobRecord>) -> ConfirmPlan {
    if !design.scheme.has_level_means() {
        // A `sobol` or `lhs` sample (validation refuses `"confirm": true` for one; this is
        // `hunting run --confirm`): every response is skipped, saying why.
        let reason = format!(
            "{} has no level means: the additive model needs an orthogonal array or a full factorial",
            design.scheme
        );
        let skipped = design
            .analyses
            .iter()
            .flat_map(|&analysis| {
                design
                    .situations
                    .iter()
                    .map(|s| s.name.clone())
                    .chain([SIGNAL_NOISE.to_string()])
                    .map(move |situation| (analysis, situation))
            })
            .map(|(analysis, situation)| ConfirmSkipped {
                analysis,
                situation,
                reason: reason.clone(),
            })
            .collect();
        return ConfirmPlan::new(&design.name, Vec::new(), skipped);
    }
    // (analysis, situation) → per case (levels, y).
    let mut responses: BTreeMap<(usize, usize), Vec<Run>> = BTreeMap::new();
    for chain in plan(design) {
        for job in chain.jobs {
            let a = design
                .analyses
                .iter()
                .position(|&a| a == job.input.analysis);
            let s = design
                .situations
                .iter()
                .position(|s| s.name == job.input.situation.name);
            let (Some(a), Some(s)) = (a, s) else { continue };
            // The on-track assessment answers a verdict, not a speed to predict.
            if !job.input.analysis.is_critical_speed() {
                continue;
            }
            let y = records
                .get(&job.input.job_id)
                .and_then(|r| r.response().speed_kmh());
            responses
                .entry((a, s))
                .or_default()
                .push((job.input.levels, y));
        }
    }
    let n_levels: Vec<usize> = design.factors.iter().map(|f| f.levels.len()).collect();
    let tested_in_case = |levels: &[usize]| {
        design
            .cases
            .iter()
            .find(|c| c.levels == levels)
            .map(|c| c.case)
    };
    let mut targets = Vec::new();
    let mut skipped: Vec<ConfirmSkipped> = design
        .analyses
        .iter()
        .filter(|a| !a.is_critical_speed())
        .flat_map(|&analysis| {
            design.situations.iter().map(move |s| ConfirmSkipped {
                analysis,
                situation: s.name.clone(),
                reason: "the on-track assessment answers a verdict and its ratios to the \
                         limits, not a critical speed the additive model could predict"
                    .to_owned(),
            })
        })
        .collect();
    for ((a, s), runs) in &responses {
        let analysis = design.analyses[*a];
        let situation = design.situations[*s].name.clone();
        match predictions(runs, &n_levels, "runs have no critical speed") {
            Err(reason) => skipped.push(ConfirmSkipped {
                analysis,
                situation,
                reason,
            }),
            Ok((grand_mean_kmh, predicted)) => {
                for (goal, p) in predicted {
                    targets.push(ConfirmTarget {
                        analysis,
                        situation: situation.clone(),
                        goal,
                        job_id: confirm_job_id(&p.levels, &situation, analysis),
                        tested_in_case: tested_in_case(&p.levels),
                        levels: p.levels,
                        predicted_kmh: p.predicted,
                        grand_mean_kmh,
                    });
                }
            }
        }
    }
    // The S/N of each analysis over the situations: η per case from its runs in every
    // situation (the runs of one analysis are in case order in each situation).
    let mut signal_noise = Vec::new();
    for (a, &analysis) in design.analyses.iter().enumerate() {
        let per_situation: Vec<&Vec<Run>> = (0..design.situations.len())
            .filter_map(|s| responses.get(&(a, s)))
            .collect();
        let Some(first) = per_situation.first() else {
            continue;
        };
        let runs: Vec<Run> = (0..first.len())
            .map(|i| {
                let ys: Vec<Option<f64>> = per_situation.iter().map(|r| r[i].1).collect();
                (first[i].0.clone(), larger_is_better(&ys))
            })
            .collect();
        match predictions(
            &runs,
            &n_levels,
            "cases lack a critical speed in some situation",
        ) {
            Err(reason) => skipped.push(ConfirmSkipped {
                analysis,
                situation: SIGNAL_NOISE.into(),
                reason,
            }),
            Ok((grand_mean_db, predicted)) => {
                for (goal, p) in predicted {
                    signal_noise.push(SignalNoiseTarget {
                        analysis,
                        goal,
                        job_ids: design
                            .situations
                            .iter()
                            .map(|s| confirm_job_id(&p.levels, &s.name, analysis))
                            .collect(),
                        tested_in_case: tested_in_case(&p.levels),
                        levels: p.levels,
                        predicted_db: p.predicted,
                        grand_mean_db,
                    });
                }
            }
        }
    }
    let mut plan = ConfirmPlan::new(&design.name, targets, skipped);
    plan.signal_noise = signal_noise;
    plan
}

/// The grand mean and the best and worst predictions of one response, or why there are none:
/// a run without a number (its level means would not be balanced; the report says the same),
/// or a level with no run.
/// `lacking` says what a run without a number lacks, for the reason.
fn predictions(
    runs: &[Run],
    n_levels: &[usize],
    lacking: &str,
) -> Result<(f64, Vec<(Goal, Prediction)>), String> {
    let without = runs.iter().filter(|(_, y)| y.is_none()).count();
    if without > 0 {
        return Err(format!(
            "{without} of {} {lacking}; the additive model needs every run's",
            runs.len()
        ));
    }
    let levels: Vec<Vec<usize>> = runs.iter().map(|(l, _)| l.clone()).collect();
    let ys: Vec<f64> = runs.iter().filter_map(|(_, y)| *y).collect();
    let means = level_means(&levels, &ys, n_levels)
        .ok_or_else(|| "a level of a factor has no run in the array".to_string())?;
    let grand = ys.iter().sum::<f64>() / ys.len() as f64;
    Ok((
        grand,
        Goal::ALL
            .iter()
            .map(|&goal| (goal, additive_prediction(&means, grand, goal)))
            .collect(),
    ))
}

/// The chains that solve `confirm`'s targets: one per distinct (levels, situation), running
/// every analysis of the design in order, so that a nonlinear target starts from its own
/// combination's linear result. Job ids come from [`confirm_job_id`]; records carry
/// [`CONFIRM_CASE`] as their case.
pub fn confirmation_chains(design: &Design, confirm: &ConfirmPlan) -> Vec<Chain> {
    let mut wanted: BTreeSet<(usize, Vec<usize>)> = confirm
        .targets
        .iter()
        .filter_map(|t| {
            let s = design
                .situations
                .iter()
                .position(|s| s.name == t.situation)?;
            Some((s, t.levels.clone()))
        })
        .collect();
    // An S/N combination runs in every situation.
    for t in &confirm.signal_noise {
        for s in 0..design.situations.len() {
            wanted.insert((s, t.levels.clone()));
        }
    }
    wanted
        .into_iter()
        .map(|(s, levels)| {
            let situation = &design.situations[s];
            Chain::new(
                design,
                CONFIRM_CASE,
                &levels,
                situation,
                &design.parameters_at(&levels),
                |analysis| confirm_job_id(&levels, &situation.name, analysis),
            )
        })
        .collect()
}
