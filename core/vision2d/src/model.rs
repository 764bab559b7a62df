//! Object models trained from rotated and scaled copies of an object image, and their detection in a scene.

use crate::brief::{describe, BriefPattern, PATCH_SIZE};
use crate::fast::detect_fast;
use crate::homography::{is_convex_quad, ransac_homography, Homography, RansacParams};
use crate::image::GrayImage;
use crate::matching::{match_descriptors, Feature, MatchParams};
use crate::Error;
use std::time::Instant;

/// How an object model is trained.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainParams {
    /// In-plane rotations per scale, evenly spaced over 360° (1 = upright only).
    pub rotations: usize,
    /// Scale factors of the copies (1.0 = the object image itself).
    pub scales: Vec<f64>,
    /// Strongest FAST corners kept per copy.
    pub keypoints_per_view: usize,
    /// FAST intensity threshold.
    pub fast_threshold: f32,
    /// σ of the Gaussian smoothing before the BRIEF tests.
    pub smoothing_sigma: f64,
    /// Seed of the BRIEF pattern (the scene must be described with the same pattern, which the model keeps).
    pub pattern_seed: u64,
}

impl Default for TrainParams {
    fn default() -> Self {
        Self {
            rotations: 16,
            scales: vec![1.0, 0.75, 0.56, 0.42],
            keypoints_per_view: 300,
            fast_threshold: 20.0,
            smoothing_sigma: 2.0,
            pattern_seed: 2010,
        }
    }
}

impl TrainParams {
    /// Plain single-view BRIEF: only the object image itself, upright and at scale 1.
    pub fn single_view() -> Self {
        Self {
            rotations: 1,
            scales: vec![1.0],
            keypoints_per_view: 1000,
            ..Self::default()
        }
    }
}

/// An object: its size and its features from all training views, positioned in the original object image.
#[derive(Clone, Debug)]
pub struct ObjectModel {
    width: usize,
    height: usize,
    pattern: BriefPattern,
    fast_threshold: f32,
    smoothing_sigma: f64,
    views: usize,
    features: Vec<Feature>,
}

/// How a scene is searched for a model.
#[derive(Clone, Debug, PartialEq)]
pub struct DetectParams {
    /// Strongest FAST corners kept in the scene.
    pub scene_keypoints: usize,
    /// Descriptor matching.
    pub matching: MatchParams,
    /// Homography estimation.
    pub ransac: RansacParams,
    /// The object counts as found with at least this many RANSAC inliers.
    pub min_inliers: usize,
}

impl Default for DetectParams {
    fn default() -> Self {
        Self {
            scene_keypoints: 1500,
            matching: MatchParams::default(),
            ransac: RansacParams::default(),
            min_inliers: 10,
        }
    }
}

/// Wall-clock milliseconds of each detection stage.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// FAST corners in the scene.
    pub keypoints_ms: f64,
    /// Smoothing and BRIEF descriptors.
    pub describe_ms: f64,
    /// Hamming matching against the model.
    pub match_ms: f64,
    /// RANSAC homography.
    pub ransac_ms: f64,
}

/// Where the object is in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Location {
    /// Object-image to scene homography.
    pub homography: Homography,
    /// The object image's corners (top-left, top-right, bottom-right, bottom-left) in the scene.
    pub corners: [[f64; 2]; 4],
}

/// Everything one detection produced.
#[derive(Clone, Debug)]
pub struct Detection {
    /// Described scene keypoints.
    pub scene_keypoints: usize,
    /// Matches as (object position, scene position).
    pub matches: Vec<([f64; 2], [f64; 2])>,
    /// One flag per match: a RANSAC inlier (all false when RANSAC failed).
    pub inliers: Vec<bool>,
    /// The object's location, or why it was not found (too few matches or inliers, a degenerate homography).
    pub location: Result<Location, Error>,
    /// Per-stage times.
    pub times: StageTimes,
}

impl Detection {
    /// The number of RANSAC inliers.
    pub fn inlier_count(&self) -> usize {
        self.inliers.iter().filter(|&&b| b).count()
    }
}

