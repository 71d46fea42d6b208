//! Tests of the writer: a document with a mesh, a skin, images (bufferView, data: URI and
//! external), unknown extensions (of no integers, which leave compaction alone) and extras,
//! and two animations with LINEAR and STEP samplers
//! sharing and not sharing inputs; outputs are read back with serde_json and the `gltf` crate.

use super::*;
use crate::baked::BakedSampler;
use crate::io::source::Container;
use serde_json::json;
use std::fs;

use base64::Engine as _;

/// A 1×1 red PNG, 69 bytes long (not a multiple of 4).
const PNG: &[u8] = b"\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x01\x00\x00\x00\x01\x08\x02\x00\x00\x00\x90\x77\x53\xde\x00\x00\x00\x0c\x49\x44\x41\x54\x78\x9c\x63\xf8\xcf\xc0\x00\x00\x03\x01\x01\x00\xc9\xfe\x92\xef\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82";
/// A 1×1 green PNG, carried as a data: URI.
const PNG2: &[u8] = b"\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x01\x00\x00\x00\x01\x08\x02\x00\x00\x00\x90\x77\x53\xde\x00\x00\x00\x0c\x49\x44\x41\x54\x78\x9c\x63\x60\xf8\xcf\x00\x00\x02\x02\x01\x00\x7b\x09\x81\x78\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82";

fn f32s(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

const POSITIONS: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
const IBM: [f32; 16] = [
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, -2.0, -3.0, 1.0,
];
const T0: [f32; 3] = [0.0, 0.5, 1.0];
const A0S0: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0];
const A0S1: [f32; 9] = [1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 1.0, 1.0, 1.0];
const T1: [f32; 2] = [0.0, 2.0];
const A1S0: [f32; 8] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0];

/// The input: buffer 0 holds geometry, skin and animation data, buffer 1 an image.
fn asset(dir: &Path) -> Asset {
    let mut b0 = Vec::new();
    let mut views = Vec::new();
    fn push(b0: &mut Vec<u8>, views: &mut Vec<Value>, bytes: &[u8]) {
        while !b0.len().is_multiple_of(4) {
            b0.push(0);
        }
        views.push(json!({"buffer": 0, "byteOffset": b0.len(), "byteLength": bytes.len()}));
        b0.extend_from_slice(bytes);
    }
    push(&mut b0, &mut views, &f32s(&POSITIONS)); // view 0
    push(&mut b0, &mut views, &[0, 0, 1, 0, 2, 0]); // view 1: u16 indices
    push(&mut b0, &mut views, &f32s(&IBM)); // view 2
    push(&mut b0, &mut views, &f32s(&T0)); // view 3
    push(&mut b0, &mut views, &f32s(&A0S0)); // view 4
    push(&mut b0, &mut views, &f32s(&A0S1)); // view 5
    push(&mut b0, &mut views, &f32s(&T1)); // view 6
    push(&mut b0, &mut views, &f32s(&A1S0)); // view 7
    views.push(json!({"buffer": 1, "byteLength": PNG.len(), "name": "png view"})); // view 8
    push(&mut b0, &mut views, &[0u8, 0, 0, 0].repeat(3)); // view 9: JOINTS_0 (u8)
    push(&mut b0, &mut views, &f32s(&[1.0, 0.0, 0.0, 0.0].repeat(3))); // view 10: WEIGHTS_0
    push(&mut b0, &mut views, &f32s(&[0.0; 6])); // view 11: TEXCOORD_0
    let b1 = PNG.to_vec();
    let png2 = base64::engine::general_purpose::STANDARD.encode(PNG2);

    let json = json!({
        "asset": {"version": "2.0", "generator": "hand", "copyright": "(c) test",
                  "extras": {"k": [1, 2, 3]}},
        "extensionsUsed": ["EXT_unknown_thing"],
        "extensions": {"EXT_unknown_thing": {"deep": {"x": 1.5, "list": [true, null]}}},
        "scene": 0,
        "scenes": [{"nodes": [0, 1], "extras": {"scene": "extra"}}],
        "nodes": [
            {"name": "body", "mesh": 0, "skin": 0, "extras": {"n": 0}},
            {"name": "joint", "translation": [0.0, 1.0, 0.0],
             "extensions": {"EXT_unknown_thing": {"on": "node"}}}
        ],
        "meshes": [{"primitives": [{
            "attributes": {"POSITION": 0, "JOINTS_0": 8, "WEIGHTS_0": 9, "TEXCOORD_0": 10},
            "indices": 1, "material": 0,
            "extras": {"prim": true}
        }], "name": "tri"}],
        "skins": [{"joints": [1], "inverseBindMatrices": 2}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}},
                       "extensions": {"EXT_unknown_thing": {"m": "one"}}}],
        "textures": [{"source": 0}, {"source": 1}, {"source": 2}],
        "images": [
            {"bufferView": 8, "mimeType": "image/png", "name": "in buffer"},
            {"uri": format!("data:image/png;base64,{png2}"), "name": "data"},
            {"uri": "tex/wood%20grain.png", "name": "external"}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
            {"bufferView": 2, "componentType": 5126, "count": 1, "type": "MAT4"},
            {"bufferView": 3, "componentType": 5126, "count": 3, "type": "SCALAR",
             "min": [0.0], "max": [1.0]},
            {"bufferView": 4, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 5, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 6, "componentType": 5126, "count": 2, "type": "SCALAR",
             "min": [0.0], "max": [2.0]},
            {"bufferView": 7, "componentType": 5126, "count": 2, "type": "VEC4"},
            {"bufferView": 9, "componentType": 5121, "count": 3, "type": "VEC4"},
            {"bufferView": 10, "componentType": 5126, "count": 3, "type": "VEC4"},
            {"bufferView": 11, "componentType": 5126, "count": 3, "type": "VEC2"}
        ],
        "bufferViews": views,
        "buffers": [
            {"byteLength": b0.len(), "uri": "in.bin", "name": "main", "extras": {"b": 0}},
            {"byteLength": b1.len(), "uri": "img.bin"}
        ],
        "animations": [
            {"name": "walk",
             "channels": [
                {"sampler": 0, "target": {"node": 1, "path": "translation"}},
                {"sampler": 1, "target": {"node": 1, "path": "scale"}, "extras": {"c": 1}}
             ],
             "samplers": [
                {"input": 3, "output": 4, "interpolation": "CUBICSPLINE_NOT", "extras": {"keep": "me"}},
                {"input": 3, "output": 5, "interpolation": "STEP"}
             ],
             "extensions": {"EXT_unknown_thing": {"anim": "zero"}}},
            {"channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}}],
             "samplers": [{"output": 7, "input": 6}]}
        ]
    });
    // The first sampler's interpolation is rewritten anyway; make it a legal value.
    let mut json = json;
    json["animations"][0]["samplers"][0]["interpolation"] = json!("LINEAR");
    Asset {
        path: dir.join("in.gltf"),
        dir: dir.to_path_buf(),
        container: Container::Gltf,
        json,
        buffers: vec![b0.into(), b1.into()],
        byte_len: 0,
        warnings: Vec::new(),
    }
}

