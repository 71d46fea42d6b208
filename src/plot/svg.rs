//! One channel as a standalone SVG: axes, ticks, legend, and four series per component.
//!
//! The SVG is written by hand, deterministically (same chart, same bytes), with every
//! coordinate formatted to two decimals and clamped inside the plot area, so it never holds
//! a NaN or a point outside its `viewBox`. It uses no ids, scripts, images or fonts from
//! outside, so many of them can be inlined in one HTML page.
//!
//! Each series is one element per component, with a `class` naming the series and the
//! component index, for tests and style sheets:
//!
//! | class            | element      | what                                                  |
//! |------------------|--------------|-------------------------------------------------------|
//! | `source cN`      | `<polyline>` | the source as an engine plays it (thin, dashed)       |
//! | `smooth cN`      | `<polyline>` | the smooth curve, about one point per 4 px            |
//! | `baked cN`       | `<polyline>` | the baked samples joined (thin)                       |
//! | `baked-dots cN`  | `<path>`     | a dot at each baked sample (empty when under 5 px apart) |
//! | `keys cN`        | `<path>`     | a ring at each key (`keys-inner cN` is its white centre; plain dots when keys are dense) |
//!
//! Dots are zero-length subpaths with round caps (`M x y h0`): one element for any number
//! of them.

use std::fmt::Write as _;

use super::{escape_xml, ChannelChart, ChartData, Component, Point};
use crate::track::Interpolation;

/// Smallest drawn size; smaller requests are enlarged to it.
const MIN_SIZE: (u32, u32) = (240, 140);
/// Largest drawn size; larger requests are reduced to it.
const MAX_SIZE: u32 = 20_000;
/// Component colours: x, y, z first (red, green, blue as in 3D tools), then more for
/// weights (cycled past ten).
const PALETTE: [&str; 10] = [
    "#d62728", "#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];
/// The colour of series samples in the legend and of the axes' text.
const INK: &str = "#333333";
/// Estimated advance of one character of the 11 px font (for layout only).
const CHAR_W: f64 = 6.3;
/// Legend line height.
const LINE_H: f64 = 15.0;

/// The SVG picture of one channel, `size = (width, height)` in pixels (at least 240×140;
/// the height grows when a long legend needs more room).
///
/// Drawn per component (x/y/z for VEC3, Euler angles in degrees for rotations, one per
/// morph weight): the source as an engine plays it (dashed), the smooth curve, the baked
/// samples (dots on a thin line) and the keys (rings). Time in seconds on x, the value (or
/// `degrees`) on y, both with ticks at 1, 2 or 5 × 10^k; the channel's name as `<title>`
/// and as visible text; a legend of series styles and component colours. Constant tracks
/// get a small range around their value, and a one-key track a one-second window.
pub fn channel_svg(chart: &ChannelChart<'_>, size: (u32, u32)) -> String {
    channel_svg_marked(chart, size, None)
}

/// A time marked on a chart: a vertical line across the plot area with its label (the
/// review page marks where the bake error is largest).
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// The time, seconds.
    pub time: f64,
    /// The label drawn beside the line, e.g. `worst bake error 0.12 deg at 1.23 s`.
    pub label: String,
}

/// [`channel_svg`] with an optional [`Marker`]: a `<g class="marker">` holding a dashed
/// vertical `<line>` at the marker's time and its `<text>`, drawn over the series. Without
/// a marker the bytes are those of [`channel_svg`].
pub fn channel_svg_marked(
    chart: &ChannelChart<'_>,
    size: (u32, u32),
    marker: Option<&Marker>,
) -> String {
    let w = size.0.clamp(MIN_SIZE.0, MAX_SIZE);
    let h = size.1.clamp(MIN_SIZE.1, MAX_SIZE);
    let data = ChartData::from_chart(chart, (w as usize) / 4 + 1);
    render(chart.title, &data, f64::from(w), f64::from(h), marker)
}

/// The colour of component `c`.
fn colour(c: usize) -> &'static str {
    PALETTE.get(c % PALETTE.len()).copied().unwrap_or(INK)
}

/// A number with `decimals` digits after the point, never `-0`.
fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// A coordinate: two decimals.
fn coord(v: f64) -> String {
    fixed(v, 2)
}

