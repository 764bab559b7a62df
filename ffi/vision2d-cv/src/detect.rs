//! One camera frame against several object models with paper B's two operators. The feature operator: OpenCV's
//! FAST corners on the gray frame, BRIEF on the σ-smoothed frame (described once for all models), Hamming
//! matching against each model, `findHomography` (RANSAC or USAC-MAGSAC, refined on the inliers), plausibility
//! (enough inliers, a convex quadrilateral of a useful size) and the colour check: the Bhattacharyya distance
//! between the model's histogram and the located region's (`calcHist` under a `fillConvexPoly` mask,
//! `compareHist`). The colour operator ([`crate::colour`]): the model's colour blob. [`Detector::fuse`] makes one
//! answer of the two; [`Detector::detect`] runs both on every model, a [`Frame`] lets a caller (the
//! scene-processing POMDP) run them one at a time, each operator's frame-wide work done once.

use crate::colour::{back_projection_histogram, find_blob, Blob, ColourParams};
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
    /// The colour operator.
    pub colour: ColourParams,
    /// A colour blob's confidence is its score times this (a blob is weaker evidence than a homography).
    pub colour_confidence: f64,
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
            colour: ColourParams::default(),
            colour_confidence: 0.6,
        }
    }
}

/// Which operators located an object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Evidence {
    /// The feature operator alone (a homography).
    Features,
    /// The colour operator alone (a blob).
    Colour,
    /// Both, at the same place (the homography's corners).
    Both,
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
    /// The features' [`vision2d::confidence`], the blob's weighted score, or both combined (noisy-or).
    pub confidence: f64,
    /// Which operators found it.
    pub evidence: Evidence,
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
    /// The colour operator (HSV conversion, back-projection, blobs).
    pub colour_ms: f64,
}

impl StageTimes {
    /// All stages.
    pub fn total_ms(&self) -> f64 {
        self.features_ms + self.match_ms + self.verify_ms + self.colour_ms
    }
}

/// A frame being searched: the BGR image and what the operators computed on the whole of it (the BRIEF features,
/// the HSV image), each at most once, and the time spent.
pub struct Frame<'a> {
    bgr: &'a Mat,
    features: Option<Vec<Feature>>,
    hsv: Option<Mat>,
    /// Time spent so far.
    pub times: StageTimes,
}