fn baked() -> Vec<BakedAnimation> {
    let times0: Vec<f32> = (0..=10).map(|i| i as f32 * 0.1).collect();
    let values0: Vec<f32> = times0.iter().flat_map(|&t| [t, 2.0 * t, 3.0 * t]).collect();
    let times1: Vec<f32> = vec![0.0, 0.7, 1.3, 2.0];
    let values1: Vec<f32> = times1
        .iter()
        .flat_map(|&t| {
            let h = t * 0.5;
            [0.0, 0.0, h.sin(), h.cos()]
        })
        .collect();
    vec![
        BakedAnimation {
            index: 0,
            times: times0,
            samplers: vec![BakedSampler {
                sampler: 0,
                accessor_type: "VEC3",
                width: 3,
                values: values0.into(),
                times: None,
                quantized: false,
            }],
        },
        BakedAnimation {
            index: 1,
            times: times1,
            samplers: vec![BakedSampler {
                sampler: 0,
                accessor_type: "VEC4",
                width: 4,
                values: values1.into(),
                times: None,
                quantized: false,
            }],
        },
    ]
}

/// Split a GLB into (JSON, BIN), checking the container on the way.
fn split_glb(glb: &[u8]) -> (Value, Vec<u8>) {
    assert_eq!(&glb[0..4], b"glTF");
    assert_eq!(u32::from_le_bytes(glb[4..8].try_into().unwrap()), 2);
    assert_eq!(
        u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize,
        glb.len()
    );
    assert_eq!(glb.len() % 4, 0);
    let jlen = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    assert_eq!(&glb[16..20], b"JSON");
    assert_eq!(jlen % 4, 0);
    let jbytes = &glb[20..20 + jlen];
    let json: Value = serde_json::from_slice(jbytes).unwrap();
    // Padding is spaces, and the JSON is compact (no newlines).
    let trimmed = serde_json::to_vec(&json).unwrap();
    assert!(jbytes[trimmed.len()..].iter().all(|&b| b == b' '));
    assert!(!jbytes.contains(&b'\n'));
    let rest = &glb[20 + jlen..];
    if rest.is_empty() {
        return (json, Vec::new());
    }
    let blen = u32::from_le_bytes(rest[0..4].try_into().unwrap()) as usize;
    assert_eq!(&rest[4..8], b"BIN\0");
    assert_eq!(blen % 4, 0);
    assert_eq!(rest.len(), 8 + blen);
    let byte_length = json["buffers"][0]["byteLength"].as_u64().unwrap() as usize;
    assert!(byte_length <= blen && blen - byte_length < 4);
    assert!(rest[8 + byte_length..].iter().all(|&b| b == 0));
    assert!(json["buffers"][0].get("uri").is_none());
    (json, rest[8..8 + byte_length].to_vec())
}

/// The bytes of `bufferViews[v]`.
fn view_bytes<'a>(json: &Value, bin: &'a [u8], v: u64) -> &'a [u8] {
    let view = &json["bufferViews"][v as usize];
    assert_eq!(view["buffer"], json!(0));
    let off = view["byteOffset"].as_u64().unwrap_or(0) as usize;
    let len = view["byteLength"].as_u64().unwrap() as usize;
    &bin[off..off + len]
}

