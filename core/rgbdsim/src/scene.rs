//! The solids a world is made of (cuboids and upright cylinders, each at a pose in the map frame, with a colour
//! and optionally a texture) and the exact ray intersections the camera and the laser use.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};

use crate::texture::Image;

/// A solid's shape in its own frame, centred on the origin.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// An axis-aligned box of these half extents (m).
    Cuboid {
        /// Half the size along x, y and z.
        half: Vector3<f64>,
    },
    /// A cylinder about the z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half the height (m).
        half_height: f64,
    },
}

impl Shape {
    /// Half extents of the shape's bounding box in its own frame.
    pub fn half_extents(&self) -> Vector3<f64> {
        match *self {
            Shape::Cuboid { half } => half,
            Shape::Cylinder {
                radius,
                half_height,
            } => Vector3::new(radius, radius, half_height),
        }
    }
}

/// One solid of the scene.
#[derive(Clone, Debug)]
pub struct Solid {
    /// What it is, e.g. `wall`, `table_1`, `cereal`, `entrance_door` (labels of rendered pixels refer to it).
    pub name: String,
    /// Its shape in its own frame.
    pub shape: Shape,
    /// Map ← solid: where its centre is and how it is turned.
    pub pose: Isometry3<f64>,
    /// Colour of its untextured surfaces (RGB).
    pub colour: [u8; 3],
    /// Printed on the front (+x) face of a cuboid, or wrapped around a cylinder's side.
    pub texture: Option<Arc<Image>>,
}

/// A world ready to be rendered: its solids.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// Every solid; a rendered pixel's label is an index into this list.
    pub solids: Vec<Solid>,
}

/// Ray parameters closer than this are ignored (a ray starting on a surface does not hit it).
pub(crate) const T_EPSILON: f32 = 1e-4;

/// The smallest `t > T_EPSILON` at which the ray `o + t d` (in the solid's frame) enters the shape, if any.
/// A ray starting inside the shape hits nothing.
#[inline]
pub(crate) fn intersect(shape: &LocalShape, o: [f32; 3], d: [f32; 3]) -> Option<f32> {
    match *shape {
        LocalShape::Cuboid(h) => {
            let mut t_near = f32::NEG_INFINITY;
            let mut t_far = f32::INFINITY;
            for k in 0..3 {
                if d[k] == 0.0 {
                    if o[k].abs() > h[k] {
                        return None;
                    }
                    continue;
                }
                let inv = 1.0 / d[k];
                let (a, b) = ((-h[k] - o[k]) * inv, (h[k] - o[k]) * inv);
                let (a, b) = if a < b { (a, b) } else { (b, a) };
                t_near = t_near.max(a);
                t_far = t_far.min(b);
            }
            (t_near <= t_far && t_near > T_EPSILON).then_some(t_near)
        }
        LocalShape::Cylinder {
            radius,
            half_height,
        } => {
            let mut best = f32::INFINITY;
            let a = d[0] * d[0] + d[1] * d[1];
            if a > 0.0 {
                let b = o[0] * d[0] + o[1] * d[1];
                let c = o[0] * o[0] + o[1] * o[1] - radius * radius;
                let disc = b * b - a * c;
                if disc >= 0.0 {
                    let t = (-b - disc.sqrt()) / a;
                    if t > T_EPSILON && (o[2] + t * d[2]).abs() <= half_height {
                        best = t;
                    }
                }
            }
            if d[2] != 0.0 {
                for cap in [-half_height, half_height] {
                    let t = (cap - o[2]) / d[2];
                    if t > T_EPSILON && t < best {
                        let (x, y) = (o[0] + t * d[0], o[1] + t * d[1]);
                        if x * x + y * y <= radius * radius && o[2].abs() > half_height {
                            best = t;
                        }
                    }
                }
            }
            best.is_finite().then_some(best)
        }
    }
}

/// A shape in single precision, as the inner loops use it.
#[derive(Clone, Copy, Debug)]
pub(crate) enum LocalShape {
    Cuboid([f32; 3]),
    Cylinder { radius: f32, half_height: f32 },
}

impl From<&Shape> for LocalShape {
    fn from(s: &Shape) -> LocalShape {
        match *s {
            Shape::Cuboid { half } => {
                LocalShape::Cuboid([half.x as f32, half.y as f32, half.z as f32])
            }
            Shape::Cylinder {
                radius,
                half_height,
            } => LocalShape::Cylinder {
                radius: radius as f32,
                half_height: half_height as f32,
            },
        }
    }
}

