//! `inspect`: how smooth each channel is, and what a bake does to it.
//!
//! [`inspect_file`] reads an asset and measures every channel ([`metrics`], and its loop
//! [`seam`]); [`select`] applies the `--animation` / `--channel` filters; [`clip`] sums
//! each animation up; [`report`] renders the table, CSV, Markdown and JSON and checks the
//! CI thresholds.

// The closed forms behind the metrics: internal.
pub mod angle;
pub mod chebyshev;
pub mod clip;
#[doc(hidden)]
pub mod cubic;
pub mod curves;
pub mod metrics;
pub mod report;
pub mod seam;
pub mod written;

use std::path::Path;

use rayon::prelude::*;
use serde_json::Value;

use crate::error::{Result, Warning};
use crate::grid::{animation_rate, source_rate, GridRate, SourceRate};
use crate::io::animation::read_animations;
use crate::io::source::{read_asset, Asset};
use crate::options::{BakeOptions, Fps, SplineOptions};
use crate::track::is_baked;
use crate::track::{Animation, AnimationSet, Interpolation, TargetPath, Track};
use clip::{clip_reports, ClipReport};
use curves::Curves;
use metrics::{measure_with, ChannelMetrics, Kind, MetricOptions};
use seam::Seam;

/// A value per [`Kind`] (thresholds and tolerances): `None` means "not set".
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PerKind {
    /// Translation (scene units).
    pub translation: Option<f64>,
    /// Rotation (degrees).
    pub rotation: Option<f64>,
    /// Scale (relative for bake error; units otherwise).
    pub scale: Option<f64>,
    /// Morph weights.
    pub weights: Option<f64>,
    /// Other float targets.
    pub other: Option<f64>,
}

impl PerKind {
    /// The same value for every kind.
    pub fn all(v: f64) -> Self {
        PerKind {
            translation: Some(v),
            rotation: Some(v),
            scale: Some(v),
            weights: Some(v),
            other: Some(v),
        }
    }

    /// The value for `kind`.
    pub fn get(&self, kind: Kind) -> Option<f64> {
        match kind {
            Kind::Translation => self.translation,
            Kind::Rotation => self.rotation,
            Kind::Scale => self.scale,
            Kind::Weights => self.weights,
            Kind::Other => self.other,
        }
    }

    fn slot(&mut self, kind: Kind) -> &mut Option<f64> {
        match kind {
            Kind::Translation => &mut self.translation,
            Kind::Rotation => &mut self.rotation,
            Kind::Scale => &mut self.scale,
            Kind::Weights => &mut self.weights,
            Kind::Other => &mut self.other,
        }
    }

    /// Parse `VALUE` (every kind) or `KIND=VALUE[,KIND=VALUE...]`, applied over `self`.
    /// Kinds: translation, rotation, scale, weights, other.
    pub fn parse_over(mut self, text: &str) -> std::result::Result<Self, String> {
        for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (kind, value) = match part.split_once('=') {
                Some((k, v)) => (Some(k.trim()), v.trim()),
                None => (None, part),
            };
            let v: f64 = value
                .parse()
                .map_err(|_| format!("`{value}` is not a number"))?;
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("`{value}` must be a finite number >= 0"));
            }
            match kind {
                None => {
                    for k in Kind::ALL {
                        *self.slot(k) = Some(v);
                    }
                }
                Some(name) => {
                    let k = Kind::ALL
                        .into_iter()
                        .find(|k| k.name() == name)
                        .ok_or_else(|| {
                            format!(
                                "unknown kind `{name}` (translation, rotation, scale, weights, other)"
                            )
                        })?;
                    *self.slot(k) = Some(v);
                }
            }
        }
        Ok(self)
    }

    /// The default tolerances of the lowest-fps search: 1 mm-scale (0.001) for translation,
    /// scale (relative) and weights, 0.1° for rotation.
    pub fn default_tolerance() -> Self {
        PerKind {
            translation: Some(1e-3),
            rotation: Some(0.1),
            scale: Some(1e-3),
            weights: Some(1e-3),
            other: Some(1e-3),
        }
    }
}

