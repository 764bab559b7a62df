//! A detection drawn on its scene (`objsearch detect2d --out`).

use crate::{ColourBlob, Detection, GrayImage, RgbImage};

/// The gray `scene` in colour with `detection` drawn on it: every match's scene point a cross (inliers green,
/// outliers red), the object's quadrilateral green when it was located, and the colour `blob`'s bounding box
/// blue.
pub fn annotate(scene: &GrayImage, detection: &Detection, blob: Option<&ColourBlob>) -> RgbImage {
    let mut canvas = scene.to_rgb();
    if let Some(b) = blob {
        let [x0, y0, x1, y1] = b.bbox.map(|v| v as f64);
        canvas.draw_polygon(&[[x0, y0], [x1, y0], [x1, y1], [x0, y1]], [60, 140, 255], 1);
    }
    for ((_, s), inlier) in detection.matches.iter().zip(&detection.inliers) {
        canvas.draw_cross(*s, if *inlier { [0, 230, 0] } else { [255, 60, 60] });
    }
    if let Ok(location) = &detection.location {
        canvas.draw_polygon(&location.corners, [0, 255, 0], 3);
    }
    canvas
}
