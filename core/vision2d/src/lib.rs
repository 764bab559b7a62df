//! 2D object perception, the part OpenCV does not provide: BRIEF-256 descriptors (Debian's OpenCV has no
//! `xfeatures2d`) computed on 8-bit gray buffers such as OpenCV's `Mat`, brute-force Hamming matching with
//! Lowe's ratio test and a cross-check, the object-model format (an object's folder description, its trained
//! features and colour histogram, saved with serde), the detector's confidence, homography scoring against a
//! known truth, where a located object is in 3D, and paper B's scene-processing POMDP ([`scene_pomdp`]: which
//! operator to run next in a view, on `core/pomdp`). Image processing (conversion, smoothing, FAST, histograms,
//! homography estimation, warps) is OpenCV's, in `ffi/vision2d-cv`.
//!
//! Pure Rust: every random choice comes from an explicitly seeded ChaCha8 generator.

#![warn(missing_docs)]

mod brief;
mod error;
mod geometry;
mod locate;
mod matching;
mod model;
pub mod scene_pomdp;

pub use brief::{describe, BriefPattern, Descriptor, GrayView, BRIEF_PAIRS, PATCH_SIZE};
pub use error::Error;
pub use geometry::{
    corner_error, fraction_within, is_convex_quad, polygon_area, read_opencv_homography, Homography,
};
pub use locate::{locate, median_depth, Pinhole, Position, RangeSource};
pub use matching::{match_descriptors, Feature, Match, MatchParams};
pub use model::{
    confidence, ColourHint, ColourHistogram, ObjectDescription, ObjectModel, TrainParams,
    DESCRIPTION_FILE,
};
