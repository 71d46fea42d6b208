//! Bytes out: the encoder, which edits the input's document around the baked animations
//! and lays out the output files in memory ([`Encoded`]), and the destinations of those
//! files ([`Sink`]).
//!
//! This file is the encoder's sequence of steps; each step is its own module: `compact`
//! (removing what only the replaced samplers used, renumbering indices), `storage` (the one
//! output buffer: kept views, new animation data), `images`, `format` (the encodings and
//! their file names), `glb` (the binary container), `content` (the bytes of a file as
//! pieces, samples not copied). Where the files go: `sink` (memory or files), `atomic`
//! (temporaries and renames), `fill` (the baked values written as they are computed).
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
//! input errors); and an output file (the `.bin`) that would replace a file the input
//! still uses (a usage error, `OUTPUT_OVERWRITES_INPUT`).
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

mod atomic;
mod compact;
mod content;
mod fill;
mod format;
mod glb;
mod images;
mod sink;
mod storage;
mod uri;

pub use atomic::{write_atomic, FAULT_ENV};
pub use content::Content;
pub(crate) use fill::{write_filling, Filled};
pub use format::OutputFormat;
pub use sink::Sink;
pub(crate) use sink::{create_output_dir, deliver};
pub use uri::same_file;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::baked::BakedAnimation;
use crate::error::{Code, Error, Result, Warning};
use crate::io::source::Asset;

use crate::io::anim_bytes::AnimationBytes;
use compact::SamplerId;
use format::{bin_path, pretty};
use glb::glb;
use images::rewrite_images;
use storage::{all_finite, append_baked, copy_kept_views, set_buffer};

/// The `asset.generator` written into every output.
pub const GENERATOR: &str = concat!("gltf-resample ", env!("CARGO_PKG_VERSION"));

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
/// Errors are input errors placed in the input document (a reference to an object that
/// does not exist, a bufferView outside its buffer, a baked sampler that is not in the
/// document, baked data that is not what [`BakedAnimation`] promises), a limit
/// (`GLB_OUTPUT_TOO_LARGE`) when a `.glb` would exceed 4 GiB, or a usage error
/// (`OUTPUT_OVERWRITES_INPUT`) when an output file would
/// replace a file the input still uses. Input errors carry no file; the caller attaches the
/// input's. Nothing is written here: see [`write_atomic`].
pub fn encode(
    asset: &Asset,
    baked: &[BakedAnimation],
    out: &Path,
    format: OutputFormat,
) -> Result<Encoded> {
    encode_with(asset, None, baked.to_vec(), Values::Baked, out, format).map(|(e, _)| e)
}

/// What the baked values handed to [`encode_with`] are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Values {
    /// The bake's values: each is checked to be finite.
    Baked,
    /// The shape of a bake whose values are not computed yet (`samples::placeholders`),
    /// for a writer that computes them in place (`fill`): the files and their layout do not
    /// depend on the values, and the bake checks every value it computes.
    Placeholders,
}

/// The encoder behind [`encode`]. `doc` is the copy of `asset.json` to edit, when the caller
/// made one (the pipeline makes it while the tracks are decoded, off this single-threaded
/// step; `None`: copied here). The baked animations are taken by value: their sample vectors
/// become pieces of the output [`Content`] as they are, not copies. With the files, the
/// output's animation bytes ([`AnimationBytes`]: the whole and per animation).
pub(crate) fn encode_with(
    asset: &Asset,
    doc: Option<Value>,
    baked: Vec<BakedAnimation>,
    values: Values,
    out: &Path,
    format: OutputFormat,
) -> Result<(Encoded, AnimationBytes)> {
    let finite = || {
        if values == Values::Baked {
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
        return Err(Error::new(
            Code::JsonNotObject,
            "",
            "the document is not a JSON object",
        ));
    }
    let replaced = replaced_samplers(&doc, &baked)?;

    let plan = compact::plan(&mut doc, &replaced)?;
    let mut warnings = Vec::new();
    if let Some(held) = &plan.held {
        warnings.push(Warning::new(
            Code::ExtensionMayHoldIndices,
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

    let animation_bytes = AnimationBytes::of(&doc);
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
    Ok((Encoded { files, warnings }, animation_bytes))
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
                return Err(Error::usage(
                    Code::OutputOverwritesInput,
                    format!(
                    "{} would overwrite {} ({}), which the input uses; choose another output name",
                    path.display(),
                    file.display(),
                    place
                ),
                ));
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
                return Err(Error::new(
                    Code::BakedDataInvalid,
                    place,
                    "baked sampler does not exist",
                ));
            }
            if !set.insert((anim.index, s.sampler)) {
                return Err(Error::new(
                    Code::BakedDataInvalid,
                    place,
                    "sampler baked twice",
                ));
            }
        }
    }
    Ok(set)
}

/// `asset.generator` = this tool; every other key of `asset` stays.
fn set_generator(doc: &mut Value) -> Result<()> {
    let asset = doc
        .get_mut("asset")
        .and_then(Value::as_object_mut)
        .ok_or_else(|| Error::new(Code::WrongType, "asset", "missing or not an object"))?;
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

#[cfg(test)]
mod tests;
