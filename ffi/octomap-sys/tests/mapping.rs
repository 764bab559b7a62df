//! The mapping calls of the octomap shim: sensor model, sensor poses, discretized insertion, laser scans,
//! pruning, bounding-box queries, the 2D projection of a height band and .ot files.

use octomap_sys::{
    BoundingBox, FileFormat, GridGeometry, HeightBand, Insertion, LaserScan, OcTree, Occupancy,
    Pose, SensorModel, ShimErrorKind,
};

const RESOLUTION: f64 = 0.05;

/// A 21 × 21 wall of points 2 m ahead along the sensor's z axis (a camera's optical axis), one per voxel.
fn optical_wall() -> Vec<f32> {
    let r = RESOLUTION as f32;
    let mut xyz = Vec::new();
    for j in -10..=10 {
        for k in -10..=10 {
            xyz.extend([(j as f32 + 0.5) * r, (k as f32 + 0.5) * r, 40.5 * r]);
        }
    }
    xyz
}

/// A camera at (1, 1, 1) in the map looking along the map's +x: optical z = map x, optical x = map -y,
/// optical y = map -z (REP 103's optical frame), quaternion [w, x, y, z] = [0.5, -0.5, 0.5, -0.5].
fn camera() -> Pose {
    Pose {
        translation: [1.0, 1.0, 1.0],
        rotation: [0.5, -0.5, 0.5, -0.5],
    }
}

fn probability(o: Occupancy) -> f64 {
    match o {
        Occupancy::Free { probability } | Occupancy::Occupied { probability } => probability,
        Occupancy::Unknown => panic!("unknown voxel"),
    }
}

#[test]
fn the_sensor_pose_moves_the_cloud_and_the_ray_origin() {
    let mut tree = OcTree::new(RESOLUTION).unwrap();
    let n = tree
        .insert_point_cloud(&optical_wall(), &camera(), Insertion::default())
        .unwrap();
    assert_eq!(n, 441);
    // The wall is at map x = 1 + 2.025, spanning y and z around 1.
    let leaves = tree.occupied_leaves(None).unwrap();
    assert_eq!(leaves.len(), 441);
    for l in &leaves {
        assert!((l.centre[0] - 3.025).abs() < 1e-3, "{l:?}");
        assert!((l.centre[1] - 1.0).abs() < 0.55 && (l.centre[2] - 1.0).abs() < 0.55);
    }
    // Between the camera and the wall: free; behind the camera: unknown.
    assert!(matches!(
        tree.occupancy([2.0, 1.01, 1.01]).unwrap(),
        Occupancy::Free { .. }
    ));
    assert_eq!(tree.occupancy([0.5, 1.0, 1.0]).unwrap(), Occupancy::Unknown);
    // A rotation that is no unit quaternion is refused.
    let bad = Pose {
        rotation: [1.0, 1.0, 0.0, 0.0],
        ..camera()
    };
    let err = tree
        .insert_point_cloud(&optical_wall(), &bad, Insertion::default())
        .unwrap_err();
    assert_eq!(err.kind, ShimErrorKind::InvalidArgument);
    assert!(err.message.contains("not a unit quaternion"), "{err}");
}

#[test]
fn the_sensor_model_sets_hit_and_miss_updates_and_clamping() {
    let model = SensorModel {
        prob_hit: 0.9,
        prob_miss: 0.2,
        clamping_min: 0.12,
        clamping_max: 0.95,
        occupancy_threshold: 0.6,
    };
    let mut tree = OcTree::with_sensor_model(RESOLUTION, &model).unwrap();
    let back = tree.sensor_model().unwrap();
    for (a, b) in [
        (back.prob_hit, 0.9),
        (back.prob_miss, 0.2),
        (back.clamping_min, 0.12),
        (back.clamping_max, 0.95),
        (back.occupancy_threshold, 0.6),
    ] {
        assert!((a - b).abs() < 1e-6, "{back:?}");
    }
    tree.insert_point_cloud(&optical_wall(), &camera(), Insertion::default())
        .unwrap();
    let hit = probability(tree.occupancy([3.03, 1.01, 1.01]).unwrap());
    assert!((hit - 0.9).abs() < 1e-4, "{hit}");
    let miss = probability(tree.occupancy([2.0, 1.01, 1.01]).unwrap());
    assert!((miss - 0.2).abs() < 1e-4, "{miss}");
    // Three more scans: the end point stops at the upper clamp, the free voxel at the lower one.
    for _ in 0..3 {
        tree.insert_point_cloud(&optical_wall(), &camera(), Insertion::default())
            .unwrap();
    }
    let hit = probability(tree.occupancy([3.03, 1.01, 1.01]).unwrap());
    assert!((hit - 0.95).abs() < 1e-3, "{hit}");
    let miss = probability(tree.occupancy([2.0, 1.01, 1.01]).unwrap());
    assert!((miss - 0.12).abs() < 1e-3, "{miss}");

    let bad = [
        (
            SensorModel {
                prob_hit: 0.4,
                ..model
            },
            "prob_hit above",
        ),
        (
            SensorModel {
                prob_miss: 1.0,
                ..model
            },
            "prob_miss must lie strictly between 0 and 1",
        ),
        (
            SensorModel {
                clamping_max: 0.5,
                ..model
            },
            "clamping_min < occupancy_threshold < clamping_max",
        ),
        (
            SensorModel {
                occupancy_threshold: f64::NAN,
                ..model
            },
            "occupancy_threshold",
        ),
    ];
    for (m, expected) in bad {
        let err = tree.set_sensor_model(&m).unwrap_err();
        assert_eq!(err.kind, ShimErrorKind::InvalidArgument);
        assert!(err.message.contains(expected), "{err}");
    }
    assert_eq!(
        tree.sensor_model().unwrap(),
        back,
        "refused models change nothing"
    );
}

