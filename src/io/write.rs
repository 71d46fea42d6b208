//! Bytes out: the document edit (new animation storage, compaction, index remapping) and the
//! `.glb` / `.gltf` + `.bin` / embedded encodings, written atomically.
//!
//! [`encode`] works on the input's JSON (key order preserved) and never round-trips through
//! a typed model, so everything it does not touch — nodes, meshes, materials, names, extras
//! and extensions at every level, known or not — comes out as it went in. What it does:
//!
//! 1. Every baked sampler gets a new output accessor and every baked animation one shared
//!    input accessor (FLOAT, each in its own new bufferView); the sampler object is rewritten
//!    in place (`input`, `output`, `interpolation: "LINEAR"`), its other keys kept.
//! 2. Accessors and bufferViews that only replaced samplers referenced are removed; every
//!    index that points at a kept object is rewritten (see `compact`).
//! 3. All kept bufferViews are copied verbatim into **one** output buffer, each starting at
//!    the same offset modulo 4 as before (so at a multiple of 4 when the input's was; this
//!    keeps every accessor's total-offset alignment), followed by the new animation views.
//!    Every other buffer object is dropped; buffer 0's object keeps its other keys.
//! 4. Images: in a `.glb`, base64 `data:` images move into the BIN chunk (`bufferView` +
//!    `mimeType`); in `.gltf` output they stay `data:` URIs. Relative file images are never
//!    copied: when the output goes to another folder than the input, their `uri` is rewritten
//!    as a relative path from the output's folder to the original file, so nothing beside the
//!    output is created or overwritten. A missing image file is a warning.
//!
//! The output is a pure function of the input (compact JSON in a `.glb`, pretty JSON with a
//! final newline in a `.gltf`), so the same inputs give the same bytes every run.
//!
//! `EXT_meshopt_compression` / `KHR_meshopt_compression` views keep working: their
//! compressed bytes are merged too and the extension re-pointed at buffer 0. (A view of a
//! data-less fallback buffer cannot be copied; the loader refuses such assets already.)
//!
//! Refusals: an index that points nowhere, a bufferView outside its buffer (placed
//! [`Error::input`]s); and an output file (the `.bin`) that would replace a file the input
//! still uses ([`Error::usage`]).
//!
//! Extensions the writer does not know are carried verbatim. One that may hold accessor or
//! bufferView indices (it holds integers) stops step 2: nothing is removed, so every index
//! keeps its meaning, and a warning names the extension. Buffer indices inside unknown
//! extensions are not followed (step 3 leaves one buffer). The followed and the known
//! extensions are listed in `compact`.
//!
//! ```no_run
//! # fn main() -> gltf_resample::Result<()> {
//! use std::path::Path;
//! use gltf_resample::io::{source, write};
//! let asset = source::read_asset(Path::new("walk.gltf"))?;
//! let out = Path::new("walk.baked.glb");
//! let format = write::OutputFormat::from_path(out, false)?;
//! let baked = Vec::new(); // from gltf_resample::bake
//! let encoded = write::encode(&asset, &baked, out, format)?;
//! for w in &encoded.warnings {
//!     eprintln!("warning: {}: {w}", asset.path.display());
//! }
//! write::write_atomic(&encoded)?;
//! # Ok(())
//! # }
//! ```

mod compact;
mod content;
mod fill;

pub(crate) use fill::{write_filling, Filled};
mod uri;

pub use content::Content;

use std::collections::BTreeSet;
use std::fs::{self, OpenOptions};
use std::path::{Path, PathBuf};

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;
use serde_json::{Map, Value};

use crate::io::bytes::Bytes;
use crate::samples::Samples;

use crate::baked::BakedAnimation;
use crate::error::{Error, Result, Warning};
use crate::io::source::Asset;

use compact::{index_of, SamplerId};

/// `componentType` FLOAT.
const FLOAT: u32 = 5126;

/// The `asset.generator` written into every output.
pub const GENERATOR: &str = concat!("gltf-resample ", env!("CARGO_PKG_VERSION"));

/// The output encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// Binary glTF with one BIN chunk.
    Glb,
    /// `.gltf` JSON with a `.bin` beside it.
    Gltf,
    /// `.gltf` JSON with every buffer as a data: URI.
    Embedded,
}

