//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong in 2D perception; every variant names what it is about.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    /// A pixel buffer is too short for its width, height and row stride.
    #[error("pixel buffer has {len} bytes, a {width}x{height} image with a row stride of {stride} needs {expected}")]
    BufferSize {
        /// The buffer's length.
        len: usize,
        /// The image width.
        width: usize,
        /// The image height.
        height: usize,
        /// Bytes from one row to the next.
        stride: usize,
        /// The bytes needed.
        expected: usize,
    },
    /// A model file or object description could not be read or written.
    #[error("{path}: {message}")]
    ModelFile {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Too few matches or inliers to estimate (or accept) a homography.
    #[error("not enough {what}: {found}, need at least {needed}")]
    NotEnough {
        /// What was counted (matches, inliers, keypoints).
        what: &'static str,
        /// How many there were.
        found: usize,
        /// How many are needed.
        needed: usize,
    },
    /// The correspondences or the estimated homography are degenerate.
    #[error("degenerate homography: {0}")]
    DegenerateHomography(String),
    /// A malformed homography file (OpenCV FileStorage XML).
    #[error("{path}: {message}")]
    ParseHomography {
        /// The file (with `:line` where one applies).
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A parameter is outside its valid range.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
}
