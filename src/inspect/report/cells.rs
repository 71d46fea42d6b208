//! The columns a person reads, and each channel's cells in them: shared by the terminal
//! table, the Markdown table and the review page, so the three say the same thing.
//!
//! Headers carry units: `u` is the row's UNIT (`m`, `deg`, `x`, `w`, `-`); rotation values
//! are the largest angle from the first key in degrees (see [`angle`](super::super::angle)),
//! and a scale's bake error and seam are relative (`rel` after the number).

use super::super::metrics::Kind;
use super::super::ChannelReport;
use super::{error_cell, flags, num, unit};

/// What a column is for, which decides how the table treats it when space is short.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// A name: shortened in the middle when the table is too wide.
    Name,
    /// A number or a short word: kept whole, right-aligned.
    Figure,
    /// The flags: shortened at the end.
    Flags,
}

/// One column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// The header, with its unit.
    pub header: &'static str,
    /// How the table treats it.
    pub role: Role,
    /// When the table is too wide, columns are hidden from the lowest `keep` up (0: never).
    pub keep: u8,
    /// Only shown with seams (a cyclic clip, or `--ends loop`).
    pub seam: bool,
    /// Only shown when the samples a `--reduce` bake keeps were counted (`inspect --reduce`).
    pub reduce: bool,
}

const fn col(header: &'static str, role: Role, keep: u8) -> Column {
    Column {
        header,
        role,
        keep,
        seam: false,
        reduce: false,
    }
}

/// Every channel column, in order (FLAGS last).
pub const COLUMNS: [Column; 19] = [
    col("ANIM", Role::Name, 0),
    col("TARGET", Role::Name, 0),
    col("PATH", Role::Name, 0),
    col("UNIT", Role::Figure, 0),
    col("INTERP", Role::Figure, 4),
    col("KEYS", Role::Figure, 6),
    col("TIME s", Role::Figure, 3),
    col("SPACING s", Role::Figure, 1),
    col("VALUES u", Role::Figure, 5),
    col("KINK u/s", Role::Figure, 7),
    col("OVERSHOOT u", Role::Figure, 8),
    col("PEAK ACC u/s²", Role::Figure, 2),
    col("C2 JUMP u/s²", Role::Figure, 2),
    col("BAKE ERR u", Role::Figure, 0),
    col("MIN FPS", Role::Figure, 0),
    Column {
        header: "REDUCE",
        role: Role::Figure,
        keep: 9,
        seam: false,
        reduce: true,
    },
    Column {
        header: "SEAM u",
        role: Role::Figure,
        keep: 9,
        seam: true,
        reduce: false,
    },
    Column {
        header: "SEAM VEL u/s",
        role: Role::Figure,
        keep: 9,
        seam: true,
        reduce: false,
    },
    col("FLAGS", Role::Flags, 0),
];

/// The PATH cell: a weights or pointer channel with its component count.
fn path_cell(r: &ChannelReport) -> String {
    if r.kind == Kind::Weights || r.pointer.is_some() {
        format!("{}[{}]", r.path, r.metrics.value_min.len())
    } else {
        r.path.clone()
    }
}

/// The VALUES cell: rotations `0..A` (the largest angle from the first key, degrees), other
/// kinds the smallest and largest key component.
fn values_cell(r: &ChannelReport) -> String {
    if r.kind == Kind::Rotation {
        return match r.angle_from_first {
            Some(a) => format!("0..{}", num(a)),
            None => "-".into(),
        };
    }
    let m = &r.metrics;
    let vmin = m.value_min.iter().copied().fold(f64::INFINITY, f64::min);
    let vmax = m
        .value_max
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    if vmin.is_finite() {
        format!("{}..{}", num(vmin), num(vmax))
    } else {
        "-".into()
    }
}

/// The cells of `r`, one per [`COLUMNS`] entry.
pub fn cells(r: &ChannelReport) -> Vec<String> {
    let m = &r.metrics;
    let dash = || "-".to_string();
    let overshoot = m.smooth.as_ref().and_then(|s| {
        s.overshoot.map(|o| match s.overshoot_share {
            Some(sh) if o > 0.0 => format!("{} ({:.0}%)", num(o), sh * 100.0),
            _ => num(o),
        })
    });
    vec![
        r.animation_label(),
        r.target_label(),
        path_cell(r),
        unit(r.kind).to_string(),
        r.interpolation.as_gltf().to_string(),
        m.keys.to_string(),
        format!("{}..{}", num(m.time_range.0), num(m.time_range.1)),
        m.spacing
            .map(|(a, b)| format!("{}..{}", num(a), num(b)))
            .unwrap_or_else(dash),
        values_cell(r),
        m.source.max_kink.map(num).unwrap_or_else(dash),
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
            .map(|b| error_cell(b.max_error, r.kind))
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
        r.seam
            .map(|s| error_cell(s.value_jump, r.kind))
            .unwrap_or_else(dash),
        r.seam
            .and_then(|s| s.velocity_jump)
            .map(|v| error_cell(v, r.kind))
            .unwrap_or_else(dash),
        flags(r).join(", "),
    ]
}

/// Which of [`COLUMNS`] are shown: the seam columns only with `seams`, REDUCE only with
/// `reduce`.
pub fn shown(seams: bool, reduce: bool) -> Vec<usize> {
    (0..COLUMNS.len())
        .filter(|&c| {
            COLUMNS
                .get(c)
                .is_some_and(|col| (seams || !col.seam) && (reduce || !col.reduce))
        })
        .collect()
}

/// Whether `channels` carry the samples a `--reduce` bake keeps (`inspect --reduce`).
pub fn show_reduce(channels: &[ChannelReport]) -> bool {
    channels.iter().any(|r| {
        r.metrics
            .bake
            .as_ref()
            .is_some_and(|b| b.reduce_kept.is_some())
    })
}

/// The row of `r` as `(column, value)` pairs from UNIT on, as the table shows it, flags
/// last when there are any (for the review page).
pub fn labelled_row(r: &ChannelReport, seams: bool) -> Vec<(String, String)> {
    let cells = cells(r);
    shown(seams, false)
        .into_iter()
        .skip(3)
        .filter_map(|c| {
            let v = cells.get(c)?;
            let h = COLUMNS.get(c)?.header;
            (!(h == "FLAGS" && v.is_empty())).then(|| (h.to_string(), v.clone()))
        })
        .collect()
}
