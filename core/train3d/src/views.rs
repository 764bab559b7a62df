//! A point model of one solid, merged from noise-free views rendered around it.

use nalgebra::{Isometry3, Point3, Vector3};
use rgbdsim::noise::Gaussian;
use rgbdsim::render::render;
use rgbdsim::{Intrinsics, NoiseModel, Scene, Solid};

/// Where the training views are taken from: a ring of azimuths at each elevation, looking at the solid's
/// centre from `distance`, and the voxel edge the merged points are thinned to.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewRing {
    /// Views per elevation, evenly spaced in azimuth.
    pub azimuths: usize,
    /// Elevations above the solid's centre (degrees).
    pub elevations_deg: Vec<f64>,
    /// Camera distance from the solid's centre (m).
    pub distance: f64,
    /// Edge of the voxels the merged cloud keeps one point of (m).
    pub voxel: f64,
}

impl Default for ViewRing {
    /// 12 azimuths at 15° and 40° elevation from 0.8 m (the robot's camera looks down at tables from about
    /// that far), thinned to 5 mm.
    fn default() -> ViewRing {
        ViewRing {
            azimuths: 12,
            elevations_deg: vec![15.0, 40.0],
            distance: 0.8,
            voxel: 0.005,
        }
    }
}

/// `map ← optical` of a camera at `eye` looking at `target`, image rows going down (optical +y towards −z).
pub fn look_at(eye: Point3<f64>, target: Point3<f64>) -> Isometry3<f64> {
    Isometry3::face_towards(&eye, &target, &-Vector3::z())
}

/// `solid`'s surface as seen from every view of `ring` (Kinect intrinsics, no noise), in the solid's own frame,
/// one point per occupied voxel (the voxel's mean), in a fixed order.
pub fn object_model(solid: &Solid, ring: &ViewRing) -> Vec<[f32; 3]> {
    let mut alone = solid.clone();
    alone.pose = Isometry3::identity();
    let scene = Scene {
        solids: vec![alone],
    };
    let k = Intrinsics::kinect();
    let mut points = Vec::new();
    let mut gauss = Gaussian::new(0, 0);
    for &elevation in &ring.elevations_deg {
        for a in 0..ring.azimuths {
            let az = std::f64::consts::TAU * a as f64 / ring.azimuths as f64;
            let el = elevation.to_radians();
            let eye = Point3::new(
                ring.distance * el.cos() * az.cos(),
                ring.distance * el.cos() * az.sin(),
                ring.distance * el.sin(),
            );
            let camera = look_at(eye, Point3::origin());
            let frame = render(&scene, &k, &camera, &NoiseModel::exact(), &mut gauss);
            for v in 0..k.height {
                for u in 0..k.width {
                    if let Some(p) = frame.point(u, v) {
                        let q =
                            camera * Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
                        points.push([q.x as f32, q.y as f32, q.z as f32]);
                    }
                }
            }
        }
    }
    voxel_means(&points, ring.voxel)
}

/// One point per occupied voxel of edge `leaf`: the mean of its points, voxels in lexicographic order.
pub fn voxel_means(points: &[[f32; 3]], leaf: f64) -> Vec<[f32; 3]> {
    let mut cells: std::collections::BTreeMap<[i64; 3], ([f64; 3], usize)> = Default::default();
    for p in points {
        let key = p.map(|c| (f64::from(c) / leaf).floor() as i64);
        let cell = cells.entry(key).or_insert(([0.0; 3], 0));
        for (sum, c) in cell.0.iter_mut().zip(p) {
            *sum += f64::from(*c);
        }
        cell.1 += 1;
    }
    cells
        .values()
        .map(|(sum, n)| sum.map(|s| (s / *n as f64) as f32))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rgbdsim::Shape;

    fn can() -> Solid {
        Solid {
            name: "coke".into(),
            shape: Shape::Cylinder {
                radius: 0.033,
                half_height: 0.061,
            },
            pose: Isometry3::translation(3.0, 1.0, 0.8),
            colour: [200, 0, 0],
            texture: None,
        }
    }

    #[test]
    fn a_can_model_lies_on_the_can_in_its_own_frame() {
        let model = object_model(&can(), &ViewRing::default());
        assert!(model.len() > 1000, "{} points", model.len());
        for p in &model {
            let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
            let on_side = (r - 0.033).abs() < 0.002 && p[2].abs() <= 0.0615;
            let on_top = (p[2] - 0.061).abs() < 0.002 && r <= 0.0335;
            assert!(on_side || on_top, "{p:?} is off the can");
        }
        // Seen from all around: points on every side of the axis.
        for (sx, sy) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
            assert!(model.iter().any(|p| p[0] * sx + p[1] * sy > 0.03));
        }
    }

    #[test]
    fn voxel_means_keep_one_point_per_voxel() {
        let pts = [[0.001, 0.001, 0.0], [0.002, 0.002, 0.0], [0.011, 0.0, 0.0]];
        let thinned = voxel_means(&pts, 0.01);
        assert_eq!(thinned.len(), 2);
        assert!((thinned[0][0] - 0.0015).abs() < 1e-6);
    }
}
