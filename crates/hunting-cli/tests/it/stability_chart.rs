//! The stability chart through the real binary (issue 29): a design over rail inclination
//! records each case's EN 15302 conicity, equal to what `hunting contact` gives for that
//! pair, and the report draws the chart against the design's approval.

use crate::support::{hunting, root};

/// Inclinations 1:N of the design's three levels: LMA on 60E1 at 1:20 and 1:40 has its
/// contact on different parts of the rail head (at 1:20 the 1:20 flank is vertical, the case
/// the folded-rail envelope exists for), at 1:80 near the gauge corner; three conicities.
const INCLINATIONS: [f64; 3] = [20.0, 40.0, 80.0];

#[test]
fn a_design_over_inclination_records_the_contact_commands_conicity_and_draws_the_chart() {
    let tmp = tempfile::tempdir().unwrap();
    let levels: Vec<String> = INCLINATIONS
        .iter()
        .map(|n| format!("{:e}", (1.0f64 / n).atan()))
        .collect();
    let design = format!(
        r#"{{
  "name": "chart",
  "factors": [ {{ "name": "rail_inclination", "parameter": "wheel_rail.rail_inclination",
                  "unit": "rad", "levels": [{}] }} ],
  "situations": [ {{ "name": "A", "crosswind_ms": null }} ],
  "analyses": ["linear"],
  "approval": {{ "max_speed_kmh": 350.0 }}
}}"#,
        levels.join(", ")
    );
    let file = tmp.path().join("chart.json");
    std::fs::write(&file, design).unwrap();
    let results = tmp.path().join("results");
    let reports = tmp.path().join("reports");
    let out = hunting(
        &root(),
        &[
            "run",
            file.to_str().unwrap(),
            "--results",
            results.to_str().unwrap(),
            "--report",
            reports.to_str().unwrap(),
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);

    // Each case's conicity against `hunting contact --inclination N --json` at 3 mm: the same
    // table, sampled at the same nodes, so the same number to the last bit.
    let jobs = std::fs::read_to_string(results.join("chart").join("jobs.jsonl")).unwrap();
    let mut seen = Vec::new();
    for line in jobs.lines() {
        let r: serde_json::Value = serde_json::from_str(line).unwrap();
        let n = INCLINATIONS[r["levels"][0].as_u64().unwrap() as usize - 1];
        let recorded = r["result"]["equivalent_conicity"].as_f64().unwrap();
        let contact = hunting(
            &root(),
            &["contact", "--inclination", &format!("{n}"), "--json"],
        );
        assert_eq!(contact.code, 0, "{}", contact.stderr);
        let v: serde_json::Value = serde_json::from_str(contact.stdout.trim()).unwrap();
        let at_3mm = v["conicity"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["amplitude_mm"].as_f64() == Some(3.0))
            .unwrap()["equivalent_conicity"]
            .as_f64()
            .unwrap();
        assert_eq!(recorded, at_3mm, "1:{n}");
        seen.push(recorded);
    }
    seen.sort_by(f64::total_cmp);
    seen.dedup();
    assert_eq!(seen.len(), 3, "three distinct conicities: {seen:?}");

    let report = reports.join("chart");
    assert!(report.join("charts/stability-chart-A.png").is_file());
    assert!(report.join("charts/stability-chart-A.svg").is_file());
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(html.contains(r#"id="stability""#), "the section");
    // The approval's default range: TSI's table at 350 km/h, labelled as from memory.
    assert!(html.contains("0.00–0.10"), "the approval range");
    assert!(html.contains("from memory"), "the range's status");
}
