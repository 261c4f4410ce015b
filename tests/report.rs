//! The study report: complete, self-contained and deterministic (always run), and in a real
//! headless browser (Debian's chromium; `.ci/browser-up.sh` installs it): it renders with its
//! plots drawn (a screenshot that is not blank) and loads nothing from outside. The browser
//! test is `#[ignore]`d, so plain `cargo test` counts it as ignored; `.ci/run` runs it with
//! `cargo test -- --ignored`.

mod common;

use std::process::Command;

use std::path::{Path, PathBuf};

use common::browser::{render, static_references};
use common::tiny_study;

/// Runs the tiny study into a fresh folder named `name`; returns the output folder.
fn tiny_report(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("weatherly-report-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let study = tiny_study(&dir, 4);
    let out = dir.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_weatherly"))
        .args([
            "study",
            "run",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(String::from_utf8_lossy(&run.stdout).contains("report.html"));
    out
}

#[test]
fn report_is_complete_self_contained_and_deterministic() {
    let out = tiny_report("static");

    // The Markdown report and the figures it links to.
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    for needle in [
        "## Verdict",
        "| installed |",
        "| epl |",
        "Design variants",
        "attained EEDI",
    ] {
        assert!(md.contains(needle), "report.md lacks `{needle}`");
    }
    let links: Vec<&str> = md
        .match_indices("](report-files/")
        .map(|(i, _)| &md[i + 2..])
        .collect();
    assert!(
        links.len() >= 6,
        "power curve, failure maps, tracks, time series: {}",
        links.len()
    );
    for l in links {
        let file = &l[..l.find(')').unwrap()];
        assert!(out.join(file).exists(), "{file}");
    }

    // The HTML: one file, inline SVG, no references out.
    let html_path = out.join("report.html");
    let html = std::fs::read_to_string(&html_path).unwrap();
    assert!(html.matches("<svg").count() >= 6);
    assert!(!html.contains("<script") && !html.contains("<link"));
    assert!(
        static_references(&html).is_empty(),
        "{:?}",
        static_references(&html)
    );
    // `weatherly report` rewrites the same report from the folder alone.
    let again = Command::new(env!("CARGO_BIN_EXE_weatherly"))
        .args(["report", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(again.status.success());
    assert_eq!(
        std::fs::read_to_string(&html_path).unwrap(),
        html,
        "deterministic"
    );
}

#[test]
#[ignore = "needs chromium (.ci/browser-up.sh)"]
fn report_renders_in_a_browser_and_loads_nothing() {
    let out = tiny_report("browser");
    let html_path: &Path = &out.join("report.html");
    let shot = render(html_path, 1100, 2400).unwrap();
    assert!(
        shot.external_requests.is_empty(),
        "the report loaded {:?}",
        shot.external_requests
    );
    // Plots are drawn: many colours (the palette, the band, the heat map) over much of the page.
    assert!(
        shot.distinct_colours > 50,
        "{} colours",
        shot.distinct_colours
    );
    assert!(
        shot.non_background_fraction > 0.05,
        "non-background {}",
        shot.non_background_fraction
    );
}
