//! Bytes in: `.gltf` / `.glb` containers and their buffers (data: URIs and files, folder-confined).
//!
//! [`parse_asset`] owns everything between a file's bytes and an [`Asset`]: the container
//! ([`glb`] or JSON text), the document's version and required extensions
//! ([`check_required_extensions`]), and every buffer's bytes, loaded fully and cut to
//! `byteLength`. File URIs may not leave the asset's folder ([`uri`]); buffer
//! sizes are checked against [`MAX_BUFFER_BYTES`] before anything is allocated.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::error::{Code, Error, Result, Warning};
use crate::io::bytes::Bytes;
use crate::io::{glb, json, uri};

/// The largest `byteLength` of one buffer, and of all buffers together, the loader accepts
/// (4 GiB). Larger assets are refused with an [`ErrorKind::Limit`](crate::ErrorKind::Limit)
/// error before any allocation.
pub const MAX_BUFFER_BYTES: u64 = 4 << 30;

/// The container the asset came in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Container {
    /// JSON text, buffers as files or data: URIs.
    Gltf,
    /// Binary glTF: a JSON chunk and an optional BIN chunk.
    Glb,
}

/// A loaded asset: the document as JSON and every buffer's bytes.
#[derive(Debug, Clone)]
pub struct Asset {
    /// The input file.
    pub path: PathBuf,
    /// The folder relative URIs resolve against (and may not leave).
    pub dir: PathBuf,
    /// The input container.
    pub container: Container,
    /// The document, key order preserved.
    pub json: Value,
    /// `buffers[i]`'s bytes, exactly `byteLength` long (a GLB BIN chunk's padding cut);
    /// a large file's bytes are a mapping of it ([`Bytes`]).
    /// The one exception: an `EXT_meshopt_compression` fallback buffer without a `uri` has
    /// no data and is empty here (reading a view of it is an error).
    pub buffers: Vec<Bytes>,
    /// Size of the input file in bytes.
    pub byte_len: u64,
    /// Legal but suspicious findings while reading.
    pub warnings: Vec<Warning>,
}

/// The largest input file [`read_asset`] reads: room for [`MAX_BUFFER_BYTES`] of base64
/// `data:` URIs (4/3 larger) plus the JSON.
pub const MAX_FILE_BYTES: u64 = MAX_BUFFER_BYTES / 3 * 4 + (64 << 20);

/// Read and parse the asset at `path`, resolving its buffers. A file over
/// [`MAX_FILE_BYTES`] is refused before it is read.
pub fn read_asset(path: &Path) -> Result<Asset> {
    // Not opened before this check: opening a FIFO waits for a writer.
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, &e))?;
    if !meta.is_file() {
        // A FIFO or device would block or never end; a folder is a usage slip.
        return Err(Error::new(
            Code::NotAFile,
            "",
            "not a regular file (a folder, FIFO or device)",
        )
        .in_file(path));
    }
    let size = meta.len();
    if size > MAX_FILE_BYTES {
        return Err(Error::new(
            Code::FileTooLarge,
            "",
            format!("the file has {size} bytes, over the limit of {MAX_FILE_BYTES}"),
        )
        .in_file(path));
    }
    let len = usize::try_from(size).map_err(|_| {
        Error::new(
            Code::FileTooLarge,
            "",
            format!("the file has {size} bytes, too many to hold"),
        )
        .in_file(path)
    })?;
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, &e))?;
    let bytes = super::read::read_len(&file, len).map_err(|e| Error::io(path, &e))?;
    drop(file);
    parse_inner(path, bytes).map_err(|e| e.in_file(path))
}

/// Parse `bytes` as the asset at `path` (buffers resolve relative to `path`'s folder).
///
/// A file that starts with the GLB magic, or whose name ends in `.glb`, is read as GLB;
/// anything else as JSON text.
pub fn parse_asset(path: &Path, bytes: Vec<u8>) -> Result<Asset> {
    parse_inner(path, Bytes::from(bytes)).map_err(|e| e.in_file(path))
}

