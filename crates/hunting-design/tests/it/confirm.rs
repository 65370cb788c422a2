//! The Taguchi confirmation run through the real pipeline, with solvers whose response is
//! known in closed form: an additive one, for which the additive model is exact everywhere
//! (off the array too), and one with an interaction, which the model misses by an amount
//! computed here by hand.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use hunting_design::{
    Analysis, ConfirmPlan, Design, Goal, JobFailure, JobInput, JobOutput, JobSolver, JobStatus,
    NoProgress, ResultsStore, RunMode, RunOptions, RunSummary, run,
};
use hunting_results::{
    CONFIRM_CASE, CONFIRM_JOURNAL, JobResult, LinearRecord, Manifest, NonlinearMethod,
    NonlinearRecord, SIGNAL_NOISE, larger_is_better,
};
use serde_json::json;

use crate::common::{parse, small_design};
use crate::pipeline::Analytic;

/// y_linear = 100 + k1/1e5 + c4/1e4 + c6/1e4 (+ 2 per m/s of crosswind) km/h, plus
/// `interaction` · (k1/1e7 − 1)(c4/2e5 − 1) · 100; nonlinear = 0.8 · linear. With
/// `interaction` = 0 every response is a sum of one term per factor.
struct Closed {
    interaction: f64,
    calls: AtomicUsize,
}

impl Closed {
    fn new(interaction: f64) -> Self {
        Self {
            interaction,
            calls: AtomicUsize::new(0),
        }
    }

    fn linear(&self, p: &BTreeMap<String, f64>, wind: Option<f64>) -> f64 {
        let k1 = p["primary.longitudinal_stiffness"];
        let c4 = p["yaw_damper.damping"];
        100.0
            + k1 / 1e5
            + c4 / 1e4
            + p["lateral_damper.damping"] / 1e4
            + 2.0 * wind.unwrap_or(0.0)
            + self.interaction * (k1 / 1e7 - 1.0) * (c4 / 2e5 - 1.0) * 100.0
    }
}

/// The output of a closed-form job: linear `v` km/h, nonlinear 0.8 `v`.
fn output(analysis: Analysis, v: f64) -> JobOutput {
    let result = match analysis {
        Analysis::Linear => JobResult::Linear(LinearRecord::critical(v, 1500.0)),
        Analysis::Nonlinear => JobResult::Nonlinear(NonlinearRecord::critical(
            0.8 * v,
            NonlinearMethod::PathFollowing,
        )),
        // The closed form has no assessment; its confirmation designs never run one.
        Analysis::Assessment => JobResult::Assessment(hunting_results::AssessmentRecord {
            outcome: hunting_results::AssessmentOutcome::Stable,
            limit_speed_kmh: None,
            search_limit_kmh: Some(v),
            track: "none".into(),
            track_length_m: 0.0,
            seed: None,
            max_sum_y_ratio: 0.0,
            max_frame_acceleration_ratio: 0.0,
            max_y_over_q_ratio: 0.0,
            runs: Vec::new(),
            equivalent_conicity: None,
        }),
    };
    JobOutput {
        result,
        detail: None,
        stats: json!({}),
    }
}

impl JobSolver for Closed {
    fn solve(&self, job: &JobInput, _: Option<&LinearRecord>) -> Result<JobOutput, JobFailure> {
        self.calls.fetch_add(1, Ordering::SeqCst);
        let v = self.linear(&job.parameters, job.situation.crosswind_ms);
        Ok(output(job.analysis, v))
    }
}

/// y = 300 (k1/1e7)^0.5 (c4/2e5)^0.3 (c6/1e5)^0.2 (1 + w/100) km/h (w the crosswind in m/s),
/// nonlinear 0.8 y: a product of one factor per parameter and one per situation, so that the
/// larger-is-better S/N, η = 20 log10 of the parameters' part + a constant of the situations,
/// is a sum of one term per factor and the additive model predicts it exactly.
struct Product;

impl JobSolver for Product {
    fn solve(&self, job: &JobInput, _: Option<&LinearRecord>) -> Result<JobOutput, JobFailure> {
        let p = &job.parameters;
        let v = 300.0
            * (p["primary.longitudinal_stiffness"] / 1e7).powf(0.5)
            * (p["yaw_damper.damping"] / 2e5).powf(0.3)
            * (p["lateral_damper.damping"] / 1e5).powf(0.2)
            * (1.0 + job.situation.crosswind_ms.unwrap_or(0.0) / 100.0);
        Ok(output(job.analysis, v))
    }
}

fn options(mode: RunMode) -> RunOptions {
    RunOptions {
        threads: 2,
        mode,
        program: "test".into(),
        version: "0".into(),
        confirm: true,
    }
}

/// Runs `design` into `dir` with the confirmation.
fn go(design: &Design, solver: &dyn JobSolver, dir: &std::path::Path, mode: RunMode) -> RunSummary {
    run(design, solver, dir, &options(mode), &NoProgress).unwrap()
}

fn design() -> Design {
    parse(&small_design()).unwrap()
}

