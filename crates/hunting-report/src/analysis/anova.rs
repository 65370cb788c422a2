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
