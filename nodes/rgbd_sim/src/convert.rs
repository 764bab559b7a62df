//! rgbdsim's frames, scans and transforms as ROS messages, and the map message as a grid.

use nalgebra::Isometry3;
use rgbdsim::cloud::{xyzrgb_bytes, FIELD_OFFSETS, POINT_STEP};
use rgbdsim::{Frame, Intrinsics, LaserConfig};
use rosrust_msg::{geometry_msgs, sensor_msgs, std_msgs};

/// The colour image (rgb8).
pub fn rgb_image(frame: &Frame, header: &std_msgs::Header) -> sensor_msgs::Image {
    let k = &frame.intrinsics;
    sensor_msgs::Image {
        header: header.clone(),
        height: k.height as u32,
        width: k.width as u32,
        encoding: "rgb8".into(),
        is_bigendian: 0,
        step: 3 * k.width as u32,
        data: frame.rgb.clone(),
    }
}

/// The depth image (32FC1, metres, NaN where there is no reading), little-endian.
pub fn depth_image(frame: &Frame, header: &std_msgs::Header) -> sensor_msgs::Image {
    let k = &frame.intrinsics;
    sensor_msgs::Image {
        header: header.clone(),
        height: k.height as u32,
        width: k.width as u32,
        encoding: "32FC1".into(),
        is_bigendian: 0,
        step: 4 * k.width as u32,
        data: frame.depth.iter().flat_map(|z| z.to_le_bytes()).collect(),
    }
}

/// The camera's calibration: a distortion-free pinhole (plumb_bob with zero coefficients).
pub fn camera_info(k: &Intrinsics, header: &std_msgs::Header) -> sensor_msgs::CameraInfo {
    sensor_msgs::CameraInfo {
        header: header.clone(),
        height: k.height as u32,
        width: k.width as u32,
        distortion_model: "plumb_bob".into(),
        D: vec![0.0; 5],
        K: [k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0],
        R: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        P: [
            k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0,
        ],
        binning_x: 0,
        binning_y: 0,
        roi: sensor_msgs::RegionOfInterest::default(),
    }
}

/// The organised XYZRGB cloud (PCL's PointXYZRGB layout).
pub fn cloud(frame: &Frame, header: &std_msgs::Header) -> sensor_msgs::PointCloud2 {
    let k = &frame.intrinsics;
    sensor_msgs::PointCloud2 {
        header: header.clone(),
        height: k.height as u32,
        width: k.width as u32,
        fields: FIELD_OFFSETS
            .iter()
            .map(|&(name, offset)| sensor_msgs::PointField {
                name: name.into(),
                offset: offset as u32,
                datatype: sensor_msgs::PointField::FLOAT32,
                count: 1,
            })
            .collect(),
        is_bigendian: false,
        point_step: POINT_STEP as u32,
        row_step: (POINT_STEP * k.width) as u32,
        data: xyzrgb_bytes(frame),
        is_dense: false,
    }
}

/// The laser scan; `period` is the time between scans (s).
pub fn scan(
    config: &LaserConfig,
    ranges: Vec<f32>,
    period: f64,
    header: &std_msgs::Header,
) -> sensor_msgs::LaserScan {
    sensor_msgs::LaserScan {
        header: header.clone(),
        angle_min: config.angle_min as f32,
        angle_max: config.angle_max as f32,
        angle_increment: config.angle_increment() as f32,
        time_increment: 0.0,
        scan_time: period as f32,
        range_min: config.range_min as f32,
        range_max: config.range_max as f32,
        ranges,
        intensities: Vec::new(),
    }
}

/// A transform `parent ← child`, stamped now (its quaternion with w ≥ 0).
pub fn transform(parent: &str, child: &str, t: &Isometry3<f64>) -> geometry_msgs::TransformStamped {
    let v = t.translation.vector;
    let q = if t.rotation.w < 0.0 {
        -t.rotation.into_inner()
    } else {
        t.rotation.into_inner()
    };
    geometry_msgs::TransformStamped {
        header: node_support::header(parent),
        child_frame_id: child.into(),
        transform: geometry_msgs::Transform {
            translation: geometry_msgs::Vector3 {
                x: v.x,
                y: v.y,
                z: v.z,
            },
            rotation: geometry_msgs::Quaternion {
                x: q.i,
                y: q.j,
                z: q.k,
                w: q.w,
            },
        },
    }
}
