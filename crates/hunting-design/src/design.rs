//! `Design`: a validated design — its cases from an orthogonal array (built and checked, factors
//! assigned to columns) or from a sample (`scheme`), every parameter name, unit and value checked
//! against the model's parameter catalogue.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use hunting_results::{Analysis, Approval, ArraySpec, ResolvedDesign};

use hunting_sensitivity::{Range, SensitivityError};

use crate::catalog::{ParameterCatalog, ParameterMeta, nearest_names};
use crate::error::DesignError;
use crate::orthogonal_array::{self, OrthogonalArray};
use crate::scheme::{self, FactorValues, Scheme};
use crate::spec::{DesignSpec, FactorSpec, SamplingMethod};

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
    /// The array column it occupies, 1-based; in a sampling design the factor's place in the
    /// factor order (its dimension of the sample), 1-based.
    pub column: usize,
    /// Level values, SI units, level 1 first. In a `sobol` or `lhs` design the distinct values
    /// the sample gives the factor, ascending (`crate::scheme`).
    pub levels: Vec<f64>,
    /// The range the values are drawn from, in a `sobol` or `lhs` design.
    pub range: Option<Range>,
}

/// One row of the array (or one point of the sample) as the design uses it.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct Case {
    /// Case number, 1-based, in array row order (sample order).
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
    /// Where the cases come from: an orthogonal array or a sample.
    pub scheme: Scheme,
    /// Factors in design order.
    pub factors: Vec<Factor>,
    /// The cases, one per array run or sample point.
    pub cases: Vec<Case>,
    /// Parameters fixed in every case, SI units.
    pub fixed: BTreeMap<String, f64>,
    /// Situations in design order.
    pub situations: Vec<Situation>,
    /// Analyses, linear before nonlinear whatever the order written.
    pub analyses: Vec<Analysis>,
    /// Solver settings: as the file wrote them until a solver resolves them
    /// ([`Design::resolve_solver`]).
    pub solver: SolverSettings,
    /// Worker threads.
    pub threads: usize,
    /// Results directory name.
    pub output: String,
    /// Whether a local run also runs the Taguchi confirmation (`RunOptions::confirm`).
    pub confirm: bool,
    /// The vehicle's approval for the stability chart, its conicity range resolved.
    pub approval: Option<Approval>,
}

/// A design's solver settings. The design crate passes them through without reading them:
/// the solver checks and resolves them (every default filled in, SI units), and only the
/// resolved settings enter the input hashes and `design.resolved.json` of a run. The two
/// states are two variants, so a value never stands for both.
#[derive(Debug, Clone, PartialEq)]
pub enum SolverSettings {
    /// The design file's `solver` object as written (default `{}`), not yet checked.
    Written(serde_json::Value),
    /// The settings a solver resolved from it (`JobSolver`'s caller, e.g. the CLI's
    /// `load_design`).
    Resolved(serde_json::Value),
}

impl SolverSettings {
    /// The JSON of either state.
    pub fn value(&self) -> &serde_json::Value {
        match self {
            SolverSettings::Written(v) | SolverSettings::Resolved(v) => v,
        }
    }
}

impl Design {
    /// Replaces the settings as written by those a solver resolved from them.
    pub fn resolve_solver(&mut self, resolved: serde_json::Value) {
        self.solver = SolverSettings::Resolved(resolved);
    }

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
        let method = match (&spec.array, &spec.sampling) {
            (Some(_), Some(_)) => {
                return Err(DesignError::ArrayAndSampling {
                    field: "sampling".into(),
                });
            }
            (_, sampling) => sampling.as_ref().map(|s| s.method),
        };
        let mut names = BTreeSet::new();
        let mut parameters = BTreeSet::new();
        let mut values = Vec::with_capacity(spec.factors.len());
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
            values.push(factor_values(catalog, i, f, method)?);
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

