//! Global sensitivity of a Sobol' sampling design (issue 31): for every analysis × situation,
//! first-order and total Sobol' indices per factor with bootstrap intervals, and the share of
//! the variance that is interaction, from the critical speeds in case order
//! (`hunting_sensitivity::sobol_indices`: Saltelli et al. 2010 and Jansen 1999).
//!
//! A job that failed, is missing, or found no crossing below its search limit has no number:
//! it is a missing response, and the estimator drops, for each factor, the base rows whose
//! f(A), f(B) or f(AB_i) is missing (`SobolIndices::excluded` counts them).

use hunting_results::Analysis;
use hunting_sensitivity::{
    Bootstrap, PairInteraction, SaltelliLayout, SobolIndices, sobol_indices,
};

use crate::results::Results;

/// The indices of one response.
#[derive(Debug, Clone)]
pub struct ResponseIndices {
    pub analysis: Analysis,
    pub situation: String,
    /// The indices, or why they could not be estimated.
    pub indices: Result<SobolIndices, String>,
    /// Jobs without a number (failed, missing or stable to the limit).
    pub missing: usize,
}

/// The indices of every analysis × situation of a Sobol' design; empty for any other design.
pub fn sobol_responses(results: &Results) -> Vec<ResponseIndices> {
    let d = &results.design;
    let Some(s) = d.sampling.as_ref().filter(|s| s.method == "sobol") else {
        return Vec::new();
    };
    let Some(n) = s.n else {
        return Vec::new();
    };
    let layout = match SaltelliLayout::new(d.factors.len(), n) {
        Ok(l) => l,
        Err(e) => {
            return vec![ResponseIndices {
                analysis: Analysis::Linear,
                situation: String::new(),
                indices: Err(format!("the design's Saltelli layout: {e}")),
                missing: 0,
            }];
        }
    };
    let mut out = Vec::new();
    for analysis in d.critical_speed_analyses() {
        for situation in &d.situations {
            let responses: Vec<Option<f64>> = (1..=layout.rows())
                .map(|case| {
                    results
                        .response(case, &situation.name, analysis)
                        .speed_kmh()
                })
                .collect();
            let missing = responses.iter().filter(|r| r.is_none()).count();
            out.push(ResponseIndices {
                analysis,
                situation: situation.name.clone(),
                indices: sobol_indices(&layout, &responses, &Bootstrap::default())
                    .map_err(|e| e.to_string()),
                missing,
            });
        }
    }
    out
}

/// The pair whose interaction share (`PairInteraction`) is the largest, if any has an estimate.
pub fn strongest_pair(ix: &SobolIndices) -> Option<&PairInteraction> {
    ix.pairs
        .iter()
        .filter(|p| p.share.is_some())
        .max_by(|a, b| {
            let v = |p: &PairInteraction| p.share.map_or(f64::NEG_INFINITY, |e| e.value);
            v(a).total_cmp(&v(b))
        })
}

/// The two-factor interaction plot of `pair` for one response (Montgomery, *Design and
/// Analysis of Experiments*, 8th ed., §5.3): the mean critical speed over `BINS` equal-count
/// bins of the first factor, one line for the runs whose second factor lies below its median
/// and one for those above. Parallel lines mean no interaction; the spread between their slopes
/// is what the pair's share measures. From the blocks A and B of Saltelli's layout (cases
/// 1..2N), the two independent samples of the whole cube; runs without a number are left out.
/// Each line is (the first factor's bin mean in its SI unit, the mean speed in km/h).
pub fn interaction_profile(
    results: &Results,
    analysis: Analysis,
    situation: &str,
    pair: [usize; 2],
) -> Option<[Vec<(f64, f64)>; 2]> {
    let d = &results.design;
    let n = d.sampling.as_ref()?.n?;
    let value = |case: usize, factor: usize| -> Option<f64> {
        let c = d.cases.get(case - 1)?;
        let level = *c.levels.get(factor)?;
        d.factors
            .get(factor)?
            .levels
            .get(level.checked_sub(1)?)
            .copied()
    };
    let mut runs: Vec<(f64, f64, f64)> = (1..=2 * n)
        .filter_map(|case| {
            let y = results.response(case, situation, analysis).speed_kmh()?;
            Some((value(case, pair[0])?, value(case, pair[1])?, y))
        })
        .collect();
    // At least two runs in every bin of each half (2 halves × BINS bins × 2): a bin mean of
    // one run would be that run's number, not a mean.
    if runs.len() < 4 * BINS {
        return None;
    }
    let mut second: Vec<f64> = runs.iter().map(|r| r.1).collect();
    second.sort_by(f64::total_cmp);
    let median = second[second.len() / 2];
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let lines = [false, true].map(|above| {
        let side: Vec<&(f64, f64, f64)> =
            runs.iter().filter(|r| (r.1 >= median) == above).collect();
        (0..BINS)
            .filter_map(|b| {
                let bin = &side[b * side.len() / BINS..(b + 1) * side.len() / BINS];
                (!bin.is_empty()).then(|| {
                    let k = bin.len() as f64;
                    (
                        bin.iter().map(|r| r.0).sum::<f64>() / k,
                        bin.iter().map(|r| r.2).sum::<f64>() / k,
                    )
                })
            })
            .collect()
    });
    Some(lines)
}

