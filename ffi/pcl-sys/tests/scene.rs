//! Paper A's pipeline (`pcl_sys::recognize_scene`) on PCL's milk-carton scene: segmentation (NaN removal, region,
//! plane, clusters) leaves the carton as one cluster among a few, where the model is found at the identity (the
//! model is a crop of the scene); without the carton nothing is accepted; bad parameters are refused by name.

mod common;

use common::{bundled_milk, scene};
use pcl_sys::{recognize_scene, Model, ModelParams, PointCloud, SegmentationParams};

/// Translation (m) and rotation (degrees) of a pose away from the identity.
fn off_identity(pose: &[f32; 16]) -> (f64, f64) {
    let t = [pose[3], pose[7], pose[11]].map(f64::from);
    let trace = f64::from(pose[0] + pose[5] + pose[10]);
    let angle = ((trace - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
    (
        (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt(),
        angle.to_degrees(),
    )
}

#[test]
fn milk_is_found_at_the_identity_after_segmentation() {
    let Some(scene) = scene("milk_is_found_at_the_identity_after_segmentation") else {
        return;
    };
    let milk = Model::new(&bundled_milk(), &ModelParams::default()).unwrap();
    let found = recognize_scene(&[&milk], &scene, &SegmentationParams::default()).unwrap();
    eprintln!(
        "{} finite, {} in region, {} plane, {} clusters; {:?}",
        found.finite_points,
        found.region_points,
        found.plane_points,
        found.cluster_points.len(),
        found.instances
    );
    assert_eq!(found.finite_points, 241_407);
    assert!(found.plane_points > 50_000, "the table is removed");
    assert!(
        (2..50).contains(&found.cluster_points.len()),
        "a few object clusters"
    );
    let accepted: Vec<_> = found.accepted().collect();
    assert_eq!(accepted.len(), 1, "one carton: {:?}", found.instances);
    let (dt, angle) = off_identity(&accepted[0].instance.pose);
    assert!(dt < 0.01 && angle < 2.0, "pose off by {dt} m, {angle}°");
    assert!(accepted[0].instance.inlier_fraction > 0.9);
}

#[test]
fn nothing_is_accepted_without_the_carton() {
    let Some(scene) = scene("nothing_is_accepted_without_the_carton") else {
        return;
    };
    let milk_cloud = bundled_milk();
    let b = milk_cloud.bounding_box().unwrap();
    let margin = 0.01;
    let xyz: Vec<f32> = scene
        .points()
        .filter(|p| !(0..3).all(|k| p[k] >= b.min[k] - margin && p[k] <= b.max[k] + margin))
        .flatten()
        .collect();
    let without = PointCloud::from_xyz(xyz).unwrap();
    let milk = Model::new(&milk_cloud, &ModelParams::default()).unwrap();
    let found = recognize_scene(&[&milk], &without, &SegmentationParams::default()).unwrap();
    assert!(
        !found.cluster_points.is_empty(),
        "the other objects are left"
    );
    assert_eq!(found.accepted().count(), 0, "{:?}", found.instances);
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let milk = bundled_milk();
    let p = ModelParams {
        min_explained_fraction: 1.5,
        ..ModelParams::default()
    };
    let err = Model::new(&milk, &p).err().unwrap();
    assert!(err.to_string().contains("min_explained_fraction"), "{err}");
    let p = ModelParams {
        voxel_leaf: f32::NAN,
        ..ModelParams::default()
    };
    let err = Model::new(&milk, &p).err().unwrap();
    assert!(err.to_string().contains("voxel_leaf"), "{err}");
    let model = Model::new(&milk, &ModelParams::default()).unwrap();
    let s = SegmentationParams {
        voxel_leaf: -0.005,
        ..SegmentationParams::default()
    };
    let err = recognize_scene(&[&model], &milk, &s).unwrap_err();
    assert!(err.to_string().contains("voxel_leaf"), "{err}");
    let mut s = SegmentationParams::default();
    s.roi_min[2] = 2.0;
    s.roi_max[2] = 1.0;
    let err = recognize_scene(&[&model], &milk, &s).unwrap_err();
    assert!(err.to_string().contains("roi_min"), "{err}");
    let s = SegmentationParams {
        cluster_tolerance: f32::NAN,
        ..SegmentationParams::default()
    };
    let err = recognize_scene(&[&model], &milk, &s).unwrap_err();
    assert!(err.to_string().contains("cluster_tolerance"), "{err}");
    let nan = PointCloud::from_xyz(vec![f32::NAN; 12]).unwrap();
    let err = recognize_scene(&[&model], &nan, &SegmentationParams::default()).unwrap_err();
    assert!(err.to_string().contains("no finite point"), "{err}");
}
