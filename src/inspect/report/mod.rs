//! Rendering inspections, and what they conclude.
//!
//! - [`cells`]: the columns a person reads (units in the headers, rotations in degrees), the
//!   same for the terminal table, the Markdown table and the review page;
//! - [`table`](mod@table): the terminal table, fitted to a width (long names shortened in the middle),
//!   with a row per animation and the summary;
//! - [`csv`] and [`md`]: the same results for a spreadsheet and for a pull-request comment;
//! - [`json`]: the machine document (`schema_version`, stable key order);
//! - [`legend`]: what each column means (`inspect --explain`).
//!
//! This file has what they share: number formatting, units, the flags of a row, and the
//! summary that says what was checked: which gates were set, and how many channels need more
//! than `--fps` to stay within their tolerance (checked with or without gates).

pub mod cells;
pub mod csv;
pub mod json;
pub mod legend;
pub mod md;
pub mod table;

pub use cells::labelled_row;
pub use json::{document_json, error_json, file_json, SCHEMA_VERSION};
pub use table::table;

use super::clip::ClipReport;
use super::metrics::{Kind, MetricOptions};
use super::{ChannelReport, FileInspection, InspectOptions};
use crate::options::{Ends, Fps, LinearMode, Overshoot, RotationMode, FALLBACK_FPS};

/// A number in at most 4 significant digits, plain or in exponent form.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_nan() {
            "nan".into()
        } else if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.2e}")
    }
}

/// `--fps` as the header and the options show it: the rate, or `source`.
pub fn fps_text(fps: Fps) -> String {
    match fps {
        Fps::Rate(r) => num(r),
        Fps::Source => "source".into(),
    }
}

/// `--fps` in a sentence: `30 fps`, or `the source rate` (each animation's own).
pub fn fps_phrase(fps: Fps) -> String {
    match fps {
        Fps::Rate(r) => format!("{} fps", num(r)),
        Fps::Source => "the source rate".into(),
    }
}

/// The unit of a kind's values (the UNIT column): `m` (glTF's metres), `deg`, `x` (a scale
/// factor), `w` (morph weight), `-` (another target's own unit).
pub fn unit(kind: Kind) -> &'static str {
    match kind {
        Kind::Translation => "m",
        Kind::Rotation => "deg",
        Kind::Scale => "x",
        Kind::Weights => "w",
        Kind::Other => "-",
    }
}

/// The unit a kind's bake error (and seam) is measured in, as written after the number:
/// `deg` for rotations, `rel` (relative to the scale's magnitude) for scale, the scene's
/// units (nothing written) otherwise.
pub fn error_unit(kind: Kind) -> &'static str {
    match kind {
        Kind::Rotation => "deg",
        Kind::Scale => "rel",
        _ => "",
    }
}

/// The unit of a kind's tolerance, spelled out for the summary (`0.1 deg`, `0.001 m`).
pub fn tolerance_unit(kind: Kind) -> &'static str {
    match kind {
        Kind::Translation => " m",
        Kind::Rotation => " deg",
        Kind::Scale => " rel",
        Kind::Weights | Kind::Other => "",
    }
}

/// `v` with a relative unit marker where the kind's error is relative (scale).
pub(crate) fn error_cell(v: f64, kind: Kind) -> String {
    if kind == Kind::Scale {
        format!("{} rel", num(v))
    } else {
        num(v)
    }
}

/// `v` in a kind's error unit, spelled out: `0.12 deg`, `0.003 m`, `6.7e-4 rel`, `0.01`.
pub fn error_text(v: f64, kind: Kind) -> String {
    format!("{}{}", num(v), tolerance_unit(kind))
}

