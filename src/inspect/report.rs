//! Rendering inspections: the aligned table (worst channels first, a header line per file,
//! a one-line summary) and the JSON document (`schema_version`, stable key order).

use serde_json::{json, Map, Value};

use super::metrics::{Kind, MetricOptions};
use super::{ChannelReport, FileInspection, InspectOptions, PerKind};
use crate::options::{Ends, LinearMode, Overshoot, RotationMode};
use crate::options::{Fps, FALLBACK_FPS};

/// The version of the JSON layout (described by `docs/inspect.schema.json`); bumped on any
/// incompatible change.
pub const SCHEMA_VERSION: u32 = 2;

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
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        s
    } else {
        format!("{v:.2e}")
    }
}

/// The unit a kind's bake error is measured in.
pub fn error_unit(kind: Kind) -> &'static str {
    match kind {
        Kind::Rotation => "deg",
        Kind::Scale => "rel",
        _ => "",
    }
}

fn kink_unit(kind: Kind) -> &'static str {
    match kind {
        Kind::Rotation => "deg/s",
        _ => "/s",
    }
}

fn with_unit(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        num(v)
    } else {
        format!(
            "{}{}",
            num(v),
            if unit.starts_with('/') {
                unit.to_string()
            } else {
                format!(" {unit}")
            }
        )
    }
}

/// The flags column: what stands out about a channel.
pub fn flags(r: &ChannelReport) -> Vec<String> {
    let m = &r.metrics;
    let s = &m.source;
    let mut f = Vec::new();
    for e in &r.exceeded {
        f.push(format!("EXCEEDS {e}"));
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
    }
    f
}

/// The table columns, header first.
const HEADER: [&str; 15] = [
    "ANIM",
    "TARGET",
    "PATH",
    "INTERP",
    "KEYS",
    "TIME s",
    "SPACING s",
    "VALUES",
    "KINK",
    "OVERSHOOT",
    "PEAK ACC",
    "C2 JUMP",
    "BAKE ERR",
    "MIN FPS",
    "REDUCE",
];

fn row(r: &ChannelReport) -> Vec<String> {
    let m = &r.metrics;
    let dash = || "-".to_string();
    let vmin = m.value_min.iter().copied().fold(f64::INFINITY, f64::min);
    let vmax = m
        .value_max
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let overshoot = m.smooth.as_ref().and_then(|s| {
        s.overshoot.map(|o| match s.overshoot_share {
            Some(sh) if o > 0.0 => format!("{} ({:.0}%)", num(o), sh * 100.0),
            _ => num(o),
        })
    });
    vec![
        r.animation_label(),
        r.target_label(),
        if r.kind == Kind::Weights || r.pointer.is_some() {
            format!("{}[{}]", r.path, m.value_min.len())
        } else {
            r.path.clone()
        },
        r.interpolation.as_gltf().to_string(),
        m.keys.to_string(),
        format!("{}..{}", num(m.time_range.0), num(m.time_range.1)),
        m.spacing
            .map(|(a, b)| format!("{}..{}", num(a), num(b)))
            .unwrap_or_else(dash),
        if vmin.is_finite() {
            format!("{}..{}", num(vmin), num(vmax))
        } else {
            dash()
        },
        m.source
            .max_kink
            .map(|k| with_unit(k, kink_unit(r.kind)))
            .unwrap_or_else(dash),
        overshoot.unwrap_or_else(dash),
        m.smooth
            .as_ref()
            .map(|s| num(s.peak_acceleration))
            .unwrap_or_else(dash),
        m.smooth
            .as_ref()
            .map(|s| num(s.max_c2_jump))
            .unwrap_or_else(dash),
        m.bake
            .as_ref()
            .map(|b| with_unit(b.max_error, error_unit(r.kind)))
            .unwrap_or_else(dash),
        m.bake
            .as_ref()
            .map(|b| {
                b.min_fps
                    .map(|f| f.to_string())
                    .unwrap_or_else(|| ">1000".into())
            })
            .unwrap_or_else(dash),
        m.bake
            .as_ref()
            .and_then(|b| b.reduce_kept.map(|k| format!("{k}/{}", b.samples)))
            .unwrap_or_else(dash),
    ]
}

