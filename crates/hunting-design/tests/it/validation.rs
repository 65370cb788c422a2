//! One test per validation error: each names the file and the line/column or the field.

use hunting_design::DesignError;
use serde_json::json;

use crate::common::{TestCatalog, parse, small_design};

fn message(value: &serde_json::Value) -> String {
    let err = parse(value).unwrap_err();
    let mut text = err.to_string();
    let mut source = std::error::Error::source(&err);
    while let Some(s) = source {
        text.push_str(" | ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

#[test]
fn the_small_design_is_valid() {
    let d = parse(&small_design()).unwrap();
    assert_eq!(d.array().map(|a| a.name()), Some("L9(3^4)"));
    assert_eq!(d.cases.len(), 9);
    assert_eq!(d.unused_columns(), vec![4]);
    assert_eq!(d.threads, 2);
    // Case 4 of L9 is 2 1 2 3: k1 at level 2.
    assert_eq!(d.cases[3].levels, vec![2, 1, 2]);
    assert_eq!(
        d.parameters(&d.cases[3])["primary.longitudinal_stiffness"],
        1.2e7
    );
}

#[test]
fn malformed_json_gives_file_line_and_column() {
    let text = "{\n  \"name\": \"x\",\n  \"factors\": [,]\n}";
    let err =
        hunting_design::Design::from_json(text, std::path::Path::new("bad.json"), &TestCatalog)
            .unwrap_err();
    match &err {
        DesignError::Json {
            file, line, column, ..
        } => {
            assert_eq!(file.to_str(), Some("bad.json"));
            assert_eq!((*line, *column), (3, 15));
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().starts_with("bad.json:3:15: "), "{err}");
}

#[test]
fn unknown_fields_are_refused() {
    let mut d = small_design();
    d["factors"][0]["colour"] = json!("red");
    let m = message(&d);
    assert!(m.contains("unknown field `colour`"), "{m}");
    assert!(m.starts_with("test.json:"), "{m}");
    let mut d = small_design();
    d["thread"] = json!(2);
    assert!(message(&d).contains("unknown field `thread`"));
}

#[test]
fn missing_fields_are_refused() {
    let mut d = small_design();
    d["factors"][1].as_object_mut().unwrap().remove("parameter");
    assert!(message(&d).contains("missing field `parameter`"));
    // crosswind_ms must be written, as null when there is no aerodynamic load.
    let mut d = small_design();
    d["situations"][0]
        .as_object_mut()
        .unwrap()
        .remove("crosswind_ms");
    assert!(message(&d).contains("missing field `crosswind_ms`"));
}

#[test]
fn wrong_number_of_levels_for_the_array() {
    let mut d = small_design();
    d["factors"][2]["levels"] = json!([1.0e5, 1.1e5]);
    let m = message(&d);
    assert!(
        m.contains("factor `c6` has 2 levels") && m.contains("L9(3^4)"),
        "{m}"
    );
}

#[test]
fn non_positive_values_where_positive_is_required() {
    let mut d = small_design();
    d["factors"][1]["levels"][2] = json!(0.0);
    let m = message(&d);
    assert!(
        m.contains("factors[1].levels[2]") && m.contains("not positive"),
        "{m}"
    );
    // A parameter that may be negative accepts a negative level.
    let mut d = small_design();
    d["factors"][2] = json!({ "name": "y0", "parameter": "track.lateral_offset", "unit": "m",
                              "levels": [-0.001, 0.0, 0.001] });
    parse(&d).unwrap();
}

#[test]
fn duplicate_factor_names() {
    let mut d = small_design();
    d["factors"][2]["name"] = json!("k1");
    let m = message(&d);
    assert!(
        m.contains("factors[2].name: duplicate factor name `k1`"),
        "{m}"
    );
}

#[test]
fn more_factors_than_the_array_has_columns() {
    let mut d = small_design();
    let extra = ["primary.lateral_stiffness", "yaw_damper.series_stiffness"];
    for (i, p) in extra.iter().enumerate() {
        d["factors"].as_array_mut().unwrap().push(json!({
            "name": format!("x{i}"), "parameter": p, "unit": "N/m", "levels": [1.0, 2.0, 3.0]
        }));
    }
    let m = message(&d);
    assert!(
        m.contains("5 factors do not fit array L9(3^4), which has 4 columns"),
        "{m}"
    );
}

#[test]
fn unknown_parameter_names_list_the_nearest() {
    let mut d = small_design();
    d["factors"][0]["parameter"] = json!("primary.longitudinal_stifness");
    let m = message(&d);
    assert!(
        m.contains("unknown parameter `primary.longitudinal_stifness`"),
        "{m}"
    );
    assert!(
        m.contains("nearest valid names: primary.longitudinal_stiffness"),
        "{m}"
    );
}

#[test]
fn wrong_unit_and_bad_situations() {
    let mut d = small_design();
    d["factors"][0]["unit"] = json!("kN/m");
    assert!(message(&d).contains("expected `N/m`"));
    let mut d = small_design();
    d["situations"][1]["name"] = json!("A");
    assert!(message(&d).contains("duplicate situation `A`"));
    let mut d = small_design();
    // A negative crosswind is a wind from the other side (issue 39): accepted; a wind beyond
    // any characteristic wind is refused with the reason, naming the field.
    d["situations"][1]["crosswind_ms"] = json!(-5.4);
    assert!(parse(&d).is_ok());
    d["situations"][1]["crosswind_ms"] = json!(61.0);
    let m = message(&d);
    assert!(
        m.contains("situations[1].crosswind_ms")
            && m.contains("beyond any published characteristic wind"),
        "{m}"
    );
}

#[test]
fn automatic_array_and_explicit_columns() {
    let mut d = small_design();
    d["array"] = json!("auto");
    d["factors"][0]["column"] = json!(4);
    let design = parse(&d).unwrap();
    assert_eq!(design.array().map(|a| a.name()), Some("L9(3^4)"));
    let columns: Vec<usize> = design.factors.iter().map(|f| f.column).collect();
    assert_eq!(columns, vec![4, 1, 2]);
    assert_eq!(design.unused_columns(), vec![3]);
}

/// The approval: the TSI default range for the admissible speed (labelled from memory), a
/// given range kept as given, and each bad figure named by its field.
#[test]
fn the_approval_resolves_its_conicity_range_and_names_bad_fields() {
    let mut d = small_design();
    d["approval"] = json!({ "max_speed_kmh": 250.0 });
    let a = parse(&d).unwrap().approval.unwrap();
    // TSI LOC&PAS 4.2.3.4.3 (from memory): 0.20 up to 280 km/h.
    assert_eq!(a.conicity, [0.0, 0.20]);
    assert!(
        a.conicity_source.contains("from memory"),
        "{}",
        a.conicity_source
    );
    d["approval"] = json!({ "max_speed_kmh": 350.0, "conicity": [0.05, 0.4] });
    let a = parse(&d).unwrap().approval.unwrap();
    assert_eq!(
        (a.conicity, a.conicity_source.as_str()),
        ([0.05, 0.4], "design")
    );
    assert!(parse(&small_design()).unwrap().approval.is_none());

    for (approval, field) in [
        (json!({ "max_speed_kmh": -1.0 }), "approval.max_speed_kmh"),
        (
            json!({ "max_speed_kmh": 300.0, "conicity": [0.1, 1.5] }),
            "approval.conicity[1]",
        ),
        (
            json!({ "max_speed_kmh": 300.0, "conicity": [0.3, 0.1] }),
            "approval.conicity[1]",
        ),
    ] {
        let mut d = small_design();
        d["approval"] = approval;
        let m = message(&d);
        assert!(m.contains(field), "{field}: {m}");
    }
    let mut d = small_design();
    d["approval"] = json!({ "max_speed": 300.0 });
    assert!(
        message(&d).contains("max_speed"),
        "an unknown field is refused"
    );
}