/// The floats of a FLOAT accessor (tightly packed).
fn floats(json: &Value, bin: &[u8], a: u64) -> Vec<f32> {
    let acc = &json["accessors"][a as usize];
    assert_eq!(acc["componentType"], json!(5126));
    let bytes = view_bytes(json, bin, acc["bufferView"].as_u64().unwrap());
    let off = acc["byteOffset"].as_u64().unwrap_or(0) as usize;
    bytes[off..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

/// Every accessor and bufferView is referenced by something.
fn assert_no_orphans(json: &Value) {
    let mut doc = json.clone();
    let n_acc = compact::array_len(&doc, "accessors");
    let n_views = compact::array_len(&doc, "bufferViews");
    let mut acc = vec![false; n_acc];
    compact::visit_accessor_refs(&mut doc, &BTreeSet::new(), &mut |v, _, _| {
        acc[v.as_u64().unwrap() as usize] = true;
        Ok(())
    })
    .unwrap();
    let mut views = vec![false; n_views];
    compact::visit_view_refs(&mut doc, &mut |v, _, _| {
        views[v.as_u64().unwrap() as usize] = true;
        Ok(())
    })
    .unwrap();
    assert!(acc.iter().all(|&x| x), "orphan accessor: {acc:?}");
    assert!(views.iter().all(|&x| x), "orphan bufferView: {views:?}");
    for v in json["bufferViews"].as_array().unwrap() {
        assert_eq!(v["buffer"], json!(0));
    }
}

/// Everything that must survive verbatim.
fn assert_untouched(input: &Value, out: &Value) {
    for key in [
        "extensionsUsed",
        "extensions",
        "scene",
        "scenes",
        "nodes",
        "skins",
        "materials",
        "textures",
    ] {
        assert_eq!(input[key], out[key], "{key} changed");
    }
    // The mesh changed only in its renumbered accessors (8, 9, 10 → 5, 6, 7).
    let mut meshes = input["meshes"].clone();
    let attrs = &mut meshes[0]["primitives"][0]["attributes"];
    for (k, v) in [("JOINTS_0", 5), ("WEIGHTS_0", 6), ("TEXCOORD_0", 7)] {
        attrs[k] = json!(v);
    }
    assert_eq!(out["meshes"], meshes);
    let mut asset = input["asset"].clone();
    asset["generator"] = json!(GENERATOR);
    assert_eq!(out["asset"], asset);
    // Key order of `asset` kept, generator in place.
    let keys: Vec<&String> = out["asset"].as_object().unwrap().keys().collect();
    assert_eq!(keys, ["version", "generator", "copyright", "extras"]);
    // Top-level key order kept.
    let keys_in: Vec<&String> = input.as_object().unwrap().keys().collect();
    let keys_out: Vec<&String> = out.as_object().unwrap().keys().collect();
    assert_eq!(keys_in, keys_out);
    let a0 = &out["animations"][0];
    assert_eq!(a0["name"], input["animations"][0]["name"]);
    assert_eq!(a0["channels"], input["animations"][0]["channels"]);
    assert_eq!(a0["extensions"], input["animations"][0]["extensions"]);
    assert_eq!(a0["samplers"][0]["extras"], json!({"keep": "me"}));
    let keys: Vec<&String> = a0["samplers"][0].as_object().unwrap().keys().collect();
    assert_eq!(keys, ["input", "output", "interpolation", "extras"]);
    assert_eq!(
        out["buffers"][0]["extras"],
        json!({"b": 0}),
        "buffer 0's other keys stay"
    );
    assert_eq!(out["buffers"][0]["name"], json!("main"));
    assert_eq!(out["buffers"].as_array().unwrap().len(), 1);
}

/// Baked and kept samplers, mesh and skin bytes, from our own reading of the output.
fn assert_animation_and_data(input: &Asset, json: &Value, bin: &[u8]) {
    let b = baked();
    // Accessors: kept 0,1,2,3,5,8,9,10 → 0..=7; new: 8 (times 0), 9 (out 0), 10 (times 1),
    // 11 (out 1).
    assert_eq!(json["accessors"].as_array().unwrap().len(), 12);
    let s00 = &json["animations"][0]["samplers"][0];
    assert_eq!(s00["interpolation"], json!("LINEAR"));
    let (inp, outp) = (
        s00["input"].as_u64().unwrap(),
        s00["output"].as_u64().unwrap(),
    );
    assert_eq!((inp, outp), (8, 9));
    let ia = &json["accessors"][inp as usize];
    assert_eq!(ia["type"], json!("SCALAR"));
    assert_eq!(ia["count"], json!(11));
    assert_eq!(ia["min"], json!([0.0]));
    assert_eq!(ia["max"], json!([f64::from(1.0f32)]));
    assert_eq!(floats(json, bin, inp), b[0].times);
    let oa = &json["accessors"][outp as usize];
    assert_eq!(
        (oa["type"].clone(), oa["count"].clone()),
        (json!("VEC3"), json!(11))
    );
    assert_eq!(floats(json, bin, outp), b[0].samplers[0].values);

    // The STEP sampler kept its (shared, original) input and its output.
    let s01 = &json["animations"][0]["samplers"][1];
    assert_eq!(
        s01,
        &json!({"input": 3, "output": 4, "interpolation": "STEP"})
    );
    assert_eq!(floats(json, bin, 3), T0);
    assert_eq!(floats(json, bin, 4), A0S1);
    assert_eq!(json["accessors"][3]["max"], json!([1.0]));

    let s10 = &json["animations"][1]["samplers"][0];
    assert_eq!(
        s10,
        &json!({"output": 11, "input": 10, "interpolation": "LINEAR"})
    );
    let ia = &json["accessors"][10];
    assert_eq!(ia["count"], json!(4));
    assert_eq!(ia["min"], json!([0.0]));
    assert_eq!(ia["max"], json!([2.0]));
    assert_eq!(json["accessors"][11]["count"], json!(4));
    assert_eq!(json["accessors"][11]["type"], json!("VEC4"));
    assert_eq!(floats(json, bin, 11), b[1].samplers[0].values);
    // min/max round-trip to the exact f32.
    let t = 0.7f32;
    assert_eq!(json!(f64::from(t)).as_f64().unwrap() as f32, t);

    // Mesh, skin and image bytes verbatim.
    let src = &input.buffers[0];
    let vin = |v: usize| {
        let view = &input.json["bufferViews"][v];
        let off = view["byteOffset"].as_u64().unwrap_or(0) as usize;
        let len = view["byteLength"].as_u64().unwrap() as usize;
        &src[off..off + len]
    };
    assert_eq!(view_bytes(json, bin, 0), vin(0));
    assert_eq!(view_bytes(json, bin, 1), vin(1));
    assert_eq!(view_bytes(json, bin, 2), vin(2));
    assert_eq!(floats(json, bin, 0), POSITIONS);
    assert_eq!(floats(json, bin, 2), IBM);
    let img = json["images"][0]["bufferView"].as_u64().unwrap();
    assert_eq!(view_bytes(json, bin, img), PNG);
    assert_eq!(json["images"][0]["name"], json!("in buffer"));
    assert_eq!(json["bufferViews"][img as usize]["name"], json!("png view"));
    // 4-byte aligned views, no stride/target on new ones.
    for (i, v) in json["bufferViews"].as_array().unwrap().iter().enumerate() {
        assert_eq!(v["byteOffset"].as_u64().unwrap() % 4, 0, "view {i}");
    }
    // Kept views 0,1,2,3,5,8,9,10,11 → 0..=8; the new ones follow.
    for v in &json["bufferViews"].as_array().unwrap()[9..] {
        assert!(v.get("byteStride").is_none() && v.get("target").is_none());
    }
}

#[test]
fn glb_output_is_complete_and_compact() {
    let dir = tempfile::tempdir().unwrap();
    let a = asset(dir.path());
    let out = dir.path().join("out.glb");
    let enc = encode(&a, &baked(), &out, OutputFormat::Glb).unwrap();
    assert_eq!(enc.files.len(), 1);
    assert_eq!(enc.files[0].0, out);
    let (json, bin) = split_glb(&enc.files[0].1.to_vec());
    assert_untouched(&a.json, &json);
    assert_animation_and_data(&a, &json, &bin);
    assert_no_orphans(&json);
    // The data: image moved into the BIN chunk.
    let im = &json["images"][1];
    assert!(im.get("uri").is_none());
    assert_eq!(im["mimeType"], json!("image/png"));
    assert_eq!(im["name"], json!("data"));
    assert_eq!(
        view_bytes(&json, &bin, im["bufferView"].as_u64().unwrap()),
        PNG2
    );
    // The external image stays relative (same folder), and is reported missing.
    assert_eq!(json["images"][2]["uri"], json!("tex/wood%20grain.png"));
    assert_eq!(enc.warnings.len(), 1);
    assert_eq!(enc.warnings[0].place, "images[2].uri");
    assert!(enc.warnings[0].message.starts_with("file not found: "));
    assert!(enc.warnings[0].message.ends_with("wood grain.png"));

    // An independent reader agrees.
    let g = gltf::Gltf::from_slice(&enc.files[0].1.to_vec()).expect("gltf crate reads our GLB");
    let blob = g.blob.clone().expect("BIN chunk");
    assert_eq!(blob.len() % 4, 0);
    let mesh = g.meshes().next().unwrap();
    let prim = mesh.primitives().next().unwrap();
    let reader = prim.reader(|_| Some(&blob[..bin.len()]));
    let pos: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
    assert_eq!(pos.concat(), POSITIONS);
    let idx: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
    assert_eq!(idx, [0, 1, 2]);
    let skin = g.skins().next().unwrap();
    let ibm: Vec<[[f32; 4]; 4]> = skin
        .reader(|_| Some(&blob[..bin.len()]))
        .read_inverse_bind_matrices()
        .unwrap()
        .collect();
    assert_eq!(ibm[0].concat(), IBM);
    let anim = g.animations().next().unwrap();
    let ch = anim.channels().nth(1).unwrap();
    assert_eq!(
        ch.sampler().interpolation(),
        gltf::animation::Interpolation::Step
    );
    let times: Vec<f32> = ch
        .reader(|_| Some(&blob[..bin.len()]))
        .read_inputs()
        .unwrap()
        .collect();
    assert_eq!(times, T0);
}

#[test]
fn an_unknown_extension_with_integers_keeps_every_index() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = asset(dir.path());
    // It may mean accessor 4, the old output of the replaced sampler 0 that compaction
    // would remove (and accessors 5.. would shift under it).
    a.json["animations"][0]["extensions"]["EXT_unknown_thing"] = json!({"acc": 4});
    let out = dir.path().join("out.glb");
    let enc = encode(&a, &baked(), &out, OutputFormat::Glb).unwrap();
    let (json, bin) = split_glb(&enc.files[0].1.to_vec());
    let w = enc
        .warnings
        .iter()
        .find(|w| w.place == "animations[0].extensions.EXT_unknown_thing")
        .expect("a warning names the extension");
    assert!(
        w.message.contains("the 3 accessors and 3 bufferViews"),
        "{}",
        w.message
    );
    // Every input accessor keeps its index and its data; the baked ones come after.
    let n = a.json["accessors"].as_array().unwrap().len();
    assert_eq!(json["accessors"].as_array().unwrap().len(), n + 4);
    for i in 0..n {
        let (before, after) = (&a.json["accessors"][i], &json["accessors"][i]);
        assert_eq!(before["count"], after["count"], "accessor {i}");
        assert_eq!(before["type"], after["type"], "accessor {i}");
    }
    assert_eq!(floats(&json, &bin, 4), floats(&a.json, &a.buffers[0], 4));
    assert_eq!(
        json["animations"][0]["extensions"]["EXT_unknown_thing"],
        json!({"acc": 4})
    );
    let s00 = &json["animations"][0]["samplers"][0];
    assert_eq!(s00["output"].as_u64(), Some(n as u64 + 1));

    // The same document with the extension's integer spelled as a string compacts.
    a.json["animations"][0]["extensions"]["EXT_unknown_thing"] = json!({"acc": "4"});
    let enc = encode(&a, &baked(), &out, OutputFormat::Glb).unwrap();
    let (json, _) = split_glb(&enc.files[0].1.to_vec());
    assert_eq!(json["accessors"].as_array().unwrap().len(), n + 4 - 3);
    assert!(enc.warnings.iter().all(|w| w.place.starts_with("images")));
}

#[test]
fn gltf_output_has_bin_beside_it_and_keeps_data_images() {
    let dir = tempfile::tempdir().unwrap();
    let a = asset(dir.path());
    let out = dir.path().join("my walk.gltf");
    let enc = encode(&a, &baked(), &out, OutputFormat::Gltf).unwrap();
    assert_eq!(enc.files.len(), 2);
    assert_eq!(enc.files[0].0, out);
    assert_eq!(enc.files[1].0, dir.path().join("my walk.bin"));
    let text = &enc.files[0].1.to_vec();
    assert!(text.ends_with(b"}\n"));
    assert!(text.contains(&b'\n'), "pretty JSON");
    let json: Value = serde_json::from_slice(text).unwrap();
    let bin = enc.files[1].1.to_vec();
    assert_eq!(json["buffers"][0]["uri"], json!("my%20walk.bin"));
    assert_eq!(json["buffers"][0]["byteLength"], json!(bin.len()));
    assert_untouched(&a.json, &json);
    assert_animation_and_data(&a, &json, &bin);
    assert_no_orphans(&json);
    assert_eq!(json["images"][1], a.json["images"][1]);
    let g = gltf::Gltf::from_slice(text).expect("gltf crate reads our .gltf");
    assert_eq!(g.animations().count(), 2);
    assert!(g.blob.is_none());
}

#[test]
fn embedded_output_is_one_file_with_the_same_buffer() {
    let dir = tempfile::tempdir().unwrap();
    let a = asset(dir.path());
    let bin = encode(&a, &baked(), &dir.path().join("x.gltf"), OutputFormat::Gltf)
        .unwrap()
        .files[1]
        .1
        .clone();
    let enc = encode(
        &a,
        &baked(),
        &dir.path().join("e.gltf"),
        OutputFormat::Embedded,
    )
    .unwrap();
    assert_eq!(enc.files.len(), 1);
    let json: Value = serde_json::from_slice(&enc.files[0].1.to_vec()).unwrap();
    let u = json["buffers"][0]["uri"].as_str().unwrap();
    let data = uri::parse_data_uri(u).unwrap();
    assert_eq!(data.mime, "application/octet-stream");
    assert_eq!(data.bytes, bin.to_vec());
    assert_animation_and_data(&a, &json, &data.bytes);
    gltf::Gltf::from_slice(&enc.files[0].1.to_vec()).expect("gltf crate reads embedded output");
}

#[test]
fn same_inputs_give_identical_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let a = asset(dir.path());
    for (name, format) in [
        ("o.glb", OutputFormat::Glb),
        ("o.gltf", OutputFormat::Gltf),
        ("o.gltf", OutputFormat::Embedded),
    ] {
        let out = dir.path().join(name);
        let x = encode(&a, &baked(), &out, format).unwrap();
        let y = encode(&a.clone(), &baked(), &out, format).unwrap();
        assert_eq!(x.files, y.files);
    }
}

