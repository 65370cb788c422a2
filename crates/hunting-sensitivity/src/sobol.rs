//! Sobol' indices from the responses of a Saltelli sample: first-order indices by Saltelli et
//! al. 2010, total indices by Jansen 1999, the interaction share, and bootstrap percentile
//! intervals for all of them.
//!
//! With f(A)_j, f(B)_j and f(AB_i)_j the responses of base row j of the blocks A, B and AB_i
//! (A with column i from B; [`SaltelliLayout`]), and V(Y) the variance of the response
//! (Sobol' 1993, "Sensitivity estimates for nonlinear mathematical models", Math. Model.
//! Comput. Exp. 1; Sobol' 2001, Math. Comput. Simul. 55):
//!
//! - first-order index S_i = V_i / V(Y), V_i = V(E(Y | X_i)) ≈ (1/N) Σ_j f(B)_j (f(AB_i)_j − f(A)_j)
//!   (Saltelli et al. 2010, Comput. Phys. Commun. 181, Table 2, estimator (b));
//! - total index S_Ti = E_i / V(Y), E_i = E(V(Y | X_~i)) ≈ (1/2N) Σ_j (f(A)_j − f(AB_i)_j)²
//!   (Jansen 1999, "Analysis of variance designs for model output", Comput. Phys. Commun. 117;
//!   Saltelli et al. 2010, Table 2, estimator (f), the one that paper recommends);
//! - V(Y) ≈ the variance of the 2M values f(A)_j and f(B)_j of the usable rows (denominator 2M);
//! - interaction share 1 − Σ_i S_i: the part of V(Y) that no factor explains alone
//!   (Saltelli et al. 2008, *Global Sensitivity Analysis: The Primer*, ch. 4);
//! - the pair's interaction Υ_ij = Σ_{u ⊇ {i,j}} V_u / V(Y), every term of the variance's
//!   ANOVA decomposition that holds both factors (the "superset importance" of {i, j}: Liu &
//!   Owen 2006, "Estimating mean dimensionality of analysis of variance decompositions",
//!   J. Am. Stat. Assoc. 101), ≈ (1/N) Σ_j (f(A)_j − f(AB_i)_j)(f(A)_j − f(AB_k)_j) / V(Y) for
//!   the pair (i, k), from the same runs. Why: A and AB_i share every column but i, so
//!   E(f(A) f(AB_i)) = V(Y) − E_i + f0²; AB_i and AB_k share every column but i and k, so
//!   E(f(AB_i) f(AB_k)) = V(Y) − E_ik + f0² with E_ik = E(V(Y | X_~ik)); expanding the product,
//!   its mean is E_i + E_k − E_ik, which counts every term holding i or k once and subtracts
//!   those holding either: what is left holds both (Saltelli 2002, "Making best use of model
//!   evaluations to compute sensitivity indices", Comput. Phys. Commun. 145, on reusing the
//!   AB_i blocks for pairs of factors). It is the part of S_Ti and of S_Tk that the pair
//!   shares; for the Ishigami function Υ_13 = V13/V(Y) = S_T1 − S_1.
//!
//! f(B)_j in the first-order sum is centred by c, the mean of the usable f(A) and f(B) values.
//! Since E(f(AB_i) − f(A)) = 0 this leaves the estimator's expectation as it is, and it removes
//! the term c · Σ_j (f(AB_i)_j − f(A)_j), whose noise grows with c² (Sobol' 2001 on the loss of
//! accuracy when the mean f0 is large): a critical speed of 400 km/h varying by ±50 km/h would
//! otherwise lose most of its digits there. c is fixed from the whole sample, also inside the
//! bootstrap.
//!
//! ## Missing responses
//!
//! A response is `None` when its job failed or found no crossing. Base row j enters the
//! variance only when f(A)_j and f(B)_j are both present (the `rows_used`), and factor i's
//! indices only when f(AB_i)_j is present too; each factor counts the base rows it could not use
//! (`excluded`). This is listwise deletion per factor: a missing speed is not replaced, because
//! any value put in its place ("no crossing below the scan's top speed", a mean, a neighbour's)
//! would be a made-up response that the indices then apportion. The indices are therefore those
//! of the response where it exists; many exclusions for one factor mean that factor drives the
//! response out of existence, which the report should say, not hide.
//!
//! ## Intervals
//!
//! Percentile bootstrap (Efron & Tibshirani 1993, *An Introduction to the Bootstrap*, ch. 13;
//! as used for Sobol' indices by Archer, Saltelli & Sobol' 1997, J. Stat. Comput. Simul. 58):
//! the M usable base rows are resampled with replacement, each with all its responses, and
//! every index is estimated again from the resample. The interval's ends are the
//! (1 ± confidence)/2 quantiles of those estimates (linear interpolation between order
//! statistics: Hyndman & Fan 1996, definition 7). Each row's terms are computed once; a
//! resample only adds them up, so it allocates nothing.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::{SaltelliLayout, SensitivityError};

