//! The browser harness (tests/common/browser.rs) can fail: a drawn page is seen as drawn, a
//! blank page as blank, and a page that loads from outside is caught.
//!
//! The tests that render need Debian's chromium (`.ci/browser-up.sh`): they are `#[ignore]`d,
//! so plain `cargo test` counts them as ignored in its summary, and `.ci/run` runs them with
//! `cargo test -- --ignored` after installing chromium, where a missing browser fails them.

mod common;

use std::path::PathBuf;

use common::browser::{self, Rendered};

const W: u32 = 400;
const H: u32 = 300;

fn page(name: &str, body: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("browser_harness");
    std::fs::create_dir_all(&dir).expect("test page dir");
    let path = dir.join(name);
    let html = format!(
        "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>{name}</title></head>\n\
         <body style=\"margin:0;background:#fff\">\n{body}\n</body></html>\n"
    );
    std::fs::write(&path, html).expect("write test page");
    path
}

fn render(name: &str, body: &str) -> Rendered {
    let path = page(name, body);
    let started = std::time::Instant::now();
    let r = browser::render(&path, W, H).unwrap_or_else(|e| panic!("rendering {name}: {e}"));
    eprintln!(
        "{name}: {:.2} s, {}x{}, {} colours, {:.4} non-background, external {:?}, browser background {:?}",
        started.elapsed().as_secs_f64(),
        r.width,
        r.height,
        r.distinct_colours,
        r.non_background_fraction,
        r.external_requests,
        r.browser_background
    );
    r
}

const SVG: &str = r##"<svg width="400" height="300" xmlns="http://www.w3.org/2000/svg">
  <defs><linearGradient id="g"><stop offset="0" stop-color="#fc0"/><stop offset="1" stop-color="#c30"/></linearGradient></defs>
  <rect x="10" y="10" width="100" height="80" fill="#d33"/>
  <rect x="130" y="10" width="100" height="80" fill="#3a3"/>
  <rect x="250" y="10" width="100" height="80" fill="url(#g)"/>
  <text x="20" y="200" font-family="sans-serif" font-size="40" fill="#000">Hs 6.5 m, 12 kn</text>
</svg>"##;

#[test]
#[ignore = "needs chromium (.ci/browser-up.sh)"]
fn inline_svg_renders_and_loads_nothing() {
    let r = render("svg.html", SVG);
    assert_eq!((r.width, r.height), (W, H), "screenshot size");
    assert!(r.png.starts_with(b"\x89PNG"), "screenshot is a PNG");
    assert!(
        r.distinct_colours > 3,
        "only {} colours",
        r.distinct_colours
    );
    assert!(
        r.non_background_fraction > 0.01,
        "page looks blank: {} of pixels differ from the background",
        r.non_background_fraction
    );
    assert!(
        r.external_requests.is_empty(),
        "self-contained page loaded from outside: {:?}",
        r.external_requests
    );
    // Keep the screenshot for a person to look at.
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("browser_harness/svg.png");
    std::fs::write(&out, &r.png).expect("write screenshot");
}

#[test]
#[ignore = "needs chromium (.ci/browser-up.sh)"]
fn blank_page_is_reported_blank() {
    let r = render("blank.html", "");
    assert_eq!((r.width, r.height), (W, H), "screenshot size");
    assert_eq!(r.non_background_fraction, 0.0, "blank page has content");
    assert_eq!(r.distinct_colours, 1);
    assert!(r.external_requests.is_empty(), "{:?}", r.external_requests);
}

#[test]
#[ignore = "needs chromium (.ci/browser-up.sh)"]
fn external_image_is_caught() {
    let r = render(
        "img.html",
        r#"<p>report</p><img src="http://example.com/x.png" alt="x">
        <img src="http://localhost:8123/y.png" alt="y">"#,
    );
    let ext = &r.external_requests;
    assert!(
        ext.iter()
            .any(|l| l == "GET http://localhost:8123/y.png HTTP/1.1"),
        "proxy did not see the localhost load (proxy bypass of loopback?): {ext:?}"
    );
    assert!(
        ext.iter()
            .any(|l| l == "GET http://example.com/x.png HTTP/1.1"),
        "proxy did not see the image load: {ext:?}"
    );
    assert!(
        ext.iter()
            .any(|l| l == "static:src=http://example.com/x.png"),
        "static check missed the image: {ext:?}"
    );
}

#[test]
#[ignore = "needs chromium (.ci/browser-up.sh)"]
fn external_stylesheet_is_caught() {
    let r = render(
        "css.html",
        r#"<link rel=stylesheet href="https://cdn.example/x.css"><p>report</p>"#,
    );
    let ext = &r.external_requests;
    assert!(
        ext.iter()
            .any(|l| l.starts_with("CONNECT cdn.example:443 ")),
        "proxy did not see the stylesheet load: {ext:?}"
    );
    assert!(
        ext.iter()
            .any(|l| l == "static:href=https://cdn.example/x.css"),
        "static check missed the stylesheet: {ext:?}"
    );
}

#[test]
#[ignore = "needs chromium (.ci/browser-up.sh)"]
fn local_file_reference_is_caught_by_the_static_check() {
    // file:// and relative loads never reach the proxy; only the DOM scan sees them.
    let r = render(
        "local.html",
        r#"<div style="width:50px;height:50px;background-image:url('pic.png')"></div><a href="https://example.org/">a link, not a load</a>"#,
    );
    assert_eq!(
        r.external_requests,
        vec!["static:url(pic.png)".to_string()],
        "expected only the CSS url() reference"
    );
}

#[test]
fn static_scan_unit() {
    let refs = browser::static_references(
        r##"<img src="data:image/png;base64,AAAA"><use href="#a"/><a href="http://x/">l</a>
        <img srcset="a.png 1x, data:image/png;base64,AA 2x,b.png, c.png 3x"><script src='//cdn.x/y.js'></script>
        <style>b{background:url("http://f/z.woff")}</style>"##,
    );
    assert_eq!(
        refs,
        vec![
            "srcset=a.png",
            "srcset=b.png",
            "srcset=c.png",
            "src=//cdn.x/y.js",
            "url(http://f/z.woff)"
        ]
    );
}

#[test]
#[ignore = "needs chromium (.ci/browser-up.sh)"]
fn missing_page_is_an_error() {
    let err = browser::render(std::path::Path::new("/nonexistent/report.html"), W, H)
        .expect_err("a missing page must not render");
    assert!(err.contains("/nonexistent/report.html"), "{err}");
}

#[test]
fn requests_count_against_the_page_only_for_hosts_it_names() {
    assert_eq!(
        browser::request_host("CONNECT www.google.com:443 HTTP/1.1").as_deref(),
        Some("www.google.com")
    );
    assert_eq!(
        browser::request_host("GET http://user@LocalHost:8123/y.png HTTP/1.1").as_deref(),
        Some("localhost")
    );
    assert_eq!(
        browser::request_host("GET http://[::1]:80/ HTTP/1.1").as_deref(),
        Some("::1")
    );
    assert_eq!(browser::request_host("garbage"), None);
    let lines = vec![
        "CONNECT www.google.com:443 HTTP/1.1".to_string(),
        "GET http://example.com/x.png HTTP/1.1".to_string(),
        "POST http://update.googleapis.com/service/update2/json?x=1 HTTP/1.1".to_string(),
    ];
    let (page, background) =
        browser::split_page_requests(lines, r#"<img src="http://Example.com/x.png">"#);
    assert_eq!(page, vec!["GET http://example.com/x.png HTTP/1.1"]);
    assert_eq!(background.len(), 2, "{background:?}");
}
