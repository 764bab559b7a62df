//! Ray casting, queries, leaf iteration and .bt files of the octomap shim (the mapping calls: tests/mapping.rs).

use octomap_sys::{FileFormat, Insertion, OcTree, Occupancy, Pose, ShimErrorKind};

const RESOLUTION: f64 = 0.05;
/// A 21 × 21 wall of points at x ≈ 2.0 m, one per voxel (points at voxel centres), seen from the origin.
fn wall() -> Vec<f32> {
    let r = RESOLUTION as f32;
    let mut xyz = Vec::new();
    for j in -10..=10 {
        for k in -10..=10 {
            xyz.extend([40.5 * r, (j as f32 + 0.5) * r, (k as f32 + 0.5) * r]);
        }
    }
    xyz
}

fn scanned_tree() -> OcTree {
    let mut tree = OcTree::new(RESOLUTION).unwrap();
    let mut xyz = wall();
    xyz.extend([f32::NAN, 0.0, 1.0]); // a missing return is skipped
    assert_eq!(
        tree.insert_point_cloud(&xyz, &Pose::at([0.0; 3]), Insertion::default())
            .unwrap(),
        441
    );
    tree
}

fn probability(occupancy: Occupancy) -> f64 {
    match occupancy {
        Occupancy::Free { probability } | Occupancy::Occupied { probability } => probability,
        Occupancy::Unknown => panic!("unknown voxel"),
    }
}

#[test]
fn ray_casting_marks_free_space_and_occupied_end_points() {
    let mut tree = scanned_tree();
    // Along the central rays, in front of the wall: free.
    for x in [0.3, 1.0, 1.9] {
        let occupancy = tree.occupancy([x, 0.01, 0.01]).unwrap();
        assert!(
            matches!(occupancy, Occupancy::Free { .. }),
            "{x}: {occupancy:?}"
        );
        assert!(probability(occupancy) < 0.5);
    }
    // The end points: occupied with octomap's default hit probability 0.7 after one scan.
    let hit = tree.occupancy([2.03, 0.01, 0.01]).unwrap();
    assert!(matches!(hit, Occupancy::Occupied { .. }), "{hit:?}");
    assert!((probability(hit) - 0.7).abs() < 1e-6, "{hit:?}");
    // Behind the wall and off to the side: never observed.
    assert_eq!(tree.occupancy([3.0, 0.0, 0.0]).unwrap(), Occupancy::Unknown);
    assert_eq!(tree.occupancy([1.0, 2.0, 0.0]).unwrap(), Occupancy::Unknown);

    let leaves = tree.occupied_leaves(None).unwrap();
    assert_eq!(leaves.len(), 441, "one occupied leaf per wall point");
    for leaf in &leaves {
        assert!((leaf.size - RESOLUTION).abs() < 1e-9);
        assert!((leaf.centre[0] - 2.025).abs() < 1e-6, "{leaf:?}");
        assert!(
            leaf.centre[1].abs() < 0.55 && leaf.centre[2].abs() < 0.55,
            "{leaf:?}"
        );
    }

    // A second identical scan makes the end points more certain.
    let before = tree.stats().unwrap();
    tree.insert_point_cloud(&wall(), &Pose::at([0.0; 3]), Insertion::default())
        .unwrap();
    let twice = probability(tree.occupancy([2.03, 0.01, 0.01]).unwrap());
    assert!(twice > 0.8 && twice < 0.9, "{twice}");
    let stats = tree.stats().unwrap();
    println!("after two scans: {stats:?}");
    assert_eq!(stats.resolution, RESOLUTION);
    assert_eq!(stats.depth, 16);
    assert!(stats.num_leaf_nodes > 441 && stats.num_nodes > stats.num_leaf_nodes);
    assert_eq!(
        stats.num_leaf_nodes, before.num_leaf_nodes,
        "the same scan adds no voxels"
    );
    assert!(stats.memory_usage > 0);
}

#[test]
fn max_range_cuts_rays_without_end_points() {
    let mut tree = OcTree::new(RESOLUTION).unwrap();
    let cut = Insertion {
        max_range: Some(1.0),
        ..Insertion::default()
    };
    tree.insert_point_cloud(&wall(), &Pose::at([0.0; 3]), cut)
        .unwrap();
    assert!(tree.occupied_leaves(None).unwrap().is_empty());
    assert!(matches!(
        tree.occupancy([0.5, 0.01, 0.01]).unwrap(),
        Occupancy::Free { .. }
    ));
    assert_eq!(
        tree.occupancy([1.5, 0.01, 0.01]).unwrap(),
        Occupancy::Unknown
    );
}

#[test]
fn bt_round_trip_preserves_occupied_leaves() {
    let tree = scanned_tree();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("wall.bt");
    tree.write(&path, FileFormat::Binary).unwrap();
    let back = OcTree::read(&path, FileFormat::Binary).unwrap();
    println!(
        "wall.bt: {} bytes, {:?}",
        std::fs::metadata(&path).unwrap().len(),
        back.stats().unwrap()
    );
    let key = |l: &octomap_sys::Leaf| (l.centre.map(f64::to_bits), l.size.to_bits());
    let mut original: Vec<_> = tree
        .occupied_leaves(None)
        .unwrap()
        .iter()
        .map(key)
        .collect();
    let mut restored: Vec<_> = back
        .occupied_leaves(None)
        .unwrap()
        .iter()
        .map(key)
        .collect();
    original.sort_unstable();
    restored.sort_unstable();
    assert_eq!(original.len(), 441);
    assert_eq!(restored, original);
    let (a, b) = (tree.stats().unwrap(), back.stats().unwrap());
    assert_eq!(
        (a.resolution, a.num_nodes, a.num_leaf_nodes),
        (b.resolution, b.num_nodes, b.num_leaf_nodes)
    );
    // Free space survives as free (the file stores the maximum-likelihood map).
    assert!(matches!(
        back.occupancy([1.0, 0.01, 0.01]).unwrap(),
        Occupancy::Free { .. }
    ));
    assert_eq!(back.occupancy([3.0, 0.0, 0.0]).unwrap(), Occupancy::Unknown);

    let empty_path = dir.path().join("empty.bt");
    OcTree::new(0.1)
        .unwrap()
        .write(&empty_path, FileFormat::Binary)
        .unwrap();
    let empty = OcTree::read(&empty_path, FileFormat::Binary).unwrap();
    assert_eq!(empty.stats().unwrap().num_nodes, 0);
    assert_eq!(empty.stats().unwrap().resolution, 0.1);
}