/// An estimated index with its bootstrap percentile interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The estimate from all usable rows (dimensionless, a share of V(Y)).
    pub value: f64,
    /// The interval's lower end.
    pub low: f64,
    /// The interval's upper end.
    pub high: f64,
}

impl Estimate {
    /// Whether `x` lies in the closed interval [low, high].
    pub fn contains(&self, x: f64) -> bool {
        self.low <= x && x <= self.high
    }

    /// The interval's width, high − low.
    pub fn width(&self) -> f64 {
        self.high - self.low
    }
}

/// The interaction of one pair of factors: the share of V(Y) in every term that holds both
/// (module docs, Liu & Owen 2006's superset importance).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairInteraction {
    /// The two factors (0-based, the first below the second).
    pub factors: [usize; 2],
    /// The estimate with its interval; `None` when no base row had f(AB_i) and f(AB_k) both.
    pub share: Option<Estimate>,
    /// The base rows it rests on.
    pub rows: usize,
}

/// The Sobol' indices of one response, factor by factor in the design's factor order (0-based).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SobolIndices {
    /// First-order indices S_i (Saltelli et al. 2010, Table 2 (b)).
    pub first: Vec<Estimate>,
    /// Total indices S_Ti (Jansen 1999; Saltelli et al. 2010, Table 2 (f)).
    pub total: Vec<Estimate>,
    /// The interaction share 1 − Σ S_i.
    pub interaction: Estimate,
    /// Every pair's interaction, pairs (0, 1), (0, 2), …, (k − 2, k − 1).
    #[serde(default)]
    pub pairs: Vec<PairInteraction>,
    /// The base rows N of the sample.
    pub base_rows: usize,
    /// The base rows with f(A) and f(B) both present: those of V(Y) and of the resampling.
    pub rows_used: usize,
    /// Per factor, the base rows its indices could not use (f(A), f(B) or f(AB_i) missing);
    /// factor i's indices rest on `base_rows − excluded[i]` rows.
    pub excluded: Vec<usize>,
    /// The intervals' confidence level (0.95 for 95 %).
    pub confidence: f64,
    /// The bootstrap resamples drawn.
    pub resamples: usize,
}

/// How the bootstrap intervals are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bootstrap {
    /// Resamples drawn. Default 1000: enough for the 2.5 % and 97.5 % quantiles to be steady to
    /// a few per cent of the interval's width (Efron & Tibshirani 1993, ch. 19, recommend ≥ 1000
    /// for percentile intervals).
    pub resamples: usize,
    /// Confidence level, strictly between 0 and 1. Default 0.95.
    pub confidence: f64,
    /// Seed of the resampling's ChaCha8 stream. Default 0: any fixed value; the intervals move
    /// with it only by the bootstrap's own Monte Carlo noise.
    pub seed: u64,
}

impl Default for Bootstrap {
    fn default() -> Self {
        Bootstrap {
            resamples: 1000,
            confidence: 0.95,
            seed: 0,
        }
    }
}

