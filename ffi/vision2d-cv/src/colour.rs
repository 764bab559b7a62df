//! Paper B's colour operator: an object characterised by its colour distribution is found as a blob of that
//! distribution in the frame. The model's hue × saturation histogram is back-projected onto the HSV frame
//! (`calcBackProject`), the back-projection thresholded and closed (`morphologyEx`: the label's white letters
//! join the can's red), its outer contours (`findContours`) taken as candidate blobs; a blob is scored by how well
//! its own histogram matches the model's (Bhattacharyya, `compareHist`), how well its minimum-area rectangle's
//! aspect matches the object's face, and how much of that rectangle it fills. It needs no texture and no
//! BRIEF patch, so it also finds objects smaller than the 48-pixel patch (the soda can at 1.6 m).

use crate::train::hs_histogram_of_hsv;
use crate::Error;
use opencv::core::{Mat, Point, Point2f, Scalar, Size, Vector, BORDER_CONSTANT, CV_8UC1};
use opencv::imgproc;
use opencv::prelude::*;
use serde::{Deserialize, Serialize};

/// The colour operator's thresholds. The defaults were tuned with `bench vision2d --first-seed 0 --scenes 200
/// --ours-only --config` on the development scenes 0..200, disjoint from the reported ones (1000..1240): recall at
/// precision ≥ 0.95 0.456 without the operator, 0.798 with it (coke 77/97 instead of 47/97), 0.803 with blobs of
/// at least 450 px² instead of 150 (fragments of the cereal box's red band are no longer taken for the can).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ColourParams {
    /// A pixel belongs to a blob when its back-projection is at least this share of the model's largest bin.
    pub back_projection_threshold: f64,
    /// Side of the square closing kernel (pixels, odd).
    pub closing: i32,
    /// Smallest blob area (pixels²).
    pub min_area: f64,
    /// Largest Bhattacharyya distance between the model's and the blob's colours.
    pub max_colour_distance: f64,
    /// Smallest agreement `min(a, m) / max(a, m)` of the blob rectangle's aspect `a` and the face's `m`.
    pub min_aspect_agreement: f64,
    /// Smallest share of its minimum-area rectangle a blob fills.
    pub min_fill: f64,
    /// Largest angle between the rectangle's long side and the face's long side held upright (rad): a tall
    /// face's blob stands, a wide face's lies.
    pub max_tilt: f64,
}

impl Default for ColourParams {
    fn default() -> Self {
        Self {
            back_projection_threshold: 0.15,
            closing: 9,
            min_area: 450.0,
            max_colour_distance: 0.6,
            min_aspect_agreement: 0.5,
            min_fill: 0.5,
            max_tilt: 0.7,
        }
    }
}

/// The best colour blob of a model in a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Blob {
    /// Its minimum-area rectangle's corners, ordered like the object image's (top-left, top-right,
    /// bottom-right, bottom-left) with the rectangle's long side along the face's long side.
    pub corners: [[f64; 2]; 4],
    /// Its area (pixels²).
    pub area: f64,
    /// Bhattacharyya distance between its colours and the model's.
    pub colour_distance: f64,
    /// The score in [0, 1]: `(1 − distance) · aspect agreement · fill`.
    pub score: f64,
}

/// The model histogram scaled for `calcBackProject` into 8 bits (its largest bin 255).
pub fn back_projection_histogram(histogram: &Mat) -> Result<Mat, Error> {
    let mut max = 0.0;
    opencv::core::min_max_loc(
        histogram,
        None,
        Some(&mut max),
        None,
        None,
        &opencv::core::no_array(),
    )?;
    let mut scaled = Mat::default();
    histogram.convert_to(
        &mut scaled,
        opencv::core::CV_32F,
        255.0 / max.max(1e-12),
        0.0,
    )?;
    Ok(scaled)
}

/// Orders a rectangle's corners like the object image's: the long side along the face's long side
/// (`face_tall`: the face is higher than wide), then starting from the corner that is top-left.
fn order_corners(points: [Point2f; 4], face_tall: bool) -> [[f64; 2]; 4] {
    let p: Vec<[f64; 2]> = points.iter().map(|q| [q.x as f64, q.y as f64]).collect();
    let len = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    // Points come in order around the rectangle; make side 0→1 the face's top edge: the short side of a tall
    // face, the long side of a wide one.
    let first_long = len(p[0], p[1]) >= len(p[1], p[2]);
    let start = usize::from(first_long == face_tall);
    let cycle: Vec<[f64; 2]> = (0..4).map(|i| p[(start + i) % 4]).collect();
    // Two starts remain (the rectangle's symmetry): pick the one whose top edge is higher in the image, and make
    // it run left to right (clockwise in image coordinates).
    let mid_y = |a: [f64; 2], b: [f64; 2]| a[1] + b[1];
    let (a, b, c, d) = if mid_y(cycle[0], cycle[1]) <= mid_y(cycle[2], cycle[3]) {
        (cycle[0], cycle[1], cycle[2], cycle[3])
    } else {
        (cycle[2], cycle[3], cycle[0], cycle[1])
    };
    if a[0] <= b[0] {
        [a, b, c, d]
    } else {
        [b, a, d, c]
    }
}

