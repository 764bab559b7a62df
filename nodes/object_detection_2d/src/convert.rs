//! Messages in and out: registered depth images as metres, camera_info as a pinhole, one located object as an
//! `objsearch_msgs/Detection`, a BGR `Mat` as a `sensor_msgs/Image`.

use nalgebra::{Isometry3, Point3};
use opencv::core::Mat;
use opencv::prelude::*;
use rosrust_msg::{geometry_msgs, objsearch_msgs, sensor_msgs, std_msgs};
use vision2d::{locate, median_depth, ObjectModel, Pinhole};
use vision2d_cv::detect::Located;

/// The detector name in every detection.
pub const DETECTOR: &str = "brief_homography_colour";

/// A registered depth image in metres, row-major `width × height`.
#[derive(Debug)]
pub struct Depth {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Metres, NaN (or 0) where there is no reading.
    pub metres: Vec<f32>,
}

/// Converts a depth image message (32FC1 metres or 16UC1 millimetres, little-endian); fails naming the
/// problem.
pub fn depth(msg: &sensor_msgs::Image) -> Result<Depth, String> {
    let bytes = match msg.encoding.as_str() {
        "32FC1" => 4,
        "16UC1" => 2,
        other => return Err(format!("depth encoding {other:?} is not 32FC1 or 16UC1")),
    };
    if msg.is_bigendian != 0 {
        return Err("big-endian depth images are not supported".into());
    }
    let (w, h, step) = (msg.width as usize, msg.height as usize, msg.step as usize);
    if w == 0 || h == 0 || step < w * bytes || msg.data.len() < step * (h - 1) + w * bytes {
        return Err(format!(
            "depth image {w}x{h} with step {step} and {} bytes is malformed",
            msg.data.len()
        ));
    }
    let mut metres = Vec::with_capacity(w * h);
    for y in 0..h {
        let row = &msg.data[y * step..y * step + w * bytes];
        if bytes == 4 {
            metres.extend(
                row.chunks_exact(4)
                    .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            );
        } else {
            metres.extend(
                row.chunks_exact(2)
                    .map(|b| u16::from_le_bytes([b[0], b[1]]) as f32 / 1000.0),
            );
        }
    }
    Ok(Depth {
        width: w,
        height: h,
        metres,
    })
}

/// The pinhole of a camera_info message; fails when its focal lengths are not positive and finite.
pub fn pinhole(msg: &sensor_msgs::CameraInfo) -> Result<Pinhole, String> {
    let k = msg.K;
    let p = Pinhole {
        fx: k[0],
        fy: k[4],
        cx: k[2],
        cy: k[5],
    };
    if [p.fx, p.fy].iter().all(|f| f.is_finite() && *f > 0.0)
        && p.cx.is_finite()
        && p.cy.is_finite()
    {
        Ok(p)
    } else {
        Err(format!("camera_info K {k:?} has no usable focal lengths"))
    }
}

/// The median registered depth over the central half of the located quadrilateral's bounding box (`None`
/// without a depth image of the frame's size or without a valid reading there).
pub fn face_depth(
    depth: Option<&Depth>,
    corners: &[[f64; 2]; 4],
    width: usize,
    height: usize,
) -> Option<f64> {
    let d = depth.filter(|d| d.width == width && d.height == height)?;
    let (cx, cy) = (
        corners.iter().map(|c| c[0]).sum::<f64>() / 4.0,
        corners.iter().map(|c| c[1]).sum::<f64>() / 4.0,
    );
    let hw = corners
        .iter()
        .map(|c| (c[0] - cx).abs())
        .fold(0.0, f64::max)
        / 2.0;
    let hh = corners
        .iter()
        .map(|c| (c[1] - cy).abs())
        .fold(0.0, f64::max)
        / 2.0;
    let clamp = |v: f64, max: usize| (v.max(0.0) as usize).min(max - 1);
    let (u0, u1) = (clamp(cx - hw, width), clamp(cx + hw, width));
    let (v0, v1) = (clamp(cy - hh, height), clamp(cy + hh, height));
    median_depth((v0..=v1).flat_map(|v| (u0..=u1).map(move |u| d.metres[v * width + u])))
}

