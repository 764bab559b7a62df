//! The crate's error type.

use std::path::PathBuf;

/// What went wrong reading or writing a map (every such variant names the file) or planning a path on it.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be opened, read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The YAML metadata is malformed or a field is missing or out of range.
    #[error("{path}: {message}")]
    Yaml {
        /// The YAML file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The image is not a PGM this reader understands, or is truncated.
    #[error("{path}: {message}")]
    Image {
        /// The image file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Planning: the start is outside the grid.
    #[error("the start ({0:.2}, {1:.2}) is outside the map")]
    StartOutside(f64, f64),
    /// Planning: the goal is outside the grid.
    #[error("the goal ({0:.2}, {1:.2}) is outside the map")]
    GoalOutside(f64, f64),
    /// Planning: the start is in an occupied cell.
    #[error("the start ({0:.2}, {1:.2}) is in an obstacle")]
    StartInObstacle(f64, f64),
    /// Planning: the goal is in an obstacle or closer to one than the robot's radius.
    #[error(
        "the goal ({0:.2}, {1:.2}) is in an obstacle or closer to one than the robot's radius"
    )]
    GoalBlocked(f64, f64),
    /// Planning: start and goal are not connected through free space.
    #[error("no path from ({0:.2}, {1:.2}) to ({2:.2}, {3:.2}) through free space")]
    NoPath(f64, f64, f64, f64),
}