#[test]
fn external_images_stay_reachable_from_another_folder() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in");
    fs::create_dir_all(input.join("tex")).unwrap();
    fs::write(input.join("tex").join("wood grain.png"), PNG).unwrap();
    let a = asset(&input);
    let out_dir = dir.path().join("out").join("deep");
    fs::create_dir_all(&out_dir).unwrap();
    let enc = encode(&a, &baked(), &out_dir.join("o.glb"), OutputFormat::Glb).unwrap();
    assert!(enc.warnings.is_empty(), "{:?}", enc.warnings);
    let (json, _) = split_glb(&enc.files[0].1.to_vec());
    assert_eq!(
        json["images"][2]["uri"],
        json!("../../in/tex/wood%20grain.png")
    );
    // Resolving it from the output's folder finds the file.
    let back = uri::percent_decode(json["images"][2]["uri"].as_str().unwrap()).unwrap();
    assert_eq!(fs::read(out_dir.join(back)).unwrap(), PNG);

    // Same folder: the uri is kept as written.
    let enc = encode(&a, &baked(), &input.join("o.gltf"), OutputFormat::Gltf).unwrap();
    assert!(enc.warnings.is_empty());
    let json: Value = serde_json::from_slice(&enc.files[0].1.to_vec()).unwrap();
    assert_eq!(json["images"][2]["uri"], json!("tex/wood%20grain.png"));
}

