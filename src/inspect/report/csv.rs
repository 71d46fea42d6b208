//! The results as CSV (RFC 4180) for a spreadsheet: one header line, then one line per
//! channel of every file, names whole, numbers as plain decimals in full precision (empty
//! where there is none), units in their own columns.

use std::fmt::Write as _;

use super::super::{ChannelReport, FileInspection};
use super::{error_unit, flags, unit};

/// The header line's fields.
pub const FIELDS: [&str; 32] = [
    "file",
    "animation",
    "animation_name",
    "target",
    "path",
    "kind",
    "unit",
    "interpolation",
    "baked",
    "keys",
    "t0_s",
    "t1_s",
    "spacing_min_s",
    "spacing_max_s",
    "value_min",
    "value_max",
    "angle_from_first_deg",
    "max_kink_per_s",
    "overshoot",
    "peak_acceleration_per_s2",
    "max_c2_jump_per_s2",
    "bake_error",
    "bake_error_unit",
    "bake_error_at_s",
    "min_fps",
    "reduce_kept",
    "tolerance",
    "over_tolerance",
    "seam_value_jump",
    "seam_velocity_jump_per_s",
    "exceeded",
    "flags",
];

/// A field, quoted when it holds a comma, a quote or a line break.
pub fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn number(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map(|x| x.to_string())
        .unwrap_or_default()
}

/// The fields of one channel, in [`FIELDS`] order.
pub fn record(file: &str, r: &ChannelReport) -> Vec<String> {
    let m = &r.metrics;
    let b = m.bake.as_ref();
    let vmin = m.value_min.iter().copied().fold(f64::INFINITY, f64::min);
    let vmax = m
        .value_max
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    vec![
        file.to_string(),
        r.animation.to_string(),
        r.animation_name.clone().unwrap_or_default(),
        r.target_label(),
        r.path.clone(),
        r.kind.name().to_string(),
        unit(r.kind).to_string(),
        r.interpolation.as_gltf().to_string(),
        r.baked.to_string(),
        m.keys.to_string(),
        number(Some(m.time_range.0)),
        number(Some(m.time_range.1)),
        number(m.spacing.map(|s| s.0)),
        number(m.spacing.map(|s| s.1)),
        number(Some(vmin)),
        number(Some(vmax)),
        number(r.angle_from_first),
        number(m.source.max_kink),
        number(m.smooth.as_ref().and_then(|s| s.overshoot)),
        number(m.smooth.as_ref().map(|s| s.peak_acceleration)),
        number(m.smooth.as_ref().map(|s| s.max_c2_jump)),
        number(b.map(|b| b.max_error)),
        b.map(|_| match error_unit(r.kind) {
            "" => unit(r.kind),
            u => u,
        })
        .unwrap_or_default()
        .to_string(),
        number(b.map(|b| b.at_time)),
        b.and_then(|b| b.min_fps.map(|f| f.to_string()))
            .or_else(|| b.map(|_| ">1000".to_string()))
            .unwrap_or_default(),
        b.and_then(|b| b.reduce_kept.map(|k| k.to_string()))
            .unwrap_or_default(),
        number(b.map(|b| b.tolerance)),
        r.over_tolerance().to_string(),
        number(r.seam.map(|s| s.value_jump)),
        number(r.seam.and_then(|s| s.velocity_jump)),
        r.exceeded.join(" "),
        flags(r).join("; "),
    ]
}

/// The header line.
pub fn header() -> String {
    let mut s = FIELDS.join(",");
    s.push('\n');
    s
}

/// One file's lines (no header).
pub fn lines(f: &FileInspection) -> String {
    let file = f.file.to_string_lossy();
    let mut out = String::new();
    for r in &f.channels {
        let rec: Vec<String> = record(&file, r).iter().map(|s| field(s)).collect();
        let _ = writeln!(out, "{}", rec.join(","));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_quoted_only_when_needed() {
        assert_eq!(field("walk"), "walk");
        assert_eq!(field("a, b"), "\"a, b\"");
        assert_eq!(field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }
}
