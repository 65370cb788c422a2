//! Nonlinear detail with the multi-start search's branches: it reads back (old files too) and
//! the bifurcation diagram draws every branch in its situation's colour.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use hunting_report::chart::SeriesStyle;
use hunting_report::detail::{AttractorKind, read_nonlinear};
use hunting_report::figures::bifurcation_chart;
use hunting_report::{ReportError, Results};

use crate::fixture::{self, Fixture};

fn fixture_dir() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("fixture");
    Fixture::complete().write(&dir);
    (tmp, dir)
}

fn detail_file(dir: &Path, case: usize, situation: &str) -> PathBuf {
    dir.join("detail")
        .join(format!("c{case:02}-{situation}-nonlinear.json"))
}

/// The fixture's nonlinear critical speed of `case` in `situation` (index), km/h.
fn vn(case: usize, situation: usize) -> f64 {
    fixture::model(1, situation, &fixture::l49()[case - 1])
}

#[test]
fn branches_and_attractors_read_back() {
    let (_t, dir) = fixture_dir();
    let case = fixture::BRANCHES_CASE;
    let det = read_nonlinear(&detail_file(&dir, case, "A")).unwrap();
    assert_eq!(det.branches.len(), 3);
    let adopted: Vec<usize> = det
        .branches
        .iter()
        .filter(|b| b.adopted)
        .map(|b| b.index)
        .collect();
    assert_eq!(adopted, vec![1]);
    let a = det.adopted_branch().unwrap();
    // The fixture writes the fold as the model's speed itself: exact.
    assert_eq!(a.fold_kmh, Some(vn(case, 0)));
    assert_eq!(a.pattern, "anti_phase+");
    assert_eq!(a.method, "path_following");
    assert!(a.points.iter().any(|p| p.decided_by_trend));
    let other = &det.branches[0];
    assert_eq!(other.joins, None);
    assert_eq!(
        other.fold_kmh,
        Some(vn(case, 0) + fixture::OTHER_FOLD_ABOVE_KMH)
    );
    assert_eq!(det.branches[2].joins, Some(1));
    assert_eq!(det.branches[2].fold_kmh, None);
    let own: Vec<usize> = det.own_branches().map(|b| b.index).collect();
    assert_eq!(own, vec![0, 1]);

    assert_eq!(det.attractors.len(), 6);
    let kinds: Vec<&AttractorKind> = det.attractors.iter().map(|a| &a.kind).collect();
    assert_eq!(kinds[0], &AttractorKind::Cycle);
    assert_eq!(kinds[3], &AttractorKind::Decayed);
    assert!(matches!(kinds[4], AttractorKind::Derailed(v) if v.criterion == "nadal"));
    assert!(matches!(kinds[5], AttractorKind::Failed(m) if m.contains("step size")));
    assert_eq!(det.attractors[2].branch, Some(2));
    assert_eq!(det.attractors[3].frequency_hz, None);
}

#[test]
fn old_detail_without_branches_still_reads() {
    let (_t, dir) = fixture_dir();
    // The fixture's other cases are in the format from before the search.
    let det = read_nonlinear(&detail_file(&dir, 2, "B")).unwrap();
    assert!(det.branches.is_empty() && det.attractors.is_empty());
    assert_eq!(det.bifurcation.len(), 21);
    assert!(det.adopted_branch().is_none());
    // And the oldest form: no frequency, flange or trend flags, no linear speed.
    let path = dir.join("old.json");
    std::fs::write(
        &path,
        r#"{ "bifurcation": [ { "speed_kmh": 300.0, "amplitudes_m": { "wheelset_1": 0.004 },
             "state": "limit_cycle" } ] }"#,
    )
    .unwrap();
    let det = read_nonlinear(&path).unwrap();
    assert_eq!(det.bifurcation.len(), 1);
    assert!(det.branches.is_empty() && det.shooting_branch.is_empty());
}

/// Rewrites one key of branch `i` in a detail file.
fn set_branch_field(path: &Path, i: usize, key: &str, value: serde_json::Value) {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["branches"][i][key] = value;
    std::fs::write(path, v.to_string()).unwrap();
}

