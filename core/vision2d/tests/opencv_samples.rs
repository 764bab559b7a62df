//! The checked reference pairs from Debian's `opencv-doc` samples (BSD-licensed, read from
//! /usr/share/doc/opencv-doc/examples/data, never copied into the repository). Without them (`apt-get install
//! opencv-doc`) a test fails under `make test` or CI and elsewhere prints a counted `SKIP` line.

use std::path::PathBuf;
use vision2d::*;

const DATA: &str = "/usr/share/doc/opencv-doc/examples/data";

/// The sample files, or `None` (after a counted SKIP line) when any is missing; a failure under `make test` or CI.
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

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Distance from `p` to the line through `a` and `b`.
fn to_line(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    ((b[0] - a[0]) * (a[1] - p[1]) - (a[0] - p[0]) * (b[1] - a[1])).abs() / distance(a, b)
}

#[test]
fn graf1_to_graf3_recovers_the_ground_truth_homography() {
    let Some(p) = samples(
        "graf1_to_graf3_recovers_the_ground_truth_homography",
        &["graf1.png", "graf3.png", "H1to3p.xml"],
    ) else {
        return;
    };
    let truth = read_opencv_homography(&p[2]).unwrap();
    let model = ObjectModel::train(&load_gray(&p[0]).unwrap(), &TrainParams::default()).unwrap();
    let detection = model
        .detect(&load_gray(&p[1]).unwrap(), &DetectParams::default())
        .unwrap();
    let inliers: Vec<_> = detection
        .matches
        .iter()
        .zip(&detection.inliers)
        .filter(|(_, &f)| f)
        .map(|(m, _)| *m)
        .collect();
    let correct = fraction_within(&detection.matches, &truth, 3.0);
    let correct_inliers = fraction_within(&inliers, &truth, 3.0);
    eprintln!(
        "graf1->graf3: {} matches, {} inliers, {:.1} % of matches and {:.1} % of inliers within 3 px of H1to3p",
        detection.matches.len(),
        inliers.len(),
        100.0 * correct,
        100.0 * correct_inliers
    );
    // OpenCV's ORB gets 47 % of its cross-checked matches within 3 px on this pair.
    assert!(correct > 0.5, "{:.3} of the matches within 3 px", correct);
    assert!(
        inliers.len() >= 50 && correct_inliers > 0.95,
        "{} inliers, {correct_inliers:.3} correct",
        inliers.len()
    );
    let location = detection
        .location
        .as_ref()
        .expect("graf1 is found in graf3");
    for (got, o) in location.corners.iter().zip(model.corners()) {
        let want = truth.project(o).unwrap();
        assert!(
            distance(*got, want) < 3.0,
            "corner {o:?} maps to {got:?}, truth {want:?}"
        );
    }
}

#[test]
fn box_is_found_in_box_in_scene() {
    let Some(p) = samples(
        "box_is_found_in_box_in_scene",
        &["box.png", "box_in_scene.png"],
    ) else {
        return;
    };
    let model = ObjectModel::train(&load_gray(&p[0]).unwrap(), &TrainParams::default()).unwrap();
    let scene = load_gray(&p[1]).unwrap();
    let detection = model.detect(&scene, &DetectParams::default()).unwrap();
    eprintln!(
        "box: {} matches, {} inliers",
        detection.matches.len(),
        detection.inlier_count()
    );
    // OpenCV's ORB + cross-check + RANSAC finds 46 inliers on this pair.
    assert!(
        detection.inlier_count() >= 40,
        "{} inliers",
        detection.inlier_count()
    );
    let [tl, tr, br, bl] = detection
        .location
        .as_ref()
        .expect("the box is found")
        .corners;
    assert!(is_convex_quad(&[tl, tr, br, bl]));
    for c in [tl, tr, br, bl] {
        assert!(
            c[0] >= 0.0
                && c[1] >= 0.0
                && c[0] < scene.width() as f64
                && c[1] < scene.height() as f64,
            "{c:?}"
        );
    }
    // Reference read off box_in_scene.png by eye (zoomed 4x and 12x with a 2 px / 10 px grid, about ±2 px):
    // the box's top-left corner is visible at (118.5, 161.5); its top-right and bottom-right corners are hidden
    // under the Basmati box, whose edge cuts the box's top edge at about (257.5, 177.5) and its bottom edge at
    // about (255, 292.5); the left edge passes about (100, 250) before the white bag hides the bottom-left corner.
    assert!(distance(tl, [118.5, 161.5]) < 5.0, "top-left {tl:?}");
    assert!(
        to_line([257.5, 177.5], tl, tr) < 8.0,
        "top edge {tl:?}-{tr:?}"
    );
    assert!(
        to_line([255.0, 292.5], bl, br) < 8.0,
        "bottom edge {bl:?}-{br:?}"
    );
    assert!(
        to_line([100.0, 250.0], tl, bl) < 8.0,
        "left edge {tl:?}-{bl:?}"
    );
    // Matches inside the detected box: the paper's reason for training on rotated and scaled copies.
    let inside = detection
        .matches
        .iter()
        .filter(|(_, s)| inside_quad(*s, &[tl, tr, br, bl]))
        .count();
    let upright =
        ObjectModel::train(&load_gray(&p[0]).unwrap(), &TrainParams::single_view()).unwrap();
    let plain = upright.detect(&scene, &DetectParams::default()).unwrap();
    let plain_inside = plain
        .matches
        .iter()
        .filter(|(_, s)| inside_quad(*s, &[tl, tr, br, bl]))
        .count();
    eprintln!(
        "box: multi-view {inside}/{} matches inside the box; single-view BRIEF {plain_inside}/{} ({} inliers)",
        detection.matches.len(),
        plain.matches.len(),
        plain.inlier_count()
    );
    assert!(inside as f64 > 0.6 * detection.matches.len() as f64);
    assert!(plain.inlier_count() < detection.inlier_count() / 2);
}

