//! Sampling designs (issue 31): a `sampling` block instead of `array`, factors over ranges
//! (`sobol`, `lhs`) or levels (`full-factorial`). Parsing, case counts, the cases' values
//! against the sampling crate's own points, stable job ids, errors that name their field, and
//! the pipeline unchanged: the same jobs on 1 and 2 threads, and through a job array and
//! `collect`.

use std::collections::BTreeSet;

use hunting_design::{
    ArrayOptions, ArrayPlan, Design, NoProgress, ParameterCatalog, ParameterMeta, RunMode,
    RunOptions, SamplingMethod, Scheme, TaskOptions, collect, plan, run, run_task,
};
use hunting_sensitivity::{Range, latin_hypercube, saltelli};
use serde_json::{Value, json};

use crate::common::{parse, small_design, sobol_design};
use crate::pipeline::Analytic;

/// The error message, with the file.
fn message(value: &Value) -> String {
    parse(value).unwrap_err().to_string()
}

/// The small design with its array replaced by a full factorial.
fn factorial_design() -> Value {
    let mut d = small_design();
    d.as_object_mut().unwrap().remove("array");
    d["sampling"] = json!({ "method": "full-factorial" });
    d
}

/// The Sobol' design as a Latin hypercube of `n` points.
fn lhs_design(n: usize) -> Value {
    let mut d = sobol_design();
    d["sampling"] = json!({ "method": "lhs", "n": n, "seed": 3 });
    d
}

/// The ranges of [`sobol_design`]'s factors, as its file gives them.
fn ranges() -> Vec<Range> {
    vec![
        Range::new(1.0e7, 1.4e7, false).unwrap(),
        Range::new(1.0e5, 1.0e6, true).unwrap(),
        Range::new(-0.002, 0.002, false).unwrap(),
    ]
}

/// Every case's factor values, in case order and factor order.
fn case_values(d: &Design) -> Vec<Vec<f64>> {
    d.cases
        .iter()
        .map(|c| {
            let p = d.parameters(c);
            d.factors.iter().map(|f| p[&f.parameter]).collect()
        })
        .collect()
}

#[test]
fn a_sobol_design_has_k_plus_two_times_n_cases_in_saltellis_row_order() {
    let d = parse(&sobol_design()).unwrap();
    assert_eq!(d.cases.len(), (3 + 2) * 16);
    assert!(d.array().is_none());
    let Scheme::Sobol { layout, seed } = &d.scheme else {
        panic!("a sobol scheme, not {}", d.scheme);
    };
    assert_eq!((layout.factors(), layout.base_rows(), *seed), (3, 16, 7));
    assert_eq!(d.scheme.method(), Some(SamplingMethod::Sobol));
    assert_eq!(d.scheme.saltelli_layout(), Some(layout));
    assert!(!d.scheme.has_level_means());
    assert_eq!(
        d.scheme.to_string(),
        "sampling sobol (Saltelli, N = 16 base rows, seed 7)"
    );
    // Case c is row c − 1 of the sampling crate's own sample, each coordinate mapped onto its
    // factor's range: the order the Sobol' estimator reads the responses back in.
    let sample = saltelli(3, 16, 7).unwrap();
    let ranges = ranges();
    for (case, (values, u)) in case_values(&d).iter().zip(sample.rows()).enumerate() {
        for (f, ((&x, &u), r)) in values.iter().zip(u).zip(&ranges).enumerate() {
            assert_eq!(
                x.to_bits(),
                r.map(u).to_bits(),
                "case {} factor {f}",
                case + 1
            );
        }
    }
    for (i, f) in d.factors.iter().enumerate() {
        assert_eq!(f.column, i + 1);
        assert_eq!(f.range, Some(ranges[i]));
        // The distinct values, ascending: at most 2N (the A and B columns), all in range.
        assert!(f.levels.windows(2).all(|w| w[0] < w[1]));
        assert!(f.levels.len() <= 2 * 16 && f.levels.len() > 16);
        assert!(
            f.levels
                .iter()
                .all(|&v| ranges[i].min() <= v && v < ranges[i].max())
        );
    }
    // The fixed parameters and the situations are those of any design.
    assert_eq!(d.situations.len(), 2);
    assert_eq!(plan(&d).len(), 80 * 2);
}