/// The CI gates: a channel exceeding any of them makes `inspect` exit 1.
///
/// `#[non_exhaustive]`: start from [`Gates::default`] (no gate) and set the ones wanted.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub struct Gates {
    /// `--max-bake-error`.
    pub bake_error: PerKind,
    /// `--max-overshoot`.
    pub overshoot: PerKind,
    /// `--max-kink`.
    pub kink: PerKind,
    /// `--max-seam`: the value jump across a loop's wrap.
    pub seam: PerKind,
}

impl Gates {
    /// Whether any gate is set.
    pub fn any(&self) -> bool {
        [self.bake_error, self.overshoot, self.kink, self.seam]
            .iter()
            .any(|p| Kind::ALL.iter().any(|k| p.get(*k).is_some()))
    }
}

/// Options of `inspect` (and of `plot`, which measures the same way).
///
/// `#[non_exhaustive]`: start from [`InspectOptions::default`] (the bake's default curve at
/// 30 fps, the default tolerances, no gates) and set what differs.
// `kept_samples` and `baked_bytes` compare by address: two options are equal when they name the same function.
#[allow(unpredictable_function_pointer_comparisons)]
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct InspectOptions {
    /// The curve the bake would build.
    pub spline: SplineOptions,
    /// The fps of the bake error: a rate, or with [`Fps::Source`] each animation's own
    /// (as `bake --fps source` picks it).
    pub fps: Fps,
    /// Tolerances of the lowest-fps search.
    pub tolerance: PerKind,
    /// The CI thresholds.
    pub gates: Gates,
    /// How many samples a `--reduce` bake would keep of a track (the `REDUCE` column and
    /// `bake.reduce_kept`); `None`: not measured. The CLI sets
    /// [`crate::reduce::kept_for_inspect`].
    pub kept_samples: Option<KeptSamplesFn>,
    /// The animation bytes of each animation after a bake (the animation rows' `BAKED
    /// BYTES`, `bytes_out`); `None`: not shown. The CLI sets
    /// [`crate::process::baked_animation_bytes`].
    pub baked_bytes: Option<BakedBytesFn>,
}

/// The animation bytes each animation of an asset would have after a bake with the options,
/// in document order; an error is one the bake itself would give.
pub type BakedBytesFn = fn(&Asset, &BakeOptions) -> Result<Vec<u64>>;

/// How many samples a `--reduce` bake would keep of `track` under the curve options, the
/// tolerances, at a grid rate, over the animation's time range.
pub type KeptSamplesFn = fn(&Track, &SplineOptions, &PerKind, f64, (f64, f64)) -> Option<usize>;

impl InspectOptions {
    /// With the samples a `--reduce` bake would keep measured by `f`.
    pub fn with_kept_samples(mut self, f: KeptSamplesFn) -> Self {
        self.kept_samples = Some(f);
        self
    }

    /// With each animation's bytes after a bake worked out by `f`.
    pub fn with_baked_bytes(mut self, f: BakedBytesFn) -> Self {
        self.baked_bytes = Some(f);
        self
    }
}

impl Default for InspectOptions {
    fn default() -> Self {
        InspectOptions {
            spline: SplineOptions::default(),
            fps: Fps::default(),
            tolerance: PerKind::default_tolerance(),
            gates: Gates::default(),
            kept_samples: None,
            baked_bytes: None,
        }
    }
}

