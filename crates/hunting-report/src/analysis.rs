//! The analyses of an orthogonal design: level means, range analysis (the seed's Figs. 5–8 and
//! 10–13), ANOVA, the larger-is-better S/N ratio, the best level combination, and the ranking
//! of factors across situations.
//!
//! Rules (shown in the report):
//! - A run counts in a mean only when it has a critical speed. Runs that are
//!   `stable_to_limit` ("> limit"), failed or missing are excluded and counted; a level mean
//!   therefore shows its `n`. With any run excluded the level means are not balanced (the
//!   other factors' levels no longer cancel), so they are flagged, and the ANOVA, the best
//!   combination and its prediction — which rely on the balance — are not computed.
//! - Range R = max − min of a factor's level means (range analysis, Taguchi; the seed's §6);
//!   factors are ranked by R, largest first (ties keep factor order).

pub mod anova;
pub mod ranking;

use crate::ReportError;
use crate::results::{Design, Response, Results};
use crate::table::{ResponseColumn, response_column};
pub use anova::{Anova, AnovaRow, AnovaUnavailable};
use hunting_results::{Goal, Prediction, additive_prediction};
pub use ranking::RankingComparison;

/// The mean response at one level of one factor.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelMean {
    /// 1-based level.
    pub level: usize,
    /// The factor's value at this level (design units).
    pub value: f64,
    /// Mean of the runs at this level that have a number; `None` when none has.
    pub mean: Option<f64>,
    /// Runs at this level that have a number.
    pub n: usize,
    /// Runs at this level in the design.
    pub n_planned: usize,
}

/// Level means, range and rank of one factor for one response.
#[derive(Debug, Clone, PartialEq)]
pub struct FactorEffect {
    /// Index into `design.factors`.
    pub factor: usize,
    pub means: Vec<LevelMean>,
    /// max − min of the level means; `None` when a level has no mean.
    pub range: Option<f64>,
    /// 1 = largest range.
    pub rank: Option<usize>,
    /// Level with the largest mean (larger critical speed is better).
    pub best_level: Option<usize>,
}

/// How many runs of a response have a number, and why the others do not.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    pub planned: usize,
    pub numeric: usize,
    pub stable_to_limit: usize,
    pub failed: usize,
    pub missing: usize,
}

impl Counts {
    /// Runs without a number.
    pub fn excluded(&self) -> usize {
        self.planned - self.numeric
    }
}

/// The best level of every factor and the response predicted there from the main effects:
/// ŷ = ȳ + Σ_f (ȳ_f,best − ȳ) (additive main-effects model, Taguchi; Ross 1988 §5).
#[derive(Debug, Clone, PartialEq)]
pub struct BestCombination {
    /// 1-based best level of each factor.
    pub levels: Vec<usize>,
    pub predicted: f64,
    /// The case that runs exactly this combination, if the design has one.
    pub tested_in_case: Option<usize>,
}

/// Everything computed for one response.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseAnalysis {
    /// `linear` or `nonlinear`.
    pub analysis: String,
    /// Situation name, or `S/N` for the signal-to-noise ratio over all situations.
    pub situation: String,
    /// `km/h` for critical speeds, `dB` for S/N ratios.
    pub unit: &'static str,
    pub counts: Counts,
    /// Whether the design is orthogonal and every run has a number.
    pub balanced: bool,
    pub grand_mean: Option<f64>,
    pub factors: Vec<FactorEffect>,
    pub anova: Result<Anova, AnovaUnavailable>,
    /// Only when balanced.
    pub best: Option<BestCombination>,
}

/// All analyses of a results directory.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// Whether every pair of factor columns is orthogonal and levels are equally replicated.
    pub orthogonal: bool,
    /// One per analysis × situation, in design order (analysis-major).
    pub responses: Vec<ResponseAnalysis>,
    /// Larger-is-better S/N over the situations, one per analysis.
    pub signal_noise: Vec<ResponseAnalysis>,
    /// Factor ranks across situations, one per analysis.
    pub rankings: Vec<RankingComparison>,
}

impl Analysis {
    /// The analysis of one response.
    pub fn response(&self, analysis: &str, situation: &str) -> Option<&ResponseAnalysis> {
        self.responses
            .iter()
            .find(|r| r.analysis == analysis && r.situation == situation)
    }
}