/// 1, 2 or 5 × 10^k, the nearest to `raw` on a log scale (1 for a non-positive or
/// non-finite `raw`): about as many ticks as asked for.
pub(crate) fn nice_step(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let base = 10f64.powf(raw.log10().floor());
    let mut best = base;
    for m in [2.0, 5.0, 10.0] {
        if (m * base / raw).ln().abs() < (best / raw).ln().abs() {
            best = m * base;
        }
    }
    if best.is_finite() && best > 0.0 {
        best
    } else {
        1.0
    }
}

/// Decimals that show a multiple of `step` exactly (0 for steps of 1 and up, at most 12).
fn decimals(step: f64) -> usize {
    let d = -(step.log10() + 1e-9).floor();
    if d.is_finite() && d > 0.0 {
        (d as usize).min(12)
    } else {
        0
    }
}

/// The multiples of `step` within `[lo, hi]` (at most 200).
fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let first = (lo / step - 1e-9).ceil();
    let last = (hi / step + 1e-9).floor();
    if !(first.is_finite() && last.is_finite()) || last < first {
        return Vec::new();
    }
    let count = ((last - first) as usize).saturating_add(1).min(200);
    (0..count).map(|i| (first + i as f64) * step).collect()
}

/// The y range over all finite values with 4 % room at each end, and its tick step:
/// `(lo, hi, step)`. A constant series gets ±5 % of its value (±0.5 around zero), nothing
/// at all `0..1`, a range too wide for f64 `-1..1`.
pub(crate) fn value_range(data: &ChartData, target_ticks: f64) -> (f64, f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for c in &data.components {
        for p in c
            .keys
            .iter()
            .chain(&c.source)
            .chain(&c.smooth)
            .chain(&c.baked)
        {
            if p[1].is_finite() {
                lo = lo.min(p[1]);
                hi = hi.max(p[1]);
            }
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        lo = 0.0;
        hi = 1.0;
    }
    let span = hi - lo;
    // Within f32 rounding of one value: constant (the baked samples are f32).
    let tol = 1e-6 * lo.abs().max(hi.abs()) + 1e-12;
    if !span.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    } else if span <= tol {
        let mid = lo + span / 2.0;
        let half = if mid.abs() > 1e-3 {
            mid.abs() * 0.05
        } else {
            0.5
        };
        (lo, hi) = (mid - half, mid + half);
    } else {
        let pad = span * 0.04;
        (lo, hi) = (lo - pad, hi + pad);
    }
    if !((hi - lo).is_finite() && hi > lo) {
        (lo, hi) = (-1.0, 1.0);
    }
    (lo, hi, nice_step((hi - lo) / target_ticks.max(1.0)))
}

