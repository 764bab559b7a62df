//! The pinhole camera and where the sensors sit on the robot: `base_link → camera_link` (REP 103: x forward,
//! y left, z up; pitched down), `camera_link → camera_rgb_optical_frame` (z forward, x right, y down), and
//! `base_link → laser`.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::RgbdError;

/// Pinhole intrinsics without distortion; pixel (0, 0) is the centre of the top-left pixel (as ROS's
/// camera_info and OpenCV have it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Intrinsics {
    /// Image width (pixels).
    pub width: usize,
    /// Image height (pixels).
    pub height: usize,
    /// Focal lengths (pixels).
    pub fx: f64,
    /// Vertical focal length (pixels).
    pub fy: f64,
    /// Principal point (pixels).
    pub cx: f64,
    /// Principal point, vertical (pixels).
    pub cy: f64,
}

impl Intrinsics {
    /// A centred pinhole with these full fields of view (degrees), e.g. a Kinect's 640 × 480 at 58° × 45°.
    pub fn from_fov(
        width: usize,
        height: usize,
        hfov_deg: f64,
        vfov_deg: f64,
    ) -> Result<Intrinsics, RgbdError> {
        if width == 0 || height == 0 || width > 8192 || height > 8192 {
            return Err(RgbdError::Invalid(format!(
                "image size {width} x {height}: each side must be 1 to 8192 pixels"
            )));
        }
        for (what, fov) in [("horizontal", hfov_deg), ("vertical", vfov_deg)] {
            if !(fov.is_finite() && fov > 0.0 && fov < 170.0) {
                return Err(RgbdError::Invalid(format!(
                    "{what} field of view {fov}° must be in (0, 170)"
                )));
            }
        }
        Ok(Intrinsics {
            width,
            height,
            fx: width as f64 / 2.0 / (hfov_deg.to_radians() / 2.0).tan(),
            fy: height as f64 / 2.0 / (vfov_deg.to_radians() / 2.0).tan(),
            cx: (width as f64 - 1.0) / 2.0,
            cy: (height as f64 - 1.0) / 2.0,
        })
    }

    /// A Kinect-like camera: 640 × 480, 58° × 45°.
    pub fn kinect() -> Intrinsics {
        Intrinsics::from_fov(640, 480, 58.0, 45.0).expect("valid constants")
    }
}

/// The sensors' placement on the robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mount {
    /// `camera_link` in `base_link` (m).
    pub camera_xyz: [f64; 3],
    /// Downward pitch of `camera_link` (rad; positive looks down).
    pub camera_pitch: f64,
    /// The laser's frame in `base_link` (m); it scans the horizontal plane at that height.
    pub laser_xyz: [f64; 3],
}

impl Default for Mount {
    /// A camera 1.2 m up, 0.1 m ahead of the base's centre, pitched 0.45 rad (26°) down, so that from the
    /// kitchen's viewpoints (0.5 m from a table's edge) it sees the table top; a laser 0.3 m up, 0.2 m ahead.
    fn default() -> Mount {
        Mount {
            camera_xyz: [0.1, 0.0, 1.2],
            camera_pitch: 0.45,
            laser_xyz: [0.2, 0.0, 0.3],
        }
    }
}

impl Mount {
    /// `base_link ← camera_link`.
    pub fn base_to_camera_link(&self) -> Isometry3<f64> {
        let [x, y, z] = self.camera_xyz;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), self.camera_pitch),
        )
    }

    /// `base_link ← laser`.
    pub fn base_to_laser(&self) -> Isometry3<f64> {
        let [x, y, z] = self.laser_xyz;
        Isometry3::translation(x, y, z)
    }

    /// `map ← camera_rgb_optical_frame` for the base at planar pose (x, y, yaw) in the map.
    pub fn optical_in_map(&self, x: f64, y: f64, yaw: f64) -> Isometry3<f64> {
        base_in_map(x, y, yaw) * self.base_to_camera_link() * camera_link_to_optical()
    }
}

/// `camera_link ← camera_rgb_optical_frame`: optical z is camera x, optical x is −camera y, optical y is
/// −camera z (REP 103's optical frame convention).
pub fn camera_link_to_optical() -> Isometry3<f64> {
    let m = Matrix3::new(0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, -1.0, 0.0);
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)),
    )
}

/// `map ← base_link` for a planar pose.
pub fn base_in_map(x: f64, y: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    #[test]
    fn kinect_intrinsics_have_the_stated_field_of_view() {
        let k = Intrinsics::kinect();
        assert!(((2.0 * (320.0 / k.fx).atan()).to_degrees() - 58.0).abs() < 1e-9);
        assert!((k.fy - 240.0 / 22.5f64.to_radians().tan()).abs() < 1e-9);
        assert_eq!((k.cx, k.cy), (319.5, 239.5));
        let err = Intrinsics::from_fov(640, 0, 58.0, 45.0).unwrap_err();
        assert!(err.to_string().contains("640 x 0"), "{err}");
    }

    #[test]
    fn the_optical_frame_looks_forward_and_down_with_y_down() {
        let mount = Mount {
            camera_pitch: 0.0,
            ..Mount::default()
        };
        let t = mount.optical_in_map(1.0, 2.0, std::f64::consts::FRAC_PI_2);
        // Optical +z (forward) of a base facing +y in the map is map +y; optical +y (down) is map −z;
        // optical +x (right) is map +x.
        let ahead = t * Point3::new(0.0, 0.0, 1.0) - t * Point3::origin();
        assert!(
            (ahead - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12,
            "{ahead}"
        );
        let down = t * Point3::new(0.0, 1.0, 0.0) - t * Point3::origin();
        assert!(
            (down - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12,
            "{down}"
        );
        let right = t * Point3::new(1.0, 0.0, 0.0) - t * Point3::origin();
        assert!(
            (right - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-12,
            "{right}"
        );
        let pitched = Mount::default().optical_in_map(0.0, 0.0, 0.0);
        let ahead = pitched * Point3::new(0.0, 0.0, 1.0) - pitched * Point3::origin();
        assert!(ahead.z < -0.4 && ahead.x > 0.8, "pitched down: {ahead}");
    }
}
