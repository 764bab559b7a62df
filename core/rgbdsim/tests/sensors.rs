//! The simulated sensors against geometry worked out by hand: depth and range of known surfaces, occlusion,
//! the cloud on the surfaces, seeded noise, the kitchen world, and bad input named in the error.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Vector3};
use rgbdsim::cloud::{xyzrgb_bytes, POINT_STEP};
use rgbdsim::{
    LaserConfig, Mount, NoiseModel, Placement, Rig, Scene, Shape, Solid, World, NO_SOLID,
};

fn maps() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps")
}

fn kitchen() -> World {
    World::load(&maps().join("kitchen.world.yaml")).expect("the kitchen world loads")
}

fn cuboid(name: &str, centre: [f64; 3], half: [f64; 3], colour: [u8; 3]) -> Solid {
    Solid {
        name: name.into(),
        shape: Shape::Cuboid {
            half: Vector3::from(half),
        },
        pose: Isometry3::translation(centre[0], centre[1], centre[2]),
        colour,
        texture: None,
    }
}

/// A rig whose camera sits 1.2 m above the base's centre looking straight ahead (map +x for yaw 0).
fn level_rig(noise: NoiseModel) -> Rig {
    Rig {
        mount: Mount {
            camera_xyz: [0.0, 0.0, 1.2],
            camera_pitch: 0.0,
            laser_xyz: [0.0, 0.0, 0.3],
        },
        noise,
        seed: 11,
        ..Rig::default()
    }
}

fn at(frame: &rgbdsim::Frame, u: usize, v: usize) -> (f32, u32) {
    let i = v * frame.intrinsics.width + u;
    (frame.depth[i], frame.labels[i])
}

#[test]
fn a_box_at_a_known_distance_gives_that_depth_within_the_noise() {
    let scene = Scene {
        solids: vec![cuboid(
            "box",
            [2.1, 0.0, 1.2],
            [0.1, 0.6, 0.6],
            [200, 50, 50],
        )],
    };
    let exact = level_rig(NoiseModel::exact()).capture(&scene, (0.0, 0.0, 0.0), 0);
    let (d, label) = at(&exact, 320, 240);
    assert_eq!(label, 0);
    assert!((d - 2.0).abs() < 1e-5, "exact depth {d}");

    let rig = level_rig(NoiseModel::default());
    let frame = rig.capture(&scene, (0.0, 0.0, 0.0), 0);
    let sigma = rig.noise.depth_sigma(2.0) as f32;
    let (d, _) = at(&frame, 320, 240);
    assert!(
        (d - 2.0).abs() < 4.0 * sigma,
        "noisy depth {d}, sigma {sigma}"
    );
    let patch: Vec<f32> = (230..251)
        .flat_map(|v| (310..331).map(move |u| (u, v)))
        .map(|(u, v)| at(&frame, u, v).0)
        .collect();
    let mean = patch.iter().sum::<f32>() / patch.len() as f32;
    let sd = (patch.iter().map(|z| (z - mean).powi(2)).sum::<f32>() / patch.len() as f32).sqrt();
    assert!((mean - 2.0).abs() < 0.002, "mean {mean}");
    assert!(
        (sd / sigma - 1.0).abs() < 0.2,
        "noise sd {sd} vs the model's {sigma}"
    );
}

#[test]
fn the_nearer_object_wins_and_the_farther_one_shows_beside_it() {
    let scene = Scene {
        solids: vec![
            cuboid("far", [3.05, 0.0, 1.2], [0.05, 1.0, 1.0], [0, 0, 200]),
            cuboid("near", [1.55, 0.0, 1.2], [0.05, 0.1, 0.1], [200, 0, 0]),
        ],
    };
    let frame = level_rig(NoiseModel::exact()).capture(&scene, (0.0, 0.0, 0.0), 0);
    let (d, label) = at(&frame, 320, 240);
    assert_eq!((label, (d - 1.5).abs() < 1e-5), (1, true), "centre: {d}");
    // 0.3 m left of the axis at 3 m is beside the near box (which spans ±0.1 m at 1.5 m, ±39 px).
    let u = (319.5 - 0.3 / 3.0 * frame.intrinsics.fx) as usize;
    let (d, label) = at(&frame, u, 240);
    assert_eq!((label, (d - 3.0).abs() < 1e-5), (0, true), "beside: {d}");
    let red = 3 * (240 * 640 + 320);
    assert!(
        frame.rgb[red] > 150 && frame.rgb[red + 2] == 0,
        "the near box's red"
    );
}

