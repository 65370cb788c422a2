//! Fuzzing the design JSON and its validation (issue 14, part 5): arbitrary text, and
//! mutations of the real designs in `designs/`. Every input gives a `Design` that keeps the
//! invariants below or an error naming the file; none panics. The mutated target also counts
//! the designs accepted and refused, prints the counts, and fails unless both happened
//! (`hunting_testkit::fuzz_both_ways`). `PROPTEST_CASES` sets the count (`just fuzz` runs
//! 10⁶); the default keeps CI's share short.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use hunting_design::{Design, ParameterCatalog, ParameterMeta};
use hunting_testkit::{Verdict, arbitrary_text, fuzz_both_ways, fuzz_config, mutated_json};
use proptest::prelude::*;

use crate::common::{NAMES, small_design, sobol_design};

/// Inputs per target in a plain `cargo test` (CI). Measured on the project's 2-core VM in the
/// test profile, one thread: 10 000 inputs of all ten fuzz targets of the workspace take
/// about 19 s together (docs/testing.md "Fuzzing"), inside CI's 60 s for fuzzing.
const CI_CASES: u32 = 10_000;

/// The file name errors must carry.
const FILE: &str = "fuzz/design.json";

/// The test catalogue and the names the other designs in `designs/` set (`cooperrider.*`,
/// `wheel_rail.*`), so that every design there is valid and its mutations reach the deep
/// checks.
struct FuzzCatalog;

const COOPERRIDER: &[(&str, &str, bool)] = &[
    ("cooperrider.D6", "N·s/m", false),
    ("cooperrider.k6", "N/m", true),
    ("cooperrider.k4", "N/m", true),
    // The wheel/rail names `designs/stability-chart.json` sets.
    ("wheel_rail.rail_inclination", "rad", true),
    ("wheel_rail.track_gauge", "m", true),
];

impl ParameterCatalog for FuzzCatalog {
    fn lookup(&self, name: &str) -> Option<ParameterMeta> {
        NAMES
            .iter()
            .chain(COOPERRIDER)
            .find(|(n, _, _)| *n == name)
            .map(|(_, unit, positive)| ParameterMeta {
                unit: unit.to_string(),
                positive: *positive,
            })
    }
    fn names(&self) -> Vec<&str> {
        NAMES
            .iter()
            .chain(COOPERRIDER)
            .map(|(n, _, _)| *n)
            .collect()
    }
}

/// Words of the format the mutations and the token soup use.
const DICTIONARY: &[&str] = &[
    "name",
    "title",
    "array",
    "factors",
    "fixed",
    "situations",
    "analyses",
    "solver",
    "threads",
    "output",
    "label",
    "parameter",
    "unit",
    "levels",
    "column",
    "sampling",
    "method",
    "\"sobol\"",
    "\"lhs\"",
    "\"full-factorial\"",
    "n",
    "seed",
    "min",
    "max",
    "log",
    "crosswind_ms",
    "\"linear\"",
    "\"nonlinear\"",
    "\"auto\"",
    "\"L4(2^3)\"",
    "\"L18(2^1 3^7)\"",
    "\"L81\"",
    "\"L16\"",
    "\"primary.lateral_stiffness\"",
    "\"track.lateral_offset\"",
    "\"N/m\"",
];

fn designs_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../designs")
}

