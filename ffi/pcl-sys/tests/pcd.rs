//! PCD reading/writing and PCL filters on PCL's own test clouds (see `common` for where they come from).

mod common;

use common::{bundled_milk, scene, shared_pcl};
use pcl_sys::{Axis, PcdFormat, PointCloud, ShimErrorKind};
use std::collections::HashSet;
use std::path::PathBuf;

const MILK_POINTS: usize = 13_704;

/// Bit-for-bit equality (NaN equals NaN), layout included.
fn assert_identical(a: &PointCloud, b: &PointCloud) {
    assert_eq!((a.width(), a.height()), (b.width(), b.height()));
    assert_eq!(a.xyz().len(), b.xyz().len());
    let differing = a
        .xyz()
        .iter()
        .zip(b.xyz())
        .filter(|(x, y)| x.to_bits() != y.to_bits())
        .count();
    assert_eq!(differing, 0, "{differing} coordinates differ");
    assert_eq!(a.rgb(), b.rgb());
}

#[test]
fn bundled_milk_has_its_13704_points_and_bounding_box() {
    let milk = bundled_milk();
    assert_eq!(milk.len(), MILK_POINTS);
    assert_eq!((milk.width(), milk.height()), (MILK_POINTS as u32, 1));
    assert!(!milk.is_organized());
    assert!(milk.rgb().is_none());
    assert_eq!(milk.finite_len(), MILK_POINTS);
    let bbox = milk.bounding_box().unwrap();
    let expected_min = [-0.1400829, -0.26378, 0.714];
    let expected_max = [0.01380667, -0.01172857, 0.891];
    for k in 0..3 {
        assert!(
            (bbox.min[k] - expected_min[k]).abs() < 1e-6,
            "min {:?}",
            bbox.min
        );
        assert!(
            (bbox.max[k] - expected_max[k]).abs() < 1e-6,
            "max {:?}",
            bbox.max
        );
    }
}

#[test]
fn shared_milk_copies_agree_with_the_bundled_one() {
    let (Some(plain), Some(colour)) = (
        shared_pcl("shared_milk_copies_agree_with_the_bundled_one", "milk.pcd"),
        shared_pcl(
            "shared_milk_copies_agree_with_the_bundled_one",
            "milk_color.pcd",
        ),
    ) else {
        return;
    };
    let bundled = bundled_milk();
    assert_identical(&PointCloud::read_pcd(plain).unwrap(), &bundled);
    let colour = PointCloud::read_pcd(colour).unwrap();
    assert_eq!(colour.xyz(), bundled.xyz());
    let rgb = colour.rgb().expect("milk_color.pcd has rgba");
    assert_eq!(rgb.len(), 3 * MILK_POINTS);
    assert!(
        rgb.iter().any(|&c| c != rgb[0]),
        "colours are not all equal"
    );
}

#[test]
fn scene_is_organised_640_by_480_with_colour_and_nans() {
    let Some(scene) = scene("scene_is_organised_640_by_480_with_colour_and_nans") else {
        return;
    };
    assert_eq!(
        (scene.width(), scene.height(), scene.len()),
        (640, 480, 307_200)
    );
    assert!(scene.is_organized());
    assert_eq!(scene.rgb().map(<[u8]>::len), Some(3 * 307_200));
    let finite = scene.finite_len();
    assert_eq!(finite, 241_407);
    let bbox = scene.bounding_box().unwrap();
    assert!(
        bbox.min[2] > 0.5 && bbox.max[2] < 2.1,
        "depth range {:?}..{:?}",
        bbox.min,
        bbox.max
    );

    let dense = scene.remove_nans().unwrap();
    assert_eq!(
        dense.len(),
        finite,
        "PCL removed {} NaN points",
        scene.len() - dense.len()
    );
    assert_eq!((dense.width(), dense.height()), (finite as u32, 1));
    assert_eq!(dense.finite_len(), dense.len());
    assert_eq!(dense.rgb().map(<[u8]>::len), Some(3 * finite));
    // Order is kept: the first finite point of the scene comes first.
    let first = scene
        .points()
        .find(|p| p.iter().all(|v| v.is_finite()))
        .unwrap();
    assert_eq!(dense.points().next().unwrap(), first);
}

