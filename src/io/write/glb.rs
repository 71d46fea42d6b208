//! The binary glTF framing of an output: the 12-byte header, the JSON chunk and the BIN
//! chunk, put in front of the buffer's pieces without copying them.

use serde_json::Value;

use super::Content;
use crate::error::{Code, Error, Result};

/// A binary glTF: header, JSON chunk (space-padded), BIN chunk (zero-padded) when there is data.
///
/// The header, JSON chunk and BIN chunk header are one small piece in front of `bin`'s own
/// pieces: the samples are neither copied nor moved to make room.
pub(super) fn glb(doc: &Value, bin: Content) -> Result<Content> {
    let mut json =
        serde_json::to_vec(doc).map_err(|e| Error::new(Code::Internal, "", e.to_string()))?;
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let bin_padded = bin.len().div_ceil(4) * 4;
    let total = 12 + 8 + json.len() + if bin.is_empty() { 0 } else { 8 + bin_padded };
    let too_big = || {
        Error::new(
            Code::GlbOutputTooLarge,
            "",
            "the output exceeds the 4 GiB a .glb can hold",
        )
    };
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