/// How far `p` (map frame) is from the surface of the solid, and whether it is inside the solid by more than
/// `tol`.
fn off_surface(solid: &Solid, p: &Point3<f64>) -> f64 {
    let q = solid.pose.inverse() * p;
    let excess: Vec<f64> = match solid.shape {
        Shape::Cuboid { half } => (0..3).map(|k| q[k].abs() - half[k]).collect(),
        Shape::Cylinder {
            radius,
            half_height,
        } => vec![q.x.hypot(q.y) - radius, q.z.abs() - half_height],
    };
    let outside = excess
        .iter()
        .filter(|e| **e > 0.0)
        .map(|e| e * e)
        .sum::<f64>();
    if outside > 0.0 {
        outside.sqrt()
    } else {
        -excess.iter().cloned().fold(f64::MIN, f64::max)
    }
}

#[test]
fn the_cloud_lies_on_the_rendered_surfaces() {
    let world = kitchen();
    let scene = world.scene();
    let rig = Rig {
        noise: NoiseModel::exact(),
        ..Rig::default()
    };
    let base = world
        .layout()
        .waypoint_named("table_1_south")
        .unwrap()
        .pose();
    let frame = rig.capture(&scene, (base.x, base.y, base.yaw), 0);
    let optical = rig.mount.optical_in_map(base.x, base.y, base.yaw);
    let bytes = xyzrgb_bytes(&frame);
    assert_eq!(bytes.len(), 640 * 480 * POINT_STEP);
    let mut checked = 0;
    for v in (0..480).step_by(3) {
        for u in (0..640).step_by(3) {
            let Some(p) = frame.point(u, v) else { continue };
            let o = (v * 640 + u) * POINT_STEP;
            let f = |k: usize| f32::from_le_bytes(bytes[o + k..o + k + 4].try_into().unwrap());
            assert_eq!([f(0), f(4), f(8)], p, "the cloud's bytes at ({u}, {v})");
            let map_point = optical * Point3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            let solid = &scene.solids[frame.labels[v * 640 + u] as usize];
            let off = off_surface(solid, &map_point);
            assert!(off < 2e-4, "({u}, {v}) is {off} m off {}", solid.name);
            checked += 1;
        }
    }
    assert!(checked > 20_000, "only {checked} valid points");
    let i = 240 * 640 + 320;
    let rgb = u32::from_le_bytes(
        bytes[i * POINT_STEP + 16..i * POINT_STEP + 20]
            .try_into()
            .unwrap(),
    );
    let expect = (frame.rgb[3 * i] as u32) << 16
        | (frame.rgb[3 * i + 1] as u32) << 8
        | frame.rgb[3 * i + 2] as u32;
    assert_eq!(rgb, expect);
}

#[test]
fn seeded_noise_is_reproducible_and_differs_between_frames_and_seeds() {
    let world = kitchen();
    let scene = world.scene();
    let rig = Rig {
        seed: 5,
        ..Rig::default()
    };
    let base = (2.0, 1.6, std::f64::consts::FRAC_PI_2);
    let a = rig.capture(&scene, base, 3);
    let bits = |f: &rgbdsim::Frame| f.depth.iter().map(|z| z.to_bits()).collect::<Vec<u32>>();
    let again = rig.capture(&scene, base, 3);
    assert!(
        a.rgb == again.rgb && a.labels == again.labels,
        "same seed and frame: image"
    );
    assert!(
        bits(&a) == bits(&again),
        "same seed and frame: depth, holes included"
    );
    assert!(
        bits(&a) != bits(&rig.capture(&scene, base, 4)),
        "next frame"
    );
    let other = Rig {
        seed: 6,
        ..rig.clone()
    };
    assert!(a.rgb != other.capture(&scene, base, 3).rgb, "other seed");
    assert_eq!(rig.scan(&scene, base, 3), rig.scan(&scene, base, 3));
    assert_ne!(rig.scan(&scene, base, 3), rig.scan(&scene, base, 4));
}

#[test]
fn depth_has_holes_beyond_range_and_at_edges_but_not_inside_faces() {
    let scene = Scene {
        solids: vec![
            cuboid("far", [6.05, 0.0, 1.2], [0.05, 3.0, 3.0], [0, 0, 200]),
            cuboid("near", [1.55, 0.0, 1.2], [0.05, 0.2, 0.2], [200, 0, 0]),
        ],
    };
    let frame = level_rig(NoiseModel::default()).capture(&scene, (0.0, 0.0, 0.0), 0);
    let (d, label) = at(&frame, 60, 240);
    assert!(
        d.is_nan() && label == 0,
        "the far box at 6 m: {d}, label {label}"
    );
    assert!(
        frame.rgb[3 * (240 * 640 + 60) + 2] > 60,
        "still seen in colour (blue)"
    );
    assert!(!at(&frame, 320, 240).0.is_nan(), "inside the near face");

    // A wall 3 m away behind the near box: its pixels next to the box's silhouette are holes.
    let scene = Scene {
        solids: vec![
            cuboid("wall", [3.05, 0.0, 1.2], [0.05, 3.0, 3.0], [0, 0, 200]),
            cuboid("near", [1.55, 0.0, 1.2], [0.05, 0.2, 0.2], [200, 0, 0]),
        ],
    };
    let frame = level_rig(NoiseModel::default()).capture(&scene, (0.0, 0.0, 0.0), 0);
    let row: Vec<(f32, u32)> = (0..640).map(|u| at(&frame, u, 240)).collect();
    let first_near = row.iter().position(|&(_, l)| l == 1).unwrap();
    assert!(
        row[first_near - 1].0.is_nan(),
        "the wall pixel left of the box's edge"
    );
    assert!(!row[first_near].0.is_nan(), "the box's own edge pixel");
    assert!(
        !row[first_near - 5].0.is_nan(),
        "the wall farther from the edge"
    );
}