impl OutputFormat {
    /// The encoding `asset` itself is in: GLB, embedded (every buffer a data: URI), or `.gltf`.
    pub fn of_asset(asset: &Asset) -> Self {
        if asset.container == crate::io::source::Container::Glb {
            return OutputFormat::Glb;
        }
        let buffers = asset.json.get("buffers").and_then(|b| b.as_array());
        let all_data = buffers.into_iter().flatten().all(|b| {
            b.get("uri")
                .and_then(|u| u.as_str())
                .is_some_and(|u| u.starts_with("data:"))
        });
        if all_data {
            OutputFormat::Embedded
        } else {
            OutputFormat::Gltf
        }
    }

    /// The `--format` name: `glb`, `gltf`, `embedded`.
    pub fn name(self) -> &'static str {
        match self {
            OutputFormat::Glb => "glb",
            OutputFormat::Gltf => "gltf",
            OutputFormat::Embedded => "embedded",
        }
    }

    /// The format an output name asks for: `.glb` → Glb, `.gltf` → Gltf (Embedded with `embed`).
    /// The extension is matched case-insensitively; anything else is a usage error.
    pub fn from_path(out: &Path, embed: bool) -> Result<Self> {
        let ext = out
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match (ext.as_deref(), embed) {
            (Some("glb"), false) => Ok(OutputFormat::Glb),
            (Some("glb"), true) => Err(Error::usage(format!(
                "--embed applies to .gltf output only (a .glb always holds its buffers): {}",
                out.display()
            ))),
            (Some("gltf"), false) => Ok(OutputFormat::Gltf),
            (Some("gltf"), true) => Ok(OutputFormat::Embedded),
            _ => Err(Error::usage(format!(
                "the output must end in .glb or .gltf: {}",
                out.display()
            ))),
        }
    }
}

/// The files an output consists of, in memory: the main file first, then a `.bin` and any
/// copied images. Nothing is on disk until [`write_atomic`].
#[derive(Clone, PartialEq, Eq)]
pub struct Encoded {
    /// `(path, bytes)` of every file to write.
    pub files: Vec<(PathBuf, Content)>,
    /// Warnings (e.g. an external image that could not be found).
    pub warnings: Vec<Warning>,
}

/// Paths and sizes, not the (possibly huge) bytes.
impl std::fmt::Debug for Encoded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let files: Vec<(&Path, usize)> = self
            .files
            .iter()
            .map(|(p, b)| (p.as_path(), b.len()))
            .collect();
        f.debug_struct("Encoded")
            .field("files", &files)
            .field("warnings", &self.warnings)
            .finish()
    }
}

/// Build the output document for `asset` with the baked animations replacing their samplers.
///
/// Errors are [`Error::input`]s placed in the input document (a reference to an object that
/// does not exist, a bufferView outside its buffer, a baked sampler that is not in the
/// document, baked data that is not what [`BakedAnimation`] promises), an [`Error::limit`]
/// when a `.glb` would exceed 4 GiB, or an [`Error::usage`] when an output file would
/// replace a file the input still uses. Input errors carry no file; the caller attaches the
/// input's. Nothing is written here: see [`write_atomic`].
pub fn encode(
    asset: &Asset,
    baked: &[BakedAnimation],
    out: &Path,
    format: OutputFormat,
) -> Result<Encoded> {
    encode_owned(asset, baked.to_vec(), out, format)
}

/// [`encode`] taking the baked animations by value: their sample vectors become pieces of
/// the output [`Content`] as they are, not copies (what the CLI uses).
pub fn encode_owned(
    asset: &Asset,
    baked: Vec<BakedAnimation>,
    out: &Path,
    format: OutputFormat,
) -> Result<Encoded> {
    encode_with(asset, None, baked, out, format, true)
}

/// What the baked values handed to [`encode_copy`] are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Values {
    /// The bake's values: each is checked to be finite.
    Baked,
    /// The shape of a bake whose values are not computed yet (`samples::placeholders`),
    /// for a writer that computes them in place (`fill`): the files and their layout do not
    /// depend on the values, and the bake checks every value it computes.
    Placeholders,
}

/// [`encode_owned`] editing `doc`, a copy of `asset.json` the caller made (the CLI makes it
/// while the tracks are decoded, off the single-threaded encode).
pub(crate) fn encode_copy(
    asset: &Asset,
    doc: Value,
    baked: Vec<BakedAnimation>,
    values: Values,
    out: &Path,
    format: OutputFormat,
) -> Result<Encoded> {
    encode_with(
        asset,
        Some(doc),
        baked,
        out,
        format,
        values == Values::Baked,
    )
}

