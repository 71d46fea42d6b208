//! The machine document of `inspect --json` (described by `docs/inspect.schema.json`): the
//! options, one object per file with its channels and animations, the counts of the
//! summary (gates exceeded, channels over their tolerance at `--fps`), every key in a stable
//! order. Names are whole here.

use serde_json::{json, Map, Value};

use super::super::metrics::{Kind, SmoothMetrics};
use super::super::{ChannelReport, FileInspection, InspectOptions, PerKind};
use super::{ends_name, linear_name, over_tolerance, overshoot_name, rotation_name, show_seams};
use crate::options::Fps;

/// The version of the JSON layout (described by `docs/inspect.schema.json`); bumped on any
/// incompatible change.
pub const SCHEMA_VERSION: u32 = 2;

/// A finite number as JSON; NaN and infinities as `null`.
fn jnum(v: f64) -> Value {
    serde_json::Number::from_f64(v)
        .map(Value::Number)
        .unwrap_or(Value::Null)
}

fn opt(v: Option<f64>) -> Value {
    v.map(jnum).unwrap_or(Value::Null)
}

fn per_kind_json(p: &PerKind) -> Value {
    let mut m = Map::new();
    for k in Kind::ALL {
        m.insert(k.name().into(), p.get(k).map(jnum).unwrap_or(Value::Null));
    }
    Value::Object(m)
}

/// The unit of a kind's bake error and seam, as JSON names it.
fn unit_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Rotation => "degrees",
        Kind::Scale => "relative",
        _ => "units",
    }
}

/// `--fps` as JSON: the rate, or `"source"`.
fn fps_json(fps: Fps) -> Value {
    match fps {
        Fps::Rate(r) => jnum(r),
        Fps::Source => json!("source"),
    }
}

/// The options block of the JSON document.
pub fn options_json(opts: &InspectOptions) -> Value {
    json!({
        "fps": fps_json(opts.fps),
        "ends": ends_name(opts.spline.ends),
        "overshoot": overshoot_name(opts.spline.overshoot),
        "rotation": rotation_name(opts.spline.rotation),
        "linear": linear_name(opts.spline.linear),
        "tolerance": per_kind_json(&opts.tolerance),
        "max_bake_error": per_kind_json(&opts.gates.bake_error),
        "max_overshoot": per_kind_json(&opts.gates.overshoot),
        "max_kink": per_kind_json(&opts.gates.kink),
        "max_seam": per_kind_json(&opts.gates.seam),
    })
}

/// One channel as JSON (every field of the row, stable key order).
pub fn channel_json(r: &ChannelReport) -> Value {
    let m = &r.metrics;
    let s = &m.source;
    json!({
        "animation": r.animation,
        "animation_name": r.animation_name,
        "channel": r.channel,
        "sampler": r.sampler,
        "node": r.node,
        "node_name": r.node_name,
        "pointer": r.pointer,
        "path": r.path,
        "kind": r.kind.name(),
        "interpolation": r.interpolation.as_gltf(),
        "baked": r.baked,
        "keys": m.keys,
        "time_range": [jnum(m.time_range.0), jnum(m.time_range.1)],
        "spacing": m.spacing.map(|(a, b)| json!([jnum(a), jnum(b)])),
        "value_min": m.value_min.iter().map(|v| jnum(*v)).collect::<Vec<_>>(),
        "value_max": m.value_max.iter().map(|v| jnum(*v)).collect::<Vec<_>>(),
        "angle_from_first": opt(r.angle_from_first),
        "source": {
            "max_kink": opt(s.max_kink),
            "max_kink_key": s.max_kink_key,
            "max_turn_deg": opt(s.max_turn_deg),
            "max_speed_jump": opt(s.max_speed_jump),
            "tangent_breaks": s.tangent_breaks,
            "max_tangent_break": jnum(s.max_tangent_break),
            "sign_flips": s.sign_flips,
            "non_unit_keys": s.non_unit_keys,
            "constant": s.constant,
            "close_keys": s.close_keys,
        },
        "smooth": m.smooth.as_ref().map(smooth_json),
        "bake": m.bake.as_ref().map(|b| json!({
            "fps": jnum(b.fps),
            "samples": b.samples,
            "max_error": jnum(b.max_error),
            "at_time": jnum(b.at_time),
            "unit": unit_name(r.kind),
            "tolerance": jnum(b.tolerance),
            "min_fps": b.min_fps,
            "reduce_kept": b.reduce_kept,
        })),
        "seam": r.seam.map(|s| json!({
            "value_jump": jnum(s.value_jump),
            "velocity_jump": opt(s.velocity_jump),
            "unit": unit_name(r.kind),
        })),
        "over_tolerance": r.over_tolerance(),
        "exceeded": r.exceeded,
    })
}

