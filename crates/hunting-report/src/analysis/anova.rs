//! Analysis of variance of a balanced orthogonal design, with pooling of small effects.
//!
//! Sums of squares (Montgomery, *Design and Analysis of Experiments*, 8th ed., §5.3; for
//! orthogonal arrays Ross 1988, ch. 5): SS_T = Σ (y − ȳ)², SS_f = Σ_levels n_l (ȳ_l − ȳ)²,
//! dof_f = L_f − 1, SS_e = SS_T − Σ SS_f with dof_e = N − 1 − Σ dof_f (zero for a saturated
//! array such as L49(7^8)). MS = SS / dof, F_f = MS_f / MS_e, contribution = SS_f / SS_T.
//!
//! Pooling rule (Ross 1988 §5.9, "pool up to about half the degrees of freedom"; here the
//! simpler threshold form): every factor whose contribution is below
//! [`POOL_BELOW_PERCENT`] % is pooled into the error; if that still leaves the error with no
//! degrees of freedom, the factor with the smallest SS is pooled as well. Pooled factors get
//! no F.
//!
//! p-values: under the null hypothesis of no effect, F_f follows Fisher–Snedecor's F
//! distribution with (dof_f, dof_e) degrees of freedom (Montgomery §3.3.1), so
//! p = P(F > F_f) = 1 − cdf(F_f; dof_f, dof_e), evaluated by `statrs` (its survival function,
//! which keeps the precision of small p that 1 − cdf would lose). After pooling the p-values are
//! optimistic: the pooled factors were chosen for being small (Ross 1988 §5.9).

use statrs::distribution::{ContinuousCDF, FisherSnedecor};

use super::FactorEffect;
use crate::table::ResponseColumn;

/// Factors contributing less than this share of SS_T (percent) are pooled into the error.
pub const POOL_BELOW_PERCENT: f64 = 5.0;

/// One row of the ANOVA table.
#[derive(Debug, Clone, PartialEq)]
pub struct AnovaRow {
    /// Index into `design.factors`.
    pub factor: usize,
    pub ss: f64,
    pub dof: usize,
    pub ms: f64,
    /// `None` when pooled or when the pooled error is zero.
    pub f: Option<f64>,
    /// P(F(dof, dof_error) > f): `None` whenever `f` is `None` (pooled, no error degrees of
    /// freedom, or zero error).
    pub p: Option<f64>,
    /// SS_f / SS_T in percent.
    pub contribution_percent: f64,
    pub pooled: bool,
}

/// The ANOVA table of one response.
#[derive(Debug, Clone, PartialEq)]
pub struct Anova {
    pub rows: Vec<AnovaRow>,
    pub ss_total: f64,
    pub dof_total: usize,
    /// Residual before pooling (≈ 0 for a saturated array when the model is additive).
    pub ss_residual: f64,
    pub dof_residual: usize,
    /// Error after pooling.
    pub ss_error: f64,
    pub dof_error: usize,
    pub ms_error: Option<f64>,
}

/// Why an ANOVA was not computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnovaUnavailable {
    /// Some runs have no critical speed, so the design is no longer balanced.
    RunsWithoutNumber { excluded: usize, planned: usize },
    /// The design itself is not an orthogonal array.
    NotOrthogonal,
    /// Every run has the same response (SS_T = 0): nothing to apportion.
    NoVariation,
}

impl std::fmt::Display for AnovaUnavailable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AnovaUnavailable::RunsWithoutNumber { excluded, planned } => write!(
                f,
                "not computed: {excluded} of {planned} runs have no critical speed \
                 (failed, missing or stable to the search limit), so the design is not balanced"
            ),
            AnovaUnavailable::NotOrthogonal => {
                write!(f, "not computed: the design is not an orthogonal array")
            }
            AnovaUnavailable::NoVariation => {
                write!(f, "not computed: every run has the same response")
            }
        }
    }
}

/// p = P(F > `f`) for Fisher–Snedecor's F with (`dof_factor`, `dof_error`) degrees of
/// freedom; `None` when either has no degrees of freedom (the distribution is not defined).
pub fn p_value(f: f64, dof_factor: usize, dof_error: usize) -> Option<f64> {
    let dist = FisherSnedecor::new(dof_factor as f64, dof_error as f64).ok()?;
    Some(dist.sf(f))
}