        let (scheme, factors, cases) = match &spec.sampling {
            None => {
                let levels: Vec<Vec<f64>> = values
                    .into_iter()
                    .map(|v| match v {
                        FactorValues::Levels(l) => l,
                        // factor_values gives levels to an array design.
                        FactorValues::Range(_) => Vec::new(),
                    })
                    .collect();
                array_cases(&spec, levels)?
            }
            Some(sampling) => {
                let ranges: Vec<Option<Range>> = values
                    .iter()
                    .map(|v| match v {
                        FactorValues::Range(r) => Some(*r),
                        FactorValues::Levels(_) => None,
                    })
                    .collect();
                let sample = scheme::draw(sampling, &values)?;
                let factors = spec
                    .factors
                    .iter()
                    .zip(sample.values)
                    .zip(ranges)
                    .enumerate()
                    .map(|(i, ((f, levels), range))| Factor {
                        name: f.name.clone(),
                        label: f.label.clone().unwrap_or_else(|| f.name.clone()),
                        parameter: f.parameter.clone(),
                        unit: f.unit.clone(),
                        column: i + 1,
                        levels,
                        range,
                    })
                    .collect();
                (sample.scheme, factors, numbered(sample.cases))
            }
        };
        if spec.confirm && !scheme.has_level_means() {
            return Err(DesignError::ConfirmWithoutLevels {
                field: "confirm".into(),
                scheme: scheme.to_string(),
            });
        }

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
                && let Some(reason) = hunting_results::crosswind_problem(v)
            {
                return Err(DesignError::BadCrosswind {
                    field: format!("situations[{i}].crosswind_ms"),
                    reason,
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

        let approval = spec.approval.as_ref().map(resolve_approval).transpose()?;

        Ok(Self {
            name: spec.name,
            title: spec.title,
            scheme,
            factors,
            cases,
            fixed: spec.fixed,
            situations,
            analyses,
            solver: SolverSettings::Written(spec.solver),
            threads,
            output,
            confirm: spec.confirm,
            approval,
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

    /// The orthogonal array, for an array design (`None` for a sampling design).
    pub fn array(&self) -> Option<&OrthogonalArray> {
        self.scheme.array()
    }

    /// The array columns no factor uses, 1-based; none in a sampling design.
    pub fn unused_columns(&self) -> Vec<usize> {
        let Some(array) = self.array() else {
            return Vec::new();
        };
        let used: Vec<usize> = self.factors.iter().map(|f| f.column - 1).collect();
        array
            .unused_columns(&used)
            .into_iter()
            .map(|c| c + 1)
            .collect()
    }

    /// The design as a run records it, `design.resolved.json` (the results contract's
    /// [`ResolvedDesign`]). A sampling design is written in the same form: `array` names the
    /// scheme ([`Scheme::name`]) with one "column" per factor holding its distinct values.
    pub fn resolved(&self) -> ResolvedDesign {
        let level_counts: Vec<usize> = self.factors.iter().map(|f| f.levels.len()).collect();
        let array = match self.array() {
            Some(array) => ArraySpec {
                name: array.name().to_string(),
                runs: array.runs(),
                columns: array.column_levels().to_vec(),
                unused_columns: self.unused_columns(),
            },
            None => ArraySpec {
                name: self.scheme.name(&level_counts),
                runs: self.cases.len(),
                columns: level_counts,
                unused_columns: Vec::new(),
            },
        };
        ResolvedDesign {
            name: self.name.clone(),
            title: self.title.clone(),
            array,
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
            solver: self.solver.value().clone(),
            threads: Some(self.threads),
            approval: self.approval.clone(),
            sampling: match &self.scheme {
                Scheme::Array(_) => None,
                Scheme::Sobol { layout, seed } => Some(hunting_results::Sampling {
                    method: "sobol".into(),
                    n: Some(layout.base_rows()),
                    seed: Some(u64::from(*seed)),
                }),
                Scheme::LatinHypercube { points, seed } => Some(hunting_results::Sampling {
                    method: "lhs".into(),
                    n: Some(*points),
                    seed: Some(*seed),
                }),
                Scheme::FullFactorial => Some(hunting_results::Sampling {
                    method: "full-factorial".into(),
                    n: None,
                    seed: None,
                }),
            },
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

/// A factor's values, checked for the design's scheme (`method`: `None` for an orthogonal
/// array): its levels (array, full factorial) or its range (`sobol`, `lhs`), with the
/// parameter's name, unit and sign checked against the catalogue.
fn factor_values(
    catalog: &dyn ParameterCatalog,
    i: usize,
    f: &FactorSpec,
    method: Option<SamplingMethod>,
) -> Result<FactorValues, DesignError> {
    let field = |name: &str| format!("factors[{i}].{name}");
    let words = scheme::method_words(method);
    let required = |name: &str, expected| DesignError::Required {
        field: field(name),
        scheme: words.clone(),
        expected,
    };
    let not_used = |name: &str, instead| DesignError::NotUsed {
        field: field(name),
        scheme: words.clone(),
        instead,
    };
    let ranged = scheme::takes_ranges(method);
    if ranged {
        if f.levels.is_some() {
            return Err(not_used(
                "levels",
                "a sample draws the factor from its range: give `min` and `max` instead",
            ));
        }
    } else {
        for (name, given) in [("min", f.min.is_some()), ("max", f.max.is_some())] {
            if given {
                return Err(not_used(
                    name,
                    "its factors take `levels` (a range is for the `sobol` and `lhs` sampling methods)",
                ));
            }
        }
        if f.log.is_some() {
            return Err(not_used(
                "log",
                "a log-uniform range is for the `sobol` and `lhs` sampling methods",
            ));
        }
    }
    if method.is_some() && f.column.is_some() {
        return Err(not_used(
            "column",
            "only an orthogonal array has columns; a sample's factors are in factor order",
        ));
    }
    if !ranged {
        let Some(levels) = &f.levels else {
            return Err(required(
                "levels",
                "the level values, at least 2, in SI units",
            ));
        };
        if levels.len() < 2 {
            return Err(DesignError::TooFewLevels {
                field: field("levels"),
                found: levels.len(),
            });
        }
    }
    let meta = check_parameter(catalog, &field("parameter"), &f.parameter)?;
    check_unit(&meta, i, f)?;
    let positive = |name: String, value: f64| {
        if meta.positive && (value <= 0.0 || value.is_nan()) {
            return Err(DesignError::NonPositive {
                field: name,
                parameter: f.parameter.clone(),
                value,
            });
        }
        Ok(())
    };
    match (&f.levels, ranged) {
        (Some(levels), false) => {
            for (l, &value) in levels.iter().enumerate() {
                positive(field(&format!("levels[{l}]")), value)?;
            }
            Ok(FactorValues::Levels(levels.clone()))
        }
        _ => {
            let min = f.min.ok_or_else(|| {
                required("min", "the lower end of the factor's range, in SI units")
            })?;
            let max = f.max.ok_or_else(|| {
                required("max", "the upper end of the factor's range, in SI units")
            })?;
            let log = f.log.unwrap_or(false);
            let range = Range::new(min, max, log).map_err(|problem| {
                // The bound at fault: a non-finite one, `max` of an empty range, `min` of a
                // logarithmic range that reaches zero.
                let bound = match problem {
                    SensitivityError::RangeNotFinite { min, .. } if !min.is_finite() => "min",
                    SensitivityError::LogRangeNotPositive { .. } => "min",
                    _ => "max",
                };
                DesignError::Sampling {
                    field: field(bound),
                    problem,
                }
            })?;
            positive(field("min"), min)?;
            Ok(FactorValues::Range(range))
        }
    }
}

/// The factor's unit must be the parameter's.
fn check_unit(meta: &ParameterMeta, i: usize, f: &FactorSpec) -> Result<(), DesignError> {
    if f.unit != meta.unit {
        return Err(DesignError::UnitMismatch {
            field: format!("factors[{i}].unit"),
            parameter: f.parameter.clone(),
            found: f.unit.clone(),
            expected: meta.unit.clone(),
        });
    }
    Ok(())
}

/// The cases of an orthogonal-array design: the array (named or the smallest that holds the
/// factors), the factors in their columns, one case per row.
fn array_cases(
    spec: &DesignSpec,
    levels: Vec<Vec<f64>>,
) -> Result<(Scheme, Vec<Factor>, Vec<Case>), DesignError> {
    let wanted: Vec<(String, usize)> = spec
        .factors
        .iter()
        .zip(&levels)
        .map(|(f, l)| (f.name.clone(), l.len()))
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
        .zip(levels)
        .zip(&columns)
        .map(|((f, levels), &col)| Factor {
            name: f.name.clone(),
            label: f.label.clone().unwrap_or_else(|| f.name.clone()),
            parameter: f.parameter.clone(),
            unit: f.unit.clone(),
            column: col + 1,
            levels,
            range: None,
        })
        .collect();
    let cases = numbered(
        array
            .rows()
            .iter()
            .map(|row| columns.iter().map(|&c| row[c] + 1).collect())
            .collect(),
    );
    Ok((Scheme::Array(array), factors, cases))
}

/// Cases numbered 1, 2, … in order.
fn numbered(levels: Vec<Vec<usize>>) -> Vec<Case> {
    levels
        .into_iter()
        .enumerate()
        .map(|(r, levels)| Case {
            case: r + 1,
            levels,
        })
        .collect()
}

/// The approval with its conicity range: as written, or TSI's maximum design conicity for
/// the admissible speed (`hunting_results::max_design_conicity`, a figure from memory, and
/// labelled so).
fn resolve_approval(a: &crate::spec::ApprovalSpec) -> Result<Approval, DesignError> {
    let bad = |field: &str, value: f64, expected| DesignError::BadApproval {
        field: format!("approval.{field}"),
        value,
        expected,
    };
    if !(a.max_speed_kmh.is_finite() && a.max_speed_kmh > 0.0) {
        return Err(bad(
            "max_speed_kmh",
            a.max_speed_kmh,
            "a positive speed in km/h",
        ));
    }
    match a.conicity {
        Some([low, high]) => {
            for (i, v) in [low, high].into_iter().enumerate() {
                if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                    return Err(bad(
                        &format!("conicity[{i}]"),
                        v,
                        "an equivalent conicity between 0 and 1",
                    ));
                }
            }
            if low >= high {
                return Err(bad(
                    "conicity[1]",
                    high,
                    "the range's upper end above its lower end",
                ));
            }
            Ok(Approval {
                max_speed_kmh: a.max_speed_kmh,
                conicity: [low, high],
                conicity_source: "design".into(),
            })
        }
        None => Ok(Approval {
            max_speed_kmh: a.max_speed_kmh,
            conicity: [0.0, hunting_results::max_design_conicity(a.max_speed_kmh)],
            conicity_source: hunting_results::TSI_CONICITY_SOURCE.into(),
        }),
    }
}
