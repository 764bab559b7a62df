//! Seeded table-top scenes for measuring recognition: a table, the targets on it (each present with
//! probability 0.8), two to four clutter solids of other sizes and colours, some in front of the targets,
//! seen by the robot's camera ([`rgbdsim::Rig`], Kinect-like noise) from 0.5 to 0.9 m in front of the table.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rgbdsim::camera::base_in_map;
use rgbdsim::{Rig, Scene, Shape, Solid};

/// Height of the scenes' table top (m).
pub const TABLE_HEIGHT: f64 = 0.73;

/// One target of a scene and where it is.
#[derive(Clone, Debug)]
pub struct Placed {
    /// The target's name (its solid's).
    pub name: String,
    /// `base_link ← target`.
    pub pose_in_base: Isometry3<f64>,
    /// Pixels that show it, over the pixels it would fill with nothing else in the scene.
    pub visible_fraction: f64,
}

/// A rendered scene and its truth.
#[derive(Clone, Debug)]
pub struct TableScene {
    /// Organised cloud (row-major, `width × height`), 3 floats per point in `base_link` (NaN: no reading).
    pub xyz_base: Vec<f32>,
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// The targets placed in this scene (absent ones are not listed).
    pub targets: Vec<Placed>,
}

/// A solid of the given shape standing on the table at (x, y) turned by `yaw`.
fn standing(name: &str, shape: Shape, x: f64, y: f64, yaw: f64, colour: [u8; 3]) -> Solid {
    let h = shape.half_extents().z;
    Solid {
        name: name.into(),
        shape,
        pose: Isometry3::from_parts(
            Translation3::new(x, y, TABLE_HEIGHT + h),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
        ),
        colour,
        texture: None,
    }
}

/// Radius of a solid's footprint's bounding circle.
fn footprint(shape: &Shape) -> f64 {
    let h = shape.half_extents();
    h.x.hypot(h.y)
}

/// A clutter solid: a box 4-15 cm a side or a cylinder of radius 2-5 cm, 5-20 cm tall.
fn clutter_shape(rng: &mut ChaCha8Rng) -> Shape {
    if rng.gen_bool(0.5) {
        Shape::Cuboid {
            half: Vector3::new(
                rng.gen_range(0.02..0.075),
                rng.gen_range(0.02..0.075),
                rng.gen_range(0.025..0.1),
            ),
        }
    } else {
        Shape::Cylinder {
            radius: rng.gen_range(0.02..0.05),
            half_height: rng.gen_range(0.025..0.1),
        }
    }
}