/// The designs in `designs/` (each valid against [`FuzzCatalog`]), the test suite's small one,
/// and its small sampling designs (`sobol`, `lhs`, `full-factorial`).
fn seeds() -> Vec<serde_json::Value> {
    let mut lhs = sobol_design();
    lhs["sampling"] = serde_json::json!({ "method": "lhs", "n": 20, "seed": 3 });
    let mut factorial = small_design();
    factorial
        .as_object_mut()
        .expect("an object")
        .remove("array");
    factorial["sampling"] = serde_json::json!({ "method": "full-factorial" });
    let mut seeds = vec![small_design(), sobol_design(), lhs, factorial];
    let mut files: Vec<PathBuf> = std::fs::read_dir(designs_dir())
        .expect("designs/ is readable")
        .map(|e| e.expect("designs/ entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    assert!(files.len() >= 4, "expected the designs of designs/");
    for file in files {
        let text = std::fs::read_to_string(&file).expect("design file is readable");
        seeds.push(serde_json::from_str(&text).expect("design file is JSON"));
    }
    seeds
}

#[test]
fn every_seed_is_a_valid_design() {
    // The mutations start from valid designs, so that one edit lands in validation.
    for seed in seeds() {
        Design::from_json(&seed.to_string(), Path::new(FILE), &FuzzCatalog)
            .unwrap_or_else(|e| panic!("seed {} is invalid: {e}", seed["name"]));
    }
}

/// The property: an error names the file and says something; a design keeps its invariants.
fn check(text: &str) -> Result<[Verdict; 1], TestCaseError> {
    let result = Design::from_json(text, Path::new(FILE), &FuzzCatalog);
    let verdict = Verdict::of(&result);
    match result {
        Err(e) => {
            let shown = e.to_string();
            prop_assert!(shown.starts_with(FILE), "error without the file: {shown}");
            prop_assert!(shown.len() > FILE.len() + 2, "empty error: {shown}");
        }
        Ok(d) => check_design(&d)?,
    }
    Ok([verdict])
}

fn check_design(d: &Design) -> Result<(), TestCaseError> {
    prop_assert!(!d.factors.is_empty() && !d.situations.is_empty() && !d.analyses.is_empty());
    prop_assert!(d.threads >= 1);
    prop_assert!(
        d.analyses.windows(2).all(|w| w[0] < w[1]),
        "analyses sorted, unique"
    );
    let columns: BTreeSet<usize> = d.factors.iter().map(|f| f.column).collect();
    prop_assert_eq!(columns.len(), d.factors.len(), "one factor per column");
    match d.array() {
        Some(array) => {
            prop_assert_eq!(d.cases.len(), array.runs());
            let unused = d.unused_columns();
            prop_assert_eq!(unused.len() + d.factors.len(), array.columns());
            for f in &d.factors {
                prop_assert!((1..=array.columns()).contains(&f.column));
                prop_assert_eq!(
                    f.levels.len(),
                    array.column_levels()[f.column - 1],
                    "levels of {}",
                    &f.name
                );
            }
        }
        None => {
            prop_assert!(d.unused_columns().is_empty());
            prop_assert!(d.cases.len() <= hunting_design::MAX_CASES);
            for (i, f) in d.factors.iter().enumerate() {
                prop_assert_eq!(f.column, i + 1);
                if let Some(range) = f.range {
                    prop_assert!(
                        f.levels
                            .iter()
                            .all(|&v| range.min() <= v && v <= range.max())
                    );
                    prop_assert!(f.levels.windows(2).all(|w| w[0] < w[1]), "ascending");
                }
            }
        }
    }
    for f in &d.factors {
        let meta = FuzzCatalog.lookup(&f.parameter);
        prop_assert!(meta.is_some(), "unknown parameter {}", &f.parameter);
        if meta.is_some_and(|m| m.positive) {
            prop_assert!(f.levels.iter().all(|&v| v > 0.0), "{} positive", &f.name);
        }
        prop_assert!(!d.fixed.contains_key(&f.parameter));
    }
    for case in &d.cases {
        prop_assert_eq!(case.levels.len(), d.factors.len());
        for (f, &level) in d.factors.iter().zip(&case.levels) {
            prop_assert!((1..=f.levels.len()).contains(&level));
        }
        let p = d.parameters(case);
        prop_assert!(p.values().all(|v| v.is_finite()));
    }
    let _ = d.resolved_json();
    Ok(())
}

// Arbitrary text is almost always refused, so this target checks the property only; the
// mutated one below is held to both outcomes.
proptest! {
    #![proptest_config(fuzz_config(CI_CASES))]

    #[test]
    fn fuzz_design_json_arbitrary(text in arbitrary_text(DICTIONARY)) {
        check(&text)?;
    }
}

#[test]
fn fuzz_design_json_mutated() {
    fuzz_both_ways(
        "fuzz_design_json_mutated",
        ["design"],
        CI_CASES,
        mutated_json(seeds(), DICTIONARY),
        |text| check(&text),
    );
}
