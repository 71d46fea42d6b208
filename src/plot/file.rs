//! A file's channels as pictures: loads the asset, measures its channels (for the order and
//! the metric rows), builds the three curves of each, and renders one SVG or the review page.

use std::path::Path;

use super::{channel_svg, review_html, ChannelChart};
use crate::error::{Code, Error, Result};
use crate::grid::{grid, snap_to_keys};
use crate::inspect::report::labelled_row;
use crate::inspect::{
    animation_fps, animation_range, inspect_set, ChannelReport, Filter, InspectOptions,
};
use crate::io::animation::read_animations;
use crate::io::source::read_asset;
use crate::options::{Fps, LinearMode, SplineOptions};
use crate::spline::{curve, Curve};
use crate::track::{AnimationSet, Track};

/// What to draw.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum PlotKind {
    /// One channel as a standalone SVG of this size (the filter must match exactly one).
    Svg(u32, u32),
    /// Every channel that passes the filter on one HTML page, worst first.
    #[default]
    Html,
}

/// What [`plot_file`] draws and how it measures it.
///
/// `#[non_exhaustive]`: start from [`PlotOptions::default`] (every channel on the HTML
/// review page, measured with [`InspectOptions::default`]) and set what differs.
#[derive(Debug, Clone, Default, PartialEq)]
#[non_exhaustive]
pub struct PlotOptions {
    /// The curve and the metric rows, as `inspect` measures them.
    pub inspect: InspectOptions,
    /// Which channels are drawn.
    pub filter: Filter,
    /// One SVG or the HTML page.
    pub kind: PlotKind,
}

impl PlotOptions {
    /// These options with [`PlotOptions::inspect`] set.
    pub fn with_inspect(mut self, inspect: InspectOptions) -> Self {
        self.inspect = inspect;
        self
    }

    /// These options with [`PlotOptions::filter`] set.
    pub fn with_filter(mut self, filter: Filter) -> Self {
        self.filter = filter;
        self
    }

    /// These options with [`PlotOptions::kind`] set.
    pub fn with_kind(mut self, kind: PlotKind) -> Self {
        self.kind = kind;
        self
    }
}

/// Everything drawn for one channel, owned.
struct Drawn {
    title: String,
    smooth: Box<dyn Curve>,
    source: Box<dyn Curve>,
    times: Vec<f64>,
    values: Vec<f32>,
}

/// An animation's grid rate and the key times its grid takes (as `bake` builds it).
type RateKeys = (f64, Vec<f64>);

/// The track of row `r`, its animation's range, and its grid's [`RateKeys`] under `fps`.
fn find_track<'a>(
    set: &'a AnimationSet,
    r: &ChannelReport,
    fps: Fps,
) -> Option<(&'a Track, (f64, f64), RateKeys)> {
    let anim = set.animations.iter().find(|a| a.index == r.animation)?;
    let t = anim.tracks.iter().find(|t| t.sampler == r.sampler)?;
    let (rate, _, keys) = animation_fps(anim, fps);
    Some((t, animation_range(anim), (rate.fps, keys)))
}

/// The title of a channel: `animation / target / path`.
pub fn channel_title(r: &ChannelReport) -> String {
    if r.pointer.is_some() {
        format!("{} / {}", r.animation_label(), r.target_label())
    } else {
        format!(
            "{} / {} / {}",
            r.animation_label(),
            r.target_label(),
            r.path
        )
    }
}

fn draw(
    track: &Track,
    range: (f64, f64),
    (fps, keys): RateKeys,
    r: &ChannelReport,
    opts: &InspectOptions,
) -> Result<Drawn> {
    let (smooth, _) = curve(track, &opts.spline)?;
    // As an engine plays the source: LINEAR as straight segments, the rest as stored.
    let keep = SplineOptions {
        linear: LinearMode::Keep,
        ..opts.spline
    };
    let (source, _) = curve(track, &keep)?;
    let (times, values) = if r.baked {
        let mut g = grid(range.0, range.1, fps)?;
        snap_to_keys(&mut g, range.0, &keys);
        let mut v = vec![0f32; g.eval.len() * smooth.width()];
        smooth.sample_grid(&g.eval, &mut v);
        (g.eval, v)
    } else {
        // Carried through: what is written is the keys themselves.
        let v: Vec<f32> = (0..track.len())
            .flat_map(|i| track.key(i).iter().map(|x| *x as f32))
            .collect();
        (track.times.clone(), v)
    };
    Ok(Drawn {
        title: channel_title(r),
        smooth,
        source,
        times,
        values,
    })
}

/// Render `path`'s channels that pass `options.filter` as `options.kind`.
pub fn plot_file(path: &Path, options: &PlotOptions) -> Result<String> {
    let (opts, filter, kind) = (&options.inspect, &options.filter, options.kind);
    let run = || -> Result<String> {
        let asset = read_asset(path)?;
        let (set, warnings) = read_animations(&asset)?;
        let inspection = inspect_set(path, &asset.json, &set, warnings, opts, filter);
        let rows = &inspection.channels;
        if rows.is_empty() {
            return Err(Error::usage(
                Code::NoChannelMatches,
                match &filter.channel {
                    Some(sel) => format!("no channel matches --channel {sel}"),
                    None => "the file has no animation channel to draw".to_string(),
                },
            ));
        }
        let mut drawn = Vec::with_capacity(rows.len());
        for r in rows {
            let (track, range, fps) = find_track(&set, r, opts.fps).ok_or_else(|| {
                Error::new(
                    Code::Internal,
                    format!("animations[{}].samplers[{}]", r.animation, r.sampler),
                    "channel not found",
                )
            })?;
            drawn.push((draw(track, range, fps, r, opts)?, track, r));
        }
        fn chart<'a>(d: &'a (Drawn, &'a Track, &'a ChannelReport)) -> ChannelChart<'a> {
            ChannelChart {
                title: &d.0.title,
                track: d.1,
                smooth: d.0.smooth.as_ref(),
                source: d.0.source.as_ref(),
                baked_times: &d.0.times,
                baked_values: &d.0.values,
            }
        }
        match kind {
            PlotKind::Svg(w, h) => {
                if let [one] = drawn.as_slice() {
                    Ok(channel_svg(&chart(one), (w, h)))
                } else {
                    let names: Vec<String> =
                        drawn.iter().take(8).map(|d| d.0.title.clone()).collect();
                    Err(Error::usage(Code::ChannelAmbiguous, format!(
                        "--channel matches {} channels ({}{}); an SVG shows one: narrow it (NODE/PATH), or use --html",
                        drawn.len(),
                        names.join(", "),
                        if drawn.len() > 8 { ", ..." } else { "" }
                    )))
                }
            }
            PlotKind::Html => {
                let charts: Vec<(ChannelChart<'_>, Vec<(String, String)>)> = drawn
                    .iter()
                    .map(|d| (chart(d), labelled_row(d.2)))
                    .collect();
                let title = path
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                Ok(review_html(&title, &charts))
            }
        }
    };
    run().map_err(|e| e.in_file(path))
}
