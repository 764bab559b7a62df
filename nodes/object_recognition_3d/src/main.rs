//! `object_recognition_3d`: the papers' perception as a ROS node, 3D keypoint recognition on point clouds
//! through the Point Cloud Library (`pcl_sys::recognize`: correspondence grouping, ICP, inlier check).
//!
//! Usage: `object_recognition_3d _model:=MODEL.pcd [_object_class:=NAME] [_instance_id:=ID]
//! [_<parameter>:=VALUE ...]`, where the parameters are the fields of `pcl_sys::RecognitionParams`
//! (`_hough_threshold:=5`, `_min_inlier_fraction:=0.9`, ...; the defaults are PCL's tutorial on its milk scene).
//! `~object_class` defaults (also when empty) to the model file's stem. At start the model is recognised in itself, which checks
//! the parameters (an invalid one ends the node with status 1).
//!
//! Subscribes `points` (sensor_msgs/PointCloud2 with FLOAT32 x, y, z, in a camera optical frame; queue of one,
//! so a slow recognition skips readings instead of lagging). Publishes, for every reading, `detections`
//! (objsearch_msgs/DetectionArray, the reading's header; `searched` holds `~instance_id`, or the class when it is
//! empty): one detection per accepted instance, at the moved model's centroid, with the inlier fraction as
//! confidence. A reading that cannot be used (malformed, no finite point) is reported and not answered, since
//! an empty answer would say the object is absent.

mod convert;

use std::path::Path;
use std::process::ExitCode;

use pcl_sys::{recognize, PointCloud, RecognitionParams};
use rosrust_msg::{geometry_msgs, objsearch_msgs, sensor_msgs};

use convert::{centroid, cloud_from_msg, detection, Labels};

/// The detector name in every detection.
const DETECTOR: &str = "pcl_correspondence_grouping";

fn main() -> ExitCode {
    node_support::run("object_recognition_3d", run)
}

/// A count parameter: a positive whole number.
fn count(name: &str, default: u32) -> Result<u32, String> {
    let v = node_support::positive(name, f64::from(default))?;
    if v.fract() == 0.0 && v <= f64::from(u32::MAX) {
        Ok(v as u32)
    } else {
        Err(format!("parameter {name} must be a whole number, got {v}"))
    }
}

/// A length, a threshold or a fraction: a positive number.
fn real(name: &str, default: f32) -> Result<f32, String> {
    node_support::positive(name, f64::from(default)).map(|v| v as f32)
}

/// The recognition parameters from the private parameters of the same names.
fn params() -> Result<RecognitionParams, String> {
    let d = RecognitionParams::default();
    Ok(RecognitionParams {
        normal_neighbours: count("~normal_neighbours", d.normal_neighbours)?,
        model_sampling_radius: real("~model_sampling_radius", d.model_sampling_radius)?,
        scene_sampling_radius: real("~scene_sampling_radius", d.scene_sampling_radius)?,
        descriptor_radius: real("~descriptor_radius", d.descriptor_radius)?,
        max_descriptor_distance_squared: real(
            "~max_descriptor_distance_squared",
            d.max_descriptor_distance_squared,
        )?,
        reference_frame_radius: real("~reference_frame_radius", d.reference_frame_radius)?,
        hough_bin_size: real("~hough_bin_size", d.hough_bin_size)?,
        hough_threshold: real("~hough_threshold", d.hough_threshold)?,
        icp_max_iterations: count("~icp_max_iterations", d.icp_max_iterations)?,
        icp_max_correspondence_distance: real(
            "~icp_max_correspondence_distance",
            d.icp_max_correspondence_distance,
        )?,
        inlier_distance: real("~inlier_distance", d.inlier_distance)?,
        min_inlier_fraction: real("~min_inlier_fraction", d.min_inlier_fraction)?,
    })
}

/// The model and what a detection of it says.
struct Detector {
    model: PointCloud,
    model_centroid: [f32; 3],
    params: RecognitionParams,
    object_class: String,
    instance_id: String,
}

impl Detector {
    /// The answer to one reading.
    fn detect(
        &self,
        msg: &sensor_msgs::PointCloud2,
    ) -> Result<objsearch_msgs::DetectionArray, String> {
        let scene = cloud_from_msg(msg)?;
        let found = recognize(&self.model, &scene, &self.params).map_err(|e| e.to_string())?;
        let labels = Labels {
            object_class: &self.object_class,
            instance_id: &self.instance_id,
            detector: DETECTOR,
        };
        let detections: Vec<objsearch_msgs::Detection> = found
            .accepted()
            .map(|i| detection(i, self.model_centroid, &labels))
            .collect();
        rosrust::ros_info!(
            "object_recognition_3d: {} of {} hypotheses accepted, {} scene keypoints, {} correspondences, {:.2} s",
            detections.len(),
            found.instances.len(),
            found.scene_keypoints,
            found.correspondences,
            found.total_time().as_secs_f64()
        );
        let searched = if self.instance_id.is_empty() {
            &self.object_class
        } else {
            &self.instance_id
        };
        Ok(objsearch_msgs::DetectionArray {
            header: msg.header.clone(),
            sensor_pose_map: geometry_msgs::Pose {
                position: geometry_msgs::Point::default(),
                orientation: geometry_msgs::Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                    w: 1.0,
                },
            },
            has_sensor_pose_map: false,
            searched: vec![searched.clone()],
            detections,
        })
    }
}

fn run() -> Result<(), String> {
    node_support::init("object_recognition_3d")?;
    let model_path = node_support::string("~model", "");
    if model_path.is_empty() {
        return Err(
            "the private parameter ~model (the model's PCD file) is not set: run with _model:=MODEL.pcd"
                .to_string(),
        );
    }
    let model =
        PointCloud::read_pcd(&model_path).map_err(|e| format!("cannot read the model: {e}"))?;
    let model_centroid =
        centroid(&model).ok_or_else(|| format!("the model {model_path} has no finite point"))?;
    let stem = Path::new(&model_path)
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let params = params()?;
    let itself = recognize(&model, &model, &params).map_err(|e| {
        format!("the model {model_path} cannot be recognised with these parameters: {e}")
    })?;
    if itself.accepted().next().is_none() {
        rosrust::ros_warn!(
            "object_recognition_3d: the model {model_path} is not found even in itself with these parameters"
        );
    }
    let detector = Detector {
        model,
        model_centroid,
        params,
        object_class: Some(node_support::string("~object_class", ""))
            .filter(|class| !class.is_empty())
            .unwrap_or(stem),
        instance_id: node_support::string("~instance_id", ""),
    };
    rosrust::ros_info!(
        "object_recognition_3d: looking for {} ({} points, {} keypoints) in `points`",
        model_path,
        detector.model.len(),
        itself.model_keypoints
    );

    let publisher = rosrust::publish::<objsearch_msgs::DetectionArray>("detections", 5)
        .map_err(|e| format!("cannot advertise detections: {e}"))?;
    let _points =
        rosrust::subscribe(
            "points",
            1,
            move |msg: sensor_msgs::PointCloud2| match detector.detect(&msg) {
                Ok(answer) => {
                    if let Err(e) = publisher.send(answer) {
                        rosrust::ros_warn!("object_recognition_3d: cannot publish detections: {e}");
                    }
                }
                Err(why) => {
                    rosrust::ros_warn!("object_recognition_3d: reading ignored: {why}");
                }
            },
        )
        .map_err(|e| format!("cannot subscribe to points: {e}"))?;
    rosrust::spin();
    Ok(())
}
