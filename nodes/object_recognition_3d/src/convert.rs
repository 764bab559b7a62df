//! The node's message conversions: a `sensor_msgs/PointCloud2` into a `pcl_sys::PointCloud`, a recognised
//! instance into an `objsearch_msgs/Detection`.

use pcl_sys::{Instance, PointCloud};
use rosrust_msg::{geometry_msgs, objsearch_msgs, sensor_msgs};

/// The x, y, z of every point of a little-endian `PointCloud2` with single `FLOAT32` `x`, `y` and `z` fields
/// (other fields are ignored), organised like the message (`height` rows of `width` points); fails naming what
/// is wrong with the message.
pub fn cloud_from_msg(msg: &sensor_msgs::PointCloud2) -> Result<PointCloud, String> {
    if msg.is_bigendian {
        return Err("big-endian point clouds are not supported".to_string());
    }
    let offset = |name: &str| -> Result<usize, String> {
        let field = msg.fields.iter().find(|f| f.name == name).ok_or_else(|| {
            let names: Vec<&str> = msg.fields.iter().map(|f| f.name.as_str()).collect();
            format!(
                "the cloud has no '{name}' field (fields: {})",
                names.join(" ")
            )
        })?;
        if field.datatype != sensor_msgs::PointField::FLOAT32 || field.count > 1 {
            return Err(format!(
                "field '{name}' is not a single FLOAT32 (datatype {}, count {})",
                field.datatype, field.count
            ));
        }
        let offset = field.offset as usize;
        if offset + 4 > msg.point_step as usize {
            return Err(format!(
                "field '{name}' at offset {offset} does not fit in a point of {} bytes",
                msg.point_step
            ));
        }
        Ok(offset)
    };
    let offsets = [offset("x")?, offset("y")?, offset("z")?];
    let (width, height) = (msg.width as usize, msg.height as usize);
    let (point_step, row_step) = (msg.point_step as usize, msg.row_step as usize);
    // Exactly height x row_step bytes (sensor_msgs/PointCloud2), each row holding its width x point_step.
    let row_bytes = width.checked_mul(point_step);
    if row_bytes.is_none_or(|b| row_step < b) {
        return Err(format!(
            "row_step {row_step} is shorter than width {width} x point_step {point_step}"
        ));
    }
    let needed = height.checked_mul(row_step).ok_or_else(|| {
        format!("height {height} x row_step {row_step} bytes is more than memory holds")
    })?;
    if msg.data.len() != needed {
        return Err(format!(
            "the cloud holds {} bytes of data, its {width} x {height} points need {needed}",
            msg.data.len()
        ));
    }
    let mut xyz = Vec::with_capacity(3 * width * height);
    for row in 0..height {
        for col in 0..width {
            let point = row * row_step + col * point_step;
            for offset in offsets {
                let bytes = &msg.data[point + offset..point + offset + 4];
                xyz.push(f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]));
            }
        }
    }
    PointCloud::new(xyz, None, msg.width, msg.height.max(1)).map_err(|e| e.to_string())
}

/// The centroid of a cloud's finite points (the origin of the detected object's frame), `None` without any.
pub fn centroid(cloud: &PointCloud) -> Option<[f32; 3]> {
    let finite: Vec<[f32; 3]> = cloud
        .points()
        .filter(|p| p.iter().all(|v| v.is_finite()))
        .collect();
    if finite.is_empty() {
        return None;
    }
    let n = finite.len() as f64;
    let sum = finite.iter().fold([0.0f64; 3], |s, p| {
        [
            s[0] + f64::from(p[0]),
            s[1] + f64::from(p[1]),
            s[2] + f64::from(p[2]),
        ]
    });
    Some(sum.map(|s| (s / n) as f32))
}