#[test]
fn the_laser_sees_a_wall_furniture_and_a_closed_door_at_their_ranges() {
    let mut world = kitchen();
    let rig = Rig {
        laser: LaserConfig {
            angle_min: -std::f64::consts::FRAC_PI_2,
            angle_max: std::f64::consts::FRAC_PI_2,
            beams: 181,
            range_min: 0.02,
            range_max: 5.6,
        },
        ..level_rig(NoiseModel::exact())
    };
    // At the entrance facing +y: the beam at +90° points along map −x to the west wall's inner face
    // (x = 0.05), 1.0 m away; straight ahead the counter's front (y = 4.4), 3.9 m away.
    let ranges = rig.scan(&world.scene(), (1.05, 0.5, std::f64::consts::FRAC_PI_2), 0);
    assert!(
        (ranges[180] - 1.0).abs() < 1e-4,
        "west wall {}",
        ranges[180]
    );
    assert!((ranges[90] - 3.9).abs() < 1e-4, "counter {}", ranges[90]);

    // From the hall through the entrance door: open, the counter at 4.4 - (-0.6) = 5.0 m; closed, the door's
    // panel (y = -0.1) at 0.5 m.
    let hall = (1.05, -0.6, std::f64::consts::FRAC_PI_2);
    let open = rig.scan(&world.scene(), hall, 0)[90];
    assert!((open - 5.0).abs() < 1e-4, "through the open door: {open}");
    world.set_door("entrance_door", false).unwrap();
    let closed = rig.scan(&world.scene(), hall, 0)[90];
    assert!((closed - 0.5).abs() < 1e-4, "the closed door: {closed}");

    let noisy = Rig {
        noise: NoiseModel::default(),
        ..rig
    };
    let r = noisy.scan(&world.scene(), (1.05, 0.5, std::f64::consts::FRAC_PI_2), 0)[180];
    assert!((r - 1.0).abs() < 0.05, "noisy west wall {r}");
}

#[test]
fn the_kitchen_shows_the_cereal_front_from_table_1_south_and_the_can_from_table_2_west() {
    let world = kitchen();
    let scene = world.scene();
    let rig = Rig::default();
    let index = |name: &str| scene.solids.iter().position(|s| s.name == name).unwrap() as u32;
    for (waypoint, object, colour) in [
        ("table_1_south", "cereal", [200u8, 20, 30]),
        ("table_2_west", "coke", [200, 20, 30]),
    ] {
        let p = world.layout().waypoint_named(waypoint).unwrap().pose();
        let frame = rig.capture(&scene, (p.x, p.y, p.yaw), 0);
        let id = index(object);
        let pixels: Vec<usize> = (0..640 * 480).filter(|&i| frame.labels[i] == id).collect();
        assert!(
            pixels.len() > 500,
            "{object} from {waypoint}: {} pixels",
            pixels.len()
        );
        let reddish = pixels
            .iter()
            .filter(|&&i| {
                let c = &frame.rgb[3 * i..3 * i + 3];
                c[0] > 100 && (c[1] as i32) < c[0] as i32 / 3 && colour[0] > 100
            })
            .count();
        assert!(reddish > 50, "{object}'s printed red: {reddish} pixels");
        let depths: Vec<f32> = pixels
            .iter()
            .map(|&i| frame.depth[i])
            .filter(|d| d.is_finite())
            .collect();
        assert!(depths.len() > pixels.len() / 2, "{object} has depth");
        assert!(
            depths.iter().all(|&d| (0.5..1.5).contains(&d)),
            "{object} within 0.5-1.5 m"
        );
    }
    assert!(
        scene.solids.iter().all(|s| s.name != "entrance_door"),
        "doors start open"
    );
    let frame = rig.capture(&scene, (2.0, 1.6, std::f64::consts::FRAC_PI_2), 0);
    assert!(
        frame.labels.iter().all(|&l| l != NO_SOLID),
        "walls, floor and furniture fill the view"
    );
}