/// The encoder: `doc` is the copy of `asset.json` to edit (`None`: copied here).
fn encode_with(
    asset: &Asset,
    doc: Option<Value>,
    baked: Vec<BakedAnimation>,
    out: &Path,
    format: OutputFormat,
    check_values: bool,
) -> Result<Encoded> {
    let finite = || {
        if check_values {
            all_finite(&baked)
        } else {
            vec![true; baked.iter().map(|a| a.samplers.len()).sum()]
        }
    };
    // The copy of the document to edit, and the check that every baked value is finite
    // (a pass over ~100 MB for the reference asset), side by side on the pool.
    let (mut doc, finite) = match doc {
        Some(doc) => (doc, finite()),
        None => rayon::join(|| asset.json.clone(), finite),
    };
    if !doc.is_object() {
        return Err(Error::input("", "the document is not a JSON object"));
    }
    let replaced = replaced_samplers(&doc, &baked)?;

    let plan = compact::plan(&mut doc, &replaced)?;
    let mut warnings = Vec::new();
    if let Some(held) = &plan.held {
        warnings.push(Warning::new(
            held.by.place.as_str(),
            format!(
                "{} is an extension this tool does not know, and it holds integers that may be \
                 indices: the {} accessors and {} bufferViews that only the replaced samplers \
                 used are kept (unused), so that no index changes",
                held.by.name, held.accessors, held.views
            ),
        ));
    }
    let mut bin = Content::new();
    copy_kept_views(&mut doc, &plan.views, &asset.buffers, &mut bin)?;
    compact::apply(&mut doc, &replaced, &plan)?;
    append_baked(&mut doc, baked, &finite, &mut bin)?;

    rewrite_images(&mut doc, asset, out, format, &mut bin, &mut warnings)?;

    let bin_path = match format {
        OutputFormat::Gltf => Some(bin_path(out)?),
        _ => None,
    };
    set_buffer(
        &mut doc,
        format,
        bin_path.as_ref().map(|(_, uri)| uri.as_str()),
        &bin,
    );
    set_generator(&mut doc)?;
    for key in ["accessors", "bufferViews"] {
        drop_if_empty(&mut doc, key);
    }

    let files = match format {
        OutputFormat::Glb => vec![(out.to_path_buf(), glb(&doc, bin)?)],
        OutputFormat::Gltf => {
            let mut files = vec![(out.to_path_buf(), Content::from(pretty(&doc)?))];
            if let Some((path, _)) = bin_path {
                if !bin.is_empty() {
                    files.push((path, bin));
                }
            }
            files
        }
        OutputFormat::Embedded => vec![(out.to_path_buf(), Content::from(pretty(&doc)?))],
    };
    refuse_overwriting_inputs(asset, &files)?;
    Ok(Encoded { files, warnings })
}

/// The files the input reads besides itself: relative buffer and image URIs, with their
/// places (`buffers[0].uri`). Buffers are left out when `with_buffers` is false.
fn input_resources(asset: &Asset, with_buffers: bool) -> Vec<(String, PathBuf)> {
    let mut found = Vec::new();
    for key in ["buffers", "images"] {
        if key == "buffers" && !with_buffers {
            continue;
        }
        let items = asset.json.get(key).and_then(Value::as_array);
        for (i, item) in items.into_iter().flatten().enumerate() {
            let Some(u) = item.get("uri").and_then(Value::as_str) else {
                continue;
            };
            if uri::has_scheme(u) || u.starts_with('/') {
                continue;
            }
            if let Some(decoded) = uri::percent_decode(u) {
                found.push((format!("{key}[{i}].uri"), asset.dir.join(decoded)));
            }
        }
    }
    found
}

/// An output file must not replace a file the input still uses: writing `data.gltf` beside
/// an `a.gltf` whose buffer is `data.bin` would break `a.gltf`. Replacing the input file
/// itself is the caller's decision; when the caller lets the main output replace it, the
/// input's own buffer files may be replaced too (the new document no longer uses them).
/// Image files are never replaced: the output still refers to them.
fn refuse_overwriting_inputs(asset: &Asset, files: &[(PathBuf, Content)]) -> Result<()> {
    let in_place = files
        .first()
        .is_some_and(|(main, _)| same_file(main, &asset.path));
    let mut resources = input_resources(asset, !in_place);
    for (n, (path, _)) in files.iter().enumerate() {
        if n > 0 {
            resources.push(("the input file".to_string(), asset.path.clone()));
        }
        for (place, file) in &resources {
            if same_file(path, file) {
                return Err(Error::usage(format!(
                    "{} would overwrite {} ({}), which the input uses; choose another output name",
                    path.display(),
                    file.display(),
                    place
                )));
            }
        }
        if n > 0 {
            resources.pop();
        }
    }
    Ok(())
}