/// Bins of the first factor in [`interaction_profile`]: five, so that each point of a line
/// averages 2N/10 runs (51 at N = 256, 12 at N = 64).
pub const BINS: usize = 5;

/// An orthogonal-array study of the same factors read beside a Sobol' design
/// (`hunting report DIR --beside OTHER`): its range analysis, whose ranking the Sobol' section
/// sets next to the total indices.
#[derive(Debug, Clone)]
pub struct Beside {
    /// The other study's results (its design names the factors and their levels).
    pub results: Results,
    /// Its range analysis.
    pub analysis: crate::Analysis,
}

/// One factor of a ranking set beside another.
#[derive(Debug, Clone, PartialEq)]
pub struct RankBeside {
    /// The factor, 0-based in the Sobol' design.
    pub factor: usize,
    /// Its total index S_Ti and rank by it (1 = largest) among the matched factors.
    pub total: f64,
    pub total_rank: usize,
    /// Its range R in the other study (km/h) and rank by it among the matched factors.
    pub range: Option<f64>,
    pub range_rank: Option<usize>,
}

/// The factors of this Sobol' design that the other study varies too (the same model
/// parameter), ranked by S_Ti here and by the range R there, for one response; with Spearman's
/// ρ of the two rankings when both are complete. `Err` says why there is no comparison (no
/// common factor, or the other study lacks this analysis × situation).
pub fn ranking_beside(
    results: &Results,
    analysis: Analysis,
    situation: &str,
    ix: &SobolIndices,
    beside: &Beside,
) -> Result<(Vec<RankBeside>, Option<f64>), String> {
    let other = &beside.results.design;
    let response = beside
        .analysis
        .responses
        .iter()
        .find(|r| r.analysis == analysis.as_str() && r.situation == situation)
        .ok_or_else(|| {
            format!(
                "{} has no {} critical speed in situation {situation}",
                other.name,
                analysis.as_str()
            )
        })?;
    // (factor here, its effect there)
    let matched: Vec<(usize, &crate::analysis::FactorEffect)> = results
        .design
        .factors
        .iter()
        .enumerate()
        .filter_map(|(i, f)| {
            let j = other
                .factors
                .iter()
                .position(|g| g.parameter == f.parameter)?;
            Some((i, response.factors.iter().find(|e| e.factor == j)?))
        })
        .collect();
    if matched.is_empty() {
        return Err(format!("{} varies none of these factors", other.name));
    }
    let rank_by = |key: &dyn Fn(usize) -> Option<f64>| -> Vec<Option<usize>> {
        let mut order: Vec<usize> = (0..matched.len()).filter(|&m| key(m).is_some()).collect();
        order.sort_by(|&a, &b| key(b).unwrap_or(0.0).total_cmp(&key(a).unwrap_or(0.0)));
        let mut ranks = vec![None; matched.len()];
        for (rank, m) in order.into_iter().enumerate() {
            ranks[m] = Some(rank + 1);
        }
        ranks
    };
    let totals = rank_by(&|m| Some(ix.total[matched[m].0].value));
    let ranges = rank_by(&|m| matched[m].1.range);
    let rho = crate::analysis::ranking::spearman_rho(&totals, &ranges);
    let rows = matched
        .iter()
        .enumerate()
        .map(|(m, &(i, effect))| RankBeside {
            factor: i,
            total: ix.total[i].value,
            total_rank: totals[m].expect("every total is ranked"),
            range: effect.range,
            range_rank: ranges[m],
        })
        .collect();
    Ok((rows, rho))
}
