//! The annotated debug image: each located object's quadrilateral in its first colour hint (green without one),
//! labelled with its name and confidence; every match's frame point a dot (inliers green, outliers red).

use crate::detect::FrameResult;
use crate::Error;
use opencv::core::{Mat, Point, Scalar, Vector};
use opencv::imgproc;
use vision2d::ObjectModel;

/// A copy of the BGR `frame` with `result` (for `models`, in the same order) drawn on it.
pub fn annotate(frame: &Mat, models: &[ObjectModel], result: &FrameResult) -> Result<Mat, Error> {
    let mut canvas = frame.clone();
    for (model, r) in models.iter().zip(&result.models) {
        for ((_, s), inlier) in r.matches.iter().zip(&r.inliers) {
            let colour = if *inlier {
                Scalar::new(0.0, 230.0, 0.0, 0.0)
            } else {
                Scalar::new(60.0, 60.0, 255.0, 0.0)
            };
            let at = Point::new(s[0].round() as i32, s[1].round() as i32);
            imgproc::circle(&mut canvas, at, 2, colour, 1, imgproc::LINE_8, 0)?;
        }
        let Ok(located) = &r.found else { continue };
        let colour = match model.description.colour_hints.first() {
            Some(hint) => Scalar::new(
                hint.rgb[2] as f64,
                hint.rgb[1] as f64,
                hint.rgb[0] as f64,
                0.0,
            ),
            None => Scalar::new(0.0, 255.0, 0.0, 0.0),
        };
        let polygon: Vector<Point> = located
            .corners
            .iter()
            .map(|c| Point::new(c[0].round() as i32, c[1].round() as i32))
            .collect();
        let mut polygons = Vector::<Vector<Point>>::new();
        polygons.push(polygon);
        imgproc::polylines(&mut canvas, &polygons, true, colour, 3, imgproc::LINE_AA, 0)?;
        let top = located
            .corners
            .iter()
            .fold([f64::INFINITY; 2], |m, c| [m[0].min(c[0]), m[1].min(c[1])]);
        imgproc::put_text(
            &mut canvas,
            &format!("{} {:.2}", model.description.name, located.confidence),
            Point::new(top[0].max(0.0) as i32, (top[1] - 6.0).max(12.0) as i32),
            imgproc::FONT_HERSHEY_SIMPLEX,
            0.6,
            colour,
            2,
            imgproc::LINE_AA,
            false,
        )?;
    }
    Ok(canvas)
}
