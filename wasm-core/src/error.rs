//! One error type for every layer; its message is what the user sees.

use std::fmt;

/// What went wrong, in words a user can act on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    pub kind: ErrorKind,
    pub message: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The bytes are not a model we can read (truncated, not glTF/STL/OBJ, bad JSON).
    Format,
    /// The model needs something we cannot decode (Draco, meshopt, missing buffer).
    Unsupported,
    /// The model reads but its data is invalid (index out of range, NaN, no triangles).
    Invalid,
    /// A caller passed a bad argument (unknown source id, negative radius).
    Argument,
    /// The input is valid but asks for more than a documented limit allows.
    Limit,
}

impl ErrorKind {
    /// The name JavaScript sees as `error.kind`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Format => "format",
            Self::Unsupported => "unsupported",
            Self::Invalid => "invalid",
            Self::Argument => "argument",
            Self::Limit => "limit",
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn format(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Format, message)
    }
    pub fn unsupported(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Unsupported, message)
    }
    pub fn invalid(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Invalid, message)
    }
    pub fn argument(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Argument, message)
    }
    pub fn limit(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Limit, message)
    }
    fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}
