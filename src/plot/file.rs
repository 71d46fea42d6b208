//! Files' channels as pictures: loads each asset, measures its channels (for the order and
//! the figures), builds the three curves of each, and renders one SVG or the review page
//! (of one file or many: [`plot_files`], which draws the files it can read and reports the
//! others).

use std::path::{Path, PathBuf};

use super::html::{review_page, Figure, ReviewChannel, ReviewGroup, ReviewPage, HTML_CHART_SIZE};
use super::svg::Marker;
use super::{channel_svg, ChannelChart};
use crate::error::{Code, Error, Result};
use crate::grid::{grid, snap_to_keys};
use crate::inspect::report::cells::{shown, COLUMNS};
use crate::inspect::report::legend::LEGEND;
use crate::inspect::report::{self, labelled_row};
use crate::inspect::{
    animation_fps, animation_range, inspect_set, ChannelReport, FileInspection, Filter,
    InspectOptions,
};
use crate::io::animation::read_animations;
use crate::io::source::read_asset;
use crate::options::{Fps, LinearMode, SplineOptions};
use crate::spline::{curve, written_curve, Curve};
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
/// review page at [`HTML_CHART_SIZE`], measured with [`InspectOptions::default`]) and set
/// what differs.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PlotOptions {
    /// The curve and the metric rows, as `inspect` measures them.
    pub inspect: InspectOptions,
    /// Which channels are drawn.
    pub filter: Filter,
    /// One SVG or the HTML page.
    pub kind: PlotKind,
    /// The size of each chart on the HTML page, pixels.
    pub size: (u32, u32),
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            inspect: InspectOptions::default(),
            filter: Filter::default(),
            kind: PlotKind::default(),
            size: HTML_CHART_SIZE,
        }
    }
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

    /// These options with [`PlotOptions::size`] set.
    pub fn with_size(mut self, size: (u32, u32)) -> Self {
        self.size = size;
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

/// Where a track is in an [`AnimationSet`]: animation and track positions.
type TrackAt = (usize, usize);

/// Where `r`'s track is in `set`, its animation's range, and its grid's [`RateKeys`] under
/// `fps`.
fn find_track(
    set: &AnimationSet,
    r: &ChannelReport,
    fps: Fps,
) -> Option<(TrackAt, (f64, f64), RateKeys)> {
    let (a, anim) = set
        .animations
        .iter()
        .enumerate()
        .find(|(_, a)| a.index == r.animation)?;
    let t = anim.tracks.iter().position(|t| t.sampler == r.sampler)?;
    let (rate, _, keys) = animation_fps(anim, fps);
    Some(((a, t), animation_range(anim), (rate.fps, keys)))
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
    // The curve the bake writes (a pointer property held in its range), and its samples.
    let (smooth, _) = written_curve(track, &opts.spline)?;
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

/// One file loaded, measured and drawn: the charts borrow from it.
struct Loaded {
    path: PathBuf,
    set: AnimationSet,
    inspection: FileInspection,
    /// Per row of `inspection.channels`: what is drawn, and where its track is in `set`.
    drawn: Vec<(Drawn, TrackAt)>,
}

fn load(path: &Path, opts: &InspectOptions, filter: &Filter) -> Result<Loaded> {
    let run = || -> Result<Loaded> {
        let asset = read_asset(path)?;
        let (set, warnings) = read_animations(&asset)?;
        let inspection = inspect_set(path, &asset.json, &set, warnings, opts, filter);
        let mut drawn = Vec::with_capacity(inspection.channels.len());
        for r in &inspection.channels {
            let (at, range, fps) = find_track(&set, r, opts.fps).ok_or_else(|| {
                Error::new(
                    Code::Internal,
                    format!("animations[{}].samplers[{}]", r.animation, r.sampler),
                    "channel not found",
                )
            })?;
            let track = set
                .animations
                .get(at.0)
                .and_then(|a| a.tracks.get(at.1))
                .ok_or_else(|| Error::new(Code::Internal, "", "track not found"))?;
            drawn.push((draw(track, range, fps, r, opts)?, at));
        }
        Ok(Loaded {
            path: path.to_path_buf(),
            set,
            inspection,
            drawn,
        })
    };
    run().map_err(|e| e.in_file(path))
}

impl Loaded {
    /// The charts, aligned with `inspection.channels`.
    fn charts(&self) -> Vec<ChannelChart<'_>> {
        self.drawn
            .iter()
            .filter_map(|(d, (a, t))| {
                let track = self.set.animations.get(*a)?.tracks.get(*t)?;
                Some(ChannelChart {
                    title: &d.title,
                    track,
                    smooth: d.smooth.as_ref(),
                    source: d.source.as_ref(),
                    baked_times: &d.times,
                    baked_values: &d.values,
                })
            })
            .collect()
    }

    fn file_name(&self) -> String {
        self.path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    }
}

fn no_channel(filter: &Filter) -> Error {
    Error::usage(
        Code::NoChannelMatches,
        match &filter.channel {
            Some(sel) => format!("no channel matches --channel {sel}"),
            None => "the file has no animation channel to draw".to_string(),
        },
    )
}

/// The column a gate is about.
fn gate_column(gate: &str) -> &'static str {
    match gate {
        "bake-error" => "BAKE ERR u",
        "overshoot" => "OVERSHOOT u",
        "kink" => "KINK u/s",
        "seam" => "SEAM u",
        _ => "",
    }
}