/// The Sobol' indices of the `responses` to the Saltelli sample of `layout`, in its row order
/// (blocks A, B, AB(0), …, AB(k − 1)), `None` for a missing response. See the module comment
/// for the estimators, the treatment of missing responses and the intervals. Deterministic:
/// the same inputs give the same result bit for bit.
pub fn sobol_indices(
    layout: &SaltelliLayout,
    responses: &[Option<f64>],
    bootstrap: &Bootstrap,
) -> Result<SobolIndices, SensitivityError> {
    if bootstrap.resamples == 0 {
        return Err(SensitivityError::NoResamples);
    }
    let confidence = bootstrap.confidence;
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(SensitivityError::Confidence { confidence });
    }
    if responses.len() != layout.rows() {
        return Err(SensitivityError::ResponseCount {
            expected: layout.rows(),
            found: responses.len(),
        });
    }
    if let Some((row, value)) = responses
        .iter()
        .enumerate()
        .find_map(|(row, y)| y.filter(|v| !v.is_finite()).map(|v| (row, v)))
    {
        return Err(SensitivityError::NonFiniteResponse { row, value });
    }

    let terms = RowTerms::new(layout, responses)?;
    let (k, m) = (terms.factors, terms.rows);

    // The point estimate: every usable row once.
    let mut sums = vec![0.0; terms.stride];
    for row in terms.values.chunks_exact(terms.stride) {
        add(&mut sums, row);
    }
    let counts = &sums[2 + 2 * k..2 + 3 * k];
    if let Some(factor) = counts.iter().position(|&c| c == 0.0) {
        return Err(SensitivityError::FactorWithoutRows { factor });
    }
    let excluded = counts
        .iter()
        .map(|&c| layout.base_rows() - c as usize)
        .collect();
    let v = variance(&sums, m);
    // Not above zero (rounding of equal values) or NaN: every index would be 0/0.
    if v.is_nan() || v <= 0.0 {
        return Err(SensitivityError::ZeroVariance { values: 2 * m });
    }
    let estimates = 2 * k + 1 + terms.pairs.len();
    let pair_rows: Vec<usize> = sums[2 + 3 * k + terms.pairs.len()..]
        .iter()
        .map(|&c| c as usize)
        .collect();
    let mut point = vec![0.0; estimates];
    indices(&sums, m, k, &mut point);

    // The bootstrap: estimate r of index t at draws[t * resamples + r].
    let resamples = bootstrap.resamples;
    let mut draws = vec![0.0; estimates * resamples];
    let mut rng = ChaCha8Rng::seed_from_u64(bootstrap.seed);
    let mut estimate = vec![0.0; estimates];
    for r in 0..resamples {
        sums.fill(0.0);
        for _ in 0..m {
            let j = rng.random_range(0..m);
            add(
                &mut sums,
                &terms.values[j * terms.stride..(j + 1) * terms.stride],
            );
        }
        indices(&sums, m, k, &mut estimate);
        for (t, &v) in estimate.iter().enumerate() {
            draws[t * resamples + r] = v;
        }
    }

    let tail = (1.0 - confidence) / 2.0;
    let mut out = Vec::with_capacity(estimates);
    for (t, column) in draws.chunks_exact_mut(resamples).enumerate() {
        // A resample can leave an index 0/0 (none of a factor's rows drawn, or all drawn rows
        // equal): it has no estimate there, and the quantiles come from the others.
        let mut finite: Vec<f64> = column.iter().copied().filter(|v| v.is_finite()).collect();
        finite.sort_by(f64::total_cmp);
        out.push(
            (!finite.is_empty() && point[t].is_finite()).then(|| Estimate {
                value: point[t],
                low: quantile(&finite, tail),
                high: quantile(&finite, 1.0 - tail),
            }),
        );
    }
    let pairs = out
        .split_off(2 * k + 1)
        .into_iter()
        .zip(&terms.pairs)
        .zip(pair_rows)
        .map(|((share, &factors), rows)| PairInteraction {
            factors,
            share,
            rows,
        })
        .collect();
    // The single-factor indices and the interaction share must all have an estimate.
    let mut out = out
        .into_iter()
        .collect::<Option<Vec<Estimate>>>()
        .ok_or(SensitivityError::BootstrapDegenerate { resamples })?;
    let interaction = out.pop().expect("2k + 1 estimates");
    let total = out.split_off(k);
    Ok(SobolIndices {
        first: out,
        total,
        interaction,
        pairs,
        base_rows: layout.base_rows(),
        rows_used: m,
        excluded,
        confidence,
        resamples,
    })
}

/// The per-row terms of the estimators, for the M usable base rows, row-major with `stride`
/// = 2 + 3k + 2P values per row (P = k(k − 1)/2 pairs):
/// `[a + b, a² + b², p_0 … p_{k−1}, q_0 … q_{k−1}, w_0 … w_{k−1}, t_0 … t_{P−1}, v_0 … v_{P−1}]`
/// with a = f(A) − c, b = f(B) − c, p_i = b (f(AB_i) − f(A)) (Saltelli 2010 (b)),
/// q_i = (f(A) − f(AB_i))² (Jansen 1999) and w_i = 1 when f(AB_i) is present (p_i = q_i =
/// w_i = 0 when it is not), and for pair (i, k) t = (f(A) − f(AB_i))(f(A) − f(AB_k)) and
/// v = 1 when both are present (module docs). Summing rows then gives every sum the
/// estimators need, the counts included.
struct RowTerms {
    factors: usize,
    rows: usize,
    stride: usize,
    pairs: Vec<[usize; 2]>,
    values: Vec<f64>,
}

