//! Errors of the mesh readers and writers.
//!
//! Every message starts with the file name, then the position of the problem (a 1-based line
//! number for text formats, a 0-based byte offset for binary ones), then the problem itself:
//! `mesh.obj: line 12: face index 0 is not valid (OBJ indices start at 1)`.

use std::fmt;

/// Where in a file a problem is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// 1-based line number of a text file.
    Line(u64),
    /// 0-based byte offset into a binary file (or a binary section).
    Byte(u64),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(n) => write!(f, "line {n}"),
            Location::Byte(n) => write!(f, "byte {n}"),
        }
    }
}

/// An error reading or writing a mesh file. See the module docs for the message format.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The file does not exist.
    #[error("{file}: no such file")]
    NotFound {
        /// The file name.
        file: String,
    },
    /// The file could not be opened, read or written (permissions, a folder, a full disk ...).
    #[error("{file}: {action}: {source}")]
    Io {
        /// The file name.
        file: String,
        /// What was being done ("cannot read", "cannot write", ...).
        action: &'static str,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file has no bytes at all.
    #[error("{file}: the file is empty")]
    Empty {
        /// The file name.
        file: String,
    },
    /// The extension names no supported format.
    #[error("{file}: unknown mesh format '{extension}' (expected .obj, .off, .ply or .stl)")]
    UnknownExtension {
        /// The file name.
        file: String,
        /// The extension found (empty when there is none).
        extension: String,
    },
    /// The file ends before the data its header or structure announces.
    #[error("{file}: {at}: the file ends inside {what}")]
    Truncated {
        /// The file name.
        file: String,
        /// Where the missing data should start.
        at: Location,
        /// What was being read ("vertex 12 of 100", ...).
        what: String,
    },
    /// A number could not be parsed.
    #[error("{file}: {at}: malformed number '{token}' ({expected})")]
    MalformedNumber {
        /// The file name.
        file: String,
        /// Where the number is.
        at: Location,
        /// The text found (shortened when long).
        token: String,
        /// What was expected there.
        expected: &'static str,
    },
    /// A face refers to a vertex that does not exist.
    #[error("{file}: {at}: face index {index} is out of range ({detail})")]
    IndexOutOfRange {
        /// The file name.
        file: String,
        /// Where the face is.
        at: Location,
        /// The index as written in the file.
        index: i64,
        /// Why it is out of range (vertex count, or OBJ's 1-based rule).
        detail: String,
    },
    /// A coordinate is NaN or infinite.
    #[error("{file}: {at}: vertex {vertex} has a non-finite coordinate ({value})")]
    NonFinite {
        /// The file name.
        file: String,
        /// Where the vertex is.
        at: Location,
        /// 0-based vertex index.
        vertex: usize,
        /// The offending value.
        value: f64,
    },
    /// A face lists fewer than three vertices.
    #[error("{file}: {at}: a face needs at least 3 vertices, this one has {count}")]
    FaceTooSmall {
        /// The file name.
        file: String,
        /// Where the face is.
        at: Location,
        /// The number of vertices it lists.
        count: usize,
    },
    /// The header's counts and the data disagree.
    #[error("{file}: {at}: {message}")]
    CountMismatch {
        /// The file name.
        file: String,
        /// Where the disagreement shows.
        at: Location,
        /// What disagrees.
        message: String,
    },
    /// Anything else that does not follow the format (bad header, unknown keyword ...).
    #[error("{file}: {at}: {message}")]
    Syntax {
        /// The file name.
        file: String,
        /// Where the problem is.
        at: Location,
        /// What is wrong.
        message: String,
    },
    /// The file is well formed but describes no vertex at all.
    #[error("{file}: the file contains no vertices")]
    NoVertices {
        /// The file name.
        file: String,
    },
    /// More vertices than 32-bit indices can address.
    #[error("{file}: {count} vertices are more than 32-bit indices can address")]
    TooManyVertices {
        /// The file name.
        file: String,
        /// The vertex count.
        count: u64,
    },
}

impl IoError {
    /// The file name the error is about.
    pub fn file(&self) -> &str {
        match self {
            IoError::NotFound { file }
            | IoError::Io { file, .. }
            | IoError::Empty { file }
            | IoError::UnknownExtension { file, .. }
            | IoError::Truncated { file, .. }
            | IoError::MalformedNumber { file, .. }
            | IoError::IndexOutOfRange { file, .. }
            | IoError::NonFinite { file, .. }
            | IoError::FaceTooSmall { file, .. }
            | IoError::CountMismatch { file, .. }
            | IoError::Syntax { file, .. }
            | IoError::NoVertices { file }
            | IoError::TooManyVertices { file, .. } => file,
        }
    }

    /// The position of the problem in the file, where there is one.
    pub fn location(&self) -> Option<Location> {
        match self {
            IoError::Truncated { at, .. }
            | IoError::MalformedNumber { at, .. }
            | IoError::IndexOutOfRange { at, .. }
            | IoError::NonFinite { at, .. }
            | IoError::FaceTooSmall { at, .. }
            | IoError::CountMismatch { at, .. }
            | IoError::Syntax { at, .. } => Some(*at),
            _ => None,
        }
    }
}

/// Shortens `bytes` for quoting in a message (at most 40 characters, lossy UTF-8).
pub(crate) fn quote(bytes: &[u8]) -> String {
    let cut = bytes.len().min(40);
    let mut s = String::from_utf8_lossy(&bytes[..cut]).into_owned();
    if bytes.len() > cut {
        s.push('…');
    }
    s
}

/// Context for building errors: the file name used in messages.
#[derive(Debug, Clone)]
pub(crate) struct Ctx {
    pub file: String,
}

impl Ctx {
    pub fn syntax(&self, at: Location, message: impl Into<String>) -> IoError {
        IoError::Syntax {
            file: self.file.clone(),
            at,
            message: message.into(),
        }
    }

    pub fn number(&self, at: Location, token: &[u8], expected: &'static str) -> IoError {
        IoError::MalformedNumber {
            file: self.file.clone(),
            at,
            token: quote(token),
            expected,
        }
    }

    pub fn truncated(&self, at: Location, what: impl Into<String>) -> IoError {
        IoError::Truncated {
            file: self.file.clone(),
            at,
            what: what.into(),
        }
    }

    pub fn mismatch(&self, at: Location, message: impl Into<String>) -> IoError {
        IoError::CountMismatch {
            file: self.file.clone(),
            at,
            message: message.into(),
        }
    }

    pub fn out_of_range(&self, at: Location, index: i64, detail: impl Into<String>) -> IoError {
        IoError::IndexOutOfRange {
            file: self.file.clone(),
            at,
            index,
            detail: detail.into(),
        }
    }

    pub fn non_finite(&self, at: Location, vertex: usize, value: f64) -> IoError {
        IoError::NonFinite {
            file: self.file.clone(),
            at,
            vertex,
            value,
        }
    }

    pub fn too_small(&self, at: Location, count: usize) -> IoError {
        IoError::FaceTooSmall {
            file: self.file.clone(),
            at,
            count,
        }
    }

    pub fn io(&self, action: &'static str, source: std::io::Error) -> IoError {
        IoError::Io {
            file: self.file.clone(),
            action,
            source,
        }
    }
}

impl From<IoError> for std::io::Error {
    /// The operating system's error where there is one, else the message as an `io::Error`.
    fn from(e: IoError) -> Self {
        match e {
            IoError::Io { source, .. } => source,
            other => std::io::Error::other(other.to_string()),
        }
    }
}
