//! The findings a reviewer comes for, computed from the results and the analyses: per
//! analysis and situation the critical speeds' mean, lowest and highest case, the crosswind's
//! effect against the situation without wind, the dominant factors, and the best level
//! combination's confirmation runs (when the results record any).
//!
//! Only runs with a critical speed enter the statistics; the others (stable to the search
//! limit, failed, missing) are counted and reported beside them, never guessed.

use crate::analysis::{Analysis, Counts, ResponseAnalysis};
use crate::results::{Goal, Response, Results, Situation};
use hunting_results::larger_is_better;

/// How many dominant factors the findings list per response.
pub const DOMINANT_FACTORS: usize = 3;

/// One case's critical speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseSpeed {
    pub case: usize,
    /// km/h.
    pub speed_kmh: f64,
}

/// The change of the critical speed from the situation without wind to a windy one.
///
/// Paired over the cases that have a number in both situations, so that a run missing in
/// one situation does not shift the difference: Δ = mean over those cases of
/// (y_wind − y_reference); with every run present this is the difference of the two means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindEffect {
    /// Δ in km/h (negative: the wind lowers the critical speed).
    pub delta_kmh: f64,
    /// Δ relative to the reference mean over the same cases, in percent.
    pub percent: f64,
    /// Cases with a number in both situations.
    pub pairs: usize,
}

/// The critical speeds of one analysis in one situation.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedSummary {
    pub analysis: String,
    pub situation: String,
    pub counts: Counts,
    /// Mean over the runs with a number, km/h.
    pub mean_kmh: Option<f64>,
    /// The lowest critical speed: the worst case (for the nonlinear speed the safety-relevant
    /// one).
    pub lowest: Option<CaseSpeed>,
    /// The highest critical speed: the best case.
    pub highest: Option<CaseSpeed>,
    /// `None` for the reference situation itself, or when there is none.
    pub wind_effect: Option<WindEffect>,
}

/// One of a response's dominant factors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DominantFactor {
    /// Index into `design.factors`.
    pub factor: usize,
    /// 1 = largest range.
    pub rank: usize,
    /// Range R of the level means (km/h, or dB for S/N).
    pub range: f64,
    /// ANOVA contribution in percent, when the ANOVA was computed.
    pub contribution_percent: Option<f64>,
    /// ANOVA p-value, when defined.
    pub p: Option<f64>,
}

/// The dominant factors of one response, largest range first.
#[derive(Debug, Clone, PartialEq)]
pub struct Dominant {
    pub analysis: String,
    /// Situation name, or `S/N`.
    pub situation: String,
    pub unit: &'static str,
    /// Whether every run has a number (otherwise the ranges mix in other factors' effects).
    pub balanced: bool,
    pub factors: Vec<DominantFactor>,
}

/// A confirmation run: a level combination the additive model predicts, run for real.
#[derive(Debug, Clone, PartialEq)]
pub struct Confirmation {
    pub analysis: String,
    pub situation: String,
    /// Predicted best or worst.
    pub goal: Goal,
    /// 1-based level of each factor.
    pub levels: Vec<usize>,
    /// The additive model's prediction, km/h.
    pub predicted_kmh: f64,
    /// The case of the array with this combination, if any.
    pub tested_in_case: Option<usize>,
    /// What the run gave.
    pub computed: Response,
}

impl Confirmation {
    /// The additive model's error, computed − predicted, km/h (when the run has a number).
    pub fn error_kmh(&self) -> Option<f64> {
        self.computed.speed_kmh().map(|v| v - self.predicted_kmh)
    }
}

/// A confirmation of an analysis's S/N over the situations: the predicted combination run in
/// every situation, η computed from those runs.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalNoiseConfirmation {
    pub analysis: String,
    pub goal: Goal,
    /// 1-based level of each factor.
    pub levels: Vec<usize>,
    /// The additive model's prediction of η, dB.
    pub predicted_db: f64,
    /// The case of the array with this combination, if any.
    pub tested_in_case: Option<usize>,
    /// What the run gave in each situation, in design order.
    pub computed: Vec<Response>,
}

impl SignalNoiseConfirmation {
    /// η of the runs, dB, when every situation has a critical speed.
    pub fn computed_db(&self) -> Option<f64> {
        let ys: Vec<Option<f64>> = self.computed.iter().map(Response::speed_kmh).collect();
        larger_is_better(&ys)
    }

