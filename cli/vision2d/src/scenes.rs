//! The benchmark's rendered scenes with known truth: the simulator's two objects (the cereal box and the soda
//! can of maps/kitchen.world.yaml, with their rgbdsim textures) in front of a wall, on a table, among plain
//! distractor boxes, seen by the Kinect-like camera of core/rgbdsim. Scene `i` is drawn from a ChaCha8
//! generator seeded with `i`: which objects are present (cycling cereal, soda can, both, neither), distance
//! (scale), yaw off the camera axis and in-plane tilt (rotation), a partial occluder, and after rendering a
//! Gaussian blur and a brightness/contrast change (lighting). The ranges below were fixed before any method
//! was run on the scenes.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use opencv::core::{Mat, Scalar, Size, BORDER_DEFAULT, CV_8UC3};
use opencv::imgproc;
use opencv::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rgbdsim::texture::Texture;
use rgbdsim::{Intrinsics, NoiseModel, Scene, Shape, Solid};
use std::sync::Arc;

/// Distance from the camera to an object (m).
pub const DISTANCE: (f64, f64) = (0.6, 1.6);
/// Yaw of an object away from facing the camera (rad, ±).
pub const YAW: f64 = 0.6;
/// In-plane tilt of an object about the camera axis (rad, ±).
pub const TILT: f64 = 0.5;
/// Share of scenes with an occluder in front of an object.
pub const OCCLUDED_SHARE: f64 = 0.3;
/// Blur σ (pixels) drawn uniformly from this range (σ < 0.3: no blur).
pub const BLUR: (f64, f64) = (0.0, 2.0);
/// Contrast factor and brightness offset ranges (lighting).
pub const CONTRAST: (f64, f64) = (0.6, 1.3);
/// Brightness offset range (0–255 scale).
pub const BRIGHTNESS: (f64, f64) = (-30.0, 30.0);

/// The simulator's objects: name, shape, and the texture on its front.
pub const OBJECTS: [&str; 2] = ["cereal", "coke"];

/// One object's ground truth in a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Truth {
    /// Index into [`OBJECTS`].
    pub object: usize,
    /// The model image's corners in the image (the cereal box's textured face; the can's silhouette in the
    /// plane through its axis facing the camera).
    pub corners: [[f64; 2]; 4],
    /// Its centre in the camera's optical frame (m).
    pub centre: [f64; 3],
    /// Visible pixels over the area of its corners' quadrilateral.
    pub visible: f64,
}

/// A rendered scene.
pub struct RenderedScene {
    /// The BGR image.
    pub image: Mat,
    /// Registered depth (m, NaN: none).
    pub depth: Vec<f32>,
    /// The objects placed in it (a present object counts when at least half of it is visible and its corners
    /// are in the image).
    pub truth: Vec<Truth>,
    /// How the scene was drawn, for the table.
    pub blur: f64,
    /// Whether an occluder was placed.
    pub occluded: bool,
}

fn box_solid(name: &str, centre: [f64; 3], half: [f64; 3], colour: [u8; 3]) -> Solid {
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

fn project(k: &Intrinsics, p: &Point3<f64>) -> [f64; 2] {
    [k.cx + k.fx * p.x / p.z, k.cy + k.fy * p.y / p.z]
}

/// Height of the camera above the floor (m), as on the simulated robot (core/rgbdsim's default mount).
pub const CAMERA_HEIGHT: f64 = 1.2;

/// The camera at the map origin, [`CAMERA_HEIGHT`] up, looking along map +x and pitched down to look at a
/// point at `distance` and `height` (map ← optical, rgbdsim's optical-frame convention).
pub fn camera_pose(distance: f64, height: f64) -> Isometry3<f64> {
    let pitch = (CAMERA_HEIGHT - height).atan2(distance);
    Isometry3::from_parts(
        Translation3::new(0.0, 0.0, CAMERA_HEIGHT),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch),
    ) * rgbdsim::camera::camera_link_to_optical()
}

