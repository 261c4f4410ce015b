//! [`Heatmap`]: a grid of cells on a sequential colour scale, with a colour bar.

use std::fmt::Write as _;

use super::axis::{Axis, Scale, axis_labels, grid_and_axes, resolve_axis};
use super::palette::{
    FRAME_COLOUR, NO_DATA_FILL, NO_DATA_HATCH, VIRIDIS, sequential_colour, sequential_rgb,
};
use super::text::{EM_ADVANCE, FONT_LABEL, FONT_TICK, escape, px, svg_open, text_width};
use super::ticks::{format_tick, widen};

/// A grid of cells coloured on a sequential scale, with a colour bar; e.g. the failure rate over
/// significant wave height × wave direction.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Heatmap {
    /// Title above the plot; empty = none.
    pub(crate) title: String,
    /// Horizontal axis label, with units.
    pub(crate) x_label: String,
    /// Vertical axis label, with units.
    pub(crate) y_label: String,
    /// Cell edges along x, ascending; `nx + 1` values for `nx` columns.
    pub(crate) x_edges: Vec<f64>,
    /// Cell edges along y, ascending; `ny + 1` values for `ny` rows.
    pub(crate) y_edges: Vec<f64>,
    /// Cell values `[y][x]`; `None` or non-finite = no data, drawn grey and hatched. Missing
    /// rows or columns count as no data.
    pub(crate) values: Vec<Vec<Option<f64>>>,
    /// Colour bar label, with units.
    pub(crate) value_label: String,
    /// Value at the bottom of the colour scale (values below are clamped).
    pub(crate) min: f64,
    /// Value at the top of the colour scale (values above are clamped).
    pub(crate) max: f64,
    /// Optional text per cell `[y][x]`, e.g. `"3/10"`; empty or missing = none.
    pub(crate) annotations: Vec<Vec<String>>,
    /// Width in px (at least 200).
    pub(crate) width: u32,
    /// Height in px (at least 150).
    pub(crate) height: u32,
}

