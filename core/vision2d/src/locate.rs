//! Where a located object is in 3D, in the camera's optical frame (x right, y down, z forward): from the
//! registered depth under its image region or, without depth, from its known physical size; and the range and
//! bearing planners use (paper B's Eq. 16).

/// A pinhole camera's intrinsics (pixels), as in `sensor_msgs/CameraInfo`'s K.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pinhole {
    /// Focal length along x.
    pub fx: f64,
    /// Focal length along y.
    pub fy: f64,
    /// Principal point x.
    pub cx: f64,
    /// Principal point y.
    pub cy: f64,
}

/// How a position was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RangeSource {
    /// The median registered depth over the object's face.
    Depth,
    /// The object's known width against its width in the image.
    KnownSize,
}

/// The object's centre in the optical frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Position {
    /// x, y, z (m).
    pub xyz: [f64; 3],
    /// Where its distance came from.
    pub source: RangeSource,
}

impl Position {
    /// Distance from the sensor origin (m).
    pub fn range(&self) -> f64 {
        let [x, y, z] = self.xyz;
        (x * x + y * y + z * z).sqrt()
    }

    /// Horizontal angle from the optical axis, counter-clockwise (leftwards) positive (rad).
    pub fn bearing(&self) -> f64 {
        (-self.xyz[0]).atan2(self.xyz[2])
    }
}

/// The median of the finite, positive values (`None` when there is none).
pub fn median_depth(values: impl IntoIterator<Item = f32>) -> Option<f64> {
    let mut v: Vec<f32> = values
        .into_iter()
        .filter(|d| d.is_finite() && *d > 0.0)
        .collect();
    if v.is_empty() {
        return None;
    }
    let mid = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable_by(mid, f32::total_cmp);
    Some(*m as f64)
}

/// The centre of an object whose face (`corners` in the image, its physical width `face_width_m`, its centre
/// `depth_m / 2` behind the face) is seen at `face_depth` (m, along the optical axis; `None`: no valid depth,
/// so the distance comes from the face's apparent width). `None` when neither gives a distance.
pub fn locate(
    camera: &Pinhole,
    corners: &[[f64; 2]; 4],
    face_width_m: f64,
    depth_m: f64,
    face_depth: Option<f64>,
) -> Option<Position> {
    let u = corners.iter().map(|c| c[0]).sum::<f64>() / 4.0;
    let v = corners.iter().map(|c| c[1]).sum::<f64>() / 4.0;
    let (z, source) = match face_depth {
        Some(z) if z.is_finite() && z > 0.0 => (z, RangeSource::Depth),
        _ => {
            // Apparent width: the mean length of the top and bottom edges.
            let edge = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
            let pixels = 0.5 * (edge(corners[0], corners[1]) + edge(corners[3], corners[2]));
            if pixels.is_nan() || pixels <= 1.0 {
                return None;
            }
            (camera.fx * face_width_m / pixels, RangeSource::KnownSize)
        }
    };
    let ray = [
        (u - camera.cx) / camera.fx,
        (v - camera.cy) / camera.fy,
        1.0,
    ];
    let face = ray.map(|r| r * z);
    let norm = (ray[0] * ray[0] + ray[1] * ray[1] + 1.0).sqrt();
    let behind = 0.5 * depth_m / norm;
    Some(Position {
        xyz: [
            face[0] + ray[0] * behind,
            face[1] + ray[1] * behind,
            face[2] + behind,
        ],
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const CAMERA: Pinhole = Pinhole {
        fx: 525.0,
        fy: 525.0,
        cx: 319.5,
        cy: 239.5,
    };

    /// The image corners of a fronto-parallel face `w` m wide and `h` m high centred at (x, y, z).
    fn face(x: f64, y: f64, z: f64, w: f64, h: f64) -> [[f64; 2]; 4] {
        let p = |a: f64, b: f64| [CAMERA.cx + CAMERA.fx * a / z, CAMERA.cy + CAMERA.fy * b / z];
        [
            p(x - w / 2.0, y - h / 2.0),
            p(x + w / 2.0, y - h / 2.0),
            p(x + w / 2.0, y + h / 2.0),
            p(x - w / 2.0, y + h / 2.0),
        ]
    }

    #[test]
    fn depth_and_known_size_agree_on_a_fronto_parallel_face() {
        let corners = face(0.3, -0.1, 1.5, 0.19, 0.27);
        let by_depth = locate(&CAMERA, &corners, 0.19, 0.0, Some(1.5)).unwrap();
        let by_size = locate(&CAMERA, &corners, 0.19, 0.0, None).unwrap();
        assert_eq!(by_depth.source, RangeSource::Depth);
        assert_eq!(by_size.source, RangeSource::KnownSize);
        for p in [by_depth, by_size] {
            let e: f64 = (0..3)
                .map(|i| (p.xyz[i] - [0.3, -0.1, 1.5][i]).powi(2))
                .sum();
            assert!(e.sqrt() < 1e-9, "{p:?}");
        }
        assert!(by_depth.bearing() < 0.0, "right of the axis is clockwise");
        assert!((by_depth.range() - (0.09f64 + 0.01 + 2.25).sqrt()).abs() < 1e-9);
    }

    #[test]
    fn the_centre_lies_half_the_depth_behind_the_face() {
        let corners = face(0.0, 0.0, 1.0, 0.2, 0.2);
        let p = locate(&CAMERA, &corners, 0.2, 0.07, Some(1.0)).unwrap();
        assert!((p.xyz[2] - 1.035).abs() < 1e-9, "{p:?}");
        assert!(locate(&CAMERA, &[[5.0, 5.0]; 4], 0.2, 0.0, None).is_none());
    }

    #[test]
    fn the_median_ignores_missing_depth() {
        assert_eq!(median_depth([f32::NAN, 2.0, 1.0, 0.0, 3.0]), Some(2.0));
        assert_eq!(median_depth([f32::NAN, -1.0]), None);
    }
}