#[test]
fn saltelli_case_counts_follow_k_and_n() {
    for (factors, n) in [(1, 2), (2, 8), (3, 256)] {
        let mut d = sobol_design();
        d["factors"].as_array_mut().unwrap().truncate(factors);
        d["sampling"]["n"] = json!(n);
        let design = parse(&d).unwrap();
        assert_eq!(
            design.cases.len(),
            (factors + 2) * n,
            "k = {factors}, N = {n}"
        );
        let numbers: Vec<usize> = design.cases.iter().map(|c| c.case).collect();
        assert_eq!(numbers, (1..=(factors + 2) * n).collect::<Vec<_>>());
    }
}

#[test]
fn the_same_file_gives_the_same_cases_and_job_ids_and_another_seed_other_cases() {
    let text = sobol_design().to_string();
    let read = || Design::from_json(&text, "s.json".as_ref(), &crate::common::TestCatalog);
    let (one, two) = (read().unwrap(), read().unwrap());
    let bits = |d: &Design| -> Vec<Vec<u64>> {
        case_values(d)
            .iter()
            .map(|v| v.iter().map(|x| x.to_bits()).collect())
            .collect()
    };
    assert_eq!(bits(&one), bits(&two));
    assert_eq!(plan(&one), plan(&two));
    assert_eq!(one.resolved_json(), two.resolved_json());
    // Job ids are numbered by case, as an array's: c01 … c80.
    let ids: Vec<String> = plan(&one)
        .iter()
        .flat_map(|c| c.jobs.iter().map(|j| j.input.job_id.clone()))
        .collect();
    assert_eq!(ids.first().map(String::as_str), Some("c01-A-linear"));
    assert_eq!(ids.last().map(String::as_str), Some("c80-B-nonlinear"));
    assert_eq!(ids.iter().collect::<BTreeSet<_>>().len(), 80 * 2 * 2);

    let mut other = sobol_design();
    other["sampling"]["seed"] = json!(8);
    let other = parse(&other).unwrap();
    assert_ne!(bits(&one), bits(&other));
}

#[test]
fn the_resolved_design_names_the_scheme_with_a_column_per_factor() {
    let d = parse(&sobol_design()).unwrap();
    let r = d.resolved();
    assert_eq!(r.array.name, "sobol N=16 seed=7");
    assert_eq!(r.array.runs, 80);
    let counts: Vec<usize> = d.factors.iter().map(|f| f.levels.len()).collect();
    assert_eq!(r.array.columns, counts);
    assert!(r.array.unused_columns.is_empty());
    assert_eq!(r.cases.len(), 80);
    assert_eq!(r.factors[1].levels, d.factors[1].levels);
}

#[test]
fn a_latin_hypercube_design_puts_one_case_in_each_stratum_of_every_factor() {
    let d = parse(&lhs_design(20)).unwrap();
    assert_eq!(d.cases.len(), 20);
    assert_eq!(
        d.scheme,
        Scheme::LatinHypercube {
            points: 20,
            seed: 3
        }
    );
    assert_eq!(d.scheme.name(&[]), "lhs N=20 seed=3");
    let ranges = ranges();
    let points = latin_hypercube(3, 20, 3).unwrap();
    for (case, (values, u)) in case_values(&d).iter().zip(&points).enumerate() {
        for (f, ((&x, &u), r)) in values.iter().zip(u).zip(&ranges).enumerate() {
            assert_eq!(
                x.to_bits(),
                r.map(u).to_bits(),
                "case {} factor {f}",
                case + 1
            );
        }
    }
    // Each factor has 20 distinct values, one per case, so the cases' levels are a
    // permutation of 1 … 20: the rank of a case's value is its stratum.
    for (f, factor) in d.factors.iter().enumerate() {
        assert_eq!(factor.levels.len(), 20);
        let levels: BTreeSet<usize> = d.cases.iter().map(|c| c.levels[f]).collect();
        assert_eq!(levels, (1..=20).collect());
    }
}