/// Scene number `seed` with `targets` (their shapes and colours; their poses are drawn here), rendered by
/// `rig` (its mount and noise; the noise seed is `seed`).
pub fn table_scene(targets: &[Solid], rig: &Rig, seed: u64) -> TableScene {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let table = Solid {
        name: "table".into(),
        shape: Shape::Cuboid {
            half: Vector3::new(0.4, 0.6, TABLE_HEIGHT / 2.0),
        },
        pose: Isometry3::translation(0.0, 0.0, TABLE_HEIGHT / 2.0),
        colour: [150, 105, 60],
        texture: None,
    };
    let floor = Solid {
        name: "floor".into(),
        shape: Shape::Cuboid {
            half: Vector3::new(5.0, 5.0, 0.01),
        },
        pose: Isometry3::translation(0.0, 0.0, -0.01),
        colour: [150, 140, 125],
        texture: None,
    };
    let mut solids = vec![floor, table];
    let mut taken: Vec<(f64, f64, f64)> = Vec::new();
    let mut place = |rng: &mut ChaCha8Rng, r: f64, x_range: (f64, f64)| -> Option<(f64, f64)> {
        for _ in 0..50 {
            let x = rng.gen_range(x_range.0..x_range.1);
            let y = rng.gen_range(-0.45..0.45);
            if taken
                .iter()
                .all(|&(tx, ty, tr)| (x - tx).hypot(y - ty) > r + tr + 0.01)
            {
                taken.push((x, y, r));
                return Some((x, y));
            }
        }
        None
    };
    let mut present = Vec::new();
    for t in targets {
        if !rng.gen_bool(0.8) {
            continue;
        }
        let r = footprint(&t.shape);
        if let Some((x, y)) = place(&mut rng, r, (-0.3 + r, 0.3 - r)) {
            let yaw = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
            solids.push(standing(&t.name, t.shape.clone(), x, y, yaw, t.colour));
            present.push(solids.len() - 1);
        }
    }
    for i in 0..rng.gen_range(2..=4) {
        let shape = clutter_shape(&mut rng);
        let r = footprint(&shape);
        // Half of the clutter goes to the table's front edge, where it may hide a target.
        let x_range = if i % 2 == 0 {
            (-0.38 + r, -0.1)
        } else {
            (-0.38 + r, 0.38 - r)
        };
        if x_range.0 >= x_range.1 {
            continue;
        }
        if let Some((x, y)) = place(&mut rng, r, x_range) {
            let colour = [rng.gen(), rng.gen(), rng.gen()];
            let yaw = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
            solids.push(standing(&format!("clutter_{i}"), shape, x, y, yaw, colour));
        }
    }
    let base = (
        -0.4 - rng.gen_range(0.5..0.9),
        rng.gen_range(-0.3..0.3),
        rng.gen_range(-0.25..0.25),
    );
    let rig = Rig {
        seed,
        ..rig.clone()
    };
    let scene = Scene { solids };
    let frame = rig.capture(&scene, base, 0);
    let optical = rig.mount.optical_in_map(base.0, base.1, base.2);
    let map_to_base = base_in_map(base.0, base.1, base.2).inverse();
    let to_base = map_to_base * optical;
    let (w, h) = (frame.intrinsics.width, frame.intrinsics.height);
    let mut xyz_base = Vec::with_capacity(3 * w * h);
    for v in 0..h {
        for u in 0..w {
            match frame.point(u, v) {
                Some(p) => {
                    let q =
                        to_base * Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
                    xyz_base.extend([q.x as f32, q.y as f32, q.z as f32]);
                }
                None => xyz_base.extend([f32::NAN; 3]),
            }
        }
    }
    let targets = present
        .iter()
        .map(|&i| {
            let solid = &scene.solids[i];
            let alone = Scene {
                solids: vec![solid.clone()],
            };
            let full = rig.capture(&alone, base, 0);
            let count =
                |f: &rgbdsim::Frame, label: u32| f.labels.iter().filter(|&&l| l == label).count();
            let seen = count(&frame, i as u32);
            let whole = count(&full, 0);
            Placed {
                name: solid.name.clone(),
                pose_in_base: map_to_base * solid.pose,
                visible_fraction: if whole == 0 {
                    0.0
                } else {
                    seen as f64 / whole as f64
                },
            }
        })
        .collect();
    TableScene {
        xyz_base,
        width: w,
        height: h,
        targets,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn can() -> Solid {
        standing(
            "coke",
            Shape::Cylinder {
                radius: 0.033,
                half_height: 0.061,
            },
            0.0,
            0.0,
            0.0,
            [200, 0, 0],
        )
    }

    #[test]
    fn scenes_are_seeded_and_their_targets_are_on_the_table_in_view() {
        let rig = Rig::default();
        let a = table_scene(&[can()], &rig, 7);
        let b = table_scene(&[can()], &rig, 7);
        assert_eq!(a.targets.len(), b.targets.len());
        assert_eq!(a.xyz_base.len(), 3 * 640 * 480);
        let visible = (0..50)
            .map(|s| table_scene(&[can()], &rig, s))
            .flat_map(|s| s.targets)
            .filter(|t| t.visible_fraction > 0.5)
            .count();
        assert!(visible > 20, "{visible} of 50 scenes show the can");
        for t in &a.targets {
            let z = t.pose_in_base.translation.z;
            assert!((z - (TABLE_HEIGHT + 0.061)).abs() < 1e-9, "{z}");
            assert!(t.pose_in_base.translation.x > 0.5, "in front of the robot");
        }
    }
}