/// The samplers `baked` replaces, each checked to exist and to be baked once.
fn replaced_samplers(doc: &Value, baked: &[BakedAnimation]) -> Result<BTreeSet<SamplerId>> {
    let mut set = BTreeSet::new();
    for anim in baked {
        for s in &anim.samplers {
            let place = format!("animations[{}].samplers[{}]", anim.index, s.sampler);
            let exists = doc
                .get("animations")
                .and_then(|a| a.get(anim.index))
                .and_then(|a| a.get("samplers"))
                .and_then(|a| a.get(s.sampler))
                .is_some_and(Value::is_object);
            if !exists {
                return Err(Error::input(place, "baked sampler does not exist"));
            }
            if !set.insert((anim.index, s.sampler)) {
                return Err(Error::input(place, "sampler baked twice"));
            }
        }
    }
    Ok(set)
}

/// The `usize` at `obj[key]`, or `default` when absent.
fn usize_field(obj: &Value, key: &str, default: Option<usize>, place: &str) -> Result<usize> {
    match obj.get(key) {
        None => default.ok_or_else(|| Error::input(place, format!("{key} is missing"))),
        Some(v) => v
            .as_u64()
            .and_then(|n| usize::try_from(n).ok())
            .ok_or_else(|| {
                Error::input(format!("{place}.{key}"), format!("not a byte count: {v}"))
            }),
    }
}

/// The extensions whose bufferView object carries its own `buffer` / `byteOffset` /
/// `byteLength` (the compressed bytes; the view's own range is the uncompressed fallback).
const MESHOPT: [&str; 2] = ["EXT_meshopt_compression", "KHR_meshopt_compression"];

/// Copy the `byteOffset` / `byteLength` range of `buffers[obj.buffer]` to the end of `bin`
/// (keeping its offset modulo 4) and point `obj` at the copy in buffer 0.
fn copy_range(obj: &mut Value, place: &str, buffers: &[Bytes], bin: &mut Content) -> Result<()> {
    let b = index_of(
        obj.get("buffer").unwrap_or(&Value::Null),
        &format!("{place}.buffer"),
        "buffer",
        buffers.len(),
    )?;
    let offset = usize_field(obj, "byteOffset", Some(0), place)?;
    let length = usize_field(obj, "byteLength", None, place)?;
    let src = buffers.get(b).map_or(&[][..], Bytes::as_slice);
    let bytes = offset
        .checked_add(length)
        .and_then(|end| src.get(offset..end))
        .ok_or_else(|| {
            Error::input(
                place,
                format!(
                    "bytes {offset}..{} are outside buffer {b} ({} bytes)",
                    offset.saturating_add(length),
                    src.len()
                ),
            )
        })?;
    bin.pad_to(offset);
    let new_offset = bin.len();
    bin.push_bytes(bytes);
    let Some(map) = obj.as_object_mut() else {
        return Err(Error::input(place, "not an object"));
    };
    map.insert("buffer".into(), Value::from(0));
    map.insert("byteOffset".into(), Value::from(new_offset));
    Ok(())
}

/// Copy every kept bufferView's bytes into `bin` and point the view at them (buffer 0).
/// A meshopt-compressed view's compressed bytes are copied right after its own, and its
/// extension object re-pointed the same way.
fn copy_kept_views(
    doc: &mut Value,
    views_map: &[Option<usize>],
    buffers: &[Bytes],
    bin: &mut Content,
) -> Result<()> {
    let Some(views) = doc.get_mut("bufferViews").and_then(Value::as_array_mut) else {
        return Ok(());
    };
    for (i, view) in views.iter_mut().enumerate() {
        if views_map.get(i).copied().flatten().is_none() {
            continue;
        }
        let place = format!("bufferViews[{i}]");
        copy_range(view, &place, buffers, bin)?;
        for ext in MESHOPT {
            if let Some(obj) = view.get_mut("extensions").and_then(|e| e.get_mut(ext)) {
                copy_range(obj, &format!("{place}.extensions.{ext}"), buffers, bin)?;
            }
        }
    }
    Ok(())
}