/// The unit quaternion (x, y, z, w) of a rotation matrix (Shepperd's method: the largest of the four
/// candidates' squares avoids dividing by a small number).
pub fn quaternion(r: [[f32; 3]; 3]) -> geometry_msgs::Quaternion {
    let r = r.map(|row| row.map(f64::from));
    let trace = r[0][0] + r[1][1] + r[2][2];
    let (x, y, z, w) = if trace > r[0][0].max(r[1][1]).max(r[2][2]) {
        let s = 2.0 * (1.0 + trace).sqrt();
        (
            (r[2][1] - r[1][2]) / s,
            (r[0][2] - r[2][0]) / s,
            (r[1][0] - r[0][1]) / s,
            s / 4.0,
        )
    } else if r[0][0] >= r[1][1] && r[0][0] >= r[2][2] {
        let s = 2.0 * (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt();
        (
            s / 4.0,
            (r[0][1] + r[1][0]) / s,
            (r[0][2] + r[2][0]) / s,
            (r[2][1] - r[1][2]) / s,
        )
    } else if r[1][1] >= r[2][2] {
        let s = 2.0 * (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt();
        (
            (r[0][1] + r[1][0]) / s,
            s / 4.0,
            (r[1][2] + r[2][1]) / s,
            (r[0][2] - r[2][0]) / s,
        )
    } else {
        let s = 2.0 * (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt();
        (
            (r[0][2] + r[2][0]) / s,
            (r[1][2] + r[2][1]) / s,
            s / 4.0,
            (r[1][0] - r[0][1]) / s,
        )
    };
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    geometry_msgs::Quaternion {
        x: x / norm,
        y: y / norm,
        z: z / norm,
        w: w / norm,
    }
}

/// What the detection says about the object, besides its pose.
pub struct Labels<'a> {
    /// `Detection.object_class`.
    pub object_class: &'a str,
    /// `Detection.instance_id` (may be empty).
    pub instance_id: &'a str,
    /// `Detection.detector`.
    pub detector: &'a str,
}

/// A detection of an accepted instance. The object's frame is the model's, moved to the model's centroid:
/// `pose_sensor` is the instance's rotation at the moved centroid. The sensor frame is a camera optical frame
/// (z forward, x right, y down), so `bearing` is `atan2(-x, z)`; `confidence` is the inlier fraction. There is
/// no map pose (`has_pose_map` false) and no image region.
pub fn detection(
    instance: &Instance,
    model_centroid: [f32; 3],
    labels: &Labels,
) -> objsearch_msgs::Detection {
    let (r, t, c) = (instance.rotation(), instance.translation(), model_centroid);
    let p: [f64; 3] =
        std::array::from_fn(|i| f64::from(r[i][0] * c[0] + r[i][1] * c[1] + r[i][2] * c[2] + t[i]));
    let pose_sensor = geometry_msgs::Pose {
        position: geometry_msgs::Point {
            x: p[0],
            y: p[1],
            z: p[2],
        },
        orientation: quaternion(r),
    };
    detection_at(&pose_sensor, instance.inlier_fraction, labels)
}

/// A detection of an object at `pose_sensor` in a camera optical frame (z forward, x right, y down:
/// `bearing` is `atan2(-x, z)`), without a map pose (`has_pose_map` false) or an image region.
pub fn detection_at(
    pose_sensor: &geometry_msgs::Pose,
    confidence: f32,
    labels: &Labels,
) -> objsearch_msgs::Detection {
    let p = &pose_sensor.position;
    let identity = geometry_msgs::Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    };
    objsearch_msgs::Detection {
        object_class: labels.object_class.to_string(),
        instance_id: labels.instance_id.to_string(),
        confidence,
        pose_sensor: pose_sensor.clone(),
        pose_map: geometry_msgs::Pose {
            position: geometry_msgs::Point::default(),
            orientation: identity,
        },
        has_pose_map: false,
        range: (p.x * p.x + p.y * p.y + p.z * p.z).sqrt() as f32,
        bearing: (-p.x).atan2(p.z) as f32,
        roi: sensor_msgs::RegionOfInterest::default(),
        detector: labels.detector.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(name: &str, offset: u32, datatype: u8) -> sensor_msgs::PointField {
        sensor_msgs::PointField {
            name: name.to_string(),
            offset,
            datatype,
            count: 1,
        }
    }

    /// A 2 x 2 cloud of points (x, y, z, rgb) with 16 bytes per point and 4 padding bytes per row.
    fn cloud_msg() -> sensor_msgs::PointCloud2 {
        let points = [
            [1.0f32, 2.0, 3.0],
            [f32::NAN, 0.0, 0.0],
            [-1.0, 0.5, 2.5],
            [0.25, -0.75, 1.0],
        ];
        let mut data = Vec::new();
        for (i, p) in points.iter().enumerate() {
            for v in p {
                data.extend_from_slice(&v.to_le_bytes());
            }
            data.extend_from_slice(&[9, 9, 9, 9]);
            if i % 2 == 1 {
                data.extend_from_slice(&[0; 4]);
            }
        }
        let f32_type = sensor_msgs::PointField::FLOAT32;
        sensor_msgs::PointCloud2 {
            header: Default::default(),
            height: 2,
            width: 2,
            fields: vec![
                field("x", 0, f32_type),
                field("y", 4, f32_type),
                field("z", 8, f32_type),
                field("rgb", 12, f32_type),
            ],
            is_bigendian: false,
            point_step: 16,
            row_step: 36,
            data,
            is_dense: false,
        }
    }

    #[test]
    fn point_cloud2_becomes_an_organised_cloud() {
        let cloud = cloud_from_msg(&cloud_msg()).unwrap();
        assert_eq!((cloud.width(), cloud.height()), (2, 2));
        let points: Vec<[f32; 3]> = cloud.points().collect();
        assert_eq!(points[0], [1.0, 2.0, 3.0]);
        assert!(points[1][0].is_nan());
        assert_eq!(points[2], [-1.0, 0.5, 2.5]);
        assert_eq!(points[3], [0.25, -0.75, 1.0]);
        assert_eq!(cloud.finite_len(), 3);
        let c = centroid(&cloud).unwrap();
        assert!((c[0] - 0.25 / 3.0).abs() < 1e-6 && (c[2] - 6.5 / 3.0).abs() < 1e-6);
    }

    #[test]
    fn malformed_point_clouds_are_errors_naming_the_problem() {
        let mut m = cloud_msg();
        m.fields.retain(|f| f.name != "z");
        let err = cloud_from_msg(&m).unwrap_err();
        assert_eq!(err, "the cloud has no 'z' field (fields: x y rgb)");

        let mut m = cloud_msg();
        m.fields[1].datatype = sensor_msgs::PointField::FLOAT64;
        assert!(cloud_from_msg(&m)
            .unwrap_err()
            .contains("field 'y' is not a single FLOAT32"));

        let mut m = cloud_msg();
        m.fields[2].offset = 14;
        assert!(cloud_from_msg(&m).unwrap_err().contains("does not fit"));

        let mut m = cloud_msg();
        m.data.truncate(50);
        assert_eq!(
            cloud_from_msg(&m).unwrap_err(),
            "the cloud holds 50 bytes of data, its 2 x 2 points need 72"
        );

        // Data longer than height x row_step is refused too (it used to be read as a prefix).
        let mut m = cloud_msg();
        m.data.extend_from_slice(&[0; 16]);
        assert_eq!(
            cloud_from_msg(&m).unwrap_err(),
            "the cloud holds 88 bytes of data, its 2 x 2 points need 72"
        );
        let mut m = cloud_msg();
        (m.width, m.height, m.row_step) = (u32::MAX, u32::MAX, u32::MAX);
        m.point_step = 1;
        m.fields.iter_mut().for_each(|f| f.offset = 0);
        assert!(cloud_from_msg(&m).unwrap_err().contains("does not fit"));
        m.point_step = 16;
        assert!(cloud_from_msg(&m).unwrap_err().contains("row_step"));

        let mut m = cloud_msg();
        m.row_step = 20;
        assert!(cloud_from_msg(&m).unwrap_err().contains("row_step 20"));

        let mut m = cloud_msg();
        m.is_bigendian = true;
        assert!(cloud_from_msg(&m).unwrap_err().contains("big-endian"));
    }

    #[test]
    fn an_empty_cloud_is_empty_not_an_error() {
        let mut m = cloud_msg();
        (m.width, m.height, m.row_step) = (0, 0, 0);
        m.data.clear();
        assert!(cloud_from_msg(&m).unwrap().is_empty());
    }

    #[test]
    fn quaternions_of_known_rotations() {
        let q = quaternion([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        assert_eq!((q.x, q.y, q.z, q.w), (0.0, 0.0, 0.0, 1.0));
        // 90 degrees about z.
        let q = quaternion([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!(q.x.abs() < 1e-9 && q.y.abs() < 1e-9);
        assert!((q.z - h).abs() < 1e-7 && (q.w - h).abs() < 1e-7);
        // 180 degrees about x (trace -1: the w-based formula would divide by zero).
        let q = quaternion([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]);
        assert!((q.x.abs() - 1.0).abs() < 1e-9 && q.w.abs() < 1e-9);
    }

    #[test]
    fn a_detection_sits_at_the_moved_model_centroid() {
        // The model moved by 90 degrees about the camera's z axis and 1 m forward.
        let instance = Instance {
            pose: [
                0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0,
            ],
            correspondences: 12,
            inlier_fraction: 0.97,
            accepted: true,
        };
        let labels = Labels {
            object_class: "milk_carton",
            instance_id: "milk",
            detector: "pcl_correspondence_grouping",
        };
        let d = detection(&instance, [0.5, 0.0, 0.0], &labels);
        let p = &d.pose_sensor.position;
        assert!(p.x.abs() < 1e-6 && (p.y - 0.5).abs() < 1e-6 && (p.z - 1.0).abs() < 1e-6);
        assert!((d.range - 1.25f32.sqrt()).abs() < 1e-6);
        assert!(d.bearing.abs() < 1e-6, "straight ahead");
        assert_eq!(d.confidence, 0.97);
        assert_eq!(
            (d.object_class.as_str(), d.instance_id.as_str()),
            ("milk_carton", "milk")
        );
        assert!(!d.has_pose_map);
        let d = detection(&instance, [0.0, 1.0, 0.0], &labels);
        // Moved to x = -1, z = 1: 45 degrees to the left.
        assert!((d.bearing - std::f32::consts::FRAC_PI_4).abs() < 1e-6);
    }
}
