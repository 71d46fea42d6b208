//! A review page: every channel's chart with its metrics, in one self-contained file.
//!
//! The page is HTML5 written in XML syntax, so that both a browser and an XML parser read
//! it: every element closed, attributes quoted, text escaped, no named entities. It needs
//! nothing from the network (inline CSS, inline SVGs, no scripts, fonts or images), and
//! the only URI in it is the SVG namespace of the inlined charts.
//!
//! [`review_page`] lays out a [`ReviewPage`]: a header with the options the figures were
//! measured under (and the files it could not draw, with why), a table of contents (`<nav class="toc">`) with each channel's worst
//! figure linking to its chart (`#channel-N`), then per file (a [`ReviewGroup`]) its
//! summary and its channels, each chart with its figures beside it; figures over their
//! tolerance or a gate carry `class="over"` (and a `▲`, for readers without colour), and
//! each chart marks the time of its worst bake error ([`Marker`]). A legend of the figures
//! closes the page. [`review_html`] is the plain form: one group, no options.

use std::fmt::Write as _;

use super::svg::{channel_svg_marked, Marker};
use super::{escape_xml, ChannelChart};

/// The default size of each chart on the review page, pixels (`plot --size` sets it).
pub const HTML_CHART_SIZE: (u32, u32) = (720, 260);