fn parse_inner(path: &Path, bytes: Bytes) -> Result<Asset> {
    let byte_len = bytes.len() as u64;
    let dir = asset_dir(path);
    let mut warnings = Vec::new();
    let is_glb_name = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    let (container, doc, bin) = if bytes.starts_with(glb::MAGIC) || is_glb_name {
        let chunks = glb::split(&bytes, &mut warnings)?;
        let text = bytes.get(chunks.json.clone()).unwrap_or_default();
        // Exporters pad the JSON chunk with spaces (the spec) or NULs (some tools).
        let end = text
            .iter()
            .rposition(|&b| b != 0 && b != b' ')
            .map_or(0, |p| p + 1);
        let doc = parse_json(
            text.get(..end).unwrap_or_default(),
            "GLB chunk 0",
            &mut warnings,
        )?;
        // The file's own bytes (its allocation or its mapping) serve the BIN chunk: no copy.
        let bin = chunks.bin.map(|r| bytes.slice(r));
        (Container::Glb, doc, bin)
    } else {
        let doc = parse_json(&bytes, "", &mut warnings)?;
        drop(bytes);
        (Container::Gltf, doc, None)
    };
    check_version(&doc, &mut warnings)?;
    warnings.extend(check_required_extensions(&doc)?);
    let buffers = load_buffers(&doc, &dir, container, bin, &mut warnings)?;
    Ok(Asset {
        path: path.to_path_buf(),
        dir,
        container,
        json: doc,
        buffers,
        byte_len,
        warnings,
    })
}

/// The canonical folder of `path` (the folder as given when it cannot be canonicalized:
/// then no file URI can pass the confinement check).
fn asset_dir(path: &Path) -> PathBuf {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    parent
        .canonicalize()
        .unwrap_or_else(|_| parent.to_path_buf())
}

/// Parse JSON text into an object document; `place` locates the text (the GLB chunk).
fn parse_json(text: &[u8], place: &str, warnings: &mut Vec<Warning>) -> Result<Value> {
    let text = match text.strip_prefix(b"\xEF\xBB\xBF") {
        Some(rest) => {
            warnings.push(Warning::new(
                Code::JsonBom,
                place,
                "JSON starts with a byte-order mark (glTF forbids it); ignored",
            ));
            rest
        }
        None => text,
    };
    if text.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(Error::new(
            Code::EmptyFile,
            place,
            if place.is_empty() {
                "the file is empty"
            } else {
                "the JSON chunk is empty"
            },
        ));
    }
    let doc: Value = serde_json::from_slice(text).map_err(|e| {
        let what = match e.classify() {
            serde_json::error::Category::Eof => "JSON ends too early",
            serde_json::error::Category::Io | serde_json::error::Category::Syntax => "invalid JSON",
            serde_json::error::Category::Data => "unexpected JSON",
        };
        Error::new(Code::JsonSyntax, place, format!("{what}: {e}"))
    })?;
    if !doc.is_object() {
        return Err(Error::new(
            Code::JsonNotObject,
            place,
            format!(
                "the document must be a JSON object, found {}",
                json::type_name(&doc)
            ),
        ));
    }
    Ok(doc)
}

/// `asset.version` (and `minVersion`) must be 2.x.
fn check_version(doc: &Value, warnings: &mut Vec<Warning>) -> Result<()> {
    let Some(asset) = doc.get("asset") else {
        warnings.push(Warning::new(
            Code::AssetVersionMissing,
            "asset",
            "missing; assuming glTF 2.0 (the property is required)",
        ));
        return Ok(());
    };
    let asset = json::object(asset, "asset")?;
    for key in ["version", "minVersion"] {
        if let Some(v) = json::opt_str(asset, key, "asset")? {
            let major = v.split('.').next().unwrap_or("");
            if major != "2" {
                return Err(Error::new(
                    Code::UnsupportedVersion,
                    format!("asset.{key}"),
                    format!("is \"{v}\"; only glTF 2.x is supported"),
                ));
            }
        } else if key == "version" {
            warnings.push(Warning::new(
                Code::AssetVersionMissing,
                "asset.version",
                "missing; assuming glTF 2.0 (the property is required)",
            ));
        }
    }
    Ok(())
}

/// Extensions whose data the tool can pass through without understanding it: they never
/// change how animation data, buffers or buffer views are read. (`KHR_draco_mesh_compression`
/// compresses mesh primitives only; `KHR_animation_pointer` is read by the track reader.)
const PASS_THROUGH: &[&str] = &[
    "KHR_animation_pointer",
    "KHR_draco_mesh_compression",
    "KHR_lights_punctual",
    "KHR_mesh_quantization",
    "KHR_texture_basisu",
    "KHR_texture_transform",
    "KHR_xmp_json_ld",
    "KHR_node_visibility",
    "EXT_lights_image_based",
    "EXT_mesh_gpu_instancing",
    "EXT_texture_avif",
    "EXT_texture_webp",
];