impl RowTerms {
    fn new(layout: &SaltelliLayout, responses: &[Option<f64>]) -> Result<Self, SensitivityError> {
        let (k, n) = (layout.factors(), layout.base_rows());
        // Blocks are contiguous runs of N rows (SaltelliLayout): A, B, AB(0), …
        let block = |b: usize| &responses[b * n..(b + 1) * n];
        let (ya, yb) = (block(0), block(1));
        let usable: Vec<usize> = (0..n)
            .filter(|&j| ya[j].is_some() && yb[j].is_some())
            .collect();
        let m = usable.len();
        if m < 2 {
            return Err(SensitivityError::TooFewRows {
                usable: m,
                base_rows: n,
            });
        }
        let values = || usable.iter().flat_map(|&j| [ya[j], yb[j]]).flatten();
        if values().all(|v| v == ya[usable[0]].unwrap_or_default()) {
            return Err(SensitivityError::ZeroVariance { values: 2 * m });
        }
        let c = usable
            .iter()
            .map(|&j| ya[j].unwrap_or_default() + yb[j].unwrap_or_default())
            .sum::<f64>()
            / (2 * m) as f64;
        let pairs: Vec<[usize; 2]> = (0..k)
            .flat_map(|i| (i + 1..k).map(move |l| [i, l]))
            .collect();
        let p = pairs.len();
        let stride = 2 + 3 * k + 2 * p;
        let mut values = vec![0.0; m * stride];
        for (row, &j) in values.chunks_exact_mut(stride).zip(&usable) {
            let (fa, fb) = (ya[j].unwrap_or_default(), yb[j].unwrap_or_default());
            let (a, b) = (fa - c, fb - c);
            row[0] = a + b;
            row[1] = a * a + b * b;
            for i in 0..k {
                if let Some(fab) = block(2 + i)[j] {
                    row[2 + i] = b * (fab - fa);
                    row[2 + k + i] = (fa - fab) * (fa - fab);
                    row[2 + 2 * k + i] = 1.0;
                }
            }
            for (t, &[i, l]) in pairs.iter().enumerate() {
                if let (Some(fi), Some(fl)) = (block(2 + i)[j], block(2 + l)[j]) {
                    row[2 + 3 * k + t] = (fa - fi) * (fa - fl);
                    row[2 + 3 * k + p + t] = 1.0;
                }
            }
        }
        Ok(RowTerms {
            factors: k,
            rows: m,
            stride,
            pairs,
            values,
        })
    }
}

/// Adds one row's terms to the running sums.
#[inline]
fn add(sums: &mut [f64], row: &[f64]) {
    for (s, &v) in sums.iter_mut().zip(row) {
        *s += v;
    }
}

/// The 2k + 1 + P indices (S_0 … S_{k−1}, S_T0 … S_T{k−1}, 1 − Σ S_i, the P pairs' Υ) from the
/// sums of `m` rows' terms ([`RowTerms`]). An index with no rows, or a zero variance, comes
/// out non-finite.
fn indices(sums: &[f64], m: usize, k: usize, out: &mut [f64]) {
    let variance = variance(sums, m);
    let mut explained = 0.0;
    for i in 0..k {
        let rows = sums[2 + 2 * k + i];
        // Saltelli et al. 2010, Table 2 (b): V_i ≈ (1/N) Σ f(B) (f(AB_i) − f(A)).
        let first = sums[2 + i] / rows / variance;
        // Jansen 1999: E_i ≈ (1/2N) Σ (f(A) − f(AB_i))².
        let total = sums[2 + k + i] / (2.0 * rows) / variance;
        out[i] = first;
        out[k + i] = total;
        explained += first;
    }
    out[2 * k] = 1.0 - explained;
    let p = (sums.len() - 2 - 3 * k) / 2;
    debug_assert_eq!(out.len(), 2 * k + 1 + p);
    for t in 0..p {
        // (1/N) Σ (f(A) − f(AB_i))(f(A) − f(AB_k)) / V(Y) (module docs).
        out[2 * k + 1 + t] = sums[2 + 3 * k + t] / sums[2 + 3 * k + p + t] / variance;
    }
}

