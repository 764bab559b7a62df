//! The checked reference pairs from Debian's `opencv-doc` samples (read from /usr/share/doc/opencv-doc/examples/data,
//! never copied into the repository): the box in box_in_scene, graf1 → graf3 against H1to3p. Without them
//! (`apt-get install opencv-doc`) a test fails under `make test` or CI and elsewhere prints a counted `SKIP`.

use std::path::PathBuf;
use vision2d::{
    corner_error, fraction_within, read_opencv_homography, ObjectDescription, TrainParams,
};
use vision2d_cv::convert::read_bgr;
use vision2d_cv::detect::{DetectParams, Detector};
use vision2d_cv::train::train;

const DATA: &str = "/usr/share/doc/opencv-doc/examples/data";

fn samples(test: &str, names: &[&str]) -> Option<Vec<PathBuf>> {
    names
        .iter()
        .map(|n| {
            test_prerequisites::require_path(
                test,
                &PathBuf::from(DATA).join(n),
                "Debian package opencv-doc",
            )
        })
        .collect()
}

fn description(name: &str, image: &str) -> ObjectDescription {
    ObjectDescription {
        name: name.into(),
        class: name.into(),
        image: image.into(),
        size_m: [0.1, 0.1, 0.0],
        colour_hints: vec![],
        // The photos' models: 16 rotations, 300 corners per view (models/box/object.yaml trains the same way).
        training: TrainParams {
            rotations: 16,
            keypoints_per_view: 300,
            ..TrainParams::default()
        },
    }
}

#[test]
fn graf1_to_graf3_is_within_a_pixel_of_h1to3p() {
    let Some(p) = samples(
        "graf1_to_graf3_is_within_a_pixel_of_h1to3p",
        &["graf1.png", "graf3.png", "H1to3p.xml"],
    ) else {
        return;
    };
    let truth = read_opencv_homography(&p[2]).unwrap();
    let image = read_bgr(&p[0]).unwrap();
    let model = train(description("graf", "graf1.png"), &image).unwrap();
    let [w, h] = model.image_size;
    let detector = Detector::new(vec![model], DetectParams::default()).unwrap();
    let result = detector.detect(&read_bgr(&p[1]).unwrap()).unwrap();
    let r = &result.models[0];
    let located = r.found.as_ref().expect("graf1 is found in graf3");
    let error = corner_error(&located.homography, &truth, w as f64, h as f64).unwrap();
    let correct = fraction_within(&r.matches, &truth, 3.0);
    eprintln!(
        "graf1->graf3: {} matches, {} inliers, {:.1} % of matches within 3 px, corner error {error:.2} px",
        r.matches.len(),
        located.inliers,
        100.0 * correct
    );
    assert!(error <= 1.0, "corner error {error:.2} px");
    assert!(located.inliers >= 20);
}

#[test]
fn the_box_is_found_in_box_in_scene_with_20_inliers() {
    let Some(p) = samples(
        "the_box_is_found_in_box_in_scene_with_20_inliers",
        &["box.png", "box_in_scene.png"],
    ) else {
        return;
    };
    let image = read_bgr(&p[0]).unwrap();
    let model = train(description("box", "box.png"), &image).unwrap();
    let detector = Detector::new(vec![model], DetectParams::default()).unwrap();
    let result = detector.detect(&read_bgr(&p[1]).unwrap()).unwrap();
    let located = result.models[0].found.as_ref().expect("the box is found");
    eprintln!(
        "box: {} inliers, corners {:?}",
        located.inliers, located.corners
    );
    assert!(located.inliers >= 20, "{} inliers", located.inliers);
    // The box sits in the lower left part of the 512x384 scene (checked by eye once).
    let cx = located.corners.iter().map(|c| c[0]).sum::<f64>() / 4.0;
    let cy = located.corners.iter().map(|c| c[1]).sum::<f64>() / 4.0;
    assert!(
        (60.0..260.0).contains(&cx) && (150.0..350.0).contains(&cy),
        "centre ({cx:.0}, {cy:.0})"
    );
}

#[test]
fn the_box_is_not_found_in_graf3() {
    let Some(p) = samples("the_box_is_not_found_in_graf3", &["box.png", "graf3.png"]) else {
        return;
    };
    let model = train(description("box", "box.png"), &read_bgr(&p[0]).unwrap()).unwrap();
    let detector = Detector::new(vec![model], DetectParams::default()).unwrap();
    let result = detector.detect(&read_bgr(&p[1]).unwrap()).unwrap();
    assert!(
        result.models[0].found.is_err(),
        "{:?}",
        result.models[0].found
    );
}