/// A channel on the review page: its figures (those over the tolerance or a gate marked),
/// its worst figure for the contents, and the time of its worst bake error.
fn review_channel<'a>(
    chart: ChannelChart<'a>,
    r: &ChannelReport,
    seams: bool,
) -> ReviewChannel<'a> {
    let over_tol = r.over_tolerance();
    let figures = labelled_row(r, seams)
        .into_iter()
        .map(|(label, value)| {
            let over = (over_tol && (label == "BAKE ERR u" || label == "MIN FPS"))
                || r.exceeded.iter().any(|g| gate_column(g) == label);
            Figure { label, value, over }
        })
        .collect();
    let (worst, marker) = match &r.metrics.bake {
        Some(b) => (
            format!(
                "bake error {} at {} fps, needs {}",
                report::error_text(b.max_error, r.kind),
                report::num(b.fps),
                report::fps_needed(r)
            ),
            Some(Marker {
                time: b.at_time,
                label: format!(
                    "worst bake error {} at {} s",
                    report::error_text(b.max_error, r.kind),
                    report::num(b.at_time)
                ),
            }),
        ),
        None => (format!("not baked ({})", r.interpolation.as_gltf()), None),
    };
    ReviewChannel {
        chart,
        figures,
        worst,
        over: over_tol || !r.exceeded.is_empty(),
        marker,
    }
}

/// The review page of several files ([`plot_files`]) and the errors of those it could not
/// read.
#[derive(Debug)]
pub struct Review {
    /// The page of the files that could be read, listing the others in its header; `None`
    /// when there is nothing to draw (`errors` says why).
    pub page: Option<String>,
    /// One error per file that could not be read, in the order of the paths (a batch
    /// reports each and draws the rest, as `bake` and `inspect` do), then, when no file
    /// has a channel that passes the filter, that.
    pub errors: Vec<Error>,
}

/// The review page of `paths` (files, each with its channels that pass `options.filter`,
/// worst first), with the files that could not be read left out, named on the page and
/// returned as errors ([`Review`]).
pub fn plot_files(paths: &[PathBuf], options: &PlotOptions) -> Review {
    let (opts, filter) = (&options.inspect, &options.filter);
    let mut loaded: Vec<Loaded> = Vec::with_capacity(paths.len());
    let mut errors = Vec::new();
    for p in paths {
        match load(p, opts, filter) {
            Ok(l) => loaded.push(l),
            Err(e) => errors.push(e),
        }
    }
    if loaded.is_empty() && !errors.is_empty() {
        return Review { page: None, errors };
    }
    match page_of(&loaded, paths, &errors, options) {
        Ok(page) => Review {
            page: Some(page),
            errors,
        },
        Err(e) => {
            errors.push(e);
            Review { page: None, errors }
        }
    }
}

/// The page of the `loaded` files (found among `paths`), naming the files of `errors` as not
/// drawn; an error when none of them has a channel to draw.
fn page_of(
    loaded: &[Loaded],
    paths: &[PathBuf],
    errors: &[Error],
    options: &PlotOptions,
) -> Result<String> {
    let (opts, filter) = (&options.inspect, &options.filter);
    if loaded.iter().all(|l| l.inspection.channels.is_empty()) {
        let e = no_channel(filter);
        return Err(match paths {
            [one] => e.in_file(one),
            _ => e,
        });
    }
    let groups: Vec<ReviewGroup<'_>> = loaded
        .iter()
        .filter(|l| !l.inspection.channels.is_empty())
        .map(|l| {
            let seams = report::show_seams(&l.inspection, opts);
            ReviewGroup {
                name: l.path.display().to_string(),
                // One finding a line, as the terminal shows them.
                summary: std::iter::once(report::worst_line(&l.inspection))
                    .chain(report::verdict_lines(&l.inspection.channels, opts))
                    .collect::<Vec<_>>()
                    .join("\n"),
                channels: l
                    .charts()
                    .into_iter()
                    .zip(&l.inspection.channels)
                    .map(|(c, r)| review_channel(c, r, seams))
                    .collect(),
            }
        })
        .collect();
    let title = match loaded {
        [one] => one.file_name(),
        many => format!("{} files", many.len()),
    };
    let seams = loaded
        .iter()
        .any(|l| report::show_seams(&l.inspection, opts));
    let legend = shown(seams, false)
        .into_iter()
        .skip(3)
        .filter_map(|c| {
            let h = COLUMNS.get(c)?.header;
            let (_, meaning) = LEGEND.iter().find(|(k, _)| *k == h)?;
            Some((h.to_string(), meaning.to_string()))
        })
        .collect();
    Ok(review_page(&ReviewPage {
        title,
        options: report::options_shown(opts),
        legend,
        size: options.size,
        groups,
        not_drawn: errors.iter().map(|e| e.to_string()).collect(),
    }))
}

/// Render `path`'s channels that pass `options.filter` as `options.kind`.
pub fn plot_file(path: &Path, options: &PlotOptions) -> Result<String> {
    match options.kind {
        PlotKind::Html => {
            let review = plot_files(&[path.to_path_buf()], options);
            match (review.page, review.errors.into_iter().next()) {
                (_, Some(e)) => Err(e),
                (Some(page), None) => Ok(page),
                (None, None) => Err(no_channel(&options.filter).in_file(path)),
            }
        }
        PlotKind::Svg(w, h) => {
            let l = load(path, &options.inspect, &options.filter)?;
            let charts = l.charts();
            match charts.as_slice() {
                [] => Err(no_channel(&options.filter).in_file(path)),
                [one] => Ok(channel_svg(one, (w, h))),
                many => {
                    let names: Vec<&str> = many.iter().take(8).map(|c| c.title).collect();
                    Err(Error::usage(Code::ChannelAmbiguous, format!(
                        "--channel matches {} channels ({}{}); an SVG shows one: narrow it (NODE/PATH), or use --html",
                        many.len(),
                        names.join(", "),
                        if many.len() > 8 { ", ..." } else { "" }
                    )).in_file(path))
                }
            }
        }
    }
}
