//! `generate` writes a complete, self-contained report directory.

use std::path::Path;

use crate::fixture::{self, Fixture};

/// Every `src="…"` and `href="…"` in the page.
pub fn links(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "href=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(attr) {
            rest = &rest[i + attr.len()..];
            let end = rest.find('"').unwrap();
            out.push(rest[..end].to_string());
            rest = &rest[end..];
        }
    }
    out
}

pub fn generate(f: Fixture) -> (tempfile::TempDir, std::path::PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results").join("fixture");
    f.write(&results);
    let dir = hunting_report::generate(&results, &tmp.path().join("reports")).unwrap();
    (tmp, dir)
}

#[test]
fn report_dir_is_self_contained_with_every_chart_and_data_file() {
    let (_t, dir) = generate(Fixture::with_failures());
    assert!(dir.ends_with("reports/fixture"));
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let links = links(&html);
    let local: Vec<&String> = links.iter().filter(|l| !l.starts_with('#')).collect();
    assert!(
        local.len() > 50,
        "expected the charts and data links, found {}",
        local.len()
    );
    for l in &local {
        assert!(
            !l.contains("://") && !l.starts_with('/'),
            "non-relative link {l}"
        );
        assert!(dir.join(l).is_file(), "link {l} points to nothing");
    }
    for n in 1..=49 {
        let png = format!("charts/bifurcation-case{n:02}.png");
        // The missing nonlinear B job of case 5 leaves its A and C branches: still drawn.
        assert!(links.contains(&png), "bifurcation chart of case {n}");
    }
    for stem in [
        "range-linear",
        "range-nonlinear",
        "level-means-linear-f4",
        "level-means-nonlinear-f6",
        "per-case-nonlinear",
        "root-locus-case01",
        "max-real-part-case01",
    ] {
        assert!(links.contains(&format!("charts/{stem}.png")), "{stem}");
        assert!(links.contains(&format!("charts/{stem}.svg")), "{stem}");
    }
}

#[test]
fn report_shows_failed_missing_and_limit_runs_as_such() {
    let (_t, dir) = generate(Fixture::with_failures());
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(html.contains(&format!(
        "case {} C linear: failed: NewtonDiverged",
        fixture::FAILED_LINEAR_C_CASE
    )));
    assert!(html.contains(&format!(
        "case {} B nonlinear: missing",
        fixture::MISSING_NONLINEAR_B_CASE
    )));
    assert!(html.contains(&format!("&gt; {:.0}", fixture::SEARCH_LIMIT_KMH)));
    assert!(html.contains("not balanced"));
    assert!(
        html.contains("car body mass"),
        "vehicle parameters from vehicle.json"
    );
    assert!(
        html.contains("0 h 42 min 07 s"),
        "run time from the manifest"
    );
}

#[test]
fn methods_section_counts_refined_jobs_and_the_shooting_shift() {
    let (_tmp, dir) = generate(Fixture::with_failures());
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let start = html
        .find("<section id=\"methods\">")
        .expect("methods section");
    let section = &html[start..start + html[start..].find("</section>").unwrap()];
    // C: 49 cases less the stable-to-limit one = 48 with a speed, all by trend; the one
    // whose shooting failed stays path following; 47 shifted by exactly the fixture's Δ.
    let d = format!("{:.2}", fixture::SHOOTING_DELTA_KMH);
    let row = format!(
        "<tr><td>C</td><td>48</td><td>1</td><td>48</td><td>47</td><td>1</td><td>{d}</td><td>{d}</td><td>{d}</td><td>0</td><td>0</td><td>0</td></tr>"
    );
    assert!(section.contains(&row), "{section}");
    // A: nothing refined (the fixture gives no method there).
    assert!(
        section.contains("<tr><td>A</td><td>49</td><td>49</td><td>0</td><td>0</td><td>0</td><td>—</td><td>—</td><td>—</td><td>0</td><td>0</td><td>0</td></tr>"),
        "{section}"
    );
    assert!(section.contains(&format!(
        "case {}, situation C: shooting start is not a stable periodic orbit",
        fixture::SHOOTING_FAILED_C_CASE
    )));
}