#[test]
fn a_full_factorial_design_has_every_level_combination_once() {
    let d = parse(&factorial_design()).unwrap();
    assert_eq!(d.cases.len(), 3 * 3 * 3);
    assert_eq!(d.scheme, Scheme::FullFactorial);
    assert!(d.scheme.has_level_means());
    let combinations: BTreeSet<&Vec<usize>> = d.cases.iter().map(|c| &c.levels).collect();
    assert_eq!(combinations.len(), 27);
    // The levels as written, in their order; the last factor fastest.
    assert_eq!(d.factors[0].levels, vec![1.0e7, 1.2e7, 1.4e7]);
    assert!(d.factors.iter().all(|f| f.range.is_none()));
    assert_eq!(d.cases[1].levels, vec![1, 1, 2]);
    assert_eq!(d.parameters(&d.cases[26])["lateral_damper.damping"], 1.2e5);
    assert_eq!(d.resolved().array.name, "full-factorial 3x3x3");
}

#[test]
fn sampling_errors_name_the_field_and_what_was_expected() {
    let mut cases: Vec<(Value, &str)> = Vec::new();
    let mut both = sobol_design();
    both["array"] = json!("L9");
    cases.push((
        both,
        "sampling: a design takes its cases from an `array` or from a `sampling` block, not both",
    ));

    let mut levels = sobol_design();
    levels["factors"][0]["levels"] = json!([1.0e7, 1.2e7]);
    cases.push((levels, "factors[0].levels: not used by sampling method `sobol`: a sample draws the factor from its range: give `min` and `max` instead"));
    let mut no_min = sobol_design();
    no_min["factors"][1].as_object_mut().unwrap().remove("min");
    cases.push((no_min, "factors[1].min: required by sampling method `sobol`: expected the lower end of the factor's range, in SI units"));
    let mut no_max = lhs_design(8);
    no_max["factors"][2].as_object_mut().unwrap().remove("max");
    cases.push((no_max, "factors[2].max: required by sampling method `lhs`"));
    let mut column = sobol_design();
    column["factors"][0]["column"] = json!(1);
    cases.push((column, "factors[0].column: not used by sampling method `sobol`: only an orthogonal array has columns"));
    let mut empty = sobol_design();
    empty["factors"][0]["max"] = json!(1.0e7);
    cases.push((
        empty,
        "factors[0].max: range [10000000, 10000000]: min must be less than max",
    ));
    let mut log = sobol_design();
    log["factors"][2]["log"] = json!(true);
    cases.push((
        log,
        "factors[2].min: logarithmic range [-0.002, 0.002]: both bounds must be greater than zero",
    ));
    let mut positive = sobol_design();
    positive["factors"][0]["min"] = json!(0.0);
    cases.push((
        positive,
        "factors[0].min: 0 is not positive, and `primary.longitudinal_stiffness` must be",
    ));
    let mut unit = sobol_design();
    unit["factors"][1]["unit"] = json!("kN·s/m");
    cases.push((
        unit,
        "factors[1].unit: unit `kN·s/m` is not the unit of `yaw_damper.damping`, expected `N·s/m`",
    ));

    for (field, expected) in [
        (
            "n",
            "sampling.n: required by sampling method `sobol`: expected the base rows N",
        ),
        (
            "seed",
            "sampling.seed: required by sampling method `sobol`: expected the scramble seed",
        ),
    ] {
        let mut d = sobol_design();
        d["sampling"].as_object_mut().unwrap().remove(field);
        cases.push((d, expected));
    }
    let mut lhs_seed = lhs_design(8);
    lhs_seed["sampling"].as_object_mut().unwrap().remove("seed");
    cases.push((lhs_seed, "sampling.seed: required by sampling method `lhs`"));
    let mut seed = sobol_design();
    seed["sampling"]["seed"] = json!(1u64 << 32);
    cases.push((seed, "sampling.seed: 4294967296 is too large for method `sobol`: expected an integer from 0 to 4294967295"));
    let mut one = sobol_design();
    one["sampling"]["n"] = json!(1);
    cases.push((
        one,
        "sampling.n: 1 is not a valid sample size: expected at least 2",
    ));
    let mut long = sobol_design();
    long["sampling"]["n"] = json!(70_000);
    cases.push((
        long,
        "sampling.n: 70000 base rows: the Sobol' sequence has at most 65536 points",
    ));
    cases.push((
        lhs_design(70_000),
        "sampling.n: 70000 is not a valid sample size: expected at most 65536 points",
    ));
    let mut confirm = sobol_design();
    confirm["confirm"] = json!(true);
    cases.push((confirm, "confirm: the Taguchi confirmation needs the level means of an orthogonal array or a full factorial, and sampling sobol (Saltelli, N = 16 base rows, seed 7) has none"));

    let mut range_in_array = small_design();
    range_in_array["factors"][0]["min"] = json!(1.0);
    cases.push((
        range_in_array,
        "factors[0].min: not used by an orthogonal-array design: its factors take `levels`",
    ));
    let mut log_in_array = small_design();
    log_in_array["factors"][0]["log"] = json!(false);
    cases.push((
        log_in_array,
        "factors[0].log: not used by an orthogonal-array design",
    ));
    let mut no_levels = small_design();
    no_levels["factors"][2]
        .as_object_mut()
        .unwrap()
        .remove("levels");
    cases.push((no_levels, "factors[2].levels: required by an orthogonal-array design: expected the level values, at least 2, in SI units"));
    let mut ff_n = factorial_design();
    ff_n["sampling"]["n"] = json!(27);
    cases.push((ff_n, "sampling.n: not used by sampling method `full-factorial`: a full factorial has one case per combination"));
    let mut ff_seed = factorial_design();
    ff_seed["sampling"]["seed"] = json!(1);
    cases.push((
        ff_seed,
        "sampling.seed: not used by sampling method `full-factorial`",
    ));
    let mut ff_range = factorial_design();
    ff_range["factors"][1]["max"] = json!(3.0e5);
    cases.push((
        ff_range,
        "factors[1].max: not used by sampling method `full-factorial`",
    ));
    let mut ff_one = factorial_design();
    ff_one["factors"][1]["levels"] = json!([2.0e5]);
    cases.push((
        ff_one,
        "factors[1].levels: a factor needs at least 2 levels, found 1",
    ));
    let mut ff_big = factorial_design();
    for f in ff_big["factors"].as_array_mut().unwrap() {
        f["levels"] = json!((1..=200).map(|l| 1.0e5 * f64::from(l)).collect::<Vec<_>>());
    }
    cases.push((ff_big, "sampling: the design would have 8000000 (200 × 200 × 200 levels) cases, more than the 1048576 a design may have"));

    for (design, expected) in cases {
        let m = message(&design);
        assert!(m.starts_with("test.json: "), "{m}");
        assert!(m.contains(expected), "expected `{expected}` in\n  {m}");
    }
}

