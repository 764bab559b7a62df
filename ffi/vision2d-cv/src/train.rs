//! Training an object model on OpenCV: rotated and scaled copies of the object image (`warpAffine`, bilinear,
//! with a Gaussian anti-alias before shrinking), FAST corners on each copy, BRIEF descriptors on the σ-smoothed
//! copy, every feature mapped back into the object image; and the object image's HSV hue × saturation
//! histogram (`calcHist`).

use crate::convert::{gray, gray_view};
use crate::Error;
use opencv::core::{KeyPoint, Mat, Point2f, Scalar, Size, Vector, BORDER_CONSTANT, BORDER_DEFAULT};
use opencv::prelude::*;
use opencv::{features2d, imgproc};
use vision2d::{
    describe, BriefPattern, ColourHistogram, Feature, ObjectDescription, ObjectModel, PATCH_SIZE,
};

/// Hue bins of the colour histograms (OpenCV's 8-bit hue spans 0..180).
pub const HUE_BINS: usize = 30;
/// Saturation bins of the colour histograms (few: lighting moves saturation more than hue).
pub const SAT_BINS: usize = 8;
/// σ (in bins) of the Gaussian smoothing of every histogram (circular along hue), so that a small colour shift (lighting, shading,
/// blur) moves weight into neighbouring bins instead of out of the comparison; flat-coloured objects have
/// spiky histograms that two bins' shift would make disjoint.
pub const HISTOGRAM_SMOOTHING: f64 = 1.0;

/// Gaussian smoothing with standard deviation `sigma` (OpenCV picks the kernel size; `sigma <= 0`: a copy).
pub fn smooth(image: &Mat, sigma: f64) -> Result<Mat, Error> {
    if sigma <= 0.0 {
        return Ok(image.clone());
    }
    let mut out = Mat::default();
    imgproc::gaussian_blur(
        image,
        &mut out,
        Size::new(0, 0),
        sigma,
        sigma,
        BORDER_DEFAULT,
    )?;
    Ok(out)
}

/// FAST-9 corners with non-maximum suppression, strongest first, at most `max` (`KeyPointsFilter::retainBest`
/// then a sort by response).
pub fn fast_corners(gray: &Mat, threshold: i32, max: usize) -> Result<Vec<KeyPoint>, Error> {
    let mut keypoints = Vector::<KeyPoint>::new();
    features2d::fast(gray, &mut keypoints, threshold, true)?;
    if keypoints.len() > max {
        features2d::KeyPointsFilter::retain_best(&mut keypoints, max as i32)?;
    }
    let mut v = keypoints.to_vec();
    v.sort_by(|a, b| b.response().total_cmp(&a.response()));
    v.truncate(max);
    Ok(v)
}

/// The normalised (sum 1), smoothed ([`HISTOGRAM_SMOOTHING`]) hue × saturation histogram of the BGR image's
/// pixels where `mask` is non-zero (an empty `Mat`: all pixels), as OpenCV's `CV_32F` `HUE_BINS × SAT_BINS`
/// matrix.
pub fn hs_histogram(bgr: &Mat, mask: &Mat) -> Result<Mat, Error> {
    let mut hsv = Mat::default();
    imgproc::cvt_color(bgr, &mut hsv, imgproc::COLOR_BGR2HSV, 0)?;
    hs_histogram_of_hsv(&hsv, mask)
}

/// [`hs_histogram`] of an image already in HSV.
pub fn hs_histogram_of_hsv(hsv: &Mat, mask: &Mat) -> Result<Mat, Error> {
    let mut images = Vector::<Mat>::new();
    images.push(hsv.clone());
    let mut hist = Mat::default();
    imgproc::calc_hist(
        &images,
        &Vector::from_slice(&[0, 1]),
        mask,
        &mut hist,
        &Vector::from_slice(&[HUE_BINS as i32, SAT_BINS as i32]),
        &Vector::from_slice(&[0.0f32, 180.0, 0.0, 256.0]),
        false,
    )?;
    // Hue is circular (red sits at both ends of 0..180): smooth over hue rows padded by wrapping around.
    let pad = (3.0 * HISTOGRAM_SMOOTHING).ceil() as i32;
    let mut padded = Mat::default();
    opencv::core::copy_make_border(
        &hist,
        &mut padded,
        pad,
        pad,
        0,
        0,
        opencv::core::BORDER_WRAP,
        opencv::core::Scalar::all(0.0),
    )?;
    let mut smoothed = Mat::default();
    imgproc::gaussian_blur(
        &padded,
        &mut smoothed,
        Size::new(0, 0),
        HISTOGRAM_SMOOTHING,
        HISTOGRAM_SMOOTHING,
        opencv::core::BORDER_REPLICATE,
    )?;
    let rows = opencv::core::Rect::new(0, pad, SAT_BINS as i32, HUE_BINS as i32);
    let mut hist = smoothed.roi(rows)?.try_clone()?;
    let total = opencv::core::sum_elems(&hist)?[0];
    if total > 0.0 {
        let mut normalised = Mat::default();
        hist.convert_to(&mut normalised, opencv::core::CV_32F, 1.0 / total, 0.0)?;
        hist = normalised;
    }
    Ok(hist)
}

/// A model's histogram as an OpenCV matrix, for `compareHist`.
pub fn histogram_mat(histogram: &ColourHistogram) -> Result<Mat, Error> {
    let flat = Mat::from_slice(&histogram.bins)?;
    Ok(flat.reshape(1, histogram.hue_bins as i32)?.try_clone()?)
}

