//! The binary glTF container: a 12-byte header, a JSON chunk, an optional BIN chunk.
//!
//! [`split`] checks the header and chunk lengths against the file and returns where the chunks
//! are; it never copies. Errors are placed at `GLB header` or `GLB chunk N`. [`build`] is the
//! inverse for a JSON text and a BIN payload held whole, for tests and minimal containers.

use std::ops::Range;

use crate::error::{Code, Error, Result, Warning};

/// `glTF` as a little-endian u32.
pub const MAGIC: &[u8; 4] = b"glTF";
/// Chunk type of the JSON chunk (`JSON`).
pub const CHUNK_JSON: u32 = 0x4E4F_534A;
/// Chunk type of the binary chunk (`BIN\0`).
pub const CHUNK_BIN: u32 = 0x004E_4942;

/// Where the chunks of a GLB file are, as byte ranges of the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GlbChunks {
    /// The JSON chunk's data (padding included).
    pub json: Range<usize>,
    /// The BIN chunk's data (padding included), when there is one.
    pub bin: Option<Range<usize>>,
}

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Check a GLB file's structure and locate its chunks.
pub fn split(bytes: &[u8], warnings: &mut Vec<Warning>) -> Result<GlbChunks> {
    const HEADER: &str = "GLB header";
    if bytes.len() < 12 {
        return Err(Error::new(
            Code::GlbTooShort,
            HEADER,
            format!("file has {} bytes, a GLB header needs 12", bytes.len()),
        ));
    }
    if bytes.get(..4) != Some(&MAGIC[..]) {
        return Err(Error::new(
            Code::GlbBadMagic,
            HEADER,
            "magic is not 'glTF': this is not a binary glTF file",
        ));
    }
    let version = u32_at(bytes, 4).unwrap_or(0);
    if version != 2 {
        return Err(Error::new(
            Code::GlbBadVersion,
            HEADER,
            format!("container version {version}; only glTF 2.0 (version 2) is supported"),
        ));
    }
    let length = u32_at(bytes, 8).unwrap_or(0) as usize;
    if length != bytes.len() {
        return Err(Error::new(
            Code::GlbLengthMismatch,
            HEADER,
            format!(
                "header gives a total length of {length} bytes but the file has {}",
                bytes.len()
            ),
        ));
    }
    let mut json = None;
    let mut bin = None;
    let mut at = 12usize;
    let mut index = 0usize;
    while at < bytes.len() {
        let place = format!("GLB chunk {index}");
        let left = bytes.len() - at;
        if left < 8 {
            return Err(Error::new(
                Code::GlbChunkTruncated,
                place,
                format!("chunk header needs 8 bytes at offset {at}, only {left} remain"),
            ));
        }
        let chunk_len = u32_at(bytes, at).unwrap_or(0) as usize;
        let chunk_type = u32_at(bytes, at + 4).unwrap_or(0);
        let start = at + 8;
        let end = match start.checked_add(chunk_len) {
            Some(end) if end <= bytes.len() => end,
            _ => {
                return Err(Error::new(Code::GlbChunkTruncated,
                    place,
                    format!(
                        "chunk length {chunk_len} at offset {start} runs past the end of the file ({} bytes remain)",
                        bytes.len() - start
                    ),
                ))
            }
        };
        match (index, chunk_type) {
            (0, CHUNK_JSON) => json = Some(start..end),
            (0, other) => {
                return Err(Error::new(
                    Code::GlbFirstChunkNotJson,
                    place,
                    format!("the first chunk must be JSON, found chunk type 0x{other:08X}"),
                ))
            }
            (1, CHUNK_BIN) => bin = Some(start..end),
            (_, CHUNK_JSON) => {
                return Err(Error::new(
                    Code::GlbChunkOrder,
                    place,
                    "a second JSON chunk",
                ))
            }
            (_, CHUNK_BIN) => {
                return Err(Error::new(
                    Code::GlbChunkOrder,
                    place,
                    "a BIN chunk must be the second chunk, and there may be only one",
                ))
            }
            (_, other) => warnings.push(Warning::new(
                Code::GlbUnknownChunk,
                place.clone(),
                format!("unknown chunk type 0x{other:08X} ignored"),
            )),
        }
        if !chunk_len.is_multiple_of(4) {
            warnings.push(Warning::new(
                Code::GlbChunkUnaligned,
                place,
                format!("chunk length {chunk_len} is not a multiple of 4"),
            ));
        }
        at = end;
        index += 1;
    }
    match json {
        Some(json) => Ok(GlbChunks { json, bin }),
        None => Err(Error::new(
            Code::GlbNoJsonChunk,
            "GLB chunk 0",
            "the file has no JSON chunk",
        )),
    }
}

