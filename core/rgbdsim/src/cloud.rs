//! A rendered frame as an organised XYZRGB point cloud in PCL's `PointXYZRGB` memory layout, which is what a
//! sensor_msgs/PointCloud2 of a Kinect (`camera/depth_registered/points`) carries.

use crate::render::Frame;

/// Bytes per point: x, y, z (float32 at 0, 4, 8), padding, rgb (float32 at 16), padding to 32.
pub const POINT_STEP: usize = 32;
/// Byte offsets of the fields `x`, `y`, `z` and `rgb`, each one float32.
pub const FIELD_OFFSETS: [(&str, usize); 4] = [("x", 0), ("y", 4), ("z", 8), ("rgb", 16)];

/// The frame's points in the optical frame, row by row (width × height points, NaN where the depth is
/// missing), little-endian; `rgb` packs the colour as PCL does, `0x00RRGGBB` reinterpreted as a float32.
pub fn xyzrgb_bytes(frame: &Frame) -> Vec<u8> {
    let k = &frame.intrinsics;
    let mut out = vec![0u8; k.width * k.height * POINT_STEP];
    for v in 0..k.height {
        for u in 0..k.width {
            let i = v * k.width + u;
            let xyz = frame.point(u, v).unwrap_or([f32::NAN; 3]);
            let o = i * POINT_STEP;
            for (j, c) in xyz.iter().enumerate() {
                out[o + 4 * j..o + 4 * j + 4].copy_from_slice(&c.to_le_bytes());
            }
            let (r, g, b) = (frame.rgb[3 * i], frame.rgb[3 * i + 1], frame.rgb[3 * i + 2]);
            let packed = (r as u32) << 16 | (g as u32) << 8 | b as u32;
            out[o + 16..o + 20].copy_from_slice(&packed.to_le_bytes());
        }
    }
    out
}
