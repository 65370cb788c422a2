//! Renders the report in headless Chromium as a reader would: every image loads, no errors;
//! the first screen (1280 × 800) shows the findings' numbers and no table overflows.
//! Without Chromium the tests say they were skipped (CI installs it).

use std::path::Path;
use std::process::{Command, Output};

use crate::fixture::{self, ANALYSES, Fixture, N_FACTORS, N_LEVELS, SITUATIONS};

fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|c| {
            Command::new(c)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
}

/// The browser, or `None` (the test then skips, saying so) outside CI. In CI (`HUNTING_CI`,
/// which `.ci/run` sets) a missing browser fails the test: it must not pass by skipping
/// (issue 32).
fn browser_or_skip() -> Option<&'static str> {
    let found = chromium();
    if found.is_none() {
        assert!(
            std::env::var_os("HUNTING_CI").is_none(),
            "chromium is not installed and HUNTING_CI is set: in CI the browser test must run \
             (.ci/run installs chromium)"
        );
        eprintln!(
            "SKIPPED: chromium is not installed (apt-get install -y chromium); CI installs it"
        );
    }
    found
}

const FLAGS: [&str; 8] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    // Lets the page's load handlers run before the DOM is dumped.
    "--virtual-time-budget=10000",
];

fn run_chromium(browser: &str, profile: &Path, extra: &[String], url: &str) -> Output {
    let out = Command::new(browser)
        .args(FLAGS)
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn attr(dom: &str, name: &str) -> Option<usize> {
    let key = format!("{name}=\"");
    let i = dom.find(&key)? + key.len();
    dom[i..i + dom[i..].find('"')?].parse().ok()
}

#[test]
fn report_renders_in_headless_chromium_with_every_image_loaded() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let (tmp, dir) = crate::report::generate(Fixture::with_failures());
    let index = dir.join("index.html");
    let profile = tmp.path().join("chromium-profile");
    let url = format!("file://{}", index.display());
    let flags = FLAGS;
    let out = Command::new(browser)
        .args(flags)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(&url)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dom = String::from_utf8_lossy(&out.stdout);
    let i = dom
        .find("id=\"load-check\"")
        .expect("load-check element in the dumped DOM");
    let check = &dom[i..i + dom[i..].find('>').unwrap()];
    let total = attr(check, "data-images-total").expect("the load handler ran");
    assert!(
        total > 50,
        "expected every chart as an image, found {total}"
    );
    assert_eq!(
        attr(check, "data-images-failed"),
        Some(0),
        "{}",
        &dom[i..i + 400.min(dom.len() - i)]
    );
    assert_eq!(attr(check, "data-errors"), Some(0));

    let shot = tmp.path().join("screenshot.png");
    let out = Command::new(browser)
        .args(flags)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--screenshot={}", shot.display()))
        .arg("--window-size=1280,4000")
        .arg(&url)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "chromium screenshot failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        std::fs::metadata(&shot).unwrap().len() > 10_000,
        "screenshot is not blank"
    );
    // Kept for a human look when asked for: HUNTING_REPORT_KEEP=1 keeps the report and the
    // screenshot and prints where they are.
    if std::env::var_os("HUNTING_REPORT_KEEP").is_some() {
        eprintln!("kept report and screenshot in {}", tmp.keep().display());
    }
}

/// Measures the page after load and appends the result as `<pre id="probe">`: the text of
/// every cell, caption, paragraph and heading lying wholly in the top 800 CSS px of the page
/// (one per line,
/// whitespace collapsed), and in `data-overflow` every table wider than its container (or the
/// page scrolling sideways). The fold is fixed at 800 px rather than read from
/// `innerHeight`: headless Chromium's `--dump-dom` reports a shorter viewport (it reserves room
/// for window chrome) than the 800 px its `--screenshot` captures, while the width, and so the
/// layout, is the same in both. Injected into a copy of the page, so the report itself carries no
/// test code.
const PROBE: &str = r#"<script>window.addEventListener('load',function(){
var W=document.documentElement.clientWidth,H=800,texts=[],over=[];
document.querySelectorAll('td,th,caption,p,h1,h2,h3,li').forEach(function(e){
var b=e.getBoundingClientRect();if(b.height>0&&b.bottom+window.scrollY<=H)texts.push(e.innerText.replace(/\s+/g,' ').trim());});
document.querySelectorAll('img').forEach(function(e){var b=e.getBoundingClientRect();
if(b.height>0&&b.top+window.scrollY+b.height/2<=H)texts.push('image '+e.getAttribute('src'));});
document.querySelectorAll('table').forEach(function(t,i){var b=t.getBoundingClientRect(),c=t.parentElement.getBoundingClientRect();
if(b.right>c.right+0.5||b.left<c.left-0.5)over.push((t.id||('table '+i))+' '+Math.round(b.width)+'px in '+Math.round(c.width)+'px');});
if(document.documentElement.scrollWidth>W)over.push('page '+document.documentElement.scrollWidth+'px wide');
var p=document.createElement('pre');p.id='probe';p.setAttribute('data-width',W);
p.setAttribute('data-overflow',over.join('; '));p.textContent=texts.join('\n');document.body.appendChild(p);});</script>"#;