#[test]
fn voxel_grid_leaves_one_point_per_occupied_voxel() {
    let milk = bundled_milk();
    let bbox = milk.bounding_box().unwrap();
    let mut previous = milk.len();
    for leaf in [0.005_f32, 0.01, 0.02] {
        let filtered = milk.voxel_grid([leaf; 3]).unwrap();
        println!(
            "voxel {leaf} m: {} -> {} points",
            milk.len(),
            filtered.len()
        );
        assert!(
            filtered.len() > 10 && filtered.len() < previous,
            "{leaf}: {} points",
            filtered.len()
        );
        previous = filtered.len();
        // The occupied voxels of the input are exactly the voxels of the output centroids.
        // PCL's voxel index: floor(coordinate * (1 / leaf)) in f32.
        let cell = |p: [f32; 3]| p.map(|v| (v * (1.0 / leaf)).floor() as i64);
        let occupied: HashSet<_> = milk.points().map(cell).collect();
        assert_eq!(
            filtered.len(),
            occupied.len(),
            "one centroid per occupied voxel"
        );
        // A centroid lies in its voxel (up to rounding at the voxel's faces).
        let nudged = |p: [f32; 3], d: f32| p.map(|v| ((v + d) * (1.0 / leaf)).floor() as i64);
        for p in filtered.points() {
            let near = [-1e-5, 0.0, 1e-5]
                .iter()
                .map(|&d| nudged(p, d))
                .any(|c| occupied.contains(&c));
            assert!(near, "centroid {p:?} is in no occupied voxel");
        }
        for p in filtered.points() {
            let inside = (0..3).all(|k| p[k] >= bbox.min[k] && p[k] <= bbox.max[k]);
            assert!(inside, "centroid {p:?} outside the input's bounding box");
        }
    }
}

#[test]
fn voxel_grid_on_the_scene_skips_nans_and_keeps_colour() {
    let Some(scene) = scene("voxel_grid_on_the_scene_skips_nans_and_keeps_colour") else {
        return;
    };
    let filtered = scene.voxel_grid([0.01; 3]).unwrap();
    println!(
        "scene voxel 1 cm: {} -> {} points",
        scene.len(),
        filtered.len()
    );
    assert!(filtered.len() > 1000 && filtered.len() < scene.finite_len());
    assert_eq!(filtered.finite_len(), filtered.len());
    assert_eq!(filtered.rgb().map(<[u8]>::len), Some(3 * filtered.len()));
}

#[test]
fn pass_through_keeps_exactly_the_points_in_range() {
    let Some(scene) = scene("pass_through_keeps_exactly_the_points_in_range") else {
        return;
    };
    for (axis, k, min, max) in [
        (Axis::Z, 2, 0.0_f32, 1.0_f32),
        (Axis::X, 0, -0.2, 0.3),
        (Axis::Y, 1, -0.5, -0.1),
    ] {
        let kept = scene.pass_through(axis, min, max).unwrap();
        let expected = scene
            .points()
            .filter(|p| p.iter().all(|v| v.is_finite()) && p[k] >= min && p[k] <= max);
        let expected: Vec<[f32; 3]> = expected.collect();
        println!(
            "pass-through {axis:?} in [{min}, {max}]: {} of {} points",
            kept.len(),
            scene.len()
        );
        assert!(!expected.is_empty() && expected.len() < scene.finite_len());
        assert_eq!(
            scene.pass_through(axis, 10.0, 11.0).unwrap().rgb(),
            Some(&[][..]),
            "colour kept when empty"
        );
        assert_eq!(kept.points().collect::<Vec<_>>(), expected);
        assert_eq!(kept.rgb().map(<[u8]>::len), Some(3 * kept.len()));
    }
}

#[test]
fn every_pcd_encoding_reads_back_identical() {
    let dir = tempfile::tempdir().unwrap();
    let mut clouds = vec![("milk", bundled_milk())];
    clouds.extend(scene("every_pcd_encoding_reads_back_identical").map(|s| ("scene", s)));
    for (name, cloud) in &clouds {
        for format in [
            PcdFormat::Ascii,
            PcdFormat::Binary,
            PcdFormat::BinaryCompressed,
        ] {
            let path = dir.path().join(format!("{name}_{format:?}.pcd"));
            cloud.write_pcd(&path, format).unwrap();
            let back = PointCloud::read_pcd(&path).unwrap();
            println!(
                "{name} {format:?}: {} bytes",
                std::fs::metadata(&path).unwrap().len()
            );
            assert_identical(&back, cloud);
        }
    }
}

