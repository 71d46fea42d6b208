//! Buffer URIs: `data:` URIs (base64) and relative file references confined to the asset's
//! folder (no absolute paths, no other schemes, no `..` or symlink escapes).
//!
//! Functions here return a plain message on failure (with its [`Code`] where one function
//! finds several conditions); the caller places it (`buffers[i].uri`).

use std::path::{Component, Path, PathBuf};

use base64::engine::general_purpose::{GeneralPurpose, GeneralPurposeConfig};
use base64::engine::DecodePaddingMode;
use base64::Engine;

use super::bytes::Bytes;
use crate::error::Code;

/// Base64 as exporters write it: standard alphabet, padding optional.
const BASE64: GeneralPurpose = GeneralPurpose::new(
    &base64::alphabet::STANDARD,
    GeneralPurposeConfig::new()
        .with_decode_padding_mode(DecodePaddingMode::Indifferent)
        .with_decode_allow_trailing_bits(true),
);

/// The media types glTF defines for buffer data.
const BUFFER_MEDIA_TYPES: [&str; 2] = ["application/octet-stream", "application/gltf-buffer"];

/// Whether `uri` is a `data:` URI (scheme compared case-insensitively).
pub fn is_data_uri(uri: &str) -> bool {
    uri.get(..5)
        .is_some_and(|s| s.eq_ignore_ascii_case("data:"))
}

/// A decoded `data:` URI.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DataUri {
    /// The media type as written (may be empty).
    pub media_type: String,
    /// The decoded bytes.
    pub bytes: Vec<u8>,
}

impl DataUri {
    /// Whether the media type is one glTF defines for buffers.
    pub fn is_buffer_media_type(&self) -> bool {
        BUFFER_MEDIA_TYPES
            .iter()
            .any(|m| m.eq_ignore_ascii_case(&self.media_type))
    }
}

/// Decode a `data:[<media type>][;params];base64,<data>` URI. glTF requires base64.
pub fn decode_data_uri(uri: &str) -> Result<DataUri, String> {
    let rest = uri.get(5..).ok_or("not a data: URI")?;
    let (header, body) = rest
        .split_once(',')
        .ok_or("data: URI has no ',' before its data")?;
    let mut params = header.split(';');
    let media_type = params.next().unwrap_or("").trim().to_string();
    if !params.any(|p| p.trim().eq_ignore_ascii_case("base64")) {
        return Err("data: URI is not base64-encoded (glTF requires ';base64')".into());
    }
    let bytes = BASE64
        .decode(body.trim())
        .map_err(|e| format!("malformed base64 in data: URI: {e}"))?;
    Ok(DataUri { media_type, bytes })
}