/// The flags column: what stands out about a channel.
pub fn flags(r: &ChannelReport) -> Vec<String> {
    let m = &r.metrics;
    let s = &m.source;
    let mut f = Vec::new();
    for e in &r.exceeded {
        f.push(format!("EXCEEDS {e}"));
    }
    if r.over_tolerance() {
        f.push(over_flag(r));
    }
    if !r.baked {
        f.push("kept".into());
    }
    if s.constant {
        f.push("constant".into());
    }
    if s.sign_flips > 0 {
        f.push(format!("sign-flips {}", s.sign_flips));
    }
    if s.non_unit_keys > 0 {
        f.push(format!("non-unit {}", s.non_unit_keys));
    }
    if s.close_keys > 0 {
        f.push(format!("keys<1ms {}", s.close_keys));
    }
    if s.tangent_breaks > 0 {
        f.push(format!("tangent-breaks {}", s.tangent_breaks));
    }
    if let Some(sm) = &m.smooth {
        if sm.crosses_zero {
            f.push("scale-crosses-0".into());
        }
        if sm.leaves_unit_interval {
            f.push("weights-leave-[0,1]".into());
        }
        if sm.range_kink.is_some() {
            f.push("range-clamped".into());
        }
    }
    f
}

/// The flag of a channel over its tolerance: `needs 61 fps`, or where a lower rate than the
/// one measured is within it (the error does not always fall as the rate rises: the grid
/// meets the keys differently) `over at 30 fps (29 fps is within)`.
pub fn over_flag(r: &ChannelReport) -> String {
    match r.metrics.bake.as_ref() {
        Some(b) if b.min_fps.is_some_and(|m| f64::from(m) <= b.fps) => {
            format!("over at {} fps ({} is within)", num(b.fps), fps_needed(r))
        }
        _ => format!("needs {}", fps_needed(r)),
    }
}

/// The lowest fps a channel needs, as text: `61 fps`, or `>1000 fps`.
pub fn fps_needed(r: &ChannelReport) -> String {
    match r.metrics.bake.as_ref().and_then(|b| b.min_fps) {
        Some(f) => format!("{f} fps"),
        None => format!(">{} fps", super::metrics::MAX_FPS),
    }
}

/// The channels of one kind that need more than `--fps`, and the worst of them (the highest
/// lowest fps; `None` for "more than 1000").
#[derive(Debug, Clone, PartialEq)]
pub struct OverTolerance<'a> {
    /// The kind.
    pub kind: Kind,
    /// The channels over their tolerance.
    pub count: usize,
    /// The tolerance they were held to.
    pub tolerance: f64,
    /// The worst channel.
    pub worst: &'a ChannelReport,
}

/// The lowest fps as a sortable number: more than 1000 sorts above every measured one.
fn fps_rank(r: &ChannelReport) -> u32 {
    r.metrics
        .bake
        .as_ref()
        .map_or(0, |b| b.min_fps.unwrap_or(u32::MAX))
}

/// Per kind (in [`Kind::ALL`] order), the channels of `channels` over their tolerance.
pub fn over_tolerance<'a>(
    channels: &'a [ChannelReport],
    opts: &InspectOptions,
) -> Vec<OverTolerance<'a>> {
    Kind::ALL
        .iter()
        .filter_map(|&kind| {
            let over = channels
                .iter()
                .filter(|r| r.kind == kind && r.over_tolerance());
            let count = over.clone().count();
            let worst = over.max_by_key(|r| fps_rank(r))?;
            Some(OverTolerance {
                kind,
                count,
                tolerance: opts.tolerance.get(kind).unwrap_or(1e-3),
                worst,
            })
        })
        .collect()
}

/// `1 channel`, `63 channels`: a count and its noun.
pub fn plural(n: usize, one: &str) -> String {
    if n == 1 {
        format!("{n} {one}")
    } else {
        format!("{n} {one}s")
    }
}

/// `3 animations, 63 channels`: what a file's report covers.
pub fn counts(f: &FileInspection) -> String {
    format!(
        "{}, {}",
        plural(f.animations, "animation"),
        plural(f.channels.len(), "channel")
    )
}

/// The headers of the row per animation (the terminal and Markdown tables).
pub const CLIP_HEADERS: [&str; 8] = [
    "ANIMATION",
    "DURATION s",
    "CHANNELS",
    "KEYS",
    "CYCLIC",
    "OVER TOL",
    "BYTES",
    "BAKED BYTES",
];

/// Whether a [`CLIP_HEADERS`] column is a figure (right-aligned).
pub fn clip_figure(column: usize) -> bool {
    column > 0 && column != 4
}