#[test]
fn glb_without_buffers_has_no_bin_chunk() {
    let a = Asset {
        path: PathBuf::from("in.gltf"),
        dir: PathBuf::from("."),
        container: Container::Gltf,
        json: json!({"asset": {"version": "2.0"}, "nodes": [{"name": "n"}],
                     "buffers": [{"byteLength": 4, "uri": "x.bin"}]}),
        buffers: vec![vec![1, 2, 3, 4].into()],
        byte_len: 0,
        warnings: Vec::new(),
    };
    let enc = encode(&a, &[], Path::new("o.glb"), OutputFormat::Glb).unwrap();
    let (json, bin) = split_glb(&enc.files[0].1.to_vec());
    assert!(bin.is_empty());
    assert_eq!(
        json,
        json!({"asset": {"version": "2.0", "generator": GENERATOR}, "nodes": [{"name": "n"}]})
    );
    assert_eq!(
        enc.files[0].1.to_vec().len(),
        20 + json_len(&enc.files[0].1.to_vec())
    );
    let enc = encode(&a, &[], Path::new("o.gltf"), OutputFormat::Gltf).unwrap();
    assert_eq!(enc.files.len(), 1, "no .bin when there is no data");
}

fn json_len(glb: &[u8]) -> usize {
    u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize
}

