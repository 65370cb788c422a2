//! `design.resolved.json`: the validated design as the run used it (docs/results-format.md):
//! the array, the factors with their levels in SI units, the cases, the fixed parameters, the
//! situations, the analyses and the resolved solver settings. The runner writes it at the
//! start of a run (`hunting-design`'s `Design::resolved`); the report reads it to know what
//! the records belong to. Fields a reader may miss in older files have defaults.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::record::Analysis;

/// The file's name in a results directory.
pub const RESOLVED_DESIGN: &str = "design.resolved.json";

/// `design.resolved.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResolvedDesign {
    /// Short name.
    pub name: String,
    /// One-line title.
    #[serde(default)]
    pub title: String,
    /// The orthogonal array.
    pub array: ArraySpec,
    /// The factors, in design order.
    pub factors: Vec<Factor>,
    /// One per row of the array.
    pub cases: Vec<Case>,
    /// Parameters set to the same value in every case, SI units.
    #[serde(default)]
    pub fixed: BTreeMap<String, f64>,
    /// The situations, in design order.
    pub situations: Vec<Situation>,
    /// The analyses, linear before nonlinear.
    pub analyses: Vec<Analysis>,
    /// The resolved solver settings (every default filled in).
    #[serde(default)]
    pub solver: serde_json::Value,
    /// Worker threads.
    #[serde(default)]
    pub threads: Option<usize>,
    /// The vehicle's approval, when the design draws a stability chart against it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub approval: Option<crate::Approval>,
    /// The sampling scheme of a sampling design (absent for an orthogonal array, whose
    /// `array` says it all).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sampling: Option<Sampling>,
}

impl ResolvedDesign {
    /// The analyses that answer a critical speed (`Analysis::is_critical_speed`), in run
    /// order: the responses of the level means, range analysis, ANOVA and Sobol' indices.
    pub fn critical_speed_analyses(&self) -> impl Iterator<Item = Analysis> + '_ {
        self.analyses
            .iter()
            .copied()
            .filter(|a| a.is_critical_speed())
    }
}

/// A sampling design's scheme as the report needs it to read the responses back: for
/// `sobol`, case c is row c − 1 of Saltelli's layout of `factors.len()` factors and `n` base
/// rows (blocks A, B, AB_1 … AB_k of `n` cases each).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sampling {
    /// `sobol`, `lhs` or `full-factorial`.
    pub method: String,
    /// Base rows N (`sobol`) or points (`lhs`); absent for the full factorial.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n: Option<usize>,
    /// The scheme's seed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

/// The orthogonal array a design uses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArraySpec {
    /// e.g. `L49(7^8)`.
    pub name: String,
    /// Rows.
    pub runs: usize,
    /// The level count of each column.
    pub columns: Vec<usize>,
    /// The columns no factor uses, 1-based.
    #[serde(default)]
    pub unused_columns: Vec<usize>,
}

/// One factor: its name, label, the parameter it sets, unit, column and level values (SI).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Factor {
    /// Identifier, the results table's column name.
    pub name: String,
    /// Human-readable label.
    pub label: String,
    /// The model parameter it sets.
    #[serde(default)]
    pub parameter: String,
    /// SI unit of the levels.
    pub unit: String,
    /// The array column it occupies, 1-based.
    #[serde(default)]
    pub column: usize,
    /// Level values, level 1 first.
    pub levels: Vec<f64>,
}

/// One row of the array: its 1-based case number and the 1-based level of every factor.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Case {
    /// Case number, 1-based.
    pub case: usize,
    /// Each factor's level, 1-based, in factor order.
    pub levels: Vec<usize>,
}

/// An aerodynamic situation (the seed's A, B, C).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Situation {
    /// Short name, e.g. `A`.
    pub name: String,
    /// Label for reports.
    pub label: String,
    /// Crosswind speed, m/s; `None` = no aerodynamic load at all, `Some(0.0)` = loads from
    /// the running speed only.
    pub crosswind_ms: Option<f64>,
}

/// The largest crosswind speed accepted, m/s (either direction). An estimate with its
/// reasoning: published characteristic wind curves of high-speed cars (EN 14067-6's, as
/// crosswind-and-robust-design.md §1 describes them) lie below about 40–50 m/s even at standstill,
/// and 60 m/s is a hurricane (Beaufort 12 begins at 32.7 m/s); beyond it no car is meant to run
/// and the illustrative coefficient table is far outside its yaw angles.
pub const MAX_CROSSWIND: f64 = 60.0;

/// Why a crosswind speed `u` (m/s) is not an input, if it is not (`None`: accepted).
pub fn crosswind_problem(u: f64) -> Option<String> {
    if !u.is_finite() {
        return Some(format!(
            "crosswind speed {u} m/s must be a finite number (negative: a wind from the other side)"
        ));
    }
    if u.abs() > MAX_CROSSWIND {
        return Some(format!(
            "crosswind speed {u} m/s is beyond any published characteristic wind: at most \
             {MAX_CROSSWIND} m/s either way is accepted"
        ));
    }
    None
}