/// Renders scene number `index`.
pub fn render(index: u64) -> Result<RenderedScene, vision2d_cv::Error> {
    let mut rng = ChaCha8Rng::seed_from_u64(index);
    let k = Intrinsics::kinect();
    let wall_colour: [u8; 3] = [
        rng.gen_range(120..240),
        rng.gen_range(120..240),
        rng.gen_range(120..240),
    ];
    let mut solids = vec![
        box_solid("wall", [3.2, 0.0, 1.5], [0.05, 4.0, 1.5], wall_colour),
        box_solid(
            "floor",
            [2.0, 0.0, -0.05],
            [3.0, 4.0, 0.05],
            [150, 140, 125],
        ),
    ];
    let present: &[usize] = match index % 4 {
        0 => &[0],
        1 => &[1],
        2 => &[0, 1],
        _ => &[],
    };
    let mut placed = Vec::new();
    let table_height = 0.72;
    let distance = rng.gen_range(DISTANCE.0..DISTANCE.1);
    // Looking at the middle of a cereal box on the table.
    let camera = camera_pose(distance, table_height + 0.135);
    solids.push(box_solid(
        "table",
        [distance + 0.3, 0.0, table_height / 2.0],
        [0.45, 0.9, table_height / 2.0],
        [160, 110, 65],
    ));
    for (slot, &object) in present.iter().enumerate() {
        let d = if slot == 0 {
            distance
        } else {
            rng.gen_range(DISTANCE.0..DISTANCE.1).max(distance - 0.2)
        };
        // Side by side when both are present; the camera sees the table from 0.28 m above.
        let lateral = d * if present.len() == 2 {
            [-0.18, 0.18][slot]
        } else {
            rng.gen_range(-0.15..0.15)
        };
        let yaw = std::f64::consts::PI + rng.gen_range(-YAW..YAW);
        let tilt = rng.gen_range(-TILT..TILT);
        let (shape, half_height, texture) = match object {
            0 => (
                Shape::Cuboid {
                    half: Vector3::new(0.035, 0.095, 0.135),
                },
                0.135,
                Texture::CerealFront,
            ),
            _ => (
                Shape::Cylinder {
                    radius: 0.033,
                    half_height: 0.061,
                },
                0.061,
                Texture::SodaLabel,
            ),
        };
        // Standing on the table, then tilted about the axis towards the camera (map x).
        let base = Point3::new(d, lateral, table_height);
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), tilt)
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        let centre = base + Vector3::new(0.0, 0.0, half_height);
        let pose = Isometry3::from_parts(Translation3::from(centre.coords), rotation);
        solids.push(Solid {
            name: OBJECTS[object].into(),
            shape: shape.clone(),
            pose,
            colour: if object == 0 {
                [230, 160, 30]
            } else {
                [190, 190, 196]
            },
            texture: Some(Arc::new(texture.image())),
        });
        placed.push((object, pose, solids.len() - 1));
    }
    let occluded = !placed.is_empty() && rng.gen_bool(OCCLUDED_SHARE);
    if occluded {
        let (_, pose, _) = placed[rng.gen_range(0..placed.len())];
        let c = pose.translation.vector;
        let side = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
        let cover = rng.gen_range(0.02..0.06);
        solids.push(box_solid(
            "occluder",
            [c.x - 0.2, c.y + side * (0.06 + 0.05 - cover), c.z],
            [0.02, 0.05, 0.2],
            [
                rng.gen_range(0..255),
                rng.gen_range(0..255),
                rng.gen_range(0..255),
            ],
        ));
    }
    for n in 0..rng.gen_range(0..3) {
        let y = rng.gen_range(-0.8..0.8) * distance;
        let h = rng.gen_range(0.05..0.2);
        solids.push(box_solid(
            &format!("distractor_{n}"),
            [distance + rng.gen_range(0.2..0.6), y, table_height + h],
            [rng.gen_range(0.03..0.1), rng.gen_range(0.03..0.1), h],
            [
                rng.gen_range(0..255),
                rng.gen_range(0..255),
                rng.gen_range(0..255),
            ],
        ));
    }
    let scene = Scene { solids };
    let mut gauss = rgbdsim::noise::Gaussian::new(index, 0);
    let frame = rgbdsim::render::render(&scene, &k, &camera, &NoiseModel::default(), &mut gauss);
    let to_optical = camera.inverse();
    let mut truth = Vec::new();
    for (object, pose, solid) in placed {
        let local: [[f64; 3]; 4] = match object {
            0 => [
                [0.035, -0.095, 0.135],
                [0.035, 0.095, 0.135],
                [0.035, 0.095, -0.135],
                [0.035, -0.095, -0.135],
            ],
            _ => [
                [0.0, -0.033, 0.061],
                [0.0, 0.033, 0.061],
                [0.0, 0.033, -0.061],
                [0.0, -0.033, -0.061],
            ],
        };
        let corners = local.map(|p| project(&k, &(to_optical * (pose * Point3::from(p)))));
        let centre = to_optical * Point3::from(pose.translation.vector);
        let inside = corners
            .iter()
            .all(|c| c[0] >= 0.0 && c[1] >= 0.0 && c[0] < k.width as f64 && c[1] < k.height as f64);
        let area = vision2d::polygon_area(&corners);
        let pixels = frame.labels.iter().filter(|&&l| l == solid as u32).count() as f64;
        let visible = if inside && area > 0.0 {
            pixels / area
        } else {
            0.0
        };
        truth.push(Truth {
            object,
            corners,
            centre: [centre.x, centre.y, centre.z],
            visible,
        });
    }
    let mut rgb = Mat::new_rows_cols_with_default(
        k.height as i32,
        k.width as i32,
        CV_8UC3,
        Scalar::all(0.0),
    )?;
    rgb.data_bytes_mut()?.copy_from_slice(&frame.rgb);
    let mut image = Mat::default();
    imgproc::cvt_color(&rgb, &mut image, imgproc::COLOR_RGB2BGR, 0)?;
    let blur = rng.gen_range(BLUR.0..BLUR.1);
    if blur >= 0.3 {
        let mut out = Mat::default();
        imgproc::gaussian_blur(
            &image,
            &mut out,
            Size::new(0, 0),
            blur,
            blur,
            BORDER_DEFAULT,
        )?;
        image = out;
    }
    let (alpha, beta) = (
        rng.gen_range(CONTRAST.0..CONTRAST.1),
        rng.gen_range(BRIGHTNESS.0..BRIGHTNESS.1),
    );
    let mut lit = Mat::default();
    image.convert_to(&mut lit, CV_8UC3, alpha, beta)?;
    Ok(RenderedScene {
        image: lit,
        depth: frame.depth,
        truth,
        blur: if blur >= 0.3 { blur } else { 0.0 },
        occluded,
    })
}