#[test]
fn unaligned_views_keep_their_offset_modulo_4() {
    // A view starting at byte 2 with an accessor at byteOffset 2 inside it: moving the view
    // to a multiple of 4 would misalign the float accessor.
    let mut b0 = vec![9u8, 9];
    b0.extend_from_slice(&[7, 7]);
    b0.extend_from_slice(&1.5f32.to_le_bytes());
    let a = Asset {
        path: PathBuf::from("in.gltf"),
        dir: PathBuf::from("."),
        container: Container::Gltf,
        json: json!({
            "asset": {"version": "2.0"},
            "accessors": [{"bufferView": 1, "byteOffset": 2, "componentType": 5126,
                           "count": 1, "type": "SCALAR"}],
            "bufferViews": [{"buffer": 0, "byteLength": 1},
                            {"buffer": 0, "byteOffset": 2, "byteLength": 6}],
            "buffers": [{"byteLength": 8}],
            "meshes": [{"primitives": [{"attributes": {"_X": 0}}]}]
        }),
        buffers: vec![b0.into()],
        byte_len: 0,
        warnings: Vec::new(),
    };
    let enc = encode(&a, &[], Path::new("o.glb"), OutputFormat::Glb).unwrap();
    let (json, bin) = split_glb(&enc.files[0].1.to_vec());
    assert_eq!(json["bufferViews"][1]["byteOffset"], json!(2));
    assert_eq!(floats(&json, &bin, 0), [1.5]);
}

#[test]
fn odd_documents_give_placed_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.glb");
    let mut a = asset(dir.path());
    a.json["meshes"][0]["primitives"][0]["indices"] = json!(99);
    let e = encode(&a, &baked(), &out, OutputFormat::Glb).unwrap_err();
    assert_eq!(e.kind, crate::ErrorKind::Input);
    assert_eq!(e.place, "meshes[0].primitives[0].indices");
    assert_eq!(e.message, "accessor 99 does not exist");

    let mut a = asset(dir.path());
    a.json["bufferViews"][0]["byteLength"] = json!(100_000);
    let e = encode(&a, &baked(), &out, OutputFormat::Glb).unwrap_err();
    assert_eq!(e.place, "bufferViews[0]");

    let mut a = asset(dir.path());
    a.json["bufferViews"][0]["buffer"] = json!(5);
    let e = encode(&a, &baked(), &out, OutputFormat::Glb).unwrap_err();
    assert_eq!(e.place, "bufferViews[0].buffer");
    assert_eq!(e.message, "buffer 5 does not exist");

    let a = asset(dir.path());
    let mut b = baked();
    b[1].samplers[0].sampler = 3;
    let e = encode(&a, &b, &out, OutputFormat::Glb).unwrap_err();
    assert_eq!(e.place, "animations[1].samplers[3]");

    let mut b = baked();
    let short = &b[0].samplers[0].values;
    b[0].samplers[0].values = short[..short.len() - 1].to_vec().into();
    let e = encode(&a, &b, &out, OutputFormat::Glb).unwrap_err();
    assert_eq!(e.place, "animations[0].samplers[0]");

    let mut b = baked();
    b[0].times.clear();
    assert!(encode(&a, &b, &out, OutputFormat::Glb).is_err());

    // A value that is not finite is refused, naming its sampler: the second animation's
    // here, after the first animation's finite one; then the first's before the second's.
    for (bad, place) in [
        (1, "animations[1].samplers[0]"),
        (0, "animations[0].samplers[0]"),
    ] {
        let mut b = baked();
        let mut v = b[bad].samplers[0].values.to_vec();
        v[2] = f32::NAN;
        b[bad].samplers[0].values = v.into();
        let mut other = b[1].samplers[0].values.to_vec();
        if bad == 0 {
            other[0] = f32::INFINITY;
            b[1].samplers[0].values = other.into();
        }
        let e = encode(&a, &b, &out, OutputFormat::Glb).unwrap_err();
        assert_eq!(e.place, place);
        assert_eq!(e.message, "baked output values are not finite");
    }

    let mut a = asset(dir.path());
    a.json["bufferViews"][3]["extensions"] =
        json!({"EXT_meshopt_compression": {"buffer": 7, "byteLength": 4}});
    let e = encode(&a, &baked(), &out, OutputFormat::Glb).unwrap_err();
    assert_eq!(
        e.place,
        "bufferViews[3].extensions.EXT_meshopt_compression.buffer"
    );
    assert_eq!(e.message, "buffer 7 does not exist");

    let mut a = asset(dir.path());
    a.json = json!([1, 2]);
    assert!(encode(&a, &[], &out, OutputFormat::Glb).is_err());
}