/// One legend entry.
enum Swatch {
    /// A series' style.
    Series(&'static str),
    /// A component colour.
    Colour(&'static str),
    /// Just text.
    Note,
}

/// Where things go: the plot area and the value → pixel maps.
struct Frame {
    left: f64,
    top: f64,
    width: f64,
    height: f64,
    t0: f64,
    t1: f64,
    v0: f64,
    v1: f64,
}

impl Frame {
    fn x(&self, t: f64) -> f64 {
        let u = (t - self.t0) / (self.t1 - self.t0);
        let u = if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.left + u * self.width
    }

    fn y(&self, v: f64) -> f64 {
        let u = (v - self.v0) / (self.v1 - self.v0);
        let u = if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.top + (1.0 - u) * self.height
    }

    fn point(&self, p: &Point) -> String {
        format!("{},{}", coord(self.x(p[0])), coord(self.y(p[1])))
    }

    fn points(&self, ps: &[Point]) -> String {
        let mut s = String::with_capacity(ps.len() * 14);
        for (i, p) in ps.iter().enumerate() {
            if i > 0 {
                s.push(' ');
            }
            s.push_str(&self.point(p));
        }
        s
    }

    fn dots(&self, ps: &[Point]) -> String {
        let mut s = String::with_capacity(ps.len() * 16);
        for p in ps {
            let _ = write!(s, "M{} {}h0", coord(self.x(p[0])), coord(self.y(p[1])));
        }
        s
    }
}

/// Lay out and write the SVG.
fn render(title: &str, data: &ChartData, w: f64, h_asked: f64, marker: Option<&Marker>) -> String {
    // Legend entries, wrapped over the full width.
    let mut legend: Vec<(Swatch, String)> = vec![
        (Swatch::Series("keys"), format!("keys ({})", data.key_count)),
        (
            Swatch::Series("source"),
            format!(
                "source, {}{} as played",
                data.interpolation.as_gltf(),
                if data.rotation && data.interpolation == Interpolation::Linear {
                    " (slerp)"
                } else {
                    ""
                }
            ),
        ),
        (Swatch::Series("smooth"), "smooth curve".to_string()),
        (
            Swatch::Series("baked"),
            format!("baked ({})", data.baked_count),
        ),
    ];
    for (c, comp) in data.components.iter().enumerate() {
        legend.push((Swatch::Colour(colour(c)), comp.label.clone()));
    }
    if data.rotation {
        legend.push((Swatch::Note, "angles: Euler XYZ, extrinsic".to_string()));
    }
    let mut placed: Vec<(f64, f64, &Swatch, &str)> = Vec::with_capacity(legend.len());
    let (mut lx, mut ly) = (10.0, 34.0);
    for (swatch, label) in &legend {
        let sw = match swatch {
            Swatch::Series(_) => 24.0,
            Swatch::Colour(_) => 14.0,
            Swatch::Note => 0.0,
        };
        let item = sw + label.chars().count() as f64 * CHAR_W + 14.0;
        if lx > 10.0 && lx + item > w - 8.0 {
            lx = 10.0;
            ly += LINE_H;
        }
        placed.push((lx, ly, swatch, label));
        lx += item;
    }

    let top = ly + 14.0;
    let bottom = 42.0;
    let h = h_asked.max(top + bottom + 40.0);
    let plot_h = h - top - bottom;

    let (v0, v1, vstep) = value_range(data, (plot_h / 36.0).floor().max(2.0));
    let vdec = decimals(vstep);
    let yticks: Vec<(f64, String)> = ticks(v0, v1, vstep)
        .into_iter()
        .map(|v| (v, fixed(v, vdec)))
        .collect();
    let label_chars = yticks
        .iter()
        .map(|(_, s)| s.chars().count())
        .max()
        .unwrap_or(1) as f64;
    let left = (22.0 + label_chars * CHAR_W + 8.0).min(w / 2.0);
    let plot_w = (w - left - 16.0).max(20.0);
    let w = w.max(left + plot_w + 16.0);

    let (t0, t1) = data.time_range;
    let tstep = nice_step((t1 - t0) / (plot_w / 80.0).floor().max(2.0));
    let tdec = decimals(tstep);
    let xticks = ticks(t0, t1, tstep);

    let f = Frame {
        left,
        top,
        width: plot_w,
        height: plot_h,
        t0,
        t1,
        v0,
        v1,
    };

    let mut s = String::with_capacity(16 * 1024);
    let title = escape_xml(title);
    let _ = write!(
        s,
        concat!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"channel-chart\" width=\"{w}\" ",
            "height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"DejaVu Sans, Helvetica, ",
            "Arial, sans-serif\" font-size=\"11\">\n<title>{title}</title>\n",
            "<rect class=\"background\" x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" ",
            "fill=\"#ffffff\"/>\n",
            "<text class=\"title\" x=\"10\" y=\"17\" font-size=\"13\" font-weight=\"bold\" ",
            "fill=\"{ink}\">{title}</text>\n"
        ),
        w = coord(w),
        h = coord(h),
        title = title,
        ink = INK,
    );

    // Legend.
    s.push_str("<g class=\"legend\">\n");
    for (x, y, swatch, label) in &placed {
        let mut tx = *x;
        let ym = y - 4.0;
        match swatch {
            Swatch::Series(kind) => {
                let (x0, x1) = (coord(*x), coord(x + 20.0));
                let ymc = coord(ym);
                let line = |extra: &str| {
                    format!(
                        "<line class=\"{kind}\" x1=\"{x0}\" y1=\"{ymc}\" x2=\"{x1}\" y2=\"{ymc}\" stroke=\"{INK}\" {extra}/>\n"
                    )
                };
                match *kind {
                    "keys" => s.push_str(&key_dots(
                        "keys",
                        &format!("M{} {}h0", coord(x + 10.0), ymc),
                        INK,
                        false,
                    )),
                    "source" => s.push_str(&line(source_style())),
                    "smooth" => s.push_str(&line(smooth_style())),
                    _ => {
                        s.push_str(&line(baked_style()));
                        s.push_str(&baked_dots(
                            "baked-dots",
                            &format!(
                                "M{} {}h0M{} {}h0",
                                coord(x + 4.0),
                                ymc,
                                coord(x + 16.0),
                                ymc
                            ),
                            INK,
                        ));
                    }
                }
                tx += 24.0;
            }
            Swatch::Colour(col) => {
                let _ = writeln!(
                    s,
                    "<rect class=\"swatch\" x=\"{}\" y=\"{}\" width=\"10\" height=\"10\" fill=\"{col}\"/>",
                    coord(*x),
                    coord(y - 9.0)
                );
                tx += 14.0;
            }
            Swatch::Note => {}
        }
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" fill=\"{INK}\">{}</text>",
            coord(tx),
            coord(*y),
            escape_xml(label)
        );
    }
    s.push_str("</g>\n");

