//! The peer: OpenCV's ORB (FAST + steered BRIEF over an 8-level pyramid, 1000 features, Harris score), brute-force
//! Hamming matching with a cross-check (`BFMatcher`, `NORM_HAMMING`) and `findHomography`, the pipeline OpenCV's
//! tutorials and find_object_2d use; accepted by the same plausibility checks as ours ([`crate::detect::plausible`]),
//! without a colour check.

use crate::convert::gray;
use crate::detect::{
    estimate_homography, plausible, DetectParams, Evidence, FrameResult, Located, ModelResult,
    StageTimes,
};
use crate::Error;
use opencv::core::{no_array, DMatch, KeyPoint, Mat, Ptr, Vector, NORM_HAMMING};
use opencv::features2d::{self, ORB};
use opencv::prelude::*;
use std::time::Instant;

/// ORB features of each model image, and the same ORB for frames.
pub struct OrbDetector {
    orb: Ptr<ORB>,
    models: Vec<(Vector<KeyPoint>, Mat, [usize; 2])>,
    params: DetectParams,
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

impl OrbDetector {
    /// ORB with `features` features per image, run on each BGR model image.
    pub fn new(model_images: &[Mat], features: i32, params: DetectParams) -> Result<Self, Error> {
        let mut orb = ORB::create(
            features,
            1.2,
            8,
            31,
            0,
            2,
            features2d::ORB_ScoreType::HARRIS_SCORE,
            31,
            20,
        )?;
        let mut models = Vec::new();
        for image in model_images {
            let (mut kp, mut desc) = (Vector::<KeyPoint>::new(), Mat::default());
            orb.detect_and_compute(&gray(image)?, &no_array(), &mut kp, &mut desc, false)?;
            models.push((kp, desc, [image.cols() as usize, image.rows() as usize]));
        }
        Ok(Self {
            orb,
            models,
            params,
        })
    }

    /// Looks for every model in a BGR frame.
    pub fn detect(&mut self, bgr: &Mat) -> Result<FrameResult, Error> {
        let start = Instant::now();
        let (mut kp, mut desc) = (Vector::<KeyPoint>::new(), Mat::default());
        self.orb
            .detect_and_compute(&gray(bgr)?, &no_array(), &mut kp, &mut desc, false)?;
        let features_ms = ms(start);
        let (mut match_ms, mut verify_ms) = (0.0, 0.0);
        let matcher = features2d::BFMatcher::new(NORM_HAMMING, true)?;
        let mut models = Vec::new();
        for (model_kp, model_desc, size) in &self.models {
            let start = Instant::now();
            let mut dmatches = Vector::<DMatch>::new();
            if !desc.empty() && !model_desc.empty() {
                matcher.train_match(model_desc, &desc, &mut dmatches, &no_array())?;
            }
            let mut matches = Vec::with_capacity(dmatches.len());
            for m in dmatches.iter() {
                let a = model_kp.get(m.query_idx as usize)?.pt();
                let b = kp.get(m.train_idx as usize)?.pt();
                matches.push(([a.x as f64, a.y as f64], [b.x as f64, b.y as f64]));
            }
            match_ms += ms(start);
            let start = Instant::now();
            let result = match estimate_homography(&matches, &self.params)? {
                None => ModelResult {
                    inliers: vec![false; matches.len()],
                    found: Err(format!("no homography from {} matches", matches.len())),
                    matches,
                },
                Some((homography, flags)) => {
                    let count = flags.iter().filter(|&&f| f).count();
                    let found =
                        plausible(&homography, *size, count, &self.params).map(|corners| Located {
                            homography,
                            corners,
                            inliers: count,
                            colour_distance: 0.0,
                            confidence: vision2d::confidence(count, self.params.min_inliers, 0.0),
                            evidence: Evidence::Features,
                        });
                    ModelResult {
                        matches,
                        inliers: flags,
                        found,
                    }
                }
            };
            verify_ms += ms(start);
            models.push(result);
        }
        Ok(FrameResult {
            keypoints: kp.len(),
            models,
            times: StageTimes {
                features_ms,
                match_ms,
                verify_ms,
                colour_ms: 0.0,
            },
        })
    }
}
