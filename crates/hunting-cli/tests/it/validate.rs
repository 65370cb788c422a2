//! `hunting validate` snapshots: the shipped designs, and one bad file per kind of error.

use crate::support::{hunting, root};

#[test]
fn validate_l49() {
    let out = hunting(&root(), &["validate", "designs/l49.json"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    insta::assert_snapshot!(out.stdout);
}

fn error_for(name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut design: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root().join("designs/smoke.json")).unwrap())
            .unwrap();
    edit(&mut design);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join(name),
        serde_json::to_string_pretty(&design).unwrap(),
    )
    .unwrap();
    let out = hunting(dir.path(), &["validate", name]);
    assert_eq!(out.code, 2, "{}", out.stdout);
    out.stderr
}

#[test]
fn validate_errors() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("malformed.json"),
        "{\n  \"name\": \"x\"\n  \"factors\": []\n}\n",
    )
    .unwrap();
    let malformed = hunting(dir.path(), &["validate", "malformed.json"]).stderr;
    let unknown_field = error_for("unknown_field.json", |d| d["factors"][0]["step"] = 1.into());
    let missing_field = error_for("missing_field.json", |d| {
        d["factors"][0].as_object_mut().unwrap().remove("unit");
    });
    let levels = error_for("levels.json", |d| {
        d["factors"][1]["levels"] = serde_json::json!([1.0, 2.0])
    });
    let positive = error_for("positive.json", |d| {
        d["factors"][2]["levels"][0] = (-5.0).into()
    });
    let duplicate = error_for("duplicate.json", |d| {
        d["factors"][3]["name"] = d["factors"][0]["name"].clone()
    });
    let too_many = error_for("too_many.json", |d| {
        let extra = serde_json::json!({ "name": "k8", "parameter": "secondary.vertical_stiffness",
                                        "unit": "N/m", "levels": [1.0, 2.0, 3.0] });
        d["factors"].as_array_mut().unwrap().push(extra);
    });
    let unknown_parameter = error_for("unknown_parameter.json", |d| {
        d["factors"][0]["parameter"] = "yaw_damper.dampng".into()
    });
    insta::assert_snapshot!(
        [
            malformed,
            unknown_field,
            missing_field,
            levels,
            positive,
            duplicate,
            too_many,
            unknown_parameter
        ]
        .join("")
    );
}