    /// The additive model's error, η_run − η_predicted, dB.
    pub fn error_db(&self) -> Option<f64> {
        self.computed_db().map(|v| v - self.predicted_db)
    }
}

/// A response the runner made no prediction for, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Unconfirmed {
    pub analysis: String,
    pub situation: String,
    pub reason: String,
}

/// Everything the first screen of the report shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Findings {
    /// The situation without aerodynamic load that the wind effects refer to: the first
    /// situation with no crosswind (or a crosswind of 0 m/s). `None` when every situation has
    /// wind.
    pub reference: Option<String>,
    /// One per analysis × situation, analysis-major (design order).
    pub speeds: Vec<SpeedSummary>,
    /// One per analysis × situation, then the S/N of each analysis.
    pub dominant: Vec<Dominant>,
    /// Confirmation runs of predicted combinations (`hunting run --confirm`), in the plan's
    /// order; empty when the run had none.
    pub confirmations: Vec<Confirmation>,
    /// Confirmation runs of the S/N's predicted combinations.
    pub signal_noise_confirmations: Vec<SignalNoiseConfirmation>,
    /// Responses the confirmation run could not predict, with the runner's reason.
    pub unconfirmed: Vec<Unconfirmed>,
}

impl Findings {
    /// Computes the findings.
    pub fn new(results: &Results, analysis: &Analysis) -> Findings {
        let d = &results.design;
        let reference = d
            .situations
            .iter()
            .find(|s| is_without_wind(s))
            .map(|s| s.name.clone());
        let mut speeds = Vec::new();
        for a in d.critical_speed_analyses() {
            let numbers = |s: &str| -> Vec<(usize, Option<f64>)> {
                d.cases
                    .iter()
                    .map(|c| (c.case, results.response(c.case, s, a).speed_kmh()))
                    .collect()
            };
            let reference_numbers = reference.as_deref().map(numbers);
            for s in &d.situations {
                let ys = numbers(&s.name);
                let with: Vec<CaseSpeed> = ys
                    .iter()
                    .filter_map(|&(case, y)| y.map(|speed_kmh| CaseSpeed { case, speed_kmh }))
                    .collect();
                let mean_kmh = (!with.is_empty())
                    .then(|| with.iter().map(|c| c.speed_kmh).sum::<f64>() / with.len() as f64);
                // First case wins a tie, so the choice is reproducible.
                let lowest = with
                    .iter()
                    .copied()
                    .reduce(|a, b| if b.speed_kmh < a.speed_kmh { b } else { a });
                let highest = with
                    .iter()
                    .copied()
                    .reduce(|a, b| if b.speed_kmh > a.speed_kmh { b } else { a });
                let wind_effect = match (&reference, &reference_numbers) {
                    (Some(r), Some(base)) if *r != s.name => wind_effect(base, &ys),
                    _ => None,
                };
                let counts = analysis
                    .response(a.as_str(), &s.name)
                    .map_or_else(|| count(results, a, &s.name), |r| r.counts);
                speeds.push(SpeedSummary {
                    analysis: a.as_str().to_string(),
                    situation: s.name.clone(),
                    counts,
                    mean_kmh,
                    lowest,
                    highest,
                    wind_effect,
                });
            }
        }
        let dominant = analysis
            .responses
            .iter()
            .chain(&analysis.signal_noise)
            .map(dominant)
            .collect();
        let signal_noise_confirmations = results.confirm.as_ref().map_or_else(Vec::new, |run| {
            run.plan
                .signal_noise
                .iter()
                .map(|t| SignalNoiseConfirmation {
                    analysis: t.analysis.as_str().to_string(),
                    goal: t.goal,
                    levels: t.levels.clone(),
                    predicted_db: t.predicted_db,
                    tested_in_case: t.tested_in_case,
                    computed: t
                        .job_ids
                        .iter()
                        .map(|id| Response::of(run.records.get(id)))
                        .collect(),
                })
                .collect()
        });
        let (confirmations, unconfirmed) = match &results.confirm {
            None => (Vec::new(), Vec::new()),
            Some(run) => (
                run.plan
                    .targets
                    .iter()
                    .map(|t| Confirmation {
                        analysis: t.analysis.as_str().to_string(),
                        situation: t.situation.clone(),
                        goal: t.goal,
                        levels: t.levels.clone(),
                        predicted_kmh: t.predicted_kmh,
                        tested_in_case: t.tested_in_case,
                        computed: run.response(t),
                    })
                    .collect(),
                run.plan
                    .skipped
                    .iter()
                    .map(|s| Unconfirmed {
                        analysis: s.analysis.as_str().to_string(),
                        situation: s.situation.clone(),
                        reason: s.reason.clone(),
                    })
                    .collect(),
            ),
        };
        Findings {
            reference,
            speeds,
            dominant,
            confirmations,
            signal_noise_confirmations,
            unconfirmed,
        }
    }

