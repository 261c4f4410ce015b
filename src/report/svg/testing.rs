//! Test helpers shared by the chart tests: a well-formedness check of SVG text and one
//! example of each chart.

use super::{Axis, Band, Heatmap, LineChart, Series};

/// Checks that tags balance (`<a>` … `</a>`, `<a/>`), attribute quotes pair up and every
/// `&` starts an entity. Returns the number of elements.
fn well_formed(svg: &str) -> usize {
    let b = svg.as_bytes();
    let mut stack: Vec<&str> = Vec::new();
    let mut count = 0;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'<' => {
                let end = svg[i..].find('>').expect("unterminated tag") + i;
                let tag = &svg[i + 1..end];
                assert_eq!(tag.matches('"').count() % 2, 0, "quotes in <{tag}>");
                assert!(!tag.contains('<'), "nested < in <{tag}>");
                if let Some(name) = tag.strip_prefix('/') {
                    let open = stack.pop().expect("close without open");
                    assert_eq!(open, name.trim(), "mismatched </{name}>");
                } else {
                    count += 1;
                    let name = tag.split([' ', '\n', '/']).next().unwrap();
                    assert!(!name.is_empty(), "empty tag name");
                    if !tag.ends_with('/') {
                        stack.push(name);
                    }
                }
                i = end + 1;
            }
            b'&' => {
                let semi = svg[i..].find(';').expect("unterminated entity") + i;
                let ent = &svg[i + 1..semi];
                assert!(
                    ["amp", "lt", "gt", "quot", "apos"].contains(&ent),
                    "bad entity &{ent};"
                );
                i = semi + 1;
            }
            b'>' => panic!("stray > at {i}"),
            _ => i += 1,
        }
    }
    assert!(stack.is_empty(), "unclosed {stack:?}");
    count
}

/// Whether `step` is 1, 2 or 5 × 10ᵏ.
pub(super) fn is_nice(step: f64) -> bool {
    let base = 10f64.powf(step.log10().floor());
    let m = step / base;
    [1.0, 2.0, 5.0].iter().any(|&n| (m - n).abs() < 1e-9)
}

pub(super) fn check(svg: &str) {
    assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert!(svg.contains("viewBox=\"0 0 "));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(
        !svg.contains("NaN") && !svg.contains("inf"),
        "non-finite number"
    );
    assert!(!svg.contains("-0.00"));
    well_formed(svg);
}

pub(super) fn power_chart() -> LineChart {
    let p: Vec<(f64, f64)> = (0..30)
        .map(|i| {
            let x = 7250.0 + 1000.0 * i as f64;
            (x, 1.0 / (1.0 + (-(x - 22000.0) / 2500.0).exp()))
        })
        .collect();
    let lo = p.iter().map(|&(x, y)| (x, (y - 0.08).max(0.0))).collect();
    let hi = p.iter().map(|&(x, y)| (x, (y + 0.08).min(1.0))).collect();
    LineChart::new(
        "P(escape) vs installed power <Kamsarmax> & \"quotes\"",
        Axis::new("brake power P_B [kW]"),
        Axis::new("probability of escape [–]").range(0.0, 1.0),
    )
    .band(Band::new("95 % confidence (Wilson)", lo, hi))
    .series(Series::line("Monte Carlo estimate", p.clone()))
    .series(Series::points(
        "runs",
        p.iter().map(|&(x, y)| (x + 300.0, y * 0.9)).collect(),
    ))
    .series(Series::step(
        "adaptive estimate",
        p.iter()
            .map(|&(x, y)| (x, (y * 10.0).round() / 10.0))
            .collect(),
    ))
    .series(Series::dashed(
        "with gaps",
        p.iter()
            .enumerate()
            .map(|(i, &(x, y))| {
                if i % 7 == 3 {
                    (f64::NAN, y)
                } else {
                    (x, y * 0.5)
                }
            })
            .collect(),
    ))
    .vline("IMO Level 1 25,520 kW", 25520.0)
    .vline("outside", 1.0e6)
    .hline("target 0.95", 0.95)
}

pub(super) fn trajectory_chart() -> LineChart {
    let track: Vec<(f64, f64)> = (0..200)
        .map(|i| {
            let t = i as f64 * 0.05;
            (600.0 * t.sin() + 40.0 * t, 900.0 * (1.0 - t.cos()))
        })
        .map(|(n, e)| (e, n))
        .collect();
    LineChart::new(
        "Turning circle, 35° rudder to starboard",
        Axis::new("east y₀ [m]"),
        Axis::new("north x₀ [m]"),
    )
    .series(Series::line("midship track", track))
    .series(Series::points("start", vec![(0.0, 0.0)]))
    .equal_aspect(true)
}

pub(super) fn heatmap() -> Heatmap {
    let xe: Vec<f64> = (0..=12).map(|i| i as f64 * 30.0).collect();
    let ye: Vec<f64> = (0..=8).map(|i| i as f64).collect();
    let mut values = Vec::new();
    let mut ann = Vec::new();
    for iy in 0..8 {
        let mut row = Vec::new();
        let mut arow = Vec::new();
        for ix in 0..12 {
            if (iy == 7 && ix > 8) || (iy == 3 && ix == 5) {
                row.push(None);
                arow.push(String::new());
            } else {
                let k = ((iy * 3 + ix) % 11) as f64;
                row.push(Some(k / 10.0));
                arow.push(format!("{}/10", k as u32));
            }
        }
        values.push(row);
        ann.push(arow);
    }
    Heatmap::new(
        "Failure rate by sea state",
        "mean wave direction relative to bow [°]",
        "significant wave height H_s [m]",
        xe,
        ye,
        values,
    )
    .value_label("failure rate [–]")
    .range(0.0, 1.0)
    .annotations(ann)
}
