//! Behaviour on synthetic images and bad input (always runs: no data files needed).

use vision2d::*;

/// A textured image: 5×5 blocks of pseudo-random intensity (a fixed integer hash), lightly smoothed.
fn textured(width: usize, height: usize) -> GrayImage {
    let mut data = vec![0.0f32; width * height];
    for y in 0..height {
        for x in 0..width {
            let mut v = ((x / 5) as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
                ^ ((y / 5) as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
            v ^= v >> 29;
            v = v.wrapping_mul(0xBF58_476D_1CE4_E5B9);
            v ^= v >> 32;
            data[y * width + x] = 30.0 + (v % 200) as f32;
        }
    }
    GrayImage::from_vec(width, height, data)
        .unwrap()
        .gaussian_blur(0.7)
}

#[test]
fn fast_finds_the_corners_of_a_bright_square() {
    let (w, h) = (64, 64);
    let data = (0..w * h)
        .map(|i| {
            if (20..40).contains(&(i % w)) && (20..40).contains(&(i / w)) {
                200.0
            } else {
                50.0
            }
        })
        .collect();
    let image = GrayImage::from_vec(w, h, data).unwrap();
    let corners = detect_fast(&image, 20.0, 100, 3);
    assert_eq!(corners.len(), 4, "{corners:?}");
    for (cx, cy) in [(20.0, 20.0), (39.0, 20.0), (39.0, 39.0), (20.0, 39.0)] {
        assert!(
            corners
                .iter()
                .any(|k| (k.x - cx).abs() <= 2.0 && (k.y - cy).abs() <= 2.0),
            "no corner near ({cx}, {cy}): {corners:?}"
        );
    }
    assert!(
        detect_fast(&image, 20.0, 2, 3).len() == 2,
        "max_keypoints is respected"
    );
}

#[test]
fn brief_pattern_is_seeded_gaussian_and_descriptors_are_stable() {
    let a = BriefPattern::new(7);
    assert_eq!(a, BriefPattern::new(7));
    assert_ne!(a, BriefPattern::new(8));
    assert_eq!(a.pairs().len(), BRIEF_PAIRS);
    let coords: Vec<f64> = a
        .pairs()
        .iter()
        .flat_map(|[p, q]| [p.0, p.1, q.0, q.1])
        .map(|v| v as f64)
        .collect();
    let mean = coords.iter().sum::<f64>() / coords.len() as f64;
    let sd = (coords.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / coords.len() as f64).sqrt();
    assert!(
        mean.abs() < 1.0 && (sd - 9.6).abs() < 1.0,
        "mean {mean}, sd {sd} (expected 0, 48/5)"
    );
    let image = textured(160, 120).gaussian_blur(2.0);
    let kps = [
        Keypoint {
            x: 80.0,
            y: 60.0,
            score: 1.0,
        },
        Keypoint {
            x: 5.0,
            y: 60.0,
            score: 1.0,
        },
    ];
    let (kept, d) = describe(&image, &kps, &a);
    assert_eq!(
        kept.len(),
        1,
        "the keypoint 5 px from the edge has no full patch"
    );
    let shifted = describe(
        &image,
        &[Keypoint {
            x: 100.0,
            y: 40.0,
            score: 1.0,
        }],
        &a,
    )
    .1;
    assert_eq!(d[0].hamming(&d[0]), 0);
    assert!(
        d[0].hamming(&shifted[0]) > 30,
        "different places give different descriptors"
    );
}

#[test]
fn dlt_recovers_an_exact_homography_and_rejects_degenerate_input() {
    let truth = Homography::from_row_major([0.9, -0.2, 30.0, 0.15, 1.1, -12.0, 2e-4, -1e-4, 1.0]);
    let src: Vec<[f64; 2]> = (0..12)
        .map(|i| [(i * 53 % 300) as f64, (i * 97 % 200) as f64])
        .collect();
    let dst: Vec<[f64; 2]> = src.iter().map(|&p| truth.project(p).unwrap()).collect();
    let h = Homography::estimate(&src, &dst).unwrap();
    for (a, b) in h.to_row_major().iter().zip(truth.to_row_major()) {
        assert!(
            (a - b).abs() < 1e-6 * (1.0 + b.abs()),
            "{:?} vs {:?}",
            h.to_row_major(),
            truth.to_row_major()
        );
    }
    let collinear: Vec<[f64; 2]> = (0..6).map(|i| [i as f64, 2.0 * i as f64]).collect();
    assert!(matches!(
        Homography::estimate(&collinear, &collinear),
        Err(Error::DegenerateHomography(_))
    ));
    assert!(matches!(
        Homography::estimate(&src[..3], &dst[..3]),
        Err(Error::NotEnough { .. })
    ));
    assert!(matches!(
        ransac_homography(&collinear, &collinear, &RansacParams::default()),
        Err(Error::DegenerateHomography(_))
    ));
}

#[test]
fn ransac_ignores_outliers_and_is_deterministic() {
    let truth = Homography::from_row_major([1.2, 0.1, -20.0, -0.05, 0.95, 15.0, 1e-4, 2e-4, 1.0]);
    let mut src = Vec::new();
    let mut dst = Vec::new();
    for i in 0..60 {
        let p = [(i * 37 % 400) as f64, (i * 61 % 300) as f64];
        let q = truth.project(p).unwrap();
        src.push(p);
        // Every third correspondence is an outlier.
        dst.push(if i % 3 == 0 {
            [q[1] * 0.7 + 50.0, q[0] * 0.3 + 9.0]
        } else {
            [q[0] + 0.3, q[1] - 0.2]
        });
    }
    let r = ransac_homography(&src, &dst, &RansacParams::default()).unwrap();
    assert_eq!(r.inlier_count(), 40);
    assert!(r
        .inliers
        .iter()
        .enumerate()
        .all(|(i, &f)| f == (i % 3 != 0)));
    let pairs: Vec<_> = src
        .iter()
        .map(|&p| (p, r.homography.project(p).unwrap()))
        .collect();
    assert!(fraction_within(&pairs, &truth, 1.0) > 0.99);
    assert_eq!(
        r,
        ransac_homography(&src, &dst, &RansacParams::default()).unwrap()
    );
}

#[test]
fn levenberg_marquardt_does_not_increase_the_reprojection_error() {
    let truth =
        Homography::from_row_major([0.76, -0.3, 225.0, 0.33, 1.01, -77.0, 3.4e-4, -1.4e-5, 1.0]);
    let src: Vec<[f64; 2]> = (0..50)
        .map(|i| [(i * 37 % 800) as f64, (i * 91 % 640) as f64])
        .collect();
    let dst: Vec<[f64; 2]> = src
        .iter()
        .enumerate()
        .map(|(i, &s)| {
            let p = truth.project(s).unwrap();
            [
                p[0] + (i % 3) as f64 - 1.0,
                p[1] + 0.5 * ((i % 5) as f64 - 2.0),
            ]
        })
        .collect();
    let cost = |h: &Homography| -> f64 {
        src.iter()
            .zip(&dst)
            .map(|(&s, d)| {
                let p = h.project(s).unwrap();
                (p[0] - d[0]).powi(2) + (p[1] - d[1]).powi(2)
            })
            .sum()
    };
    let linear = Homography::estimate(&src, &dst).unwrap();
    let refined = refine_reprojection(&linear, &src, &dst);
    assert!(cost(&refined) <= cost(&linear));
    // A perturbed start comes back to the least-squares optimum.
    let mut start = linear;
    start.0[(0, 2)] += 3.0;
    start.0[(2, 0)] += 2e-5;
    let back = refine_reprojection(&start, &src, &dst);
    assert!(
        cost(&back) < cost(&linear) + 1e-3,
        "{} vs {}",
        cost(&back),
        cost(&linear)
    );
}

#[test]
fn convexity() {
    assert!(is_convex_quad(&[
        [0.0, 0.0],
        [10.0, 0.0],
        [10.0, 5.0],
        [0.0, 5.0]
    ]));
    assert!(is_convex_quad(&[
        [0.0, 0.0],
        [0.0, 5.0],
        [10.0, 5.0],
        [10.0, 0.0]
    ]));
    assert!(
        !is_convex_quad(&[[0.0, 0.0], [10.0, 5.0], [10.0, 0.0], [0.0, 5.0]]),
        "a bow tie"
    );
    assert!(
        !is_convex_quad(&[[0.0, 0.0], [10.0, 0.0], [2.0, 2.0], [0.0, 10.0]]),
        "a dart"
    );
}

#[test]
fn a_rotated_and_scaled_object_is_found_with_a_multi_view_model_but_not_upright_brief() {
    let object = textured(120, 90);
    // The scene: the object rotated by 70° and scaled by 0.8, placed at (150, 120) in a 320×260 gray canvas.
    let (angle, scale, tx, ty) = (70f64.to_radians(), 0.8, 150.0, 120.0);
    let (c, s) = (scale * angle.cos(), scale * angle.sin());
    let truth = Homography::from_row_major([c, -s, tx, s, c, ty, 0.0, 0.0, 1.0]);
    let inverse = truth.inverse().unwrap();
    let scene = object.warp(320, 260, 90.0, |x, y| {
        let p = inverse.project([x, y]).unwrap();
        (p[0], p[1])
    });
    let model = ObjectModel::train(
        &object,
        &TrainParams {
            keypoints_per_view: 150,
            ..TrainParams::default()
        },
    )
    .unwrap();
    let found = model.detect(&scene, &DetectParams::default()).unwrap();
    let location = found
        .location
        .as_ref()
        .expect("the multi-view model finds the object");
    for (got, o) in location.corners.iter().zip(model.corners()) {
        let want = truth.project(o).unwrap();
        assert!(
            (got[0] - want[0]).hypot(got[1] - want[1]) < 3.0,
            "corner {got:?}, truth {want:?}"
        );
    }
    let upright = ObjectModel::train(&object, &TrainParams::single_view()).unwrap();
    let plain = upright.detect(&scene, &DetectParams::default()).unwrap();
    assert!(
        plain.inlier_count() < found.inlier_count() / 2,
        "upright BRIEF: {} inliers vs {}",
        plain.inlier_count(),
        found.inlier_count()
    );
}

#[test]
fn bad_input_gives_errors_naming_the_problem() {
    let missing = load_gray("/nonexistent/object.png").unwrap_err();
    assert!(
        missing.to_string().contains("/nonexistent/object.png"),
        "{missing}"
    );
    let dir = std::env::temp_dir().join(format!("vision2d-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let garbage = dir.join("garbage.png");
    std::fs::write(&garbage, b"not a png at all").unwrap();
    let e = load_rgb(&garbage).unwrap_err();
    assert!(
        matches!(e, Error::ReadImage { .. }) && e.to_string().contains("garbage.png"),
        "{e}"
    );

    let tiny = GrayImage::from_vec(30, 30, vec![0.0; 900]).unwrap();
    let e = ObjectModel::train(&tiny, &TrainParams::default()).unwrap_err();
    assert!(
        matches!(e, Error::ImageTooSmall { .. }) && e.to_string().contains("30x30"),
        "{e}"
    );
    let model = ObjectModel::train(&textured(120, 90), &TrainParams::single_view()).unwrap();
    assert!(matches!(
        model.detect(&tiny, &DetectParams::default()),
        Err(Error::ImageTooSmall { .. })
    ));
    assert!(GrayImage::from_vec(3, 3, vec![0.0; 8]).is_err());
    let empty = GrayImage::from_vec(0, 0, Vec::new()).unwrap();
    assert_eq!(empty.sample(0.0, 0.0), None);
    assert!(detect_fast(&empty.gaussian_blur(2.0), 20.0, 10, 3).is_empty());
    assert!(matches!(
        ObjectModel::train(&empty, &TrainParams::default()),
        Err(Error::ImageTooSmall { .. })
    ));
    assert_eq!(
        detect_colour_blob(
            &empty.to_rgb(),
            &HsHistogram::of_pixels([[255, 0, 0]]),
            &BlobParams::default()
        ),
        None
    );
    let flat = GrayImage::from_vec(100, 100, vec![128.0; 10_000]).unwrap();
    assert!(matches!(
        ObjectModel::train(&flat, &TrainParams::default()),
        Err(Error::NotEnough { .. })
    ));
    assert!(matches!(
        ObjectModel::train(
            &textured(120, 90),
            &TrainParams {
                scales: vec![],
                ..TrainParams::default()
            }
        ),
        Err(Error::InvalidParameter(_))
    ));

    let xml = dir.join("h.xml");
    std::fs::write(&xml, "<opencv_storage>\n<H type_id=\"opencv-matrix\">\n<rows>3</rows><cols>3</cols>\n<dt>d</dt>\n<data>\n1 0 0\n0 x 0\n0 0 1</data></H>\n</opencv_storage>\n").unwrap();
    let e = read_opencv_homography(&xml).unwrap_err().to_string();
    assert!(e.contains("h.xml:7") && e.contains("\"x\""), "{e}");
    std::fs::write(&xml, "<data>1 0 0 0 1 0</data>").unwrap();
    let e = read_opencv_homography(&xml).unwrap_err().to_string();
    assert!(e.contains("6 numbers"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn colour_histograms_and_the_blob_detector() {
    // Gray-green textured background, a red-orange patch (the object) at x 120..160, y 40..80, a blue patch elsewhere.
    let (w, h) = (200, 150);
    let mut pixels = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            let t = ((x * 7 + y * 3) % 23) as u8;
            pixels.push(if (120..160).contains(&x) && (40..80).contains(&y) {
                [200 + t, 40 + t, 20]
            } else if (20..60).contains(&x) && (90..130).contains(&y) {
                [20, 40 + t, 200]
            } else {
                [90 + t, 110 + t, 90 + t]
            });
        }
    }
    let scene = RgbImage::from_vec(w, h, pixels).unwrap();
    let object = RgbImage::from_vec(
        10,
        10,
        (0..100)
            .map(|i| [200 + (i % 23) as u8, 40 + (i % 23) as u8, 20])
            .collect(),
    )
    .unwrap();
    let model = HsHistogram::of_image(&object);
    assert!((model.bins().iter().sum::<f64>() - 1.0).abs() < 1e-9);
    assert!(bhattacharyya(&model, &model) < 1e-6);
    let blue = HsHistogram::of_pixels([[20u8, 50, 200]; 10]);
    assert!(bhattacharyya(&model, &blue) > 0.99);
    let blob = detect_colour_blob(&scene, &model, &BlobParams::default()).expect("the red patch");
    let [x0, y0, x1, y1] = blob.bbox;
    assert!(
        x0.abs_diff(120) <= 3
            && y0.abs_diff(40) <= 3
            && x1.abs_diff(159) <= 3
            && y1.abs_diff(79) <= 3,
        "{blob:?}"
    );
    assert!((blob.centroid[0] - 139.5).abs() < 2.0 && (blob.centroid[1] - 59.5).abs() < 2.0);
    let green = HsHistogram::of_pixels([[0u8, 255, 0]; 4]);
    assert_eq!(
        detect_colour_blob(&scene, &green, &BlobParams::default()),
        None,
        "no pure green anywhere"
    );
}

#[test]
fn matching_ratio_test_distinct_radius_and_cross_check() {
    let flip = |d: Descriptor, bits: &[usize]| {
        let mut v = d.0;
        for &b in bits {
            v[b / 64] ^= 1 << (b % 64);
        }
        Descriptor(v)
    };
    let a = Descriptor([
        0x0123_4567_89ab_cdef,
        0xfedc_ba98_7654_3210,
        0x0f0f_0f0f_0f0f_0f0f,
        0x3333_5555_aaaa_cccc,
    ]);
    let feature = |position: [f32; 2], descriptor| Feature {
        position,
        descriptor,
    };
    // The same object point seen in two training views (1 px apart), and an unrelated point far away.
    let train = [
        feature([10.0, 10.0], a),
        feature([11.0, 10.0], flip(a, &[0, 1])),
        feature(
            [200.0, 10.0],
            flip(a, &(0..40).map(|i| i * 6).collect::<Vec<_>>()),
        ),
    ];
    let query = [feature([5.0, 5.0], flip(a, &[0]))];
    let params = MatchParams {
        cross_check: false,
        ..MatchParams::default()
    };
    let m = match_descriptors(&query, &train, &params);
    assert_eq!(
        m,
        vec![Match {
            query: 0,
            train: 0,
            distance: 1
        }],
        "second best is the far point"
    );
    let no_radius = MatchParams {
        distinct_radius: 0.0,
        ..params.clone()
    };
    assert!(
        match_descriptors(&query, &train, &no_radius).is_empty(),
        "the near copy fails the ratio test"
    );
    assert!(match_descriptors(
        &query,
        &train,
        &MatchParams {
            max_distance: 0,
            ..params.clone()
        }
    )
    .is_empty());

    // A second query identical to train[0] wins the cross-check for it.
    let two = [query[0], feature([6.0, 6.0], a)];
    let crossed = match_descriptors(&two, &train, &MatchParams::default());
    assert_eq!(
        crossed,
        vec![Match {
            query: 1,
            train: 0,
            distance: 0
        }]
    );
    assert_eq!(
        match_descriptors(&two, &train, &params).len(),
        2,
        "without the cross-check both match"
    );
}