/// One channel's row.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelReport {
    /// Animation index.
    pub animation: usize,
    /// Animation name.
    pub animation_name: Option<String>,
    /// Index of the (first) channel using the sampler.
    pub channel: usize,
    /// Sampler index.
    pub sampler: usize,
    /// Target node.
    pub node: Option<usize>,
    /// Target node's name.
    pub node_name: Option<String>,
    /// KHR_animation_pointer target.
    pub pointer: Option<String>,
    /// `translation`, `rotation`, `scale`, `weights`, `pointer`.
    pub path: String,
    /// The kind (units).
    pub kind: Kind,
    /// Source interpolation.
    pub interpolation: Interpolation,
    /// Whether `bake` replaces this sampler (false: carried through).
    pub baked: bool,
    /// The measurements.
    pub metrics: ChannelMetrics,
    /// Rotations: the largest angle between a key and the first key (degrees).
    pub angle_from_first: Option<f64>,
    /// The loop seam: the jumps across the wrap from the animation's end to its start
    /// (`None` with fewer than two keys).
    pub seam: Option<Seam>,
    /// The gates this channel exceeds (`bake-error`, `overshoot`, `kink`, `seam`).
    pub exceeded: Vec<&'static str>,
}

impl ChannelReport {
    /// `animation` shown as its name, or its index.
    pub fn animation_label(&self) -> String {
        self.animation_name
            .clone()
            .unwrap_or_else(|| self.animation.to_string())
    }

    /// The target shown as the node's name (or index), or the pointer.
    pub fn target_label(&self) -> String {
        match (&self.pointer, &self.node_name, self.node) {
            (Some(p), _, _) => p.clone(),
            (None, Some(n), _) => n.clone(),
            (None, None, Some(i)) => format!("node {i}"),
            _ => "?".into(),
        }
    }

    /// Whether the bake at `--fps` strays beyond the channel's tolerance (its lowest fps
    /// is above `--fps`): checked with or without gates.
    pub fn over_tolerance(&self) -> bool {
        self.metrics
            .bake
            .as_ref()
            .is_some_and(|b| b.max_error > b.tolerance)
    }

    /// How bad the channel is, for sorting worst first: exceeded gates first, then the
    /// bake error relative to its tolerance.
    pub fn severity(&self) -> f64 {
        let bake = self
            .metrics
            .bake
            .as_ref()
            .map(|b| {
                if b.tolerance > 0.0 {
                    b.max_error / b.tolerance
                } else {
                    b.max_error
                }
            })
            .unwrap_or(0.0);
        self.exceeded.len() as f64 * 1e12 + bake
    }
}

/// One file's inspection.
#[derive(Debug, Clone, PartialEq)]
pub struct FileInspection {
    /// The file.
    pub file: std::path::PathBuf,
    /// Channel rows, worst first.
    pub channels: Vec<ChannelReport>,
    /// Warnings from reading.
    pub warnings: Vec<Warning>,
    /// Animations in the file.
    pub animations: usize,
    /// One row per animation with a channel shown, in document order.
    pub clips: Vec<ClipReport>,
    /// `(animation index, its keys' own rate)` of every animation with a baked channel, in
    /// document order: the rate `--fps source` bakes it at, `None` where its keys lie on no
    /// regular grid (or at one time only).
    pub key_rates: Vec<(usize, Option<f64>)>,
}

/// Which channels to show.
///
/// `#[non_exhaustive]`: start from [`Filter::default`] (every channel) and set what differs.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct Filter {
    /// `--animation NAME|INDEX`.
    pub animation: Option<String>,
    /// `--channel SEL`: a node name or index, a path, `NODE/PATH`, or a pointer substring.
    pub channel: Option<String>,
}

impl Filter {
    /// This filter with [`Filter::animation`] set.
    pub fn with_animation(mut self, animation: Option<String>) -> Self {
        self.animation = animation;
        self
    }

    /// This filter with [`Filter::channel`] set.
    pub fn with_channel(mut self, channel: Option<String>) -> Self {
        self.channel = channel;
        self
    }

    /// Whether `r` passes.
    pub fn matches(&self, r: &ChannelReport) -> bool {
        if let Some(a) = &self.animation {
            let by_index = a.parse::<usize>().ok() == Some(r.animation);
            if !by_index && r.animation_name.as_deref() != Some(a.as_str()) {
                return false;
            }
        }
        match &self.channel {
            None => true,
            Some(sel) => select(sel, r),
        }
    }
}

