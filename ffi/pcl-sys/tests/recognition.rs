//! 3D keypoint recognition (`pcl_sys::recognize`) on PCL's milk carton: in its own Kinect scene (where its true
//! pose is the identity, the model being a crop of the scene), moved by known rigid motions, and in scenes from
//! which the carton is wholly or half cut out. Each test runs the pipeline once or twice (about a second each on
//! an idle 2-core machine).

mod common;

use common::{bundled_milk, scene};
use pcl_sys::{
    recognize, recognize_with_progress, Instance, PointCloud, Recognition, RecognitionParams,
    ShimErrorKind, Stage, StageEvent,
};

/// A rigid motion `p -> r p + t`.
#[derive(Clone, Copy, Debug)]
struct Motion {
    r: [[f32; 3]; 3],
    t: [f32; 3],
}

impl Motion {
    const IDENTITY: Motion = Motion {
        r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        t: [0.0; 3],
    };

    /// Rotation by `degrees` about `axis` (any length), then translation by `t`.
    fn new(axis: [f32; 3], degrees: f32, t: [f32; 3]) -> Motion {
        let n = axis.iter().map(|a| a * a).sum::<f32>().sqrt();
        let [x, y, z] = axis.map(|a| a / n);
        let (s, c) = degrees.to_radians().sin_cos();
        let v = 1.0 - c;
        let r = [
            [c + x * x * v, x * y * v - z * s, x * z * v + y * s],
            [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
            [z * x * v - y * s, z * y * v + x * s, c + z * z * v],
        ];
        Motion { r, t }
    }

    fn apply(&self, cloud: &PointCloud) -> PointCloud {
        let (r, t) = (self.r, self.t);
        let xyz = cloud
            .points()
            .flat_map(|p| {
                (0..3).map(move |i| r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2] + t[i])
            })
            .collect();
        PointCloud::from_xyz(xyz).unwrap()
    }

    /// Translation error (m) and rotation error (degrees) of an instance's pose (in f64: the angle of a
    /// rotation within 0.1° of the truth is below f32's resolution of its cosine).
    fn error(&self, instance: &Instance) -> (f64, f64) {
        let (r, t) = (instance.rotation(), instance.translation());
        let dt = (0..3)
            .map(|i| (f64::from(t[i]) - f64::from(self.t[i])).powi(2))
            .sum::<f64>()
            .sqrt();
        // |R - R_true|_F^2 = 4 (1 - cos(angle)) = 8 sin^2(angle / 2)
        let frobenius: f64 = (0..3)
            .flat_map(|i| (0..3).map(move |k| (i, k)))
            .map(|(i, k)| (f64::from(r[i][k]) - f64::from(self.r[i][k])).powi(2))
            .sum();
        let angle = 2.0 * (frobenius / 8.0).sqrt().min(1.0).asin();
        (dt, angle.to_degrees())
    }
}

fn show(what: &str, found: &Recognition) {
    println!(
        "{what}: {} / {} points, {} / {} keypoints, {} correspondences, {:.2} s",
        found.model_points,
        found.scene_points,
        found.model_keypoints,
        found.scene_keypoints,
        found.correspondences,
        found.total_time().as_secs_f64()
    );
    for (stage, time) in &found.stage_times {
        println!("  {stage}: {:.3} s", time.as_secs_f64());
    }
    for i in &found.instances {
        println!(
            "  instance: {} correspondences, inlier fraction {:.3}, accepted {}, t {:?}",
            i.correspondences,
            i.inlier_fraction,
            i.accepted,
            i.translation()
        );
    }
}

/// The scene's points within 30 cm of the milk carton's bounding box (the carton and its neighbours on the
/// table), without those that `cut` selects among the points of the carton's box (grown by 1 cm).
fn neighbourhood_without(
    scene: &PointCloud,
    milk: &PointCloud,
    cut: impl Fn([f32; 3]) -> bool,
) -> PointCloud {
    let b = milk.bounding_box().unwrap();
    let within = |p: [f32; 3], margin: f32| {
        (0..3).all(|k| p[k] >= b.min[k] - margin && p[k] <= b.max[k] + margin)
    };
    let xyz = scene
        .points()
        .filter(|&p| within(p, 0.3) && !(within(p, 0.01) && cut(p)))
        .flatten()
        .collect();
    PointCloud::from_xyz(xyz).unwrap()
}

