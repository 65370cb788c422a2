//! The Taguchi confirmation run (Ross 1988, *Taguchi Techniques for Quality Engineering*, §5.4
//! and §8; Phadke 1989, *Quality Engineering Using Robust Design*, §4.6): the level combination
//! that the additive main-effects model predicts best, and the one it predicts worst, for each
//! response, run for real. The difference between the run and the prediction is the additive
//! model's error: small when the factors act additively, large when interactions the array
//! cannot see matter.
//!
//! This module holds what the runner and the report share: the prediction itself (level means
//! of a complete response, the chosen level of every factor, ŷ = ȳ + Σ_f (ȳ_f,l − ȳ)), the
//! plan the runner writes to [`CONFIRM_PLAN`] and the job ids of the confirmation jobs, whose
//! records go to [`CONFIRM_JOURNAL`] (the same [`crate::JobRecord`]s as `jobs.jsonl`, with
//! `case` 0: not a row of the array). The runner plans and solves; the report only reads.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::detail::read_json;
use crate::record::Analysis;
use crate::version::{FORMAT_VERSION, check_version, unversioned};
use crate::{ResultsError, write_json_atomic};

/// The plan of the confirmation run, in the results directory.
pub const CONFIRM_PLAN: &str = "confirm.json";
/// The records of the confirmation jobs, in the results directory (JSON lines, appended).
pub const CONFIRM_JOURNAL: &str = "confirm.jsonl";
/// The `case` of a confirmation job's record: it is no row of the array.
pub const CONFIRM_CASE: usize = 0;
/// The name of the signal-to-noise response (over all situations) in plans and reports.
pub const SIGNAL_NOISE: &str = "S/N";

/// Larger-is-better signal-to-noise ratio of one combination over the situations (the noise
/// factor): η = −10 log10((1/k) Σ 1/y_i²) in dB (Taguchi; Phadke 1989, Eq. 5.9). `None` when
/// any situation lacks a (positive) critical speed, or there is none.
pub fn larger_is_better(ys: &[Option<f64>]) -> Option<f64> {
    let mut sum = 0.0;
    for y in ys {
        let y = (*y)?;
        if y <= 0.0 {
            return None;
        }
        sum += 1.0 / (y * y);
    }
    if ys.is_empty() {
        return None;
    }
    Some(-10.0 * (sum / ys.len() as f64).log10())
}

/// Which end of the response the combination is predicted to give.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Goal {
    /// The highest critical speed: each factor at its level of largest mean.
    Best,
    /// The lowest critical speed: each factor at its level of smallest mean.
    Worst,
}

impl Goal {
    /// Both goals, best first.
    pub const ALL: [Goal; 2] = [Goal::Best, Goal::Worst];

    /// `best` or `worst`.
    pub fn as_str(self) -> &'static str {
        match self {
            Goal::Best => "best",
            Goal::Worst => "worst",
        }
    }
}

/// The additive model's choice for one goal.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// 1-based level of each factor.
    pub levels: Vec<usize>,
    /// ŷ = ȳ + Σ_f (ȳ_f,l_f − ȳ), in the response's unit.
    pub predicted: f64,
}

/// The level means ȳ_f,l of a complete response: `levels[run][factor]` (1-based) of each run,
/// `ys[run]` its response, `n_levels[factor]` the factor's level count. `None` when the
/// lengths disagree, a level is out of range, or a level has no run.
pub fn level_means(levels: &[Vec<usize>], ys: &[f64], n_levels: &[usize]) -> Option<Vec<Vec<f64>>> {
    if levels.len() != ys.len() || levels.iter().any(|l| l.len() != n_levels.len()) {
        return None;
    }
    let mut means = Vec::with_capacity(n_levels.len());
    for (f, &n) in n_levels.iter().enumerate() {
        let mut sum = vec![0.0; n];
        let mut count = vec![0usize; n];
        for (run, lv) in levels.iter().enumerate() {
            let l = lv[f].checked_sub(1).filter(|&l| l < n)?;
            sum[l] += ys[run];
            count[l] += 1;
        }
        if count.contains(&0) {
            return None;
        }
        means.push(sum.iter().zip(&count).map(|(s, &c)| s / c as f64).collect());
    }
    Some(means)
}

/// The combination the additive main-effects model predicts for `goal`, from the level means
/// `means[factor][level]` and the grand mean ȳ (Ross 1988, Eq. 5.4: ŷ = ȳ + Σ_f (ȳ_f,l − ȳ)).
/// Each factor takes its level of largest (best) or smallest (worst) mean; of equal means the
/// first level, so that the choice is reproducible.
pub fn additive_prediction(means: &[Vec<f64>], grand_mean: f64, goal: Goal) -> Prediction {
    let mut levels = Vec::with_capacity(means.len());
    let mut predicted = grand_mean;
    for m in means {
        let mut pick = 0;
        for (i, &v) in m.iter().enumerate() {
            let better = match goal {
                Goal::Best => v > m[pick],
                Goal::Worst => v < m[pick],
            };
            if better {
                pick = i;
            }
        }
        levels.push(pick + 1);
        if let Some(v) = m.get(pick) {
            predicted += v - grand_mean;
        }
    }
    Prediction { levels, predicted }
}