/// The row of `r` as `(column, value)` pairs, as the table shows it (for the review page).
pub fn labelled_row(r: &ChannelReport) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = HEADER
        .iter()
        .map(|h| h.to_string())
        .zip(row(r))
        .skip(3)
        // The review page has no --reduce measure: no empty REDUCE row.
        .filter(|(h, v)| !(h == "REDUCE" && v == "-"))
        .collect();
    let f = flags(r);
    if !f.is_empty() {
        out.push(("FLAGS".into(), f.join(", ")));
    }
    out
}

/// The table of one file: a header line, the aligned rows (worst first) with a FLAGS column,
/// and a summary line.
pub fn table(f: &FileInspection, opts: &InspectOptions) -> String {
    let mut rows: Vec<Vec<String>> = vec![HEADER.iter().map(|s| s.to_string()).collect()];
    rows[0].push("FLAGS".into());
    for r in &f.channels {
        let mut cells = row(r);
        cells.push(flags(r).join(", "));
        rows.push(cells);
    }
    let cols = rows[0].len();
    let widths: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .map(|r| r.get(c).map_or(0, |s| s.chars().count()))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = format!(
        "== {}: {} {}, {} {} (fps {}, ends {}, overshoot {}, rotation {}, linear {})\n",
        f.file.display(),
        f.animations,
        if f.animations == 1 {
            "animation"
        } else {
            "animations"
        },
        f.channels.len(),
        if f.channels.len() == 1 {
            "channel"
        } else {
            "channels"
        },
        fps_text(opts.fps),
        ends_name(opts.spline.ends),
        overshoot_name(opts.spline.overshoot),
        rotation_name(opts.spline.rotation),
        linear_name(opts.spline.linear),
    );
    for r in &rows {
        let mut line = String::new();
        for (c, cell) in r.iter().enumerate() {
            let w = widths.get(c).copied().unwrap_or(0);
            let numeric = c >= 4 && c + 1 < cols;
            if c > 0 {
                line.push_str("  ");
            }
            let pad = w.saturating_sub(cell.chars().count());
            if numeric {
                line.push_str(&" ".repeat(pad));
                line.push_str(cell);
            } else {
                line.push_str(cell);
                if c + 1 < cols {
                    line.push_str(&" ".repeat(pad));
                }
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out.push_str(&summary_line(f));
    out.push('\n');
    out
}

/// `N channels; worst bake error: rotation 0.12 deg (walk / Hips); K exceed thresholds`.
pub fn summary_line(f: &FileInspection) -> String {
    let mut parts = vec![format!("{} channels", f.channels.len())];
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
                with_unit(e, error_unit(kind)),
                r.animation_label(),
                r.target_label()
            ));
        }
    }
    let bad = f.channels.iter().filter(|r| !r.exceeded.is_empty()).count();
    parts.push(if bad == 0 {
        "all within thresholds".to_string()
    } else {
        format!("{bad} exceed thresholds")
    });
    parts.join("; ")
}

fn ends_name(e: Ends) -> &'static str {
    match e {
        Ends::Reflect => "reflect",
        Ends::Natural => "natural",
        Ends::Zero => "zero",
        Ends::Loop => "loop",
    }
}
fn overshoot_name(o: Overshoot) -> &'static str {
    match o {
        Overshoot::Clamp => "clamp",
        Overshoot::Allow => "allow",
    }
}
fn rotation_name(r: RotationMode) -> &'static str {
    match r {
        RotationMode::Log => "log",
        RotationMode::Componentwise => "componentwise",
    }
}
fn linear_name(l: LinearMode) -> &'static str {
    match l {
        LinearMode::Smooth => "smooth",
        LinearMode::Keep => "keep",
    }
}