    /// The summary of one analysis in one situation.
    pub fn speed(&self, analysis: &str, situation: &str) -> Option<&SpeedSummary> {
        self.speeds
            .iter()
            .find(|s| s.analysis == analysis && s.situation == situation)
    }
}

/// No aerodynamic load, or a crosswind of exactly 0 m/s.
pub fn is_without_wind(s: &Situation) -> bool {
    s.crosswind_ms.is_none_or(|w| w == 0.0)
}

fn wind_effect(base: &[(usize, Option<f64>)], wind: &[(usize, Option<f64>)]) -> Option<WindEffect> {
    let pairs: Vec<(f64, f64)> = base
        .iter()
        .zip(wind)
        .filter_map(|(&(_, b), &(_, w))| Some((b?, w?)))
        .collect();
    if pairs.is_empty() {
        return None;
    }
    let n = pairs.len() as f64;
    let delta_kmh = pairs.iter().map(|(b, w)| w - b).sum::<f64>() / n;
    let base_mean = pairs.iter().map(|(b, _)| b).sum::<f64>() / n;
    Some(WindEffect {
        delta_kmh,
        percent: 100.0 * delta_kmh / base_mean,
        pairs: pairs.len(),
    })
}

fn count(results: &Results, analysis: hunting_results::Analysis, situation: &str) -> Counts {
    let mut c = Counts::default();
    for case in &results.design.cases {
        c.planned += 1;
        match results.response(case.case, situation, analysis) {
            Response::Critical { .. } => c.numeric += 1,
            Response::StableToLimit { .. } => c.stable_to_limit += 1,
            Response::Failed { .. } => c.failed += 1,
            Response::Missing => c.missing += 1,
        }
    }
    c
}

fn dominant(r: &ResponseAnalysis) -> Dominant {
    let mut factors: Vec<DominantFactor> = r
        .factors
        .iter()
        .filter_map(|fe| {
            let row = r
                .anova
                .as_ref()
                .ok()
                .and_then(|t| t.rows.iter().find(|row| row.factor == fe.factor));
            Some(DominantFactor {
                factor: fe.factor,
                rank: fe.rank?,
                range: fe.range?,
                contribution_percent: row.map(|row| row.contribution_percent),
                p: row.and_then(|row| row.p),
            })
        })
        .collect();
    factors.sort_by_key(|f| f.rank);
    factors.truncate(DOMINANT_FACTORS);
    Dominant {
        analysis: r.analysis.clone(),
        situation: r.situation.clone(),
        unit: r.unit,
        balanced: r.balanced,
        factors,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wind_effect_is_paired_over_cases_with_both_numbers() {
        // Case 2 lacks the windy number: only cases 1 and 3 pair, Δ = ((90−100) + (270−300))/2.
        let base = [(1, Some(100.0)), (2, Some(200.0)), (3, Some(300.0))];
        let wind = [(1, Some(90.0)), (2, None), (3, Some(270.0))];
        let e = wind_effect(&base, &wind).unwrap();
        assert_eq!(e.pairs, 2);
        assert!((e.delta_kmh + 20.0).abs() < 1e-12);
        // Relative to the reference mean over the same cases, (100 + 300)/2 = 200: −10 %.
        assert!((e.percent + 10.0).abs() < 1e-12);
    }

    #[test]
    fn no_pairs_no_wind_effect() {
        assert_eq!(wind_effect(&[(1, None)], &[(1, Some(3.0))]), None);
    }
}
