//! The diagnostics of the library: the one error type, the warning type, and what both
//! carry: which file, where in the document, what is wrong, and a stable [`Code`].
//!
//! Every failure the tool reports to a user is an [`Error`], every suspicious finding a
//! [`Warning`]. Their `Display` form is the line the CLI prints after `error: ` or
//! `warning: `, e.g.
//! `walk.gltf: /animations/0/samplers/2/input: times are not strictly increasing (key 4) [TIMES_NOT_INCREASING]`.
//!
//! Where: the code that finds a problem names its place as a dotted path
//! (`animations[0].samplers[2].input`, kept in `place`); what users see is that place as
//! an RFC 6901 JSON Pointer into the document ([`Error::pointer`]:
//! `/animations/0/samplers/2/input`). A place that is a position in the container rather
//! than in the JSON document (`GLB header`, `GLB chunk 1`: any place with a space) has an
//! empty pointer (the whole document) and is given as text instead ([`Error::container`],
//! the `where` of the JSON outputs). [`Diagnostic`] is that view, shared by errors and
//! warnings, and [`Diagnostic::to_json`] its `{code, severity, pointer, message}` object.

use std::fmt;
use std::path::{Path, PathBuf};

mod code;

pub use code::{Class, Code, Severity};

/// What kind of failure this is; callers map kinds to exit codes and JSON statuses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// The input file is malformed or refers to something that is not there.
    Input,
    /// The input is valid but asks for more than the tool is willing to do (limits).
    Limit,
    /// A bad option or combination of options.
    Usage,
    /// Reading or writing a file failed at the operating-system level.
    Io,
}

/// A located error: `file: pointer: message [CODE]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    /// Which condition this is; fixes [`Error::kind`] too.
    pub code: Code,
    /// The file the error is about (the input asset, or an output path).
    pub file: Option<PathBuf>,
    /// Where in the document, as a dotted path (`animations[0].samplers[2].input`, shown as
    /// the pointer `/animations/0/samplers/2/input`), or a position in the container
    /// (`GLB header`); empty when the whole file is meant.
    pub place: String,
    /// What is wrong, in words a user can act on.
    pub message: String,
    /// The class of failure.
    pub kind: ErrorKind,
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An error of condition `code` at `place` (a dotted path, or a container position);
    /// its kind is the code's. `code` must be an error code, not a warning's.
    pub fn new(code: Code, place: impl Into<String>, message: impl Into<String>) -> Self {
        debug_assert_eq!(code.class().severity(), Severity::Error, "{code:?}");
        let kind = match code.class() {
            Class::Error(kind) => kind,
            Class::Warning => ErrorKind::Input,
        };
        Error {
            code,
            file: None,
            place: place.into(),
            message: message.into(),
            kind,
        }
    }

    /// An input error at `place` with the generic code [`Code::InvalidInput`], for code that
    /// has not chosen its precise code yet (tests/diagnostic_codes.rs refuses it in `src/`);
    /// use [`Error::new`].
    pub fn input(place: impl Into<String>, message: impl Into<String>) -> Self {
        Error::new(Code::InvalidInput, place, message)
    }

    /// A usage error (a bad option or combination of options), placed nowhere in a document.
    pub fn usage(code: Code, message: impl Into<String>) -> Self {
        Error::new(code, "", message)
    }

    /// An I/O error on `path`.
    pub fn io(path: &Path, err: &std::io::Error) -> Self {
        Error::new(Code::IoError, "", err.to_string()).in_file(path)
    }

    /// The diagnostic object of the JSON outputs ([`Diagnostic::to_json`]), with `file`
    /// added when the error is about another file than `subject` (an output, a buffer).
    pub fn to_json(&self, subject: &Path) -> serde_json::Value {
        let mut v = self.diagnostic().to_json();
        if let (Some(file), serde_json::Value::Object(m)) = (&self.file, &mut v) {
            if file != subject {
                m.insert("file".into(), file.display().to_string().into());
            }
        }
        v
    }

    /// Where and what, as a diagnostic (the file aside).
    pub fn diagnostic(&self) -> Diagnostic<'_> {
        Diagnostic {
            code: self.code,
            place: &self.place,
            message: &self.message,
        }
    }

    /// The place as an RFC 6901 JSON Pointer into the document (`""`: the whole document,
    /// also for container positions).
    pub fn pointer(&self) -> String {
        self.diagnostic().pointer()
    }

    /// The place when it is a position in the container (`GLB header`), not in the document.
    pub fn container(&self) -> Option<&str> {
        self.diagnostic().container()
    }

    /// Attach the file this error is about, unless one is already set.
    pub fn in_file(mut self, path: &Path) -> Self {
        if self.file.is_none() {
            self.file = Some(path.to_path_buf());
        }
        self
    }

    /// Prefix the place with an outer location (`at("animations[0]")` on `samplers[1]`
    /// gives `animations[0].samplers[1]`).
    pub fn at(mut self, outer: &str) -> Self {
        self.place = join_place(outer, &self.place);
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{}: ", file.display())?;
        }
        self.diagnostic().fmt(f)
    }
}

impl std::error::Error for Error {}

/// A legal but suspicious finding, printed as `warning: FILE: pointer: message [CODE]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// Which condition this is.
    pub code: Code,
    /// Where in the document (a dotted path or a container position, as [`Error::place`]).
    pub place: String,
    /// What is suspicious.
    pub message: String,
}

impl Warning {
    /// A warning of condition `code` (a warning code) at `place`.
    pub fn new(code: Code, place: impl Into<String>, message: impl Into<String>) -> Self {
        debug_assert_eq!(code.class(), Class::Warning, "{code:?}");
        Warning {
            code,
            place: place.into(),
            message: message.into(),
        }
    }