/// The probe's page width, overflow list and first-screen texts from a dumped DOM.
fn probe(dom: &str) -> (String, String, Vec<String>) {
    let i = dom.find("<pre id=\"probe\"").expect("the probe ran");
    let tag = &dom[i..i + dom[i..].find('>').unwrap()];
    let value = |name: &str| {
        let key = format!("{name}=\"");
        let k = tag.find(&key).unwrap() + key.len();
        tag[k..k + tag[k..].find('"').unwrap()].to_string()
    };
    let body = &dom[i + tag.len() + 1..];
    let text = &body[..body.find("</pre>").unwrap()];
    let unescape = |s: &str| {
        s.replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&amp;", "&")
    };
    let lines = text.lines().map(unescape).collect();
    (
        value("data-width"),
        unescape(&value("data-overflow")),
        lines,
    )
}

/// "−42.1" / "+3.0" with the report's minus sign.
fn signed(v: f64) -> String {
    if v < 0.0 {
        format!("−{:.1}", -v)
    } else {
        format!("+{v:.1}")
    }
}

#[test]
fn first_screen_shows_the_findings_and_no_table_overflows() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let (tmp, dir) = crate::report::generate(Fixture::with_failures());
    let page = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let probed = dir.join("index.probe.html");
    std::fs::write(
        &probed,
        page.replacen("</body>", &format!("{PROBE}</body>"), 1),
    )
    .unwrap();
    let profile = tmp.path().join("chromium-profile");
    let size = "--window-size=1280,800".to_string();
    let out = run_chromium(
        browser,
        &profile,
        &[size.clone(), "--dump-dom".into()],
        &format!("file://{}", probed.display()),
    );
    let dom = String::from_utf8_lossy(&out.stdout);
    let (width, overflow, first_screen) = probe(&dom);
    // 1280 px less a vertical scroll bar (0 to 20 px, by platform): the layout of the screenshot.
    let width: f64 = width.parse().unwrap();
    assert!(
        (1260.0..=1280.0).contains(&width),
        "page width {width} px in a 1280 px window"
    );
    assert_eq!(overflow, "", "tables wider than their container");
    let shown = |want: &str| first_screen.iter().any(|t| t.contains(want));

    for (ai, a) in ANALYSES.iter().enumerate() {
        let reference = fixture::speeds_with_failures(ai, 0);
        for (si, s) in SITUATIONS.iter().enumerate() {
            let ys = fixture::speeds_with_failures(ai, si);
            let mean = ys.iter().map(|y| y.1).sum::<f64>() / ys.len() as f64;
            let low = ys
                .iter()
                .copied()
                .reduce(|x, y| if y.1 < x.1 { y } else { x })
                .unwrap();
            let high = ys
                .iter()
                .copied()
                .reduce(|x, y| if y.1 > x.1 { y } else { x })
                .unwrap();
            for want in [
                format!("{mean:.1}"),
                format!("{:.1} case {}", low.1, low.0),
                format!("{:.1} case {}", high.1, high.0),
            ] {
                assert!(
                    shown(&want),
                    "{a} {s}: {want} not on the first screen: {first_screen:#?}"
                );
            }
            if si > 0 {
                // Paired over the cases with a number in both situations.
                let pairs: Vec<(f64, f64)> = ys
                    .iter()
                    .filter_map(|&(c, y)| reference.iter().find(|r| r.0 == c).map(|r| (r.1, y)))
                    .collect();
                let delta = pairs.iter().map(|(b, w)| w - b).sum::<f64>() / pairs.len() as f64;
                let want = signed(delta);
                assert!(
                    shown(&want),
                    "{a} {s}: crosswind effect {want} not on the first screen"
                );
            }
        }
    }
    // Linear A is balanced: its dominant factor is the largest amplitude, factor 4, whose range
    // is its amplitude times the span of the shape (−3..3), and its best combination predicts
    // μ + Σ_f max_l e_f(l) (the additive model, exact on the fixture).
    let range_f4 = (1..=N_LEVELS)
        .map(|l| fixture::effect(0, 0, 3, l))
        .fold(f64::MIN, f64::max)
        - (1..=N_LEVELS)
            .map(|l| fixture::effect(0, 0, 3, l))
            .fold(f64::MAX, f64::min);
    assert!(
        shown(&format!("F4 {range_f4:.1}")),
        "dominant factor of linear A"
    );
    let predicted = fixture::grand_mean(0, 0)
        + (0..N_FACTORS)
            .map(|f| {
                (1..=N_LEVELS)
                    .map(|l| fixture::effect(0, 0, f, l))
                    .fold(f64::MIN, f64::max)
            })
            .sum::<f64>();
    assert!(
        shown(&format!("{predicted:.1} km/h")),
        "best combination of linear A"
    );
    assert!(
        shown("3 of 294 jobs have no critical speed"),
        "the left-out jobs are counted"
    );
    // Issue 29: the first screen's one picture, the main effects of the dominant factors, at
    // least half of it above the fold.
    assert!(
        shown("image charts/main-effects.png"),
        "the main-effects picture on the first screen: {first_screen:#?}"
    );

    let shot =
        std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report-first-screen.png");
    run_chromium(
        browser,
        &profile,
        &[size, format!("--screenshot={}", shot.display())],
        &format!("file://{}", dir.join("index.html").display()),
    );
    assert!(
        std::fs::metadata(&shot).unwrap().len() > 10_000,
        "screenshot is not blank"
    );
    eprintln!("first screen of the fixture's report: {}", shot.display());
}