/// ANOVA of a balanced response (every value present; the caller checks).
pub(crate) fn anova(
    col: &ResponseColumn,
    factors: &[FactorEffect],
    grand_mean: f64,
) -> Result<Anova, AnovaUnavailable> {
    let ys: Vec<f64> = col.values.iter().flatten().copied().collect();
    let n = ys.len();
    let ss_total: f64 = ys.iter().map(|y| (y - grand_mean).powi(2)).sum();
    // Relative to the data's magnitude, below this SS_T is rounding noise, not variation.
    let scale = ys.iter().map(|y| y * y).sum::<f64>().max(f64::MIN_POSITIVE);
    if ss_total <= 1e-24 * scale {
        return Err(AnovaUnavailable::NoVariation);
    }
    let dof_total = n - 1;
    let mut rows: Vec<AnovaRow> = factors
        .iter()
        .map(|f| {
            let ss: f64 = f
                .means
                .iter()
                .map(|m| m.n as f64 * (m.mean.unwrap_or(grand_mean) - grand_mean).powi(2))
                .sum();
            let dof = f.means.len().saturating_sub(1);
            AnovaRow {
                factor: f.factor,
                ss,
                dof,
                ms: if dof > 0 { ss / dof as f64 } else { 0.0 },
                f: None,
                p: None,
                contribution_percent: 100.0 * ss / ss_total,
                pooled: false,
            }
        })
        .collect();
    let ss_factors: f64 = rows.iter().map(|r| r.ss).sum();
    let dof_factors: usize = rows.iter().map(|r| r.dof).sum();
    let ss_residual = (ss_total - ss_factors).max(0.0);
    let dof_residual = dof_total.saturating_sub(dof_factors);

    let mut ss_error = ss_residual;
    let mut dof_error = dof_residual;
    for r in rows.iter_mut() {
        if r.contribution_percent < POOL_BELOW_PERCENT {
            r.pooled = true;
            ss_error += r.ss;
            dof_error += r.dof;
        }
    }
    if dof_error == 0 {
        let smallest = rows
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.pooled && r.dof > 0)
            .min_by(|a, b| a.1.ss.total_cmp(&b.1.ss))
            .map(|(i, _)| i);
        if let Some(i) = smallest {
            rows[i].pooled = true;
            ss_error += rows[i].ss;
            dof_error += rows[i].dof;
        }
    }
    let ms_error = (dof_error > 0).then(|| ss_error / dof_error as f64);
    for r in rows.iter_mut() {
        if !r.pooled {
            r.f = ms_error.filter(|&m| m > 0.0).map(|m| r.ms / m);
            r.p = r.f.and_then(|f| p_value(f, r.dof, dof_error));
        }
    }
    Ok(Anova {
        rows,
        ss_total,
        dof_total,
        ss_residual,
        dof_residual,
        ss_error,
        dof_error,
        ms_error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// For d1 = 2 the F distribution's survival function has the closed form
    /// P(F > f) = (1 + 2 f / d2)^(−d2/2) (the regularised incomplete beta I_x(1, b) =
    /// 1 − (1 − x)^b with x = d1 f / (d1 f + d2); Johnson, Kotz & Balakrishnan, *Continuous
    /// Univariate Distributions* vol. 2, ch. 27). The tolerance 1e-12 is relative: statrs's
    /// incomplete beta converges to ~1e-15, the closed form is exact to rounding.
    #[test]
    fn p_value_for_two_factor_dof_matches_the_closed_form() {
        for (f, d2) in [(0.5, 3), (4.1, 10), (19.0, 6), (3.0, 42), (45.0, 40)] {
            let want = (1.0 + 2.0 * f / d2 as f64).powf(-(d2 as f64) / 2.0);
            let p = p_value(f, 2, d2).unwrap();
            assert!(
                (p - want).abs() <= 1e-12 * want,
                "F={f} d2={d2}: {p} vs {want}"
            );
        }
    }

    /// Upper 5 % and 1 % points of F from a printed table (Montgomery, *Design and Analysis
    /// of Experiments*, 8th ed., Appendix Table IV): F_0.05(6, 20) = 2.60, F_0.01(6, 20) = 3.87,
    /// F_0.05(6, 12) = 3.00. The table gives three significant figures, so p at the rounded
    /// point is within ±0.0015 (5 %) and ±0.0005 (1 %) of the nominal level (the slope of p
    /// there times half a unit in the last digit, 0.005).
    #[test]
    fn p_value_at_tabulated_critical_points_is_the_level() {
        assert!((p_value(2.60, 6, 20).unwrap() - 0.05).abs() < 0.0015);
        assert!((p_value(3.87, 6, 20).unwrap() - 0.01).abs() < 0.0005);
        assert!((p_value(3.00, 6, 12).unwrap() - 0.05).abs() < 0.0015);
    }

    #[test]
    fn p_value_without_error_degrees_of_freedom_is_not_defined() {
        assert_eq!(p_value(3.0, 6, 0), None);
        assert_eq!(p_value(3.0, 0, 10), None);
    }
}