/// Build a GLB file from a JSON text and an optional BIN payload (both padded to 4 bytes).
/// Used by tests and anyone who needs a minimal container.
pub fn build(json: &[u8], bin: Option<&[u8]>) -> Vec<u8> {
    fn pad(len: usize) -> usize {
        (4 - len % 4) % 4
    }
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    let jp = pad(json.len());
    out.extend_from_slice(&((json.len() + jp) as u32).to_le_bytes());
    out.extend_from_slice(&CHUNK_JSON.to_le_bytes());
    out.extend_from_slice(json);
    out.extend(std::iter::repeat_n(b' ', jp));
    if let Some(bin) = bin {
        let bp = pad(bin.len());
        out.extend_from_slice(&((bin.len() + bp) as u32).to_le_bytes());
        out.extend_from_slice(&CHUNK_BIN.to_le_bytes());
        out.extend_from_slice(bin);
        out.extend(std::iter::repeat_n(0u8, bp));
    }
    let total = out.len() as u32;
    if let Some(len) = out.get_mut(8..12) {
        len.copy_from_slice(&total.to_le_bytes());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(bytes: &[u8]) -> Error {
        split(bytes, &mut Vec::new()).unwrap_err()
    }

    #[test]
    fn splits_a_built_file() {
        let f = build(b"{\"a\":1}", Some(&[1, 2, 3, 4, 5]));
        let mut w = Vec::new();
        let c = split(&f, &mut w).unwrap();
        assert_eq!(&f[c.json.clone()], b"{\"a\":1} ");
        assert_eq!(&f[c.bin.unwrap()], &[1, 2, 3, 4, 5, 0, 0, 0]);
        assert!(w.is_empty());
        let c = split(&build(b"{}", None), &mut w).unwrap();
        assert!(c.bin.is_none());
    }

    #[test]
    fn header_errors() {
        let e = err(b"glTF");
        assert_eq!(e.place, "GLB header");
        assert!(e.message.contains("needs 12"));
        let mut f = build(b"{}", None);
        f[0] = b'x';
        assert!(err(&f).message.contains("magic"));
        let mut f = build(b"{}", None);
        f[4] = 1;
        let e = err(&f);
        assert_eq!(e.place, "GLB header");
        assert!(e.message.contains("version 1"), "{e}");
        let mut f = build(b"{}", None);
        f.extend_from_slice(&[0; 4]);
        assert!(
            err(&f)
                .message
                .contains("total length of 24 bytes but the file has 28"),
            "{}",
            err(&f)
        );
    }

    #[test]
    fn chunk_errors() {
        // BIN chunk length runs past the end.
        let mut f = build(b"{}", Some(&[0; 8]));
        let bin_len_at = 12 + 8 + 4;
        f[bin_len_at] = 200;
        let e = err(&f);
        assert_eq!(e.place, "GLB chunk 1");
        assert!(e.message.contains("runs past the end"), "{e}");
        // No chunk at all.
        let f = build(b"", None);
        let f = [&f[..8], &12u32.to_le_bytes()[..]].concat();
        let e = err(&f);
        assert_eq!(e.place, "GLB chunk 0");
        assert!(e.message.contains("no JSON chunk"));
        // First chunk is not JSON.
        let mut f = build(b"{}", None);
        f[16..20].copy_from_slice(&CHUNK_BIN.to_le_bytes());
        let e = err(&f);
        assert_eq!(e.place, "GLB chunk 0");
        assert!(e.message.contains("must be JSON"));
        // A truncated chunk header.
        let mut f = build(b"{}", None);
        f.extend_from_slice(&[0; 4]);
        let n = f.len() as u32;
        f[8..12].copy_from_slice(&n.to_le_bytes());
        let e = err(&f);
        assert_eq!(e.place, "GLB chunk 1");
        assert!(e.message.contains("needs 8 bytes"));
    }
}
