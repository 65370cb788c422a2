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
    /// A standard array name (`L49`, `L16(4^5)`) or `auto` (the default): the smallest array
    /// that holds the factors.
    #[serde(default)]
    pub array: Option<String>,
    /// The factors, in the order the results list them.
    pub factors: Vec<FactorSpec>,
    /// Parameters set to the same value in every case (SI units), beyond the model defaults.
    #[serde(default)]
    pub fixed: BTreeMap<String, f64>,
    /// The aerodynamic situations each case is solved in.
    pub situations: Vec<SituationSpec>,
    /// `linear`, `nonlinear` or both.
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
    /// The level values, in SI units, level 1 first.
    pub levels: Vec<f64>,
    /// The array column (1-based) to put the factor in; default the next free one.
    #[serde(default)]
    pub column: Option<usize>,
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
