//! The detection script: a YAML file listing the DetectionArray messages to publish, in order.
//!
//! ```yaml
//! frame_id: camera_rgb_optical_frame      # sensor frame of every array
//! arrays:
//!   - searched: [coke, cereal]             # what the detector looked for
//!     sensor_pose_map: [1.05, 0.5, 1.5708] # optional: sensor x, y in `map`, the heading it looks along
//!     detections:
//!       - {object_class: sodacan, instance_id: coke, confidence: 0.9, detector: sim,
//!          position_sensor: [0.1, -0.05, 1.6], position_map: [2.0, 2.4, 0.78],   # position_map optional
//!          range: 1.61, bearing: -0.06, roi: [300, 200, 40, 80]}                  # roi optional
//! ```

use rosrust_msg::{geometry_msgs, objsearch_msgs, sensor_msgs, std_msgs};
use std::path::Path;

/// A whole script file.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Script {
    frame_id: String,
    arrays: Vec<ArrayEntry>,
}

/// One DetectionArray of the script.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ArrayEntry {
    #[serde(default)]
    searched: Vec<String>,
    #[serde(default)]
    sensor_pose_map: Option<[f64; 3]>,
    #[serde(default)]
    detections: Vec<DetectionEntry>,
}

/// One Detection of the script.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct DetectionEntry {
    object_class: String,
    #[serde(default)]
    instance_id: String,
    confidence: f32,
    detector: String,
    position_sensor: [f64; 3],
    #[serde(default)]
    position_map: Option<[f64; 3]>,
    range: f32,
    bearing: f32,
    #[serde(default)]
    roi: Option<[u32; 4]>,
}

/// Reads a script and turns it into the messages to publish (header stamps left zero: rosrust stamps them at
/// send time). Errors name the file and, for syntax errors, the line.
pub fn load(path: &Path) -> Result<Vec<objsearch_msgs::DetectionArray>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn parse(text: &str) -> Result<Vec<objsearch_msgs::DetectionArray>, String> {
    let script: Script = serde_yaml::from_str(text).map_err(|e| e.to_string())?;
    if script.arrays.is_empty() {
        return Err("arrays is empty: nothing to publish".into());
    }
    script
        .arrays
        .into_iter()
        .enumerate()
        .map(|(i, a)| to_message(a, &script.frame_id).map_err(|e| format!("arrays[{i}]: {e}")))
        .collect()
}

fn to_message(entry: ArrayEntry, frame_id: &str) -> Result<objsearch_msgs::DetectionArray, String> {
    let detections = entry
        .detections
        .into_iter()
        .enumerate()
        .map(|(j, d)| {
            if !(0.0..=1.0).contains(&d.confidence) {
                return Err(format!(
                    "detections[{j}]: confidence must be in [0, 1], got {}",
                    d.confidence
                ));
            }
            Ok(objsearch_msgs::Detection {
                object_class: d.object_class,
                instance_id: d.instance_id,
                confidence: d.confidence,
                pose_sensor: point_pose(d.position_sensor),
                pose_map: d.position_map.map_or_else(Default::default, point_pose),
                has_pose_map: d.position_map.is_some(),
                range: d.range,
                bearing: d.bearing,
                roi: d.roi.map_or_else(Default::default, |[x, y, w, h]| {
                    sensor_msgs::RegionOfInterest {
                        x_offset: x,
                        y_offset: y,
                        width: w,
                        height: h,
                        do_rectify: false,
                    }
                }),
                detector: d.detector,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(objsearch_msgs::DetectionArray {
        header: std_msgs::Header {
            frame_id: frame_id.to_string(),
            ..Default::default()
        },
        sensor_pose_map: entry
            .sensor_pose_map
            .map_or_else(Default::default, |[x, y, yaw]| {
                node_support::sensor_pose_msg(frame_id, gridmap::Pose2 { x, y, yaw })
            }),
        has_sensor_pose_map: entry.sensor_pose_map.is_some(),
        searched: entry.searched,
        detections,
    })
}

/// A pose at `p`, not turned.
fn point_pose(p: [f64; 3]) -> geometry_msgs::Pose {
    geometry_msgs::Pose {
        position: geometry_msgs::Point {
            x: p[0],
            y: p[1],
            z: p[2],
        },
        orientation: geometry_msgs::Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "frame_id: cam
arrays:
  - searched: [coke, cereal]
    sensor_pose_map: [1.0, 2.0, 3.14159265]
    detections:
      - {object_class: sodacan, instance_id: coke, confidence: 0.9, detector: sim,
         position_sensor: [0.1, 0.0, 1.6], position_map: [2.0, 2.4, 0.8], range: 1.6, bearing: -0.06,
         roi: [1, 2, 3, 4]}
  - searched: [coke]
";

    #[test]
    fn parses_arrays_in_order() {
        let msgs = parse(GOOD).unwrap();
        assert_eq!(msgs.len(), 2);
        let first = &msgs[0];
        assert_eq!(first.header.frame_id, "cam");
        assert!(first.has_sensor_pose_map);
        assert!((first.sensor_pose_map.orientation.z - 1.0).abs() < 1e-6);
        let d = &first.detections[0];
        assert_eq!(
            (d.instance_id.as_str(), d.detector.as_str()),
            ("coke", "sim")
        );
        assert!(d.has_pose_map && d.pose_map.position.y == 2.4);
        assert_eq!((d.roi.x_offset, d.roi.height), (1, 4));
        assert_eq!(msgs[1].searched, ["coke"]);
        assert!(msgs[1].detections.is_empty() && !msgs[1].has_sensor_pose_map);
    }

    #[test]
    fn bad_scripts_say_where() {
        let err = parse(&GOOD.replace("confidence: 0.9", "confidence: 1.9")).unwrap_err();
        assert!(
            err.contains("arrays[0]: detections[0]: confidence"),
            "{err}"
        );
        let err = parse(&GOOD.replace("bearing", "bearings")).unwrap_err();
        assert!(err.contains("bearings") && err.contains("line"), "{err}");
        assert!(parse("frame_id: cam\narrays: []\n")
            .unwrap_err()
            .contains("nothing to publish"));
    }
}