/// The top-level array `key`, created when absent.
fn array_mut<'a>(doc: &'a mut Value, key: &str) -> Result<&'a mut Vec<Value>> {
    let obj = doc
        .as_object_mut()
        .ok_or_else(|| Error::input("", "the document is not a JSON object"))?;
    obj.entry(key)
        .or_insert_with(|| Value::Array(Vec::new()))
        .as_array_mut()
        .ok_or_else(|| Error::input(key, "not an array"))
}

/// Append `values` as a new bufferView (4-aligned, little-endian f32) and a FLOAT accessor
/// over it; returns the accessor's index.
fn push_floats(
    doc: &mut Value,
    bin: &mut Content,
    values: impl Into<Samples>,
    count: usize,
    ty: &str,
    min_max: Option<(f32, f32)>,
) -> Result<usize> {
    bin.pad_to(0);
    let offset = bin.len();
    let values = values.into();
    let byte_length = values.len() * 4;
    bin.push_floats(values);
    let views = array_mut(doc, "bufferViews")?;
    let view = views.len();
    let mut v = Map::new();
    v.insert("buffer".into(), Value::from(0));
    v.insert("byteOffset".into(), Value::from(offset));
    v.insert("byteLength".into(), Value::from(byte_length));
    views.push(Value::Object(v));

    let accessors = array_mut(doc, "accessors")?;
    let index = accessors.len();
    let mut a = Map::new();
    a.insert("bufferView".into(), Value::from(view));
    a.insert("componentType".into(), Value::from(FLOAT));
    a.insert("count".into(), Value::from(count));
    a.insert("type".into(), Value::from(ty));
    if let Some((min, max)) = min_max {
        a.insert("min".into(), Value::from(vec![f64::from(min)]));
        a.insert("max".into(), Value::from(vec![f64::from(max)]));
    }
    accessors.push(Value::Object(a));
    Ok(index)
}

/// Whether each baked sampler's values are all finite, sampler by sampler in document
/// order, the samplers in parallel (one pass each without an early exit: it vectorizes).
fn all_finite(baked: &[BakedAnimation]) -> Vec<bool> {
    baked
        .par_iter()
        .flat_map_iter(|a| a.samplers.iter())
        .map(|s| s.values.iter().fold(true, |ok, v| ok & v.is_finite()))
        .collect()
}

/// Write the baked animations' storage and point their samplers at it. `finite` is
/// [`all_finite`] of `baked`.
fn append_baked(
    doc: &mut Value,
    baked: Vec<BakedAnimation>,
    finite: &[bool],
    bin: &mut Content,
) -> Result<()> {
    let mut finite = finite.iter();
    for anim in baked {
        if anim.samplers.is_empty() {
            continue;
        }
        let place = format!("animations[{}]", anim.index);
        let (Some(&first), Some(&last)) = (anim.times.first(), anim.times.last()) else {
            return Err(Error::input(place, "baked animation has no sample times"));
        };
        let increasing = anim.times.windows(2).all(|w| matches!(w, [a, b] if a < b));
        if !first.is_finite() || !last.is_finite() || !increasing {
            return Err(Error::input(
                place,
                "baked sample times are not finite and strictly increasing",
            ));
        }
        let n = anim.times.len();
        let input = push_floats(doc, bin, anim.times, n, "SCALAR", Some((first, last)))?;
        for s in anim.samplers {
            let place = format!("animations[{}].samplers[{}]", anim.index, s.sampler);
            let (count, ok_width) = match s.accessor_type {
                "VEC3" => (n, s.width == 3),
                "VEC4" => (n, s.width == 4),
                "SCALAR" => (n.saturating_mul(s.width), s.width >= 1),
                other => {
                    return Err(Error::input(
                        place,
                        format!("unsupported baked accessor type {other}"),
                    ))
                }
            };
            if !ok_width || n.checked_mul(s.width) != Some(s.values.len()) {
                return Err(Error::input(
                    place,
                    format!(
                        "baked output has {} values, expected {n} times × {} ({})",
                        s.values.len(),
                        s.width,
                        s.accessor_type
                    ),
                ));
            }
            if finite.next() != Some(&true) {
                return Err(Error::input(place, "baked output values are not finite"));
            }
            let output = push_floats(doc, bin, s.values, count, s.accessor_type, None)?;
            let sampler = doc
                .get_mut("animations")
                .and_then(|a| a.get_mut(anim.index))
                .and_then(|a| a.get_mut("samplers"))
                .and_then(|a| a.get_mut(s.sampler))
                .and_then(Value::as_object_mut)
                .ok_or_else(|| Error::input(place.as_str(), "baked sampler does not exist"))?;
            sampler.insert("input".into(), Value::from(input));
            sampler.insert("output".into(), Value::from(output));
            sampler.insert("interpolation".into(), Value::from("LINEAR"));
        }
    }
    Ok(())
}