/// A pose message from an isometry.
pub fn pose(p: &Isometry3<f64>) -> geometry_msgs::Pose {
    let v = p.translation.vector;
    let q = p.rotation;
    geometry_msgs::Pose {
        position: geometry_msgs::Point {
            x: v.x,
            y: v.y,
            z: v.z,
        },
        orientation: geometry_msgs::Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        },
    }
}

/// One located object as a detection: class and instance from its model, the confidence, the bounding box of
/// its corners as the roi, its centre from the depth (or its known width) in the sensor frame, and in the map
/// when `sensor_in_map` is known. `None` when neither depth nor size gives a distance.
pub fn detection(
    model: &ObjectModel,
    located: &Located,
    camera: &Pinhole,
    face_depth: Option<f64>,
    size: (usize, usize),
    sensor_in_map: Option<&Isometry3<f64>>,
) -> Option<objsearch_msgs::Detection> {
    let d = &model.description;
    let position = locate(
        camera,
        &located.corners,
        d.size_m[0],
        d.size_m[2],
        face_depth,
    )?;
    let [x, y, z] = position.xyz;
    let in_sensor = Isometry3::translation(x, y, z);
    let clamp = |v: f64, max: usize| v.round().clamp(0.0, max as f64) as u32;
    let (x0, x1) = located
        .corners
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            (a.min(c[0]), b.max(c[0]))
        });
    let (y0, y1) = located
        .corners
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            (a.min(c[1]), b.max(c[1]))
        });
    let (left, top) = (clamp(x0, size.0), clamp(y0, size.1));
    let in_map = sensor_in_map.map(|t| {
        let p = t * Point3::new(x, y, z);
        Isometry3::translation(p.x, p.y, p.z)
    });
    Some(objsearch_msgs::Detection {
        object_class: d.class.clone(),
        instance_id: d.name.clone(),
        confidence: located.confidence as f32,
        pose_sensor: pose(&in_sensor),
        pose_map: in_map
            .as_ref()
            .map_or_else(|| pose(&Isometry3::identity()), pose),
        has_pose_map: in_map.is_some(),
        range: position.range() as f32,
        bearing: position.bearing() as f32,
        roi: sensor_msgs::RegionOfInterest {
            x_offset: left,
            y_offset: top,
            width: clamp(x1, size.0).saturating_sub(left),
            height: clamp(y1, size.1).saturating_sub(top),
            do_rectify: false,
        },
        detector: DETECTOR.into(),
    })
}

/// A BGR `Mat` as a bgr8 image message.
pub fn image(bgr: &Mat, header: &std_msgs::Header) -> Result<sensor_msgs::Image, String> {
    let data = bgr.data_bytes().map_err(|e| e.to_string())?.to_vec();
    Ok(sensor_msgs::Image {
        header: header.clone(),
        height: bgr.rows() as u32,
        width: bgr.cols() as u32,
        encoding: "bgr8".into(),
        is_bigendian: 0,
        step: 3 * bgr.cols() as u32,
        data,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_images_in_both_encodings() {
        let mut msg = sensor_msgs::Image {
            width: 2,
            height: 1,
            step: 8,
            encoding: "32FC1".into(),
            data: [1.5f32, f32::NAN]
                .iter()
                .flat_map(|v| v.to_le_bytes())
                .collect(),
            ..Default::default()
        };
        let d = depth(&msg).unwrap();
        assert_eq!(d.metres[0], 1.5);
        assert!(d.metres[1].is_nan());
        msg.encoding = "16UC1".into();
        msg.step = 4;
        msg.data = [1500u16, 0].iter().flat_map(|v| v.to_le_bytes()).collect();
        assert_eq!(depth(&msg).unwrap().metres, vec![1.5, 0.0]);
        msg.step = 3;
        assert!(depth(&msg).unwrap_err().contains("malformed"));
        msg.encoding = "rgb8".into();
        assert!(depth(&msg).unwrap_err().contains("rgb8"));
    }
}