/// A catalogue that knows every name, in metres: for designs with more factors than the test
/// catalogue has parameters.
struct AnyName;

impl ParameterCatalog for AnyName {
    fn lookup(&self, _: &str) -> Option<ParameterMeta> {
        Some(ParameterMeta {
            unit: "m".into(),
            positive: false,
        })
    }
    fn names(&self) -> Vec<&str> {
        Vec::new()
    }
}

#[test]
fn too_many_sobol_cases_are_refused_before_the_sample_is_drawn() {
    // k = 15 factors at the sequence's N = 65 536: 17 × 65 536 = 1 114 112 cases, over 2^20.
    let design = |k: usize, n: usize| {
        let factors: Vec<Value> = (0..k)
            .map(|i| {
                json!({ "name": format!("x{i}"), "parameter": format!("p.x{i}"), "unit": "m",
                             "min": 0.0, "max": 1.0 })
            })
            .collect();
        let mut d = sobol_design();
        d["factors"] = json!(factors);
        d["sampling"]["n"] = json!(n);
        Design::from_json(&d.to_string(), "many.json".as_ref(), &AnyName)
    };
    let m = design(15, 65_536).unwrap_err().to_string();
    assert_eq!(
        m,
        "many.json: sampling: the design would have 1114112 cases, more than the 1048576 a design may have"
    );
    // And 129 factors are more than Saltelli's 2k Sobol' dimensions hold.
    let m = design(129, 4).unwrap_err().to_string();
    assert!(m.contains("factors: 129 factors: Saltelli's scheme needs 2k Sobol' dimensions, at most 128 factors"), "{m}");
    // 15 factors at N = 4: 68 cases, accepted.
    assert_eq!(design(15, 4).unwrap().cases.len(), 17 * 4);
}