/// A finite number as JSON; NaN and infinities as `null`.
fn jnum(v: f64) -> Value {
    serde_json::Number::from_f64(v)
        .map(Value::Number)
        .unwrap_or(Value::Null)
}

fn per_kind_json(p: &PerKind) -> Value {
    let mut m = Map::new();
    for k in Kind::ALL {
        m.insert(k.name().into(), p.get(k).map(jnum).unwrap_or(Value::Null));
    }
    Value::Object(m)
}

/// The options block of the JSON document.
pub fn options_json(opts: &InspectOptions) -> Value {
    json!({
        "fps": match opts.fps {
            Fps::Rate(r) => jnum(r),
            Fps::Source => json!("source"),
        },
        "ends": ends_name(opts.spline.ends),
        "overshoot": overshoot_name(opts.spline.overshoot),
        "rotation": rotation_name(opts.spline.rotation),
        "linear": linear_name(opts.spline.linear),
        "tolerance": per_kind_json(&opts.tolerance),
        "max_bake_error": per_kind_json(&opts.gates.bake_error),
        "max_overshoot": per_kind_json(&opts.gates.overshoot),
        "max_kink": per_kind_json(&opts.gates.kink),
    })
}

fn opt(v: Option<f64>) -> Value {
    v.map(jnum).unwrap_or(Value::Null)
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
        "smooth": m.smooth.as_ref().map(|sm| json!({
            "overshoot": opt(sm.overshoot),
            "overshoot_share": opt(sm.overshoot_share),
            "crosses_zero": sm.crosses_zero,
            "leaves_unit_interval": sm.leaves_unit_interval,
            "peak_acceleration": jnum(sm.peak_acceleration),
            "max_c2_jump": jnum(sm.max_c2_jump),
            "jerk_integral": jnum(sm.jerk_integral),
        })),
        "bake": m.bake.as_ref().map(|b| json!({
            "fps": jnum(b.fps),
            "samples": b.samples,
            "max_error": jnum(b.max_error),
            "at_time": jnum(b.at_time),
            "unit": match r.kind { Kind::Rotation => "degrees", Kind::Scale => "relative", _ => "units" },
            "tolerance": jnum(b.tolerance),
            "min_fps": b.min_fps,
            "reduce_kept": b.reduce_kept,
        })),
        "exceeded": r.exceeded,
    })
}

/// One file as JSON: its channels, or its error.
pub fn file_json(f: &FileInspection) -> Value {
    json!({
        "file": f.file,
        "errors": [],
        "animations": f.animations,
        "key_rates": f.key_rates.iter().map(|&(a, r)| json!({"animation": a, "fps": r.map(jnum)})).collect::<Vec<_>>(),
        "warnings": f.warnings.iter().map(|w| w.diagnostic().to_json()).collect::<Vec<_>>(),
        "channels": f.channels.iter().map(channel_json).collect::<Vec<_>>(),
        "exceeded": f.channels.iter().filter(|r| !r.exceeded.is_empty()).count(),
    })
}

/// A file that could not be inspected, as JSON.
pub fn error_json(file: &std::path::Path, error: &crate::error::Error) -> Value {
    json!({"file": file, "errors": [error.to_json(file)], "animations": Value::Null,
           "warnings": [], "channels": [], "exceeded": 0})
}

/// The whole JSON document.
pub fn document_json(files: Vec<Value>, opts: &InspectOptions) -> Value {
    json!({
        "schema_version": SCHEMA_VERSION,
        "tool": "gltf-resample",
        "version": env!("CARGO_PKG_VERSION"),
        "options": options_json(opts),
        "files": files,
    })
}

/// `--fps` in the table's header: the rate, or `source`.
fn fps_text(fps: Fps) -> String {
    match fps {
        Fps::Rate(r) => num(r),
        Fps::Source => "source".into(),
    }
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
