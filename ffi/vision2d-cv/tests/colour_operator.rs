//! Paper B's colour operator on the soda can's model (models/coke): the can's front pasted small (smaller than
//! the 48-pixel BRIEF patch) onto a brown table is found by its colour alone, upright; lying on its side, or
//! absent, it is not.

use opencv::core::{Mat, Rect, Scalar, Size, CV_8UC3};
use opencv::imgproc;
use opencv::prelude::*;
use std::path::Path;
use vision2d_cv::detect::{centre, DetectParams, Detector, Evidence};
use vision2d_cv::train::load_or_train;

fn coke_detector() -> Detector {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/coke");
    let model = load_or_train(&dir, false).expect("models/coke trains");
    Detector::new(vec![model], DetectParams::default()).unwrap()
}

/// A 640×480 brown table with the can's front (`models/coke/front.png`) scaled to `w`×`h` at (x, y),
/// turned a quarter when `lying`.
fn scene(at: Option<(i32, i32)>, w: i32, h: i32, lying: bool) -> Mat {
    let mut frame =
        Mat::new_rows_cols_with_default(480, 640, CV_8UC3, Scalar::new(30.0, 60.0, 90.0, 0.0))
            .unwrap();
    if let Some((x, y)) = at {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/coke/front.png");
        let front = vision2d_cv::convert::read_bgr(&dir).unwrap();
        let mut small = Mat::default();
        imgproc::resize(
            &front,
            &mut small,
            Size::new(w, h),
            0.0,
            0.0,
            imgproc::INTER_AREA,
        )
        .unwrap();
        if lying {
            let mut turned = Mat::default();
            opencv::core::rotate(&small, &mut turned, opencv::core::ROTATE_90_CLOCKWISE).unwrap();
            small = turned;
        }
        let mut target = frame
            .roi_mut(Rect::new(x, y, small.cols(), small.rows()))
            .unwrap();
        small.copy_to(&mut target).unwrap();
    }
    frame
}

#[test]
fn a_can_smaller_than_the_brief_patch_is_found_by_its_colour() {
    let detector = coke_detector();
    let result = detector
        .detect(&scene(Some((300, 200)), 24, 44, false))
        .unwrap();
    let located = result.models[0]
        .found
        .as_ref()
        .expect("the small can is found");
    assert_eq!(located.evidence, Evidence::Colour);
    let c = centre(&located.corners);
    assert!(
        (c[0] - 312.0).abs() < 4.0 && (c[1] - 222.0).abs() < 4.0,
        "{c:?}"
    );
    assert!(located.confidence > 0.0 && located.confidence <= detector.params().colour_confidence);
}

#[test]
fn a_lying_can_and_an_empty_table_are_not_reported() {
    let detector = coke_detector();
    for frame in [
        scene(Some((300, 200)), 24, 44, true),
        scene(None, 0, 0, false),
    ] {
        let result = detector.detect(&frame).unwrap();
        assert!(
            result.models[0].found.is_err(),
            "{:?}",
            result.models[0].found
        );
    }
}
