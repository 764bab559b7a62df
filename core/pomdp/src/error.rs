//! The crate's error type: an invalid model, an unreadable model or policy file, a lost POMCP belief.

/// Everything that can go wrong in this crate; every variant names what it is about.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum Error {
    /// A table of a model has the wrong size.
    #[error("{what}: expected {expected} entries, found {found}")]
    Size {
        /// Which table.
        what: String,
        /// Expected count.
        expected: usize,
        /// Found count.
        found: usize,
    },
    /// An index of a model is out of range.
    #[error("{what}: index {index} out of range (< {bound})")]
    Index {
        /// Which table.
        what: String,
        /// The index.
        index: usize,
        /// Its bound.
        bound: usize,
    },
    /// A probability row does not sum to 1 within 1e-5 or has a negative entry.
    #[error("{what}: probabilities sum to {sum} (must be 1 within 1e-5, all entries ≥ 0)")]
    NotStochastic {
        /// Which row.
        what: String,
        /// Its sum.
        sum: f64,
    },
    /// Anything else wrong with a model (discount range, empty sets, non-finite numbers).
    #[error("{0}")]
    Invalid(String),
    /// A model or policy file (Cassandra `.pomdp`, POMDPX, SARSOP policy XML) that cannot be read or is
    /// malformed, with where.
    #[error("{0}")]
    Parse(#[from] ParseError),
    /// POMCP: no particle is consistent with the action and observation (the belief is lost).
    #[error("no particle is consistent with action {action} and observation {observation}")]
    ParticleDepletion {
        /// The action.
        action: usize,
        /// The observation.
        observation: usize,
    },
}

/// Where a file is malformed and how (the payload of [`Error::Parse`]).
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("{file}:{line}: {message}")]
pub struct ParseError {
    /// File name as given to the reader.
    pub file: String,
    /// 1-based line number (0 when the problem is not tied to a line).
    pub line: usize,
    /// What was found and what was expected.
    pub message: String,
}
