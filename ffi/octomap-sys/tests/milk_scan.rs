//! A real scan through both shims: PCL reads the milk carton (a crop of a Kinect frame, in the camera's frame),
//! octomap integrates it from the camera origin.

use octomap_sys::{Insertion, OcTree, Occupancy, Pose};
use pcl_sys::PointCloud;
use std::collections::HashSet;
use std::path::PathBuf;

const RESOLUTION: f64 = 0.01;

#[test]
fn milk_scan_occupies_exactly_its_end_point_voxels() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../pcl-sys/tests/data/milk.pcd");
    let milk = PointCloud::read_pcd(path).unwrap();
    let mut tree = OcTree::new(RESOLUTION).unwrap();
    assert_eq!(
        tree.insert_point_cloud(milk.xyz(), &Pose::at([0.0; 3]), Insertion::default())
            .unwrap(),
        milk.len()
    );

    // octomap's voxel of a coordinate: floor(coordinate / resolution).
    let cell = |p: [f32; 3]| p.map(|v| (f64::from(v) * (1.0 / RESOLUTION)).floor() as i64);
    let end_points: HashSet<_> = milk.points().map(cell).collect();
    let leaves = tree.occupied_leaves(None).unwrap();
    let volume: f64 = leaves.iter().map(|l| (l.size / RESOLUTION).powi(3)).sum();
    let stats = tree.stats().unwrap();
    println!(
        "milk at {RESOLUTION} m: {} end-point voxels, {} occupied leaves, {stats:?}",
        end_points.len(),
        leaves.len()
    );
    assert!(
        (volume - end_points.len() as f64).abs() < 1e-6,
        "occupied volume {volume} voxels"
    );
    for leaf in &leaves {
        assert!((leaf.probability - 0.7).abs() < 1e-6, "{leaf:?}");
        let corner = leaf.centre.map(|c| c - leaf.size / 2.0 + RESOLUTION / 2.0);
        let first = corner.map(|c| (c / RESOLUTION).floor() as i64);
        assert!(
            end_points.contains(&first),
            "{leaf:?} is no end-point voxel"
        );
    }

    // Half-way from the camera to the carton's middle: free; beyond the carton: unknown.
    let bbox = milk.bounding_box().unwrap();
    let middle: [f64; 3] = std::array::from_fn(|k| f64::from(bbox.min[k] + bbox.max[k]) / 2.0);
    assert!(matches!(
        tree.occupancy(middle.map(|c| c / 2.0)).unwrap(),
        Occupancy::Free { .. }
    ));
    assert_eq!(
        tree.occupancy(middle.map(|c| c * 1.5)).unwrap(),
        Occupancy::Unknown
    );
}