fn read_csv_rows(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn run_table_has_the_results_format_columns_and_statuses() {
    let (_t, dir) = generate(Fixture::with_failures());
    let rows = read_csv_rows(&dir.join("table.csv"));
    let header = &rows[0];
    let want: Vec<String> = ["case", "situation"]
        .iter()
        .map(|s| s.to_string())
        .chain((1..=8).map(|f| format!("factor_{f}")))
        .chain(
            [
                // The runner's columns, from the same builder (hunting_results::results_table).
                "linear_critical_speed_kmh",
                "linear_outcome",
                "linear_method",
                "linear_status",
                "nonlinear_critical_speed_kmh",
                "nonlinear_outcome",
                "nonlinear_method",
                "nonlinear_status",
                "nonlinear_sum_y_exceeded_kmh",
                "nonlinear_max_sum_y_ratio",
            ]
            .iter()
            .map(|s| s.to_string()),
        )
        .collect();
    assert_eq!(header, &want);
    assert_eq!(rows.len(), 1 + 49 * 3);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let find = |case: usize, s: &str| {
        rows.iter()
            .find(|r| r[0] == case.to_string() && r[1] == s)
            .unwrap()
    };
    let failed = find(fixture::FAILED_LINEAR_C_CASE, "C");
    assert_eq!(failed[col("linear_status")], "failed");
    assert_eq!(failed[col("linear_critical_speed_kmh")], "");
    let missing = find(fixture::MISSING_NONLINEAR_B_CASE, "B");
    assert_eq!(missing[col("nonlinear_status")], "missing");
    let limit = find(fixture::LIMIT_NONLINEAR_C_CASE, "C");
    assert_eq!(limit[col("nonlinear_outcome")], "stable_to_limit");
    assert_eq!(limit[col("nonlinear_critical_speed_kmh")], "");
    // A number round-trips: case 1 A linear is the model value.
    let one = find(1, "A");
    let v: f64 = one[col("linear_critical_speed_kmh")].parse().unwrap();
    assert!((v - fixture::model(0, 0, &fixture::l49()[0])).abs() < 1e-9);
    let pq = std::fs::read(dir.join("table.parquet")).unwrap();
    assert_eq!(&pq[..4], b"PAR1", "parquet magic");
}

/// The page's outline: section ids, headings, table ids and folded `<details>` summaries,
/// in order (not the whole page). The page is one line, so this scans tags, not lines.
pub fn outline(html: &str) -> String {
    fn id(tag: &str) -> Option<&str> {
        let k = tag.find("id=\"")? + 4;
        Some(&tag[k..k + tag[k..].find('"')?])
    }
    let mut out = String::new();
    let mut rest = html;
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        let tag_end = rest.find('>').unwrap();
        let tag = &rest[..tag_end];
        if tag.starts_with("section ") {
            out.push_str(&format!("section {}\n", id(tag).unwrap()));
        } else if tag.starts_with("table") {
            if let Some(id) = id(tag) {
                out.push_str(&format!("    table #{id}\n"));
            }
        } else if tag.starts_with("details") {
            out.push_str(&format!("  details #{}\n", id(tag).unwrap_or("")));
        }
        for (name, indent) in [("h1", 2), ("h2", 2), ("h3", 2), ("summary", 4)] {
            if tag == name {
                let text = &rest[tag_end + 1..];
                let end = text.find(&format!("</{name}>")).unwrap();
                out.push_str(&format!("{:indent$}{name} {}\n", "", &text[..end]));
            }
        }
    }
    out
}

#[test]
fn html_outline_snapshot() {
    let (_t, dir) = generate(Fixture::with_failures());
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    insta::assert_snapshot!(outline(&html));
}

#[test]
fn markup_in_titles_and_labels_is_escaped() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results").join("fixture");
    Fixture::complete().write(&results);
    let path = results.join("design.resolved.json");
    let mut design: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    design["title"] = "<script>alert('title')</script>".into();
    design["factors"][3]["label"] = "yaw <script>alert(\"label\")</script> & co".into();
    std::fs::write(&path, design.to_string()).unwrap();
    let dir = hunting_report::generate(&results, &tmp.path().join("reports")).unwrap();
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(
        !html.contains("<script>alert"),
        "unescaped markup in the page"
    );
    assert!(html.contains("&lt;script&gt;alert('title')&lt;/script&gt;"));
    assert!(html.contains("yaw &lt;script&gt;alert(&quot;label&quot;)&lt;/script&gt; &amp; co"));
    // The page's own script is the only one.
    assert_eq!(html.matches("<script>").count(), 1);
}

#[test]
fn findings_come_first_and_the_appendix_last() {
    let (_t, dir) = generate(Fixture::with_failures());
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let at = |s: &str| {
        html.find(s)
            .unwrap_or_else(|| panic!("{s} not in the page"))
    };
    let findings = at("<section id=\"findings\"");
    for later in [
        "<section id=\"run\"",
        "<section id=\"results\"",
        "<details id=\"solver-settings\"",
        "<details id=\"vehicle\"",
        "<details id=\"run-metadata\"",
    ] {
        assert!(findings < at(later), "{later} before the findings");
    }
    let appendix = at("<section id=\"appendix\"");
    for earlier in ["speed_step_kmh", "car body mass", "0 h 42 min 07 s"] {
        assert!(at(earlier) > appendix, "{earlier} outside the appendix");
    }
    // The three jobs without a number are counted and named on the first screen.
    let section = &html[findings..at("<section id=\"run\"")];
    assert!(
        section.contains("3 of 294 jobs have no critical speed"),
        "{section}"
    );
    assert!(section.contains("linear C: 1 failed"), "{section}");
    assert!(section.contains("nonlinear B: 1 missing"), "{section}");
    assert!(
        section.contains("nonlinear C: 1 stable to the search limit"),
        "{section}"
    );
}
