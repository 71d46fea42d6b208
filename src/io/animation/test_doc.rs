//! A glTF document builder for the animation reader's unit tests: nodes, meshes with and
//! without morph targets, and one animation whose channels and samplers each test adds,
//! every accessor in its own buffer view of one buffer.

use serde_json::{json, Value};

use super::read_animations_in;
use crate::error::{Error, Result, Warning};
use crate::io::accessor::AccessorType;
use crate::options::PointerMode;
use crate::track::AnimationSet;

/// A document under construction: every accessor gets its own 4-aligned buffer view.
pub(super) struct Doc {
    /// The document.
    pub(super) json: Value,
    /// The bytes of its one buffer.
    pub(super) buf: Vec<u8>,
}

impl Doc {
    /// Node 0 without a mesh, node 1 with mesh 0 (2 morph targets), mesh 1 without targets.
    pub(super) fn new() -> Self {
        Doc {
            json: json!({
                "asset": {"version": "2.0"},
                "nodes": [{}, {"mesh": 0}, {"mesh": 1}],
                "meshes": [
                    {"primitives": [{"attributes": {}, "targets": [{}, {}]}]},
                    {"primitives": [{"attributes": {}}]}
                ],
                "accessors": [], "bufferViews": [],
                "animations": [{"channels": [], "samplers": []}]
            }),
            buf: Vec::new(),
        }
    }

    pub(super) fn raw(
        &mut self,
        ty: &str,
        ct: u64,
        normalized: bool,
        count: usize,
        bytes: &[u8],
    ) -> usize {
        let views = self.json["bufferViews"].as_array_mut().unwrap();
        views.push(json!({"buffer": 0, "byteOffset": self.buf.len(), "byteLength": bytes.len()}));
        let view = views.len() - 1;
        self.buf.extend_from_slice(bytes);
        while !self.buf.len().is_multiple_of(4) {
            self.buf.push(0);
        }
        let accs = self.json["accessors"].as_array_mut().unwrap();
        accs.push(json!({"bufferView": view, "componentType": ct, "normalized": normalized, "type": ty, "count": count}));
        accs.len() - 1
    }

    pub(super) fn floats(&mut self, ty: &str, v: &[f32]) -> usize {
        let n = AccessorType::from_gltf(ty).unwrap().components();
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.raw(ty, 5126, false, v.len() / n, &bytes)
    }

    /// Add a sampler and a channel using it; returns the sampler index.
    pub(super) fn channel(
        &mut self,
        target: Value,
        interp: &str,
        times: &[f32],
        ty: &str,
        values: &[f32],
    ) -> usize {
        let input = self.floats("SCALAR", times);
        let output = self.floats(ty, values);
        self.channel_with(target, interp, input, output)
    }

    pub(super) fn channel_with(
        &mut self,
        target: Value,
        interp: &str,
        input: usize,
        output: usize,
    ) -> usize {
        let anim = &mut self.json["animations"][0];
        let samplers = anim["samplers"].as_array_mut().unwrap();
        samplers.push(json!({"input": input, "output": output, "interpolation": interp}));
        let s = samplers.len() - 1;
        anim["channels"]
            .as_array_mut()
            .unwrap()
            .push(json!({"sampler": s, "target": target}));
        s
    }

    /// Read with pointers carried through (`PointerMode::Keep`): the checks every channel gets.
    pub(super) fn read(&self) -> Result<(AnimationSet, Vec<Warning>)> {
        self.read_with(PointerMode::Keep)
    }

    /// Read with pointers interpreted as `mode` says.
    pub(super) fn read_with(&self, mode: PointerMode) -> Result<(AnimationSet, Vec<Warning>)> {
        read_animations_in(&self.json, &[self.buf.clone().into()], mode)
    }

    pub(super) fn err(&self) -> Error {
        self.read().unwrap_err()
    }

    /// The error of reading for the bake (`PointerMode::Bake`).
    pub(super) fn bake_err(&self) -> Error {
        self.read_with(PointerMode::Bake).unwrap_err()
    }
}

/// A translation target on `node`.
pub(super) fn translation(node: usize) -> Value {
    json!({"node": node, "path": "translation"})
}

/// `e` is at `place` and its message contains `msg`.
pub(super) fn assert_err(e: &Error, place: &str, msg: &str) {
    assert_eq!(e.place, place, "{e}");
    assert!(e.message.contains(msg), "wanted '{msg}' in: {e}");
}