fn check_size(image: &GrayImage, what: &str) -> Result<(), Error> {
    let min = PATCH_SIZE + 1;
    if image.width() < min || image.height() < min {
        return Err(Error::ImageTooSmall {
            what: what.to_string(),
            width: image.width(),
            height: image.height(),
            min,
            needed_by: "BRIEF patch",
        });
    }
    Ok(())
}

impl ObjectModel {
    /// Trains a model: for every scale and rotation, warps the object image (anti-aliased, bilinear) into a canvas
    /// with room for the BRIEF patch, detects FAST corners, describes them and maps them back into the object
    /// image (corners off the object are dropped). Fails when the image is smaller than the patch or the
    /// parameters are out of range.
    pub fn train(object: &GrayImage, params: &TrainParams) -> Result<Self, Error> {
        Self::train_with_progress(object, params, |_, _| {})
    }

    /// [`ObjectModel::train`], calling `progress(views done, views in all)` after each training view.
    pub fn train_with_progress(
        object: &GrayImage,
        params: &TrainParams,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<Self, Error> {
        check_size(object, "object image")?;
        if params.rotations == 0
            || params.scales.is_empty()
            || params.scales.iter().any(|&s| !(s > 0.0 && s <= 4.0))
        {
            return Err(Error::InvalidParameter(format!(
                "training needs at least one rotation and scales in (0, 4], got {} rotations and scales {:?}",
                params.rotations, params.scales
            )));
        }
        let pattern = BriefPattern::new(params.pattern_seed);
        let (w, h) = (object.width() as f64, object.height() as f64);
        let fill = object.mean();
        let margin = (BriefPattern::margin() + 4) as f64;
        let mut features = Vec::new();
        let mut views = 0;
        for &scale in &params.scales {
            let source = if scale < 1.0 {
                object.gaussian_blur(0.5 * (1.0 / (scale * scale) - 1.0).sqrt())
            } else {
                object.clone()
            };
            for r in 0..params.rotations {
                let angle = 2.0 * std::f64::consts::PI * r as f64 / params.rotations as f64;
                let (c, s) = (scale * angle.cos(), scale * angle.sin());
                let forward = |x: f64, y: f64| (c * x - s * y, s * x + c * y);
                let corners = [
                    forward(0.0, 0.0),
                    forward(w, 0.0),
                    forward(w, h),
                    forward(0.0, h),
                ];
                let min_x = corners.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
                let min_y = corners.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
                let max_x = corners
                    .iter()
                    .map(|p| p.0)
                    .fold(f64::NEG_INFINITY, f64::max);
                let max_y = corners
                    .iter()
                    .map(|p| p.1)
                    .fold(f64::NEG_INFINITY, f64::max);
                let (ox, oy) = (margin - min_x, margin - min_y);
                let cw = (max_x - min_x + 2.0 * margin).ceil() as usize;
                let ch = (max_y - min_y + 2.0 * margin).ceil() as usize;
                // Inverse of q = scale·R·p + o.
                let det = c * c + s * s;
                let inverse = |qx: f64, qy: f64| {
                    let (x, y) = (qx - ox, qy - oy);
                    ((c * x + s * y) / det, (-s * x + c * y) / det)
                };
                let view = source.warp(cw, ch, fill, inverse);
                let corners = detect_fast(
                    &view,
                    params.fast_threshold,
                    usize::MAX,
                    BriefPattern::margin(),
                );
                let on_object: Vec<_> = corners
                    .into_iter()
                    .filter(|k| {
                        let (x, y) = inverse(k.x as f64, k.y as f64);
                        x >= 2.0 && y >= 2.0 && x <= w - 3.0 && y <= h - 3.0
                    })
                    .take(params.keypoints_per_view)
                    .collect();
                let (kept, descriptors) = describe(
                    &view.gaussian_blur(params.smoothing_sigma),
                    &on_object,
                    &pattern,
                );
                for (k, descriptor) in kept.iter().zip(descriptors) {
                    let (x, y) = inverse(k.x as f64, k.y as f64);
                    features.push(Feature {
                        position: [x as f32, y as f32],
                        descriptor,
                    });
                }
                views += 1;
                progress(views, params.scales.len() * params.rotations);
            }
        }
        if features.len() < 4 {
            return Err(Error::NotEnough {
                what: "object keypoints",
                found: features.len(),
                needed: 4,
            });
        }
        Ok(Self {
            width: object.width(),
            height: object.height(),
            pattern,
            fast_threshold: params.fast_threshold,
            smoothing_sigma: params.smoothing_sigma,
            views,
            features,
        })
    }

    /// The object image's width and height.
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// The number of training views.
    pub fn views(&self) -> usize {
        self.views
    }

    /// All features, positioned in the object image.
    pub fn features(&self) -> &[Feature] {
        &self.features
    }

    /// The object image's corners: top-left, top-right, bottom-right, bottom-left.
    pub fn corners(&self) -> [[f64; 2]; 4] {
        let (w, h) = (self.width as f64, self.height as f64);
        [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]
    }

    /// Describes a scene with the model's detector and pattern: its strongest `max_keypoints` FAST corners.
    pub fn describe_scene(
        &self,
        scene: &GrayImage,
        max_keypoints: usize,
    ) -> Result<Vec<Feature>, Error> {
        Ok(self.describe_scene_timed(scene, max_keypoints)?.0)
    }

    fn describe_scene_timed(
        &self,
        scene: &GrayImage,
        max_keypoints: usize,
    ) -> Result<(Vec<Feature>, f64, f64), Error> {
        check_size(scene, "scene image")?;
        let start = Instant::now();
        let corners = detect_fast(
            scene,
            self.fast_threshold,
            max_keypoints,
            BriefPattern::margin(),
        );
        let keypoints_ms = ms(start);
        let start = Instant::now();
        let (kept, descriptors) = describe(
            &scene.gaussian_blur(self.smoothing_sigma),
            &corners,
            &self.pattern,
        );
        let features = kept
            .iter()
            .zip(descriptors)
            .map(|(k, descriptor)| Feature {
                position: [k.x, k.y],
                descriptor,
            })
            .collect();
        Ok((features, keypoints_ms, ms(start)))
    }

    /// Looks for the object in `scene`: FAST + BRIEF in the scene, matching against every training view, RANSAC
    /// homography. Fails (outer error) only when the scene is smaller than the BRIEF patch; a missing or
    /// implausible object is reported in [`Detection::location`].
    pub fn detect(&self, scene: &GrayImage, params: &DetectParams) -> Result<Detection, Error> {
        let (scene_features, keypoints_ms, describe_ms) =
            self.describe_scene_timed(scene, params.scene_keypoints)?;
        let start = Instant::now();
        let found = match_descriptors(&scene_features, &self.features, &params.matching);
        let match_ms = ms(start);
        let matches: Vec<([f64; 2], [f64; 2])> = found
            .iter()
            .map(|m| {
                let o = self.features[m.train].position;
                let s = scene_features[m.query].position;
                ([o[0] as f64, o[1] as f64], [s[0] as f64, s[1] as f64])
            })
            .collect();
        let start = Instant::now();
        let (src, dst): (Vec<_>, Vec<_>) = matches.iter().copied().unzip();
        let ransac = ransac_homography(&src, &dst, &params.ransac);
        let ransac_ms = ms(start);
        let mut inliers = vec![false; matches.len()];
        let location = ransac.and_then(|r| {
            inliers = r.inliers.clone();
            let count = r.inlier_count();
            if count < params.min_inliers {
                return Err(Error::NotEnough {
                    what: "RANSAC inliers",
                    found: count,
                    needed: params.min_inliers,
                });
            }
            self.locate(r.homography)
        });
        Ok(Detection {
            scene_keypoints: scene_features.len(),
            matches,
            inliers,
            location,
            times: StageTimes {
                keypoints_ms,
                describe_ms,
                match_ms,
                ransac_ms,
            },
        })
    }

    /// The object's corners under `homography`; fails when they do not form a convex quadrilateral.
    fn locate(&self, homography: Homography) -> Result<Location, Error> {
        let mut corners = [[0.0; 2]; 4];
        for (c, o) in corners.iter_mut().zip(self.corners()) {
            *c = homography.project(o).ok_or_else(|| {
                Error::DegenerateHomography(format!("object corner {o:?} maps to infinity"))
            })?;
        }
        if !is_convex_quad(&corners) {
            return Err(Error::DegenerateHomography(format!(
                "the object's corners map to a non-convex quadrilateral {corners:?}"
            )));
        }
        Ok(Location {
            homography,
            corners,
        })
    }
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}
