//! DYTSI's Cooperrider car through the real binary: `--vehicle` in `linear`, `vehicle show`,
//! `simulate` and a design's `solver.vehicle`; errors of a bad vehicle file.

use hunting_dynamics::{CooperriderCar, LinearSettings, VehicleSpec, linear_critical_speed};

use crate::support::{hunting, root};

const VEHICLE: &str = "designs/vehicles/dytsi-cooperrider.json";

/// The number after `label` on the line starting with it.
fn number_after(text: &str, label: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.starts_with(label))
        .unwrap_or_else(|| panic!("no `{label}` in {text}"));
    line[label.len()..]
        .split_whitespace()
        .next()
        .and_then(|v| v.trim_end_matches(',').parse().ok())
        .unwrap_or_else(|| panic!("no number in {line}"))
}

#[test]
fn linear_with_the_cooperrider_vehicle_prints_the_librarys_critical_speed_and_frequency() {
    let out_dir = tempfile::tempdir().unwrap();
    let out = hunting(
        &root(),
        &[
            "linear",
            "--vehicle",
            VEHICLE,
            "--out",
            out_dir.path().to_str().unwrap(),
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    let printed = number_after(&out.stdout, "linear critical speed:");
    // The same car through the library: the CLI prints its result to the 0.1 km/h printed.
    let VehicleSpec::Cooperrider(params) =
        VehicleSpec::from_json_file(&root().join(VEHICLE)).unwrap()
    else {
        panic!("not a cooperrider vehicle");
    };
    let car = CooperriderCar::new(&params).unwrap();
    let r = linear_critical_speed(&car, &LinearSettings::default()).unwrap();
    let vc = r.outcome.critical_speed().unwrap() * 3.6;
    assert!(
        (printed - vc).abs() <= 0.05 + 1e-9,
        "printed {printed}, library {vc}"
    );
    let hz = out
        .stdout
        .lines()
        .find(|l| l.starts_with("hunting mode:"))
        .and_then(|l| l.split(", ").nth(1))
        .and_then(|f| f.trim_end_matches(" Hz").parse::<f64>().ok())
        .unwrap_or_else(|| panic!("no frequency in {}", out.stdout));
    assert!(hz > 0.0, "{}", out.stdout);
    assert!(out_dir.path().join("root_locus.csv").is_file());
}

#[test]
fn vehicle_show_lists_the_cooperrider_parameters_with_sources() {
    let out = hunting(&root(), &["vehicle", "show", "--vehicle", VEHICLE]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(out.stdout.contains("model: cooperrider"), "{}", out.stdout);
    for name in [
        "cooperrider.k1",
        "cooperrider.D6",
        "cooperrider.poisson_ratio",
    ] {
        assert!(out.stdout.contains(name), "{name}: {}", out.stdout);
    }
    assert!(
        out.stdout
            .contains("inputBifurcation-Cooperrider-straight.xml")
    );
}

#[test]
fn simulate_with_the_cooperrider_vehicle_reports_the_running_summary() {
    let out_dir = tempfile::tempdir().unwrap();
    let out = hunting(
        &root(),
        &[
            "simulate",
            "--vehicle",
            VEHICLE,
            "--speed-kmh",
            "144",
            "--duration-s",
            "2",
            "--out",
            out_dir.path().to_str().unwrap(),
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    for text in [
        "largest |y|: wheelset1",
        "flange contact:",
        "derailment: none",
    ] {
        assert!(out.stdout.contains(text), "{text}: {}", out.stdout);
    }
    assert!(out_dir.path().join("time_history.csv").is_file());
}

#[test]
fn a_crosswind_on_the_cooperrider_car_is_an_error() {
    let out = hunting(
        &root(),
        &["linear", "--vehicle", VEHICLE, "--crosswind", "10"],
    );
    assert_ne!(out.code, 0);
    assert!(
        out.stderr.contains("no aerodynamic loads"),
        "{}",
        out.stderr
    );
}

#[test]
fn bad_vehicle_files_name_the_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join(VEHICLE)).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // An unknown model kind.
    v["model"] = serde_json::json!("dytsi");
    let path = dir.path().join("unknown-model.json");
    std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let out = hunting(&root(), &["linear", "--vehicle", path.to_str().unwrap()]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(
        out.stderr.contains("unknown-model.json") && out.stderr.contains("`model`"),
        "{}",
        out.stderr
    );
    // A parameter of the wrong type: serde names the field and line.
    v["model"] = serde_json::json!("cooperrider");
    v["k4"] = serde_json::json!("soft");
    let path = dir.path().join("bad-k4.json");
    std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let out = hunting(&root(), &["linear", "--vehicle", path.to_str().unwrap()]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(
        out.stderr.contains("bad-k4.json") && out.stderr.contains("line"),
        "{}",
        out.stderr
    );
    // A missing RSGEO table names the table.
    v["k4"] = serde_json::json!(182300.0);
    v["rsgeo_table"] = serde_json::json!("no-such-RSGEO.dat");
    let path = dir.path().join("no-table.json");
    std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let out = hunting(&root(), &["linear", "--vehicle", path.to_str().unwrap()]);
    assert_ne!(out.code, 0, "{}", out.stderr);
    assert!(out.stderr.contains("no-such-RSGEO.dat"), "{}", out.stderr);
}

#[test]
fn a_design_over_cooperrider_parameters_runs_through_the_runner() {
    let results = tempfile::tempdir().unwrap();
    let reports = results.path().join("reports");
    let out = hunting(
        &root(),
        &[
            "run",
            "designs/dytsi-cooperrider.json",
            "--results",
            results.path().to_str().unwrap(),
            "--report",
            reports.to_str().unwrap(),
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    let dir = results.path().join("dytsi-cooperrider");
    let jobs = std::fs::read_to_string(dir.join("jobs.jsonl")).unwrap();
    assert_eq!(jobs.lines().count(), 4);
    for line in jobs.lines() {
        let r: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(r["status"], "ok", "{line}");
        assert_eq!(r["result"]["outcome"], "critical", "{line}");
    }
    let vehicle = std::fs::read_to_string(dir.join("vehicle.json")).unwrap();
    assert!(vehicle.contains("cooperrider.D6"), "{vehicle}");
    assert!(
        reports
            .join("dytsi-cooperrider")
            .join("index.html")
            .is_file()
    );
}