/// The computed critical speed of a target's confirmation job.
fn computed(records: &BTreeMap<String, hunting_design::JobRecord>, job_id: &str) -> f64 {
    records[job_id].response().speed_kmh().unwrap()
}

#[test]
fn an_additive_response_is_confirmed_exactly_on_and_off_the_array() {
    let design = design();
    let tmp = tempfile::tempdir().unwrap();
    let solver = Closed::new(0.0);
    let summary = go(&design, &solver, tmp.path(), RunMode::New);
    let confirm = summary.confirm.expect("a confirmation run");
    // 2 analyses × 2 situations × best and worst; none skipped.
    assert_eq!(confirm.plan.targets.len(), 8);
    assert!(confirm.plan.skipped.is_empty());
    // Every factor raises the speed: best is level 3 of each, worst level 1 of each.
    for t in &confirm.plan.targets {
        let expected = match t.goal {
            Goal::Best => vec![3, 3, 3],
            Goal::Worst => vec![1, 1, 1],
        };
        assert_eq!(t.levels, expected, "{t:?}");
        // Additive model, additive response: the prediction is the response itself, to the
        // round-off of a mean of nine numbers near 10³ (≈ 1e-13 relative; 1e-9 km/h allowed).
        let y = computed(&confirm.records, &t.job_id);
        assert!((y - t.predicted_kmh).abs() < 1e-9, "{t:?}: ran {y}");
    }
    // (1, 1, 1) is case 1 of the L9; (3, 3, 3) is no row of it.
    let best = confirm
        .plan
        .target(Analysis::Linear, "A", Goal::Best)
        .unwrap();
    let worst = confirm
        .plan
        .target(Analysis::Linear, "A", Goal::Worst)
        .unwrap();
    assert_eq!(best.tested_in_case, None);
    assert_eq!(worst.tested_in_case, Some(1));
    // The confirmation job of a combination the array ran reproduces its record bit for bit.
    let case1 = summary.records["c01-A-linear"]
        .response()
        .speed_kmh()
        .unwrap();
    assert_eq!(
        computed(&confirm.records, &worst.job_id).to_bits(),
        case1.to_bits()
    );
    // One chain per (levels, situation): 2 combinations × 2 situations × 2 analyses.
    assert_eq!(confirm.counts.total, 8);
    assert_eq!(confirm.counts.ok, 8);
    for r in confirm.records.values() {
        assert_eq!(r.case, CONFIRM_CASE);
    }
    // On disk: the plan, the journal, and the manifest's counts.
    let plan = ConfirmPlan::read(tmp.path()).unwrap().unwrap();
    assert_eq!(plan, confirm.plan);
    let journal = ResultsStore::read_journal_records(tmp.path(), CONFIRM_JOURNAL).unwrap();
    assert_eq!(journal.latest, confirm.records);
    let (manifest, _) = Manifest::read(&tmp.path().join("manifest.json")).unwrap();
    assert_eq!(manifest.confirm, Some(confirm.counts));
    // The array's journal holds the array's jobs only.
    let array = ResultsStore::read_records(tmp.path()).unwrap();
    assert_eq!(array.latest.len(), 9 * 2 * 2);
    assert!(array.latest.values().all(|r| r.case != CONFIRM_CASE));
}

#[test]
fn an_interaction_shows_as_the_additive_models_error() {
    // y = additive + P, P = 100·x·z with x = k1/1e7 − 1 and z = c4/2e5 − 1, each 0, 0.2, 0.4
    // at levels 1, 2, 3. The standard L9 (checked below) puts k1, c4, c6 in columns 1, 2, 3,
    // column 3 = (l1 + l2) mod 3 (0-based), so P over its nine rows is 0 0 0 0 4 8 0 8 16.
    // By hand: ȳ_P = 36/9 = 4; P's level means are 0, 4, 8 for k1 and c4, and 16/3, 16/3, 4/3
    // for c6. With the additive part (c6/1e4: 10, 11, 12 km/h) c6 is best at level 2
    // (16.33 against 15.33 and 13.33), k1 and c4 at level 3. Prediction at (3, 3, 2):
    // 100 + 140 + 28 + 11 + [4 + (8 − 4) + (8 − 4) + (16/3 − 4)] = 292 + 1/3 km/h; the run
    // gives 279 + 100·0.4·0.4 = 295 km/h: the additive model's error is 8/3 km/h.
    let design = design();
    let rows: Vec<Vec<usize>> = design.cases.iter().map(|c| c.levels.clone()).collect();
    let l9 = [
        [1, 1, 1],
        [1, 2, 2],
        [1, 3, 3],
        [2, 1, 2],
        [2, 2, 3],
        [2, 3, 1],
        [3, 1, 3],
        [3, 2, 1],
        [3, 3, 2],
    ];
    assert_eq!(rows, l9.map(|r| r.to_vec()).to_vec());
    let tmp = tempfile::tempdir().unwrap();
    let solver = Closed::new(1.0);
    let summary = go(&design, &solver, tmp.path(), RunMode::New);
    let confirm = summary.confirm.unwrap();
    let t = confirm
        .plan
        .target(Analysis::Linear, "A", Goal::Best)
        .unwrap();
    assert_eq!(t.levels, vec![3, 3, 2]);
    // (3, 3, 2) is case 9: the confirmation run reproduces it.
    assert_eq!(t.tested_in_case, Some(9));
    // Sums of means of numbers near 10²: round-off ≈ 1e-13; 1e-9 km/h allowed.
    assert!(
        (t.predicted_kmh - (292.0 + 1.0 / 3.0)).abs() < 1e-9,
        "{t:?}"
    );
    let y = computed(&confirm.records, &t.job_id);
    assert!((y - 295.0).abs() < 1e-9, "ran {y}");
    let by_formula = solver.linear(&design.parameters_at(&t.levels), None);
    assert_eq!(y.to_bits(), by_formula.to_bits());
    assert!((y - t.predicted_kmh - 8.0 / 3.0).abs() < 1e-9);
}