/// Extensions that change how buffer views are read; data under them cannot be decoded here.
const UNREADABLE: &[&str] = &["EXT_meshopt_compression", "KHR_meshopt_compression"];

/// Whether the tool knows `name` well enough to pass it through.
pub(crate) fn known_pass_through(name: &str) -> bool {
    PASS_THROUGH.contains(&name) || name.starts_with("KHR_materials_")
}

/// Refuse a document whose `extensionsRequired` names an extension the tool cannot honour:
/// compressed buffer views (`EXT_meshopt_compression`) or any extension the tool does not know
/// (it cannot tell what that extension changes). Known, harmless ones pass. Returns warnings
/// for unknown extensions in `extensionsUsed` (passed through) and required ones not listed as
/// used.
pub fn check_required_extensions(doc: &Value) -> Result<Vec<Warning>> {
    let mut warnings = Vec::new();
    let used = json::opt_array(doc, "extensionsUsed", "")?;
    let required = json::opt_array(doc, "extensionsRequired", "")?;
    for (i, ext) in required.iter().enumerate() {
        let place = format!("extensionsRequired[{i}]");
        let Some(name) = ext.as_str() else {
            return Err(Error::new(Code::WrongType, place, "must be a string"));
        };
        if UNREADABLE.contains(&name) {
            return Err(Error::new(Code::ExtensionUnsupported,
                place,
                format!("the asset requires {name} (compressed buffer views), which this tool cannot decode"),
            ));
        }
        if !known_pass_through(name) {
            return Err(Error::new(Code::ExtensionRequiredUnknown,
                place,
                format!("the asset requires {name}, an extension this tool does not know, so it cannot tell what the extension changes"),
            ));
        }
        if !used.iter().any(|u| u.as_str() == Some(name)) {
            warnings.push(Warning::new(
                Code::ExtensionRequiredNotUsed,
                place,
                format!("{name} is required but not listed in extensionsUsed"),
            ));
        }
    }
    for (i, ext) in used.iter().enumerate() {
        let place = format!("extensionsUsed[{i}]");
        let Some(name) = ext.as_str() else {
            return Err(Error::new(Code::WrongType, place, "must be a string"));
        };
        if !known_pass_through(name) && !UNREADABLE.contains(&name) {
            warnings.push(Warning::new(
                Code::ExtensionUnknown,
                place,
                format!("unknown extension {name} passed through"),
            ));
        }
    }
    Ok(warnings)
}

