//! URI and path helpers for the writer: percent-encoding and -decoding, `data:` URIs,
//! relative paths between folders, whether two paths name one file, and image type
//! sniffing.

use std::path::{Component, Path, PathBuf};

use base64::Engine as _;

/// Bytes that may stay literal in a relative URI path we write: RFC 3986 unreserved
/// characters, `/`, and the sub-delimiters that cannot be mistaken for anything else.
/// `:` is encoded so that a first segment never reads as a scheme.
fn is_literal(b: u8) -> bool {
    b.is_ascii_alphanumeric()
        || matches!(
            b,
            b'-' | b'.'
                | b'_'
                | b'~'
                | b'/'
                | b'!'
                | b'$'
                | b'&'
                | b'\''
                | b'('
                | b')'
                | b'*'
                | b'+'
                | b','
                | b';'
                | b'='
                | b'@'
        )
}

/// Percent-encode a relative path (`/`-separated) for use as a glTF URI.
pub(crate) fn percent_encode(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    for &b in path.as_bytes() {
        if is_literal(b) {
            out.push(char::from(b));
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// Decode `%XX` escapes; `None` when an escape is malformed or the result is not UTF-8.
pub(crate) fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while let Some(&b) = bytes.get(i) {
        if b == b'%' {
            let hex = bytes.get(i + 1..i + 3)?;
            let hex = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Whether `uri` has a scheme (`data:`, `http:`, `file:`, ...): such URIs are not relative
/// file references.
pub(crate) fn has_scheme(uri: &str) -> bool {
    let Some(colon) = uri.find(':') else {
        return false;
    };
    let scheme = &uri[..colon];
    let mut chars = scheme.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'))
}

/// Why an image URI is not a relative file reference the writer may re-point, or `None`
/// when it is one. `uri` is the URI as written, `decoded` its percent-decoded form, `from`
/// the absolute folder it resolves against. Such a URI is left verbatim: re-pointing it
/// would bake a path of this machine (or a different file) into the output.
pub(crate) fn not_relative_reason(uri: &str, decoded: &str, from: &Path) -> Option<&'static str> {
    if uri.is_empty() {
        return Some("an empty URI");
    }
    let drive = |s: &str| {
        let b = s.as_bytes();
        b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1] == b':'
    };
    if has_scheme(uri) || drive(decoded) {
        // `http:`, `file:`, and a Windows drive (`C:/a.png` reads as scheme `C`; `C%3A/a.png`
        // decodes to one).
        return Some("an absolute URI or a drive path");
    }
    if uri.starts_with('/') || decoded.starts_with('/') {
        return Some("an absolute path");
    }
    if uri.contains('\\') || decoded.contains('\\') {
        return Some("a Windows path (backslashes)");
    }
    if uri.contains(['?', '#']) {
        return Some("a URI with a query or fragment");
    }
    if decoded.contains('\0') {
        return Some("a path with a NUL byte");
    }
    // More `..` than folders above: lexically clamped at the root, it would name another file.
    let mut depth = from
        .components()
        .filter(|c| matches!(c, Component::Normal(_)))
        .count();
    for segment in decoded.split('/') {
        match segment {
            ".." if depth == 0 => return Some("a path climbing above the root"),
            ".." => depth -= 1,
            "" | "." => {}
            _ => depth += 1,
        }
    }
    None
}

/// A decoded `data:` URI.
pub(crate) struct DataUri {
    /// The media type (`image/png`), possibly empty.
    pub mime: String,
    /// The decoded payload.
    pub bytes: Vec<u8>,
}

/// Decode a base64 `data:` URI. `None` when `uri` is not one (or is not base64, or does not
/// decode): the caller then leaves it as it is.
pub(crate) fn parse_data_uri(uri: &str) -> Option<DataUri> {
    let rest = uri.strip_prefix("data:")?;
    let comma = rest.find(',')?;
    let (header, payload) = (&rest[..comma], &rest[comma + 1..]);
    let mut parts = header.split(';');
    let mime = parts.next().unwrap_or_default().trim().to_ascii_lowercase();
    if !parts.any(|p| p.trim().eq_ignore_ascii_case("base64")) {
        return None;
    }
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(payload.trim())
        .ok()?;
    Some(DataUri { mime, bytes })
}

/// A base64 `data:` URI for `bytes`.
pub(crate) fn data_uri(mime: &str, bytes: &[u8]) -> String {
    format!(
        "data:{mime};base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bytes)
    )
}

/// The image media types the Khronos validator accepts in `images[].mimeType`: glTF's own
/// and those of `EXT_texture_webp` and `KHR_texture_basisu`.
pub(crate) const IMAGE_MIME_TYPES: [&str; 4] =
    ["image/png", "image/jpeg", "image/webp", "image/ktx2"];

/// The image media type of `bytes` from its magic number, for the types glTF and its
/// common extensions allow ([`IMAGE_MIME_TYPES`]).
pub(crate) fn sniff_image_mime(bytes: &[u8]) -> Option<&'static str> {
    if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        Some("image/png")
    } else if bytes.starts_with(&[0xFF, 0xD8, 0xFF]) {
        Some("image/jpeg")
    } else if bytes.len() >= 12 && bytes.starts_with(b"RIFF") && bytes.get(8..12) == Some(b"WEBP") {
        Some("image/webp")
    } else if bytes.starts_with(b"\xABKTX 20\xBB\r\n\x1a\n") {
        Some("image/ktx2")
    } else {
        None
    }
}

/// `path` made absolute (against the current folder) with `.` and `..` removed lexically.
pub(crate) fn absolute_lexical(path: &Path) -> PathBuf {
    // An empty path (the folder of a bare file name) is the current folder.
    let path = if path.as_os_str().is_empty() {
        Path::new(".")
    } else {
        path
    };
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// `path` resolved as far as the file system allows: canonical when it exists, otherwise
/// its nearest existing ancestor canonicalized with the rest appended lexically.
pub(crate) fn resolve(path: &Path) -> PathBuf {
    let abs = absolute_lexical(path);
    let mut tail = Vec::new();
    let mut head = abs.as_path();
    loop {
        if let Ok(canon) = head.canonicalize() {
            let mut out = canon;
            for part in tail.iter().rev() {
                out.push(part);
            }
            return out;
        }
        match (head.parent(), head.file_name()) {
            (Some(parent), Some(name)) => {
                tail.push(name.to_os_string());
                head = parent;
            }
            _ => return abs,
        }
    }
}

/// The relative path from folder `from` to `to`, `/`-separated; both should be resolved
/// ([`resolve`]). `None` when there is no relative path (different roots or drives) or a
/// component is not UTF-8.
pub(crate) fn relative_path(from: &Path, to: &Path) -> Option<String> {
    let from: Vec<Component> = from.components().collect();
    let to: Vec<Component> = to.components().collect();
    // Different roots or prefixes (Windows drives): no relative path.
    if from.first() != to.first() {
        return None;
    }
    let common = from.iter().zip(&to).take_while(|(a, b)| a == b).count();
    let mut parts: Vec<String> = Vec::new();
    for _ in common..from.len() {
        parts.push("..".to_string());
    }
    for c in to.get(common..)? {
        parts.push(c.as_os_str().to_str()?.to_string());
    }
    if parts.is_empty() {
        return None;
    }
    Some(parts.join("/"))
}

/// The folder a file's relative URIs resolve against.
pub(crate) fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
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
            if let (Ok(ma), Ok(mb)) = (std::fs::metadata(&ca), std::fs::metadata(&cb)) {
                return ma.dev() == mb.dev() && ma.ino() == mb.ino();
            }
        }
        return false;
    }
    resolve(a) == resolve(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    #[test]
    fn only_plain_relative_paths_are_relative_references() {
        let from = Path::new("/work/assets");
        let why = |u: &str| not_relative_reason(u, &percent_decode(u).unwrap(), from);
        for ok in [
            "a.png",
            "tex/a%20b.png",
            "../shared/a.png",
            "../../a.png",
            "./a.png",
        ] {
            assert_eq!(why(ok), None, "{ok}");
        }
        for bad in [
            "",
            "http://example.com/a.png",
            "file:///tmp/a.png",
            "C:/tex/a.png",
            "c%3A/tex/a.png",
            "%2Fetc/a.png",
            "/abs/a.png",
            "..\\tex\\a.png",
            "tex%5Ca.png",
            "a.png?v=2",
            "a.png#x",
            "../../../a.png",
            "tex/../../../../a.png",
        ] {
            assert!(why(bad).is_some(), "{bad}");
        }
    }

    #[test]
    fn percent_round_trip() {
        let s = "tex/my image#1%:ä.png";
        let e = percent_encode(s);
        assert_eq!(e, "tex/my%20image%231%25%3A%C3%A4.png");
        assert_eq!(percent_decode(&e).as_deref(), Some(s));
        assert_eq!(percent_decode("bad%2"), None);
        assert_eq!(percent_decode("bad%zz"), None);
    }

    #[test]
    fn schemes() {
        assert!(has_scheme("data:image/png;base64,AA=="));
        assert!(has_scheme("https://x/y.png"));
        assert!(!has_scheme("tex/a.png"));
        assert!(!has_scheme("a%3Ab.png"));
        assert!(!has_scheme("1x:y.png"));
    }

    #[test]
    fn data_uris() {
        let d = parse_data_uri("data:image/png;base64,AAEC").expect("decodes");
        assert_eq!(d.mime, "image/png");
        assert_eq!(d.bytes, vec![0, 1, 2]);
        assert!(parse_data_uri("data:text/plain,hello").is_none());
        assert!(parse_data_uri("data:;base64,!!!").is_none());
        assert_eq!(data_uri("a/b", &[0, 1, 2]), "data:a/b;base64,AAEC");
    }

    #[test]
    fn relative_paths() {
        let r = |a: &str, b: &str| relative_path(Path::new(a), Path::new(b));
        assert_eq!(r("/a/b", "/a/c/x.png").as_deref(), Some("../c/x.png"));
        assert_eq!(r("/a", "/a/x.png").as_deref(), Some("x.png"));
        assert_eq!(r("/a/b/c", "/x.png").as_deref(), Some("../../../x.png"));
        assert_eq!(
            absolute_lexical(Path::new("/a/./b/../c")),
            PathBuf::from("/a/c")
        );
        let cwd = std::env::current_dir().expect("cwd");
        assert_eq!(resolve(Path::new("")), resolve(&cwd));
        assert_eq!(resolve(Path::new(".")), resolve(&cwd));
    }

    #[test]
    fn sniffing() {
        assert_eq!(sniff_image_mime(b"\x89PNG\r\n\x1a\nxx"), Some("image/png"));
        assert_eq!(sniff_image_mime(&[0xFF, 0xD8, 0xFF, 0]), Some("image/jpeg"));
        assert_eq!(
            sniff_image_mime(b"RIFF\0\0\0\0WEBPVP8 "),
            Some("image/webp")
        );
        assert_eq!(sniff_image_mime(b"GIF89a"), None);
    }

    #[test]
    fn same_file_sees_through_spellings() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.glb");
        fs::write(&a, b"x").unwrap();
        fs::create_dir(dir.path().join("sub")).unwrap();
        let spelled = dir.path().join("sub").join("..").join("a.glb");
        assert!(same_file(&a, &spelled));
        assert!(!same_file(&a, &dir.path().join("b.glb")));
        assert!(same_file(
            &dir.path().join("new.glb"),
            &dir.path().join("sub/../new.glb")
        ));
        #[cfg(unix)]
        {
            let link = dir.path().join("hard.glb");
            fs::hard_link(&a, &link).unwrap();
            assert!(same_file(&a, &link));
        }
    }
}
