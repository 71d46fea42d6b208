//! Images of the output: in a `.glb`, base64 `data:` images move into the BIN chunk, with a
//! `mimeType` the validator accepts, read from the bytes' signature when it can be; relative
//! image files are never copied, only re-pointed (a relative path from the output's folder
//! to the original file) when the output goes to another folder. Any other URI (a scheme
//! such as `http:` or `file:`, an absolute or drive path, backslashes, a query, a path
//! climbing above the root) is left verbatim, never turned into a path of this machine.

use std::path::Path;

use serde_json::{Map, Value};

use super::storage::array_mut;
use super::uri::folder_of;
use super::{compact, uri, Content, OutputFormat};
use crate::error::{Result, Warning};
use crate::io::source::Asset;

/// Move `data:` images into the BIN chunk (GLB) and keep relative image files reachable
/// from the output's folder.
pub(super) fn rewrite_images(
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
        if let Some(why) = uri::not_relative_reason(&image_uri, &decoded, &in_dir) {
            warnings.push(Warning::new(
                place,
                format!("not a relative file reference ({why}); kept as it is"),
            ));
            continue;
        }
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
    let accepted = |m: &str| uri::IMAGE_MIME_TYPES.contains(&m);
    // The bytes' signature first; without one, what the image or its URI declares, if the
    // validator accepts it.
    let sniffed = uri::sniff_image_mime(&data.bytes);
    let mime = sniffed.map(str::to_owned).or_else(|| {
        [declared.as_deref(), Some(data.mime.as_str())]
            .into_iter()
            .flatten()
            .find(|m| accepted(m))
            .map(str::to_owned)
    });
    let Some(mime) = mime else {
        warnings.push(Warning::new(
            place,
            "unknown image type; kept as a data: URI",
        ));
        return Ok(());
    };
    if let Some(d) = declared.as_deref().filter(|d| *d != mime) {
        warnings.push(Warning::new(
            format!("images[{i}].mimeType"),
            format!("{d} does not match the image's bytes; written as {mime}"),
        ));
    }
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
        // A declared mimeType keeps its place among the keys; a missing one is appended.
        obj.insert("mimeType".into(), Value::from(mime));
    }
    Ok(())
}