#[test]
fn weights_count_is_times_times_width() {
    let dir = tempfile::tempdir().unwrap();
    let a = asset(dir.path());
    let mut b = baked();
    b[1].samplers[0] = BakedSampler {
        sampler: 0,
        accessor_type: "SCALAR",
        width: 2,
        values: vec![0.0, 1.0, 0.5, 0.5, 1.0, 0.0, 0.25, 0.75].into(),
        times: None,
        quantized: false,
    };
    let enc = encode(&a, &b, &dir.path().join("o.glb"), OutputFormat::Glb).unwrap();
    let (json, bin) = split_glb(&enc.files[0].1.to_vec());
    assert_eq!(json["accessors"][11]["count"], json!(8));
    assert_eq!(json["accessors"][11]["type"], json!("SCALAR"));
    assert_eq!(floats(&json, &bin, 11), b[1].samplers[0].values);
}

#[test]
fn an_encoding_round_trips_through_write_atomic() {
    let dir = tempfile::tempdir().unwrap();
    let a = asset(dir.path());
    let out = dir.path().join("r.glb");
    let enc = encode(&a, &baked(), &out, OutputFormat::Glb).unwrap();
    write_atomic(&enc).unwrap();
    assert_eq!(fs::read(&out).unwrap(), enc.files[0].1.to_vec());
    // Debug shows paths and sizes, not megabytes of bytes.
    let shown = format!("{enc:?}");
    assert!(shown.contains("r.glb") && shown.len() < 300, "{shown}");
}

/// Not a check: writes the fixture's outputs to `$GLTF_RESAMPLE_DUMP` for a manual run of
/// the Khronos validator (`node tests/validator/validate.mjs DIR/*.gl*`).
#[test]
#[ignore]
fn dump_outputs_for_the_validator() {
    let Some(dir) = std::env::var_os("GLTF_RESAMPLE_DUMP").map(PathBuf::from) else {
        return;
    };
    let input = dir.join("in");
    fs::create_dir_all(input.join("tex")).unwrap();
    fs::write(input.join("tex").join("wood grain.png"), PNG).unwrap();
    let a = asset(&input);
    fs::write(
        input.join("in.gltf"),
        serde_json::to_vec_pretty(&a.json).unwrap(),
    )
    .unwrap();
    fs::write(input.join("in.bin"), &a.buffers[0]).unwrap();
    fs::write(input.join("img.bin"), &a.buffers[1]).unwrap();
    for (name, format) in [
        ("out.glb", OutputFormat::Glb),
        ("out.gltf", OutputFormat::Gltf),
        ("embedded.gltf", OutputFormat::Embedded),
    ] {
        let enc = encode(&a, &baked(), &dir.join(name), format).unwrap();
        write_atomic(&enc).unwrap();
    }
}

#[test]
fn outputs_never_overwrite_files_the_input_uses() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = asset(dir.path());
    a.path = dir.path().join("a.gltf");
    fs::write(dir.path().join("in.bin"), b"input buffer").unwrap();
    // `in.gltf` as output would write `in.bin`, a.gltf's buffer 0.
    let e = encode(
        &a,
        &baked(),
        &dir.path().join("in.gltf"),
        OutputFormat::Gltf,
    )
    .unwrap_err();
    assert_eq!(e.kind, crate::ErrorKind::Usage);
    assert!(e.message.contains("buffers[0].uri"), "{}", e.message);
    // A .bin that would replace the input file itself.
    let mut b = asset(dir.path());
    b.path = dir.path().join("x.bin");
    fs::write(&b.path, b"x").unwrap();
    let e = encode(&b, &baked(), &dir.path().join("x.gltf"), OutputFormat::Gltf).unwrap_err();
    assert!(e.message.contains("the input file"), "{}", e.message);
    // Embedded output writes no .bin: fine.
    encode(
        &a,
        &baked(),
        &dir.path().join("in.gltf"),
        OutputFormat::Embedded,
    )
    .unwrap();
}

#[test]
fn numbers_survive_verbatim() {
    // Numbers the default serde_json parser reads 1 ULP off (it needs `float_roundtrip`).
    let text = r#"{"asset": {"version": "2.0"}, "nodes": [{"translation":
        [9.754608154296875, 0.18540644645690918, 29.236623764038086],
        "rotation": [-0.00015345455876803163, 0.014013739873997781, 0.0, 0.9998484004655261],
        "extras": {"big": 18446744073709551615, "neg": -3, "tiny": 5e-324}}]}"#;
    let a = Asset {
        path: PathBuf::from("in.gltf"),
        dir: PathBuf::from("."),
        container: Container::Gltf,
        json: serde_json::from_str(text).unwrap(),
        buffers: Vec::new(),
        byte_len: 0,
        warnings: Vec::new(),
    };
    let enc = encode(&a, &[], Path::new("o.gltf"), OutputFormat::Gltf).unwrap();
    let out = String::from_utf8(enc.files[0].1.to_vec()).unwrap();
    for n in [
        "9.754608154296875",
        "0.18540644645690918",
        "29.236623764038086",
        "-0.00015345455876803163",
        "0.014013739873997781",
        "0.9998484004655261",
        "18446744073709551615",
        "-3",
        "5e-324",
    ] {
        assert!(out.contains(n), "{n} not in {out}");
    }
}

