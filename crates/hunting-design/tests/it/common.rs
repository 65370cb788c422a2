//! Test support: a parameter catalogue and design JSON builders.

use hunting_design::{ParameterCatalog, ParameterMeta};

/// The seed's Table 1 parameter names (as in the dynamics registry) and one that may be
/// negative, to test the positivity rule both ways.
pub struct TestCatalog;

pub const NAMES: &[(&str, &str, bool)] = &[
    ("primary.longitudinal_stiffness", "N/m", true),
    ("primary.lateral_stiffness", "N/m", true),
    ("yaw_damper.series_stiffness", "N/m", true),
    ("yaw_damper.damping", "N·s/m", true),
    ("lateral_damper.series_stiffness", "N/m", true),
    ("lateral_damper.damping", "N·s/m", true),
    ("secondary.horizontal_stiffness", "N/m", true),
    ("secondary.vertical_stiffness", "N/m", true),
    ("track.lateral_offset", "m", false),
];

impl ParameterCatalog for TestCatalog {
    fn lookup(&self, name: &str) -> Option<ParameterMeta> {
        NAMES
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|(_, unit, positive)| ParameterMeta {
                unit: unit.to_string(),
                positive: *positive,
            })
    }
    fn names(&self) -> Vec<&str> {
        NAMES.iter().map(|(n, _, _)| *n).collect()
    }
}

/// A small valid design: L9 with three factors, two situations, both analyses.
pub fn small_design() -> serde_json::Value {
    serde_json::json!({
        "name": "small",
        "title": "test design",
        "array": "L9",
        "factors": [
            { "name": "k1", "parameter": "primary.longitudinal_stiffness", "unit": "N/m",
              "levels": [1.0e7, 1.2e7, 1.4e7] },
            { "name": "c4", "parameter": "yaw_damper.damping", "unit": "N·s/m",
              "levels": [2.0e5, 2.4e5, 2.8e5] },
            { "name": "c6", "parameter": "lateral_damper.damping", "unit": "N·s/m",
              "levels": [1.0e5, 1.1e5, 1.2e5] }
        ],
        "situations": [
            { "name": "A", "crosswind_ms": null },
            { "name": "B", "crosswind_ms": 5.4 }
        ],
        "analyses": ["linear", "nonlinear"],
        "solver": { "tolerance": 1e-6 },
        "threads": 2
    })
}

pub fn parse(
    value: &serde_json::Value,
) -> Result<hunting_design::Design, hunting_design::DesignError> {
    hunting_design::Design::from_json(
        &value.to_string(),
        std::path::Path::new("test.json"),
        &TestCatalog,
    )
}

/// A small Saltelli design: the small design's factors over ranges (one log-uniform), N = 16
/// base rows, so (3 + 2)·16 = 80 cases.
pub fn sobol_design() -> serde_json::Value {
    serde_json::json!({
        "name": "small-sobol",
        "title": "test sampling design",
        "sampling": { "method": "sobol", "n": 16, "seed": 7 },
        "factors": [
            { "name": "k1", "parameter": "primary.longitudinal_stiffness", "unit": "N/m",
              "min": 1.0e7, "max": 1.4e7 },
            { "name": "c4", "parameter": "yaw_damper.damping", "unit": "N·s/m",
              "min": 1.0e5, "max": 1.0e6, "log": true },
            { "name": "y0", "parameter": "track.lateral_offset", "unit": "m",
              "min": -0.002, "max": 0.002 }
        ],
        "situations": [
            { "name": "A", "crosswind_ms": null },
            { "name": "B", "crosswind_ms": 5.4 }
        ],
        "analyses": ["linear", "nonlinear"],
        "solver": { "tolerance": 1e-6 },
        "threads": 2
    })
}
