//! The report reads the confirmation run the runner wrote (`confirm.json`, `confirm.jsonl`)
//! and shows prediction against run. On the fixture's additive model the runner's prediction
//! is exact, so a run that gives `model(levels)` has zero error; one written `DELTA` km/h away
//! shows that error; a job not yet run is missing. Bad files are errors naming them.

use hunting_report::html::render;
use hunting_report::{Findings, Goal, Results, analyse};
use hunting_results::{
    Analysis, CONFIRM_CASE, CONFIRM_JOURNAL, ConfirmPlan, ConfirmSkipped, ConfirmTarget, JobRecord,
    JobResult, LinearRecord, SignalNoiseTarget, additive_prediction, confirm_job_id, level_means,
};

use crate::fixture::{self, Fixture, N_FACTORS, N_LEVELS};

/// The error written into the worst linear A run, km/h.
const DELTA: f64 = 7.5;

/// The fixture's linear response in situation `si` as the runner would predict it, with the
/// contract's own additive model on the fixture's L49 (the report's best combination uses the
/// same function; the fixture's model gives the expected values independently).
fn target(si: usize, goal: Goal) -> ConfirmTarget {
    let runs = fixture::l49();
    let levels: Vec<Vec<usize>> = runs.iter().map(|r| r.to_vec()).collect();
    let ys: Vec<f64> = runs.iter().map(|r| fixture::model(0, si, r)).collect();
    let means = level_means(&levels, &ys, &[N_LEVELS; N_FACTORS]).unwrap();
    let grand = ys.iter().sum::<f64>() / ys.len() as f64;
    let p = additive_prediction(&means, grand, goal);
    let situation = fixture::SITUATIONS[si];
    ConfirmTarget {
        analysis: Analysis::Linear,
        situation: situation.into(),
        goal,
        job_id: confirm_job_id(&p.levels, situation, Analysis::Linear),
        tested_in_case: runs
            .iter()
            .position(|r| r[..] == p.levels[..])
            .map(|i| i + 1),
        levels: p.levels,
        predicted_kmh: p.predicted,
        grand_mean_kmh: grand,
    }
}

fn record(t: &ConfirmTarget, speed_kmh: f64) -> String {
    let mut r = JobRecord::ok(
        &t.job_id,
        CONFIRM_CASE,
        &t.situation,
        Analysis::Linear,
        JobResult::Linear(LinearRecord::critical(speed_kmh, fixture::SEARCH_LIMIT_KMH)),
    );
    r.levels = t.levels.clone();
    r.to_line().unwrap()
}

/// Writes the fixture with a confirmation of linear A (best: exact run, worst: run `DELTA`
/// away) and linear B best planned but not run; nonlinear skipped with a reason.
fn write(dir: &std::path::Path) -> (ConfirmTarget, ConfirmTarget, ConfirmTarget) {
    Fixture::complete().write(dir);
    let best = target(0, Goal::Best);
    let worst = target(0, Goal::Worst);
    let pending = target(1, Goal::Best);
    let plan = ConfirmPlan::new(
        "fixture",
        vec![best.clone(), worst.clone(), pending.clone()],
        vec![ConfirmSkipped {
            analysis: Analysis::Nonlinear,
            situation: "C".into(),
            reason: "1 of 49 runs have no critical speed".into(),
        }],
    );
    plan.write(dir).unwrap();
    let lines = [
        record(&best, model_at(0, &best)),
        record(&worst, model_at(0, &worst) + DELTA),
    ];
    std::fs::write(dir.join(CONFIRM_JOURNAL), lines.join("\n") + "\n").unwrap();
    (best, worst, pending)
}

fn model_at(si: usize, t: &ConfirmTarget) -> f64 {
    let levels: [usize; N_FACTORS] = t.levels.clone().try_into().unwrap();
    fixture::model(0, si, &levels)
}

