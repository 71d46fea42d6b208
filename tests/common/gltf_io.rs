//! An independent reader for the integration tests: the `gltf` crate (not the project's
//! loader) parses a file, and this module resolves its buffers (GLB blob, data: URIs, files
//! beside it) so meshes, skins, images and animation accessors can be decoded and compared.

use std::path::{Path, PathBuf};

use base64::Engine as _;

/// A document parsed by the `gltf` crate with its buffers' bytes.
pub struct Doc {
    pub path: PathBuf,
    pub gltf: gltf::Document,
    pub buffers: Vec<Vec<u8>>,
    pub json: serde_json::Value,
}

fn data_uri(uri: &str) -> Option<Vec<u8>> {
    let (_, b64) = uri.strip_prefix("data:")?.split_once(";base64,")?;
    base64::engine::general_purpose::STANDARD.decode(b64).ok()
}

fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            if let Ok(v) = u8::from_str_radix(&s[i + 1..i + 3], 16) {
                out.push(v);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Parse `path` with the `gltf` crate and load every buffer. The crate cannot represent
/// KHR_animation_pointer channels (no `node`), so it is handed the document without its
/// animations; `json` keeps the whole document for the animation checks.
pub fn load(path: &Path) -> Doc {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()));
    let (json, blob): (serde_json::Value, Option<Vec<u8>>) = if bytes.starts_with(b"glTF") {
        let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap()) as usize;
        let jlen = u32_at(12);
        let json = serde_json::from_slice(&bytes[20..20 + jlen]).unwrap();
        let rest = 20 + jlen;
        let blob = (rest + 8 <= bytes.len()).then(|| {
            let blen = u32_at(rest);
            bytes[rest + 8..rest + 8 + blen].to_vec()
        });
        (json, blob)
    } else {
        (serde_json::from_slice(&bytes).unwrap(), None)
    };
    let mut stripped = json.clone();
    if let Some(m) = stripped.as_object_mut() {
        m.remove("animations");
    }
    let root: gltf::json::Root = serde_json::from_value(stripped)
        .unwrap_or_else(|e| panic!("gltf crate cannot parse {}: {e}", path.display()));
    let document = gltf::Document::from_json_without_validation(root);
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut buffers = Vec::new();
    for b in document.buffers() {
        let data = match b.source() {
            gltf::buffer::Source::Bin => blob.clone().expect("GLB blob"),
            gltf::buffer::Source::Uri(uri) => match data_uri(uri) {
                Some(d) => d,
                None => std::fs::read(dir.join(percent_decode(uri)))
                    .unwrap_or_else(|e| panic!("buffer {uri} of {}: {e}", path.display())),
            },
        };
        buffers.push(data);
    }
    Doc {
        path: path.to_path_buf(),
        gltf: document,
        buffers,
        json,
    }
}

