//! `DesignSpec`: the raw design as written in JSON (serde mirror, unknown fields refused).
//! Nothing downstream of [`crate::Design::validate`] sees this form.

use std::collections::BTreeMap;

use serde::{Deserialize, Deserializer, Serialize};

use hunting_results::Analysis;

/// A design file as written. See `docs/design-format.md`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpec {
    /// Short name; also the results directory name unless `output` is given.
    pub name: String,
    /// One-line title for reports.
    #[serde(default)]
    pub title: String,
    /// A standard array name (`L49`, `L16(4^5)`) or `auto` (the default when `sampling` is
    /// not given either): the smallest array that holds the factors.
    #[serde(default)]
    pub array: Option<String>,
    /// Instead of `array`: the cases as a sample, for global sensitivity analysis (issue 31).
    #[serde(default)]
    pub sampling: Option<SamplingSpec>,
    /// The factors, in the order the results list them.
    pub factors: Vec<FactorSpec>,
    /// Parameters set to the same value in every case (SI units), beyond the model defaults.
    #[serde(default)]
    pub fixed: BTreeMap<String, f64>,
    /// The aerodynamic situations each case is solved in.
    pub situations: Vec<SituationSpec>,
    /// Any of `linear`, `nonlinear` and `assessment` (the on-track assessment, the solver's
    /// `assessment` settings).
    pub analyses: Vec<Analysis>,
    /// Free-form solver settings passed through to the solver; default `{}`.
    #[serde(default = "empty_object")]
    pub solver: serde_json::Value,
    /// Worker threads; default 2. The command line may override it.
    #[serde(default)]
    pub threads: Option<usize>,
    /// Results directory name under the results root; default `name`.
    #[serde(default)]
    pub output: Option<String>,
    /// After the array, run the Taguchi confirmation: the combinations the additive model
    /// predicts best and worst for every analysis × situation (`hunting run --confirm` does
    /// the same for one run). Default `false`.
    #[serde(default)]
    pub confirm: bool,
    /// The vehicle's approval, against which the report draws the stability chart (critical
    /// speed against equivalent conicity): `{ "max_speed_kmh": v_adm, "conicity": [low, high]
    /// }`, the conicity range optional (default: TSI's maximum design conicity for v_adm).
    #[serde(default)]
    pub approval: Option<ApprovalSpec>,
}

/// The approval as written.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ApprovalSpec {
    /// Admissible speed v_adm, km/h.
    pub max_speed_kmh: f64,
    /// Equivalent-conicity range of the approval `[low, high]` (−, EN 15302 at 3 mm).
    #[serde(default)]
    pub conicity: Option<[f64; 2]>,
}

/// One factor as written.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FactorSpec {
    /// Identifier used as a column name in the results table.
    pub name: String,
    /// Human-readable label; default the name.
    #[serde(default)]
    pub label: Option<String>,
    /// The model parameter it sets (a name in the parameter registry).
    pub parameter: String,
    /// The parameter's SI unit, as the registry prints it (checked).
    pub unit: String,
    /// The level values, in SI units, level 1 first: for an orthogonal array and a full
    /// factorial (required there, refused by the other sampling methods).
    #[serde(default)]
    pub levels: Option<Vec<f64>>,
    /// The array column (1-based) to put the factor in; default the next free one. Only for
    /// an orthogonal array.
    #[serde(default)]
    pub column: Option<usize>,
    /// The lower end of the factor's range, SI units: for the `sobol` and `lhs` sampling
    /// methods (required there, refused otherwise).
    #[serde(default)]
    pub min: Option<f64>,
    /// The upper end of the factor's range, SI units; as `min`.
    #[serde(default)]
    pub max: Option<f64>,
    /// Whether the factor is log-uniform over its range rather than uniform (default
    /// `false`); only with `min` and `max`.
    #[serde(default)]
    pub log: Option<bool>,
}

/// A design's `sampling` block as written.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SamplingSpec {
    /// How the cases are drawn.
    pub method: SamplingMethod,
    /// `sobol`: the base rows N (the design has (k + 2)·N cases for k factors); `lhs`: the
    /// points. Required by both; a full factorial has no `n` (its runs are the product of the
    /// level counts).
    #[serde(default)]
    pub n: Option<usize>,
    /// The seed that fixes the sample: required by `sobol` (the scramble, 0 to 2^32 − 1) and
    /// `lhs` (the permutations and offsets); a full factorial has none.
    #[serde(default)]
    pub seed: Option<u64>,
}

/// The methods of a `sampling` block.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SamplingMethod {
    /// Saltelli's scheme on an Owen-scrambled Sobol' sequence: the cases from which the Sobol'
    /// indices are estimated.
    Sobol,
    /// A Latin hypercube.
    Lhs,
    /// Every combination of the factors' levels.
    FullFactorial,
}

impl SamplingMethod {
    /// The name as a design file writes it.
    pub fn as_str(self) -> &'static str {
        match self {
            SamplingMethod::Sobol => "sobol",
            SamplingMethod::Lhs => "lhs",
            SamplingMethod::FullFactorial => "full-factorial",
        }
    }
}

/// One situation as written.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SituationSpec {
    /// Short name, e.g. `A`.
    pub name: String,
    /// Human-readable label.
    #[serde(default)]
    pub label: Option<String>,
    /// Crosswind speed in m/s; `null` means no aerodynamic load at all. Required (write `null`
    /// explicitly) so that forgetting it is not silently "no wind".
    #[serde(deserialize_with = "required_nullable")]
    pub crosswind_ms: Option<f64>,
}

fn empty_object() -> serde_json::Value {
    serde_json::Value::Object(serde_json::Map::new())
}

/// With `deserialize_with`, serde no longer treats a missing `Option` field as `None`, so the
/// field must be present; `null` still reads as `None`.
fn required_nullable<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    Option::<f64>::deserialize(d)
}
