//! `Design`: a validated design — array built and checked, factors assigned to columns, every
//! parameter name, unit and value checked against the model's parameter catalogue.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use hunting_results::{Analysis, ArraySpec, ResolvedDesign};

use crate::catalog::{ParameterCatalog, nearest_names};
use crate::error::DesignError;
use crate::orthogonal_array::{self, OrthogonalArray};
use crate::spec::DesignSpec;

/// An aerodynamic situation: the results contract's (`design.resolved.json`).
pub use hunting_results::Situation;

/// Default worker threads when neither the design nor the command line sets them: two, the
/// size of the project's CI machines (estimate; any value gives the same results).
pub const DEFAULT_THREADS: usize = 2;

/// One validated factor.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Factor {
    /// Identifier, the results table's column name.
    pub name: String,
    /// Human-readable label.
    pub label: String,
    /// The model parameter it sets.
    pub parameter: String,
    /// SI unit of the levels.
    pub unit: String,
    /// The array column it occupies, 1-based.
    pub column: usize,
    /// Level values, SI units, level 1 first.
    pub levels: Vec<f64>,
}

/// One row of the array as the design uses it.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct Case {
    /// Case number, 1-based, in array row order.
    pub case: usize,
    /// Each factor's level, 1-based, in factor order.
    pub levels: Vec<usize>,
}

/// A validated design.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Design {
    /// Short name.
    pub name: String,
    /// Title.
    pub title: String,
    /// The orthogonal array.
    pub array: OrthogonalArray,
    /// Factors in design order.
    pub factors: Vec<Factor>,
    /// The cases, one per array run.
    pub cases: Vec<Case>,
    /// Parameters fixed in every case, SI units.
    pub fixed: BTreeMap<String, f64>,
    /// Situations in design order.
    pub situations: Vec<Situation>,
    /// Analyses, linear before nonlinear whatever the order written.
    pub analyses: Vec<Analysis>,
    /// Solver settings, passed through.
    pub solver: serde_json::Value,
    /// Worker threads.
    pub threads: usize,
    /// Results directory name.
    pub output: String,
    /// Whether a local run also runs the Taguchi confirmation (`RunOptions::confirm`).
    pub confirm: bool,
}