impl Frame<'_> {
    fn hsv(&mut self) -> Result<&Mat, Error> {
        if self.hsv.is_none() {
            let mut out = Mat::default();
            imgproc::cvt_color(self.bgr, &mut out, imgproc::COLOR_BGR2HSV, 0)?;
            self.hsv = Some(out);
        }
        Ok(self.hsv.as_ref().expect("converted above"))
    }

    /// Described frame keypoints (0 before the feature operator ran).
    pub fn keypoints(&self) -> usize {
        self.features.as_ref().map_or(0, Vec::len)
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
    back_projections: Vec<Mat>,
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
        let histograms: Vec<Mat> = models
            .iter()
            .map(|m| histogram_mat(&m.histogram))
            .collect::<Result<_, _>>()?;
        let back_projections = histograms
            .iter()
            .map(back_projection_histogram)
            .collect::<Result<_, _>>()?;
        Ok(Self {
            histograms,
            back_projections,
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

    /// A BGR frame to search; fails when it is smaller than the BRIEF patch.
    pub fn frame<'a>(&self, bgr: &'a Mat) -> Result<Frame<'a>, Error> {
        if bgr.cols() <= PATCH_SIZE as i32 || bgr.rows() <= PATCH_SIZE as i32 {
            return Err(Error::BadImage(format!(
                "frame of {}x{} pixels is smaller than the {}x{} BRIEF patch needs",
                bgr.cols(),
                bgr.rows(),
                PATCH_SIZE + 1,
                PATCH_SIZE + 1
            )));
        }
        Ok(Frame {
            bgr,
            features: None,
            hsv: None,
            times: StageTimes::default(),
        })
    }

    /// The feature operator for model `model`: BRIEF matches, the homography, its plausibility and colour check.
    pub fn features_operator(&self, frame: &mut Frame, model: usize) -> Result<ModelResult, Error> {
        if frame.features.is_none() {
            let start = Instant::now();
            frame.features = Some(self.describe_frame(&gray(frame.bgr)?)?);
            frame.times.features_ms += ms(start);
        }
        let start = Instant::now();
        let features = frame.features.as_ref().expect("described above");
        let object = &self.models[model];
        let matches: Vec<([f64; 2], [f64; 2])> =
            match_descriptors(features, &object.features, &self.params.matching)
                .iter()
                .map(|m| {
                    let o = object.features[m.train].position;
                    let s = features[m.query].position;
                    ([o[0] as f64, o[1] as f64], [s[0] as f64, s[1] as f64])
                })
                .collect();
        frame.times.match_ms += ms(start);
        let start = Instant::now();
        let (inliers, found) = match estimate_homography(&matches, &self.params)? {
            None => (
                vec![false; matches.len()],
                Err(format!("no homography from {} matches", matches.len())),
            ),
            Some((homography, flags)) => {
                let count = flags.iter().filter(|&&f| f).count();
                let found = match plausible(&homography, object.image_size, count, &self.params) {
                    Err(why) => Err(why),
                    Ok(corners) => {
                        self.colour_check(model, frame.hsv()?, homography, corners, count)?
                    }
                };
                (flags, found)
            }
        };
        frame.times.verify_ms += ms(start);
        Ok(ModelResult {
            matches,
            inliers,
            found,
        })
    }

    /// The colour operator for model `model`: its best colour blob, if any.
    pub fn colour_operator(&self, frame: &mut Frame, model: usize) -> Result<Option<Blob>, Error> {
        let start = Instant::now();
        let size = self.models[model].description.size_m;
        let blob = find_blob(
            frame.hsv()?,
            &self.histograms[model],
            &self.back_projections[model],
            size[0] / size[1],
            &self.params.colour,
        )?;
        frame.times.colour_ms += ms(start);
        Ok(blob)
    }

    /// One answer for model `model` from what its operators gave (`None`: not run, or nothing found): a
    /// homography and a blob at the same place (the homography's centre inside the blob's rectangle) are one
    /// detection of both, with the noisy-or of their confidences; otherwise the homography, else the blob.
    pub fn fuse(
        &self,
        model: usize,
        features: Option<ModelResult>,
        blob: Option<Blob>,
    ) -> Result<ModelResult, Error> {
        let colour_confidence = |b: &Blob| self.params.colour_confidence * b.score;
        let mut result = features.unwrap_or_else(|| ModelResult {
            matches: Vec::new(),
            inliers: Vec::new(),
            found: Err("the feature operator did not run".into()),
        });
        match (&mut result.found, blob) {
            (Ok(located), Some(b)) if contains(&b.corners, centre(&located.corners)) => {
                located.confidence =
                    1.0 - (1.0 - located.confidence) * (1.0 - colour_confidence(&b));
                located.evidence = Evidence::Both;
            }
            (Err(why), Some(b)) => {
                let object = self.models[model].corners();
                match homography_of_corners(&object, &b.corners)? {
                    Some(homography) => {
                        result.found = Ok(Located {
                            homography,
                            corners: b.corners,
                            inliers: 0,
                            colour_distance: b.colour_distance,
                            confidence: colour_confidence(&b),
                            evidence: Evidence::Colour,
                        })
                    }
                    None => *why = format!("{why}; the colour blob's rectangle is degenerate"),
                }
            }
            _ => {}
        }
        Ok(result)
    }

    /// Looks for every model in a BGR frame with both operators. Fails only when the frame is smaller than the
    /// BRIEF patch or an OpenCV call fails; a model that is not found says why in its [`ModelResult::found`].
    pub fn detect(&self, bgr: &Mat) -> Result<FrameResult, Error> {
        let mut frame = self.frame(bgr)?;
        let mut models = Vec::with_capacity(self.models.len());
        for i in 0..self.models.len() {
            let features = self.features_operator(&mut frame, i)?;
            let blob = self.colour_operator(&mut frame, i)?;
            models.push(self.fuse(i, Some(features), blob)?);
        }
        Ok(FrameResult {
            keypoints: frame.keypoints(),
            models,
            times: frame.times,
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
            evidence: Evidence::Features,
        }))
    }
}

/// The centre of a quadrilateral (its corners' mean).
pub fn centre(corners: &[[f64; 2]; 4]) -> [f64; 2] {
    [
        corners.iter().map(|p| p[0]).sum::<f64>() / 4.0,
        corners.iter().map(|p| p[1]).sum::<f64>() / 4.0,
    ]
}

/// Whether `p` lies inside the convex quadrilateral `q` (either orientation).
fn contains(q: &[[f64; 2]; 4], p: [f64; 2]) -> bool {
    let side =
        |a: [f64; 2], b: [f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    let s: Vec<f64> = (0..4).map(|i| side(q[i], q[(i + 1) % 4])).collect();
    s.iter().all(|&v| v >= 0.0) || s.iter().all(|&v| v <= 0.0)
}

/// The homography taking the four `from` corners to the four `to` corners (`getPerspectiveTransform`);
/// `None` when they are degenerate.
fn homography_of_corners(
    from: &[[f64; 2]; 4],
    to: &[[f64; 2]; 4],
) -> Result<Option<Homography>, Error> {
    let points = |c: &[[f64; 2]; 4]| -> Vector<Point2f> {
        c.iter()
            .map(|p| Point2f::new(p[0] as f32, p[1] as f32))
            .collect()
    };
    let h =
        imgproc::get_perspective_transform(&points(from), &points(to), opencv::core::DECOMP_LU)?;
    if h.empty() {
        return Ok(None);
    }
    let mut flat = [0.0; 9];
    for (i, v) in flat.iter_mut().enumerate() {
        *v = *h.at_2d::<f64>((i / 3) as i32, (i % 3) as i32)?;
    }
    Ok(flat
        .iter()
        .all(|v| v.is_finite())
        .then(|| Homography::from_row_major(flat)))
}