/// `--channel` matching: `NODE/PATH` (node name or index, then the path), a path alone, a
/// node name or index alone, or a substring of a pointer.
pub fn select(sel: &str, r: &ChannelReport) -> bool {
    let node_is = |s: &str| {
        r.node_name.as_deref() == Some(s)
            || s.parse::<usize>().ok().is_some_and(|i| r.node == Some(i))
    };
    if let Some(p) = &r.pointer {
        if p.contains(sel) {
            return true;
        }
    }
    if let Some((node, path)) = sel.rsplit_once('/') {
        if !node.is_empty() && path == r.path && node_is(node) {
            return true;
        }
    }
    sel == r.path || node_is(sel)
}

fn node_name(json: &Value, node: Option<usize>) -> Option<String> {
    let n = node?;
    json.get("nodes")?
        .get(n)?
        .get("name")?
        .as_str()
        .map(str::to_string)
}

fn check_gates(
    kind: Kind,
    m: &ChannelMetrics,
    seam: Option<&Seam>,
    g: &Gates,
) -> Vec<&'static str> {
    let mut out = Vec::new();
    if let (Some(t), Some(b)) = (g.bake_error.get(kind), &m.bake) {
        if b.max_error > t {
            out.push("bake-error");
        }
    }
    if let (Some(t), Some(o)) = (
        g.overshoot.get(kind),
        m.smooth.as_ref().and_then(|s| s.overshoot),
    ) {
        if o > t {
            out.push("overshoot");
        }
    }
    if let (Some(t), Some(k)) = (g.kink.get(kind), m.source.max_kink) {
        if k > t {
            out.push("kink");
        }
    }
    if let (Some(t), Some(s)) = (g.seam.get(kind), seam) {
        if s.value_jump > t {
            out.push("seam");
        }
    }
    out
}

/// Read `path` and measure every channel that passes `filter`, in parallel on the current
/// rayon pool; rows sorted worst first (ties in document order). Each animation row also
/// gets its bytes after a bake with these options ([`ClipReport::bytes_out`]).
pub fn inspect_file(path: &Path, opts: &InspectOptions, filter: &Filter) -> Result<FileInspection> {
    let run = || -> Result<FileInspection> {
        let asset = read_asset(path)?;
        let (set, mut warnings) = read_animations(&asset)?;
        let mut all = asset.warnings.clone();
        all.append(&mut warnings);
        let bake = BakeOptions::default()
            .with_spline(opts.spline)
            .with_fps_mode(opts.fps);
        let (mut f, after) = rayon::join(
            || inspect_set(path, &asset.json, &set, all, opts, filter),
            || opts.baked_bytes.map(|f| f(&asset, &bake)),
        );
        // A bake that would fail leaves the figures unknown: the bake reports its error.
        if let Some(Ok(after)) = after {
            for c in &mut f.clips {
                c.bytes_out = after.get(c.animation).copied();
            }
        }
        Ok(f)
    };
    run().map_err(|e| e.in_file(path))
}

/// The earliest and latest key time over an animation's tracks (its grid's `T0..T1`).
pub fn animation_range(anim: &Animation) -> (f64, f64) {
    let t0 = anim
        .tracks
        .iter()
        .filter_map(|t| t.times.first())
        .fold(f64::INFINITY, |a, b| a.min(*b));
    let t1 = anim
        .tracks
        .iter()
        .filter_map(|t| t.times.last())
        .fold(f64::NEG_INFINITY, |a, b| a.max(*b));
    (t0, t1)
}

/// The key times `--fps source` puts on `anim`'s grid: its baked tracks', a track sharing the
/// previous one's times (the same sampler input) not repeated.
fn baked_key_times(anim: &Animation) -> Vec<f64> {
    let mut times = Vec::new();
    let mut last: Option<&[f64]> = None;
    for t in anim.tracks.iter().filter(|t| is_baked(t)) {
        // Channels of one node often share their sampler input: its times once are enough
        // (the rate depends on the set of times, not on how often each occurs).
        if last != Some(&t.times[..]) {
            times.extend_from_slice(&t.times);
            last = Some(&t.times);
        }
    }
    times
}