/// Runs every analysis on the results (via the polars run table).
pub fn analyse(results: &Results) -> Result<Analysis, ReportError> {
    let df = crate::table::run_table(results)?;
    let design = &results.design;
    let names: Vec<String> = design.factors.iter().map(|f| f.name.clone()).collect();
    let orthogonal = is_orthogonal(design);
    let mut responses = Vec::new();
    let mut signal_noise = Vec::new();
    let mut rankings = Vec::new();
    for analysis in design.critical_speed_analyses() {
        let mut per_situation = Vec::new();
        for s in &design.situations {
            let col = response_column(&df, &names, &s.name, analysis).map_err(|source| {
                ReportError::Table {
                    path: results.dir.join("jobs.jsonl"),
                    source,
                }
            })?;
            let mut counts = Counts {
                planned: col.cases.len(),
                ..Counts::default()
            };
            for &c in &col.cases {
                match results.response(c, &s.name, analysis) {
                    Response::Critical { .. } => counts.numeric += 1,
                    Response::StableToLimit { .. } => counts.stable_to_limit += 1,
                    Response::Failed { .. } => counts.failed += 1,
                    Response::Missing => counts.missing += 1,
                }
            }
            let r = analyse_response(
                design,
                &col,
                orthogonal,
                analysis.as_str(),
                &s.name,
                "km/h",
                counts,
            );
            per_situation.push(col);
            responses.push(r);
        }
        let sn = signal_noise_column(&per_situation);
        let counts = Counts {
            planned: sn.values.len(),
            numeric: sn.values.iter().flatten().count(),
            ..Counts::default()
        };
        signal_noise.push(analyse_response(
            design,
            &sn,
            orthogonal,
            analysis.as_str(),
            "S/N",
            "dB",
            counts,
        ));
        let this: Vec<&ResponseAnalysis> = responses
            .iter()
            .filter(|r| r.analysis == analysis.as_str())
            .collect();
        rankings.push(RankingComparison::new(analysis.as_str(), &this));
    }
    Ok(Analysis {
        orthogonal,
        responses,
        signal_noise,
        rankings,
    })
}

/// The larger-is-better S/N ratio (the contract's, shared with the runner's confirmation).
pub use hunting_results::larger_is_better;

fn signal_noise_column(per_situation: &[ResponseColumn]) -> ResponseColumn {
    let first = &per_situation[0];
    let values = (0..first.cases.len())
        .map(|i| {
            let ys: Vec<Option<f64>> = per_situation.iter().map(|c| c.values[i]).collect();
            larger_is_better(&ys)
        })
        .collect();
    ResponseColumn {
        cases: first.cases.clone(),
        levels: first.levels.clone(),
        values,
    }
}

/// True when every factor's levels are equally replicated and every pair of factors shows each
/// level combination equally often (strength-2 orthogonal array). Only then do the level means
/// of one factor carry no effect of the others, and the ANOVA sums of squares add up.
pub fn is_orthogonal(design: &Design) -> bool {
    let n_runs = design.cases.len();
    let nl: Vec<usize> = design.factors.iter().map(|f| f.levels.len()).collect();
    if n_runs == 0 {
        return false;
    }
    for a in 0..nl.len() {
        for b in (a + 1)..nl.len() {
            if !n_runs.is_multiple_of(nl[a] * nl[b]) {
                return false;
            }
            let want = n_runs / (nl[a] * nl[b]);
            let mut count = vec![0usize; nl[a] * nl[b]];
            for c in &design.cases {
                count[(c.levels[a] - 1) * nl[b] + (c.levels[b] - 1)] += 1;
            }
            if count.iter().any(|&k| k != want) {
                return false;
            }
        }
    }
    // One factor alone: equal replication (implied by the pairs when there are two or more).
    if nl.len() == 1 {
        let mut count = vec![0usize; nl[0]];
        for c in &design.cases {
            count[c.levels[0] - 1] += 1;
        }
        return count.iter().all(|&k| k == count[0]);
    }
    true
}