#[test]
fn a_join_to_no_branch_names_the_file_and_field() {
    let (_t, dir) = fixture_dir();
    let path = detail_file(&dir, fixture::BRANCHES_CASE, "A");
    set_branch_field(&path, 0, "joins", serde_json::json!(7));
    let err = read_nonlinear(&path).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, ReportError::Invalid { .. }), "{msg}");
    assert!(
        msg.contains("c01-A-nonlinear.json") && msg.contains("branches[0].joins"),
        "{msg}"
    );
    set_branch_field(&path, 0, "joins", serde_json::Value::Null);
    set_branch_field(&path, 0, "adopted", serde_json::json!(true));
    let msg = read_nonlinear(&path).unwrap_err().to_string();
    assert!(msg.contains("adopted") && msg.contains("[0, 1]"), "{msg}");
}

#[test]
fn a_branch_of_the_wrong_shape_is_a_json_error_naming_the_file() {
    let (_t, dir) = fixture_dir();
    let path = detail_file(&dir, fixture::BRANCHES_CASE, "B");
    set_branch_field(&path, 1, "points", serde_json::json!("none"));
    let err = read_nonlinear(&path).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, ReportError::Json { .. }), "{msg}");
    assert!(msg.contains("c01-B-nonlinear.json"), "{msg}");
}

/// The situation a bifurcation series belongs to: its label's first word.
fn situation_of(label: &str) -> &str {
    label.split(' ').next().unwrap()
}

#[test]
fn every_series_of_a_situation_has_its_colour_and_one_legend_entry_per_kind() {
    let (_t, dir) = fixture_dir();
    let results = Results::read(&dir).unwrap();
    let chart = bifurcation_chart(&results, fixture::BRANCHES_CASE)
        .unwrap()
        .expect("the case has detail");
    let mut groups: BTreeMap<&str, BTreeSet<usize>> = BTreeMap::new();
    for s in chart.series() {
        groups
            .entry(situation_of(&s.series.label))
            .or_default()
            .insert(s.colour_group);
    }
    assert_eq!(
        groups.keys().copied().collect::<Vec<_>>(),
        fixture::SITUATIONS
    );
    for (situation, g) in &groups {
        assert_eq!(g.len(), 1, "situation {situation} has colours {g:?}");
    }
    let all: BTreeSet<usize> = groups.values().flatten().copied().collect();
    assert_eq!(all.len(), 3, "the situations' colours differ: {groups:?}");

    // Two own branches per situation (the joining one is not drawn), one legend entry.
    let a_lines: Vec<_> = chart
        .series()
        .filter(|s| s.series.label.starts_with("A (") && s.series.label.contains("path following"))
        .collect();
    assert_eq!(a_lines.len(), 2, "{:?}", a_lines);
    assert_eq!(a_lines.iter().filter(|s| s.legend).count(), 1);
    assert!(a_lines[0].series.label.ends_with("(2 branches)"));
    // The adopted branch comes first and reaches down to the critical speed.
    let lowest = a_lines[0]
        .series
        .points
        .iter()
        .filter(|p| p.0.is_finite() && p.1 > 0.0)
        .map(|p| p.0)
        .fold(f64::INFINITY, f64::min);
    // Tolerance: the fixture steps down from `vn + 150` by 10 km/h, rounding in the last bits.
    assert!(
        (lowest - vn(fixture::BRANCHES_CASE, 0)).abs() < 1e-9,
        "{lowest}"
    );
    // Its trend-decided run is a marker of its own, not on the line.
    let trend = chart
        .series()
        .find(|s| s.series.label == "A path following, decided by trend")
        .expect("trend markers");
    assert_eq!(trend.series.style, SeriesStyle::Points);
    assert_eq!(trend.series.points.len(), 1);

    // C's shooting branch: stable solid, unstable dashed, both in C's colour.
    let c_group = groups["C"].iter().next().copied().unwrap();
    let shooting: Vec<_> = chart
        .series()
        .filter(|s| s.series.label.starts_with("C shooting"))
        .collect();
    assert_eq!(shooting.len(), 2);
    assert!(shooting.iter().all(|s| s.colour_group == c_group));
    assert!(
        shooting
            .iter()
            .any(|s| s.series.style == SeriesStyle::Dashed)
    );

    // A situation without unstable cycles says so and why; C, which has them, does not.
    let notes: Vec<&str> = chart
        .series()
        .map(|s| s.series.label.as_str())
        .filter(|l| l.contains("no unstable branch"))
        .collect();
    assert!(
        notes
            .iter()
            .any(|l| l.starts_with("A shooting: no unstable branch (shooting")),
        "{notes:?}"
    );
    assert!(!notes.iter().any(|l| l.starts_with("C ")), "{notes:?}");

    // No label appears twice in the legend.
    let legend: Vec<&str> = chart
        .series()
        .filter(|s| s.legend)
        .map(|s| s.series.label.as_str())
        .collect();
    let unique: BTreeSet<&str> = legend.iter().copied().collect();
    assert_eq!(unique.len(), legend.len(), "{legend:?}");
    // The adopted fold is marked through the results as before.
    assert!(
        chart
            .vertical_markers()
            .any(|(v, l)| l == "Vn A" && *v == vn(fixture::BRANCHES_CASE, 0))
    );
}