/// The grid rate of `anim` under `fps` (what `bake` uses), the warning of a `--fps source`
/// fallback, placed at the animation, and the key times its grid takes
/// ([`crate::grid::snap_to_keys`]; none unless the rate is the keys' own).
pub fn animation_fps(anim: &Animation, fps: Fps) -> (GridRate, Option<Warning>, Vec<f64>) {
    let t0 = animation_range(anim).0;
    let (rate, w, keys) = animation_rate(fps, t0, || Ok(baked_key_times(anim))).unwrap_or((
        GridRate::default(),
        None,
        Vec::new(),
    ));
    let w = w.map(|w| w.at(&format!("animations[{}]", anim.index)));
    (rate, w, keys)
}

/// Measure the decoded animations `set` of the document `json` (see [`inspect_file`]).
pub fn inspect_set(
    path: &Path,
    json: &Value,
    set: &AnimationSet,
    warnings: Vec<Warning>,
    opts: &InspectOptions,
    filter: &Filter,
) -> FileInspection {
    let mut rows: Vec<(ChannelReport, &Track, (f64, f64), f64)> = Vec::new();
    let mut warnings = warnings;
    for anim in &set.animations {
        let range = animation_range(anim);
        let (rate, w, _) = animation_fps(anim, opts.fps);
        warnings.extend(w);
        for track in &anim.tracks {
            let pointer = match &track.path {
                TargetPath::Pointer(p) => Some(p.clone()),
                _ => None,
            };
            let r = ChannelReport {
                animation: anim.index,
                animation_name: anim.name.clone(),
                channel: track.channel,
                sampler: track.sampler,
                node: track.node,
                node_name: node_name(json, track.node),
                pointer,
                path: track.path.as_gltf().to_string(),
                kind: Kind::of(track),
                interpolation: track.interpolation,
                baked: is_baked(track),
                metrics: ChannelMetrics::empty(),
                // Measured with the rest, in parallel, once the filter has kept the row.
                angle_from_first: None,
                seam: None,
                exceeded: Vec::new(),
            };
            if filter.matches(&r) {
                rows.push((r, track, range, rate.fps));
            }
        }
    }
    // The keys' own rates (a sort of every key time of an animation) alongside the channels.
    let key_rates = || -> Vec<(usize, Option<f64>)> {
        set.animations
            .iter()
            .filter(|anim| anim.tracks.iter().any(is_baked))
            .map(|anim| {
                let own = match source_rate(animation_range(anim).0, &baked_key_times(anim)) {
                    SourceRate::Regular(r) => Some(r),
                    SourceRate::Single | SourceRate::Irregular => None,
                };
                (anim.index, own)
            })
            .collect()
    };
    let measure = || -> Vec<ChannelReport> {
        rows.into_par_iter()
            .map(|(mut r, track, range, fps)| {
                let tol = opts.tolerance.get(r.kind).unwrap_or(1e-3);
                let mo = MetricOptions {
                    spline: opts.spline,
                    fps,
                    tolerance: tol,
                };
                let curves = Curves::new(track, &opts.spline);
                r.angle_from_first = angle::angle_from_first(track);
                r.metrics = measure_with(&curves, range, r.baked, &mo);
                if let (Some(f), Some(b)) = (opts.kept_samples, r.metrics.bake.as_mut()) {
                    b.reduce_kept = f(track, &opts.spline, &opts.tolerance, fps, range);
                }
                r.seam = seam::measure_with(&curves, range);
                r.exceeded = check_gates(r.kind, &r.metrics, r.seam.as_ref(), &opts.gates);
                r
            })
            .collect()
    };
    let (key_rates, mut channels) = rayon::join(key_rates, measure);
    // Stable: equal severities keep document order.
    channels.sort_by(|a, b| b.severity().total_cmp(&a.severity()));
    let clips = clip_reports(set, json, &channels, opts);
    FileInspection {
        file: path.to_path_buf(),
        channels,
        warnings,
        animations: set.animations.len(),
        clips,
        key_rates,
    }
}
