//! The camera's renderer: each solid's screen-space bounding rectangle is scanned with exact per-pixel ray
//! intersections into a z-buffer (the nearest surface wins, so occlusion is exact), then the visible surfaces
//! are shaded (colour or texture, times a headlight term) and the sensor noise is applied.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::camera::Intrinsics;
use crate::noise::{Gaussian, NoiseModel};
use crate::scene::{intersect, surface_at, LocalShape, Scene};

/// The label of a pixel that shows no solid.
pub const NO_SOLID: u32 = u32::MAX;

/// Colour of pixels that show no solid (there is no ceiling or sky in the worlds).
const BACKGROUND: [u8; 3] = [40, 40, 48];

/// Points nearer than this to the camera plane are clipped (m).
const NEAR: f64 = 0.01;

/// One rendered RGB-D frame; the depth is registered to the colour image (one camera).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The camera it was taken with.
    pub intrinsics: Intrinsics,
    /// rgb8, row-major from the top-left pixel.
    pub rgb: Vec<u8>,
    /// Depth along the optical axis (m); NaN where there is no reading.
    pub depth: Vec<f32>,
    /// The index in the scene's solids of what each pixel shows ([`NO_SOLID`] for nothing): ground truth.
    pub labels: Vec<u32>,
}

impl Frame {
    /// The 3D point of pixel (u, v) in the optical frame, if its depth is valid.
    pub fn point(&self, u: usize, v: usize) -> Option<[f32; 3]> {
        let k = &self.intrinsics;
        let z = self.depth[v * k.width + u];
        z.is_finite().then(|| {
            [
                ((u as f64 - k.cx) / k.fx) as f32 * z,
                ((v as f64 - k.cy) / k.fy) as f32 * z,
                z,
            ]
        })
    }
}

/// A solid as one frame's inner loop sees it: in its own frame, the camera's centre and the ray of pixel
/// (u, v) as `a + u·bu + v·bv`.
struct Prepared {
    index: u32,
    shape: LocalShape,
    origin: [f32; 3],
    a: [f32; 3],
    bu: [f32; 3],
    bv: [f32; 3],
    rect: (usize, usize, usize, usize),
    z_min: f32,
}

/// Renders the scene from a camera at `optical_in_map` (map ← optical frame).
pub fn render(
    scene: &Scene,
    k: &Intrinsics,
    optical_in_map: &Isometry3<f64>,
    noise: &NoiseModel,
    gauss: &mut Gaussian,
) -> Frame {
    let (w, h) = (k.width, k.height);
    let mut zbuf = vec![f32::INFINITY; w * h];
    let mut labels = vec![NO_SOLID; w * h];
    let mut prepared: Vec<Prepared> = scene
        .solids
        .iter()
        .enumerate()
        .filter_map(|(i, s)| prepare(i as u32, s, k, optical_in_map))
        .collect();
    prepared.sort_by(|a, b| a.z_min.total_cmp(&b.z_min));
    for p in &prepared {
        let (u0, u1, v0, v1) = p.rect;
        for v in v0..v1 {
            let row = [
                p.a[0] + v as f32 * p.bv[0],
                p.a[1] + v as f32 * p.bv[1],
                p.a[2] + v as f32 * p.bv[2],
            ];
            for u in u0..u1 {
                let i = v * w + u;
                if zbuf[i] <= p.z_min {
                    continue;
                }
                let uf = u as f32;
                let d = [
                    row[0] + uf * p.bu[0],
                    row[1] + uf * p.bu[1],
                    row[2] + uf * p.bu[2],
                ];
                if let Some(t) = intersect(&p.shape, p.origin, d) {
                    if t < zbuf[i] {
                        zbuf[i] = t;
                        labels[i] = p.index;
                    }
                }
            }
        }
    }
    let mut by_solid: Vec<Option<&Prepared>> = vec![None; scene.solids.len()];
    for p in &prepared {
        by_solid[p.index as usize] = Some(p);
    }
    let rgb = shade(scene, k, &by_solid, &zbuf, &labels, noise, gauss);
    let depth = sense_depth(&zbuf, w, h, noise, gauss);
    Frame {
        intrinsics: *k,
        rgb,
        depth,
        labels,
    }
}