/// The page's style sheet.
const CSS: &str = "\
body{margin:16px;font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;color:#222;background:#f6f6f6}
header{margin-bottom:12px}
h1{font-size:18px;margin:0 0 4px 0;word-break:break-all}
h2{font-size:16px;margin:16px 0 6px 0;word-break:break-all}
header p{margin:0;color:#555}
table.options{border-collapse:collapse;font-size:13px;margin:6px 0}
table.options th{text-align:left;font-weight:normal;color:#555;padding:1px 12px 1px 0}
nav.toc{background:#fff;border:1px solid #ddd;border-radius:4px;padding:8px;margin:0 0 12px 0}
nav.toc table{border-collapse:collapse;font-size:13px}
nav.toc td{padding:1px 12px 1px 0;white-space:nowrap}
p.summary{margin:0 0 8px 0;white-space:pre-line}
section.channel{display:flex;flex-wrap:wrap;align-items:flex-start;gap:12px;background:#fff;border:1px solid #ddd;border-radius:4px;padding:8px;margin:0 0 12px 0}
section.channel svg{max-width:100%;height:auto;flex:0 1 auto}
table.metrics{border-collapse:collapse;font-size:13px;margin-top:8px}
table.metrics th{text-align:left;font-weight:normal;color:#555;padding:2px 12px 2px 0;white-space:nowrap}
table.metrics td{text-align:right;font-variant-numeric:tabular-nums;padding:2px 0;white-space:nowrap}
.over{color:#b00020;font-weight:bold}
footer dl{font-size:13px;color:#444}
footer dt{font-weight:bold;margin-top:4px}
";

/// One figure beside a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The column it comes from, e.g. `BAKE ERR u`.
    pub label: String,
    /// As shown.
    pub value: String,
    /// Over the channel's tolerance or a gate: marked.
    pub over: bool,
}

/// One channel on the page.
#[derive(Clone)]
pub struct ReviewChannel<'a> {
    /// The chart.
    pub chart: ChannelChart<'a>,
    /// The figures beside it.
    pub figures: Vec<Figure>,
    /// The worst figure, for the table of contents (e.g. `bake error 0.12 deg, 61 fps`).
    pub worst: String,
    /// Whether the channel is over its tolerance or a gate (its contents line is marked).
    pub over: bool,
    /// The time marked on the chart (the worst bake error).
    pub marker: Option<Marker>,
}

/// One file's channels.
#[derive(Clone)]
pub struct ReviewGroup<'a> {
    /// The file's name (a heading; none when empty).
    pub name: String,
    /// Its summary line (none when empty).
    pub summary: String,
    /// Its channels, in the order shown (worst first).
    pub channels: Vec<ReviewChannel<'a>>,
}

/// A whole review page.
#[derive(Clone)]
pub struct ReviewPage<'a> {
    /// The title (the file's name, or the folder's).
    pub title: String,
    /// The options the figures were measured under, `(name, value)`.
    pub options: Vec<(String, String)>,
    /// What each figure means, `(label, meaning)`.
    pub legend: Vec<(String, String)>,
    /// Each chart's size, pixels.
    pub size: (u32, u32),
    /// The files.
    pub groups: Vec<ReviewGroup<'a>>,
    /// The files that could not be drawn, each as its error line (`FILE: where: what
    /// [CODE]`): listed in the header, so the page says what it leaves out.
    pub not_drawn: Vec<String>,
}

/// A value, with the `▲` mark when over.
fn shown(value: &str, over: bool) -> String {
    if over {
        format!("{} \u{25b2}", escape_xml(value))
    } else {
        escape_xml(value)
    }
}

/// The page of `page` (see the module documentation); deterministic, well-formed XML.
pub fn review_page(page: &ReviewPage<'_>) -> String {
    let title = escape_xml(&page.title);
    let count: usize = page.groups.iter().map(|g| g.channels.len()).sum();
    let noun = if count == 1 { "channel" } else { "channels" };
    let mut s = String::with_capacity(4096 + count * 24 * 1024);
    let _ = write!(
        s,
        concat!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n",
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n",
            "<title>{title} — animation review</title>\n<style>\n{css}</style>\n</head>\n",
            "<body>\n<header>\n<h1>{title}</h1>\n<p class=\"count\">{count} {noun}</p>\n",
        ),
        title = title,
        css = CSS,
        count = count,
        noun = noun,
    );
    if !page.options.is_empty() {
        s.push_str("<table class=\"options\">\n");
        for (k, v) in &page.options {
            let _ = writeln!(
                s,
                "<tr><th>{}</th><td>{}</td></tr>",
                escape_xml(k),
                escape_xml(v)
            );
        }
        s.push_str("</table>\n");
    }
    if !page.not_drawn.is_empty() {
        let n = page.not_drawn.len();
        let noun = if n == 1 { "file" } else { "files" };
        let _ = writeln!(
            s,
            "<p class=\"over\">{n} {noun} not drawn (could not be read):</p>\n<ul class=\"not-drawn\">"
        );
        for line in &page.not_drawn {
            let _ = writeln!(s, "<li>{}</li>", escape_xml(line));
        }
        s.push_str("</ul>\n");
    }
    s.push_str("</header>\n");
    // The table of contents: each channel's worst figure, linking to its chart.
    s.push_str("<nav class=\"toc\">\n<table>\n");
    let mut id = 0usize;
    for g in &page.groups {
        if !g.name.is_empty() && page.groups.len() > 1 {
            let _ = writeln!(
                s,
                "<tr class=\"file\"><th colspan=\"2\">{}</th></tr>",
                escape_xml(&g.name)
            );
        }
        for c in &g.channels {
            let class = if c.over { " class=\"over\"" } else { "" };
            let _ = writeln!(
                s,
                "<tr{class}><td><a href=\"#channel-{id}\">{}</a></td><td>{}</td></tr>",
                escape_xml(c.chart.title),
                shown(&c.worst, c.over)
            );
            id += 1;
        }
    }
    s.push_str("</table>\n</nav>\n<main>\n");
    let mut id = 0usize;
    for g in &page.groups {
        if !g.name.is_empty() && page.groups.len() > 1 {
            let _ = writeln!(s, "<h2>{}</h2>", escape_xml(&g.name));
        }
        if !g.summary.is_empty() {
            let _ = writeln!(s, "<p class=\"summary\">{}</p>", escape_xml(&g.summary));
        }
        for c in &g.channels {
            let _ = writeln!(
                s,
                "<section class=\"channel\" id=\"channel-{id}\" title=\"{}\">",
                escape_xml(c.chart.title)
            );
            id += 1;
            s.push_str(&channel_svg_marked(&c.chart, page.size, c.marker.as_ref()));
            s.push_str("<table class=\"metrics\">\n");
            for f in &c.figures {
                let class = if f.over { " class=\"over\"" } else { "" };
                let _ = writeln!(
                    s,
                    "<tr><th>{}</th><td{class}>{}</td></tr>",
                    escape_xml(&f.label),
                    shown(&f.value, f.over)
                );
            }
            s.push_str("</table>\n</section>\n");
        }
    }
    s.push_str("</main>\n");
    if !page.legend.is_empty() {
        s.push_str("<footer>\n<dl>\n");
        for (k, v) in &page.legend {
            let _ = writeln!(s, "<dt>{}</dt><dd>{}</dd>", escape_xml(k), escape_xml(v));
        }
        s.push_str("</dl>\n</footer>\n");
    }
    s.push_str("</body>\n</html>\n");
    s
}

/// One page with a chart for every channel, in the order given (the caller sorts, e.g.
/// worst first), each with its metrics (`(label, value)` pairs, shown as given) beside it;
/// a header with `title` (the file name) and the number of channels; charts at
/// [`HTML_CHART_SIZE`], no options, marks or legend (see [`review_page`] for those).
pub fn review_html(title: &str, charts: &[(ChannelChart<'_>, Vec<(String, String)>)]) -> String {
    let channels = charts
        .iter()
        .map(|(chart, metrics)| ReviewChannel {
            chart: *chart,
            figures: metrics
                .iter()
                .map(|(label, value)| Figure {
                    label: label.clone(),
                    value: value.clone(),
                    over: false,
                })
                .collect(),
            worst: String::new(),
            over: false,
            marker: None,
        })
        .collect();
    review_page(&ReviewPage {
        title: title.to_string(),
        options: Vec::new(),
        legend: Vec::new(),
        size: HTML_CHART_SIZE,
        not_drawn: Vec::new(),
        groups: vec![ReviewGroup {
            name: String::new(),
            summary: String::new(),
            channels,
        }],
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_curves::*;
    use super::*;
    use crate::track::{TargetPath, Track};

    /// Parse as XML; `<!DOCTYPE html>` is a DTD to roxmltree, so allow that.
    fn parse(html: &str) -> roxmltree::Document<'_> {
        let opts = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..roxmltree::ParsingOptions::default()
        };
        roxmltree::Document::parse_with_options(html, opts).unwrap_or_else(|e| panic!("{e}"))
    }

    struct Owned {
        track: Track,
        source: Polyline,
        smooth: Eased,
        times: Vec<f64>,
        values: Vec<f32>,
    }

    fn owned(track: Track) -> Owned {
        let source = Polyline::of(&track);
        let smooth = Eased(Polyline::of(&track));
        let (times, values) = bake(&smooth, 30.0);
        Owned {
            track,
            source,
            smooth,
            times,
            values,
        }
    }

    fn page(title: &str) -> String {
        let parts = [owned(spin()), owned(translation()), owned(weights())];
        let names = [
            "walk / Hips / rotation",
            "walk / Hips / translation",
            "face / <weights>",
        ];
        let charts: Vec<(ChannelChart<'_>, Vec<(String, String)>)> = parts
            .iter()
            .zip(names)
            .enumerate()
            .map(|(i, (o, name))| {
                (
                    ChannelChart {
                        title: name,
                        track: &o.track,
                        smooth: &o.smooth,
                        source: &o.source,
                        baked_times: &o.times,
                        baked_values: &o.values,
                    },
                    vec![
                        ("max error".to_string(), format!("{:.3}°", i as f64 * 0.25)),
                        ("samples".to_string(), o.times.len().to_string()),
                        ("note".to_string(), "a & b < c".to_string()),
                    ],
                )
            })
            .collect();
        review_html(title, &charts)
    }

    #[test]
    fn page_parses_and_has_one_svg_per_channel() {
        let html = page("walk & run.glb");
        let doc = parse(&html);
        let svg_ns = "http://www.w3.org/2000/svg";
        let svgs: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name((svg_ns, "svg")))
            .collect();
        assert_eq!(svgs.len(), 3);
        // In the order given, each with its metrics beside it.
        let sections: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("section"))
            .collect();
        assert_eq!(sections.len(), 3);
        assert_eq!(sections[2].attribute("title"), Some("face / <weights>"));
        for s in &sections {
            let rows = s.descendants().filter(|n| n.has_tag_name("tr")).count();
            assert_eq!(rows, 3);
            assert_eq!(
                s.descendants()
                    .filter(|n| n.has_tag_name((svg_ns, "svg")))
                    .count(),
                1
            );
        }
        let h1 = doc
            .descendants()
            .find(|n| n.has_tag_name("h1"))
            .and_then(|n| n.text());
        assert_eq!(h1, Some("walk & run.glb"));
        let count = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("count"))
            .and_then(|n| n.text());
        assert_eq!(count, Some("3 channels"));
        let td = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("td")
                    && n.ancestors()
                        .any(|a| a.attribute("class") == Some("metrics"))
            })
            .filter_map(|n| n.text())
            .nth(2);
        assert_eq!(td, Some("a & b < c"));
    }

    #[test]
    fn page_needs_no_network() {
        let html = page("x.gltf");
        let without_ns = html.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
        assert!(!without_ns.contains("http://"));
        assert!(!without_ns.contains("https://"));
        assert!(!without_ns.contains("<script"));
        assert!(!without_ns.contains("<img"));
        assert!(!without_ns.contains("@import"));
        assert!(!without_ns.contains("url("));
        assert!(!without_ns.contains("<link"));
    }

    /// With `GLTF_RESAMPLE_PLOT_DUMP=DIR`, write the test page and charts there to look at.
    #[test]
    fn dump_for_eyes() {
        let Some(dir) = std::env::var_os("GLTF_RESAMPLE_PLOT_DUMP") else {
            return;
        };
        let dir = std::path::PathBuf::from(dir);
        let write = |name: &str, text: &str| {
            std::fs::write(dir.join(name), text).unwrap_or_else(|e| panic!("{name}: {e}"));
        };
        write("review.html", &page("walk.glb"));
        let one_key = track(TargetPath::Scale, 3, vec![0.4], vec![1.0, 1.0, 2.0]);
        for (name, track) in [
            ("rotation", spin()),
            ("translation", translation()),
            ("weights", weights()),
            ("one-key", one_key),
        ] {
            let o = owned(track);
            let chart = ChannelChart {
                title: name,
                track: &o.track,
                smooth: &o.smooth,
                source: &o.source,
                baked_times: &o.times,
                baked_values: &o.values,
            };
            write(
                &format!("{name}.svg"),
                &crate::plot::channel_svg(&chart, (800, 300)),
            );
        }
    }

    #[test]
    fn empty_page_and_determinism() {
        let html = review_html("none.glb", &[]);
        let doc = parse(&html);
        assert_eq!(
            doc.descendants()
                .find(|n| n.attribute("class") == Some("count"))
                .and_then(|n| n.text()),
            Some("0 channels")
        );
        assert_eq!(page("a.glb"), page("a.glb"));
    }
}