#[test]
fn discretized_insertion_gives_the_same_end_voxels() {
    // Four points per voxel: the discretized insertion casts one ray per voxel and ends in the same ones.
    let mut dense = Vec::new();
    for p in optical_wall().chunks(3) {
        for d in [
            [-0.01f32, -0.01],
            [0.01, -0.01],
            [-0.01, 0.01],
            [0.01, 0.01],
        ] {
            dense.extend([p[0] + d[0], p[1] + d[1], p[2]]);
        }
    }
    let centres = |tree: &OcTree| {
        let mut c: Vec<_> = tree
            .occupied_leaves(None)
            .unwrap()
            .iter()
            .map(|l| l.centre.map(|v| (v * 1000.0).round() as i64))
            .collect();
        c.sort_unstable();
        c
    };
    let mut plain = OcTree::new(RESOLUTION).unwrap();
    plain
        .insert_point_cloud(&dense, &camera(), Insertion::default())
        .unwrap();
    let mut discrete = OcTree::new(RESOLUTION).unwrap();
    let fast = Insertion {
        discretize: true,
        ..Insertion::default()
    };
    assert_eq!(
        discrete
            .insert_point_cloud(&dense, &camera(), fast)
            .unwrap(),
        4 * 441
    );
    assert_eq!(centres(&plain).len(), 441);
    assert_eq!(centres(&discrete), centres(&plain));
}

#[test]
fn a_laser_scan_marks_its_returns_and_skips_no_returns() {
    // A scanner at (0, 0, 0.3) facing +x; beams from -45° to +45° every 1°, hitting a wall at x = 2.
    let increment = 1f64.to_radians();
    let angle_min = -45f64.to_radians();
    let mut ranges: Vec<f32> = (0..91)
        .map(|i| (2.025 / (angle_min + i as f64 * increment).cos()) as f32)
        .collect();
    ranges[0] = f32::INFINITY; // no return
    ranges[1] = f32::NAN;
    ranges[2] = 0.01; // below range_min
    ranges[3] = 100.0; // beyond range_max
    let scan = LaserScan {
        angle_min,
        angle_increment: increment,
        range_min: 0.05,
        range_max: 10.0,
        ranges: &ranges,
    };
    let mut tree = OcTree::new(RESOLUTION).unwrap();
    let n = tree
        .insert_scan(&scan, &Pose::at([0.0, 0.0, 0.3]), Insertion::default())
        .unwrap();
    assert_eq!(n, 87);
    assert!(matches!(
        tree.occupancy([2.03, 0.01, 0.31]).unwrap(),
        Occupancy::Occupied { .. }
    ));
    assert!(matches!(
        tree.occupancy([1.0, 0.01, 0.31]).unwrap(),
        Occupancy::Free { .. }
    ));
    for l in tree.occupied_leaves(None).unwrap() {
        assert!(
            (l.centre[0] - 2.025).abs() < 1e-3 && (l.centre[2] - 0.325).abs() < 1e-3,
            "{l:?}"
        );
    }
    let bad = LaserScan {
        range_min: 5.0,
        range_max: 1.0,
        ..scan
    };
    let err = tree
        .insert_scan(&bad, &Pose::at([0.0; 3]), Insertion::default())
        .unwrap_err();
    assert!(err.message.contains("no valid geometry"), "{err}");
}