impl Heatmap {
    /// A 720 × 420 px heatmap whose colour range spans the finite values (0–1 without any).
    #[cfg(test)]
    pub(crate) fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x_edges: Vec<f64>,
        y_edges: Vec<f64>,
        values: Vec<Vec<Option<f64>>>,
    ) -> Self {
        let finite = values.iter().flatten().flatten().filter(|v| v.is_finite());
        let (min, max) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
        let (min, max) = if min.is_finite() {
            (min, max)
        } else {
            (0.0, 1.0)
        };
        Heatmap {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_edges,
            y_edges,
            values,
            value_label: String::new(),
            min,
            max,
            annotations: Vec::new(),
            width: 720,
            height: 420,
        }
    }

    /// Sets the colour bar label.
    #[cfg(test)]
    pub(crate) fn value_label(mut self, label: impl Into<String>) -> Self {
        self.value_label = label.into();
        self
    }

    /// Sets the colour range.
    #[cfg(test)]
    pub(crate) fn range(mut self, min: f64, max: f64) -> Self {
        self.min = min;
        self.max = max;
        self
    }

    /// Sets the cell texts `[y][x]`.
    #[cfg(test)]
    pub(crate) fn annotations(mut self, annotations: Vec<Vec<String>>) -> Self {
        self.annotations = annotations;
        self
    }

    fn value(&self, ix: usize, iy: usize) -> Option<f64> {
        self.values
            .get(iy)
            .and_then(|row| row.get(ix))
            .copied()
            .flatten()
            .filter(|v| v.is_finite())
    }

    /// Renders the heatmap. Cells are `<rect>`s inside the group with id ending in `-cells`,
    /// row by row from the first y bin; no-data cells are filled with the pattern whose id ends
    /// in `-nodata`.
    pub(crate) fn to_svg(&self) -> String {
        let w = self.width.max(200) as f64;
        let h = self.height.max(150) as f64;
        let id = format!(
            "wl{:016x}",
            crate::math::fnv1a(format!("{self:?}").as_bytes())
        );
        let nx = self.x_edges.len().saturating_sub(1);
        let ny = self.y_edges.len().saturating_sub(1);
        let any_missing = (0..ny).any(|iy| (0..nx).any(|ix| self.value(ix, iy).is_none()));

        let (cmin, cmax) = widen(self.min, self.max, false, false);
        let top = if self.title.trim().is_empty() {
            14.0
        } else {
            38.0
        };
        let bottom = h - 46.0;
        let plot_h = bottom - top;

        // Colour bar on the right: bar, tick labels, value label.
        let bar_h = plot_h - if any_missing { 30.0 } else { 0.0 };
        let bar_t = resolve_axis(
            Some((cmin, cmax)),
            &Axis::new("").range(cmin, cmax),
            bar_h,
            false,
        );
        let bar_label_w = bar_t
            .values
            .iter()
            .map(|&v| text_width(&format_tick(v, bar_t.step), FONT_TICK))
            .fold(text_width("no data", FONT_TICK) - 22.0, f64::max);
        let bar_w = 16.0;
        let value_label_w = if self.value_label.is_empty() {
            0.0
        } else {
            22.0
        };
        let bar_x = w - 12.0 - value_label_w - bar_label_w - 8.0 - bar_w;
        let right = bar_x - 22.0;

        let edges_range = |e: &[f64]| {
            let f: Vec<f64> = e.iter().copied().filter(|v| v.is_finite()).collect();
            let lo = f.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) }
        };
        let (ylo, yhi) = edges_range(&self.y_edges);
        let (xlo, xhi) = edges_range(&self.x_edges);
        let yt = resolve_axis(None, &Axis::new("").range(ylo, yhi), plot_h, false);
        let label_w = yt
            .values
            .iter()
            .map(|&v| text_width(&format_tick(v, yt.step), FONT_TICK))
            .fold(0.0, f64::max);
        let left = 24.0 + 8.0 + label_w + 4.0;
        let xt = resolve_axis(None, &Axis::new("").range(xlo, xhi), right - left, true);
        let xs = Scale {
            min: xt.min,
            max: xt.max,
            px_min: left,
            px_max: right,
        };
        let ys = Scale {
            min: yt.min,
            max: yt.max,
            px_min: bottom,
            px_max: top,
        };

        let mut s = String::new();
        svg_open(&mut s, w, h, &self.title);
        out!(s, "<defs>");
        out!(
            s,
            r#"<pattern id="{id}-nodata" patternUnits="userSpaceOnUse" width="6" height="6" patternTransform="rotate(45)"><rect x="0" y="0" width="6" height="6" fill="{NO_DATA_FILL}"/><line x1="0" y1="0" x2="0" y2="6" stroke="{NO_DATA_HATCH}" stroke-width="2"/></pattern>"#
        );
        out!(
            s,
            r#"<linearGradient id="{id}-scale" x1="0" y1="1" x2="0" y2="0">"#
        );
        for (i, &(r, g, b)) in VIRIDIS.iter().enumerate() {
            out!(
                s,
                r##"<stop offset="{:.4}" stop-color="#{r:02x}{g:02x}{b:02x}"/>"##,
                i as f64 / (VIRIDIS.len() - 1) as f64
            );
        }
        out!(s, "</linearGradient>");
        out!(s, "</defs>");

        // Cells, then annotations.
        let cell = |ix: usize, iy: usize| {
            let (x0, x1) = (xs.map(self.x_edges[ix]), xs.map(self.x_edges[ix + 1]));
            let (y0, y1) = (ys.map(self.y_edges[iy]), ys.map(self.y_edges[iy + 1]));
            (x0.min(x1), y0.min(y1), (x1 - x0).abs(), (y1 - y0).abs())
        };
        let t_of = |v: f64| (v - cmin) / (cmax - cmin);
        out!(
            s,
            r##"<g id="{id}-cells" stroke="#ffffff" stroke-width="0.5">"##
        );
        for iy in 0..ny {
            for ix in 0..nx {
                let (x, y, cw, ch) = cell(ix, iy);
                let fill = match self.value(ix, iy) {
                    Some(v) => sequential_colour(t_of(v)),
                    None => format!("url(#{id}-nodata)"),
                };
                out!(
                    s,
                    r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{fill}"/>"#,
                    px(x),
                    px(y),
                    px(cw),
                    px(ch)
                );
            }
        }
        out!(s, "</g>");
        out!(s, r#"<g text-anchor="middle">"#);
        for iy in 0..ny {
            for ix in 0..nx {
                let Some(text) = self.annotations.get(iy).and_then(|r| r.get(ix)) else {
                    continue;
                };
                if text.is_empty() {
                    continue;
                }
                let (x, y, cw, ch) = cell(ix, iy);
                let font = FONT_TICK
                    .min(0.5 * ch)
                    .min((cw - 4.0) / (text.chars().count() as f64 * EM_ADVANCE))
                    .max(6.0)
                    .floor();
                let colour = match self.value(ix, iy) {
                    Some(v) => {
                        let (r, g, b) = sequential_rgb(t_of(v));
                        let lum = 0.2126 * r as f64 + 0.7152 * g as f64 + 0.0722 * b as f64;
                        if lum > 110.0 { "#000000" } else { "#ffffff" }
                    }
                    None => "#000000",
                };
                out!(
                    s,
                    r#"<text x="{}" y="{}" font-size="{font}" fill="{colour}">{}</text>"#,
                    px(x + 0.5 * cw),
                    px(y + 0.5 * ch + 0.35 * font),
                    escape(text)
                );
            }
        }
        out!(s, "</g>");

        grid_and_axes(&mut s, &xs, &xt, &ys, &yt, false);
        axis_labels(
            &mut s,
            &self.x_label,
            &self.y_label,
            (left, top, right, bottom),
        );

        // Colour bar.
        let bs = Scale {
            min: bar_t.min,
            max: bar_t.max,
            px_min: top + bar_h,
            px_max: top,
        };
        out!(
            s,
            r#"<rect x="{}" y="{}" width="{bar_w}" height="{}" fill="url(#{id}-scale)" stroke="{FRAME_COLOUR}" stroke-width="1"/>"#,
            px(bar_x),
            px(top),
            px(bar_h)
        );
        out!(s, r#"<g stroke="{FRAME_COLOUR}" stroke-width="1">"#);
        for &v in &bar_t.values {
            let p = px(bs.map(v));
            out!(
                s,
                r#"<line x1="{}" y1="{p}" x2="{}" y2="{p}"/>"#,
                px(bar_x + bar_w),
                px(bar_x + bar_w + 4.0)
            );
        }
        out!(s, "</g>");
        for &v in &bar_t.values {
            out!(
                s,
                r#"<text x="{}" y="{}">{}</text>"#,
                px(bar_x + bar_w + 7.0),
                px(bs.map(v) + 4.0),
                escape(&format_tick(v, bar_t.step))
            );
        }
        if !self.value_label.is_empty() {
            out!(
                s,
                r#"<text transform="translate({},{}) rotate(-90)" text-anchor="middle" font-size="{FONT_LABEL}">{}</text>"#,
                px(w - 14.0),
                px(top + 0.5 * bar_h),
                escape(&self.value_label)
            );
        }
        if any_missing {
            out!(
                s,
                r#"<rect x="{}" y="{}" width="{bar_w}" height="{bar_w}" fill="url(#{id}-nodata)" stroke="{FRAME_COLOUR}" stroke-width="1"/>"#,
                px(bar_x),
                px(bottom - bar_w)
            );
            out!(
                s,
                r#"<text x="{}" y="{}">no data</text>"#,
                px(bar_x + bar_w + 7.0),
                px(bottom - 0.5 * bar_w + 4.0)
            );
        }
        out!(s, "</svg>");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::svg::testing::{check, heatmap};

    fn cells_group(svg: &str) -> &str {
        let start = svg.find("-cells\"").unwrap();
        let end = svg[start..].find("</g>").unwrap() + start;
        &svg[start..end]
    }

    #[test]
    fn heatmap_cells_and_no_data() {
        let hm = heatmap();
        let svg = hm.to_svg();
        check(&svg);
        assert_eq!(svg, hm.clone().to_svg());
        let cells = cells_group(&svg);
        assert_eq!(cells.matches("<rect").count(), 12 * 8);
        assert_eq!(cells.matches("-nodata)").count(), 3 + 1);
        assert!(svg.contains(">no data</text>"));
        assert!(svg.contains(">3/10</text>"));
        // Ragged input: missing values and a NaN are no data, nothing panics.
        let ragged = Heatmap::new(
            "",
            "x",
            "y",
            vec![0.0, 1.0, 2.0],
            vec![0.0, 1.0, 2.0, 3.0],
            vec![vec![Some(1.0)], vec![Some(f64::NAN), Some(2.0)]],
        );
        let svg = ragged.to_svg();
        check(&svg);
        let cells = cells_group(&svg);
        assert_eq!(cells.matches("<rect").count(), 2 * 3);
        assert_eq!(cells.matches("-nodata)").count(), 4);
        let empty = Heatmap::new("", "", "", vec![], vec![], vec![]);
        check(&empty.to_svg());
        let flat = Heatmap::new(
            "",
            "",
            "",
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            vec![vec![Some(3.0)]],
        );
        check(&flat.to_svg());
    }
}