#[test]
fn bad_files_give_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.pcd");
    let err = PointCloud::read_pcd(&missing).unwrap_err();
    assert_eq!(err.kind, ShimErrorKind::Io);
    assert!(
        err.message.contains("missing.pcd") && err.message.contains("No such file"),
        "{err}"
    );

    let err = PointCloud::read_pcd(dir.path()).unwrap_err();
    assert!(err.message.contains("directory"), "{err}");

    let write = |name: &str, bytes: &[u8]| {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        path
    };
    let cases: Vec<(PathBuf, &str)> = vec![
        (write("empty.pcd", b""), "empty"),
        (write("garbage.pcd", b"hello\nthis is not a point cloud\n"), "no FIELDS"),
        (
            write(
                "mismatch.pcd",
                b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
            ),
            "SIZE",
        ),
        (
            write(
                "noxyz.pcd",
                b"VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n",
            ),
            "no 'x' field (fields: a b c)",
        ),
        (
            write(
                "short_ascii.pcd",
                b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n",
            ),
            "Number of points read (1) is different than expected (3)",
        ),
        (
            write(
                "huge_header.pcd",
                b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2000000000\nHEIGHT 1\nPOINTS 2000000000\nDATA ascii\n1 2 3\n",
            ),
            "declares 2.4e+10 bytes of point data",
        ),
    ];
    let milk = bundled_milk();
    let mut truncated = Vec::new();
    for format in [PcdFormat::Binary, PcdFormat::BinaryCompressed] {
        let path = dir.path().join(format!("whole_{format:?}.pcd"));
        milk.write_pcd(&path, format).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        truncated.push((
            write(
                &format!("truncated_{format:?}.pcd"),
                &bytes[..bytes.len() / 2],
            ),
            "smaller than expected",
        ));
    }
    for (path, expected) in cases.into_iter().chain(truncated) {
        let err = PointCloud::read_pcd(&path).unwrap_err();
        println!("{}: {err}", path.file_name().unwrap().to_string_lossy());
        assert_eq!(err.kind, ShimErrorKind::Format, "{err}");
        assert!(
            err.message.contains(expected),
            "{err} should mention {expected:?}"
        );
        assert!(
            err.message
                .contains(&*path.file_name().unwrap().to_string_lossy()),
            "{err} names the file"
        );
    }
}

#[test]
fn bad_arguments_give_clear_errors() {
    let milk = bundled_milk();
    for leaf in [0.0, -0.01, f32::NAN, f32::INFINITY] {
        let err = milk.voxel_grid([0.01, leaf, 0.01]).unwrap_err();
        assert_eq!(err.kind, ShimErrorKind::InvalidArgument, "{err}");
        assert!(err.message.contains("leaf size"), "{err}");
    }
    let err = milk.voxel_grid([1e-7; 3]).unwrap_err();
    assert!(err.message.contains("2^31"), "{err}");
    let err = milk.pass_through(Axis::Z, 1.0, 0.5).unwrap_err();
    assert!(err.message.contains("min <= max"), "{err}");
    let err = milk.pass_through(Axis::Z, f32::NAN, 0.5).unwrap_err();
    assert_eq!(err.kind, ShimErrorKind::InvalidArgument);

    assert!(PointCloud::from_xyz(vec![1.0; 4])
        .unwrap_err()
        .message
        .contains("multiple of 3"));
    assert!(PointCloud::new(vec![0.0; 9], None, 2, 2).is_err());
    assert!(PointCloud::new(vec![0.0; 12], Some(vec![0; 3]), 2, 2).is_err());
    let empty = PointCloud::from_xyz(Vec::new()).unwrap();
    assert!(empty.voxel_grid([0.01; 3]).unwrap().is_empty());
    assert!(empty.remove_nans().unwrap().is_empty());
    let err = empty
        .write_pcd(
            tempfile::tempdir().unwrap().path().join("e.pcd"),
            PcdFormat::Binary,
        )
        .unwrap_err();
    assert!(err.message.contains("empty"), "{err}");
    let err = milk
        .write_pcd("/nonexistent-dir/milk.pcd", PcdFormat::Binary)
        .unwrap_err();
    assert_eq!(err.kind, ShimErrorKind::Io);
    assert!(err.message.contains("/nonexistent-dir/milk.pcd"), "{err}");
}

#[test]
fn all_nan_cloud_filters_to_empty() {
    let nan = PointCloud::new(vec![f32::NAN; 12], None, 2, 2).unwrap();
    assert!(nan.voxel_grid([0.01; 3]).unwrap().is_empty());
    assert!(nan.remove_nans().unwrap().is_empty());
    assert!(nan.pass_through(Axis::X, -1.0, 1.0).unwrap().is_empty());
    assert!(nan.bounding_box().is_none());
}

#[test]
fn write_failures_and_pcl_exceptions_become_errors() {
    let milk = bundled_milk();
    let err = milk
        .write_pcd("/nonexistent-dir/milk.pcd", PcdFormat::Binary)
        .unwrap_err();
    assert_eq!(err.kind, ShimErrorKind::Io);
    assert!(err.message.contains("/nonexistent-dir/milk.pcd"), "{err}");
    // /dev/full accepts open() but no data: PCL's binary writers throw pcl::IOException, which the shim catches.
    for format in [PcdFormat::Binary, PcdFormat::BinaryCompressed] {
        let err = milk.write_pcd("/dev/full", format).unwrap_err();
        println!("{format:?} to /dev/full: {err}");
        assert_eq!(err.kind, ShimErrorKind::Library);
        let expected = "cannot write '/dev/full': PCL exception: [pcl::PCDWriter";
        assert!(err.message.starts_with(expected), "{err}");
    }
    let err = PointCloud::read_pcd("/dev/zero").unwrap_err();
    assert!(err.message.contains("not a regular file"), "{err}");
}