/// The job id of a confirmation job: `confirm-<levels joined by '.'>-<situation>-<analysis>`,
/// e.g. `confirm-1.6.1.7.4.1.5.5-A-linear`.
pub fn confirm_job_id(levels: &[usize], situation: &str, analysis: Analysis) -> String {
    let levels: Vec<String> = levels.iter().map(usize::to_string).collect();
    format!(
        "confirm-{}-{situation}-{}",
        levels.join("."),
        analysis.as_str()
    )
}

/// One predicted combination to confirm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfirmTarget {
    /// The response's analysis.
    pub analysis: Analysis,
    /// The response's situation.
    pub situation: String,
    /// Best or worst.
    pub goal: Goal,
    /// 1-based level of each factor, in design order.
    pub levels: Vec<usize>,
    /// The additive model's prediction, km/h.
    pub predicted_kmh: f64,
    /// The grand mean of the response over the array, km/h.
    pub grand_mean_kmh: f64,
    /// The case of the array that runs exactly this combination, if any (it is run again all
    /// the same, as a check that a confirmation job reproduces it).
    pub tested_in_case: Option<usize>,
    /// The job in [`CONFIRM_JOURNAL`] that runs it ([`confirm_job_id`]).
    pub job_id: String,
}

/// One predicted combination of the signal-to-noise response of an analysis: it is run in
/// every situation, and the run's S/N comes from those runs' critical speeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignalNoiseTarget {
    /// The analysis whose critical speeds make the S/N.
    pub analysis: Analysis,
    /// Best (most robust to the situations) or worst.
    pub goal: Goal,
    /// 1-based level of each factor, in design order.
    pub levels: Vec<usize>,
    /// The additive model's prediction of η, dB.
    pub predicted_db: f64,
    /// The grand mean of η over the array, dB.
    pub grand_mean_db: f64,
    /// The case of the array that runs exactly this combination, if any.
    pub tested_in_case: Option<usize>,
    /// The confirmation jobs that give η, one per situation in design order
    /// ([`confirm_job_id`]).
    pub job_ids: Vec<String>,
}

/// A response with no confirmation, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfirmSkipped {
    /// The response's analysis.
    pub analysis: Analysis,
    /// The response's situation.
    pub situation: String,
    /// Why, in words (e.g. "3 of 49 runs have no critical speed").
    pub reason: String,
}

/// `confirm.json`: what the confirmation run planned, written before its jobs run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfirmPlan {
    /// [`FORMAT_VERSION`] of the program that wrote it.
    #[serde(default = "unversioned")]
    pub format_version: u32,
    /// The design's name.
    pub design: String,
    /// The predicted combinations, analysis × situation × goal in design order.
    pub targets: Vec<ConfirmTarget>,
    /// The responses without a prediction (the additive model needs every run's number);
    /// an S/N response is named by the situation [`SIGNAL_NOISE`].
    pub skipped: Vec<ConfirmSkipped>,
    /// The predicted combinations of each analysis's S/N over the situations.
    #[serde(default)]
    pub signal_noise: Vec<SignalNoiseTarget>,
}

impl ConfirmPlan {
    /// A plan of the current format.
    pub fn new(design: &str, targets: Vec<ConfirmTarget>, skipped: Vec<ConfirmSkipped>) -> Self {
        Self {
            format_version: FORMAT_VERSION,
            design: design.into(),
            targets,
            skipped,
            signal_noise: Vec::new(),
        }
    }

    /// Reads `dir/confirm.json`; `Ok(None)` when the run had no confirmation. A newer format
    /// is an error naming the file.
    pub fn read(dir: &Path) -> Result<Option<Self>, ResultsError> {
        let path = dir.join(CONFIRM_PLAN);
        if !path.exists() {
            return Ok(None);
        }
        let plan: ConfirmPlan = read_json(&path, "the confirmation plan (docs/results-format.md)")?;
        check_version(plan.format_version, &path, None)?;
        Ok(Some(plan))
    }

    /// Writes `dir/confirm.json` atomically.
    pub fn write(&self, dir: &Path) -> Result<(), ResultsError> {
        write_json_atomic(&dir.join(CONFIRM_PLAN), self)
    }