/// Load every buffer, each cut to its `byteLength`.
fn load_buffers(
    doc: &Value,
    dir: &Path,
    container: Container,
    mut bin: Option<Bytes>,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<Bytes>> {
    let list = json::opt_array(doc, "buffers", "")?;
    // Sizes first: refuse an oversized asset before reading any of it.
    let mut lengths = Vec::with_capacity(list.len());
    let mut total: u64 = 0;
    for (i, b) in list.iter().enumerate() {
        let place = format!("buffers[{i}]");
        let b = json::object(b, &place)?;
        let len = json::opt_u64(b, "byteLength", &place)?.ok_or_else(|| {
            Error::new(
                Code::RequiredMissing,
                json::join(&place, "byteLength"),
                "is required but missing",
            )
        })?;
        if len > MAX_BUFFER_BYTES {
            return Err(Error::new(
                Code::BufferTooLarge,
                json::join(&place, "byteLength"),
                format!("{len} bytes is over the limit of {MAX_BUFFER_BYTES} bytes per buffer"),
            ));
        }
        total = total.saturating_add(len);
        if total > MAX_BUFFER_BYTES {
            return Err(Error::new(
                Code::BufferTooLarge,
                json::join(&place, "byteLength"),
                format!("the buffers add up to more than the limit of {MAX_BUFFER_BYTES} bytes"),
            ));
        }
        lengths.push(len);
    }
    if container == Container::Glb && bin.is_some() {
        let first_takes_bin = list.first().is_some_and(|b| b.get("uri").is_none());
        if !first_takes_bin {
            warnings.push(Warning::new(
                Code::GlbBinUnused,
                "GLB chunk 1",
                "the BIN chunk is not used by buffers[0] and is ignored",
            ));
        }
    }
    let mut out = Vec::with_capacity(list.len());
    for (i, (b, &len)) in list.iter().zip(&lengths).enumerate() {
        let place = format!("buffers[{i}]");
        let uri_place = json::join(&place, "uri");
        // `len` <= MAX_BUFFER_BYTES, which fits in usize on 64-bit targets.
        let want = usize::try_from(len).map_err(|_| {
            Error::new(
                Code::BufferTooLarge,
                &place,
                format!("{len} bytes do not fit in memory"),
            )
        })?;
        let mut data = match json::opt_str(b, "uri", &place)? {
            Some(u) if uri::is_data_uri(u) => {
                let d = uri::decode_data_uri(u)
                    .map_err(|m| Error::new(Code::BufferUriInvalid, &uri_place, m))?;
                if !d.is_buffer_media_type() {
                    warnings.push(Warning::new(Code::DataUriMediaType,
                        &uri_place,
                        format!(
                            "data: URI media type '{}' is not application/octet-stream or application/gltf-buffer",
                            d.media_type
                        ),
                    ));
                }
                Bytes::from(d.bytes)
            }
            Some(u) => {
                let file = uri::resolve_relative(dir, u)
                    .map_err(|(code, m)| Error::new(code, &uri_place, m))?;
                uri::read_prefix(&file, len)
                    .map_err(|m| Error::new(Code::BufferFileUnreadable, &uri_place, m))?
            }
            None if i == 0 && container == Container::Glb => match bin.take() {
                Some(bin) => {
                    if bin.len() < want {
                        return Err(Error::new(
                            Code::GlbBinTooShort,
                            json::join(&place, "byteLength"),
                            format!(
                                "is {len} but the GLB BIN chunk has only {} bytes",
                                bin.len()
                            ),
                        ));
                    }
                    if bin.len() - want > 3 {
                        warnings.push(Warning::new(Code::GlbBinTooLong,
                            "GLB chunk 1",
                            format!(
                                "the BIN chunk has {} bytes, more than buffers[0].byteLength {len} plus padding",
                                bin.len()
                            ),
                        ));
                    }
                    bin
                }
                None => {
                    return Err(Error::new(
                        Code::BufferUriMissing,
                        &uri_place,
                        "missing, and the GLB file has no BIN chunk to stand for it",
                    ))
                }
            },
            None if is_meshopt_fallback(b) => {
                out.push(Bytes::new());
                continue;
            }
            None => {
                return Err(Error::new(
                    Code::BufferUriMissing,
                    &uri_place,
                    "missing (only the first buffer of a GLB file may omit it)",
                ))
            }
        };
        if data.len() < want {
            return Err(Error::new(
                Code::BufferTooShort,
                json::join(&place, "byteLength"),
                format!("is {len} but the data has only {} bytes", data.len()),
            ));
        }
        data.truncate(want);
        out.push(data);
    }
    Ok(out)
}

/// An `EXT_meshopt_compression` / `KHR_meshopt_compression` fallback buffer (no data of its own).
fn is_meshopt_fallback(buffer: &Value) -> bool {
    UNREADABLE.iter().any(|ext| {
        buffer
            .get("extensions")
            .and_then(|e| e.get(ext))
            .and_then(|e| e.get("fallback"))
            .and_then(Value::as_bool)
            == Some(true)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ErrorKind;
    use base64::Engine;
    use serde_json::json;

    fn b64(bytes: &[u8]) -> String {
        format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(bytes)
        )
    }

    fn parse(doc: &Value) -> Result<Asset> {
        parse_asset(Path::new("mem.gltf"), serde_json::to_vec(doc).unwrap())
    }

    fn err(doc: &Value) -> Error {
        parse(doc).unwrap_err()
    }

    #[test]
    fn gltf_with_data_uri() {
        let a = parse(&json!({
            "asset": {"version": "2.0"},
            "buffers": [{"byteLength": 3, "uri": b64(&[1, 2, 3, 4, 5])}]
        }))
        .unwrap();
        assert_eq!(a.container, Container::Gltf);
        assert_eq!(a.buffers, vec![vec![1, 2, 3]]);
        assert!(a.warnings.is_empty(), "{:?}", a.warnings);
        assert!(a.dir.is_absolute());

        let a =
            parse(&json!({"buffers": [{"byteLength": 1, "uri": "data:image/png;base64,AA=="}]}))
                .unwrap();
        let w = a
            .warnings
            .iter()
            .find(|w| w.place == "buffers[0].uri")
            .unwrap();
        assert!(w.message.contains("'image/png'"), "{w}");
    }

    #[test]
    fn json_errors() {
        let e = parse_asset(Path::new("x.gltf"), Vec::new()).unwrap_err();
        assert_eq!(e.message, "the file is empty");
        assert_eq!(e.file.as_deref(), Some(Path::new("x.gltf")));
        let e = parse_asset(
            Path::new("x.gltf"),
            b"{\"asset\": {\n\"version\": ".to_vec(),
        )
        .unwrap_err();
        assert!(e.message.starts_with("JSON ends too early"), "{e}");
        assert!(e.message.contains("line 2 column"), "{e}");
        let e = parse_asset(Path::new("x.gltf"), b"{\n  \"a\": tru }".to_vec()).unwrap_err();
        assert!(e.message.starts_with("invalid JSON"), "{e}");
        assert!(e.message.contains("line 2 column"), "{e}");
        // Deep nesting is an error (serde_json's recursion limit), not a stack overflow.
        let deep = format!("{{\"a\": {}{}}}", "[".repeat(100_000), "]".repeat(100_000));
        let e = parse_asset(Path::new("x.gltf"), deep.into_bytes()).unwrap_err();
        assert!(e.message.contains("recursion limit"), "{e}");
        let e = parse_asset(Path::new("x.gltf"), b"[1]".to_vec()).unwrap_err();
        assert!(e.message.contains("must be a JSON object"), "{e}");
        let e = err(&json!({"asset": {"version": "1.0"}}));
        assert_eq!(e.place, "asset.version");
        let a = parse_asset(
            Path::new("x.gltf"),
            b"\xEF\xBB\xBF{\"asset\":{\"version\":\"2.0\"}}".to_vec(),
        )
        .unwrap();
        assert_eq!(a.warnings.len(), 1);
    }

    #[test]
    fn buffer_length_errors() {
        let e = err(&json!({"buffers": [{"byteLength": 8, "uri": b64(&[1, 2, 3])}]}));
        assert_eq!(e.place, "buffers[0].byteLength");
        assert_eq!(e.message, "is 8 but the data has only 3 bytes");
        let e = err(&json!({"buffers": [{"uri": b64(&[1])}]}));
        assert_eq!(e.place, "buffers[0].byteLength");
        let e = err(
            &json!({"buffers": [{"byteLength": 1, "uri": "data:application/octet-stream;base64,@@"}]}),
        );
        assert_eq!(e.place, "buffers[0].uri");
        assert!(e.message.contains("malformed base64"));
        let e = err(&json!({"buffers": [{"byteLength": 1}]}));
        assert_eq!(e.place, "buffers[0].uri");
        assert!(e.message.contains("missing"));
    }

    #[test]
    fn limits_refuse_before_allocating() {
        let e = err(&json!({"buffers": [{"byteLength": 1u64 << 40, "uri": "x.bin"}]}));
        assert_eq!(e.kind, ErrorKind::Limit);
        assert_eq!(e.place, "buffers[0].byteLength");
        let e = err(&json!({"buffers": [
            {"byteLength": 3u64 << 30, "uri": "x.bin"},
            {"byteLength": 3u64 << 30, "uri": "x.bin"}]}));
        assert_eq!(e.kind, ErrorKind::Limit);
        assert_eq!(e.place, "buffers[1].byteLength");
    }

    #[test]
    fn uri_refusals_are_placed() {
        for uri in ["http://x/a.bin", "/etc/passwd", "../a.bin", "missing.bin"] {
            let e = err(
                &json!({"buffers": [{"byteLength": 1, "uri": b64(&[0])}, {"byteLength": 1, "uri": uri}]}),
            );
            assert_eq!(e.place, "buffers[1].uri", "{uri}");
            assert_eq!(e.kind, ErrorKind::Input);
        }
    }

    #[test]
    fn files_percent_encoding_and_symlinks() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("asset");
        std::fs::create_dir_all(dir.join("sub dir")).unwrap();
        std::fs::write(dir.join("sub dir/a b.bin"), [7u8, 8, 9, 10]).unwrap();
        std::fs::write(tmp.path().join("secret.bin"), [1u8; 16]).unwrap();
        let doc = json!({"buffers": [{"byteLength": 3, "uri": "sub%20dir/a%20b.bin"}]});
        let path = dir.join("m.gltf");
        std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
        let a = read_asset(&path).unwrap();
        assert_eq!(a.buffers, vec![vec![7, 8, 9]]);
        assert_eq!(a.dir, dir.canonicalize().unwrap());
        assert_eq!(a.byte_len, std::fs::metadata(&path).unwrap().len());

        // `..` that stays inside the folder is fine.
        let doc =
            json!({"buffers": [{"byteLength": 2, "uri": "sub%20dir/../sub%20dir/a%20b.bin"}]});
        std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
        assert_eq!(read_asset(&path).unwrap().buffers, vec![vec![7, 8]]);

        let doc = json!({"buffers": [{"byteLength": 5, "uri": "sub%20dir/a%20b.bin"}]});
        std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
        let e = read_asset(&path).unwrap_err();
        assert_eq!(e.place, "buffers[0].uri");
        assert!(e.message.contains("only 4 bytes"), "{e}");

        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(tmp.path().join("secret.bin"), dir.join("link.bin"))
                .unwrap();
            let doc = json!({"buffers": [{"byteLength": 4, "uri": "link.bin"}]});
            std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
            let e = read_asset(&path).unwrap_err();
            assert_eq!(e.place, "buffers[0].uri");
            assert!(e.message.contains("outside the asset's folder"), "{e}");
            let doc = json!({"buffers": [{"byteLength": 4, "uri": "sub%20dir"}]});
            std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
            let e = read_asset(&path).unwrap_err();
            assert!(e.message.contains("not a regular file"), "{e}");
        }
    }

    #[test]
    fn glb_bin_chunk_is_buffer_zero() {
        let doc = json!({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 5}]});
        let json_text = serde_json::to_vec(&doc).unwrap();
        let f = glb::build(&json_text, Some(&[1, 2, 3, 4, 5]));
        let a = parse_asset(Path::new("m.glb"), f.clone()).unwrap();
        assert_eq!(a.container, Container::Glb);
        assert_eq!(a.buffers, vec![vec![1, 2, 3, 4, 5]]);
        assert_eq!(a.byte_len, f.len() as u64);
        assert!(a.warnings.is_empty(), "{:?}", a.warnings);

        let doc = json!({"buffers": [{"byteLength": 9}]});
        let f = glb::build(&serde_json::to_vec(&doc).unwrap(), Some(&[1, 2, 3, 4, 5]));
        let e = parse_asset(Path::new("m.glb"), f).unwrap_err();
        assert_eq!(e.place, "buffers[0].byteLength");
        assert!(e.message.contains("BIN chunk has only 8 bytes"), "{e}");

        let f = glb::build(&serde_json::to_vec(&doc).unwrap(), None);
        let e = parse_asset(Path::new("m.glb"), f).unwrap_err();
        assert_eq!(e.place, "buffers[0].uri");

        // NUL-padded JSON chunk, as some exporters write it.
        let mut f = glb::build(b"{\"asset\":{\"version\":\"2.0\"}}", None);
        let last = f.len() - 1;
        f[last] = 0;
        assert!(parse_asset(Path::new("m.glb"), f).is_ok());

        // .glb name but not GLB bytes.
        let e = parse_asset(Path::new("m.glb"), b"{}".to_vec()).unwrap_err();
        assert_eq!(e.place, "GLB header");
        let e = parse_asset(Path::new("m.glb"), glb::build(b"  ", None)).unwrap_err();
        assert_eq!(e.place, "GLB chunk 0");
        assert_eq!(e.message, "the JSON chunk is empty");
    }

    #[test]
    fn required_extensions() {
        let e = err(
            &json!({"extensionsUsed": ["EXT_meshopt_compression"], "extensionsRequired": ["EXT_meshopt_compression"]}),
        );
        assert_eq!(e.place, "extensionsRequired[0]");
        assert!(e.message.contains("EXT_meshopt_compression"));
        let e = err(&json!({"extensionsRequired": ["KHR_mesh_quantization", "VENDOR_magic"]}));
        assert_eq!(e.place, "extensionsRequired[1]");
        assert!(e.message.contains("VENDOR_magic"));
        let w = check_required_extensions(&json!({
            "extensionsUsed": ["KHR_mesh_quantization", "KHR_materials_unlit", "VENDOR_x"],
            "extensionsRequired": ["KHR_mesh_quantization", "KHR_texture_transform"]
        }))
        .unwrap();
        assert_eq!(w.len(), 2, "{w:?}");
        assert_eq!(w[0].place, "extensionsRequired[1]");
        assert_eq!(w[1].message, "unknown extension VENDOR_x passed through");
    }
}
