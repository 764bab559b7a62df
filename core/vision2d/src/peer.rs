//! What a feature-matching peer program prints, one JSON object per run (`orb-peer` in ffi/opencv-peer
//! writes it, `objsearch bench vision2d` reads it and scores it like our own matches).

use serde::{Deserialize, Serialize};

/// One peer run on a model image and a scene image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeerReport {
    /// Keypoints found on the model image.
    pub model_keypoints: usize,
    /// Keypoints found on the scene image.
    pub scene_keypoints: usize,
    /// Matches as `[model x, model y, scene x, scene y]`.
    pub matches: Vec<[f64; 4]>,
    /// One flag per match: a RANSAC inlier.
    pub inliers: Vec<bool>,
    /// Row-major model-to-scene homography, absent when RANSAC found none.
    pub homography: Option<[f64; 9]>,
    /// Features of the model image (ms).
    pub model_ms: f64,
    /// Features of the scene image (ms).
    pub scene_ms: f64,
    /// Matching (ms).
    pub match_ms: f64,
    /// RANSAC (ms).
    pub ransac_ms: f64,
}
