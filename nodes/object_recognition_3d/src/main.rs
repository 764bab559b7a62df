//! `object_recognition_3d`: the papers' perception as a ROS node, 3D keypoint recognition on point clouds
//! through the Point Cloud Library, in one of two modes.
//!
//! **Loop mode**, `object_recognition_3d _models:=MODELS.json [_base_frame:=base_link] [_map_frame:=map]
//! [_tf_tolerance:=0.2]`: the models of a model file (`objsearch train3d`), paper A's pipeline
//! (`pcl_sys::recognize_scene`: NaN removal, region of interest, plane removal, Euclidean clusters, then per
//! cluster correspondence grouping, ICP and verification) on each reading moved into `~base_frame` by tf
//! (`/tf`, `/tf_static`; a reading whose transforms are missing or further than `~tf_tolerance` s from its
//! stamp is reported and skipped). Each answer has `sensor_pose_map` (`has_sensor_pose_map` true), searches
//! every model's instance, and names each instance found (`instance_id`, `object_class` from the file) with
//! its pose in the sensor frame and in `~map_frame`; confidence is the fraction of its cluster on the model.
//! A searched instance without a detection was searched for and not found.
//!
//! **Single-model mode**, `object_recognition_3d _model:=MODEL.pcd [_object_class:=NAME] [_instance_id:=ID]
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
mod scene_detector;

use std::path::Path;
use std::process::ExitCode;

use std::sync::{Arc, Mutex};

use pcl_sys::{recognize, ModelFile, PointCloud, RecognitionParams, SegmentationParams};
use rosrust_msg::{geometry_msgs, objsearch_msgs, sensor_msgs, tf2_msgs};

use convert::{centroid, cloud_from_msg, detection, Labels};
use node_support::tf::TfBuffer;
use scene_detector::{Known, SceneDetector};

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
    let models_path = node_support::string("~models", "");
    let model_path = node_support::string("~model", "");
    match (models_path.is_empty(), model_path.is_empty()) {
        (false, true) => run_loop(&models_path),
        (true, false) => run_single(&model_path),
        (true, true) => Err(
            "neither ~models (a model file of objsearch train3d: the loop mode) nor ~model (one PCD model) is \
             set: run with _models:=MODELS.json or _model:=MODEL.pcd"
                .to_string(),
        ),
        (false, false) => Err("both ~models and ~model are set: give one of them".to_string()),
    }
}

/// The loop mode (see the module documentation).
fn run_loop(models_path: &str) -> Result<(), String> {
    let file = ModelFile::load(Path::new(models_path))?;
    let mut known = Vec::new();
    for entry in file.models {
        let model = entry.prepare()?;
        let cloud = entry.cloud();
        let centroid = centroid(&cloud)
            .ok_or_else(|| format!("model {} has no finite point", entry.instance))?;
        rosrust::ros_info!(
            "object_recognition_3d: model {} (class {:?}, {} points; {})",
            entry.instance,
            entry.class,
            model.points(),
            entry.source
        );
        known.push(Known {
            entry,
            model,
            centroid,
        });
    }
    let tf = Arc::new(Mutex::new(TfBuffer::default()));
    let detector = SceneDetector {
        known,
        segmentation: SegmentationParams::tabletop_in_base(),
        tf: tf.clone(),
        base_frame: node_support::string("~base_frame", "base_link"),
        map_frame: node_support::string("~map_frame", "map"),
        tf_tolerance: node_support::positive("~tf_tolerance", 0.2)?,
        detector: "pcl_segmented_correspondence_grouping".to_string(),
    };
    let tf_topic = |topic: &'static str, fixed: bool| {
        let tf = tf.clone();
        rosrust::subscribe(topic, 100, move |msg: tf2_msgs::TFMessage| {
            for why in tf.lock().expect("tf lock").insert_message(&msg, fixed) {
                rosrust::ros_warn!("object_recognition_3d: {topic}: transform skipped: {why}");
            }
        })
        .map_err(|e| format!("cannot subscribe to {topic}: {e}"))
    };
    let _tf = tf_topic("/tf", false)?;
    let _tf_static = tf_topic("/tf_static", true)?;
    let _points = answer_points(move |msg| detector.detect(msg))?;
    rosrust::ros_info!(
        "object_recognition_3d: loop mode, models of {models_path}, readings on `points`"
    );
    rosrust::spin();
    Ok(())
}

/// The single-model mode (see the module documentation).
fn run_single(model_path: &str) -> Result<(), String> {
    let model =
        PointCloud::read_pcd(model_path).map_err(|e| format!("cannot read the model: {e}"))?;
    let model_centroid =
        centroid(&model).ok_or_else(|| format!("the model {model_path} has no finite point"))?;
    let stem = Path::new(model_path)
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

    let _points = answer_points(move |msg| detector.detect(msg))?;
    rosrust::spin();
    Ok(())
}

/// Answers every cloud on `points` with `detect`'s DetectionArray on `detections`; a cloud it cannot use
/// is skipped with the reason in the log.
fn answer_points(
    detect: impl Fn(&sensor_msgs::PointCloud2) -> Result<objsearch_msgs::DetectionArray, String>
        + Send
        + 'static,
) -> Result<rosrust::Subscriber, String> {
    let publisher = rosrust::publish::<objsearch_msgs::DetectionArray>("detections", 5)
        .map_err(|e| format!("cannot advertise detections: {e}"))?;
    rosrust::subscribe(
        "points",
        1,
        move |msg: sensor_msgs::PointCloud2| match detect(&msg) {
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
    .map_err(|e| format!("cannot subscribe to points: {e}"))
}
