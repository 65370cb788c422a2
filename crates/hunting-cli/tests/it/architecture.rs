//! ARCHITECTURE.md's checkable invariants about which crate may depend on which, read from
//! `cargo metadata` (issue 30, item 7): a new dependency that breaks one fails here, not in
//! review.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// Each workspace crate's dependencies on other workspace crates (normal and build
/// dependencies; dev-dependencies are test support), from `cargo metadata`.
fn workspace_dependencies() -> BTreeMap<String, BTreeSet<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let out = Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("metadata JSON");
    let packages = meta["packages"].as_array().expect("packages");
    let members: BTreeSet<String> = packages
        .iter()
        .filter_map(|p| p["name"].as_str().map(str::to_owned))
        .collect();
    packages
        .iter()
        .map(|p| {
            let name = p["name"].as_str().unwrap_or_default().to_owned();
            let deps = p["dependencies"]
                .as_array()
                .into_iter()
                .flatten()
                .filter(|d| d["kind"].as_str() != Some("dev"))
                .filter_map(|d| d["name"].as_str())
                .filter(|d| members.contains(*d))
                .map(str::to_owned)
                .collect();
            (name, deps)
        })
        .collect()
}

#[test]
fn each_crate_depends_only_on_the_crates_architecture_md_allows() {
    // ARCHITECTURE.md, "Architecture invariants": the allowed workspace dependencies of each
    // crate (a crate may use fewer).
    let allowed: BTreeMap<&str, &[&str]> = BTreeMap::from([
        ("hunting-results", &[][..]),
        ("hunting-sensitivity", &[][..]),
        ("hunting-testkit", &[][..]),
        ("hunting-dynamics", &[][..]),
        (
            "hunting-design",
            &["hunting-results", "hunting-sensitivity"][..],
        ),
        (
            "hunting-report",
            &["hunting-results", "hunting-sensitivity"][..],
        ),
        (
            "hunting-study",
            &["hunting-design", "hunting-dynamics", "hunting-results"][..],
        ),
        (
            "hunting-cli",
            &[
                "hunting-design",
                "hunting-dynamics",
                "hunting-report",
                "hunting-results",
                "hunting-study",
            ][..],
        ),
    ]);
    let actual = workspace_dependencies();
    assert_eq!(
        actual.keys().map(String::as_str).collect::<BTreeSet<_>>(),
        allowed.keys().copied().collect::<BTreeSet<_>>(),
        "the workspace's crates are not the ones ARCHITECTURE.md lists"
    );
    for (name, deps) in &actual {
        let ok: BTreeSet<&str> = allowed[name.as_str()].iter().copied().collect();
        let extra: Vec<&String> = deps.iter().filter(|d| !ok.contains(d.as_str())).collect();
        assert!(
            extra.is_empty(),
            "{name} depends on {extra:?}, which ARCHITECTURE.md does not allow"
        );
    }
    // hunting-testkit is a dev-dependency only (never shipped): no crate has it as a normal one.
    for (name, deps) in &actual {
        assert!(
            !deps.contains("hunting-testkit"),
            "{name} depends on hunting-testkit outside its tests"
        );
    }
}
