//! The crate's error type.

/// What can go wrong: an OpenCV call failed, a camera buffer is malformed, or `core/vision2d` refused something.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An OpenCV call failed (its message, with the operation that called it).
    #[error("OpenCV: {0}")]
    OpenCv(String),
    /// A camera image cannot be used (wrong encoding, step or size, empty); names the problem.
    #[error("bad image: {0}")]
    BadImage(String),
    /// An image file could not be read.
    #[error("{path}: cannot read image{detail}")]
    ReadImage {
        /// The file.
        path: String,
        /// What OpenCV said, if anything.
        detail: String,
    },
    /// Models that cannot work together or bad parameters.
    #[error("{0}")]
    Vision(#[from] vision2d::Error),
}

impl From<opencv::Error> for Error {
    fn from(e: opencv::Error) -> Self {
        Error::OpenCv(e.to_string())
    }
}
