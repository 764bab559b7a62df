//! The crate's error type.

/// Everything that can go wrong planning and running a search, each with a message naming the problem.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The semantic map (its file, its ProbLog program or a room model read from it).
    #[error(transparent)]
    Map(#[from] semanticmap::Error),
    /// A room, its map entries or the robot searching it do not fit the search (a room without an entrance
    /// distance, an unknown object, a failed move).
    #[error("room model: {0}")]
    Room(String),
    /// The POMDP could not be built (too large, or invalid).
    #[error("POMDP: {0}")]
    Pomdp(String),
}
