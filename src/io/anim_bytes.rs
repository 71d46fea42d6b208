//! How many bytes of a document are animation data: the figure `bake` reports before and
//! after, so a user sees what a bake costs in size.
//!
//! Counted: every accessor that some `animations[*].samplers[*]` names as its `input` or
//! `output`, each once however many samplers share it, at `count × components × component
//! size` (a VEC3 of floats is 12 bytes an element). Not counted: bufferView strides and
//! alignment padding, the GLB or JSON around the data, the storage of a sparse accessor (it
//! counts as the dense elements it stands for). A reference that names no accessor, or an
//! accessor without a known `type`, `componentType` or `count`, adds nothing: the reader
//! refuses such samplers before a bake, so only a report of a broken document could see it.
//! [`animation_bytes_each`] is the same count per animation (`inspect`'s animation rows).

use std::collections::BTreeSet;

use serde_json::Value;

/// A document's animation bytes, whole ([`animation_bytes`]) and per animation
/// ([`animation_bytes_each`]).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct AnimationBytes {
    /// The whole document's.
    pub total: u64,
    /// Each animation's, in document order.
    pub each: Vec<u64>,
}

impl AnimationBytes {
    /// The counts of `doc`.
    pub fn of(doc: &Value) -> Self {
        AnimationBytes {
            total: animation_bytes(doc),
            each: animation_bytes_each(doc),
        }
    }
}

/// The animation bytes of `doc` (see the module documentation for what is counted).
pub fn animation_bytes(doc: &Value) -> u64 {
    let animations = doc.get("animations").and_then(Value::as_array);
    sum_used(doc, animations.into_iter().flatten())
}

/// The animation bytes of each of `doc`'s animations, in document order: the same count
/// as [`animation_bytes`] over that animation's samplers alone. An accessor that two
/// animations share counts in both, so the figures can add up to more than the document's.
pub fn animation_bytes_each(doc: &Value) -> Vec<u64> {
    let animations = doc.get("animations").and_then(Value::as_array);
    animations
        .into_iter()
        .flatten()
        .map(|a| sum_used(doc, std::iter::once(a)))
        .collect()
}

/// The bytes of every accessor that a sampler of `animations` uses, each once.
fn sum_used<'a>(doc: &Value, animations: impl Iterator<Item = &'a Value>) -> u64 {
    let used: BTreeSet<u64> = animations
        .filter_map(|a| a.get("samplers").and_then(Value::as_array))
        .flatten()
        .flat_map(|s| [s.get("input"), s.get("output")])
        .filter_map(|i| i.and_then(Value::as_u64))
        .collect();
    let accessors = doc.get("accessors").and_then(Value::as_array);
    used.iter()
        .filter_map(|&i| accessors?.get(usize::try_from(i).ok()?))
        .map(accessor_bytes)
        .fold(0u64, u64::saturating_add)
}

/// `count × components × component size` of one accessor; 0 when any is missing or unknown.
fn accessor_bytes(acc: &Value) -> u64 {
    let components: u64 = match acc.get("type").and_then(Value::as_str) {
        Some("SCALAR") => 1,
        Some("VEC2") => 2,
        Some("VEC3") => 3,
        Some("VEC4" | "MAT2") => 4,
        Some("MAT3") => 9,
        Some("MAT4") => 16,
        _ => 0,
    };
    let size: u64 = match acc.get("componentType").and_then(Value::as_u64) {
        Some(5120 | 5121) => 1,
        Some(5122 | 5123) => 2,
        Some(5125 | 5126) => 4,
        _ => 0,
    };
    let count = acc.get("count").and_then(Value::as_u64).unwrap_or(0);
    count.saturating_mul(components).saturating_mul(size)
}

/// `1234` → `1.2 kB` (decimal units, one decimal place).
pub fn human_bytes(n: u64) -> String {
    const UNITS: [&str; 4] = ["kB", "MB", "GB", "TB"];
    if n < 1000 {
        return format!("{n} B");
    }
    let mut v = n as f64 / 1000.0;
    let mut unit = UNITS[0];
    for u in UNITS.iter().skip(1) {
        if v < 1000.0 {
            break;
        }
        v /= 1000.0;
        unit = u;
    }
    format!("{v:.1} {unit}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn shared_accessors_count_once_and_other_accessors_not_at_all() {
        let doc = json!({
            "accessors": [
                {"count": 10, "type": "SCALAR", "componentType": 5126},
                {"count": 10, "type": "VEC3", "componentType": 5126},
                {"count": 10, "type": "VEC4", "componentType": 5122},
                {"count": 1000, "type": "VEC3", "componentType": 5126},
                {"count": 3, "type": "VEC3", "componentType": 5121}
            ],
            "animations": [
                {"samplers": [{"input": 0, "output": 1}, {"input": 0, "output": 2}]},
                {"samplers": [{"input": 0, "output": 4}, {"input": 9, "output": 1}]}
            ]
        });
        // 40 (times, once) + 120 + 80 (int16 VEC4) + 9 (uint8 VEC3, no padding); the mesh
        // accessor 3 and the missing 9 add nothing.
        assert_eq!(animation_bytes(&doc), 40 + 120 + 80 + 9);
        // Per animation, the shared times (accessor 0) count in each.
        assert_eq!(
            animation_bytes_each(&doc),
            vec![40 + 120 + 80, 40 + 9 + 120]
        );
        assert_eq!(animation_bytes(&json!({})), 0);
        assert_eq!(
            animation_bytes(&json!({"animations": [{"samplers": [{"input": 0}]}]})),
            0
        );
    }
}