/// Trains the model of `description` from its BGR object image: for every scale and rotation of
/// `description.training`, a copy in a canvas with room for the BRIEF patch, its strongest FAST corners on the
/// object, their BRIEF descriptors; and the image's colour histogram. Fails when the image is smaller than the
/// BRIEF patch, the parameters are out of range or fewer than 4 features are found.
pub fn train(description: ObjectDescription, image: &Mat) -> Result<ObjectModel, Error> {
    let params = description.training.clone();
    params.validate()?;
    let (w, h) = (image.cols() as f64, image.rows() as f64);
    if image.cols() <= PATCH_SIZE as i32 || image.rows() <= PATCH_SIZE as i32 {
        return Err(Error::BadImage(format!(
            "object image of {:?} is {}x{} pixels, smaller than the {}x{} BRIEF patch needs",
            description.name,
            image.cols(),
            image.rows(),
            PATCH_SIZE + 1,
            PATCH_SIZE + 1
        )));
    }
    let object = gray(image)?;
    let fill = opencv::core::mean(&object, &opencv::core::no_array())?[0];
    let pattern = BriefPattern::new(params.pattern_seed);
    let margin = (BriefPattern::margin() + 4) as f64;
    let mut features = Vec::new();
    let mut views = 0;
    for &scale in &params.scales {
        let source = if scale < 1.0 {
            smooth(&object, 0.5 * (1.0 / (scale * scale) - 1.0).sqrt())?
        } else {
            object.clone()
        };
        for r in 0..params.rotations {
            let angle = std::f64::consts::TAU * r as f64 / params.rotations as f64;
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
            let size = Size::new(
                (max_x - min_x + 2.0 * margin).ceil() as i32,
                (max_y - min_y + 2.0 * margin).ceil() as i32,
            );
            let m = Mat::from_slice_2d(&[[c, -s, ox], [s, c, oy]])?;
            let mut view = Mat::default();
            imgproc::warp_affine(
                &source,
                &mut view,
                &m,
                size,
                imgproc::INTER_LINEAR,
                BORDER_CONSTANT,
                Scalar::all(fill),
            )?;
            // Inverse of q = scale·R·p + o.
            let det = c * c + s * s;
            let inverse = |qx: f64, qy: f64| {
                let (x, y) = (qx - ox, qy - oy);
                ((c * x + s * y) / det, (-s * x + c * y) / det)
            };
            let on_object: Vec<[f32; 2]> = fast_corners(&view, params.fast_threshold, usize::MAX)?
                .iter()
                .map(|k| k.pt())
                .filter(|p| {
                    let (x, y) = inverse(p.x as f64, p.y as f64);
                    x >= 2.0 && y >= 2.0 && x <= w - 3.0 && y <= h - 3.0
                })
                .map(|p: Point2f| [p.x, p.y])
                .take(params.keypoints_per_view)
                .collect();
            let smoothed = smooth(&view, params.smoothing_sigma)?;
            let (kept, descriptors) = describe(&gray_view(&smoothed)?, &on_object, &pattern);
            for (k, descriptor) in kept.into_iter().zip(descriptors) {
                let (x, y) = inverse(on_object[k][0] as f64, on_object[k][1] as f64);
                features.push(Feature {
                    position: [x as f32, y as f32],
                    descriptor,
                });
            }
            views += 1;
        }
    }
    if features.len() < 4 {
        return Err(vision2d::Error::NotEnough {
            what: "object keypoints",
            found: features.len(),
            needed: 4,
        }
        .into());
    }
    let hist = hs_histogram(image, &Mat::default())?;
    let bins = hist.data_typed::<f32>()?.to_vec();
    Ok(ObjectModel {
        description,
        image_size: [image.cols() as usize, image.rows() as usize],
        views,
        features,
        histogram: ColourHistogram {
            hue_bins: HUE_BINS,
            sat_bins: SAT_BINS,
            bins,
        },
    })
}

/// The name of a trained model in its object's folder.
pub const MODEL_FILE: &str = "model.json";

/// The model of the object folder `dir`: `dir/model.json` when it exists, is newer than `object.yaml` and the
/// image, was trained from the same description with this crate's histogram bins and `retrain` is false; otherwise trained afresh and saved
/// there (a failed save is reported on stderr; the model is still returned).
pub fn load_or_train(dir: &std::path::Path, retrain: bool) -> Result<ObjectModel, Error> {
    let (description, image_path) = ObjectDescription::load(dir)?;
    let model_path = dir.join(MODEL_FILE);
    let modified = |p: &std::path::Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let fresh = match (
        modified(&model_path),
        modified(&dir.join(vision2d::DESCRIPTION_FILE)),
        modified(&image_path),
    ) {
        (Some(m), Some(d), Some(i)) => m >= d && m >= i,
        _ => false,
    };
    if fresh && !retrain {
        if let Ok(model) = ObjectModel::load(&model_path) {
            let h = &model.histogram;
            if model.description == description && (h.hue_bins, h.sat_bins) == (HUE_BINS, SAT_BINS)
            {
                return Ok(model);
            }
        }
    }
    let image = crate::convert::read_bgr(&image_path)?;
    let model = train(description, &image)?;
    if let Err(e) = model.save(&model_path) {
        eprintln!("vision2d: the model is trained but not saved: {e}");
    }
    Ok(model)
}