    /// Where and what, as a diagnostic.
    pub fn diagnostic(&self) -> Diagnostic<'_> {
        Diagnostic {
            code: self.code,
            place: &self.place,
            message: &self.message,
        }
    }

    /// The same warning placed inside `outer` (as [`Error::at`]).
    pub fn at(mut self, outer: &str) -> Self {
        self.place = join_place(outer, &self.place);
        self
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.diagnostic().fmt(f)
    }
}

/// The part an error and a warning share: code, place and message, shown as
/// `pointer: message [CODE]` (or `container position: message [CODE]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Diagnostic<'a> {
    /// The condition.
    pub code: Code,
    /// The dotted place (see [`Error::place`]).
    pub place: &'a str,
    /// What is wrong.
    pub message: &'a str,
}

impl<'a> Diagnostic<'a> {
    /// `error` or `warning`.
    pub fn severity(&self) -> Severity {
        self.code.class().severity()
    }

    /// The place when it is a position in the container, not in the document.
    pub fn container(&self) -> Option<&'a str> {
        self.place.contains(' ').then_some(self.place)
    }

    /// The place as an RFC 6901 JSON Pointer: `animations[0].samplers[2].input` is
    /// `/animations/0/samplers/2/input`, `~` and `/` in a name escaped as `~0` and `~1`;
    /// `""` for the whole document and for container positions.
    pub fn pointer(&self) -> String {
        if self.container().is_some() {
            return String::new();
        }
        let mut out = String::new();
        let mut push = |seg: &str| {
            if !seg.is_empty() {
                out.push('/');
                out.push_str(&seg.replace('~', "~0").replace('/', "~1"));
            }
        };
        for part in self.place.split('.') {
            // `name[1][2]`: the name, then each index.
            let mut pieces = part.split('[');
            if let Some(name) = pieces.next() {
                push(name);
            }
            for index in pieces {
                push(index.strip_suffix(']').unwrap_or(index));
            }
        }
        out
    }

    /// The JSON object of the outputs: `code`, `severity`, `pointer`, `message`, and
    /// `where` for a container position.
    pub fn to_json(&self) -> serde_json::Value {
        let mut v = serde_json::json!({
            "code": self.code.name(),
            "severity": self.severity().name(),
            "pointer": self.pointer(),
            "message": one_line(self.message),
        });
        if let (Some(w), serde_json::Value::Object(m)) = (self.container(), &mut v) {
            m.insert("where".into(), w.into());
        }
        v
    }
}

impl fmt::Display for Diagnostic<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.container() {
            Some(w) => write!(f, "{w}: ")?,
            None if !self.place.is_empty() => write!(f, "{}: ", self.pointer())?,
            None => {}
        }
        write!(f, "{} [{}]", one_line(self.message), self.code.name())
    }
}

/// One line, whatever the message carries.
fn one_line(message: &str) -> String {
    message.replace(['\n', '\r'], " ")
}

/// `outer` + `inner` as a dotted place (`animations[0]` + `samplers[1]`, `accessors` + `[3]`).
fn join_place(outer: &str, inner: &str) -> String {
    if inner.is_empty() {
        outer.to_string()
    } else if outer.is_empty() {
        inner.to_string()
    } else if inner.starts_with('[') {
        format!("{outer}{inner}")
    } else {
        format!("{outer}.{inner}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_is_one_line_with_file_and_place() {
        let e = Error::input("samplers[2].input", "bad\ntimes")
            .at("animations[0]")
            .in_file(Path::new("walk.gltf"));
        assert_eq!(
            e.to_string(),
            "walk.gltf: /animations/0/samplers/2/input: bad times [INVALID_INPUT]"
        );
    }

    #[test]
    fn pointers_follow_rfc_6901() {
        let d = |place| Diagnostic {
            code: Code::Internal,
            place,
            message: "",
        };
        assert_eq!(d("").pointer(), "");
        assert_eq!(d("accessors[3]").pointer(), "/accessors/3");
        assert_eq!(
            d("meshes[0].weights[2][1]").pointer(),
            "/meshes/0/weights/2/1"
        );
        assert_eq!(
            d("nodes[1].extensions.EXT_mesh_gpu_instancing.attributes.a/b~c").pointer(),
            "/nodes/1/extensions/EXT_mesh_gpu_instancing/attributes/a~1b~0c"
        );
        assert_eq!(d("GLB chunk 1").pointer(), "");
        assert_eq!(d("GLB chunk 1").container(), Some("GLB chunk 1"));
        assert_eq!(d("asset.version").container(), None);
    }

    #[test]
    fn json_has_code_severity_pointer_message_and_where_for_containers() {
        let w = Warning::new(Code::GlbUnknownChunk, "GLB chunk 2", "unknown\nchunk");
        assert_eq!(
            w.diagnostic().to_json(),
            serde_json::json!({"code": "GLB_UNKNOWN_CHUNK", "severity": "warning",
                "pointer": "", "where": "GLB chunk 2", "message": "unknown chunk"})
        );
        assert_eq!(
            w.to_string(),
            "GLB chunk 2: unknown chunk [GLB_UNKNOWN_CHUNK]"
        );
        let e = Error::new(Code::TooManySamples, "animations[1]", "too many");
        assert_eq!(e.kind, ErrorKind::Limit);
        assert_eq!(e.pointer(), "/animations/1");
        assert_eq!(e.diagnostic().severity(), Severity::Error);
        assert_eq!(
            Error::usage(Code::NoInput, "none").to_string(),
            "none [NO_INPUT]"
        );
    }

    #[test]
    fn at_joins_indices_without_a_dot() {
        let e = Error::input("[3]", "x").at("accessors");
        assert_eq!(e.place, "accessors[3]");
    }
}