/// The best blob of the model (`histogram`: [`back_projection_histogram`] of its colour histogram `model`) in
/// the HSV frame, if any passes `params`; `face_aspect` is the face's width over height.
pub fn find_blob(
    hsv: &Mat,
    model: &Mat,
    histogram: &Mat,
    face_aspect: f64,
    params: &ColourParams,
) -> Result<Option<Blob>, Error> {
    let mut images = Vector::<Mat>::new();
    images.push(hsv.clone());
    let mut projection = Mat::default();
    imgproc::calc_back_project(
        &images,
        &Vector::from_slice(&[0, 1]),
        histogram,
        &mut projection,
        &Vector::from_slice(&[0.0f32, 180.0, 0.0, 256.0]),
        1.0,
    )?;
    let mut mask = Mat::default();
    imgproc::threshold(
        &projection,
        &mut mask,
        255.0 * params.back_projection_threshold,
        255.0,
        imgproc::THRESH_BINARY,
    )?;
    let kernel = imgproc::get_structuring_element(
        imgproc::MORPH_RECT,
        Size::new(params.closing.max(1), params.closing.max(1)),
        Point::new(-1, -1),
    )?;
    let mut closed = Mat::default();
    imgproc::morphology_ex(
        &mask,
        &mut closed,
        imgproc::MORPH_CLOSE,
        &kernel,
        Point::new(-1, -1),
        1,
        BORDER_CONSTANT,
        Scalar::all(0.0),
    )?;
    let mut contours = Vector::<Vector<Point>>::new();
    imgproc::find_contours(
        &closed,
        &mut contours,
        imgproc::RETR_EXTERNAL,
        imgproc::CHAIN_APPROX_SIMPLE,
        Point::new(0, 0),
    )?;
    let face_tall = face_aspect < 1.0;
    let face_aspect = face_aspect.min(1.0 / face_aspect);
    let mut best: Option<Blob> = None;
    for contour in &contours {
        let area = imgproc::contour_area(&contour, false)?;
        if area < params.min_area {
            continue;
        }
        let rect = imgproc::min_area_rect(&contour)?;
        let (w, h) = (rect.size.width as f64, rect.size.height as f64);
        if w < 1.0 || h < 1.0 {
            continue;
        }
        let aspect = w.min(h) / w.max(h);
        let agreement = aspect.min(face_aspect) / aspect.max(face_aspect);
        let fill = (area / (w * h)).min(1.0);
        if agreement < params.min_aspect_agreement || fill < params.min_fill {
            continue;
        }
        let mut points = [Point2f::default(); 4];
        rect.points(&mut points)?;
        let corners = order_corners(points, face_tall);
        // The ordered rectangle's left side runs along the face's height: its angle from the image's vertical.
        let (dx, dy) = (corners[3][0] - corners[0][0], corners[3][1] - corners[0][1]);
        if dx.atan2(dy).abs() > params.max_tilt {
            continue;
        }
        let mut region =
            Mat::new_rows_cols_with_default(hsv.rows(), hsv.cols(), CV_8UC1, Scalar::all(0.0))?;
        let mut one = Vector::<Vector<Point>>::new();
        one.push(contour.clone());
        imgproc::draw_contours(
            &mut region,
            &one,
            0,
            Scalar::all(255.0),
            imgproc::FILLED,
            imgproc::LINE_8,
            &opencv::core::no_array(),
            0,
            Point::new(0, 0),
        )?;
        let colours = hs_histogram_of_hsv(hsv, &region)?;
        let distance = imgproc::compare_hist(model, &colours, imgproc::HISTCMP_BHATTACHARYYA)?;
        if distance > params.max_colour_distance {
            continue;
        }
        let score = (1.0 - distance) * agreement * fill;
        if best.as_ref().is_none_or(|b| score > b.score) {
            best = Some(Blob {
                corners,
                area,
                colour_distance: distance,
                score,
            });
        }
    }
    Ok(best)
}
