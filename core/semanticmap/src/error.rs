//! The crate's error type.

/// Everything that can go wrong with a semantic map, each with a message naming the problem.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The knowledge-base file does not exist.
    #[error("knowledge base {0}: file not found")]
    KbMissing(String),
    /// The knowledge-base file cannot be read or written.
    #[error("knowledge base {path}: {msg}")]
    KbIo {
        /// The file.
        path: String,
        /// What failed.
        msg: String,
    },
    /// The knowledge-base file is not a valid saved semantic map.
    #[error("knowledge base {path}:{line}: {msg}")]
    KbCorrupt {
        /// The file.
        path: String,
        /// 1-based line (0 when the problem is not on one line).
        line: usize,
        /// What is wrong.
        msg: String,
    },
    /// The ProbLog engine rejected the program or its evidence.
    #[error("semantic map: {0}")]
    Problog(#[from] problog::Error),
    /// The map lacks something the room model needs, or contradicts itself.
    #[error("room model: {0}")]
    Room(String),
}