#[test]
fn bad_bt_files_give_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let missing = OcTree::read(dir.path().join("missing.bt"), FileFormat::Binary).unwrap_err();
    assert_eq!(missing.kind, ShimErrorKind::Io);
    assert!(
        missing.message.contains("missing.bt") && missing.message.contains("No such file"),
        "{missing}"
    );
    assert_eq!(
        OcTree::read(dir.path(), FileFormat::Binary)
            .unwrap_err()
            .kind,
        ShimErrorKind::Io
    );

    let good = dir.path().join("good.bt");
    scanned_tree().write(&good, FileFormat::Binary).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let text_end = bytes.windows(5).position(|w| w == b"data\n").unwrap() + 5;
    let header = String::from_utf8(bytes[..text_end].to_vec()).unwrap();
    let body = &bytes[text_end..];
    let with_header = |h: String| [h.into_bytes(), body.to_vec()].concat();
    let size_line = header
        .lines()
        .find(|l| l.starts_with("size "))
        .unwrap()
        .to_string();
    let nodes: u64 = size_line[5..].parse().unwrap();
    let size_mismatch = format!("declares {} nodes, the data holds {nodes}", nodes + 7);
    let deep = [
        header.replace(&size_line, "size 100").into_bytes(),
        vec![0xff; 64],
    ]
    .concat();

    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty.bt", Vec::new(), "first line"),
        (
            "garbage.bt",
            b"not an octree\nat all\n".to_vec(),
            "first line",
        ),
        (
            "truncated.bt",
            bytes[..text_end + body.len() / 2].to_vec(),
            "truncated",
        ),
        (
            "no_data.bt",
            header.replace("data\n", "").into_bytes(),
            "no 'data' line",
        ),
        (
            "wrong_size.bt",
            with_header(header.replace(&size_line, &format!("size {}", nodes + 7))),
            &size_mismatch,
        ),
        (
            "wrong_type.bt",
            with_header(header.replace("id OcTree", "id ColorOcTree")),
            "type 'ColorOcTree'",
        ),
        (
            "zero_res.bt",
            with_header(header.replace("res 0.05", "res 0")),
            "resolution must be positive",
        ),
        ("deep.bt", deep, "deeper than"),
    ];
    for (name, content, expected) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, content).unwrap();
        let err = OcTree::read(&path, FileFormat::Binary).unwrap_err();
        println!("{name}: {err}");
        assert_eq!(err.kind, ShimErrorKind::Format, "{name}: {err}");
        assert!(
            err.message.contains(expected),
            "{name}: {err} should mention {expected:?}"
        );
        assert!(err.message.contains(name), "{err} names the file");
    }
    let err = scanned_tree()
        .write("/nonexistent-dir/x.bt", FileFormat::Binary)
        .unwrap_err();
    assert_eq!(err.kind, ShimErrorKind::Io);
    assert!(err.message.contains("/nonexistent-dir/x.bt"), "{err}");
    let err = scanned_tree()
        .write("/dev/full", FileFormat::Binary)
        .unwrap_err();
    assert!(err.message.starts_with("cannot write '/dev/full'"), "{err}");
    let err = OcTree::read("/dev/zero", FileFormat::Binary).unwrap_err();
    assert!(err.message.contains("not a regular file"), "{err}");
}

#[test]
fn bad_arguments_give_clear_errors() {
    for resolution in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(
            OcTree::new(resolution).unwrap_err().kind,
            ShimErrorKind::InvalidArgument
        );
    }
    let mut tree = scanned_tree();
    let leaves = tree.stats().unwrap().num_leaf_nodes;
    let err = tree.occupancy([1e6, 0.0, 0.0]).unwrap_err();
    assert_eq!(err.kind, ShimErrorKind::InvalidArgument);
    assert!(err.message.contains("outside the octree's range"), "{err}");
    let err = tree
        .insert_point_cloud(
            &[1.0, 0.0, 0.0, 5000.0, 0.0, 0.0],
            &Pose::at([0.0; 3]),
            Insertion::default(),
        )
        .unwrap_err();
    assert!(err.message.contains("point 1"), "{err}");
    let err = tree
        .insert_point_cloud(
            &[1.0, 0.0, 0.0],
            &Pose::at([f64::NAN, 0.0, 0.0]),
            Insertion::default(),
        )
        .unwrap_err();
    assert!(err.message.contains("sensor origin"), "{err}");
    assert!(tree
        .insert_point_cloud(&[1.0; 4], &Pose::at([0.0; 3]), Insertion::default())
        .unwrap_err()
        .message
        .contains("multiple of 3"));
    assert_eq!(
        tree.stats().unwrap().num_leaf_nodes,
        leaves,
        "failed inserts leave the tree unchanged"
    );
}