    // Grid, ticks and labels.
    let (pl, pr, pt, pb) = (left, left + plot_w, top, top + plot_h);
    s.push_str("<g class=\"grid\" stroke=\"#e4e4e4\" stroke-width=\"1\">\n");
    for v in yticks.iter().map(|(v, _)| *v) {
        let y = coord(f.y(v));
        let _ = writeln!(
            s,
            "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\"/>",
            coord(pl),
            coord(pr)
        );
    }
    for &t in &xticks {
        let x = coord(f.x(t));
        let _ = writeln!(
            s,
            "<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\"/>",
            coord(pt),
            coord(pb)
        );
    }
    s.push_str("</g>\n");
    let _ = writeln!(
        s,
        "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999999\" stroke-width=\"1\"/>",
        coord(pl),
        coord(pt),
        coord(plot_w),
        coord(plot_h)
    );
    let _ = writeln!(s, "<g class=\"axis y\" fill=\"{INK}\" text-anchor=\"end\">");
    for (v, label) in &yticks {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\">{label}</text>",
            coord(pl - 5.0),
            coord(f.y(*v) + 4.0)
        );
    }
    s.push_str("</g>\n");
    let _ = writeln!(
        s,
        "<g class=\"axis x\" fill=\"{INK}\" text-anchor=\"middle\">"
    );
    for &t in &xticks {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\">{}</text>",
            coord(f.x(t)),
            coord(pb + 15.0),
            fixed(t, tdec)
        );
    }
    s.push_str("</g>\n");
    let _ = writeln!(
        s,
        "<text class=\"axis-title x\" x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"{INK}\">time (s)</text>",
        coord(pl + plot_w / 2.0),
        coord(pb + 32.0)
    );
    let _ = writeln!(
        s,
        "<text class=\"axis-title y\" transform=\"rotate(-90)\" x=\"{}\" y=\"14\" text-anchor=\"middle\" fill=\"{INK}\">{}</text>",
        coord(-(pt + plot_h / 2.0)),
        escape_xml(data.y_title)
    );

    // Series, back to front.
    let layer = |s: &mut String, name: &str, draw: &dyn Fn(&mut String, usize, &Component)| {
        let _ = writeln!(s, "<g class=\"series {name}\" fill=\"none\">");
        for (c, comp) in data.components.iter().enumerate() {
            draw(s, c, comp);
        }
        s.push_str("</g>\n");
    };
    layer(&mut s, "source", &|s, c, comp| {
        let _ = writeln!(
            s,
            "<polyline class=\"source c{c}\" points=\"{}\" stroke=\"{}\" {}/>",
            f.points(&comp.source),
            colour(c),
            source_style()
        );
    });
    layer(&mut s, "smooth", &|s, c, comp| {
        let _ = writeln!(
            s,
            "<polyline class=\"smooth c{c}\" points=\"{}\" stroke=\"{}\" {}/>",
            f.points(&comp.smooth),
            colour(c),
            smooth_style()
        );
    });
    layer(&mut s, "baked", &|s, c, comp| {
        let _ = writeln!(
            s,
            "<polyline class=\"baked c{c}\" points=\"{}\" stroke=\"{}\" {}/>",
            f.points(&comp.baked),
            colour(c),
            baked_style()
        );
        // Dots closer than 5 px would merge into a band over the smooth curve.
        let sparse = comp.baked.len() as f64 <= plot_w / 5.0;
        let d = if sparse {
            f.dots(&comp.baked)
        } else {
            String::new()
        };
        s.push_str(&baked_dots(&format!("baked-dots c{c}"), &d, colour(c)));
    });
    layer(&mut s, "keys", &|s, c, comp| {
        let dense = comp.keys.len() as f64 > plot_w / 8.0;
        s.push_str(&key_dots(
            &format!("keys c{c}"),
            &f.dots(&comp.keys),
            colour(c),
            dense,
        ));
    });
    if let Some(m) = marker {
        let x = f.x(m.time);
        // The label on the side of the line with more room.
        let (tx, anchor) = if x - pl > pr - x {
            (x - 4.0, "end")
        } else {
            (x + 4.0, "start")
        };
        let _ = write!(
            s,
            concat!(
                "<g class=\"marker\" data-time=\"{t}\">\n<line x1=\"{x}\" y1=\"{y0}\" x2=\"{x}\" ",
                "y2=\"{y1}\" stroke=\"#b00020\" stroke-width=\"1\" stroke-dasharray=\"3 2\"/>\n",
                "<text x=\"{tx}\" y=\"{ty}\" text-anchor=\"{anchor}\" fill=\"#b00020\">{label}</text>\n</g>\n"
            ),
            t = m.time,
            x = coord(x),
            y0 = coord(pt),
            y1 = coord(pb),
            tx = coord(tx),
            ty = coord(pt + 12.0),
            anchor = anchor,
            label = escape_xml(&m.label),
        );
    }
    s.push_str("</svg>\n");
    s
}

