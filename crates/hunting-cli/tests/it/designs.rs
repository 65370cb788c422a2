//! The shipped designs against the seed's Tables 1 and 2.

use hunting_design::{Design, ParameterCatalog, ParameterMeta};

use crate::support::root;

/// The dynamics registry, as the CLI reads it.
struct Registry;

impl ParameterCatalog for Registry {
    fn lookup(&self, name: &str) -> Option<ParameterMeta> {
        hunting_dynamics::parameters::lookup(name).map(|i| ParameterMeta {
            unit: i.unit.to_string(),
            positive: i.positive,
        })
    }
    fn names(&self) -> Vec<&str> {
        hunting_dynamics::parameters::REGISTRY
            .iter()
            .map(|i| i.name)
            .collect()
    }
}

/// Table 1 of Zeng et al. 2015, level 1 and level 7 of each factor and the step between levels
/// (the levels are equally spaced).
const TABLE1: [(&str, f64, f64); 8] = [
    ("primary.longitudinal_stiffness", 11_234_000.0, 16_166_000.0),
    ("primary.lateral_stiffness", 4_501_800.0, 6_478_200.0),
    ("yaw_damper.series_stiffness", 7_232_400.0, 10_407_600.0),
    ("yaw_damper.damping", 200_900.0, 289_100.0),
    (
        "lateral_damper.series_stiffness",
        28_126_000.0,
        40_474_000.0,
    ),
    ("lateral_damper.damping", 96_432.0, 138_768.0),
    ("secondary.horizontal_stiffness", 130_954.0, 188_446.0),
    ("secondary.vertical_stiffness", 812_456.0, 1_169_144.0),
];

#[test]
fn l49_design_is_the_seed_study() {
    let design = Design::from_file(&root().join("designs/l49.json"), &Registry).unwrap();
    assert_eq!(design.array().map(|a| a.name()), Some("L49(7^8)"));
    for (f, (parameter, first, last)) in design.factors.iter().zip(TABLE1) {
        assert_eq!(f.parameter, parameter);
        assert_eq!(f.levels.len(), 7);
        assert_eq!((f.levels[0], f.levels[6]), (first, last));
        // Equal steps: level 4 is the midpoint (Table 1).
        assert_eq!(f.levels[3], (first + last) / 2.0);
    }
    let table2 = std::fs::read_to_string(
        root().join("crates/hunting-design/tests/data/seed_table2_design.txt"),
    )
    .unwrap();
    let rows: Vec<Vec<usize>> = table2
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            l.split_whitespace()
                .skip(1)
                .map(|t| t.parse().unwrap())
                .collect()
        })
        .collect();
    let cases: Vec<Vec<usize>> = design.cases.iter().map(|c| c.levels.clone()).collect();
    assert_eq!(cases, rows);
    let winds: Vec<Option<f64>> = design.situations.iter().map(|s| s.crosswind_ms).collect();
    assert_eq!(winds, vec![None, Some(5.4), Some(10.7)]);
    assert_eq!(design.analyses.len(), 2);
    assert_eq!(design.threads, 2);
}

#[test]
fn smoke_design_is_valid_and_small() {
    let design = Design::from_file(&root().join("designs/smoke.json"), &Registry).unwrap();
    assert_eq!(design.array().map(|a| a.name()), Some("L9(3^4)"));
    assert!(design.cases.len() * design.situations.len() * design.analyses.len() <= 36);
}
