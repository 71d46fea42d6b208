//! The writer's image edge cases, end to end through the binary and the Khronos validator:
//! an image URI that is not a relative file reference (a scheme, an absolute, drive or
//! backslash path, a query, a path climbing above the root) comes out verbatim, never
//! re-pointed at a path of the machine that baked it, while a real relative reference is
//! still re-pointed; and a `data:` image moved into a `.glb` gets the `mimeType` its bytes'
//! signature says, whatever its URI or its `mimeType` declared.

mod common;

use std::fs;
use std::path::Path;

use base64::Engine as _;
use serde_json::{json, Value};

/// The 1x1 PNG of fixtures/mixed.gltf's image (a project-made fixture).
fn fixture_png() -> Vec<u8> {
    let doc: Value =
        serde_json::from_slice(&fs::read(common::fixtures_dir().join("mixed.gltf")).unwrap())
            .unwrap();
    let uri = doc["images"][0]["uri"].as_str().unwrap();
    let b64 = uri.strip_prefix("data:image/png;base64,").unwrap();
    let png = base64::engine::general_purpose::STANDARD
        .decode(b64)
        .unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
    png
}

/// A minimal baseline JPEG header of a 1x1 image: SOI, a JFIF APP0, a SOF0 frame, EOI.
/// Enough for the validator to read its format and size.
fn tiny_jpeg() -> Vec<u8> {
    let mut j = vec![0xFF, 0xD8];
    j.extend_from_slice(&[
        0xFF, 0xE0, 0x00, 0x10, b'J', b'F', b'I', b'F', 0x00, 0x01, 0x01, 0x00, 0x00, 0x01, 0x00,
        0x01, 0x00, 0x00,
    ]);
    // SOF0: length 11, 8-bit, height 1, width 1, one component (id 1, 1x1, table 0).
    j.extend_from_slice(&[
        0xFF, 0xC0, 0x00, 0x0B, 0x08, 0x00, 0x01, 0x00, 0x01, 0x01, 0x01, 0x11, 0x00,
    ]);
    j.extend_from_slice(&[0xFF, 0xD9]);
    j
}

fn b64(bytes: &[u8]) -> String {
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// URIs the writer must leave as they are, whatever folder the output goes to.
const VERBATIM: [&str; 7] = [
    "http://example.com/tex/a.png",
    "file:///tmp/tex/a.png",
    "C:/textures/a.png",
    "..\\textures\\a.png",
    "/abs/tex/a.png",
    "tex/a.png?v=2",
    "../../../../../../../../../../../../../../../../a.png",
];

/// `in/asset.gltf` (fixtures/walk.gltf with its walk.bin) plus images: three `data:` images
/// whose declared types are missing or wrong, the [`VERBATIM`] URIs, and one real relative
/// file `tex/real.png`.
fn make_input(root: &Path) -> std::path::PathBuf {
    let in_dir = root.join("in");
    fs::create_dir_all(in_dir.join("tex")).unwrap();
    let fx = common::fixtures_dir();
    fs::copy(fx.join("walk.bin"), in_dir.join("walk.bin")).unwrap();
    let png = fixture_png();
    fs::write(in_dir.join("tex/real.png"), &png).unwrap();
    let mut doc: Value = serde_json::from_slice(&fs::read(fx.join("walk.gltf")).unwrap()).unwrap();
    let mut images = vec![
        // A JPEG in a URI that says PNG.
        json!({"uri": format!("data:image/png;base64,{}", b64(&tiny_jpeg()))}),
        // A PNG in a URI with no image type.
        json!({"uri": format!("data:application/octet-stream;base64,{}", b64(&png))}),
        // A PNG whose image declares JPEG, in a URI with no media type at all.
        json!({"uri": format!("data:;base64,{}", b64(&png)), "mimeType": "image/jpeg"}),
    ];
    images.extend(VERBATIM.iter().map(|u| json!({ "uri": u })));
    images.push(json!({"uri": "tex/real.png"}));
    doc["images"] = Value::Array(images);
    let path = in_dir.join("asset.gltf");
    fs::write(&path, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
    path
}

fn glb_json(bytes: &[u8]) -> Value {
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    serde_json::from_slice(&bytes[20..20 + len]).unwrap()
}

fn bake_to(input: &Path, output: &Path) -> Value {
    fs::create_dir_all(output.parent().unwrap()).unwrap();
    common::bake_ok(input, output, &[]);
    let bytes = fs::read(output).unwrap();
    if output.extension().is_some_and(|e| e == "glb") {
        glb_json(&bytes)
    } else {
        serde_json::from_slice(&bytes).unwrap()
    }
}

#[test]
fn non_relative_image_uris_are_kept_verbatim_in_another_folder() {
    let t = tempfile::tempdir().unwrap();
    let input = make_input(t.path());
    for out in ["out/sub/asset.gltf", "out/sub/asset.glb"] {
        let json = bake_to(&input, &t.path().join(out));
        let images = json["images"].as_array().unwrap();
        for (k, u) in VERBATIM.iter().enumerate() {
            assert_eq!(images[3 + k]["uri"], json!(u), "{out}: image {}", 3 + k);
        }
        // The real relative file is still re-pointed, from out/sub back to in/.
        assert_eq!(
            images[3 + VERBATIM.len()]["uri"],
            json!("../../in/tex/real.png"),
            "{out}"
        );
        // Nothing of this machine's folders leaks into any image URI.
        let tmp = t.path().to_string_lossy().into_owned();
        for im in images {
            let u = im["uri"].as_str().unwrap_or_default();
            assert!(!u.contains(&tmp), "{out}: {u}");
        }
    }
}

#[test]
fn data_images_moved_into_a_glb_get_the_mime_type_of_their_bytes() {
    let t = tempfile::tempdir().unwrap();
    let input = make_input(t.path());
    let out = t.path().join("out/asset.glb");
    let json = bake_to(&input, &out);
    let images = json["images"].as_array().unwrap();
    for (i, want) in [(0, "image/jpeg"), (1, "image/png"), (2, "image/png")] {
        assert!(images[i].get("uri").is_none(), "image {i} still a URI");
        assert!(images[i]["bufferView"].is_u64(), "image {i}");
        assert_eq!(images[i]["mimeType"], json!(want), "image {i}");
    }
    if !common::validator_available() {
        return;
    }
    let reports = common::validate(&[&input, &out]);
    let (before, after) = (&reports[0], &reports[1]);
    // No image issue in the output for the three moved images (the validator reads their
    // bytes and compares them with the mimeType), and nothing new anywhere else (the
    // verbatim URIs fail to load in both).
    for i in 0..3 {
        let at = format!("/images/{i}");
        let issues: Vec<_> = after
            .issues()
            .filter(|x| {
                x.pointer
                    .as_deref()
                    .is_some_and(|p| p == at || p.starts_with(&format!("{at}/")))
            })
            .collect();
        assert!(issues.is_empty(), "image {i}: {issues:?}");
    }
    common::assert_no_new_findings(before, after);
}