#[test]
fn pruning_merges_uniform_voxels_and_keeps_the_map() {
    // A solid 8 × 8 × 8-voxel block of hits, aligned with octomap's octants: prunes to one leaf.
    let r = RESOLUTION as f32;
    let mut block = Vec::new();
    for i in 0..8 {
        for j in 0..8 {
            for k in 0..8 {
                block.extend([
                    (i as f32 + 0.5) * r,
                    (j as f32 + 0.5) * r,
                    (k as f32 + 0.5) * r,
                ]);
            }
        }
    }
    let mut tree = OcTree::new(RESOLUTION).unwrap();
    // Each point inserted from its own position (a ray of length 0 marks only its end voxel), lazily: octomap
    // does not prune as it goes.
    let lazy = Insertion {
        lazy: true,
        ..Insertion::default()
    };
    let mut inserted = 0;
    for p in block.chunks(3) {
        let origin = [p[0] as f64, p[1] as f64, p[2] as f64];
        inserted += tree
            .insert_point_cloud(&[0.0, 0.0, 0.0], &Pose::at(origin), lazy)
            .unwrap();
    }
    assert_eq!(inserted, 512);
    let before = tree.stats().unwrap();
    assert_eq!(tree.occupied_leaves(None).unwrap().len(), 512);
    tree.prune().unwrap();
    let after = tree.stats().unwrap();
    println!("pruning: {before:?} -> {after:?}");
    let leaves = tree.occupied_leaves(None).unwrap();
    assert_eq!(leaves.len(), 1, "{leaves:?}");
    assert!((leaves[0].size - 8.0 * RESOLUTION).abs() < 1e-9);
    assert!(after.num_nodes < before.num_nodes && after.memory_usage < before.memory_usage);
    assert!(matches!(
        tree.occupancy([0.21, 0.11, 0.31]).unwrap(),
        Occupancy::Occupied { .. }
    ));
}

#[test]
fn bounding_box_queries_return_the_leaves_inside() {
    let mut tree = OcTree::new(RESOLUTION).unwrap();
    tree.insert_point_cloud(&optical_wall(), &camera(), Insertion::default())
        .unwrap();
    let upper_left = BoundingBox {
        min: [2.9, 1.0, 1.0],
        max: [3.1, 2.0, 2.0],
    };
    let leaves = tree.occupied_leaves(Some(&upper_left)).unwrap();
    assert_eq!(
        leaves.len(),
        10 * 10,
        "the part of the wall with y, z above 1"
    );
    assert!(leaves
        .iter()
        .all(|l| l.centre[1] > 1.0 && l.centre[2] > 1.0));
    let empty = BoundingBox {
        min: [0.0, 0.0, 0.0],
        max: [2.5, 2.5, 2.5],
    };
    assert!(tree.occupied_leaves(Some(&empty)).unwrap().is_empty());
    let reversed = BoundingBox {
        min: [1.0, 0.0, 0.0],
        max: [0.0, 1.0, 1.0],
    };
    let err = tree.occupied_leaves(Some(&reversed)).unwrap_err();
    assert!(err.message.contains("is not below max"), "{err}");
    let outside = BoundingBox {
        min: [0.0; 3],
        max: [1e5, 1.0, 1.0],
    };
    let err = tree.occupied_leaves(Some(&outside)).unwrap_err();
    assert!(err.message.contains("outside the octree's range"), "{err}");
}

#[test]
fn projection_of_a_height_band_onto_a_grid() {
    let mut tree = OcTree::new(RESOLUTION).unwrap();
    tree.insert_point_cloud(&optical_wall(), &camera(), Insertion::default())
        .unwrap();
    // A 4 m × 3 m grid at 5 cm from (0, -0.5): the wall is the column x = 3.025, y from 0.5 to 1.5.
    let grid = GridGeometry {
        origin: [0.0, -0.5],
        resolution: 0.05,
        width: 80,
        height: 60,
    };
    let band = HeightBand {
        z_min: 0.8,
        z_max: 1.2,
    };
    let cells = tree.project(&grid, band).unwrap();
    assert_eq!(cells.len(), 80 * 60);
    let at = |x: f64, y: f64| {
        let (i, j) = (((x - 0.0) / 0.05) as usize, ((y + 0.5) / 0.05) as usize);
        cells[j * 80 + i]
    };
    assert_eq!(at(3.03, 1.01), 100);
    assert_eq!(at(3.03, 0.53), 100);
    assert_eq!(at(2.0, 1.01), 0, "between camera and wall");
    assert_eq!(at(3.5, 1.01), -1, "behind the wall");
    assert_eq!(at(0.5, 1.01), -1, "behind the camera");
    let occupied = cells.iter().filter(|&&c| c == 100).count();
    assert_eq!(occupied, 21, "one cell per wall column");
    // A band above the wall sees nothing occupied.
    let high = tree
        .project(
            &grid,
            HeightBand {
                z_min: 1.6,
                z_max: 2.0,
            },
        )
        .unwrap();
    assert!(high.iter().all(|&c| c != 100));
    // A coarser grid (10 cm) takes the 5 cm voxels into the cells containing them.
    let coarse = GridGeometry {
        resolution: 0.1,
        width: 40,
        height: 30,
        ..grid
    };
    let cells = tree.project(&coarse, band).unwrap();
    assert_eq!(cells[(15 * 40) + 30], 100, "x 3.0-3.1, y 1.0-1.1");
    assert_eq!(cells.iter().filter(|&&c| c == 100).count(), 11);

    // A floor just below the band, seen from above, stays out of it also on the coarse grid (whose 10 cm
    // nodes reach from the floor's voxels up to the band's bottom).
    let mut floor = OcTree::new(RESOLUTION).unwrap();
    let mut xyz = Vec::new();
    for i in 0..20 {
        for j in 0..20 {
            xyz.extend([0.525 + 0.05 * i as f32, 0.525 + 0.05 * j as f32, -0.98]);
        }
    }
    floor
        .insert_point_cloud(&xyz, &Pose::at([1.0, 1.0, 1.0]), Insertion::default())
        .unwrap();
    let below = HeightBand {
        z_min: 0.1,
        z_max: 2.0,
    };
    assert_eq!(
        floor.occupied_leaves(None).unwrap().len(),
        400,
        "the floor is in the tree"
    );
    for g in [grid, coarse] {
        let cells = floor.project(&g, below).unwrap();
        assert!(
            !cells.contains(&100),
            "no floor cell in the band at {} m",
            g.resolution
        );
        assert!(cells.contains(&0), "the rays above the floor are free");
    }

    let err = tree
        .project(
            &grid,
            HeightBand {
                z_min: 1.0,
                z_max: 0.5,
            },
        )
        .unwrap_err();
    assert!(err.message.contains("is not below z_max"), "{err}");
    let err = tree
        .project(&GridGeometry { width: 0, ..grid }, band)
        .unwrap_err();
    assert!(err.message.contains("no cells"), "{err}");
    // An empty tree projects to unknown everywhere.
    let empty = OcTree::new(RESOLUTION).unwrap();
    assert!(empty.project(&grid, band).unwrap().iter().all(|&c| c == -1));
}