/// The folder a file's relative URIs resolve against.
fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Move `data:` images into the BIN chunk (GLB) and keep relative image files reachable
/// from the output's folder.
fn rewrite_images(
    doc: &mut Value,
    asset: &Asset,
    out: &Path,
    format: OutputFormat,
    bin: &mut Content,
    warnings: &mut Vec<Warning>,
) -> Result<()> {
    let n_images = compact::array_len(doc, "images");
    let in_dir = uri::resolve(&asset.dir);
    let out_dir = uri::resolve(folder_of(out));
    for i in 0..n_images {
        let place = format!("images[{i}].uri");
        let Some(image_uri) = doc
            .get("images")
            .and_then(|a| a.get(i))
            .and_then(|im| im.get("uri"))
            .and_then(Value::as_str)
            .map(str::to_owned)
        else {
            continue;
        };
        if image_uri.starts_with("data:") {
            if format == OutputFormat::Glb {
                embed_data_image(doc, i, &image_uri, bin, warnings)?;
            }
            continue;
        }
        if uri::has_scheme(&image_uri) || image_uri.starts_with('/') {
            continue;
        }
        let Some(decoded) = uri::percent_decode(&image_uri) else {
            warnings.push(Warning::new(
                place,
                "not a valid percent-encoded URI; kept as it is",
            ));
            continue;
        };
        let file = uri::absolute_lexical(&in_dir.join(&decoded));
        if !file.is_file() {
            warnings.push(Warning::new(
                place.as_str(),
                format!("file not found: {}", file.display()),
            ));
        }
        if in_dir == out_dir {
            continue;
        }
        let Some(rel) = uri::relative_path(&out_dir, &file) else {
            warnings.push(Warning::new(
                place,
                "no relative path from the output's folder to the image; kept as it is",
            ));
            continue;
        };
        if let Some(obj) = doc
            .get_mut("images")
            .and_then(|a| a.get_mut(i))
            .and_then(Value::as_object_mut)
        {
            obj.insert("uri".into(), Value::from(uri::percent_encode(&rel)));
        }
    }
    Ok(())
}

/// Move the base64 `data:` image `i` into a new bufferView of `bin`.
fn embed_data_image(
    doc: &mut Value,
    i: usize,
    image_uri: &str,
    bin: &mut Content,
    warnings: &mut Vec<Warning>,
) -> Result<()> {
    let place = format!("images[{i}].uri");
    let Some(data) = uri::parse_data_uri(image_uri) else {
        warnings.push(Warning::new(place, "not a base64 data: URI; kept as it is"));
        return Ok(());
    };
    let declared = doc
        .get("images")
        .and_then(|a| a.get(i))
        .and_then(|im| im.get("mimeType"))
        .and_then(Value::as_str)
        .map(str::to_owned);
    let mime = declared.clone().or_else(|| {
        if data.mime.starts_with("image/") {
            Some(data.mime.clone())
        } else {
            uri::sniff_image_mime(&data.bytes).map(str::to_owned)
        }
    });
    let Some(mime) = mime else {
        warnings.push(Warning::new(
            place,
            "unknown image type; kept as a data: URI",
        ));
        return Ok(());
    };
    bin.pad_to(0);
    let offset = bin.len();
    bin.push_bytes(&data.bytes);
    let views = array_mut(doc, "bufferViews")?;
    let view = views.len();
    let mut v = Map::new();
    v.insert("buffer".into(), Value::from(0));
    v.insert("byteOffset".into(), Value::from(offset));
    v.insert("byteLength".into(), Value::from(data.bytes.len()));
    views.push(Value::Object(v));
    if let Some(obj) = doc
        .get_mut("images")
        .and_then(|a| a.get_mut(i))
        .and_then(Value::as_object_mut)
    {
        obj.shift_remove("uri");
        obj.insert("bufferView".into(), Value::from(view));
        if declared.is_none() {
            obj.insert("mimeType".into(), Value::from(mime));
        }
    }
    Ok(())
}

/// The `.bin` beside a `.gltf` output, and its URI.
fn bin_path(out: &Path) -> Result<(PathBuf, String)> {
    let stem = out.file_stem().and_then(|s| s.to_str()).ok_or_else(|| {
        Error::usage(format!(
            "the output name must be valid UTF-8 text: {}",
            out.display()
        ))
    })?;
    let name = format!("{stem}.bin");
    let uri = uri::percent_encode(&name);
    Ok((out.with_file_name(name), uri))
}