impl Design {
    /// Reads and validates a design file. Errors name the file and the line/column or field.
    pub fn from_file(path: &Path, catalog: &dyn ParameterCatalog) -> Result<Self, DesignError> {
        let text = std::fs::read_to_string(path).map_err(|source| DesignError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_json(&text, path, catalog)
    }

    /// Parses and validates design JSON; `file` is used in error messages.
    pub fn from_json(
        text: &str,
        file: &Path,
        catalog: &dyn ParameterCatalog,
    ) -> Result<Self, DesignError> {
        let spec: DesignSpec = serde_json::from_str(text).map_err(|e| DesignError::Json {
            file: file.to_path_buf(),
            line: e.line(),
            column: e.column(),
            message: e
                .to_string()
                .split(" at line ")
                .next()
                .unwrap_or_default()
                .to_string(),
        })?;
        Self::validate(spec, catalog).map_err(|e| DesignError::InFile {
            file: PathBuf::from(file),
            problem: Box::new(e),
        })
    }

    /// Validates a parsed spec.
    pub fn validate(spec: DesignSpec, catalog: &dyn ParameterCatalog) -> Result<Self, DesignError> {
        check_name("name", &spec.name)?;
        let output = spec.output.clone().unwrap_or_else(|| spec.name.clone());
        check_name("output", &output)?;
        if spec.factors.is_empty() {
            return Err(DesignError::Empty {
                field: "factors".into(),
            });
        }
        let mut names = BTreeSet::new();
        let mut parameters = BTreeSet::new();
        for (i, f) in spec.factors.iter().enumerate() {
            check_name(&format!("factors[{i}].name"), &f.name)?;
            if !names.insert(f.name.as_str()) {
                return Err(DesignError::Duplicate {
                    field: format!("factors[{i}].name"),
                    what: "factor name",
                    name: f.name.clone(),
                });
            }
            if !parameters.insert(f.parameter.as_str()) {
                return Err(DesignError::Duplicate {
                    field: format!("factors[{i}].parameter"),
                    what: "parameter",
                    name: f.parameter.clone(),
                });
            }
            if f.levels.len() < 2 {
                return Err(DesignError::TooFewLevels {
                    field: format!("factors[{i}].levels"),
                    found: f.levels.len(),
                });
            }
            let meta = check_parameter(catalog, &format!("factors[{i}].parameter"), &f.parameter)?;
            if f.unit != meta.unit {
                return Err(DesignError::UnitMismatch {
                    field: format!("factors[{i}].unit"),
                    parameter: f.parameter.clone(),
                    found: f.unit.clone(),
                    expected: meta.unit,
                });
            }
            for (l, &value) in f.levels.iter().enumerate() {
                if meta.positive && (value <= 0.0 || value.is_nan()) {
                    return Err(DesignError::NonPositive {
                        field: format!("factors[{i}].levels[{l}]"),
                        parameter: f.parameter.clone(),
                        value,
                    });
                }
            }
        }
        for (name, &value) in &spec.fixed {
            let field = format!("fixed.{name}");
            let meta = check_parameter(catalog, &field, name)?;
            if parameters.contains(name.as_str()) {
                return Err(DesignError::Duplicate {
                    field,
                    what: "parameter",
                    name: name.clone(),
                });
            }
            if meta.positive && (value <= 0.0 || value.is_nan()) {
                return Err(DesignError::NonPositive {
                    field,
                    parameter: name.clone(),
                    value,
                });
            }
        }

        let wanted: Vec<(String, usize)> = spec
            .factors
            .iter()
            .map(|f| (f.name.clone(), f.levels.len()))
            .collect();
        let requested: Vec<Option<usize>> = spec.factors.iter().map(|f| f.column).collect();
        let array = match spec.array.as_deref() {
            None | Some("auto") => orthogonal_array::smallest_for(&wanted)?,
            Some(name) => orthogonal_array::standard(name)?,
        };
        let columns = array.assign_columns(&wanted, &requested)?;

        let factors: Vec<Factor> = spec
            .factors
            .iter()
            .zip(&columns)
            .map(|(f, &col)| Factor {
                name: f.name.clone(),
                label: f.label.clone().unwrap_or_else(|| f.name.clone()),
                parameter: f.parameter.clone(),
                unit: f.unit.clone(),
                column: col + 1,
                levels: f.levels.clone(),
            })
            .collect();
        let cases = array
            .rows()
            .iter()
            .enumerate()
            .map(|(r, row)| Case {
                case: r + 1,
                levels: columns.iter().map(|&c| row[c] + 1).collect(),
            })
            .collect();

        if spec.situations.is_empty() {
            return Err(DesignError::Empty {
                field: "situations".into(),
            });
        }
        let mut situation_names = BTreeSet::new();
        let mut situations = Vec::new();
        for (i, s) in spec.situations.iter().enumerate() {
            let field = format!("situations[{i}].name");
            check_name(&field, &s.name)?;
            if !situation_names.insert(s.name.as_str()) {
                return Err(DesignError::Duplicate {
                    field,
                    what: "situation",
                    name: s.name.clone(),
                });
            }
            if let Some(v) = s.crosswind_ms
                && !(v.is_finite() && v >= 0.0)
            {
                return Err(DesignError::BadCrosswind {
                    field: format!("situations[{i}].crosswind_ms"),
                    value: v,
                });
            }
            let label = s.label.clone().unwrap_or_else(|| match s.crosswind_ms {
                None => "no aerodynamic load".to_string(),
                Some(v) => format!("crosswind {v} m/s"),
            });
            situations.push(Situation {
                name: s.name.clone(),
                label,
                crosswind_ms: s.crosswind_ms,
            });
        }

        if spec.analyses.is_empty() {
            return Err(DesignError::Empty {
                field: "analyses".into(),
            });
        }
        let mut analyses = spec.analyses.clone();
        analyses.sort();
        if let Some(w) = analyses.windows(2).find(|w| w[0] == w[1]) {
            return Err(DesignError::Duplicate {
                field: "analyses".into(),
                what: "analysis",
                name: w[0].as_str().into(),
            });
        }
        let threads = spec.threads.unwrap_or(DEFAULT_THREADS);
        if threads == 0 {
            return Err(DesignError::ZeroThreads {
                field: "threads".into(),
            });
        }

        Ok(Self {
            name: spec.name,
            title: spec.title,
            array,
            factors,
            cases,
            fixed: spec.fixed,
            situations,
            analyses,
            solver: spec.solver,
            threads,
            output,
            confirm: spec.confirm,
        })
    }

    /// The resolved parameters of a case (1-based): the fixed ones and the factor levels.
    pub fn parameters(&self, case: &Case) -> BTreeMap<String, f64> {
        self.parameters_at(&case.levels)
    }

    /// The resolved parameters of any level combination (1-based, in factor order), a row of
    /// the array or not (a confirmation run's). A level out of range is left at its value of
    /// level 1 rather than panicking; callers pass combinations they took from this design.
    pub fn parameters_at(&self, levels: &[usize]) -> BTreeMap<String, f64> {
        let mut p = self.fixed.clone();
        for (f, &level) in self.factors.iter().zip(levels) {
            let value = f.levels.get(level.wrapping_sub(1)).or(f.levels.first());
            if let Some(&v) = value {
                p.insert(f.parameter.clone(), v);
            }
        }
        p
    }

    /// The array columns no factor uses, 1-based.
    pub fn unused_columns(&self) -> Vec<usize> {
        let used: Vec<usize> = self.factors.iter().map(|f| f.column - 1).collect();
        self.array
            .unused_columns(&used)
            .into_iter()
            .map(|c| c + 1)
            .collect()
    }

    /// The design as a run records it, `design.resolved.json` (the results contract's
    /// [`ResolvedDesign`]).
    pub fn resolved(&self) -> ResolvedDesign {
        ResolvedDesign {
            name: self.name.clone(),
            title: self.title.clone(),
            array: ArraySpec {
                name: self.array.name().to_string(),
                runs: self.array.runs(),
                columns: self.array.column_levels().to_vec(),
                unused_columns: self.unused_columns(),
            },
            factors: self
                .factors
                .iter()
                .map(|f| hunting_results::Factor {
                    name: f.name.clone(),
                    label: f.label.clone(),
                    parameter: f.parameter.clone(),
                    unit: f.unit.clone(),
                    column: f.column,
                    levels: f.levels.clone(),
                })
                .collect(),
            cases: self
                .cases
                .iter()
                .map(|c| hunting_results::Case {
                    case: c.case,
                    levels: c.levels.clone(),
                })
                .collect(),
            fixed: self.fixed.clone(),
            situations: self.situations.clone(),
            analyses: self.analyses.clone(),
            solver: self.solver.clone(),
            threads: Some(self.threads),
        }
    }

    /// [`Design::resolved`] as JSON (what the design hash of a job array is made of).
    pub fn resolved_json(&self) -> serde_json::Value {
        serde_json::to_value(self.resolved()).unwrap_or_default()
    }
}

fn check_name(field: &str, name: &str) -> Result<(), DesignError> {
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if ok {
        Ok(())
    } else {
        Err(DesignError::BadName {
            field: field.into(),
            name: name.into(),
        })
    }
}

fn check_parameter(
    catalog: &dyn ParameterCatalog,
    field: &str,
    name: &str,
) -> Result<crate::catalog::ParameterMeta, DesignError> {
    catalog
        .lookup(name)
        .ok_or_else(|| DesignError::UnknownParameter {
            field: field.into(),
            parameter: name.into(),
            suggestions: nearest_names(catalog, name),
        })
}