fn f32s(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// The solid in the camera's terms, or None when it lies wholly behind the camera or off the image.
fn prepare(
    index: u32,
    solid: &crate::scene::Solid,
    k: &Intrinsics,
    optical_in_map: &Isometry3<f64>,
) -> Option<Prepared> {
    let local_from_optical = solid.pose.inverse() * optical_in_map;
    let optical_from_local = local_from_optical.inverse();
    let half = solid.shape.half_extents();
    let corners: Vec<Point3<f64>> = (0..8)
        .map(|c| {
            let s = |bit: usize| if c & bit == 0 { -1.0 } else { 1.0 };
            optical_from_local * Point3::new(s(1) * half.x, s(2) * half.y, s(4) * half.z)
        })
        .collect();
    // The corners in front of the near plane, and where the box's edges cross it.
    let mut front: Vec<Point3<f64>> = corners.iter().filter(|p| p.z >= NEAR).copied().collect();
    for a in 0..8 {
        for bit in [1, 2, 4] {
            let b = a | bit;
            if b == a {
                continue;
            }
            let (p, q) = (corners[a], corners[b]);
            if (p.z - NEAR) * (q.z - NEAR) < 0.0 {
                let t = (NEAR - p.z) / (q.z - p.z);
                front.push(p + (q - p) * t);
            }
        }
    }
    if front.is_empty() {
        return None;
    }
    let (mut u_lo, mut u_hi, mut v_lo, mut v_hi) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut z_min = f64::MAX;
    for p in &front {
        let (u, v) = (k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy);
        u_lo = u_lo.min(u);
        u_hi = u_hi.max(u);
        v_lo = v_lo.min(v);
        v_hi = v_hi.max(v);
        z_min = z_min.min(p.z);
    }
    let clamp = |x: f64, n: usize| x.clamp(0.0, n as f64) as usize;
    let rect = (
        clamp(u_lo.floor() - 1.0, k.width),
        clamp(u_hi.ceil() + 2.0, k.width),
        clamp(v_lo.floor() - 1.0, k.height),
        clamp(v_hi.ceil() + 2.0, k.height),
    );
    if rect.0 >= rect.1 || rect.2 >= rect.3 {
        return None;
    }
    let r = local_from_optical.rotation.to_rotation_matrix();
    let a = r * Vector3::new(-k.cx / k.fx, -k.cy / k.fy, 1.0);
    let bu = r * Vector3::new(1.0 / k.fx, 0.0, 0.0);
    let bv = r * Vector3::new(0.0, 1.0 / k.fy, 0.0);
    Some(Prepared {
        index,
        shape: LocalShape::from(&solid.shape),
        origin: f32s(&local_from_optical.translation.vector),
        a: f32s(&a),
        bu: f32s(&bu),
        bv: f32s(&bv),
        rect,
        // Slightly below the true minimum, so that single-precision rounding never skips a visible pixel.
        z_min: (z_min * 0.999 - 1e-4) as f32,
    })
}

/// Colours of the visible surfaces: the solid's colour or texture, lit by a light at the camera
/// (0.45 ambient + 0.55 |cos| of the incidence angle), plus image noise. `prepared[i]` is the solid `i` as
/// the raster pass saw it (None when it was culled, and then no pixel shows it).
fn shade(
    scene: &Scene,
    k: &Intrinsics,
    prepared: &[Option<&Prepared>],
    zbuf: &[f32],
    labels: &[u32],
    noise: &NoiseModel,
    gauss: &mut Gaussian,
) -> Vec<u8> {
    let (w, h) = (k.width, k.height);
    let mut rgb = Vec::with_capacity(3 * w * h);
    let sigma = noise.rgb_sigma as f32;
    for v in 0..h {
        for u in 0..w {
            let i = v * w + u;
            let base = match prepared.get(labels[i] as usize).copied().flatten() {
                None => BACKGROUND.map(f32::from),
                Some(p) => {
                    let solid = &scene.solids[labels[i] as usize];
                    let (uf, vf) = (u as f32, v as f32);
                    let d = [0, 1, 2].map(|c| p.a[c] + uf * p.bu[c] + vf * p.bv[c]);
                    let t = zbuf[i];
                    let q = [0, 1, 2].map(|c| (p.origin[c] + t * d[c]) as f64);
                    let (n, uv) = surface_at(&solid.shape, &Point3::from(q));
                    let colour = match (&solid.texture, uv) {
                        (Some(tex), Some((s, t))) => tex.sample(s, t),
                        _ => solid.colour,
                    };
                    let cos = (n.x as f32 * d[0] + n.y as f32 * d[1] + n.z as f32 * d[2]).abs()
                        / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                    let light = 0.45 + 0.55 * cos;
                    colour.map(|c| c as f32 * light)
                }
            };
            for c in base {
                let noisy = if sigma > 0.0 {
                    c + sigma * gauss.sample()
                } else {
                    c
                };
                rgb.push(noisy.round().clamp(0.0, 255.0) as u8);
            }
        }
    }
    rgb
}

/// The depth image the sensor reports from the exact depths: holes on the far side of depth edges, noise
/// growing with z², and NaN outside the depth range or where nothing was hit.
fn sense_depth(
    zbuf: &[f32],
    w: usize,
    h: usize,
    noise: &NoiseModel,
    gauss: &mut Gaussian,
) -> Vec<f32> {
    let ratio = noise.edge_jump_ratio as f32;
    let (lo, hi) = (noise.min_depth as f32, noise.max_depth as f32);
    let noisy = noise.depth_sigma_base > 0.0 || noise.depth_sigma_quadratic > 0.0;
    let (base, quadratic) = (
        noise.depth_sigma_base as f32,
        noise.depth_sigma_quadratic as f32,
    );
    let mut depth = Vec::with_capacity(w * h);
    for v in 0..h {
        for u in 0..w {
            let i = v * w + u;
            let z = zbuf[i];
            if !z.is_finite() {
                depth.push(f32::NAN);
                continue;
            }
            let edge_below = z - ratio * z;
            let edge = (u > 0 && zbuf[i - 1] < edge_below)
                || (u + 1 < w && zbuf[i + 1] < edge_below)
                || (v > 0 && zbuf[i - w] < edge_below)
                || (v + 1 < h && zbuf[i + w] < edge_below);
            let sensed = if noisy {
                z + (base + quadratic * (z - 0.4) * (z - 0.4)) * gauss.sample()
            } else {
                z
            };
            depth.push(if edge || sensed < lo || sensed > hi {
                f32::NAN
            } else {
                sensed
            });
        }
    }
    depth
}
