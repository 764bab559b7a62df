//! One camera frame against several object models: OpenCV's FAST corners on the gray frame, BRIEF on the
//! σ-smoothed frame (described once for all models), Hamming matching against each model, `findHomography`
//! (RANSAC or USAC-MAGSAC, refined on the inliers), plausibility (enough inliers, a convex quadrilateral of a
//! useful size) and the colour check: the Bhattacharyya distance between the model's histogram and the located
//! region's (`calcHist` under a `fillConvexPoly` mask, `compareHist`).

use crate::convert::{gray, gray_view};
use crate::train::{fast_corners, histogram_mat, hs_histogram_of_hsv, smooth};
use crate::Error;
use opencv::core::{Mat, Point, Point2f, Scalar, Vector, CV_8UC1};
use opencv::prelude::*;
use opencv::{calib3d, imgproc};
use serde::{Deserialize, Serialize};
use std::time::Instant;
use vision2d::{
    confidence, describe, is_convex_quad, match_descriptors, polygon_area, BriefPattern, Feature,
    Homography, MatchParams, ObjectModel, PATCH_SIZE,
};

/// The robust estimator of `findHomography`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Estimator {
    /// `RANSAC` with OpenCV's Levenberg–Marquardt refinement on the inliers.
    Ransac,
    /// `USAC_MAGSAC` (MAGSAC++ with local optimisation).
    Magsac,
}

/// How frames are searched; the node reads it from YAML.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DetectParams {
    /// Strongest FAST corners kept in the frame.
    pub scene_keypoints: usize,
    /// Descriptor matching.
    pub matching: MatchParams,
    /// The homography estimator.
    pub estimator: Estimator,
    /// Reprojection error below which a match is an inlier (pixels).
    pub inlier_threshold: f64,
    /// The estimator's most iterations.
    pub max_iterations: i32,
    /// The estimator's confidence.
    pub estimator_confidence: f64,
    /// Rounds of least-squares re-estimation on the inliers (0: OpenCV's estimate as it is).
    pub refinements: usize,
    /// An object counts as found with at least this many inliers.
    pub min_inliers: usize,
    /// Smallest area of the located quadrilateral (pixels²).
    pub min_area: f64,
    /// Largest Bhattacharyya distance between the model's and the located region's colours.
    pub max_colour_distance: f64,
}

impl Default for DetectParams {
    fn default() -> Self {
        Self {
            scene_keypoints: 600,
            matching: MatchParams::default(),
            estimator: Estimator::Magsac,
            inlier_threshold: 2.0,
            max_iterations: 2000,
            estimator_confidence: 0.995,
            refinements: 5,
            min_inliers: 10,
            min_area: 300.0,
            max_colour_distance: 0.7,
        }
    }
}

/// An object found in a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    /// Object-image to frame homography.
    pub homography: Homography,
    /// The object image's corners (top-left, top-right, bottom-right, bottom-left) in the frame.
    pub corners: [[f64; 2]; 4],
    /// Inlier matches.
    pub inliers: usize,
    /// Bhattacharyya distance of the colours (0 for the peer, which has no colour check).
    pub colour_distance: f64,
    /// [`vision2d::confidence`].
    pub confidence: f64,
}

/// What one model gave on one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelResult {
    /// Matches as (object-image position, frame position).
    pub matches: Vec<([f64; 2], [f64; 2])>,
    /// One flag per match: an inlier of the estimated homography.
    pub inliers: Vec<bool>,
    /// The object's location, or why it was not accepted.
    pub found: Result<Located, String>,
}

/// Wall-clock milliseconds of each stage of a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Colour conversion, FAST, smoothing and BRIEF.
    pub features_ms: f64,
    /// Matching against all models.
    pub match_ms: f64,
    /// Homographies and the colour checks.
    pub verify_ms: f64,
}

impl StageTimes {
    /// All stages.
    pub fn total_ms(&self) -> f64 {
        self.features_ms + self.match_ms + self.verify_ms
    }
}

/// One frame's result: a [`ModelResult`] per model, in the detector's model order.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameResult {
    /// Described frame keypoints.
    pub keypoints: usize,
    /// Per model.
    pub models: Vec<ModelResult>,
    /// Per stage.
    pub times: StageTimes,
}

