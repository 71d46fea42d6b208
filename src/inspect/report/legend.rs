//! What each column of the table means, with its unit: `inspect --explain` prints it, and
//! the review page shows it under its header.

/// Each column's header and what it means, in table order, then the animation rows'.
pub const LEGEND: [(&str, &str); 27] = [
    ("ANIM", "the animation (its name, or its index)"),
    (
        "TARGET",
        "the node (its name, or `node N`), or the KHR_animation_pointer target",
    ),
    (
        "PATH",
        "translation, rotation, scale, weights[N] (N morph targets) or pointer[N]",
    ),
    (
        "UNIT",
        "u, the row's unit: m (glTF's metres), deg (rotation), x (scale factor), w (morph \
         weight), - (a pointer target's own unit)",
    ),
    (
        "INTERP",
        "the source interpolation: LINEAR, STEP or CUBICSPLINE",
    ),
    ("KEYS", "keyframes in the source"),
    ("TIME s", "first and last key time, seconds"),
    (
        "SPACING s",
        "smallest and largest time between two keys, seconds",
    ),
    (
        "VALUES u",
        "rotation: 0..A, the largest angle (degrees) any key turns away from the first key; \
         other kinds: the smallest and largest key component",
    ),
    (
        "KINK u/s",
        "LINEAR sources: the largest jump of velocity at a key (rotation: of angular velocity, \
         deg/s), what an engine plays as a visible hitch",
    ),
    (
        "OVERSHOOT u",
        "how far the smooth curve leaves the range of its keys, and that as a share of the \
         range (vectors; 0 with --overshoot clamp)",
    ),
    (
        "PEAK ACC u/s²",
        "the smooth curve's largest acceleration (rotation: angular, deg/s², sampled)",
    ),
    (
        "C2 JUMP u/s²",
        "the largest jump of acceleration at a key: Catmull-Rom curves are smooth in \
         velocity, not in acceleration",
    ),
    (
        "BAKE ERR u",
        "the largest distance between what an engine plays from the baked samples at --fps \
         and the smooth curve (scale: relative to the scale's size, `rel`)",
    ),
    (
        "MIN FPS",
        "the lowest whole fps whose bake error is within --tolerance (>1000: none up to \
         1000); a row whose bake at --fps is beyond --tolerance is flagged (FLAGS)",
    ),
    (
        "REDUCE",
        "with --reduce: the samples a `bake --reduce` at --tolerance keeps of the samples \
         the bake at --fps writes",
    ),
    (
        "SEAM u",
        "shown for clips that look cyclic or with --ends loop: how far the value at the \
         clip's end is from its start, the pop when it loops (scale: relative)",
    ),
    (
        "SEAM VEL u/s",
        "the jump of velocity across the loop's wrap, on the curve the bake builds (--ends \
         loop makes it 0 where the ends match)",
    ),
    (
        "FLAGS",
        "EXCEEDS <gate>; needs N fps (the bake at --fps is beyond --tolerance), or over at F fps \
         (N fps is within) where a lower rate holds it (the error does not always fall as the \
         rate rises); kept (not baked), constant, \
         sign-flips, non-unit keys, keys<1ms apart, tangent-breaks, scale-crosses-0, \
         weights-leave-[0,1], range-clamped (a pointer property's curve held in its range, \
         as the bake writes it)",
    ),
    ("ANIMATION", "one row per animation"),
    ("DURATION s", "from its first key to its last, seconds"),
    (
        "CHANNELS",
        "channels inspected (after --animation / --channel)",
    ),
    ("KEYS ", "keyframes over those channels"),
    (
        "CYCLIC",
        "yes when most of its animated channels end within their tolerance of where they \
         start: then the seam columns are shown",
    ),
    (
        "OVER TOL",
        "its channels whose bake at --fps is beyond their tolerance",
    ),
    (
        "BYTES",
        "its animation data: the bytes of the accessors its samplers use, each once, as bake \
         counts them (an accessor shared with another animation counts in both)",
    ),
    (
        "BAKED BYTES",
        "the same count after a bake with these options (-: the bake would fail)",
    ),
];

/// The width [`explain`] wraps its meanings to.
const EXPLAIN_WIDTH: usize = 80;

/// The legend as text: one column a line, its meaning wrapped under it.
pub fn explain() -> String {
    let mut out = String::from(
        "Columns of `gltf-resample inspect` (worst channels first; `u` is the row's UNIT):\n\n",
    );
    for (header, meaning) in LEGEND {
        if header.starts_with("ANIMATION") {
            out.push_str("\nThe animation rows:\n\n");
        }
        // The meaning wrapped under itself, so the legend reads in 80 columns.
        let wrapped = super::table::wrap(meaning, EXPLAIN_WIDTH - 15);
        let mut lines = wrapped.lines();
        out.push_str(&format!(
            "  {:<14} {}\n",
            header.trim_end(),
            lines.next().unwrap_or("")
        ));
        for l in lines {
            out.push_str(&format!("{:<15}{l}\n", ""));
        }
    }
    out.push('\n');
    out.push_str(&super::table::wrap(
        "The summary says which gates were set (--max-bake-error, --max-overshoot, \
         --max-kink, --max-seam; exit 1 when one is exceeded), and counts the channels that \
         need more than --fps to stay within --tolerance whether or not a gate is set.",
        EXPLAIN_WIDTH,
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::super::cells::COLUMNS;
    use super::*;

    #[test]
    fn every_column_is_explained() {
        for c in COLUMNS {
            assert!(
                LEGEND.iter().any(|(h, _)| *h == c.header),
                "{} has no legend entry",
                c.header
            );
        }
    }
}