/// Stroke attributes of the source series.
fn source_style() -> &'static str {
    "stroke-width=\"1\" stroke-dasharray=\"4 3\" stroke-opacity=\"0.85\""
}

/// Stroke attributes of the smooth series.
fn smooth_style() -> &'static str {
    "stroke-width=\"1.75\" stroke-linejoin=\"round\""
}

/// Stroke attributes of the line through the baked samples.
fn baked_style() -> &'static str {
    "stroke-width=\"0.6\" stroke-opacity=\"0.7\""
}

/// Dots at the baked samples: a `<path>` of zero-length round-capped subpaths.
fn baked_dots(class: &str, d: &str, stroke: &str) -> String {
    format!(
        "<path class=\"{class}\" d=\"{d}\" stroke=\"{stroke}\" stroke-width=\"3\" stroke-linecap=\"round\"/>\n"
    )
}

/// Rings at the keys: a coloured dot with a white centre; plain small dots (and an empty
/// centre path) when the keys are `dense`.
fn key_dots(class: &str, d: &str, stroke: &str, dense: bool) -> String {
    let inner = class.replacen("keys", "keys-inner", 1);
    let (outer_w, inner_d) = if dense { ("4", "") } else { ("7.5", d) };
    format!(
        "<path class=\"{class}\" d=\"{d}\" stroke=\"{stroke}\" stroke-width=\"{outer_w}\" stroke-linecap=\"round\"/>\n<path class=\"{inner}\" d=\"{inner_d}\" stroke=\"#ffffff\" stroke-width=\"3.5\" stroke-linecap=\"round\"/>\n"
    )
}

#[cfg(test)]
mod tests {
    use super::super::test_curves::*;
    use super::*;
    use crate::track::{Interpolation, TargetPath, Track};

    const SIZE: (u32, u32) = (800, 300);

