//! How the factor ranking by range changes across situations (the seed's central claim: the
//! wind changes which suspension parameter dominates).

use super::ResponseAnalysis;

/// The rank and range of every factor in every situation, for one analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct RankingComparison {
    pub analysis: String,
    /// Situation names, in design order.
    pub situations: Vec<String>,
    /// `ranks[factor][situation]`, 1 = largest range; `None` when the range is not available.
    pub ranks: Vec<Vec<Option<usize>>>,
    /// `ranges[factor][situation]` in km/h.
    pub ranges: Vec<Vec<Option<f64>>>,
    /// Spearman rank correlation of the rankings of each pair of situations `(a, b, ρ)`:
    /// ρ = 1 − 6 Σ d² / (n (n² − 1)) (Spearman 1904; ranks here have no ties). `None` when
    /// either ranking is incomplete.
    pub spearman: Vec<(String, String, Option<f64>)>,
}

impl RankingComparison {
    pub(crate) fn new(analysis: &str, responses: &[&ResponseAnalysis]) -> RankingComparison {
        let n_factors = responses.first().map_or(0, |r| r.factors.len());
        let situations: Vec<String> = responses.iter().map(|r| r.situation.clone()).collect();
        let ranks: Vec<Vec<Option<usize>>> = (0..n_factors)
            .map(|f| responses.iter().map(|r| r.factors[f].rank).collect())
            .collect();
        let ranges = (0..n_factors)
            .map(|f| responses.iter().map(|r| r.factors[f].range).collect())
            .collect();
        let mut spearman = Vec::new();
        for a in 0..situations.len() {
            for b in (a + 1)..situations.len() {
                let rho = spearman_rho(
                    &ranks.iter().map(|r| r[a]).collect::<Vec<_>>(),
                    &ranks.iter().map(|r| r[b]).collect::<Vec<_>>(),
                );
                spearman.push((situations[a].clone(), situations[b].clone(), rho));
            }
        }
        RankingComparison {
            analysis: analysis.to_string(),
            situations,
            ranks,
            ranges,
            spearman,
        }
    }
}

/// Spearman's ρ of two complete rankings without ties.
pub fn spearman_rho(a: &[Option<usize>], b: &[Option<usize>]) -> Option<f64> {
    let n = a.len();
    if n < 2 || b.len() != n {
        return None;
    }
    let mut d2 = 0.0;
    for (x, y) in a.iter().zip(b) {
        let d = (*x)? as f64 - (*y)? as f64;
        d2 += d * d;
    }
    let n = n as f64;
    Some(1.0 - 6.0 * d2 / (n * (n * n - 1.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_rankings_correlate_one_and_reversed_minus_one() {
        let a: Vec<Option<usize>> = (1..=8).map(Some).collect();
        let rev: Vec<Option<usize>> = (1..=8).rev().map(Some).collect();
        assert!((spearman_rho(&a, &a).unwrap() - 1.0).abs() < 1e-15);
        assert!((spearman_rho(&a, &rev).unwrap() + 1.0).abs() < 1e-15);
    }

    #[test]
    fn incomplete_ranking_has_no_rho() {
        assert_eq!(spearman_rho(&[Some(1), None], &[Some(1), Some(2)]), None);
    }
}