/// Make `buffers` the one merged buffer (or remove it when there is no data).
fn set_buffer(doc: &mut Value, format: OutputFormat, bin_uri: Option<&str>, bin: &Content) {
    let Some(obj) = doc.as_object_mut() else {
        return;
    };
    if bin.is_empty() {
        obj.shift_remove("buffers");
        return;
    }
    let mut buf = obj
        .get("buffers")
        .and_then(|b| b.get(0))
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default();
    let uri = match format {
        OutputFormat::Glb => None,
        OutputFormat::Gltf => bin_uri.map(str::to_owned),
        OutputFormat::Embedded => Some(uri::data_uri("application/octet-stream", &bin.to_vec())),
    };
    match uri {
        None => {
            buf.shift_remove("uri");
        }
        Some(u) if buf.contains_key("uri") => {
            buf.insert("uri".into(), Value::from(u));
        }
        Some(u) => {
            buf.shift_insert(0, "uri".into(), Value::from(u));
        }
    }
    buf.insert("byteLength".into(), Value::from(bin.len()));
    obj.insert("buffers".into(), Value::Array(vec![Value::Object(buf)]));
}

/// `asset.generator` = this tool; every other key of `asset` stays.
fn set_generator(doc: &mut Value) -> Result<()> {
    let asset = doc
        .get_mut("asset")
        .and_then(Value::as_object_mut)
        .ok_or_else(|| Error::input("asset", "missing or not an object"))?;
    asset.insert("generator".into(), Value::from(GENERATOR));
    Ok(())
}

/// glTF forbids empty top-level arrays.
fn drop_if_empty(doc: &mut Value, key: &str) {
    if let Some(obj) = doc.as_object_mut() {
        if obj
            .get(key)
            .and_then(Value::as_array)
            .is_some_and(Vec::is_empty)
        {
            obj.shift_remove(key);
        }
    }
}

/// Pretty JSON with a final newline.
fn pretty(doc: &Value) -> Result<Vec<u8>> {
    let mut bytes = serde_json::to_vec_pretty(doc).map_err(|e| Error::input("", e.to_string()))?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// A binary glTF: header, JSON chunk (space-padded), BIN chunk (zero-padded) when there is data.
///
/// The header, JSON chunk and BIN chunk header are one small piece in front of `bin`'s own
/// pieces: the samples are neither copied nor moved to make room (issue 6).
fn glb(doc: &Value, bin: Content) -> Result<Content> {
    let mut json = serde_json::to_vec(doc).map_err(|e| Error::input("", e.to_string()))?;
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let bin_padded = bin.len().div_ceil(4) * 4;
    let total = 12 + 8 + json.len() + if bin.is_empty() { 0 } else { 8 + bin_padded };
    let too_big = || Error::limit("", "the output exceeds the 4 GiB a .glb can hold");
    let total32 = u32::try_from(total).map_err(|_| too_big())?;
    let json32 = u32::try_from(json.len()).map_err(|_| too_big())?;
    let bin32 = u32::try_from(bin_padded).map_err(|_| too_big())?;

    let mut head = Vec::with_capacity(12 + 8 + json.len() + 8);
    head.extend_from_slice(b"glTF");
    head.extend_from_slice(&2u32.to_le_bytes());
    head.extend_from_slice(&total32.to_le_bytes());
    head.extend_from_slice(&json32.to_le_bytes());
    head.extend_from_slice(b"JSON");
    head.extend_from_slice(&json);
    if bin.is_empty() {
        return Ok(Content::from(head));
    }
    head.extend_from_slice(&bin32.to_le_bytes());
    head.extend_from_slice(b"BIN\0");
    let mut out = Content::from(head);
    out.append(bin);
    // The BIN chunk's padding: zeros after the data.
    out.pad_to(0);
    Ok(out)
}

/// Makes temporary names unique within this process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Write `bytes` to a new temporary file beside `dest`; returns its path.
///
/// No fsync: the promise is that a reader never sees a half-written asset, even if this
/// process is killed mid-write, and renaming a complete temporary over the destination
/// keeps it (the kernel has every byte once `write` returns). Surviving a power cut or a
/// kernel crash is a different promise (durability), which would cost an fsync of every
/// output — on the reference asset that was 100–400 ms of a ~2 s bake, waiting on the disk
/// — and is left to the caller (`sync`, or the build system that owns the files).
/// Measured in issue 6.
fn write_temp(dest: &Path, content: &Content) -> Result<PathBuf> {
    let (tmp, mut file) = create_temp(dest)?;
    let written = content.write_to(&mut file);
    drop(file);
    match written {
        Ok(()) => Ok(tmp),
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(Error::io(dest, &e))
        }
    }
}