#[test]
fn ot_files_keep_the_probabilities_and_bad_ones_are_refused() {
    let mut tree = OcTree::new(RESOLUTION).unwrap();
    tree.insert_point_cloud(&optical_wall(), &camera(), Insertion::default())
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let ot = dir.path().join("wall.ot");
    let bt = dir.path().join("wall.bt");
    tree.write(&ot, FileFormat::of_path(&ot).unwrap()).unwrap();
    tree.write(&bt, FileFormat::of_path(&bt).unwrap()).unwrap();
    let full = OcTree::read(&ot, FileFormat::Full).unwrap();
    let binary = OcTree::read(&bt, FileFormat::Binary).unwrap();
    let p = |t: &OcTree, x: f64| probability(t.occupancy([x, 1.01, 1.01]).unwrap());
    // .ot keeps the probabilities of one scan (0.7 hit, 0.4 miss); .bt only the classes (clamped values).
    assert!((p(&full, 3.03) - 0.7).abs() < 1e-6);
    assert!((p(&full, 2.0) - 0.4).abs() < 1e-6);
    assert!(p(&binary, 3.03) > 0.9 && p(&binary, 2.0) < 0.2);
    assert_eq!(
        full.stats().unwrap().num_nodes,
        tree.stats().unwrap().num_nodes
    );
    assert_eq!(full.occupied_leaves(None).unwrap().len(), 441);

    let empty = dir.path().join("empty.ot");
    OcTree::new(0.1)
        .unwrap()
        .write(&empty, FileFormat::Full)
        .unwrap();
    assert_eq!(
        OcTree::read(&empty, FileFormat::Full)
            .unwrap()
            .stats()
            .unwrap()
            .num_nodes,
        0
    );

    let bytes = std::fs::read(&ot).unwrap();
    let data = bytes.windows(5).position(|w| w == b"data\n").unwrap() + 5;
    let mut nan = bytes.clone();
    nan[data..data + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "truncated.ot",
            bytes[..data + (bytes.len() - data) / 2].to_vec(),
            "truncated",
        ),
        ("nan.ot", nan, "non-finite value"),
        (
            "binary.ot",
            std::fs::read(&bt).unwrap(),
            "is not an OctoMap full (.ot) tree",
        ),
    ];
    for (name, content, expected) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, content).unwrap();
        let err = OcTree::read(&path, FileFormat::Full).unwrap_err();
        assert_eq!(err.kind, ShimErrorKind::Format, "{name}: {err}");
        assert!(
            err.message.contains(expected) && err.message.contains(name),
            "{name}: {err}"
        );
    }
    let err = OcTree::read(&ot, FileFormat::Binary).unwrap_err();
    assert!(
        err.message.contains("is not an OctoMap binary (.bt) tree"),
        "{err}"
    );
    let err = FileFormat::of_path(std::path::Path::new("map.pgm")).unwrap_err();
    assert!(err.message.contains("map.pgm"), "{err}");
}
