//! Fuzzing the dynamics crate's file parsers (issue 14, part 5): vehicle JSON, SIMPACK and
//! two-column profiles, and DYTSI's RSGEO table. Each gets arbitrary text and mutations of
//! a real file; every input parses to a value that keeps the parser's promises or to an
//! error that says what and where; none panics. Each target over mutations also counts the
//! inputs every parser accepted and refused, prints the counts, and fails unless both
//! happened (`hunting_testkit::fuzz_both_ways`). `PROPTEST_CASES` sets the count
//! (`just fuzz` runs 10⁶); the default keeps CI's share short.

use std::path::{Path, PathBuf};

use hunting_dynamics::contact::{Piece, Profile, RailProfile, WheelProfile};
use hunting_dynamics::cooperrider::RsgeoTable;
use hunting_dynamics::{CooperriderParams, DynamicsError, VehicleParams, VehicleSpec};
use hunting_testkit::{
    Verdict, arbitrary_text, fuzz_both_ways, fuzz_config, mutated_json, mutated_text,
};
use proptest::prelude::*;

use crate::data;

/// Inputs per target in a plain `cargo test` (CI). Measured on the project's 2-core VM in the
/// test profile, one thread: 10 000 inputs of all ten fuzz targets of the workspace take
/// about 19 s together (docs/testing.md "Fuzzing"), inside CI's 60 s for fuzzing.
const CI_CASES: u32 = 10_000;

/// The (absolute) file name errors must carry.
const VEHICLE_FILE: &str = "/fuzz/vehicle.json";
const PROFILE_FILE: &str = "/fuzz/profile.prw";
const RSGEO_FILE: &str = "/fuzz/RSGEO.dat";