#[test]
fn milk_is_found_at_the_identity_in_its_scene() {
    let Some(scene) = scene("milk_is_found_at_the_identity_in_its_scene") else {
        return;
    };
    let milk = bundled_milk();
    let mut events = Vec::new();
    let found = recognize_with_progress(&milk, &scene, &RecognitionParams::default(), &mut |e| {
        events.push(e)
    })
    .unwrap();
    show("milk in its scene", &found);
    // PCL's tutorial figures on these files: about 740 model and 3747 scene keypoints, about 1800 matches.
    assert_eq!(found.model_points, 13_704);
    assert_eq!(found.scene_points, 241_407);
    assert!(
        (700..800).contains(&found.model_keypoints),
        "{}",
        found.model_keypoints
    );
    assert!(
        (3600..3900).contains(&found.scene_keypoints),
        "{}",
        found.scene_keypoints
    );
    assert!(
        (1500..2100).contains(&found.correspondences),
        "{}",
        found.correspondences
    );

    let accepted: Vec<&Instance> = found.accepted().collect();
    assert_eq!(accepted.len(), 1, "one milk carton");
    let (dt, angle) = Motion::IDENTITY.error(accepted[0]);
    println!("pose error: {:.2e} m, {:.2e} degrees", dt, angle);
    assert!(dt < 0.01 && angle < 2.0, "error {dt} m, {angle} degrees");
    assert!(accepted[0].inlier_fraction > 0.99);
    assert!(accepted[0].correspondences >= 5);

    // Progress: every stage starts, then finishes, in order; the reported times are the recorded ones.
    let expected: Vec<StageEvent> = found
        .stage_times
        .iter()
        .flat_map(|&(stage, time)| {
            [
                StageEvent::Started(stage),
                StageEvent::Finished(stage, time),
            ]
        })
        .collect();
    assert_eq!(events, expected);
    assert_eq!(found.stage_times.map(|(s, _)| s), Stage::ALL);
}

/// The motions keep the carton facing the camera at the origin, as a real view would (PCL orients normals towards
/// the viewpoint, so a view of the carton's back would not match a model of its front).
#[test]
fn a_moved_model_is_recovered() {
    let milk = bundled_milk();
    for motion in [
        Motion::new([0.3, -1.0, 0.5], 35.0, [0.1, -0.05, 0.2]),
        Motion::new([0.0, 0.2, 1.0], 120.0, [0.05, 0.02, -0.1]),
    ] {
        let found = recognize(&milk, &motion.apply(&milk), &RecognitionParams::default()).unwrap();
        show(&format!("milk moved by {motion:?}"), &found);
        let accepted: Vec<&Instance> = found.accepted().collect();
        assert_eq!(accepted.len(), 1, "{motion:?}");
        let (dt, angle) = motion.error(accepted[0]);
        println!("pose error: {:.2e} m, {:.2e} degrees", dt, angle);
        assert!(dt < 0.001 && angle < 1.0, "error {dt} m, {angle} degrees");
        assert!(accepted[0].inlier_fraction > 0.99);
    }
}

#[test]
fn no_instance_is_accepted_where_the_carton_is_cut_out() {
    let Some(scene) = scene("no_instance_is_accepted_where_the_carton_is_cut_out") else {
        return;
    };
    let milk = bundled_milk();
    let params = RecognitionParams::default();

    let without = neighbourhood_without(&scene, &milk, |_| true);
    let found = recognize(&milk, &without, &params).unwrap();
    show("scene without the carton", &found);
    assert!(found.scene_points > 20_000, "the neighbours are left");
    assert_eq!(found.accepted().count(), 0);

    // Half the carton (the half below its box's middle, camera y pointing down) is still found where it is, but
    // only about half of the model lies on the scene: the inlier check rejects it.
    let b = milk.bounding_box().unwrap();
    let middle = 0.5 * (b.min[1] + b.max[1]);
    let half = neighbourhood_without(&scene, &milk, |p| p[1] > middle);
    let found = recognize(&milk, &half, &params).unwrap();
    show("scene with half the carton", &found);
    assert_eq!(found.accepted().count(), 0);
    let best = found
        .instances
        .first()
        .expect("a hypothesis at the half carton");
    let (dt, angle) = Motion::IDENTITY.error(best);
    assert!(dt < 0.01 && angle < 2.0, "error {dt} m, {angle} degrees");
    assert!(
        (0.3..0.8).contains(&best.inlier_fraction),
        "inlier fraction {}",
        best.inlier_fraction
    );
}

