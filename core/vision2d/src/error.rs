//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong in 2D perception; every variant names what it is about.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    /// An image file could not be opened or decoded.
    #[error("{path}: cannot read image: {message}")]
    ReadImage {
        /// The file.
        path: PathBuf,
        /// What the decoder said.
        message: String,
    },
    /// An image could not be written.
    #[error("{path}: cannot write image: {message}")]
    WriteImage {
        /// The file.
        path: PathBuf,
        /// What the encoder said.
        message: String,
    },
    /// An image is too small for the operation (e.g. smaller than the BRIEF patch).
    #[error(
        "{what} is {width}x{height} pixels, smaller than the {min}x{min} the {needed_by} needs"
    )]
    ImageTooSmall {
        /// Which image.
        what: String,
        /// Its width.
        width: usize,
        /// Its height.
        height: usize,
        /// The minimum side length.
        min: usize,
        /// Which step needs that size.
        needed_by: &'static str,
    },
    /// A pixel buffer does not have width × height entries.
    #[error("pixel buffer has {len} entries, a {width}x{height} image needs {expected}")]
    BufferSize {
        /// The buffer's length.
        len: usize,
        /// The image width.
        width: usize,
        /// The image height.
        height: usize,
        /// width × height.
        expected: usize,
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
