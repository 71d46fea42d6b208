//! Generator of `fixtures/bad/`: one small malformed or hostile asset per class of input the
//! tool must refuse with one clear error line (`tests/bad_input.rs` runs them), plus a few
//! valid controls (`ok_*`) that prove each bad file has exactly one thing wrong.
//!
//! Every file starts from the same small valid animated document: a node with a mesh of two
//! morph targets, animated by four LINEAR channels (translation, rotation, scale, weights),
//! each sampler with its own input accessor, and accessor `i` always in `bufferViews[i]`:
//!
//! ```text
//! accessors[0..=2]  mesh POSITION and the two morph targets (3 x VEC3)
//! accessors[3], [4] samplers[0]: times, translation (3 keys, VEC3)
//! accessors[5], [6] samplers[1]: times, rotation    (3 keys, VEC4)
//! accessors[7], [8] samplers[2]: times, scale       (3 keys, VEC3)
//! accessors[9], [10] samplers[3]: times, weights    (3 keys x 2 targets, SCALAR)
//! ```
//!
//! Run `cargo run --example make_bad_fixtures` to rewrite `fixtures/bad/` (or pass another
//! folder as the one argument). Output is deterministic: std, serde_json and base64 only, no
//! clock, no randomness. `tests/bad_input.rs` regenerates into a temporary folder and checks
//! the checked-in files are byte-identical, so edit this file, not the fixtures.

use std::path::{Path, PathBuf};

use base64::Engine;
use serde_json::{json, Value};

/// One generated file.
pub struct Fixture {
    /// Path relative to the fixtures folder (`/`-separated).
    pub name: &'static str,
    /// What is wrong with it, for the README.
    pub what: &'static str,
    /// Where the fault is in the document (the place an error should name), for the README.
    pub place: &'static str,
    /// The file's bytes.
    pub bytes: Vec<u8>,
}

const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;

/// Key times shared by every sampler of the base document.
const TIMES: [f32; 3] = [0.0, 0.5, 1.0];

fn f32_bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn u32_bytes(v: &[u32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// Append `data` to `bin` at a 4-byte aligned offset; returns the offset.
fn append(bin: &mut Vec<u8>, data: &[u8]) -> usize {
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let at = bin.len();
    bin.extend_from_slice(data);
    at
}

/// The base document (buffer without `uri`; `byteLength` = the bin's length) and its buffer.
fn base() -> (Value, Vec<u8>) {
    // (data, accessor type, count, min/max for times, is mesh data)
    let positions = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let target0 = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let target1 = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let translation = [0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 2.0, 0.0, 0.0];
    let (s, c) = (0.382_683_43, 0.923_879_5);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let rotation = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, s, c, 0.0, 0.0, h, h];
    let scale = [1.0, 1.0, 1.0, 1.5, 1.5, 1.5, 1.0, 1.0, 1.0];
    let weights = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0];
    let parts: [(&[f32], &str, usize); 11] = [
        (&positions, "VEC3", 3),
        (&target0, "VEC3", 3),
        (&target1, "VEC3", 3),
        (&TIMES, "SCALAR", 3),
        (&translation, "VEC3", 3),
        (&TIMES, "SCALAR", 3),
        (&rotation, "VEC4", 3),
        (&TIMES, "SCALAR", 3),
        (&scale, "VEC3", 3),
        (&TIMES, "SCALAR", 3),
        (&weights, "SCALAR", 6),
    ];
    let mut bin = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    for (i, (data, ty, count)) in parts.iter().enumerate() {
        let bytes = f32_bytes(data);
        let at = append(&mut bin, &bytes);
        let mut view = json!({"buffer": 0, "byteOffset": at, "byteLength": bytes.len()});
        let mut acc = json!({"bufferView": i, "componentType": FLOAT, "count": count, "type": ty});
        if i < 3 {
            view["target"] = json!(ARRAY_BUFFER);
        }
        if i == 0 {
            acc["min"] = json!([0.0, 0.0, 0.0]);
            acc["max"] = json!([1.0, 1.0, 0.0]);
        }
        if *ty == "SCALAR" && i % 2 == 1 {
            // A sampler input: min and max are required.
            acc["min"] = json!([0.0]);
            acc["max"] = json!([1.0]);
        }
        views.push(view);
        accessors.push(acc);
    }
    let paths = ["translation", "rotation", "scale", "weights"];
    let channels: Vec<Value> = paths
        .iter()
        .enumerate()
        .map(|(i, p)| json!({"sampler": i, "target": {"node": 0, "path": p}}))
        .collect();
    let samplers: Vec<Value> = (0..4)
        .map(|i| json!({"input": 3 + 2 * i, "interpolation": "LINEAR", "output": 4 + 2 * i}))
        .collect();
    let doc = json!({
        "asset": {"version": "2.0", "generator": "gltf-resample make_bad_fixtures"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "morpher", "mesh": 0}],
        "meshes": [{
            "primitives": [{
                "attributes": {"POSITION": 0},
                "targets": [{"POSITION": 1}, {"POSITION": 2}]
            }],
            "weights": [0.0, 0.0]
        }],
        "animations": [{"name": "wobble", "channels": channels, "samplers": samplers}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": bin.len()}]
    });
    (doc, bin)
}