#[test]
fn bad_inputs_give_clear_errors() {
    let milk = bundled_milk();
    let defaults = RecognitionParams::default();
    let empty = PointCloud::from_xyz(Vec::new()).unwrap();
    let nan = PointCloud::new(vec![f32::NAN; 12], None, 2, 2).unwrap();
    for (model, scene, expected) in [
        (
            &empty,
            &milk,
            "the model cloud has no finite point (0 points in all)",
        ),
        (
            &milk,
            &empty,
            "the scene cloud has no finite point (0 points in all)",
        ),
        (
            &milk,
            &nan,
            "the scene cloud has no finite point (4 points in all)",
        ),
        (
            &nan,
            &milk,
            "the model cloud has no finite point (4 points in all)",
        ),
    ] {
        let err = recognize(model, scene, &defaults).unwrap_err();
        assert_eq!(err.kind, ShimErrorKind::InvalidArgument, "{err}");
        assert_eq!(err.message, expected);
    }

    type Setter = fn(&mut RecognitionParams, f32);
    let lengths: [(&str, Setter); 10] = [
        ("model_sampling_radius", |p, v| p.model_sampling_radius = v),
        ("scene_sampling_radius", |p, v| p.scene_sampling_radius = v),
        ("descriptor_radius", |p, v| p.descriptor_radius = v),
        ("max_descriptor_distance_squared", |p, v| {
            p.max_descriptor_distance_squared = v
        }),
        ("reference_frame_radius", |p, v| {
            p.reference_frame_radius = v
        }),
        ("hough_bin_size", |p, v| p.hough_bin_size = v),
        ("hough_threshold", |p, v| p.hough_threshold = v),
        ("icp_max_correspondence_distance", |p, v| {
            p.icp_max_correspondence_distance = v
        }),
        ("inlier_distance", |p, v| p.inlier_distance = v),
        ("min_inlier_fraction", |p, v| p.min_inlier_fraction = v),
    ];
    for (name, set) in lengths {
        for value in [0.0, -0.01, f32::NAN, f32::INFINITY] {
            let mut params = defaults;
            set(&mut params, value);
            let err = recognize(&milk, &milk, &params).unwrap_err();
            assert_eq!(err.kind, ShimErrorKind::InvalidArgument, "{err}");
            let expected =
                format!("recognition parameter {name} must be finite and positive, got ");
            assert!(err.message.starts_with(&expected), "{err}");
        }
    }
    let errors = [
        (
            RecognitionParams {
                normal_neighbours: 0,
                ..defaults
            },
            "recognition parameter normal_neighbours must be at least 1, got 0",
        ),
        (
            RecognitionParams {
                icp_max_iterations: 0,
                ..defaults
            },
            "recognition parameter icp_max_iterations must be at least 1, got 0",
        ),
        (
            RecognitionParams {
                normal_neighbours: u32::MAX,
                ..defaults
            },
            "recognition parameter normal_neighbours must be below 2^31, got 4294967295",
        ),
        (
            RecognitionParams {
                min_inlier_fraction: 1.5,
                ..defaults
            },
            "recognition parameter min_inlier_fraction must be at most 1, got 1.5",
        ),
    ];
    for (params, expected) in errors {
        let err = recognize(&milk, &milk, &params).unwrap_err();
        assert_eq!(err.kind, ShimErrorKind::InvalidArgument, "{err}");
        assert_eq!(err.message, expected);
    }

    // Hough3D's space would not fit in memory: reported, not crashed on.
    let tiny_bins = RecognitionParams {
        hough_bin_size: 1e-5,
        ..defaults
    };
    let err = recognize(&milk, &milk, &tiny_bins).unwrap_err();
    println!("{err}");
    assert_eq!(err.kind, ShimErrorKind::InvalidArgument);
    assert!(
        err.message
            .starts_with("recognition parameter hough_bin_size 1e-05 is too small"),
        "{err}"
    );
}

/// Clouds without a surface to describe (5 points, all points equal, a line, a flat square) run through every
/// stage (NaN normals, descriptors and frames are left out) and give no instance.
#[test]
fn degenerate_clouds_give_no_instance() {
    let milk = bundled_milk();
    let few = PointCloud::from_xyz(milk.xyz()[..3 * 5].to_vec()).unwrap();
    let same = PointCloud::from_xyz([0.1, -0.2, 0.8].repeat(3000)).unwrap();
    let line: Vec<f32> = (0..3000)
        .flat_map(|i| [i as f32 * 1e-3, 0.0, 1.0])
        .collect();
    let square: Vec<f32> = (0..100)
        .flat_map(|i| (0..100).flat_map(move |j| [i as f32 * 3e-3, j as f32 * 3e-3, 1.0]))
        .collect();
    let (line, square) = (
        PointCloud::from_xyz(line).unwrap(),
        PointCloud::from_xyz(square).unwrap(),
    );
    let params = RecognitionParams::default();
    for (name, cloud) in [
        ("5 points", &few),
        ("one point repeated", &same),
        ("line", &line),
        ("square", &square),
    ] {
        for (model, scene) in [(cloud, &milk), (&milk, cloud), (cloud, cloud)] {
            let found = recognize(model, scene, &params).unwrap();
            assert!(found.instances.is_empty(), "{name}: {:?}", found.instances);
        }
    }
}

#[test]
fn a_panicking_progress_callback_resumes_after_the_pipeline() {
    let milk = bundled_milk();
    let few = PointCloud::from_xyz(milk.xyz()[..3 * 50].to_vec()).unwrap();
    let mut calls = 0;
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        recognize_with_progress(&few, &few, &RecognitionParams::default(), &mut |_| {
            calls += 1;
            panic!("stop here");
        })
    }));
    let panic = outcome.unwrap_err();
    assert_eq!(panic.downcast_ref::<&str>(), Some(&"stop here"));
    assert_eq!(calls, 1, "no callback after the panic");
}