/// The smoothed curve's object; `range_kink` only where the range clamp moves the curve
/// (so every other channel's object is as it was before the field existed).
fn smooth_json(sm: &SmoothMetrics) -> Value {
    let mut v = json!({
        "overshoot": opt(sm.overshoot),
        "overshoot_share": opt(sm.overshoot_share),
        "crosses_zero": sm.crosses_zero,
        "leaves_unit_interval": sm.leaves_unit_interval,
        "peak_acceleration": jnum(sm.peak_acceleration),
        "max_c2_jump": jnum(sm.max_c2_jump),
        "jerk_integral": jnum(sm.jerk_integral),
    });
    if let (Some(k), Some(o)) = (sm.range_kink, v.as_object_mut()) {
        o.insert("range_kink".into(), jnum(k));
    }
    v
}

/// The channels over their tolerance at `--fps`: the count, per kind, and the worst channel
/// of each kind (the highest lowest fps).
pub fn over_tolerance_json(channels: &[ChannelReport], opts: &InspectOptions) -> Value {
    let over = over_tolerance(channels, opts);
    let by_kind: Map<String, Value> = over
        .iter()
        .map(|o| {
            let w = o.worst;
            (
                o.kind.name().to_string(),
                json!({
                    "count": o.count,
                    "tolerance": jnum(o.tolerance),
                    "worst": {
                        "animation": w.animation,
                        "animation_name": w.animation_name,
                        "channel": w.channel,
                        "target": w.target_label(),
                        "path": w.path,
                        "min_fps": w.metrics.bake.as_ref().and_then(|b| b.min_fps),
                    },
                }),
            )
        })
        .collect();
    json!({
        "fps": fps_json(opts.fps),
        "count": over.iter().map(|o| o.count).sum::<usize>(),
        "by_kind": by_kind,
    })
}

/// One file as JSON: its channels, its animations and its summary counts.
pub fn file_json(f: &FileInspection, opts: &InspectOptions) -> Value {
    json!({
        "file": f.file,
        "errors": [],
        "animations": f.animations,
        "key_rates": f.key_rates.iter().map(|&(a, r)| json!({"animation": a, "fps": r.map(jnum)})).collect::<Vec<_>>(),
        "warnings": f.warnings.iter().map(|w| w.diagnostic().to_json()).collect::<Vec<_>>(),
        "channels": f.channels.iter().map(channel_json).collect::<Vec<_>>(),
        "exceeded": f.channels.iter().filter(|r| !r.exceeded.is_empty()).count(),
        "clips": f.clips.iter().map(|c| json!({
            "animation": c.animation,
            "name": c.name,
            "time_range": [jnum(c.time_range.0), jnum(c.time_range.1)],
            "duration": jnum(c.duration()),
            "channels": c.channels,
            "keys": c.keys,
            "cyclic": c.cyclic,
            "over_tolerance": c.over_tolerance,
            "bytes_in": c.bytes_in,
            "bytes_out": c.bytes_out,
        })).collect::<Vec<_>>(),
        "seams_shown": show_seams(f, opts),
        "gates_set": opts.gates.any(),
        "over_tolerance": over_tolerance_json(&f.channels, opts),
    })
}

/// A file that could not be inspected, as JSON.
pub fn error_json(file: &std::path::Path, error: &crate::error::Error) -> Value {
    json!({"file": file, "errors": [error.to_json(file)], "animations": Value::Null,
           "warnings": [], "channels": [], "exceeded": 0})
}

/// The whole JSON document, with the totals over its files: files, unreadable ones,
/// channels exceeding a gate, channels over their tolerance at `--fps`.
pub fn document_json(files: Vec<Value>, opts: &InspectOptions) -> Value {
    let count = |key: &str| -> u64 {
        files
            .iter()
            .map(|f| match key {
                "over_tolerance" => f
                    .pointer("/over_tolerance/count")
                    .and_then(Value::as_u64)
                    .unwrap_or(0),
                _ => f.get(key).and_then(Value::as_u64).unwrap_or(0),
            })
            .sum()
    };
    let unreadable = files
        .iter()
        .filter(|f| {
            f.get("errors")
                .and_then(Value::as_array)
                .is_some_and(|e| !e.is_empty())
        })
        .count();
    let summary = json!({
        "files": files.len(),
        "unreadable": unreadable,
        "gates_set": opts.gates.any(),
        "exceeded": count("exceeded"),
        "over_tolerance": count("over_tolerance"),
    });
    json!({
        "schema_version": SCHEMA_VERSION,
        "tool": "gltf-resample",
        "version": env!("CARGO_PKG_VERSION"),
        "options": options_json(opts),
        "files": files,
        "summary": summary,
    })
}