#[test]
fn each_situation_has_a_panel_of_its_own_with_its_markers_and_legend() {
    // Issue 29: one legend of a dozen entries covered the data; now each situation is a
    // panel, with only its own series (one colour), its own Vc / Vn and a short legend.
    let (_t, dir) = fixture_dir();
    let results = Results::read(&dir).unwrap();
    let chart = bifurcation_chart(&results, fixture::BRANCHES_CASE)
        .unwrap()
        .expect("the case has detail");
    let names: Vec<&str> = chart
        .panels
        .iter()
        .map(|p| situation_of(&p.title))
        .collect();
    assert_eq!(names, fixture::SITUATIONS);
    for p in &chart.panels {
        let name = situation_of(&p.title);
        assert!(
            p.series
                .iter()
                .all(|s| situation_of(&s.series.label) == name),
            "panel {name}: {:?}",
            p.series.iter().map(|s| &s.series.label).collect::<Vec<_>>()
        );
        let colours: BTreeSet<usize> = p.series.iter().map(|s| s.colour_group).collect();
        assert_eq!(colours.len(), 1, "panel {name}: {colours:?}");
        assert!(
            p.vertical_markers.iter().all(|(_, l)| l.ends_with(name)),
            "panel {name}: {:?}",
            p.vertical_markers
        );
        assert!(
            p.vertical_markers
                .iter()
                .any(|(_, l)| l == &format!("Vn {name}"))
        );
        let entries = p.series.iter().filter(|s| s.legend).count();
        assert!(entries <= 4, "panel {name} has {entries} legend entries");
    }
}

#[test]
fn old_format_case_draws_its_one_path_following_line() {
    let (_t, dir) = fixture_dir();
    let results = Results::read(&dir).unwrap();
    let chart = bifurcation_chart(&results, 2).unwrap().unwrap();
    let a: Vec<_> = chart
        .series()
        .filter(|s| situation_of(&s.series.label) == "A")
        .filter(|s| !s.series.label.contains("no unstable branch"))
        .collect();
    assert_eq!(a.len(), 1);
    assert_eq!(a[0].series.label, "A (no aerodynamic load), path following");
    assert!(a.iter().all(|s| s.colour_group == 0 && s.legend));
}

#[test]
fn bifurcation_figure_of_the_branches_case_is_written() {
    let (_t, dir) = crate::report::generate(Fixture::complete());
    let stem = format!("charts/bifurcation-case{:02}", fixture::BRANCHES_CASE);
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    assert!(png.is_file() && svg.is_file());
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    let svg = std::fs::read_to_string(svg).unwrap();
    // One legend entry per situation and kind, naming the count of branches.
    assert_eq!(svg.matches("path following (2 branches)").count(), 3);
    assert!(svg.contains("C shooting, unstable cycle"));
    // A panel per situation, captioned with it: three plots, each with its own axes.
    for caption in [
        "A (no aerodynamic load)",
        "B (crosswind 5.4 m/s)",
        "C (crosswind 10.7 m/s)",
    ] {
        // plotters writes a text element's content on a line of its own.
        assert!(
            svg.contains(&format!(">\n{caption}\n</text>")),
            "no caption {caption}"
        );
    }
    let png = image_size(&dir.join(format!("{stem}.png")));
    assert!(
        png.1 > png.0,
        "three stacked panels are taller than wide: {png:?}"
    );
}

/// Width and height of a PNG file, px (its IHDR chunk: bytes 16–23, big-endian).
fn image_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}