#[test]
fn prediction_against_run_with_the_additive_models_error() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("fixture");
    let (best, worst, pending) = write(&dir);
    // The fixture's model is additive: the contract's prediction is its value (1e-9 km/h:
    // sums of means of 49 numbers near 500 round at ~1e-13 relative).
    assert!((best.predicted_kmh - model_at(0, &best)).abs() < 1e-9);
    assert!((worst.predicted_kmh - model_at(0, &worst)).abs() < 1e-9);
    let results = Results::read(&dir).unwrap();
    let analysis = analyse(&results).unwrap();
    // The report's own best combination is the plan's.
    let own = analysis
        .response("linear", "A")
        .unwrap()
        .best
        .as_ref()
        .unwrap();
    assert_eq!(own.levels, best.levels);
    assert!((own.predicted - best.predicted_kmh).abs() < 1e-9);
    let findings = Findings::new(&results, &analysis);
    assert_eq!(findings.confirmations.len(), 3);
    let [b, w, p] = &findings.confirmations[..] else {
        unreachable!()
    };
    assert_eq!((b.goal, w.goal), (Goal::Best, Goal::Worst));
    assert!(b.error_kmh().unwrap().abs() < 1e-9);
    assert!((w.error_kmh().unwrap() - DELTA).abs() < 1e-9);
    assert_eq!(p.error_kmh(), None, "not run yet");
    assert_eq!(p.levels, pending.levels);
    assert_eq!(findings.unconfirmed.len(), 1);
    let html = render(&results, &analysis, &[]);
    assert!(html.contains(r#"id="confirmation""#));
    // The worst run's error, signed, in km/h and relative to its prediction.
    let percent = 100.0 * DELTA / worst.predicted_kmh;
    assert!(html.contains(&format!("+{DELTA:.1}")), "worst's error");
    assert!(
        html.contains(&format!("+{percent:.1} %")),
        "worst's relative error"
    );
    assert!(html.contains("not predicted: 1 of 49 runs have no critical speed"));
    // The lead names a confirmation run below every linear case of the array. The worst of C
    // run exactly: on an additive model it is the minimum over all combinations, so below
    // every row unless a row is that combination.
    let array_lowest = fixture::l49()
        .iter()
        .flat_map(|r| (0..3).map(|si| fixture::model(0, si, r)))
        .fold(f64::INFINITY, f64::min);
    assert!(
        !html.contains("Lower still, the confirmation run"),
        "A's worst + DELTA is above {array_lowest}"
    );
    let worst_c = target(2, Goal::Worst);
    assert_eq!(worst_c.tested_in_case, None);
    let mut plan = ConfirmPlan::read(&dir).unwrap().unwrap();
    plan.targets.push(worst_c.clone());
    plan.write(&dir).unwrap();
    let run_c = model_at(2, &worst_c);
    assert!(run_c < array_lowest);
    let mut journal = std::fs::read_to_string(dir.join(CONFIRM_JOURNAL)).unwrap();
    journal += &(record(&worst_c, run_c) + "\n");
    std::fs::write(dir.join(CONFIRM_JOURNAL), journal).unwrap();
    let results = Results::read(&dir).unwrap();
    let html = render(&results, &analyse(&results).unwrap(), &[]);
    assert!(html.contains("Lower still, the confirmation run"));
    assert!(html.contains(&format!("{run_c:.1} km/h")), "{run_c}");
}

#[test]
fn a_plan_of_another_design_or_a_stray_record_is_an_error_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("fixture");
    let (best, _, _) = write(&dir);
    let mut plan = ConfirmPlan::read(&dir).unwrap().unwrap();
    plan.design = "other".into();
    plan.write(&dir).unwrap();
    let e = Results::read(&dir).unwrap_err().to_string();
    assert!(e.contains("confirm.json") && e.contains("`other`"), "{e}");

    let (best2, _, _) = write(&dir);
    assert_eq!(best2, best);
    let mut plan = ConfirmPlan::read(&dir).unwrap().unwrap();
    plan.targets[0].levels.push(1);
    plan.write(&dir).unwrap();
    let e = Results::read(&dir).unwrap_err().to_string();
    assert!(
        e.contains("confirm.json") && e.contains("targets[0].levels"),
        "{e}"
    );

    write(&dir);
    let mut t = best.clone();
    t.situation = "Z".into();
    std::fs::write(dir.join(CONFIRM_JOURNAL), record(&t, 400.0) + "\n").unwrap();
    let e = Results::read(&dir).unwrap_err().to_string();
    assert!(e.contains("confirm.jsonl") && e.contains("line 1"), "{e}");
}

#[test]
fn the_signal_to_noise_confirmation_is_the_eta_of_the_runs_in_every_situation() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("fixture");
    write(&dir);
    // The report's own S/N best combination of the linear analysis, run in A, B and C with
    // the fixture's model, one confirmation job per situation.
    let results = Results::read(&dir).unwrap();
    let analysis = analyse(&results).unwrap();
    let sn = analysis
        .signal_noise
        .iter()
        .find(|r| r.analysis == "linear")
        .unwrap();
    let best = sn.best.as_ref().unwrap();
    let job_ids: Vec<String> = fixture::SITUATIONS
        .iter()
        .map(|s| confirm_job_id(&best.levels, s, Analysis::Linear))
        .collect();
    let mut plan = ConfirmPlan::read(&dir).unwrap().unwrap();
    plan.signal_noise.push(SignalNoiseTarget {
        analysis: Analysis::Linear,
        goal: Goal::Best,
        levels: best.levels.clone(),
        predicted_db: best.predicted,
        grand_mean_db: sn.grand_mean.unwrap(),
        tested_in_case: best.tested_in_case,
        job_ids: job_ids.clone(),
    });
    plan.write(&dir).unwrap();
    let levels: [usize; N_FACTORS] = best.levels.clone().try_into().unwrap();
    let speeds: Vec<f64> = (0..3).map(|si| fixture::model(0, si, &levels)).collect();
    let mut journal = std::fs::read_to_string(dir.join(CONFIRM_JOURNAL)).unwrap();
    for (si, id) in job_ids.iter().enumerate() {
        let mut t = target(si, Goal::Best);
        t.job_id = id.clone();
        t.levels = best.levels.clone();
        journal += &(record(&t, speeds[si]) + "\n");
    }
    std::fs::write(dir.join(CONFIRM_JOURNAL), journal).unwrap();
    let results = Results::read(&dir).unwrap();
    let analysis = analyse(&results).unwrap();
    let findings = Findings::new(&results, &analysis);
    let c = &findings.signal_noise_confirmations[0];
    // η by hand: −10 log10 of the mean of 1/y² over the three situations.
    let eta = -10.0 * (speeds.iter().map(|y| 1.0 / (y * y)).sum::<f64>() / 3.0).log10();
    assert!((c.computed_db().unwrap() - eta).abs() < 1e-12);
    assert!((c.error_db().unwrap() - (eta - best.predicted)).abs() < 1e-12);
    let html = render(&results, &analysis, &[]);
    assert!(
        html.contains(&format!("{eta:.2}")),
        "the run's η in the tables"
    );
    // A plan whose S/N target lacks a situation's job is an error naming the field.
    let mut plan = ConfirmPlan::read(&dir).unwrap().unwrap();
    plan.signal_noise[0].job_ids.pop();
    plan.write(&dir).unwrap();
    let e = Results::read(&dir).unwrap_err().to_string();
    assert!(e.contains("signal_noise[0].levels"), "{e}");
}