#[test]
fn unknown_methods_and_fields_of_the_sampling_block_are_refused_with_line_and_column() {
    let mut d = sobol_design();
    d["sampling"]["method"] = json!("sobel");
    let m = message(&d);
    assert!(
        m.contains("unknown variant `sobel`, expected one of `sobol`, `lhs`, `full-factorial`"),
        "{m}"
    );
    assert!(m.starts_with("test.json:1:"), "{m}");
    let mut d = sobol_design();
    d["sampling"]["N"] = json!(16);
    assert!(message(&d).contains("unknown field `N`"));
}

#[test]
fn a_full_factorial_takes_the_confirmation_and_a_sample_skips_it_saying_why() {
    let mut d = factorial_design();
    d["confirm"] = json!(true);
    assert!(parse(&d).unwrap().confirm);
    // `hunting run --confirm` on a sample: nothing planned, every response skipped with the
    // reason.
    let design = parse(&sobol_design()).unwrap();
    let plan = hunting_design::plan_confirmation(&design, &Default::default());
    assert!(plan.targets.is_empty() && plan.signal_noise.is_empty());
    // 2 analyses × (2 situations + the S/N).
    assert_eq!(plan.skipped.len(), 6);
    assert!(
        plan.skipped
            .iter()
            .all(|s| s.reason.contains("has no level means"))
    );
}

fn options(threads: usize) -> RunOptions {
    RunOptions {
        threads,
        mode: RunMode::New,
        program: "test".into(),
        version: "0".into(),
        confirm: false,
    }
}

#[test]
fn a_sampling_design_runs_the_same_on_one_and_two_threads_and_as_a_job_array() {
    let design = parse(&sobol_design()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("one"), tmp.path().join("two"));
    let one = run(&design, &Analytic::new(), &a, &options(1), &NoProgress).unwrap();
    let two = run(&design, &Analytic::new(), &b, &options(2), &NoProgress).unwrap();
    assert_eq!(one.records.len(), 80 * 2 * 2);
    let strip = |s: &hunting_design::RunSummary| {
        s.records
            .values()
            .map(|r| {
                (
                    r.job_id.clone(),
                    r.result.clone(),
                    r.error.clone(),
                    r.input_hash.clone(),
                )
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&one), strip(&two));

    // The same jobs as the tasks of a job array, collected.
    let chains = plan(&design);
    let array = ArrayPlan::new(
        &design,
        &chains,
        &ArrayOptions {
            chunk: 40,
            threads: 2,
            program: "test".into(),
            version: "0".into(),
            code: "build-1".into(),
        },
    );
    let dir = tmp.path().join("array");
    array.write(&dir).unwrap();
    let solver = Analytic::new();
    for task in 0..array.tasks.len() {
        let options = TaskOptions {
            task,
            threads: 2,
            code: "build-1".into(),
        };
        run_task(&design, &solver, &dir, &array, &options, &NoProgress).unwrap();
    }
    let collected = collect(&design, &dir, &array).unwrap();
    assert_eq!(collected.counts.total, 320);
    for file in ["table.csv", "table.parquet"] {
        let local = std::fs::read(a.join(file)).unwrap();
        assert_eq!(std::fs::read(b.join(file)).unwrap(), local, "{file}");
        assert_eq!(std::fs::read(dir.join(file)).unwrap(), local, "{file}");
    }
}