#[test]
fn odd_images_are_kept_as_they_are() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = asset(dir.path());
    let gif = base64::engine::general_purpose::STANDARD.encode(b"GIF89a....");
    a.json["images"] = json!([
        {"bufferView": 8, "mimeType": "image/png"},
        {"uri": format!("data:application/octet-stream;base64,{gif}")},
        {"uri": "data:image/png,not-base64"},
        {"uri": "https://example.com/a.png"},
        {"uri": "/abs/a.png"},
        {"uri": "bad%zz.png"},
        // No media type in the URI, but a declared mimeType: moved.
        {"uri": format!("data:;base64,{}", base64::engine::general_purpose::STANDARD.encode(PNG2)),
         "mimeType": "image/png"}
    ]);
    let out_dir = dir.path().join("elsewhere");
    fs::create_dir(&out_dir).unwrap();
    let enc = encode(&a, &baked(), &out_dir.join("o.glb"), OutputFormat::Glb).unwrap();
    let (json, bin) = split_glb(&enc.files[0].1.to_vec());
    for i in 1..6 {
        assert_eq!(json["images"][i], a.json["images"][i], "image {i}");
    }
    let places: Vec<&str> = enc.warnings.iter().map(|w| w.place.as_str()).collect();
    assert_eq!(places, ["images[1].uri", "images[2].uri", "images[5].uri"]);
    let im = &json["images"][6];
    assert_eq!(im["mimeType"], json!("image/png"));
    assert_eq!(
        view_bytes(&json, &bin, im["bufferView"].as_u64().unwrap()),
        PNG2
    );
    assert_no_orphans(&json);
}

#[test]
fn glb_input_to_gltf_output_gets_a_bin_uri() {
    let a = Asset {
        path: PathBuf::from("in.glb"),
        dir: PathBuf::from("."),
        container: Container::Glb,
        json: json!({"asset": {"version": "2.0"},
                     "buffers": [{"byteLength": 5, "name": "bin chunk"}],
                     "bufferViews": [{"buffer": 0, "byteLength": 5}],
                     "images": [{"bufferView": 0, "mimeType": "image/png"}]}),
        buffers: vec![vec![1, 2, 3, 4, 5].into()],
        byte_len: 0,
        warnings: Vec::new(),
    };
    let enc = encode(&a, &[], Path::new("o.gltf"), OutputFormat::Gltf).unwrap();
    let json: Value = serde_json::from_slice(&enc.files[0].1.to_vec()).unwrap();
    assert_eq!(
        json["buffers"],
        json!([{"uri": "o.bin", "byteLength": 5, "name": "bin chunk"}])
    );
    let keys: Vec<&String> = json["buffers"][0].as_object().unwrap().keys().collect();
    assert_eq!(keys, ["uri", "byteLength", "name"]);
    assert_eq!(enc.files[1].0, PathBuf::from("o.bin"));
    assert_eq!(enc.files[1].1.to_vec(), vec![1, 2, 3, 4, 5]);
    // And back to a GLB: no uri, BIN padded to 8.
    let enc = encode(&a, &[], Path::new("o.glb"), OutputFormat::Glb).unwrap();
    let (json, bin) = split_glb(&enc.files[0].1.to_vec());
    assert_eq!(
        json["buffers"],
        json!([{"byteLength": 5, "name": "bin chunk"}])
    );
    assert_eq!(bin, [1, 2, 3, 4, 5]);
}

#[test]
fn the_format_an_asset_is_in() {
    let mut a = asset(Path::new("."));
    assert_eq!(OutputFormat::of_asset(&a), OutputFormat::Gltf);
    a.json["buffers"] =
        json!([{"byteLength": 1, "uri": "data:application/octet-stream;base64,AA=="}]);
    assert_eq!(OutputFormat::of_asset(&a), OutputFormat::Embedded);
    a.container = Container::Glb;
    assert_eq!(OutputFormat::of_asset(&a), OutputFormat::Glb);
    assert_eq!(OutputFormat::Embedded.name(), "embedded");
}

#[test]
fn meshopt_views_keep_their_compressed_bytes() {
    // A view whose uncompressed data is in buffer 0 and whose "compressed" copy is in buffer 1
    // (the extension is optional, so both are real data).
    let a = Asset {
        path: PathBuf::from("in.gltf"),
        dir: PathBuf::from("."),
        container: Container::Gltf,
        json: json!({
            "asset": {"version": "2.0"},
            "extensionsUsed": ["EXT_meshopt_compression"],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 1, "type": "SCALAR"}],
            "bufferViews": [{"buffer": 0, "byteOffset": 4, "byteLength": 4,
                "extensions": {"EXT_meshopt_compression": {
                    "buffer": 1, "byteOffset": 1, "byteLength": 3, "byteStride": 4,
                    "count": 1, "mode": "ATTRIBUTES"}}}],
            "buffers": [{"byteLength": 8, "uri": "a.bin"}, {"byteLength": 4, "uri": "b.bin"}],
            "meshes": [{"primitives": [{"attributes": {"_X": 0}}]}]
        }),
        buffers: vec![
            vec![0, 0, 0, 0, 0, 0, 0x80, 0x3F].into(),
            vec![9, 7, 8, 6].into(),
        ],
        byte_len: 0,
        warnings: Vec::new(),
    };
    let enc = encode(&a, &[], Path::new("o.glb"), OutputFormat::Glb).unwrap();
    let (json, bin) = split_glb(&enc.files[0].1.to_vec());
    assert_eq!(floats(&json, &bin, 0), [1.0]);
    let ext = &json["bufferViews"][0]["extensions"]["EXT_meshopt_compression"];
    assert_eq!(ext["buffer"], json!(0));
    let off = ext["byteOffset"].as_u64().unwrap() as usize;
    assert_eq!(&bin[off..off + 3], [7, 8, 6]);
    assert_eq!(off % 4, 1, "offset modulo 4 kept");
    assert_eq!(ext["mode"], json!("ATTRIBUTES"));
    assert_eq!(json["buffers"].as_array().unwrap().len(), 1);
}