/// Decode `%XX` escapes; the result must be UTF-8.
pub fn percent_decode(s: &str) -> Result<String, String> {
    let raw = s.as_bytes();
    let mut out = Vec::with_capacity(raw.len());
    let mut i = 0;
    while let Some(&b) = raw.get(i) {
        if b == b'%' {
            let hex = raw
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent escape at byte {i} of '{s}'"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(b);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("'{s}' does not decode to UTF-8"))
}

/// The scheme of `uri` (`http` in `http://…`), if it has one.
fn scheme(uri: &str) -> Option<&str> {
    let (head, _) = uri.split_once(':')?;
    let mut chars = head.chars();
    let first = chars.next()?;
    (first.is_ascii_alphabetic()
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.')))
    .then_some(head)
}

/// Resolve a relative file URI against `dir` (the asset's canonical folder) and return the
/// canonical path of an existing regular file inside `dir`.
pub fn resolve_relative(dir: &Path, uri: &str) -> Result<PathBuf, (Code, String)> {
    let invalid = |m: String| (Code::BufferUriInvalid, m);
    if let Some(s) = scheme(uri) {
        return Err(invalid(if s.len() == 1 {
            format!("'{uri}' is an absolute path; only paths relative to the asset are allowed")
        } else {
            format!("URI scheme '{s}:' is not allowed; only data: URIs and relative paths are")
        }));
    }
    let decoded = percent_decode(uri).map_err(invalid)?;
    if decoded.contains('\0') {
        return Err(invalid(format!("'{uri}' contains a NUL character")));
    }
    if decoded.starts_with('/') || decoded.starts_with('\\') {
        return Err(invalid(format!(
            "'{uri}' is an absolute path; only paths relative to the asset are allowed"
        )));
    }
    let mut parts: Vec<&str> = Vec::new();
    for part in decoded.split(['/', '\\']) {
        match part {
            "" | "." => {}
            ".." => {
                if parts.pop().is_none() {
                    return Err(invalid(format!("'{uri}' leaves the asset's folder")));
                }
            }
            p => parts.push(p),
        }
    }
    if parts.is_empty() {
        return Err(invalid(format!("'{uri}' does not name a file")));
    }
    let mut full = dir.to_path_buf();
    for p in &parts {
        // A part that still parses as something other than a plain name (e.g. `C:` on
        // Windows) could replace the base; refuse it.
        let mut comps = Path::new(p).components();
        match (comps.next(), comps.next()) {
            (Some(Component::Normal(_)), None) => full.push(p),
            _ => {
                return Err(invalid(format!(
                    "'{uri}' has a path part '{p}' that is not a plain name"
                )))
            }
        }
    }
    let canonical = match full.canonicalize() {
        Ok(c) => c,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err((
                Code::BufferFileMissing,
                format!("file '{decoded}' not found next to the asset"),
            ))
        }
        Err(e) => {
            return Err((
                Code::BufferFileUnreadable,
                format!("cannot resolve '{decoded}': {e}"),
            ))
        }
    };
    if !canonical.starts_with(dir) {
        return Err(invalid(format!(
            "'{decoded}' resolves outside the asset's folder (through a symlink)"
        )));
    }
    if !canonical.is_file() {
        return Err((
            Code::BufferFileUnreadable,
            format!("'{decoded}' is not a regular file"),
        ));
    }
    Ok(canonical)
}

/// Read the first `len` bytes of `path` (mapped when large, see [`Bytes`]); shorter files are
/// an error (checked before reading).
pub fn read_prefix(path: &Path, len: u64) -> Result<Bytes, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("cannot open: {e}"))?;
    let have = file
        .metadata()
        .map_err(|e| format!("cannot stat: {e}"))?
        .len();
    if have < len {
        return Err(format!(
            "byteLength is {len} but the file has only {have} bytes"
        ));
    }
    let cap = usize::try_from(len).map_err(|_| format!("byteLength {len} is too large"))?;
    super::read::read_len(&file, cap).map_err(|e| match e.kind() {
        std::io::ErrorKind::UnexpectedEof => {
            format!("byteLength is {len} but fewer bytes could be read")
        }
        _ => format!("cannot read: {e}"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_uri_decodes_both_media_types() {
        let d = decode_data_uri("data:application/gltf-buffer;base64,AAECAw==").unwrap();
        assert_eq!(d.bytes, vec![0, 1, 2, 3]);
        assert!(d.is_buffer_media_type());
        let d = decode_data_uri("data:application/octet-stream;base64,AAECAw").unwrap();
        assert_eq!(d.bytes, vec![0, 1, 2, 3]);
        let d = decode_data_uri("data:text/plain;base64,AA==").unwrap();
        assert!(!d.is_buffer_media_type());
    }

    #[test]
    fn data_uri_errors() {
        let e = decode_data_uri("data:application/octet-stream;base64,AA*A").unwrap_err();
        assert!(e.contains("malformed base64"), "{e}");
        let e = decode_data_uri("data:application/octet-stream,AAAA").unwrap_err();
        assert!(e.contains("not base64"), "{e}");
        let e = decode_data_uri("data:application/octet-stream;base64").unwrap_err();
        assert!(e.contains("no ','"), "{e}");
    }

    #[test]
    fn percent_escapes() {
        assert_eq!(percent_decode("a%20b%2Fc").unwrap(), "a b/c");
        assert_eq!(percent_decode("%C3%A9").unwrap(), "é");
        assert!(percent_decode("a%2").unwrap_err().contains("bad percent"));
        assert!(percent_decode("a%zz").unwrap_err().contains("bad percent"));
        assert!(percent_decode("%FF").unwrap_err().contains("UTF-8"));
    }

    #[test]
    fn schemes_and_absolute_paths_are_refused() {
        let dir = std::env::temp_dir().canonicalize().unwrap();
        for (uri, want) in [
            ("http://example.com/a.bin", "scheme 'http:'"),
            ("file:///etc/passwd", "scheme 'file:'"),
            ("/etc/passwd", "absolute path"),
            ("%2Fetc%2Fpasswd", "absolute path"),
            ("C:/x.bin", "absolute path"),
            ("../x.bin", "leaves the asset's folder"),
            ("a/../../x.bin", "leaves the asset's folder"),
            ("%2E%2E/x.bin", "leaves the asset's folder"),
            ("", "does not name a file"),
            ("no-such-file-gltf-resample.bin", "not found"),
        ] {
            let (code, e) = resolve_relative(&dir, uri).unwrap_err();
            assert!(e.contains(want), "{uri}: {e}");
            let missing = want == "not found";
            assert_eq!(code == Code::BufferFileMissing, missing, "{uri}: {code:?}");
        }
    }
}