#[test]
fn a_product_response_has_its_signal_to_noise_ratio_confirmed_exactly() {
    let design = design();
    let tmp = tempfile::tempdir().unwrap();
    let summary = go(&design, &Product, tmp.path(), RunMode::New);
    let confirm = summary.confirm.unwrap();
    assert_eq!(confirm.plan.signal_noise.len(), 4);
    for t in &confirm.plan.signal_noise {
        assert_eq!(t.job_ids.len(), design.situations.len());
        // Every exponent is positive: best at level 3 of each factor, worst at level 1.
        let expected = match t.goal {
            Goal::Best => vec![3, 3, 3],
            Goal::Worst => vec![1, 1, 1],
        };
        assert_eq!(t.levels, expected);
        // η of the confirmation runs, from their speeds in every situation.
        let ys: Vec<Option<f64>> = t
            .job_ids
            .iter()
            .map(|id| confirm.records[id].response().speed_kmh())
            .collect();
        let eta = larger_is_better(&ys).unwrap();
        // Sums of means of nine numbers near 50 dB: round-off ≈ 1e-14; 1e-9 dB allowed.
        assert!((eta - t.predicted_db).abs() < 1e-9, "{t:?}: ran {eta} dB");
    }
    // The S/N combinations are those of the speeds here: no chain is added for them.
    assert_eq!(confirm.counts.total, 8);
}

#[test]
fn responses_with_runs_without_a_number_are_not_predicted_and_say_why() {
    // The pipeline tests' solver fails case 3 in every analysis and panics in case 5's
    // nonlinear job: no response is complete.
    let design = design();
    let tmp = tempfile::tempdir().unwrap();
    let summary = go(&design, &Analytic::new(), tmp.path(), RunMode::New);
    let confirm = summary.confirm.unwrap();
    assert!(confirm.plan.targets.is_empty());
    assert!(confirm.plan.signal_noise.is_empty());
    // 2 analyses × 2 situations, then each analysis's S/N.
    assert_eq!(confirm.plan.skipped.len(), 6);
    let sn = &confirm.plan.skipped[4];
    assert_eq!(sn.situation, SIGNAL_NOISE);
    assert_eq!(
        sn.reason,
        "1 of 9 cases lack a critical speed in some situation; the additive model needs every run's"
    );
    let linear = &confirm.plan.skipped[0];
    assert_eq!(
        linear.reason,
        "1 of 9 runs have no critical speed; the additive model needs every run's"
    );
    let nonlinear = confirm
        .plan
        .skipped
        .iter()
        .find(|s| s.analysis == Analysis::Nonlinear)
        .unwrap();
    assert!(nonlinear.reason.starts_with("2 of 9"), "{nonlinear:?}");
    assert_eq!(confirm.counts.total, 0);
}

#[test]
fn a_resumed_run_keeps_the_confirmation_jobs_and_a_fresh_one_moves_them_aside() {
    let design = design();
    let tmp = tempfile::tempdir().unwrap();
    let solver = Closed::new(0.0);
    go(&design, &solver, tmp.path(), RunMode::New);
    let first = solver.calls.load(Ordering::SeqCst);
    assert_eq!(first, 36 + 8);
    let again = go(&design, &solver, tmp.path(), RunMode::Resume);
    assert_eq!(
        solver.calls.load(Ordering::SeqCst),
        first,
        "nothing solved again"
    );
    let confirm = again.confirm.unwrap();
    assert_eq!(confirm.counts.skipped, 8);
    assert!(confirm.records.values().all(|r| r.status == JobStatus::Ok));
    go(&design, &solver, tmp.path(), RunMode::Fresh);
    let previous = tmp.path().join("previous/1");
    assert!(previous.join("confirm.json").is_file());
    assert!(previous.join(CONFIRM_JOURNAL).is_file());
    let held = std::fs::read_to_string(previous.join(CONFIRM_JOURNAL)).unwrap();
    assert_eq!(
        held.lines().count(),
        8,
        "resume appended nothing to the journal"
    );
}
