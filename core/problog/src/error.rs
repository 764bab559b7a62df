//! The crate's error type.

use crate::parser::Loc;

/// Everything that can go wrong, each with a message naming the problem.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The text is not valid ProbLog syntax.
    #[error("{loc}: {msg}")]
    Syntax {
        /// Where.
        loc: Loc,
        /// What.
        msg: String,
    },
    /// A clause is syntactically fine but not a valid (or supported) ProbLog clause.
    #[error("{loc}: {msg}")]
    Clause {
        /// Where the clause starts.
        loc: Loc,
        /// What.
        msg: String,
    },
    /// Grounding failed (unknown predicate, instantiation or type error, arithmetic error…).
    #[error("{0}")]
    Grounding(String),
    /// A probability outside [0, 1], or annotated-disjunction probabilities summing above 1
    /// (the message starts with the clause position and says "invalid probability").
    #[error("{0}")]
    Probability(String),
    /// The evidence has probability zero (the message says "inconsistent evidence").
    #[error("{0}")]
    InconsistentEvidence(String),
    /// An error in a consulted file, named by that file (`file:line:col: message`).
    #[error("{}", in_file_text(.file, .error))]
    InFile {
        /// The file.
        file: String,
        /// The error in it.
        error: Box<Error>,
    },
    /// A resource limit was hit (recursion depth, term size, decision-diagram size).
    #[error("limit exceeded: {0}")]
    Limit(String),
}

/// `file:line:col: message` when the error starts with a position, else `file: message`.
fn in_file_text(file: &str, error: &Error) -> String {
    let text = error.to_string();
    if text.starts_with(|c: char| c.is_ascii_digit()) {
        format!("{file}:{text}")
    } else {
        format!("{file}: {text}")
    }
}