fn analyse_response(
    design: &Design,
    col: &ResponseColumn,
    orthogonal: bool,
    analysis: &str,
    situation: &str,
    unit: &'static str,
    counts: Counts,
) -> ResponseAnalysis {
    let numeric: Vec<f64> = col.values.iter().flatten().copied().collect();
    let grand_mean =
        (!numeric.is_empty()).then(|| numeric.iter().sum::<f64>() / numeric.len() as f64);
    let balanced = orthogonal && counts.numeric == counts.planned && counts.planned > 0;

    let mut factors: Vec<FactorEffect> = design
        .factors
        .iter()
        .enumerate()
        .map(|(fi, f)| {
            let means: Vec<LevelMean> = (1..=f.levels.len())
                .map(|level| {
                    let mut sum = 0.0;
                    let (mut n, mut n_planned) = (0, 0);
                    for (run, lv) in col.levels.iter().enumerate() {
                        if lv[fi] == level {
                            n_planned += 1;
                            if let Some(y) = col.values[run] {
                                sum += y;
                                n += 1;
                            }
                        }
                    }
                    LevelMean {
                        level,
                        value: f.levels[level - 1],
                        mean: (n > 0).then(|| sum / n as f64),
                        n,
                        n_planned,
                    }
                })
                .collect();
            let all: Option<Vec<f64>> = means.iter().map(|m| m.mean).collect();
            let range = all.as_ref().map(|v| {
                v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                    - v.iter().copied().fold(f64::INFINITY, f64::min)
            });
            let best_level = all.as_ref().map(|v| {
                // First level with the largest mean.
                let mut best = 0;
                for (i, m) in v.iter().enumerate() {
                    if *m > v[best] {
                        best = i;
                    }
                }
                best + 1
            });
            FactorEffect {
                factor: fi,
                means,
                range,
                rank: None,
                best_level,
            }
        })
        .collect();

    let mut order: Vec<usize> = (0..factors.len())
        .filter(|&i| factors[i].range.is_some())
        .collect();
    order.sort_by(|&a, &b| {
        factors[b]
            .range
            .partial_cmp(&factors[a].range)
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    for (rank, &i) in order.iter().enumerate() {
        factors[i].rank = Some(rank + 1);
    }

    let anova = if balanced {
        anova::anova(col, &factors, grand_mean.unwrap_or(0.0))
    } else if !orthogonal {
        Err(AnovaUnavailable::NotOrthogonal)
    } else {
        Err(AnovaUnavailable::RunsWithoutNumber {
            excluded: counts.excluded(),
            planned: counts.planned,
        })
    };

    let best = if balanced {
        grand_mean.and_then(|gm| {
            // The runner's confirmation plans with the same function (hunting_results::confirm).
            let means: Option<Vec<Vec<f64>>> = factors
                .iter()
                .map(|f| f.means.iter().map(|m| m.mean).collect())
                .collect();
            let Prediction { levels, predicted } = additive_prediction(&means?, gm, Goal::Best);
            let tested_in_case = col
                .levels
                .iter()
                .position(|lv| *lv == levels)
                .map(|i| col.cases[i]);
            Some(BestCombination {
                levels,
                predicted,
                tested_in_case,
            })
        })
    } else {
        None
    };

    ResponseAnalysis {
        analysis: analysis.to_string(),
        situation: situation.to_string(),
        unit,
        counts,
        balanced,
        grand_mean,
        factors,
        anova,
        best,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn larger_is_better_of_equal_values_is_twenty_log_y() {
        // η = −10 log10(1/y²) = 20 log10 y when every y is equal.
        let eta = larger_is_better(&[Some(400.0), Some(400.0), Some(400.0)]).unwrap();
        assert!((eta - 20.0 * 400f64.log10()).abs() < 1e-12);
    }

    #[test]
    fn larger_is_better_penalises_spread() {
        // Same arithmetic mean, more spread ⇒ smaller η (the small value dominates 1/y²).
        let even = larger_is_better(&[Some(400.0), Some(400.0)]).unwrap();
        let spread = larger_is_better(&[Some(300.0), Some(500.0)]).unwrap();
        assert!(spread < even);
    }

    #[test]
    fn larger_is_better_needs_every_situation() {
        assert_eq!(larger_is_better(&[Some(400.0), None]), None);
    }
}