/// V(Y) from the sums of `m` rows' terms: the plug-in variance of their 2m values f(A) and
/// f(B), E((y − c)²) − (E(y − c))².
fn variance(sums: &[f64], m: usize) -> f64 {
    let values = (2 * m) as f64;
    let mean = sums[0] / values;
    sums[1] / values - mean * mean
}

/// The `p` quantile of `sorted` (ascending, not empty) by linear interpolation between order
/// statistics: Hyndman & Fan 1996, "Sample quantiles in statistical packages", Am. Stat. 50,
/// definition 7 (R's and NumPy's default).
fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let below = h.floor() as usize;
    let above = (below + 1).min(sorted.len() - 1);
    sorted[below] + (h - below as f64) * (sorted[above] - sorted[below])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantile_interpolates_between_order_statistics() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&x, 0.0), 1.0);
        assert_eq!(quantile(&x, 1.0), 5.0);
        assert_eq!(quantile(&x, 0.5), 3.0);
        // h = 4 · 0.1 = 0.4: 1 + 0.4 · (2 − 1).
        assert!((quantile(&x, 0.1) - 1.4).abs() < 1e-15);
        assert_eq!(quantile(&[7.0], 0.975), 7.0);
    }

    #[test]
    fn estimators_match_their_sums_on_a_hand_sized_sample() {
        // k = 1, N = 3: f(A) = [1, 2, 4], f(B) = [3, 0, 2], f(AB_0) = [2, 1, 4].
        let layout = SaltelliLayout::new(1, 3).unwrap();
        let y: Vec<_> = [1.0, 2.0, 4.0, 3.0, 0.0, 2.0, 2.0, 1.0, 4.0]
            .into_iter()
            .map(Some)
            .collect();
        let s = sobol_indices(&layout, &y, &Bootstrap::default()).unwrap();
        // c = 12/6 = 2; V(Y) = mean of (y − 2)² over the six A and B values = 10/6.
        let variance = 10.0 / 6.0;
        // Σ (f(B) − c)(f(AB) − f(A)) = 1·1 + (−2)(−1) + 0·0 = 3.
        let first = 3.0 / 3.0 / variance;
        // Σ (f(A) − f(AB))² = 1 + 1 + 0 = 2, over 2N = 6.
        let total = 2.0 / 6.0 / variance;
        assert!((s.first[0].value - first).abs() < 1e-15);
        assert!((s.total[0].value - total).abs() < 1e-15);
        assert!((s.interaction.value - (1.0 - first)).abs() < 1e-15);
        assert_eq!((s.rows_used, s.excluded.clone()), (3, vec![0]));
    }

    #[test]
    fn bad_arguments_are_typed_errors() {
        let layout = SaltelliLayout::new(1, 3).unwrap();
        let y = vec![Some(1.0); 9];
        let none = Bootstrap {
            resamples: 0,
            ..Bootstrap::default()
        };
        assert_eq!(
            sobol_indices(&layout, &y, &none),
            Err(SensitivityError::NoResamples)
        );
        let certain = Bootstrap {
            confidence: 1.0,
            ..Bootstrap::default()
        };
        assert_eq!(
            sobol_indices(&layout, &y, &certain),
            Err(SensitivityError::Confidence { confidence: 1.0 })
        );
        assert_eq!(
            sobol_indices(&layout, &y[..8], &Bootstrap::default()),
            Err(SensitivityError::ResponseCount {
                expected: 9,
                found: 8
            })
        );
        let mut nan = y.clone();
        nan[4] = Some(f64::INFINITY);
        assert_eq!(
            sobol_indices(&layout, &nan, &Bootstrap::default()),
            Err(SensitivityError::NonFiniteResponse {
                row: 4,
                value: f64::INFINITY
            })
        );
        assert_eq!(
            sobol_indices(&layout, &y, &Bootstrap::default()),
            Err(SensitivityError::ZeroVariance { values: 6 })
        );
        let mut no_ab = y.clone();
        no_ab[4] = Some(2.0);
        no_ab[6..].fill(None);
        assert_eq!(
            sobol_indices(&layout, &no_ab, &Bootstrap::default()),
            Err(SensitivityError::FactorWithoutRows { factor: 0 })
        );
    }
}