/// The cells of one animation's row, under [`CLIP_HEADERS`].
pub fn clip_cells(c: &ClipReport) -> Vec<String> {
    vec![
        c.label(),
        num(c.duration()),
        c.channels.to_string(),
        c.keys.to_string(),
        if c.cyclic { "yes" } else { "no" }.to_string(),
        c.over_tolerance.to_string(),
        crate::io::anim_bytes::human_bytes(c.bytes_in),
        c.bytes_out
            .map_or_else(|| "-".to_string(), crate::io::anim_bytes::human_bytes),
    ]
}

/// `walk / Hips rotation`: a channel named for the summary.
pub fn channel_name(r: &ChannelReport) -> String {
    if r.pointer.is_some() {
        format!("{} / {}", r.animation_label(), r.target_label())
    } else {
        format!("{} / {} {}", r.animation_label(), r.target_label(), r.path)
    }
}

/// What was checked, in words, one finding a line: the gates (or "no gates set"), then per
/// kind the channels whose bake at `--fps` is beyond their tolerance with the worst named,
/// then the remedy.
pub fn verdict_lines(channels: &[ChannelReport], opts: &InspectOptions) -> Vec<String> {
    let mut parts = Vec::new();
    let exceeded = channels.iter().filter(|r| !r.exceeded.is_empty()).count();
    parts.push(if !opts.gates.any() {
        "no gates set".to_string()
    } else if exceeded == 0 {
        "all within the gates".to_string()
    } else {
        format!(
            "{exceeded} {} the gates",
            if exceeded == 1 {
                "channel exceeds"
            } else {
                "channels exceed"
            }
        )
    });
    let over = over_tolerance(channels, opts);
    if over.is_empty() {
        parts.push(format!(
            "every channel is within its tolerance at {}",
            fps_phrase(opts.fps)
        ));
        return parts;
    }
    for o in &over {
        parts.push(format!(
            "{} {} {} more than {} for {}{} (worst: {}, {})",
            o.count,
            o.kind.name(),
            if o.count == 1 {
                "channel needs"
            } else {
                "channels need"
            },
            fps_phrase(opts.fps),
            num(o.tolerance),
            tolerance_unit(o.kind),
            channel_name(o.worst),
            fps_needed(o.worst)
        ));
    }
    parts.push(remedy(&over, opts));
    parts
}

/// The remedy for the channels over their tolerance: `bake --reduce` with these tolerances
/// (which keeps every played value within them at every time), or the `--fps` the worst
/// channel needs (a rate measured for that channel, not for every other one), or a looser
/// `--tolerance` when no rate up to 1000 fps is enough.
fn remedy(over: &[OverTolerance<'_>], opts: &InspectOptions) -> String {
    let reduce = reduce_flag(&opts.tolerance);
    let worst = over.iter().map(|o| fps_rank(o.worst)).max().unwrap_or(0);
    if worst <= super::metrics::MAX_FPS {
        format!(
            "remedy: bake with {reduce} (within the tolerance at every time), or with --fps \
             {worst} (what the worst channel needs), or a looser --tolerance"
        )
    } else {
        format!(
            "remedy: bake with {reduce} (within the tolerance at every time); no rate up to \
             1000 fps is enough for the worst channel"
        )
    }
}

/// `--reduce` when `tolerance` is the default one (what `--reduce` takes without a SPEC),
/// else `--reduce SPEC` with every kind's tolerance.
fn reduce_flag(tolerance: &super::PerKind) -> String {
    let defaults = super::PerKind::default_tolerance();
    if Kind::ALL
        .into_iter()
        .all(|k| tolerance.get(k).or(defaults.get(k)) == defaults.get(k))
    {
        return "--reduce".to_string();
    }
    let spec: Vec<String> = Kind::ALL
        .into_iter()
        .filter_map(|k| {
            let v = tolerance.get(k).or(defaults.get(k))?;
            Some(format!("{}={v}", k.name()))
        })
        .collect();
    format!("--reduce {}", spec.join(","))
}

/// [`verdict_lines`] on one line, `; ` between the findings.
pub fn verdict(channels: &[ChannelReport], opts: &InspectOptions) -> String {
    verdict_lines(channels, opts).join("; ")
}

/// `N channels; worst rotation bake error 0.12 deg (walk / Hips); ...`: the count and the
/// worst bake error of each kind, in its unit.
pub fn worst_line(f: &FileInspection) -> String {
    let mut parts = vec![plural(f.channels.len(), "channel")];
    for kind in Kind::ALL {
        let worst = f
            .channels
            .iter()
            .filter(|r| r.kind == kind)
            .filter_map(|r| r.metrics.bake.as_ref().map(|b| (b.max_error, r)))
            .max_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((e, r)) = worst {
            parts.push(format!(
                "worst {} bake error {} ({} / {})",
                kind.name(),
                error_text(e, kind),
                r.animation_label(),
                r.target_label()
            ));
        }
    }
    parts.join("; ")
}

/// Two lines: the [`worst_line`], then the [`verdict`].
pub fn summary_line(f: &FileInspection, opts: &InspectOptions) -> String {
    format!("{}\n{}", worst_line(f), verdict(&f.channels, opts))
}

/// `--ends` as written on the command line.
pub fn ends_name(e: Ends) -> &'static str {
    match e {
        Ends::Reflect => "reflect",
        Ends::Natural => "natural",
        Ends::Zero => "zero",
        Ends::Loop => "loop",
    }
}