fn repository(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Whether an error's message says something and, where the error type carries the file,
/// names it (parameter errors name the parameter; the CLI adds the file).
fn check_error(e: &DynamicsError, file: &str) -> Result<(), TestCaseError> {
    let shown = e.to_string();
    prop_assert!(!shown.trim().is_empty(), "empty error {e:?}");
    match e {
        DynamicsError::InvalidParameter { name, .. } | DynamicsError::UnknownParameter { name } => {
            prop_assert!(!name.is_empty() && shown.contains(name.as_str()), "{shown}");
        }
        _ => prop_assert!(shown.contains(file), "error without the file: {shown}"),
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Vehicle JSON

const VEHICLE_WORDS: &[&str] = &["model", "cooperrider", "crh2", "rsgeo_table", "\"model\""];

fn vehicle_seeds() -> Vec<serde_json::Value> {
    let crh2 = serde_json::to_value(VehicleParams::crh2_default()).unwrap();
    let cooperrider = serde_json::from_str(&read(&repository(
        "designs/vehicles/dytsi-cooperrider.json",
    )))
    .unwrap();
    vec![crh2, cooperrider]
}

#[test]
fn every_vehicle_seed_is_valid() {
    for seed in vehicle_seeds() {
        VehicleSpec::from_json(&seed.to_string(), Path::new(VEHICLE_FILE)).unwrap();
    }
}

fn check_vehicle(text: &str) -> Result<[Verdict; 1], TestCaseError> {
    let result = VehicleSpec::from_json(text, Path::new(VEHICLE_FILE));
    let verdict = Verdict::of(&result);
    match result {
        Err(e) => check_error(&e, VEHICLE_FILE)?,
        Ok(spec) => {
            // A parsed vehicle is valid, and writes back to the same vehicle.
            prop_assert!(spec.validate().is_ok());
            if let VehicleSpec::Cooperrider(CooperriderParams { rsgeo_table, .. }) = &spec {
                prop_assert!(rsgeo_table.starts_with("/fuzz") || rsgeo_table.is_absolute());
            }
            let written = serde_json::to_string(&spec).unwrap();
            let again = VehicleSpec::from_json(&written, Path::new(VEHICLE_FILE)).ok();
            prop_assert_eq!(again, Some(spec));
        }
    }
    Ok([verdict])
}

// ---------------------------------------------------------------------------------------
// Profiles

const SIMPACK_WORDS: &[&str] = &[
    "point.begin",
    "point.end",
    "units.len.f",
    "units.len.f = 1",
    "units.len.f = 1e-320",
    "header.begin",
    "spline.begin",
    "=",
    "1000",
    "0.001",
];

const TEXT_WORDS: &[&str] = &["#", "%", "!", ",", ";", "\t", "0", "1", "-1"];

/// The benchmark's two files, and a short one (every 20th wheel point) where the unit and
/// block keywords are a larger share of the tokens an edit can hit.
fn simpack_seeds() -> Vec<String> {
    let wheel = read(&data("profiles/MBench_S1002_v3.prw"));
    let rail = read(&data("profiles/MBench_UIC60_v3.prr"));
    let mut short = String::from("units.len.f = +1.0e+03 ! mm\npoint.begin\n");
    let begin = wheel.find("point.begin").unwrap();
    let end = wheel.find("point.end").unwrap();
    for line in wheel[begin..end].lines().skip(1).step_by(20) {
        short.push_str(line);
        short.push('\n');
    }
    short.push_str("point.end\n");
    vec![wheel, rail, short]
}

/// Two-column files written from the SIMPACK points: the wheel in increasing order with
/// blanks and `#` comments, the rail decreasing with commas and `%` comments.
fn text_seeds() -> Vec<String> {
    let points = |text: &str| -> Vec<(String, String)> {
        let begin = text.find("point.begin").unwrap();
        let end = text.find("point.end").unwrap();
        text[begin..end]
            .lines()
            .skip(1)
            .filter_map(|l| {
                let mut t = l.split('!').next()?.split_whitespace();
                Some((t.next()?.to_string(), t.next()?.to_string()))
            })
            .collect()
    };
    let seeds = simpack_seeds();
    let mut wheel = String::from("# S1002 (MBench), lateral height in mm\n");
    for (u, z) in points(&seeds[0]) {
        wheel.push_str(&format!("{u} {z}\n"));
    }
    let mut rail = String::from("% UIC60 (MBench), decreasing\n");
    for (u, z) in points(&seeds[1]).into_iter().rev() {
        rail.push_str(&format!("{u},\t{z} % point\n"));
    }
    vec![wheel, rail]
}

#[test]
fn every_profile_seed_is_valid() {
    for seed in simpack_seeds() {
        WheelProfile::parse_simpack(&seed, Path::new(PROFILE_FILE), 0.07).unwrap();
        RailProfile::parse_simpack(&seed, Path::new(PROFILE_FILE), 0.0).unwrap();
    }
    for seed in text_seeds() {
        let wheel = WheelProfile::parse_text(&seed, Path::new(PROFILE_FILE), 0.07).unwrap();
        assert!(wheel.profile.pieces().len() > 100);
        RailProfile::parse_text(&seed, Path::new(PROFILE_FILE), 0.0).unwrap();
    }
}

/// What a loaded profile promises: at least three contiguous spline pieces over strictly
/// increasing, finite knots, with finite coefficients, so that every evaluation is finite.
fn check_profile(profile: &Profile) -> Result<(), TestCaseError> {
    let pieces = profile.pieces();
    prop_assert!(pieces.len() >= 3, "{} pieces", pieces.len());
    let mut previous_end = None;
    for piece in pieces {
        let Piece::Cubic {
            start,
            end,
            coefficients,
        } = piece
        else {
            return Err(TestCaseError::fail("a file profile is cubic pieces"));
        };
        prop_assert!(start.is_finite() && end.is_finite() && start < end);
        prop_assert!(
            coefficients.iter().all(|c| c.is_finite()),
            "non-finite spline coefficients {coefficients:?} on [{start}, {end}] mm"
        );
        if let Some(e) = previous_end {
            prop_assert_eq!(e, *start, "contiguous pieces");
        }
        previous_end = Some(*end);
        let p = profile.eval(0.5 * (start + end) * 1e-3);
        prop_assert!(p.z.is_finite() && p.slope.is_finite() && p.second_derivative.is_finite());
    }
    Ok(())
}

fn check_profile_result<T>(
    result: Result<T, DynamicsError>,
    profile: impl Fn(&T) -> &Profile,
) -> Result<Verdict, TestCaseError> {
    let verdict = Verdict::of(&result);
    match result {
        Ok(p) => check_profile(profile(&p))?,
        Err(e) => check_error(&e, PROFILE_FILE)?,
    }
    Ok(verdict)
}

/// The parsers of a profile file, in the order of the verdicts below.
const PROFILE_PARSERS: [&str; 2] = ["wheel", "rail"];

fn check_simpack(text: &str) -> Result<[Verdict; 2], TestCaseError> {
    let path = Path::new(PROFILE_FILE);
    Ok([
        check_profile_result(WheelProfile::parse_simpack(text, path, 0.07), |w| {
            &w.profile
        })?,
        check_profile_result(RailProfile::parse_simpack(text, path, 0.0), |r| &r.profile)?,
    ])
}

fn check_two_column(text: &str) -> Result<[Verdict; 2], TestCaseError> {
    let path = Path::new(PROFILE_FILE);
    Ok([
        check_profile_result(WheelProfile::parse_text(text, path, 0.07), |w| &w.profile)?,
        check_profile_result(RailProfile::parse_text(text, path, 0.0), |r| &r.profile)?,
    ])
}

// ---------------------------------------------------------------------------------------
// RSGEO

const RSGEO_WORDS: &[&str] = &["#", "\"y\"", "0", "1", "66000", "-1e-3", "1e-3", "0.425"];

/// The bundled table with every 100th row (35 rows from −17 to +17 mm): the same format and
/// checks at a thirtieth of the parse time per input.
fn rsgeo_seeds() -> Vec<String> {
    let full = read(&CooperriderParams::bundled_table());
    let mut lines = full.lines();
    let mut seed = String::new();
    for _ in 0..2 {
        seed.push_str(lines.next().unwrap());
        seed.push('\n');
    }
    let rows: Vec<&str> = lines.collect();
    for (i, row) in rows.iter().enumerate() {
        if i % 100 == 0 || i + 1 == rows.len() {
            seed.push_str(row);
            seed.push('\n');
        }
    }
    vec![seed]
}

#[test]
fn the_rsgeo_seed_is_valid() {
    let table = RsgeoTable::parse(&rsgeo_seeds()[0], Path::new(RSGEO_FILE)).unwrap();
    assert!(table.rows() > 30, "{} rows", table.rows());
}

fn check_rsgeo(text: &str) -> Result<[Verdict; 1], TestCaseError> {
    let result = RsgeoTable::parse(text, Path::new(RSGEO_FILE));
    let verdict = Verdict::of(&result);
    match result {
        Err(e) => check_error(&e, RSGEO_FILE)?,
        Ok(table) => {
            // At least four rows, y = 0 inside, and finite interpolated values there and at
            // the derailment limit on both sides.
            prop_assert!(table.rows() >= 4);
            let limit = table.max_displacement();
            prop_assert!(limit.is_finite() && limit > 0.0);
            for y in [-limit, 0.0, 0.5 * limit, limit] {
                let p = table.at(y);
                prop_assert!(p.is_some(), "no value at y = {y}");
                let p = p.unwrap();
                let values = [
                    p.normal_force,
                    p.contact_angle,
                    p.semi_axis_a,
                    p.semi_axis_b,
                    p.contact_position,
                    p.rolling_radius,
                    p.c11,
                    p.c22,
                    p.c23,
                    p.penetration,
                ];
                prop_assert!(
                    values.iter().all(|v| v.is_finite()),
                    "non-finite value at y = {y}: {p:?}"
                );
            }
        }
    }
    Ok([verdict])
}

// Arbitrary text: almost every input is refused (random bytes are rarely a valid file), so
// these targets check the property only; the mutated targets below are held to both outcomes.
proptest! {
    #![proptest_config(fuzz_config(CI_CASES))]

    #[test]
    fn fuzz_vehicle_json_arbitrary(text in arbitrary_text(VEHICLE_WORDS)) {
        check_vehicle(&text)?;
    }

    #[test]
    fn fuzz_simpack_profile_arbitrary(text in arbitrary_text(SIMPACK_WORDS)) {
        check_simpack(&text)?;
    }

    #[test]
    fn fuzz_two_column_profile_arbitrary(text in arbitrary_text(TEXT_WORDS)) {
        check_two_column(&text)?;
    }

    #[test]
    fn fuzz_rsgeo_table_arbitrary(text in arbitrary_text(RSGEO_WORDS)) {
        check_rsgeo(&text)?;
    }
}

#[test]
fn fuzz_vehicle_json_mutated() {
    fuzz_both_ways(
        "fuzz_vehicle_json_mutated",
        ["vehicle"],
        CI_CASES,
        mutated_json(vehicle_seeds(), VEHICLE_WORDS),
        |text| check_vehicle(&text),
    );
}

#[test]
fn fuzz_simpack_profile_mutated() {
    fuzz_both_ways(
        "fuzz_simpack_profile_mutated",
        PROFILE_PARSERS,
        CI_CASES,
        mutated_text(simpack_seeds(), SIMPACK_WORDS),
        |text| check_simpack(&text),
    );
}

#[test]
fn fuzz_two_column_profile_mutated() {
    fuzz_both_ways(
        "fuzz_two_column_profile_mutated",
        PROFILE_PARSERS,
        CI_CASES,
        mutated_text(text_seeds(), TEXT_WORDS),
        |text| check_two_column(&text),
    );
}

#[test]
fn fuzz_rsgeo_table_mutated() {
    fuzz_both_ways(
        "fuzz_rsgeo_table_mutated",
        ["rsgeo"],
        CI_CASES,
        mutated_text(rsgeo_seeds(), RSGEO_WORDS),
        |text| check_rsgeo(&text),
    );
}