fn inside_quad(p: [f64; 2], q: &[[f64; 2]; 4]) -> bool {
    let side =
        |a: [f64; 2], b: [f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    let s: Vec<f64> = (0..4).map(|i| side(q[i], q[(i + 1) % 4])).collect();
    s.iter().all(|&v| v >= 0.0) || s.iter().all(|&v| v <= 0.0)
}

#[test]
fn colour_graf1_is_closer_to_graf3_than_to_fruits() {
    let Some(p) = samples(
        "colour_graf1_is_closer_to_graf3_than_to_fruits",
        &["graf1.png", "graf3.png", "fruits.jpg"],
    ) else {
        return;
    };
    let hist = |path: &PathBuf| HsHistogram::of_image(&load_rgb(path).unwrap());
    let (g1, g3, fruits) = (hist(&p[0]), hist(&p[1]), hist(&p[2]));
    let (near, far) = (bhattacharyya(&g1, &g3), bhattacharyya(&g1, &fruits));
    eprintln!("Bhattacharyya graf1-graf3 {near:.3}, graf1-fruits {far:.3} (OpenCV: 0.17, 0.74)");
    assert!(near < far);
    assert!(
        (near - 0.17).abs() < 0.05 && (far - 0.74).abs() < 0.05,
        "{near}, {far}"
    );
}

#[test]
fn colour_blobs_find_the_fruit_a_patch_was_cut_from() {
    let Some(p) = samples(
        "colour_blobs_find_the_fruit_a_patch_was_cut_from",
        &["fruits.jpg"],
    ) else {
        return;
    };
    let scene = load_rgb(&p[0]).unwrap();
    // (fruit, patch cut from its inside, the fruit's visible extent read off fruits.jpg by eye: [x0, y0, x1, y1]).
    let cases = [
        ("lime", [380, 160, 460, 240], [325, 120, 511, 300]),
        ("lemon", [360, 300, 480, 420], [318, 245, 511, 455]),
        ("kiwi", [10, 320, 90, 440], [0, 275, 110, 479]),
    ];
    let area = |b: [usize; 4]| ((b[2] - b[0] + 1) * (b[3] - b[1] + 1)) as f64;
    for (fruit, [x0, y0, x1, y1], reference) in cases {
        let patch = (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .map(|(x, y)| scene.get(x, y));
        let blob = detect_colour_blob(
            &scene,
            &HsHistogram::of_pixels(patch),
            &BlobParams::default(),
        )
        .unwrap_or_else(|| panic!("no blob for the {fruit}"));
        let b = blob.bbox;
        let overlap = [
            b[0].max(reference[0]),
            b[1].max(reference[1]),
            b[2].min(reference[2]),
            b[3].min(reference[3]),
        ];
        let inter = if overlap[0] <= overlap[2] && overlap[1] <= overlap[3] {
            area(overlap)
        } else {
            0.0
        };
        let iou = inter / (area(b) + area(reference) - inter);
        eprintln!("{fruit}: blob {b:?}, reference {reference:?}, IoU {iou:.2}");
        assert!(
            iou > 0.75,
            "{fruit}: blob {b:?} vs {reference:?} (IoU {iou:.2})"
        );
    }
}

#[test]
fn box_is_found_in_a_rotated_box_in_scene() {
    let Some(p) = samples(
        "box_is_found_in_a_rotated_box_in_scene",
        &["box.png", "box_in_scene.png"],
    ) else {
        return;
    };
    let scene = load_gray(&p[1]).unwrap();
    // The scene turned by 60° about its centre, in a canvas that holds all of it.
    let (w, h) = (scene.width() as f64, scene.height() as f64);
    let (c, s) = (60f64.to_radians().cos(), 60f64.to_radians().sin());
    let side = (w * w + h * h).sqrt().ceil();
    let rotate = |p: [f64; 2]| {
        let (x, y) = (p[0] - w / 2.0, p[1] - h / 2.0);
        [c * x - s * y + side / 2.0, s * x + c * y + side / 2.0]
    };
    let turned = scene.warp(side as usize, side as usize, scene.mean(), |x, y| {
        let (u, v) = (x - side / 2.0, y - side / 2.0);
        (c * u + s * v + w / 2.0, -s * u + c * v + h / 2.0)
    });
    let model = ObjectModel::train(&load_gray(&p[0]).unwrap(), &TrainParams::default()).unwrap();
    let detection = model.detect(&turned, &DetectParams::default()).unwrap();
    eprintln!(
        "rotated box: {} matches, {} inliers",
        detection.matches.len(),
        detection.inlier_count()
    );
    assert!(
        detection.inlier_count() >= 40,
        "{} inliers",
        detection.inlier_count()
    );
    let tl = detection
        .location
        .as_ref()
        .expect("the box is found")
        .corners[0];
    // The top-left corner read off the unrotated scene (see box_is_found_in_box_in_scene), turned with it.
    let want = rotate([118.5, 161.5]);
    assert!(
        distance(tl, want) < 5.0,
        "top-left {tl:?}, expected {want:?}"
    );
}
