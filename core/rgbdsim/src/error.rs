//! The crate's error type.

use std::path::PathBuf;

/// What can go wrong loading a world or changing it.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A file is malformed or its content is inconsistent.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the entry.
        message: String,
    },
    /// A value is out of range; the message names it.
    #[error("{0}")]
    Invalid(String),
    /// A name that the world does not have.
    #[error("unknown {what} {name:?} (known: {})", known.join(", "))]
    Unknown {
        /// `object`, `door` or `furniture`.
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The names there are.
        known: Vec<String>,
    },
}
