//! 2D object perception, as in the papers' detector: an object image is found in a scene image by BRIEF keypoint
//! matching (FAST-9 corners, BRIEF-256 descriptors on a σ = 2 smoothed image, Hamming matching with Lowe's ratio
//! test and a cross-check, a RANSAC homography), with the object model trained from rotated and scaled copies of
//! the object image so that the upright, single-scale BRIEF survives rotation and scale; and by colour (HSV H×S
//! histograms, Bhattacharyya distance, back-projection and a colour-blob detector).
//!
//! Pure Rust: images are decoded with the `image` crate (PNG and JPEG), linear algebra uses nalgebra, every random
//! choice comes from an explicitly seeded ChaCha8 generator.

#![warn(missing_docs)]

mod brief;
mod colour;
mod error;
mod fast;
mod homography;
mod image;
mod matching;
mod model;
mod peer;

pub use brief::{describe, BriefPattern, Descriptor, BRIEF_PAIRS, PATCH_SIZE};
pub use colour::{
    back_project, bhattacharyya, detect_colour_blob, BlobParams, ColourBlob, HsHistogram, HUE_BINS,
    SAT_BINS,
};
pub use error::Error;
pub use fast::{detect_fast, Keypoint};
pub use homography::{
    fraction_within, is_convex_quad, ransac_homography, read_opencv_homography,
    refine_reprojection, Homography, RansacParams, RansacResult,
};
pub use image::{load_gray, load_rgb, GrayImage, Image, RgbImage};
pub use matching::{match_descriptors, Feature, Match, MatchParams};
pub use model::{DetectParams, Detection, Location, ObjectModel, StageTimes, TrainParams};
pub use peer::PeerReport;