    /// The SVG of `track` with the test curves and 30 fps baked samples.
    fn svg_of(track: &Track, title: &str, size: (u32, u32)) -> String {
        let source = Polyline::of(track);
        let smooth = Eased(Polyline::of(track));
        let (bt, bv) = bake(&smooth, 30.0);
        let chart = ChannelChart {
            title,
            track,
            smooth: &smooth,
            source: &source,
            baked_times: &bt,
            baked_values: &bv,
        };
        channel_svg(&chart, size)
    }

    fn class_count(doc: &roxmltree::Document<'_>, tag: &str, class: &str) -> usize {
        doc.descendants()
            .filter(|n| n.has_tag_name(tag) && n.attribute("class") == Some(class))
            .count()
    }

    /// The viewBox `(w, h)`.
    fn view_box(doc: &roxmltree::Document<'_>) -> (f64, f64) {
        let vb: Vec<f64> = doc
            .root_element()
            .attribute("viewBox")
            .unwrap_or("")
            .split_whitespace()
            .map(|v| v.parse().unwrap_or(f64::NAN))
            .collect();
        assert_eq!(vb.len(), 4);
        assert_eq!((vb[0], vb[1]), (0.0, 0.0));
        (vb[2], vb[3])
    }

    /// Every coordinate of polylines, paths, lines, rects and (untransformed) texts.
    fn all_points(doc: &roxmltree::Document<'_>) -> Vec<(f64, f64)> {
        let num = |s: &str| -> f64 { s.parse().unwrap_or(f64::NAN) };
        let mut pts = Vec::new();
        for n in doc.descendants().filter(|n| n.is_element()) {
            match n.tag_name().name() {
                "polyline" => {
                    for pair in n.attribute("points").unwrap_or("").split_whitespace() {
                        let (x, y) = pair.split_once(',').unwrap_or(("nan", "nan"));
                        pts.push((num(x), num(y)));
                    }
                }
                "path" => {
                    for sub in n.attribute("d").unwrap_or("").split('M').skip(1) {
                        let sub = sub.strip_suffix("h0").unwrap_or("nan nan");
                        let (x, y) = sub.split_once(' ').unwrap_or(("nan", "nan"));
                        pts.push((num(x), num(y)));
                    }
                }
                "line" => {
                    for (a, b) in [("x1", "y1"), ("x2", "y2")] {
                        pts.push((
                            num(n.attribute(a).unwrap_or("nan")),
                            num(n.attribute(b).unwrap_or("nan")),
                        ));
                    }
                }
                "rect" => {
                    let x = num(n.attribute("x").unwrap_or("nan"));
                    let y = num(n.attribute("y").unwrap_or("nan"));
                    let w = num(n.attribute("width").unwrap_or("nan"));
                    let h = num(n.attribute("height").unwrap_or("nan"));
                    pts.push((x, y));
                    pts.push((x + w, y + h));
                }
                "text" if n.attribute("transform").is_none() => {
                    pts.push((
                        num(n.attribute("x").unwrap_or("nan")),
                        num(n.attribute("y").unwrap_or("nan")),
                    ));
                }
                _ => {}
            }
        }
        pts
    }

    /// Parse, check the structure every chart has, return the document's text back.
    fn check(svg: &str, components: usize) {
        let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{e}\n{svg}"));
        let root = doc.root_element();
        assert!(root.has_tag_name(("http://www.w3.org/2000/svg", "svg")));
        for series in ["smooth", "source", "baked"] {
            for c in 0..components {
                assert_eq!(
                    class_count(&doc, "polyline", &format!("{series} c{c}")),
                    1,
                    "{series} c{c}"
                );
            }
            let total = doc
                .descendants()
                .filter(|n| {
                    n.has_tag_name("polyline")
                        && n.attribute("class")
                            .is_some_and(|c| c.split(' ').next() == Some(series))
                })
                .count();
            assert_eq!(total, components, "{series}");
        }
        for c in 0..components {
            assert_eq!(class_count(&doc, "path", &format!("keys c{c}")), 1);
            assert_eq!(class_count(&doc, "path", &format!("baked-dots c{c}")), 1);
        }
        let (w, h) = view_box(&doc);
        let pts = all_points(&doc);
        assert!(pts.len() > 20);
        for (x, y) in pts {
            assert!(x.is_finite() && y.is_finite(), "({x}, {y})");
            assert!(
                (0.0..=w).contains(&x) && (0.0..=h).contains(&y),
                "({x}, {y})"
            );
        }
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
    }