    /// The target of `analysis`, `situation` and `goal`.
    pub fn target(
        &self,
        analysis: Analysis,
        situation: &str,
        goal: Goal,
    ) -> Option<&ConfirmTarget> {
        self.targets
            .iter()
            .find(|t| t.analysis == analysis && t.situation == situation && t.goal == goal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The L4(2^3) array (Taguchi's L4) with y = 10 + 3·[A=2] − 2·[B=2] + 1·[C=2]: a purely
    /// additive response, so the prediction at any combination is exact, including the
    /// combinations the array never runs.
    #[test]
    fn additive_response_is_predicted_exactly_off_the_array() {
        let levels = vec![vec![1, 1, 1], vec![1, 2, 2], vec![2, 1, 2], vec![2, 2, 1]];
        let y = |l: &[usize]| {
            10.0 + 3.0 * (l[0] == 2) as u8 as f64 - 2.0 * (l[1] == 2) as u8 as f64
                + (l[2] == 2) as u8 as f64
        };
        let ys: Vec<f64> = levels.iter().map(|l| y(l)).collect();
        let means = level_means(&levels, &ys, &[2, 2, 2]).unwrap();
        let grand = ys.iter().sum::<f64>() / 4.0;
        let best = additive_prediction(&means, grand, Goal::Best);
        assert_eq!(best.levels, vec![2, 1, 2]);
        assert!((best.predicted - y(&best.levels)).abs() < 1e-12);
        let worst = additive_prediction(&means, grand, Goal::Worst);
        // (1, 2, 1) is not a row of the L4.
        assert_eq!(worst.levels, vec![1, 2, 1]);
        assert!(!levels.contains(&worst.levels));
        assert!((worst.predicted - y(&worst.levels)).abs() < 1e-12);
    }

    #[test]
    fn an_interaction_is_the_additive_models_error() {
        // y = [A=2]·[B=2] on the L4: the interaction A×B is aliased with column C. Level means:
        // A 0 | 0.5, B 0 | 0.5, C 0.5 | 0, ȳ = 0.25. The worst combination (1, 1, 2) is
        // predicted at 0.25 − 3 · 0.25 = −0.5, while y(1, 1, 2) = 0: an error of 0.5 that only
        // a confirmation run shows.
        let levels = vec![vec![1, 1, 1], vec![1, 2, 2], vec![2, 1, 2], vec![2, 2, 1]];
        let y = |l: &[usize]| ((l[0] == 2) && (l[1] == 2)) as u8 as f64;
        let ys: Vec<f64> = levels.iter().map(|l| y(l)).collect();
        let means = level_means(&levels, &ys, &[2, 2, 2]).unwrap();
        let worst = additive_prediction(&means, 0.25, Goal::Worst);
        assert_eq!(worst.levels, vec![1, 1, 2]);
        assert!((worst.predicted + 0.5).abs() < 1e-12);
        assert!((y(&worst.levels) - worst.predicted - 0.5).abs() < 1e-12);
    }

    #[test]
    fn ties_take_the_first_level_and_bad_input_gives_none() {
        let means = vec![vec![1.0, 1.0, 0.0]];
        assert_eq!(
            additive_prediction(&means, 2.0 / 3.0, Goal::Best).levels,
            vec![1]
        );
        assert_eq!(
            additive_prediction(&means, 2.0 / 3.0, Goal::Worst).levels,
            vec![3]
        );
        assert_eq!(level_means(&[vec![1]], &[1.0, 2.0], &[1]), None);
        assert_eq!(level_means(&[vec![3]], &[1.0], &[2]), None);
        // Level 2 never run.
        assert_eq!(level_means(&[vec![1]], &[1.0], &[2]), None);
    }

    #[test]
    fn larger_is_better_of_equal_speeds_is_twenty_log_y_and_needs_every_one() {
        let eta = larger_is_better(&[Some(400.0), Some(400.0), Some(400.0)]).unwrap();
        assert!((eta - 20.0 * 400f64.log10()).abs() < 1e-12);
        assert_eq!(larger_is_better(&[Some(400.0), None]), None);
        assert_eq!(larger_is_better(&[]), None);
    }

    #[test]
    fn plan_round_trips_and_job_ids_name_the_combination() {
        let id = confirm_job_id(&[1, 6, 1, 7], "A", Analysis::Nonlinear);
        assert_eq!(id, "confirm-1.6.1.7-A-nonlinear");
        let plan = ConfirmPlan::new(
            "d",
            vec![ConfirmTarget {
                analysis: Analysis::Linear,
                situation: "A".into(),
                goal: Goal::Worst,
                levels: vec![1, 2],
                predicted_kmh: 300.0,
                grand_mean_kmh: 400.0,
                tested_in_case: None,
                job_id: confirm_job_id(&[1, 2], "A", Analysis::Linear),
            }],
            vec![],
        );
        let dir = std::env::temp_dir().join(format!("confirm-plan-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        plan.write(&dir).unwrap();
        assert_eq!(ConfirmPlan::read(&dir).unwrap(), Some(plan.clone()));
        assert!(plan.target(Analysis::Linear, "A", Goal::Worst).is_some());
        assert!(plan.target(Analysis::Linear, "A", Goal::Best).is_none());
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(ConfirmPlan::read(&dir).unwrap(), None);
    }
}