#[test]
fn unknown_names_in_changes_are_errors_naming_them_and_change_nothing() {
    let mut world = kitchen();
    let to = |on: &str, dx: f64| Placement {
        furniture: on.into(),
        offset: [dx, 0.0],
        yaw: 0.0,
    };
    let err = world
        .place("milk", to("table_2", 0.0))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("unknown object \"milk\"") && err.contains("cereal, coke"),
        "{err}"
    );
    let err = world
        .place("cereal", to("sofa", 0.0))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("unknown furniture \"sofa\"") && err.contains("table_1"),
        "{err}"
    );
    let err = world
        .place("cereal", to("table_2", 0.8))
        .unwrap_err()
        .to_string();
    assert!(err.contains("off the top of \"table_2\""), "{err}");
    assert_eq!(
        world.objects()[0].placement.furniture,
        "table_1",
        "unchanged"
    );
    let err = world.set_door("back_door", false).unwrap_err().to_string();
    assert!(
        err.contains("unknown door \"back_door\"") && err.contains("entrance_door"),
        "{err}"
    );

    world.place("cereal", to("table_2", 0.2)).unwrap();
    let cereal = world
        .scene()
        .solids
        .into_iter()
        .find(|s| s.name == "cereal")
        .unwrap();
    let t = cereal.pose.translation.vector;
    assert!(
        (t - Vector3::new(4.7, 1.8, 0.72 + 0.135)).norm() < 1e-9,
        "on table_2: {t}"
    );
}

fn write_world(name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(maps().join("kitchen.world.yaml")).unwrap();
    let layout = maps().join("kitchen.layout.yaml");
    let text = text.replace(
        "layout: kitchen.layout.yaml",
        &format!("layout: {}", layout.display()),
    );
    let dir = std::env::temp_dir().join(format!("rgbdsim-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, edit(&text)).unwrap();
    path
}

#[test]
fn a_world_file_with_a_missing_field_or_a_negative_size_is_an_error_naming_it() {
    let check = |name: &str, edit: &dyn Fn(&str) -> String, want: &[&str]| {
        let path = write_world(name, edit);
        let err = World::load(&path).unwrap_err().to_string();
        assert!(err.contains(&path.display().to_string()), "{err}");
        for w in want {
            assert!(err.contains(w), "{name}: {err:?} lacks {w:?}");
        }
    };
    check(
        "no_colour.yaml",
        &|t| t.replace("    colour: [190, 190, 196]\n", ""),
        &["missing field `colour`"],
    );
    check(
        "negative.yaml",
        &|t| t.replace("radius: 0.033", "radius: -0.033"),
        &["object \"coke\"", "positive"],
    );
    check(
        "unstyled_furniture.yaml",
        &|t| {
            t.replace(
                "  - {name: bench, height: 0.45, colour: [70, 90, 60]}\n",
                "",
            )
        },
        &["furniture \"bench\"", "no height"],
    );
    check(
        "typo.yaml",
        &|t| t.replace("furniture: table_2", "furniture: table_9"),
        &["unknown furniture \"table_9\""],
    );
    check(
        "zero_wall.yaml",
        &|t| t.replace("height: 2.4", "height: 0"),
        &["walls: height"],
    );
    let err = World::load(Path::new("/nonexistent/x.world.yaml"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("/nonexistent/x.world.yaml"), "{err}");
}

#[test]
fn a_door_closed_in_the_map_closes_in_the_world() {
    let mut world = kitchen();
    let mut grid = world.layout().draw().unwrap();
    assert!(
        world.doors_from_grid(&grid).is_empty(),
        "open in the map, open in the world"
    );
    for cy in 0..grid.height {
        for cx in 0..grid.width {
            let (x, y) = grid.cell_to_world(cx, cy);
            if (0.6..=1.5).contains(&x) && (-0.1..=0.1).contains(&y) {
                grid.set(cx, cy, gridmap::OCCUPIED);
            }
        }
    }
    assert_eq!(
        world.doors_from_grid(&grid),
        vec![("entrance_door".to_string(), false)]
    );
    assert!(!world.door_is_open("entrance_door").unwrap());
    assert!(world
        .scene()
        .solids
        .iter()
        .any(|s| s.name == "entrance_door"));
}

#[test]
fn the_office_floor_world_loads_and_its_doors_are_the_layouts() {
    let mut world =
        World::load(&maps().join("office_floor.world.yaml")).expect("the office world loads");
    let doors = world.layout().doors.len();
    let open = world.scene().solids.len();
    world.set_door("office_3_door", false).unwrap();
    assert_eq!(
        world.scene().solids.len(),
        open + 1,
        "a closed door adds its panel"
    );
    assert!(doors >= 17, "{doors} doors");
}
