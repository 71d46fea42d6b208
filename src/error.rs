//! The one error type of the library: which file, where in the document, what is wrong.
//!
//! Every failure the tool reports to a user is an [`Error`]. Its `Display` form is the
//! line the CLI prints after `error: `, e.g.
//! `walk.gltf: animations[0].samplers[2].input: times are not strictly increasing (key 4)`.

use std::fmt;
use std::path::{Path, PathBuf};

/// What kind of failure this is; callers map kinds to exit codes and JSON statuses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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

/// A located error: `file: place: message`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    /// The file the error is about (the input asset, or an output path).
    pub file: Option<PathBuf>,
    /// Where in the document, as a JSON-pointer-like path (`animations[0].samplers[2].input`),
    /// or a byte position in a container (`GLB header`); empty when the whole file is meant.
    pub place: String,
    /// What is wrong, in words a user can act on.
    pub message: String,
    /// The class of failure.
    pub kind: ErrorKind,
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An input error at `place`.
    pub fn input(place: impl Into<String>, message: impl Into<String>) -> Self {
        Error {
            file: None,
            place: place.into(),
            message: message.into(),
            kind: ErrorKind::Input,
        }
    }

    /// A resource-limit refusal at `place`.
    pub fn limit(place: impl Into<String>, message: impl Into<String>) -> Self {
        Error {
            file: None,
            place: place.into(),
            message: message.into(),
            kind: ErrorKind::Limit,
        }
    }

    /// A usage error (bad option).
    pub fn usage(message: impl Into<String>) -> Self {
        Error {
            file: None,
            place: String::new(),
            message: message.into(),
            kind: ErrorKind::Usage,
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: &Path, err: &std::io::Error) -> Self {
        Error {
            file: Some(path.to_path_buf()),
            place: String::new(),
            message: err.to_string(),
            kind: ErrorKind::Io,
        }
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
        self.place = if self.place.is_empty() {
            outer.to_string()
        } else if self.place.starts_with('[') {
            format!("{outer}{}", self.place)
        } else {
            format!("{outer}.{}", self.place)
        };
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{}: ", file.display())?;
        }
        if !self.place.is_empty() {
            write!(f, "{}: ", self.place)?;
        }
        // One line, whatever the message carries.
        write!(f, "{}", self.message.replace(['\n', '\r'], " "))
    }
}

impl std::error::Error for Error {}

/// A legal but suspicious finding, printed as `warning: FILE: place: message`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// Where in the document.
    pub place: String,
    /// What is suspicious.
    pub message: String,
}

impl Warning {
    /// A warning at `place`.
    pub fn new(place: impl Into<String>, message: impl Into<String>) -> Self {
        Warning {
            place: place.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.place.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.place, self.message)
        }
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
            "walk.gltf: animations[0].samplers[2].input: bad times"
        );
    }

    #[test]
    fn at_joins_indices_without_a_dot() {
        let e = Error::input("[3]", "x").at("accessors");
        assert_eq!(e.place, "accessors[3]");
    }
}