/// Object models and how to look for them.
pub struct Detector {
    models: Vec<ObjectModel>,
    histograms: Vec<Mat>,
    pattern: BriefPattern,
    fast_threshold: i32,
    smoothing_sigma: f64,
    params: DetectParams,
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

/// Robust homography of `matches` with OpenCV; `None` when it finds none.
pub fn estimate_homography(
    matches: &[([f64; 2], [f64; 2])],
    params: &DetectParams,
) -> Result<Option<(Homography, Vec<bool>)>, Error> {
    if matches.len() < 4 {
        return Ok(None);
    }
    let point = |p: [f64; 2]| Point2f::new(p[0] as f32, p[1] as f32);
    let src: Vector<Point2f> = matches.iter().map(|m| point(m.0)).collect();
    let dst: Vector<Point2f> = matches.iter().map(|m| point(m.1)).collect();
    let method = match params.estimator {
        Estimator::Ransac => calib3d::RANSAC,
        Estimator::Magsac => calib3d::USAC_MAGSAC,
    };
    let mut mask = Mat::default();
    let h = calib3d::find_homography_ext(
        &src,
        &dst,
        method,
        params.inlier_threshold,
        &mut mask,
        params.max_iterations,
        params.estimator_confidence,
    )?;
    if h.empty() {
        return Ok(None);
    }
    let read = |h: &Mat| -> Result<Homography, Error> {
        let mut flat = [0.0; 9];
        for (i, v) in flat.iter_mut().enumerate() {
            *v = *h.at_2d::<f64>((i / 3) as i32, (i % 3) as i32)?;
        }
        Ok(Homography::from_row_major(flat))
    };
    let mut homography = read(&h)?;
    let mut flags: Vec<bool> = mask.data_bytes()?.iter().map(|&b| b != 0).collect();
    // Refinement: least squares (findHomography's method 0, DLT then Levenberg–Marquardt) on the inliers,
    // inliers re-classified, until the inlier set is stable.
    let t2 = params.inlier_threshold * params.inlier_threshold;
    for _ in 0..params.refinements {
        let (s, d): (Vector<Point2f>, Vector<Point2f>) = matches
            .iter()
            .zip(&flags)
            .filter(|(_, &f)| f)
            .map(|(m, _)| (point(m.0), point(m.1)))
            .unzip();
        if s.len() < 4 {
            break;
        }
        let refined = calib3d::find_homography(&s, &d, &mut opencv::core::no_array(), 0, 0.0)?;
        if refined.empty() {
            break;
        }
        homography = read(&refined)?;
        let next: Vec<bool> = matches
            .iter()
            .map(|(a, b)| {
                homography
                    .project(*a)
                    .is_some_and(|p| (p[0] - b[0]).powi(2) + (p[1] - b[1]).powi(2) < t2)
            })
            .collect();
        let stable = next == flags;
        flags = next;
        if stable {
            break;
        }
    }
    Ok(Some((homography, flags)))
}

/// The plausibility checks every method's homography goes through: enough inliers, the object's corners a
/// convex quadrilateral of at least `min_area`. Returns the corners.
pub fn plausible(
    homography: &Homography,
    size: [usize; 2],
    inliers: usize,
    params: &DetectParams,
) -> Result<[[f64; 2]; 4], String> {
    if inliers < params.min_inliers {
        return Err(format!("{inliers} inliers, need {}", params.min_inliers));
    }
    let corners = homography
        .corners(size[0] as f64, size[1] as f64)
        .ok_or("a corner maps to infinity")?;
    if !is_convex_quad(&corners) {
        return Err("the corners are not a convex quadrilateral".into());
    }
    let area = polygon_area(&corners);
    if area < params.min_area {
        return Err(format!("area {area:.0} px² below {}", params.min_area));
    }
    Ok(corners)
}

impl Detector {
    /// A detector for `models`; fails when they were trained with different BRIEF patterns, FAST thresholds or
    /// smoothing (a frame is described once for all of them), or when there is none.
    pub fn new(models: Vec<ObjectModel>, params: DetectParams) -> Result<Self, Error> {
        let first = models
            .first()
            .ok_or_else(|| vision2d::Error::InvalidParameter("no object models".into()))?
            .description
            .training
            .clone();
        for m in &models {
            let t = &m.description.training;
            if (t.pattern_seed, t.fast_threshold, t.smoothing_sigma)
                != (
                    first.pattern_seed,
                    first.fast_threshold,
                    first.smoothing_sigma,
                )
            {
                return Err(vision2d::Error::InvalidParameter(format!(
                    "model {:?} was trained with pattern seed {}, FAST threshold {}, σ {}; model {:?} with {}, {}, {}: \
                     a frame is described once, so all must agree",
                    models[0].description.name,
                    first.pattern_seed,
                    first.fast_threshold,
                    first.smoothing_sigma,
                    m.description.name,
                    t.pattern_seed,
                    t.fast_threshold,
                    t.smoothing_sigma
                ))
                .into());
            }
        }
        if let Some(m) = models.iter().find(|m| {
            (m.histogram.hue_bins, m.histogram.sat_bins)
                != (crate::train::HUE_BINS, crate::train::SAT_BINS)
        }) {
            return Err(vision2d::Error::InvalidParameter(format!(
                "model {:?} has a {}×{} colour histogram, this detector compares {}×{} (retrain it)",
                m.description.name,
                m.histogram.hue_bins,
                m.histogram.sat_bins,
                crate::train::HUE_BINS,
                crate::train::SAT_BINS
            ))
            .into());
        }
        let histograms = models
            .iter()
            .map(|m| histogram_mat(&m.histogram))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            histograms,
            pattern: BriefPattern::new(first.pattern_seed),
            fast_threshold: first.fast_threshold,
            smoothing_sigma: first.smoothing_sigma,
            models,
            params,
        })
    }

    /// The models, in result order.
    pub fn models(&self) -> &[ObjectModel] {
        &self.models
    }

    /// The detection parameters.
    pub fn params(&self) -> &DetectParams {
        &self.params
    }

    /// The frame's BRIEF features: its strongest FAST corners, described on the smoothed gray frame.
    pub fn describe_frame(&self, gray_frame: &Mat) -> Result<Vec<Feature>, Error> {
        let corners = fast_corners(gray_frame, self.fast_threshold, self.params.scene_keypoints)?;
        let points: Vec<[f32; 2]> = corners.iter().map(|k| [k.pt().x, k.pt().y]).collect();
        let smoothed = smooth(gray_frame, self.smoothing_sigma)?;
        let (kept, descriptors) = describe(&gray_view(&smoothed)?, &points, &self.pattern);
        Ok(kept
            .into_iter()
            .zip(descriptors)
            .map(|(k, descriptor)| Feature {
                position: points[k],
                descriptor,
            })
            .collect())
    }

    /// Looks for every model in a BGR frame. Fails only when the frame is smaller than the BRIEF patch or an
    /// OpenCV call fails; a model that is not found says why in its [`ModelResult::found`].
    pub fn detect(&self, bgr: &Mat) -> Result<FrameResult, Error> {
        if bgr.cols() <= PATCH_SIZE as i32 || bgr.rows() <= PATCH_SIZE as i32 {
            return Err(Error::BadImage(format!(
                "frame of {}x{} pixels is smaller than the {}x{} BRIEF patch needs",
                bgr.cols(),
                bgr.rows(),
                PATCH_SIZE + 1,
                PATCH_SIZE + 1
            )));
        }
        let start = Instant::now();
        let frame = self.describe_frame(&gray(bgr)?)?;
        let features_ms = ms(start);
        let start = Instant::now();
        let matched: Vec<Vec<([f64; 2], [f64; 2])>> = self
            .models
            .iter()
            .map(|model| {
                match_descriptors(&frame, &model.features, &self.params.matching)
                    .iter()
                    .map(|m| {
                        let o = model.features[m.train].position;
                        let s = frame[m.query].position;
                        ([o[0] as f64, o[1] as f64], [s[0] as f64, s[1] as f64])
                    })
                    .collect()
            })
            .collect();
        let match_ms = ms(start);
        let start = Instant::now();
        let mut hsv: Option<Mat> = None;
        let mut models = Vec::with_capacity(self.models.len());
        for (i, matches) in matched.into_iter().enumerate() {
            let (inliers, found) = match estimate_homography(&matches, &self.params)? {
                None => (
                    vec![false; matches.len()],
                    Err(format!("no homography from {} matches", matches.len())),
                ),
                Some((homography, flags)) => {
                    let count = flags.iter().filter(|&&f| f).count();
                    let found = match plausible(
                        &homography,
                        self.models[i].image_size,
                        count,
                        &self.params,
                    ) {
                        Err(why) => Err(why),
                        Ok(corners) => {
                            if hsv.is_none() {
                                let mut out = Mat::default();
                                imgproc::cvt_color(bgr, &mut out, imgproc::COLOR_BGR2HSV, 0)?;
                                hsv = Some(out);
                            }
                            let hsv = hsv.as_ref().expect("converted above");
                            self.colour_check(i, hsv, homography, corners, count)?
                        }
                    };
                    (flags, found)
                }
            };
            models.push(ModelResult {
                matches,
                inliers,
                found,
            });
        }
        Ok(FrameResult {
            keypoints: frame.len(),
            models,
            times: StageTimes {
                features_ms,
                match_ms,
                verify_ms: ms(start),
            },
        })
    }

    fn colour_check(
        &self,
        model: usize,
        hsv: &Mat,
        homography: Homography,
        corners: [[f64; 2]; 4],
        inliers: usize,
    ) -> Result<Result<Located, String>, Error> {
        let mut mask =
            Mat::new_rows_cols_with_default(hsv.rows(), hsv.cols(), CV_8UC1, Scalar::all(0.0))?;
        let polygon: Vector<Point> = corners
            .iter()
            .map(|c| Point::new(c[0].round() as i32, c[1].round() as i32))
            .collect();
        imgproc::fill_convex_poly(&mut mask, &polygon, Scalar::all(255.0), imgproc::LINE_8, 0)?;
        let region = hs_histogram_of_hsv(hsv, &mask)?;
        let distance = imgproc::compare_hist(
            &self.histograms[model],
            &region,
            imgproc::HISTCMP_BHATTACHARYYA,
        )?;
        if distance > self.params.max_colour_distance {
            return Ok(Err(format!(
                "colour distance {distance:.2} above {}",
                self.params.max_colour_distance
            )));
        }
        Ok(Ok(Located {
            homography,
            corners,
            inliers,
            colour_distance: distance,
            confidence: confidence(inliers, self.params.min_inliers, distance),
        }))
    }
}