/// Set the value at JSON pointer `path`, creating the last key of an object if missing.
fn set(doc: &mut Value, path: &str, v: Value) {
    let (parent, key) = path.rsplit_once('/').unwrap_or(("", path));
    match doc.pointer_mut(parent) {
        Some(Value::Object(m)) => {
            m.insert(key.to_string(), v);
        }
        Some(Value::Array(a)) => match key.parse::<usize>() {
            Ok(i) if i < a.len() => a[i] = v,
            Ok(i) if i == a.len() => a.push(v),
            _ => panic!("bad index {path}"),
        },
        _ => panic!("no parent for {path}"),
    }
}

fn remove(doc: &mut Value, path: &str) {
    let (parent, key) = path.rsplit_once('/').unwrap_or(("", path));
    if let Some(Value::Object(m)) = doc.pointer_mut(parent) {
        m.shift_remove(key);
    }
}

/// `bufferViews[view].byteOffset` of the base layout.
fn view_offset(doc: &Value, view: usize) -> usize {
    doc["bufferViews"][view]["byteOffset"]
        .as_u64()
        .expect("base views have offsets") as usize
}

/// Overwrite float `index` (counting f32s from the view's start) of `view`.
fn put_f32(doc: &Value, bin: &mut [u8], view: usize, index: usize, x: f32) {
    let at = view_offset(doc, view) + 4 * index;
    bin[at..at + 4].copy_from_slice(&x.to_le_bytes());
}

/// Point `view` at a new region holding `data` (appended to the bin).
fn move_view(doc: &mut Value, bin: &mut Vec<u8>, view: usize, data: &[u8]) {
    let at = append(bin, data);
    set(doc, &format!("/bufferViews/{view}/byteOffset"), json!(at));
    set(
        doc,
        &format!("/bufferViews/{view}/byteLength"),
        json!(data.len()),
    );
}

/// Add a bufferView over new data; returns its index.
fn add_view(doc: &mut Value, bin: &mut Vec<u8>, data: &[u8]) -> usize {
    let at = append(bin, data);
    let views = doc["bufferViews"].as_array_mut().expect("views");
    views.push(json!({"buffer": 0, "byteOffset": at, "byteLength": data.len()}));
    views.len() - 1
}

fn data_uri(bin: &[u8]) -> String {
    format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bin)
    )
}

/// The document with the bin embedded as a data: URI (`byteLength` = the bin's length).
fn embedded(mut doc: Value, bin: &[u8]) -> Value {
    set(&mut doc, "/buffers/0/byteLength", json!(bin.len()));
    set(&mut doc, "/buffers/0/uri", json!(data_uri(bin)));
    doc
}

/// The document with buffer 0 at `uri` (`byteLength` = the bin's length).
fn external(mut doc: Value, bin: &[u8], uri: &str) -> Value {
    set(&mut doc, "/buffers/0/byteLength", json!(bin.len()));
    set(&mut doc, "/buffers/0/uri", json!(uri));
    doc
}

fn text(doc: &Value) -> Vec<u8> {
    let mut s = serde_json::to_string_pretty(doc).expect("serializable");
    s.push('\n');
    s.into_bytes()
}

const GLB_MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

