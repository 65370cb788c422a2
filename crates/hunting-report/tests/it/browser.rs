//! Renders the report in headless Chromium as a reader would: every image loads, no errors.

use std::process::Command;

use crate::fixture::Fixture;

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

fn attr(dom: &str, name: &str) -> Option<usize> {
    let key = format!("{name}=\"");
    let i = dom.find(&key)? + key.len();
    dom[i..i + dom[i..].find('"')?].parse().ok()
}

#[test]
fn report_renders_in_headless_chromium_with_every_image_loaded() {
    let Some(browser) = chromium() else {
        eprintln!(
            "SKIPPED: chromium is not installed (apt-get install -y chromium); CI installs it"
        );
        return;
    };
    let (tmp, dir) = crate::report::generate(Fixture::with_failures());
    let index = dir.join("index.html");
    let profile = tmp.path().join("chromium-profile");
    let url = format!("file://{}", index.display());
    let flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        // Lets the page's load handler run before the DOM is dumped.
        "--virtual-time-budget=10000",
    ];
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