/// `--overshoot` as written on the command line.
pub fn overshoot_name(o: Overshoot) -> &'static str {
    match o {
        Overshoot::Clamp => "clamp",
        Overshoot::Allow => "allow",
    }
}

/// `--rotation` as written on the command line.
pub fn rotation_name(r: RotationMode) -> &'static str {
    match r {
        RotationMode::Log => "log",
        RotationMode::Componentwise => "componentwise",
    }
}

/// `--linear` as written on the command line.
pub fn linear_name(l: LinearMode) -> &'static str {
    match l {
        LinearMode::Smooth => "smooth",
        LinearMode::Keep => "keep",
    }
}

/// The options as `(name, value)` pairs, as the table's header line and the review page
/// show them: fps, the curve options, the tolerances and the gates that are set.
pub fn options_shown(opts: &InspectOptions) -> Vec<(String, String)> {
    let per_kind = |p: &super::PerKind| -> String {
        Kind::ALL
            .iter()
            .filter_map(|k| p.get(*k).map(|v| format!("{}={}", k.name(), num(v))))
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut out = vec![
        ("fps".to_string(), fps_text(opts.fps)),
        ("ends".to_string(), ends_name(opts.spline.ends).to_string()),
        (
            "overshoot".to_string(),
            overshoot_name(opts.spline.overshoot).to_string(),
        ),
        (
            "rotation".to_string(),
            rotation_name(opts.spline.rotation).to_string(),
        ),
        (
            "linear".to_string(),
            linear_name(opts.spline.linear).to_string(),
        ),
        ("tolerance".to_string(), per_kind(&opts.tolerance)),
    ];
    let g = &opts.gates;
    for (name, p) in [
        ("max-bake-error", &g.bake_error),
        ("max-overshoot", &g.overshoot),
        ("max-kink", &g.kink),
        ("max-seam", &g.seam),
    ] {
        let v = per_kind(p);
        if !v.is_empty() {
            out.push((name.to_string(), v));
        }
    }
    out
}

/// Whether seams are shown for `f`: with `--ends loop`, or when an animation looks cyclic.
pub fn show_seams(f: &FileInspection, opts: &InspectOptions) -> bool {
    opts.spline.ends == Ends::Loop || f.clips.iter().any(|c| c.cyclic)
}

/// The metric options a channel of `kind` is measured under (with `--fps source`, at
/// [`FALLBACK_FPS`]: the rate of a channel's own animation is
/// [`animation_fps`](super::animation_fps)'s).
pub fn metric_options(opts: &InspectOptions, kind: Kind) -> MetricOptions {
    MetricOptions {
        spline: opts.spline,
        fps: match opts.fps {
            Fps::Rate(r) => r,
            Fps::Source => FALLBACK_FPS,
        },
        tolerance: opts.tolerance.get(kind).unwrap_or(1e-3),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(1.0), "1");
        assert_eq!(num(0.123456), "0.1235");
        assert_eq!(num(12345.6), "12346");
        assert_eq!(num(1.5e-6), "1.50e-6");
        assert_eq!(num(f64::NAN), "nan");
    }
}
