//! Global sensitivity of a Sobol' sampling design (issue 31): for every analysis × situation,
//! first-order and total Sobol' indices per factor with bootstrap intervals, and the share of
//! the variance that is interaction, from the critical speeds in case order
//! (`hunting_sensitivity::sobol_indices`: Saltelli et al. 2010 and Jansen 1999).
//!
//! A job that failed, is missing, or found no crossing below its search limit has no number:
//! it is a missing response, and the estimator drops, for each factor, the base rows whose
//! f(A), f(B) or f(AB_i) is missing (`SobolIndices::excluded` counts them).

use hunting_results::Analysis;
use hunting_sensitivity::{Bootstrap, SaltelliLayout, SobolIndices, sobol_indices};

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
    for &analysis in &d.analyses {
        for situation in &d.situations {
            let responses: Vec<Option<f64>> = (1..=layout.rows())
                .map(|case| {
                    results
                        .response(case, &situation.name, analysis.as_str())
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