/// The simulator's object images for the models: the cereal box's front texture as it is, and the soda can's
/// label as the camera sees the can from the front (an orthographic view of the cylinder, `pixels_per_metre`),
/// both BGR.
pub fn object_images(pixels_per_metre: f64) -> Result<[Mat; 2], vision2d_cv::Error> {
    let to_mat = |w: usize, h: usize, rgb: &[u8]| -> Result<Mat, vision2d_cv::Error> {
        let mut m = Mat::new_rows_cols_with_default(h as i32, w as i32, CV_8UC3, Scalar::all(0.0))?;
        m.data_bytes_mut()?.copy_from_slice(rgb);
        let mut bgr = Mat::default();
        imgproc::cvt_color(&m, &mut bgr, imgproc::COLOR_RGB2BGR, 0)?;
        Ok(bgr)
    };
    let cereal = Texture::CerealFront.image();
    let label = Texture::SodaLabel.image();
    let (radius, height) = (0.033, 0.122);
    let (w, h) = (
        (2.0 * radius * pixels_per_metre).round() as usize,
        (height * pixels_per_metre).round() as usize,
    );
    let mut rgb = Vec::with_capacity(3 * w * h);
    for v in 0..h {
        for u in 0..w {
            // Column u sees the surface at lateral offset y (viewer's right = the can's +y when it faces +x).
            let y = radius * (2.0 * (u as f64 + 0.5) / w as f64 - 1.0);
            let angle = (y / radius).clamp(-1.0, 1.0).asin();
            let s = 0.5 + angle / std::f64::consts::TAU;
            rgb.extend_from_slice(&label.sample(s, (v as f64 + 0.5) / h as f64));
        }
    }
    Ok([
        to_mat(cereal.width, cereal.height, &cereal.rgb)?,
        to_mat(w, h, &rgb)?,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenes_are_seeded_and_their_truth_is_where_the_object_is() {
        let a = render(1000).unwrap();
        let b = render(1000).unwrap();
        assert_eq!(a.image.data_bytes().unwrap(), b.image.data_bytes().unwrap());
        assert_eq!(a.truth, b.truth);
        assert_eq!(a.truth.len(), 1, "seed 1000: the cereal alone");
        assert!(
            render(1003).unwrap().truth.is_empty(),
            "every fourth scene is empty"
        );
        assert_eq!(render(1002).unwrap().truth.len(), 2);
        // The truth's centre in the image is the projection of its 3D centre (up to the face's offset).
        let k = Intrinsics::kinect();
        for t in &a.truth {
            let c = t.centre;
            let (u, v) = (k.cx + k.fx * c[0] / c[2], k.cy + k.fy * c[1] / c[2]);
            let mid = [
                t.corners.iter().map(|p| p[0]).sum::<f64>() / 4.0,
                t.corners.iter().map(|p| p[1]).sum::<f64>() / 4.0,
            ];
            assert!((u - mid[0]).hypot(v - mid[1]) < 15.0, "{t:?}");
            assert!(t.visible > 0.0 && (0.6..1.7).contains(&c[2]), "{t:?}");
        }
    }

    #[test]
    fn the_object_images_have_the_objects_proportions() {
        let [cereal, coke] = object_images(1500.0).unwrap();
        assert_eq!((cereal.cols(), cereal.rows()), (128, 192));
        assert_eq!((coke.cols(), coke.rows()), (99, 183));
    }
}