    fn title_text(svg: &str) -> (String, String) {
        let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{e}"));
        let t = doc
            .descendants()
            .find(|n| n.has_tag_name("title"))
            .and_then(|n| n.text())
            .unwrap_or("")
            .to_string();
        let visible = doc
            .descendants()
            .find(|n| n.has_tag_name("text") && n.attribute("class") == Some("title"))
            .and_then(|n| n.text())
            .unwrap_or("")
            .to_string();
        (t, visible)
    }

    #[test]
    fn vector_track_draws_three_of_each() {
        let svg = svg_of(&translation(), "walk / Hips / translation", SIZE);
        check(&svg, 3);
        assert!(svg.contains(">translation</text>"));
        assert!(svg.contains(">time (s)</text>"));
        let (t, v) = title_text(&svg);
        assert_eq!(t, "walk / Hips / translation");
        assert_eq!(v, t);
        // The smooth curve is dense: about one point per 4 px, plus key times.
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{e}"));
        let smooth = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("smooth c0"))
            .and_then(|n| n.attribute("points"))
            .unwrap_or("");
        let n = smooth.split_whitespace().count();
        assert!((200..=220).contains(&n), "{n}");
    }

    #[test]
    fn rotation_draws_three_euler_angles_in_degrees() {
        let svg = svg_of(&spin(), "walk / Hips / rotation", SIZE);
        check(&svg, 3);
        assert!(svg.contains(">degrees</text>"));
        assert!(!svg.contains("class=\"smooth c3\""));
        // The spin reaches 540: a y tick label at 400.
        assert!(svg.contains(">400</text>"));
    }

    #[test]
    fn weights_draw_one_per_target() {
        let svg = svg_of(&weights(), "face / weights", SIZE);
        check(&svg, 5);
        assert!(svg.contains(">w4</text>"));
        // A long legend wraps and the picture grows instead of squashing the plot.
        let mut many = weights();
        many.width = 60;
        many.values = (0..3 * 60).map(|i| (i % 7) as f64 / 7.0).collect();
        let svg = svg_of(&many, "face / weights", (300, 140));
        check(&svg, 60);
    }

    #[test]
    fn constant_and_one_key_tracks_have_finite_axes() {
        let constant = track(
            TargetPath::Scale,
            3,
            vec![0.0, 1.0, 2.0],
            [1.0, 1.0, 1.0].repeat(3),
        );
        let svg = svg_of(&constant, "still", SIZE);
        check(&svg, 3);
        assert!(svg.contains(">1.00</text>"));
        let zero = track(TargetPath::Translation, 3, vec![0.0, 1.0], vec![0.0; 6]);
        check(&svg_of(&zero, "zero", SIZE), 3);
        let one = track(TargetPath::Translation, 3, vec![0.75], vec![1.0, 2.0, 3.0]);
        check(&svg_of(&one, "one key", SIZE), 3);
        let mut q = track(TargetPath::Rotation, 4, vec![0.0], vec![0.0, 0.0, 0.0, 1.0]);
        check(&svg_of(&q, "one rotation key", SIZE), 3);
        q.interpolation = Interpolation::Step;
        check(&svg_of(&q, "one step key", (1, 1)), 3);
    }

    #[test]
    fn nan_curves_and_empty_tracks_write_no_nan() {
        let t = translation();
        let nan = Nan(3);
        let chart = ChannelChart {
            title: "bad curve",
            track: &t,
            smooth: &nan,
            source: &nan,
            baked_times: &[0.0, f64::NAN, 1.0],
            baked_values: &[f32::NAN; 9],
        };
        check(&channel_svg(&chart, SIZE), 3);
        let empty = track(TargetPath::Translation, 3, vec![], vec![]);
        let chart = ChannelChart {
            track: &empty,
            baked_times: &[],
            baked_values: &[],
            ..chart
        };
        check(&channel_svg(&chart, SIZE), 3);
        let huge = track(
            TargetPath::Translation,
            3,
            vec![0.0, 1.0],
            vec![-1e308, 0.0, 1e308, 1e308, 0.0, -1e308],
        );
        check(&svg_of(&huge, "huge", SIZE), 3);
    }

    #[test]
    fn dense_samples_drop_dots_and_step_sources_stand_upright() {
        // A minute of keys every 0.1 s, baked at 30 fps: 601 keys and 1801 samples on 800 px.
        let times: Vec<f64> = (0..=600).map(|i| i as f64 * 0.1).collect();
        let values: Vec<f64> = times.iter().map(|t| (t * 0.7).sin()).collect();
        let mut long = track(TargetPath::Pointer("/x/weight".into()), 1, times, values);
        long.interpolation = Interpolation::Step;
        let svg = svg_of(&long, "long", SIZE);
        check(&svg, 1);
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{e}"));
        let attr = |class: &str, name: &str| -> String {
            doc.descendants()
                .find(|n| n.attribute("class") == Some(class))
                .and_then(|n| n.attribute(name))
                .unwrap_or("missing")
                .to_string()
        };
        assert_eq!(attr("baked-dots c0", "d"), "");
        assert_eq!(attr("keys-inner c0", "d"), "");
        assert_eq!(attr("keys c0", "stroke-width"), "4");
        assert!(svg.contains("source, STEP as played"));
        // Held keys: the source polyline has vertical jumps (same x, different y).
        let pts: Vec<(String, String)> = attr("source c0", "points")
            .split_whitespace()
            .filter_map(|p| p.split_once(','))
            .map(|(x, y)| (x.to_string(), y.to_string()))
            .collect();
        let jumps = pts
            .windows(2)
            .filter(|w| w[0].0 == w[1].0 && w[0].1 != w[1].1)
            .count();
        assert!(jumps > 100, "{jumps}");
    }

    #[test]
    fn cubic_spline_keys_are_the_value_elements() {
        let mut cubic = track(
            TargetPath::Translation,
            1,
            vec![0.0, 1.0],
            vec![9.0, 1.0, 9.0, -9.0, 2.0, -9.0],
        );
        cubic.interpolation = Interpolation::CubicSpline;
        let d = super::super::ChartData::from_chart(
            &ChannelChart {
                title: "cubic",
                track: &cubic,
                smooth: &Nan(1),
                source: &Nan(1),
                baked_times: &[],
                baked_values: &[],
            },
            10,
        );
        assert_eq!(d.components[0].keys, [[0.0, 1.0], [1.0, 2.0]]);
        assert_eq!(d.components[0].label, "value");
    }

    #[test]
    fn titles_are_escaped() {
        let nasty = "a<b>&\"c\" 'd' \u{7}";
        let svg = svg_of(&translation(), nasty, SIZE);
        check(&svg, 3);
        let (t, v) = title_text(&svg);
        assert_eq!(t, "a<b>&\"c\" 'd' \u{FFFD}");
        assert_eq!(v, t);
    }

    #[test]
    fn same_chart_same_bytes() {
        let a = svg_of(&spin(), "r", SIZE);
        let b = svg_of(&spin(), "r", SIZE);
        assert_eq!(a, b);
        assert_ne!(a, svg_of(&spin(), "r", (801, 300)));
    }

    #[test]
    fn nice_steps_and_labels() {
        assert_eq!(nice_step(0.3), 0.2);
        assert_eq!(nice_step(0.4), 0.5);
        assert_eq!(nice_step(1.0), 1.0);
        assert_eq!(nice_step(1.2), 1.0);
        assert_eq!(nice_step(1.6), 2.0);
        assert_eq!(nice_step(7.0), 5.0);
        assert_eq!(nice_step(8.0), 10.0);
        assert_eq!(nice_step(0.0015), 0.002);
        assert_eq!(nice_step(0.0), 1.0);
        assert_eq!(nice_step(f64::NAN), 1.0);
        assert_eq!(decimals(0.5), 1);
        assert_eq!(decimals(0.01), 2);
        assert_eq!(decimals(20.0), 0);
        assert_eq!(fixed(-0.0001, 2), "0.00");
        assert_eq!(fixed(-0.5, 1), "-0.5");
        assert_eq!(ticks(-0.1, 1.05, 0.5), [0.0, 0.5, 1.0]);
    }
}
