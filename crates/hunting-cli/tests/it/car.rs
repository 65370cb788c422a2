//! The one-car commands through the real binary: `contact`, `vehicle show`, `linear`.

use crate::support::{hunting, root};

#[test]
fn contact_prints_the_en15302_conicity_and_writes_its_data() {
    let out_dir = tempfile::tempdir().unwrap();
    let out = hunting(
        &root(),
        &[
            "contact",
            "--wheel",
            "s1002",
            "--out",
            out_dir.path().to_str().unwrap(),
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(out.stdout.contains("S1002 on 60E1"), "{}", out.stdout);
    for file in [
        "contact.csv",
        "conicity.csv",
        "delta_r.png",
        "delta_r.svg",
        "conicity.png",
    ] {
        assert!(out_dir.path().join(file).is_file(), "{file}");
    }
    // conicity.csv: amplitudes 0.5..7 mm; tan γe positive and finite at each (a coned
    // profile on an inclined rail has Δr increasing with y, so γe > 0 everywhere).
    let csv = std::fs::read_to_string(out_dir.path().join("conicity.csv")).unwrap();
    let rows: Vec<(f64, f64)> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let (a, c) = l.split_once(',').unwrap();
            (a.parse().unwrap(), c.parse().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 14);
    assert!(rows.iter().all(|&(_, c)| c.is_finite() && c > 0.0), "{csv}");
}

#[test]
fn bad_profile_file_is_an_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("wheel.txt");
    std::fs::write(&file, "0 0\n1 nan\n").unwrap();
    let out = hunting(&root(), &["contact", "--wheel", file.to_str().unwrap()]);
    assert_eq!(out.code, 2);
    assert!(out.stderr.contains("wheel.txt"), "{}", out.stderr);
}

#[test]
fn vehicle_show_lists_every_registry_parameter_and_its_json_round_trips() {
    let out = hunting(&root(), &["vehicle", "show"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    for name in hunting_dynamics::parameters::REGISTRY
        .iter()
        .map(|p| p.name)
    {
        assert!(out.stdout.contains(name), "{name} missing");
    }
    let json = hunting(&root(), &["vehicle", "show", "--json"]);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("car.json");
    std::fs::write(&file, &json.stdout).unwrap();
    let again = hunting(
        &root(),
        &["vehicle", "show", "--vehicle", file.to_str().unwrap()],
    );
    assert_eq!(
        again.stdout, out.stdout,
        "a vehicle file written by --json reads back the same"
    );
}

#[test]
fn linear_with_an_unknown_parameter_is_a_clear_error() {
    let out = hunting(&root(), &["linear", "--set", "yaw_damper.dampng=1"]);
    assert_eq!(out.code, 2);
    assert!(out.stderr.contains("yaw_damper.dampng"), "{}", out.stderr);
}

/// Issue 10: a start 5 mm up the flanges (12 mm; the flange contact begins at 7.01 mm)
/// runs its 20 s and reports the largest |y| and the flange contact.
#[test]
fn simulate_from_the_flanges_runs_and_reports_flange_contact() {
    let out_dir = tempfile::tempdir().unwrap();
    let out = hunting(
        &root(),
        &[
            "simulate",
            "--speed-kmh",
            "300",
            "--disturbance-mm",
            "12",
            "--duration-s",
            "20",
            "--out",
            out_dir.path().to_str().unwrap(),
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(
        out.stdout.contains("largest |y|: wheelset1 12.00 mm"),
        "{}",
        out.stdout
    );
    assert!(
        out.stdout.contains("flange contact: first at t = 0.000 s"),
        "{}",
        out.stdout
    );
    assert!(out.stdout.contains("derailment: none"), "{}", out.stdout);
}

/// `--json` prints the runner's job record: it reads back through the results contract, and
/// its speed is the one the text output prints.
#[test]
fn linear_json_is_the_runners_record_with_the_texts_speed() {
    let out_dir = tempfile::tempdir().unwrap();
    let dir = out_dir.path().to_str().unwrap();
    let text = hunting(&root(), &["linear", "--out", dir]);
    assert_eq!(text.code, 0, "{}", text.stderr);
    let printed: f64 = text
        .stdout
        .lines()
        .find_map(|l| l.strip_prefix("linear critical speed: "))
        .and_then(|l| l.strip_suffix(" km/h"))
        .expect("a speed line")
        .parse()
        .unwrap();
    let json = hunting(
        &root(),
        &["linear", "--json", "--set", "yaw_damper.damping=245000"],
    );
    assert_eq!(json.code, 0, "{}", json.stderr);
    assert_eq!(json.stdout.lines().count(), 1, "{}", json.stdout);
    let record = hunting_results::JobRecord::from_line(json.stdout.trim()).unwrap();
    assert_eq!(record.analysis, hunting_results::Analysis::Linear);
    assert_eq!(record.format_version, hunting_results::FORMAT_VERSION);
    assert_eq!(record.values["yaw_damper.damping"], 245000.0);
    let speed = record.response().speed_kmh().unwrap();
    // 245000 N·s/m is the default yaw damping (vehicle.md), so the speed is the default car's;
    // the text prints it to 0.1 km/h.
    assert!(
        (speed - printed).abs() <= 0.05 + 1e-9,
        "{speed} vs {printed}"
    );
}

/// `hunting nonlinear` prints from the job's output: its critical speed, its cross-check and
/// its bifurcation CSV are those of the record and detail that `--json` prints (one solver
/// path, issue 30), to the text's 0.1 km/h.
#[test]
fn nonlinear_text_and_csv_are_the_json_records() {
    let out_dir = tempfile::tempdir().unwrap();
    let dir = out_dir.path().to_str().unwrap();
    let text = hunting(&root(), &["nonlinear", "--out", dir]);
    assert_eq!(text.code, 0, "{}", text.stderr);
    let number_after = |prefix: &str| -> f64 {
        text.stdout
            .lines()
            .find_map(|l| l.strip_prefix(prefix))
            .and_then(|l| l.split(" km/h").next())
            .unwrap_or_else(|| panic!("no line {prefix:?} in {}", text.stdout))
            .parse()
            .unwrap()
    };
    let json = hunting(&root(), &["nonlinear", "--json"]);
    assert_eq!(json.code, 0, "{}", json.stderr);
    let record = hunting_results::JobRecord::from_line(json.stdout.trim()).unwrap();
    let r = record
        .result
        .as_ref()
        .and_then(|r| r.as_nonlinear())
        .expect("a nonlinear result");
    let vn = r.critical_speed_kmh.expect("a fold");
    assert!((number_after("nonlinear critical speed: ") - vn).abs() <= 0.05 + 1e-9);
    let check = r.cross_check.as_ref().expect("a cross-check");
    assert!(
        (number_after("cross-check at ") - check.above.speed_kmh).abs() <= 0.05 + 1e-9,
        "{}",
        text.stdout
    );
    // The CSV's rows are the detail's bifurcation points, sorted by speed.
    let csv = std::fs::read_to_string(out_dir.path().join("bifurcation.csv")).unwrap();
    let speeds: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(!speeds.is_empty() && speeds.windows(2).all(|w| w[0] <= w[1]));
    assert!(
        speeds
            .iter()
            .any(|v| (v - r.path_following_kmh.unwrap()).abs() < 5.0),
        "the diagram reaches path following's fold: {speeds:?}"
    );
}

#[test]
fn contact_json_gives_the_conicity_the_csv_has() {
    let out_dir = tempfile::tempdir().unwrap();
    let dir = out_dir.path().to_str().unwrap();
    let files = hunting(&root(), &["contact", "--wheel", "s1002", "--out", dir]);
    assert_eq!(files.code, 0, "{}", files.stderr);
    let json = hunting(&root(), &["contact", "--wheel", "s1002", "--json"]);
    assert_eq!(json.code, 0, "{}", json.stderr);
    let v: serde_json::Value = serde_json::from_str(json.stdout.trim()).unwrap();
    assert!(v["name"].as_str().unwrap().contains("S1002 on 60E1"));
    let csv = std::fs::read_to_string(out_dir.path().join("conicity.csv")).unwrap();
    let points = v["conicity"].as_array().unwrap();
    assert_eq!(points.len(), csv.lines().count() - 1);
    for (p, line) in points.iter().zip(csv.lines().skip(1)) {
        let (a, c) = line.split_once(',').unwrap();
        let (a, c): (f64, f64) = (a.parse().unwrap(), c.parse().unwrap());
        assert!((p["amplitude_mm"].as_f64().unwrap() - a).abs() < 1e-9);
        // The CSV prints the shortest round-trip float, so they agree to the last bit.
        assert_eq!(p["equivalent_conicity"].as_f64().unwrap(), c);
    }
}

/// A wind from the other side (issue 39): `--crosswind -5` reaches the range check instead of
/// the argument parser, and by the car's mirror symmetry gives the speed of `--crosswind 5`
/// with the mirrored equilibrium. Out-of-range winds are refused naming the flag.
#[test]
fn a_negative_crosswind_is_the_mirror_image_and_bad_winds_are_refused() {
    let record = |wind: &str| {
        let out = hunting(
            &root(),
            &[
                "linear",
                "--json",
                "--vehicle",
                "designs/vehicles/crh2-s1002.json",
                "--crosswind",
                wind,
            ],
        );
        assert_eq!(out.code, 0, "{wind}: {}", out.stderr);
        let record = hunting_results::JobRecord::from_line(out.stdout.trim()).unwrap();
        record
            .result
            .as_ref()
            .and_then(|r| r.as_linear())
            .cloned()
            .unwrap()
    };
    let (plus, minus) = (record("5"), record("-5"));
    let (a, b) = (
        plus.critical_speed_kmh.unwrap(),
        minus.critical_speed_kmh.unwrap(),
    );
    // The refinement closes its bracket to 0.1 km/h (LinearSettings::tolerance); mirror images
    // give the same scan, so the two agree far within it.
    assert!((a - b).abs() < 1e-3, "{a} vs {b}");
    let (ea, eb) = (plus.equilibrium.unwrap(), minus.equilibrium.unwrap());
    for (wa, wb) in ea.wheelsets.iter().zip(&eb.wheelsets) {
        assert!(
            (wa.lateral_mm + wb.lateral_mm).abs() < 1e-6,
            "{wa:?} / {wb:?}"
        );
        assert!(
            (wa.loads_kn[0] - wb.loads_kn[1]).abs() < 1e-6,
            "{wa:?} / {wb:?}"
        );
    }
    assert!((ea.max_bogie_unloading - eb.max_bogie_unloading).abs() < 1e-9);
    for (wind, expected) in [
        ("nan", "must be a finite number"),
        ("inf", "must be a finite number"),
        ("100", "beyond any published characteristic wind"),
        ("x", "is not a number"),
    ] {
        let out = hunting(&root(), &["linear", "--crosswind", wind]);
        assert_eq!(out.code, 2, "{wind}: {}", out.stderr);
        assert!(
            out.stderr.contains("--crosswind") && out.stderr.contains(expected),
            "{wind}: {}",
            out.stderr
        );
    }
}

/// A wind that lifts a wheel is an outcome of its own (issue 39), with the speed where it
/// happens: not a critical speed and not a solver failure. The default car's reference area
/// raised to 150 m² (fifteen times the EN 14067 reference of 10 m²) in a 40 m/s wind unloads a
/// windward wheel completely (measured: already at the lowest speed searched, 50 km/h), while
/// the seed's 10.7 m/s leaves every wheel loaded.
#[test]
fn a_wind_that_lifts_a_wheel_is_the_wheel_lift_outcome() {
    let out = hunting(
        &root(),
        &[
            "linear",
            "--json",
            "--set",
            "aero.reference_area=150",
            "--crosswind",
            "40",
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    let record = hunting_results::JobRecord::from_line(out.stdout.trim()).unwrap();
    let linear = record
        .result
        .as_ref()
        .and_then(|r| r.as_linear())
        .cloned()
        .unwrap();
    assert_eq!(linear.outcome, hunting_results::LinearOutcome::WheelLift);
    assert_eq!(linear.critical_speed_kmh, None);
    assert!(linear.wheel_lift_kmh.is_some_and(|v| v > 0.0), "{linear:?}");
    // The default wind of the seed leaves every wheel in contact.
    let out = hunting(&root(), &["linear", "--json", "--crosswind", "10.7"]);
    let record = hunting_results::JobRecord::from_line(out.stdout.trim()).unwrap();
    let linear = record.result.as_ref().and_then(|r| r.as_linear()).unwrap();
    let eq = linear
        .equilibrium
        .as_ref()
        .expect("the equilibrium in the record");
    assert!(
        eq.max_bogie_unloading > 0.0 && eq.max_bogie_unloading < 0.9,
        "{eq:?}"
    );
}

/// `hunting crosswind` draws the wheel unloading against the wind per running speed, and the
/// unloading grows with the wind at every speed (the side force and roll moment grow with the
/// relative wind, seed Eq. (10)); a bad speed is refused naming the flag.
#[test]
fn crosswind_draws_the_unloading_and_refuses_bad_speeds() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let out = hunting(
        &root(),
        &["crosswind", "--speed-kmh", "200,350", "--out", d],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    for f in [
        "wheel_unloading.png",
        "wheel_unloading.svg",
        "characteristic_wind.csv",
    ] {
        assert!(dir.path().join(f).exists(), "{f}: {}", out.stdout);
    }
    assert!(out.stdout.contains("ILLUSTRATIVE"), "{}", out.stdout);
    let out = hunting(&root(), &["crosswind", "--speed-kmh", "-5"]);
    assert_ne!(out.code, 0);
    assert!(out.stderr.contains("--speed-kmh"), "{}", out.stderr);
}

/// A one-car command's error names the flag the user typed (issue 43): `--vehicle`, not the
/// design field `solver.vehicle` it stands for.
#[test]
fn a_bad_vehicle_file_is_named_by_its_flag() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-car.json");
    let out = hunting(&root(), &["linear", "--vehicle", missing.to_str().unwrap()]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(
        out.stderr.contains("--vehicle") && !out.stderr.contains("solver.vehicle"),
        "{}",
        out.stderr
    );
    assert!(out.stderr.contains("no-such-car.json"), "{}", out.stderr);
}