/// The outward unit normal at a surface point `p` of the shape (its own frame) and where `p` falls on the
/// solid's texture (`Some((s, t))` in [0, 1]², s rightwards and t downwards as seen from outside) when that
/// face carries it.
pub(crate) fn surface_at(shape: &Shape, p: &Point3<f64>) -> (Vector3<f64>, Option<(f64, f64)>) {
    match *shape {
        Shape::Cuboid { half } => {
            let r = p.coords.component_div(&half);
            let k = r.iamax();
            let mut n = Vector3::zeros();
            n[k] = r[k].signum();
            let uv = (k == 0 && r[0] > 0.0).then(|| {
                (
                    ((p.y + half.y) / (2.0 * half.y)).clamp(0.0, 1.0),
                    ((half.z - p.z) / (2.0 * half.z)).clamp(0.0, 1.0),
                )
            });
            (n, uv)
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            let radial = (p.x * p.x + p.y * p.y).sqrt() / radius;
            let axial = p.z.abs() / half_height;
            if axial > radial {
                (Vector3::new(0.0, 0.0, p.z.signum()), None)
            } else {
                let n = Vector3::new(p.x, p.y, 0.0).normalize();
                let s = 0.5 + p.y.atan2(p.x) / std::f64::consts::TAU;
                let t = ((half_height - p.z) / (2.0 * half_height)).clamp(0.0, 1.0);
                (n, Some((s, t)))
            }
        }
    }
}

/// The first solid the ray `origin + t dir` (map frame, `dir` any length) hits within `t ≤ t_max`: its index
/// and `t`.
pub(crate) fn first_hit(
    scene: &Scene,
    origin: &Point3<f64>,
    dir: &Vector3<f64>,
    t_max: f64,
) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (i, s) in scene.solids.iter().enumerate() {
        let inv = s.pose.inverse();
        let o = inv * origin;
        let d = inv * dir;
        let shape = LocalShape::from(&s.shape);
        if let Some(t) = intersect(
            &shape,
            [o.x as f32, o.y as f32, o.z as f32],
            [d.x as f32, d.y as f32, d.z as f32],
        ) {
            let t = t as f64;
            if t <= t_max && best.is_none_or(|(_, b)| t < b) {
                best = Some((i, t));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_enters_a_cuboid_at_its_near_face_and_misses_beside_it() {
        let shape = LocalShape::Cuboid([0.5, 1.0, 2.0]);
        assert_eq!(
            intersect(&shape, [-3.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
            Some(2.5)
        );
        assert_eq!(intersect(&shape, [-3.0, 1.5, 0.0], [1.0, 0.0, 0.0]), None);
        assert_eq!(
            intersect(&shape, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
            None,
            "from inside"
        );
        assert_eq!(
            intersect(&shape, [3.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
            None,
            "behind"
        );
    }

    #[test]
    fn a_ray_hits_a_cylinder_side_and_cap() {
        let shape = LocalShape::Cylinder {
            radius: 0.5,
            half_height: 1.0,
        };
        let side = intersect(&shape, [-2.0, 0.0, 0.0], [1.0, 0.0, 0.0]).unwrap();
        assert!((side - 1.5).abs() < 1e-6, "{side}");
        let cap = intersect(&shape, [0.1, 0.0, 3.0], [0.0, 0.0, -1.0]).unwrap();
        assert!((cap - 2.0).abs() < 1e-6, "{cap}");
        assert_eq!(intersect(&shape, [-2.0, 0.6, 0.0], [1.0, 0.0, 0.0]), None);
    }

    #[test]
    fn surface_normals_point_out_and_the_front_face_carries_the_texture() {
        let cuboid = Shape::Cuboid {
            half: Vector3::new(0.1, 0.2, 0.3),
        };
        let (n, uv) = surface_at(&cuboid, &Point3::new(0.1, 0.2, 0.3 - 1e-9));
        assert_eq!(n, Vector3::new(1.0, 0.0, 0.0));
        let (s, t) = uv.unwrap();
        assert!((s - 1.0).abs() < 1e-6 && t.abs() < 1e-6, "top right corner");
        let (n, uv) = surface_at(&cuboid, &Point3::new(0.0, -0.2, 0.0));
        assert_eq!((n, uv), (Vector3::new(0.0, -1.0, 0.0), None));
    }
}