impl Doc {
    fn data<'s>(&'s self) -> impl Fn(gltf::Buffer<'_>) -> Option<&'s [u8]> + Clone + 's {
        let bufs = &self.buffers;
        move |b: gltf::Buffer<'_>| bufs.get(b.index()).map(Vec::as_slice)
    }

    /// Every mesh primitive's decoded data, as text lines (`mesh 0 prim 0 POSITION: [...]`),
    /// in document order: a fingerprint that must not change across a bake.
    pub fn mesh_fingerprint(&self) -> Vec<String> {
        let mut out = Vec::new();
        for m in self.gltf.meshes() {
            for p in m.primitives() {
                let r = p.reader(self.data());
                let tag = format!("mesh {} prim {}", m.index(), p.index());
                if let Some(it) = r.read_positions() {
                    out.push(format!("{tag} POSITION: {:?}", it.collect::<Vec<_>>()));
                }
                if let Some(it) = r.read_normals() {
                    out.push(format!("{tag} NORMAL: {:?}", it.collect::<Vec<_>>()));
                }
                if let Some(it) = r.read_tangents() {
                    out.push(format!("{tag} TANGENT: {:?}", it.collect::<Vec<_>>()));
                }
                for set in 0..4 {
                    if let Some(it) = r.read_tex_coords(set) {
                        out.push(format!(
                            "{tag} TEXCOORD_{set}: {:?}",
                            it.into_f32().collect::<Vec<_>>()
                        ));
                    }
                    if let Some(it) = r.read_joints(set) {
                        out.push(format!(
                            "{tag} JOINTS_{set}: {:?}",
                            it.into_u16().collect::<Vec<_>>()
                        ));
                    }
                    if let Some(it) = r.read_weights(set) {
                        out.push(format!(
                            "{tag} WEIGHTS_{set}: {:?}",
                            it.into_f32().collect::<Vec<_>>()
                        ));
                    }
                    if let Some(it) = r.read_colors(set) {
                        out.push(format!(
                            "{tag} COLOR_{set}: {:?}",
                            it.into_rgba_f32().collect::<Vec<_>>()
                        ));
                    }
                }
                if let Some(it) = r.read_indices() {
                    out.push(format!(
                        "{tag} indices: {:?}",
                        it.into_u32().collect::<Vec<_>>()
                    ));
                }
                for (t, (pos, nor, tan)) in r.read_morph_targets().enumerate() {
                    out.push(format!(
                        "{tag} target {t}: {:?} {:?} {:?}",
                        pos.map(|i| i.collect::<Vec<_>>()),
                        nor.map(|i| i.collect::<Vec<_>>()),
                        tan.map(|i| i.collect::<Vec<_>>())
                    ));
                }
            }
        }
        out
    }

    /// Every skin's joints and inverse bind matrices.
    pub fn skin_fingerprint(&self) -> Vec<String> {
        self.gltf
            .skins()
            .map(|s| {
                let ibm = s
                    .reader(self.data())
                    .read_inverse_bind_matrices()
                    .map(|i| i.collect::<Vec<_>>());
                let joints: Vec<usize> = s.joints().map(|j| j.index()).collect();
                format!("skin {}: joints {joints:?} ibm {ibm:?}", s.index())
            })
            .collect()
    }

    /// Every image's bytes (from a bufferView or a data: URI; `None` for an external file,
    /// compared by its resolved path instead).
    pub fn image_fingerprint(&self) -> Vec<String> {
        self.gltf
            .images()
            .map(|img| match img.source() {
                gltf::image::Source::View { view, mime_type } => {
                    let b = &self.buffers[view.buffer().index()];
                    let bytes = &b[view.offset()..view.offset() + view.length()];
                    let _ = mime_type;
                    format!("image {}: {}", img.index(), digest(bytes))
                }
                gltf::image::Source::Uri { uri, .. } => match data_uri(uri) {
                    Some(bytes) => format!("image {}: {}", img.index(), digest(&bytes)),
                    None => {
                        let dir = self.path.parent().unwrap_or(Path::new("."));
                        // Resolved through symlinks even when the image itself is missing
                        // (its folder exists), so a linked `../shared` compares equal.
                        let p = normalize(&dir.join(percent_decode(uri)));
                        let p = match (
                            p.parent().and_then(|d| d.canonicalize().ok()),
                            p.file_name(),
                        ) {
                            (Some(d), Some(n)) => d.join(n),
                            _ => p,
                        };
                        format!("image {}: file {}", img.index(), p.display())
                    }
                },
            })
            .collect()
    }

    /// Accessor `i` as f32 values, flat (FLOAT accessors only, as every baked one is).
    pub fn floats(&self, i: usize) -> Vec<f32> {
        let acc = self.gltf.accessors().nth(i).expect("accessor");
        assert_eq!(
            acc.data_type(),
            gltf::accessor::DataType::F32,
            "accessor {i} is not FLOAT"
        );
        let n = acc.dimensions().multiplicity();
        let view = acc.view().expect("baked accessors have a bufferView");
        let b = &self.buffers[view.buffer().index()];
        let start = view.offset() + acc.offset();
        let stride = view.stride().unwrap_or(4 * n);
        let mut out = Vec::with_capacity(acc.count() * n);
        for e in 0..acc.count() {
            for c in 0..n {
                let at = start + e * stride + 4 * c;
                out.push(f32::from_le_bytes(b[at..at + 4].try_into().unwrap()));
            }
        }
        out
    }
}

fn normalize(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            std::path::Component::ParentDir => {
                out.pop();
            }
            std::path::Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

/// `len:fnv1a64` of some bytes: short enough for a failure message, exact enough to compare.
pub fn digest(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x100_0000_01b3);
    }
    format!("{} bytes, fnv {h:016x}", bytes.len())
}

/// Assert two fingerprints are equal, showing the first entry that differs (truncated).
pub fn assert_same(before: &[String], after: &[String], what: &str) {
    if before == after {
        return;
    }
    let cut = |s: &str| s.chars().take(400).collect::<String>();
    for (i, (a, b)) in before.iter().zip(after).enumerate() {
        if a != b {
            panic!(
                "{what}: entry {i} differs\n  before: {}\n  after:  {}",
                cut(a),
                cut(b)
            );
        }
    }
    panic!(
        "{what}: {} entries before, {} after",
        before.len(),
        after.len()
    );
}