fn chunk(kind: u32, data: &[u8], pad: u8) -> Vec<u8> {
    let mut d = data.to_vec();
    while !d.len().is_multiple_of(4) {
        d.push(pad);
    }
    let mut out = Vec::with_capacity(8 + d.len());
    out.extend_from_slice(&(d.len() as u32).to_le_bytes());
    out.extend_from_slice(&kind.to_le_bytes());
    out.extend_from_slice(&d);
    out
}

/// A well-formed GLB of `chunks` (each already framed by [`chunk`]).
fn glb(chunks: &[Vec<u8>]) -> Vec<u8> {
    let body: Vec<u8> = chunks.concat();
    let mut out = Vec::with_capacity(12 + body.len());
    out.extend_from_slice(GLB_MAGIC);
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&((12 + body.len()) as u32).to_le_bytes());
    out.extend_from_slice(&body);
    out
}

fn json_chunk(doc: &Value) -> Vec<u8> {
    let s = serde_json::to_string(doc).expect("serializable");
    chunk(CHUNK_JSON, s.as_bytes(), b' ')
}

fn put_u32(bytes: &mut [u8], at: usize, v: u32) {
    bytes[at..at + 4].copy_from_slice(&v.to_le_bytes());
}

/// Every fixture, in README order.
pub fn fixtures() -> Vec<Fixture> {
    let mut out = Vec::new();
    let mut add = |name, what, place, bytes| {
        out.push(Fixture {
            name,
            what,
            place,
            bytes,
        })
    };
    let (doc, bin) = base();
    let gltf = |doc: Value, bin: &[u8]| text(&embedded(doc, bin));

    // ---- Controls: valid files (they must bake) ----
    add(
        "ok_base.gltf",
        "nothing: the valid base document, buffer as a data: URI",
        "-",
        gltf(doc.clone(), &bin),
    );
    add(
        "ok_external.gltf",
        "nothing: the base document with its buffer in `base.bin`",
        "-",
        text(&external(doc.clone(), &bin, "base.bin")),
    );
    add(
        "base.bin",
        "nothing: the base buffer (used by `ok_external.gltf` and the `../` fixtures)",
        "-",
        bin.clone(),
    );
    let glb_doc = {
        let mut d = doc.clone();
        remove(&mut d, "/buffers/0/uri");
        d
    };
    let ok_glb = glb(&[json_chunk(&glb_doc), chunk(CHUNK_BIN, &bin, 0)]);
    add(
        "ok_base.glb",
        "nothing: the base document as GLB",
        "-",
        ok_glb.clone(),
    );
    {
        let (mut d, mut b) = (doc.clone(), bin.clone());
        let idx = add_view(&mut d, &mut b, &u32_bytes(&[1, 4]));
        let val = add_view(&mut d, &mut b, &f32_bytes(&[0.25, 0.75]));
        set(
            &mut d,
            "/accessors/10/sparse",
            json!({"count": 2, "indices": {"bufferView": idx, "componentType": UNSIGNED_INT},
                   "values": {"bufferView": val}}),
        );
        add(
            "ok_sparse.gltf",
            "nothing: the weights output (accessors[10]) with a valid sparse substitution at indices 1, 4",
            "-",
            gltf(d, &b),
        );
    }

    // ---- Container ----
    add("empty.gltf", "an empty file", "(whole file)", Vec::new());
    add(
        "not_json.gltf",
        "a PNG signature and binary bytes (not UTF-8, not JSON)",
        "(whole file)",
        b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe not json\n".to_vec(),
    );
    {
        let full = gltf(doc.clone(), &bin);
        add(
            "truncated.gltf",
            "the base document cut in the middle",
            "(whole file: JSON syntax, with line/column)",
            full[..full.len() / 2].to_vec(),
        );
    }
    {
        let mut g = ok_glb.clone();
        g[..4].copy_from_slice(b"glTX");
        add("glb_bad_magic.glb", "GLB magic `glTX`", "GLB header", g);
    }
    {
        let mut g = ok_glb.clone();
        put_u32(&mut g, 4, 1);
        add("glb_version1.glb", "GLB version 1", "GLB header", g);
    }
    {
        let mut g = ok_glb.clone();
        let n = g.len() as u32;
        put_u32(&mut g, 8, n + 64);
        add(
            "glb_length_too_long.glb",
            "header length 64 bytes more than the file",
            "GLB header",
            g,
        );
    }
    {
        let mut g = ok_glb.clone();
        let n = g.len() as u32;
        put_u32(&mut g, 8, n - 8);
        add(
            "glb_length_too_short.glb",
            "header length 8 bytes less than the file (cuts into the BIN chunk)",
            "GLB header",
            g,
        );
    }
    let json_len = json_chunk(&glb_doc).len();
    {
        let mut g = ok_glb.clone();
        // The BIN chunk's length field; 12 + json + 0xFFFF_FFF0 also overflows u32 arithmetic.
        put_u32(&mut g, 12 + json_len, 0xFFFF_FFF0);
        add(
            "glb_chunk_past_end.glb",
            "BIN chunk length 0xFFFFFFF0, far past the end of the file (and of u32 arithmetic)",
            "GLB chunk 1",
            g,
        );
    }
    add(
        "glb_no_json_chunk.glb",
        "a GLB whose only chunk is BIN",
        "GLB chunk 0",
        glb(&[chunk(CHUNK_BIN, &bin, 0)]),
    );
    add(
        "glb_bin_short.glb",
        "BIN chunk of 200 bytes, buffers[0].byteLength 300",
        "buffers[0]",
        glb(&[json_chunk(&glb_doc), chunk(CHUNK_BIN, &bin[..200], 0)]),
    );

    // ---- Buffers ----
    {
        let mut d = embedded(doc.clone(), &bin);
        set(&mut d, "/buffers/0/byteLength", json!(bin.len() + 4));
        add(
            "buffer_bytelength_too_big.gltf",
            "data: URI of 300 bytes, byteLength 304",
            "buffers[0]",
            text(&d),
        );
    }
    {
        let mut d = external(doc.clone(), &bin, "base.bin");
        set(&mut d, "/buffers/0/byteLength", json!(bin.len() + 100));
        add(
            "buffer_bytelength_too_big_file.gltf",
            "`base.bin` has 300 bytes, byteLength 400",
            "buffers[0]",
            text(&d),
        );
    }
    {
        let d = external(
            doc.clone(),
            &bin,
            "data:application/octet-stream;base64,@@not*base64!!",
        );
        add(
            "buffer_bad_base64.gltf",
            "data: URI whose payload is not base64",
            "buffers[0].uri",
            text(&d),
        );
    }
    let uri_cases: [(&'static str, &'static str, &'static str); 3] = [
        (
            "buffer_uri_http.gltf",
            "http://example.com/base.bin",
            "an `http://` URI (the tool never fetches)",
        ),
        (
            "buffer_uri_file_scheme.gltf",
            "file:///etc/passwd",
            "a `file:///etc/passwd` URI",
        ),
        (
            "buffer_uri_absolute.gltf",
            "/etc/passwd",
            "an absolute path `/etc/passwd`",
        ),
    ];
    for (name, uri, what) in uri_cases {
        add(
            name,
            what,
            "buffers[0].uri",
            text(&external(doc.clone(), &bin, uri)),
        );
    }
    let escapes: [(&'static str, &'static str, &'static str); 3] = [
        (
            "escape/buffer_dotdot.gltf",
            "../base.bin",
            "`../base.bin`: leaves the asset's folder (the file exists)",
        ),
        (
            "escape/buffer_dotdot_encoded.gltf",
            "%2E%2E/base.bin",
            "`%2E%2E/base.bin`: `../` percent-encoded (the file exists)",
        ),
        (
            "escape/buffer_dotdot_nested.gltf",
            "sub/../../base.bin",
            "`sub/../../base.bin`: leaves the folder through a subfolder (the file exists)",
        ),
    ];
    for (name, uri, what) in escapes {
        add(
            name,
            what,
            "buffers[0].uri",
            text(&external(doc.clone(), &bin, uri)),
        );
    }
    add(
        "buffer_symlink.gltf",
        "buffer `link.bin`; the test copies this file to a temporary folder and makes `link.bin` \
         a symlink to a valid buffer outside it (not checked in: symlinks in git are brittle)",
        "buffers[0].uri",
        text(&external(doc.clone(), &bin, "link.bin")),
    );
    add(
        "buffer_missing_bin.gltf",
        "buffer `missing.bin`, which does not exist",
        "buffers[0].uri",
        text(&external(doc.clone(), &bin, "missing.bin")),
    );

    // ---- Buffer views and accessors ----
    {
        let mut d = doc.clone();
        set(&mut d, "/bufferViews/4/byteOffset", json!(400));
        add(
            "view_offset_past_buffer.gltf",
            "bufferViews[4].byteOffset 400 in a 300-byte buffer",
            "bufferViews[4]",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/bufferViews/4/byteLength", json!(1000));
        add(
            "view_length_past_buffer.gltf",
            "bufferViews[4].byteLength 1000 in a 300-byte buffer",
            "bufferViews[4]",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/bufferViews/4/byteOffset", json!(u64::MAX - 3));
        add(
            "view_offset_overflow.gltf",
            "bufferViews[4].byteOffset 2^64 - 4: offset + length overflows u64",
            "bufferViews[4]",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/bufferViews/4/byteLength", json!(38));
        set(&mut d, "/accessors/4/byteOffset", json!(2));
        add(
            "accessor_misaligned.gltf",
            "float accessors[4] at byteOffset 2 (its view made 2 bytes longer so it still fits)",
            "accessors[4]",
            gltf(d, &bin),
        );
    }
    {
        let (mut d, mut b) = (doc.clone(), bin.clone());
        // The translation keys interleaved at stride 16, so only the stride itself is wrong.
        let tr = [0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 2.0, 0.0, 0.0];
        let mut data = vec![0u8; 44];
        for k in 0..3 {
            data[16 * k..16 * k + 12].copy_from_slice(&f32_bytes(&tr[3 * k..3 * k + 3]));
        }
        move_view(&mut d, &mut b, 4, &data);
        set(&mut d, "/bufferViews/4/byteStride", json!(16));
        add(
            "accessor_bytestride_animation.gltf",
            "bufferViews[4] (translation output) has byteStride 16; the spec allows byteStride \
             only on vertex-attribute views (\"Buffer views with other types of data MUST NOT \
             define byteStride\")",
            "bufferViews[4]",
            gltf(d, &b),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/accessors/3/count", json!(1u64 << 31));
        add(
            "accessor_count_huge.gltf",
            "accessors[3] (samplers[0].input) count 2^31 over a 12-byte view",
            "accessors[3]",
            gltf(d, &bin),
        );
    }
    {
        let (mut d, mut b) = (doc.clone(), bin.clone());
        let idx = add_view(&mut d, &mut b, &u32_bytes(&[0]));
        let val = add_view(&mut d, &mut b, &f32_bytes(&[0.0]));
        set(
            &mut d,
            "/accessors/3",
            json!({"componentType": FLOAT, "count": 1u64 << 31, "type": "SCALAR",
                   "min": [0.0], "max": [1.0],
                   "sparse": {"count": 1, "indices": {"bufferView": idx, "componentType": UNSIGNED_INT},
                              "values": {"bufferView": val}}}),
        );
        add(
            "accessor_count_huge_sparse.gltf",
            "accessors[3] sparse without a bufferView, count 2^31: zero-initialised it would be \
             8 GiB, and no view bounds it",
            "accessors[3]",
            gltf(d, &b),
        );
    }
    for (name, indices, what) in [
        (
            "sparse_indices_out_of_range.gltf",
            [1u32, 9],
            "sparse indices [1, 9] on accessors[10] (count 6)",
        ),
        (
            "sparse_indices_not_increasing.gltf",
            [4u32, 1],
            "sparse indices [4, 1] on accessors[10]",
        ),
    ] {
        let (mut d, mut b) = (doc.clone(), bin.clone());
        let idx = add_view(&mut d, &mut b, &u32_bytes(&indices));
        let val = add_view(&mut d, &mut b, &f32_bytes(&[0.25, 0.75]));
        set(
            &mut d,
            "/accessors/10/sparse",
            json!({"count": 2, "indices": {"bufferView": idx, "componentType": UNSIGNED_INT},
                   "values": {"bufferView": val}}),
        );
        add(name, what, "accessors[10]", gltf(d, &b));
    }
    {
        let (mut d, mut b) = (doc.clone(), bin.clone());
        let tr4 = [0.0, 0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0];
        move_view(&mut d, &mut b, 4, &f32_bytes(&tr4));
        set(&mut d, "/accessors/4/type", json!("VEC4"));
        add(
            "translation_vec4.gltf",
            "translation output accessors[4] is VEC4 (with 48 bytes of data, so it fits)",
            "animations[0].samplers[0].output",
            gltf(d, &b),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/accessors/6/componentType", json!(UNSIGNED_INT));
        add(
            "rotation_unsigned_int.gltf",
            "rotation output accessors[6] has componentType UNSIGNED_INT (5125)",
            "animations[0].samplers[1].output",
            gltf(d, &bin),
        );
    }
    {
        let (mut d, mut b) = (doc.clone(), bin.clone());
        let at = view_offset(&d, 3);
        for (k, v) in [0u16, 1, 2].iter().enumerate() {
            b[at + 2 * k..at + 2 * k + 2].copy_from_slice(&v.to_le_bytes());
        }
        set(&mut d, "/accessors/3/componentType", json!(UNSIGNED_SHORT));
        set(&mut d, "/accessors/3/max", json!([2]));
        add(
            "times_not_float.gltf",
            "samplers[0].input accessors[3] is UNSIGNED_SHORT [0, 1, 2]",
            "animations[0].samplers[0].input",
            gltf(d, &b),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/animations/0/samplers/0/input", json!(99));
        add(
            "sampler_input_missing.gltf",
            "samplers[0].input is accessor 99 (there are 11)",
            "animations[0].samplers[0].input",
            gltf(d, &bin),
        );
    }

    // ---- Animation ----
    {
        let mut b = bin.clone();
        put_f32(&doc, &mut b, 5, 1, 1.0);
        put_f32(&doc, &mut b, 5, 2, 0.5);
        add(
            "times_decreasing.gltf",
            "samplers[1] times [0, 1, 0.5]",
            "animations[0].samplers[1].input",
            gltf(doc.clone(), &b),
        );
    }
    {
        let (mut d, mut b) = (doc.clone(), bin.clone());
        put_f32(&d, &mut b, 5, 2, 0.5);
        set(&mut d, "/accessors/5/max", json!([0.5]));
        add(
            "times_repeated.gltf",
            "samplers[1] times [0, 0.5, 0.5]: increasing, but not strictly",
            "animations[0].samplers[1].input",
            gltf(d, &b),
        );
    }
    {
        let (mut d, mut b) = (doc.clone(), bin.clone());
        put_f32(&d, &mut b, 7, 0, -0.5);
        set(&mut d, "/accessors/7/min", json!([-0.5]));
        add(
            "times_negative.gltf",
            "samplers[2] times [-0.5, 0.5, 1]",
            "animations[0].samplers[2].input",
            gltf(d, &b),
        );
    }
    {
        let mut b = bin.clone();
        put_f32(&doc, &mut b, 9, 1, f32::NAN);
        add(
            "times_nan.gltf",
            "samplers[3] times [0, NaN, 1]",
            "animations[0].samplers[3].input",
            gltf(doc.clone(), &b),
        );
    }
    {
        let mut b = bin.clone();
        put_f32(&doc, &mut b, 4, 3, f32::INFINITY);
        add(
            "value_infinite.gltf",
            "translation key 1 has x = +infinity",
            "animations[0].samplers[0].output",
            gltf(doc.clone(), &b),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/accessors/4/count", json!(2));
        add(
            "output_count_mismatch.gltf",
            "samplers[0]: 3 times, 2 translations",
            "animations[0].samplers[0]",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(
            &mut d,
            "/animations/0/samplers/1/interpolation",
            json!("CUBICSPLINE"),
        );
        add(
            "output_count_cubic.gltf",
            "samplers[1] is CUBICSPLINE with 3 times and 3 rotations (needs 9)",
            "animations[0].samplers[1]",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/accessors/10/count", json!(3));
        add(
            "output_count_weights.gltf",
            "samplers[3]: 3 times, 3 weights for a mesh of 2 morph targets (needs 6)",
            "animations[0].samplers[3]",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(
            &mut d,
            "/animations/0/samplers/0/interpolation",
            json!("CUBICSPLINE"),
        );
        set(&mut d, "/accessors/3/count", json!(1));
        set(&mut d, "/accessors/3/max", json!([0.0]));
        add(
            "cubic_one_key.gltf",
            "samplers[0] CUBICSPLINE with one key (3 outputs: in-tangent, value, out-tangent); \
             the spec asks for at least two",
            "animations[0].samplers[0]",
            gltf(d, &bin),
        );
    }
    {
        let mut b = bin.clone();
        for c in 4..8 {
            put_f32(&doc, &mut b, 6, c, 0.0);
        }
        add(
            "rotation_zero_quaternion.gltf",
            "rotation key 1 is (0, 0, 0, 0)",
            "animations[0].samplers[1].output",
            gltf(doc.clone(), &b),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/animations/0/channels/0/target/node", json!(7));
        add(
            "channel_node_missing.gltf",
            "channels[0] targets node 7 (there is 1)",
            "animations[0].channels[0].target.node",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/animations/0/channels/1/sampler", json!(9));
        add(
            "channel_sampler_missing.gltf",
            "channels[1] uses sampler 9 (there are 4)",
            "animations[0].channels[1].sampler",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/nodes/1", json!({"name": "plain"}));
        set(&mut d, "/scenes/0/nodes", json!([0, 1]));
        set(&mut d, "/animations/0/channels/3/target/node", json!(1));
        add(
            "weights_no_morph_targets.gltf",
            "channels[3] animates the weights of node 1, which has no mesh",
            "animations[0].channels[3]",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(
            &mut d,
            "/animations/0/channels/4",
            json!({"sampler": 2, "target": {"node": 0, "path": "translation"}}),
        );
        add(
            "channel_duplicate_target.gltf",
            "channels[4] animates node 0 translation again (channels[0] already does)",
            "animations[0].channels[4]",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(
            &mut d,
            "/animations/0/samplers/2/interpolation",
            json!("QUADRATIC"),
        );
        add(
            "interpolation_unknown.gltf",
            "samplers[2] interpolation `QUADRATIC`",
            "animations[0].samplers[2].interpolation",
            gltf(d, &bin),
        );
    }

    // ---- KHR_animation_pointer targets that resolve to nothing ----
    // channels[0] (translation, VEC3) retargeted through a pointer to a float3 property.
    for (name, pointer, extra, what) in [
        (
            "pointer_material_missing.gltf",
            "/materials/99/emissiveFactor",
            None,
            "channels[0] points at /materials/99/emissiveFactor; the document has 1 material",
        ),
        (
            "pointer_extension_missing.gltf",
            "/materials/0/extensions/KHR_materials_volume/attenuationColor",
            None,
            "channels[0] points into materials[0]'s KHR_materials_volume, which the material does not have",
        ),
        (
            "pointer_light_missing.gltf",
            "/extensions/KHR_lights_punctual/lights/0/color",
            Some(json!({"KHR_lights_punctual": {"lights": []}})),
            "channels[0] points at lights[0] of KHR_lights_punctual, whose lights array is empty",
        ),
    ] {
        let mut d = doc.clone();
        set(&mut d, "/materials", json!([{"name": "plain"}]));
        set(&mut d, "/extensionsUsed", json!(["KHR_animation_pointer"]));
        if let Some(ext) = extra {
            set(&mut d, "/extensions", ext);
        }
        set(
            &mut d,
            "/animations/0/channels/0/target",
            json!({"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": pointer}}}),
        );
        add(
            name,
            what,
            "animations[0].channels[0].target.extensions.KHR_animation_pointer.pointer",
            gltf(d, &bin),
        );
    }
    {
        let mut d = doc.clone();
        set(&mut d, "/extensionsUsed", json!(["KHR_animation_pointer"]));
        set(
            &mut d,
            "/cameras",
            json!([{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]),
        );
        set(
            &mut d,
            "/animations/0/channels/0/target",
            json!({"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": "/cameras/0/perspective/zfar"}}}),
        );
        add(
            "pointer_property_undefined.gltf",
            "channels[0] points at cameras[0].perspective.zfar, which is absent and has no default",
            "animations[0].channels[0].target.extensions.KHR_animation_pointer.pointer",
            gltf(d, &bin),
        );
    }

    // ---- Required extensions ----
    for (name, ext) in [
        ("ext_meshopt_required.gltf", "EXT_meshopt_compression"),
        ("ext_unknown_required.gltf", "EXT_totally_unknown"),
    ] {
        let mut d = doc.clone();
        set(&mut d, "/extensionsUsed", json!([ext]));
        set(&mut d, "/extensionsRequired", json!([ext]));
        let what = if ext == "EXT_meshopt_compression" {
            "extensionsRequired names EXT_meshopt_compression (compressed views the tool cannot decode)"
        } else {
            "extensionsRequired names EXT_totally_unknown"
        };
        add(name, what, "extensionsRequired", gltf(d, &bin));
    }

    // ---- Limits ----
    {
        let (mut d, mut b) = (doc.clone(), bin.clone());
        put_f32(&d, &mut b, 3, 2, 1.0e7);
        set(&mut d, "/accessors/3/max", json!([1.0e7]));
        add(
            "huge_time_range.gltf",
            "samplers[0] times [0, 0.5, 1e7]: at --fps 1000 the grid needs 10^10 samples \
             (limit 10^8), refused before any work",
            "animations[0]",
            gltf(d, &b),
        );
    }
    {
        // Found by tests/properties.rs: plain tangents across a 1e-45 s gap leave f32's range.
        let (d, mut b) = (doc.clone(), bin.clone());
        put_f32(&d, &mut b, 3, 1, 1e-45);
        add(
            "keys_denormal_apart.gltf",
            "samplers[0] times [0, 1e-45, 1]: with --overshoot allow the curve leaves f32's \
             range (refused, not written as infinities)",
            "animations[0].samplers[0]",
            gltf(d, &b),
        );
    }
    {
        let (mut d, mut b) = (doc.clone(), bin.clone());
        put_f32(&d, &mut b, 3, 2, 99_000.0);
        set(&mut d, "/accessors/3/max", json!([99_000.0]));
        add(
            "huge_baked_bytes.gltf",
            "samplers[0] times [0, 0.5, 99000]: at --fps 1000 the grid (9.9 × 10^7 samples) is \
             under its limit, but 4 channels of 12 floats per sample need 4.75 GB (limit 4 GiB), \
             refused before any grid is allocated",
            "animations",
            gltf(d, &b),
        );
    }
    out
}

/// The README of the fixtures folder.
fn readme(fixtures: &[Fixture]) -> String {
    let mut s = String::from(
        "# fixtures/bad: malformed and hostile inputs\n\n\
         Generated by `cargo run --example make_bad_fixtures`; do not edit by hand \
         (`tests/bad_input.rs` checks these files are exactly what the generator writes).\n\n\
         Each file is the same small valid document (a node with a mesh of 2 morph targets, \
         LINEAR translation/rotation/scale/weights channels; accessor `i` in `bufferViews[i]`, \
         `samplers[k]` reads `accessors[3 + 2k]` and `accessors[4 + 2k]`) with one thing broken. \
         `gltf-resample bake FILE -o OUT` must refuse each with exit code 2 and one line \
         `error: FILE: place: message`, writing nothing. The `ok_*` files are the valid controls.\n\n\
         The place column is where the fault is; the exact substrings the test expects in the \
         error line are in the table at the top of `tests/bad_input.rs`.\n\n\
         | file | what is wrong | place |\n|---|---|---|\n",
    );
    for f in fixtures {
        s.push_str(&format!("| `{}` | {} | `{}` |\n", f.name, f.what, f.place));
    }
    s.push_str(
        "\nThe symlink case is made at test time (a symlink checked into git breaks on \
         Windows checkouts and with `core.symlinks=false`, and a link to a system file such as \
         `/etc/hostname` ties the test to the machine): `buffer_symlink.gltf` is copied into a \
         temporary folder next to a symlink `link.bin` pointing at a valid buffer outside it.\n",
    );
    s
}

/// Write every fixture and the README under `dir`; returns the paths written.
pub fn write_all(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let fixtures = fixtures();
    let mut written = Vec::new();
    let mut files: Vec<(&str, Vec<u8>)> =
        fixtures.iter().map(|f| (f.name, f.bytes.clone())).collect();
    files.push(("README.md", readme(&fixtures).into_bytes()));
    // No end-of-line conversion on checkout (autocrlf would change the bytes under test).
    files.push((".gitattributes", b"* -text\n".to_vec()));
    for (name, bytes) in files {
        let path = dir.join(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)?;
        }
        std::fs::write(&path, bytes)?;
        written.push(path);
    }
    Ok(written)
}

fn main() -> std::process::ExitCode {
    let dir = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/bad"));
    match write_all(&dir) {
        Ok(paths) => {
            println!("wrote {} files to {}", paths.len(), dir.display());
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {}: {e}", dir.display());
            std::process::ExitCode::from(2)
        }
    }
}
