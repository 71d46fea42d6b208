//! The output encodings and what each writes: the `.glb` / `.gltf` / embedded choice (from
//! `--format`, the output's name, or the input's own encoding), the name and URI of the
//! `.bin` beside a `.gltf`, and the JSON text of a `.gltf`.

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::uri;
use crate::error::{Code, Error, Result};
use crate::io::source::Asset;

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
            (Some("glb"), true) => Err(Error::usage(
                Code::OptionConflict,
                format!(
                    "--embed applies to .gltf output only (a .glb always holds its buffers): {}",
                    out.display()
                ),
            )),
            (Some("gltf"), false) => Ok(OutputFormat::Gltf),
            (Some("gltf"), true) => Ok(OutputFormat::Embedded),
            _ => Err(Error::usage(
                Code::InvalidOutputName,
                format!("the output must end in .glb or .gltf: {}", out.display()),
            )),
        }
    }
}

/// The `.bin` beside a `.gltf` output, and its URI.
pub(super) fn bin_path(out: &Path) -> Result<(PathBuf, String)> {
    let stem = out.file_stem().and_then(|s| s.to_str()).ok_or_else(|| {
        Error::usage(
            Code::InvalidOutputName,
            format!(
                "the output name must be valid UTF-8 text: {}",
                out.display()
            ),
        )
    })?;
    let name = format!("{stem}.bin");
    let uri = uri::percent_encode(&name);
    Ok((out.with_file_name(name), uri))
}

/// Pretty JSON with a final newline.
pub(super) fn pretty(doc: &Value) -> Result<Vec<u8>> {
    let mut bytes = serde_json::to_vec_pretty(doc)
        .map_err(|e| Error::new(Code::Internal, "", e.to_string()))?;
    bytes.push(b'\n');
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_from_paths() {
        use OutputFormat::*;
        assert_eq!(OutputFormat::from_path(Path::new("a.glb"), false), Ok(Glb));
        assert_eq!(
            OutputFormat::from_path(Path::new("d/a.GLB"), false),
            Ok(Glb)
        );
        assert_eq!(
            OutputFormat::from_path(Path::new("a.gltf"), false),
            Ok(Gltf)
        );
        assert_eq!(
            OutputFormat::from_path(Path::new("a.gltf"), true),
            Ok(Embedded)
        );
        for (p, embed) in [
            ("a.glb", true),
            ("a.obj", false),
            ("a", false),
            ("a.bin", true),
        ] {
            let e = OutputFormat::from_path(Path::new(p), embed).unwrap_err();
            assert_eq!(e.kind, crate::ErrorKind::Usage);
            assert!(e.message.contains(p), "{}", e.message);
        }
    }
}