/// A new, empty temporary file beside `dest` (`.NAME.tmp-PID-N`), open for reading and
/// writing (a mapping of it needs both), and its path.
fn create_temp(dest: &Path) -> Result<(PathBuf, fs::File)> {
    let name = dest.file_name().ok_or_else(|| {
        Error::io(
            dest,
            &std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
        )
    })?;
    let dir = folder_of(dest);
    let pid = std::process::id();
    let mut attempts = 0;
    loop {
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{}.tmp-{pid}-{n}", name.to_string_lossy()));
        match OpenOptions::new()
            .read(true)
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempts < 100 => {
                attempts += 1;
            }
            Err(e) => return Err(Error::io(dest, &e)),
        }
    }
}

/// The environment variable of the fault-injection hook in [`write_atomic`].
pub const FAULT_ENV: &str = "GLTF_RESAMPLE_FAULT";

/// Fault injection for tests of the kill guarantee: with `GLTF_RESAMPLE_FAULT=abort-before-rename`
/// the process aborts (`std::process::abort`, as abrupt as a `kill -9`: no destructors, no
/// clean-up) once every temporary file of a [`write_atomic`] call is written (not synced) and
/// before the first rename. What is left is what a kill at the worst moment leaves: the
/// destinations untouched and `.NAME.tmp-PID-N` files beside them. Any other value, or no
/// variable, does nothing.
fn fault_before_rename() {
    if std::env::var_os(FAULT_ENV).is_some_and(|v| v == "abort-before-rename") {
        std::process::abort();
    }
}

/// Write every file of `encoded` (temporary file in the same folder, then rename).
/// Returns the total bytes written.
///
/// All temporaries are written before the first rename (not fsynced: see `write_temp`); the main file (the
/// first) is renamed last, so a reader never sees a new `.gltf` pointing at an old `.bin`.
/// On failure every temporary not yet renamed is removed and the error names the
/// destination.
///
/// Temporary files are named `.NAME.tmp-PID-N` (NAME the destination's file name, PID this
/// process, N a counter). If the process is killed before a rename, such a file may be left
/// beside the destination, which itself is untouched; the leftover is safe to delete. Files
/// of that name from other runs are never touched. See [`FAULT_ENV`] for the test hook.
pub fn write_atomic(encoded: &Encoded) -> Result<u64> {
    let mut temps: Vec<(PathBuf, &Path)> = Vec::with_capacity(encoded.files.len());
    let mut result = Ok(());
    for (dest, content) in &encoded.files {
        match write_temp(dest, content) {
            Ok(tmp) => temps.push((tmp, dest)),
            Err(e) => {
                result = Err(e);
                break;
            }
        }
    }
    rename_all(result, temps)?;
    Ok(encoded.files.iter().map(|(_, b)| b.len() as u64).sum())
}

/// The end of [`write_atomic`]: when `written` is Ok, rename every temporary over its
/// destination, the first (the main file) last; then remove any temporary left.
fn rename_all(written: Result<()>, mut temps: Vec<(PathBuf, &Path)>) -> Result<()> {
    let mut result = written;
    if result.is_ok() {
        fault_before_rename();
        while let Some((tmp, dest)) = temps.pop() {
            if let Err(e) = fs::rename(&tmp, dest) {
                let _ = fs::remove_file(&tmp);
                result = Err(Error::io(dest, &e));
                break;
            }
        }
    }
    for (tmp, _) in temps {
        let _ = fs::remove_file(tmp);
    }
    result
}

/// Whether `a` and `b` name the same file: canonical paths (and on Unix the same device and
/// inode, catching hard links) when both exist, resolved paths otherwise.
pub fn same_file(a: &Path, b: &Path) -> bool {
    if let (Ok(ca), Ok(cb)) = (a.canonicalize(), b.canonicalize()) {
        if ca == cb {
            return true;
        }
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt as _;
            if let (Ok(ma), Ok(mb)) = (fs::metadata(&ca), fs::metadata(&cb)) {
                return ma.dev() == mb.dev() && ma.ino() == mb.ino();
            }
        }
        return false;
    }
    uri::resolve(a) == uri::resolve(b)
}

#[cfg(test)]
mod tests;
