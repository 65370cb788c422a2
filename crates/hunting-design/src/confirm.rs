//! Planning the Taguchi confirmation run from a finished array (`hunting_results::confirm`):
//! for every analysis × situation whose runs all have a critical speed, the combination the
//! additive model predicts best and the one it predicts worst, each to be solved as a chain of
//! the design's analyses in that situation (linear, then nonlinear from the linear result, as
//! for the array's cases).

use std::collections::{BTreeMap, BTreeSet};

use hunting_results::{
    CONFIRM_CASE, ConfirmPlan, ConfirmSkipped, ConfirmTarget, Goal, JobRecord, additive_prediction,
    confirm_job_id, level_means,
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
    let mut targets = Vec::new();
    let mut skipped = Vec::new();
    for ((a, s), runs) in responses {
        let analysis = design.analyses[a];
        let situation = design.situations[s].name.clone();
        let without = runs.iter().filter(|(_, y)| y.is_none()).count();
        let skip = |reason: String| ConfirmSkipped {
            analysis,
            situation: situation.clone(),
            reason,
        };
        if without > 0 {
            skipped.push(skip(format!(
                "{without} of {} runs have no critical speed; the additive model needs every run's",
                runs.len()
            )));
            continue;
        }
        let levels: Vec<Vec<usize>> = runs.iter().map(|(l, _)| l.clone()).collect();
        let ys: Vec<f64> = runs.iter().filter_map(|(_, y)| *y).collect();
        let Some(means) = level_means(&levels, &ys, &n_levels) else {
            skipped.push(skip("a level of a factor has no run in the array".into()));
            continue;
        };
        let grand_mean_kmh = ys.iter().sum::<f64>() / ys.len() as f64;
        for goal in Goal::ALL {
            let p = additive_prediction(&means, grand_mean_kmh, goal);
            let tested_in_case = design
                .cases
                .iter()
                .find(|c| c.levels == p.levels)
                .map(|c| c.case);
            targets.push(ConfirmTarget {
                analysis,
                situation: situation.clone(),
                goal,
                job_id: confirm_job_id(&p.levels, &situation, analysis),
                levels: p.levels,
                predicted_kmh: p.predicted,
                grand_mean_kmh,
                tested_in_case,
            });
        }
    }
    ConfirmPlan::new(&design.name, targets, skipped)
}

/// The chains that solve `confirm`'s targets: one per distinct (levels, situation), running
/// every analysis of the design in order, so that a nonlinear target starts from its own
/// combination's linear result. Job ids come from [`confirm_job_id`]; records carry
/// [`CONFIRM_CASE`] as their case.
pub fn confirmation_chains(design: &Design, confirm: &ConfirmPlan) -> Vec<Chain> {
    let wanted: BTreeSet<(usize, Vec<usize>)> = confirm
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
