//! `object_detection_2d`: paper B's `vs_vision` as a ROS node. Object models (BRIEF features of rotated and
//! scaled training views plus a colour histogram, `vision2d-cv` over OpenCV) are searched in every camera frame;
//! a found object is located in 3D from the registered depth under it, or from its known width when there is no
//! depth, and in the map through tf.
//!
//! Private parameters: `~models` (space-separated object folders, each with object.yaml and its image; a
//! folder's model.json is used when it is fresh, else the model is trained at start and saved there);
//! `~config` (a YAML file of `vision2d_cv::detect::DetectParams` fields; empty: the defaults); `~map_frame`
//! (map); `~depth_slop` (s, 0.1: a depth image counts as registered to a frame when their stamps differ by at
//! most this).
//!
//! Subscribes `camera/rgb/image_raw` (rgb8, bgr8, mono8, rgba8, bgra8), `camera/depth/image_raw` (32FC1 m or
//! 16UC1 mm, registered to the colour camera), `camera/rgb/camera_info`, `/tf`, `/tf_static`. Frames are
//! taken newest first: a worker thread processes the newest frame and drops the ones that arrived meanwhile.
//! Publishes `detections` (objsearch_msgs/DetectionArray: the frame's header, every model's instance in
//! `searched`, one detection per found model, `sensor_pose_map` when tf knows the camera in the map) and, while
//! it has subscribers, `debug_image` (bgr8, the frame with the detections drawn). A frame that cannot be used
//! (wrong encoding, step or size, empty, no camera_info yet) is reported and not answered, since an empty answer
//! would say the objects are absent.

mod convert;

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use rosrust_msg::{objsearch_msgs, sensor_msgs, tf2_msgs};
use vision2d::Pinhole;
use vision2d_cv::convert::bgr_from_raw;
use vision2d_cv::detect::{DetectParams, Detector};
use vision2d_cv::train::load_or_train;

use convert::{Depth, DETECTOR};
use node_support::tf::TfBuffer;

fn main() -> ExitCode {
    node_support::run("object_detection_2d", run)
}

/// What the callbacks leave for the worker.
#[derive(Default)]
struct Inputs {
    frame: Option<sensor_msgs::Image>,
    depth: Option<(f64, Depth)>,
    camera: Option<Pinhole>,
    tf: TfBuffer,
}

/// The detector's parameters from `~config`.
fn detect_params() -> Result<DetectParams, String> {
    let path = node_support::string("~config", "");
    if path.is_empty() {
        return Ok(DetectParams::default());
    }
    let text = std::fs::read_to_string(&path).map_err(|e| format!("~config {path}: {e}"))?;
    serde_yaml::from_str(&text).map_err(|e| format!("~config {path}: {e}"))
}

fn run() -> Result<(), String> {
    node_support::init("object_detection_2d")?;
    let folders: Vec<PathBuf> = node_support::string("~models", "")
        .split_whitespace()
        .map(PathBuf::from)
        .collect();
    if folders.is_empty() {
        return Err(
            "the private parameter ~models (object folders, space-separated) is not set".into(),
        );
    }
    let models = folders
        .iter()
        .map(|d| load_or_train(d, false).map_err(|e| format!("model {}: {e}", d.display())))
        .collect::<Result<Vec<_>, _>>()?;
    let detector = Detector::new(models, detect_params()?).map_err(|e| e.to_string())?;
    let map_frame = node_support::string("~map_frame", "map");
    let depth_slop = node_support::positive("~depth_slop", 0.1)?;
    rosrust::ros_info!(
        "object_detection_2d: looking for {} in camera/rgb/image_raw",
        detector
            .models()
            .iter()
            .map(|m| format!(
                "{} ({} features, {} views)",
                m.description.name,
                m.features.len(),
                m.views
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );

    let inputs = Arc::new((Mutex::new(Inputs::default()), Condvar::new()));
    let detections = rosrust::publish::<objsearch_msgs::DetectionArray>("detections", 5)
        .map_err(|e| format!("cannot advertise detections: {e}"))?;
    let debug = rosrust::publish::<sensor_msgs::Image>("debug_image", 1)
        .map_err(|e| format!("cannot advertise debug_image: {e}"))?;

    let i = inputs.clone();
    let _image = rosrust::subscribe("camera/rgb/image_raw", 1, move |msg: sensor_msgs::Image| {
        let (lock, wake) = &*i;
        lock.lock().expect("inputs lock").frame = Some(msg);
        wake.notify_one();
    })
    .map_err(|e| format!("cannot subscribe to camera/rgb/image_raw: {e}"))?;
    let i = inputs.clone();
    let _depth = rosrust::subscribe(
        "camera/depth/image_raw",
        1,
        move |msg: sensor_msgs::Image| match convert::depth(&msg) {
            Ok(d) => i.0.lock().expect("inputs lock").depth = Some((msg.header.stamp.seconds(), d)),
            Err(why) => {
                rosrust::ros_warn!("object_detection_2d: depth image ignored: {why}");
            }
        },
    )
    .map_err(|e| format!("cannot subscribe to camera/depth/image_raw: {e}"))?;
    let i = inputs.clone();
    let _info = rosrust::subscribe(
        "camera/rgb/camera_info",
        1,
        move |msg: sensor_msgs::CameraInfo| match convert::pinhole(&msg) {
            Ok(p) => i.0.lock().expect("inputs lock").camera = Some(p),
            Err(why) => {
                rosrust::ros_warn!("object_detection_2d: camera_info ignored: {why}");
            }
        },
    )
    .map_err(|e| format!("cannot subscribe to camera/rgb/camera_info: {e}"))?;
    let mut tf_subscribers = Vec::new();
    for (topic, is_static) in [("/tf", false), ("/tf_static", true)] {
        let i = inputs.clone();
        tf_subscribers.push(
            rosrust::subscribe(topic, 100, move |msg: tf2_msgs::TFMessage| {
                let tf = &mut i.0.lock().expect("inputs lock").tf;
                for why in tf.insert_message(&msg, is_static) {
                    rosrust::ros_warn!("object_detection_2d: ignoring transform {why}");
                }
            })
            .map_err(|e| format!("cannot subscribe to {topic}: {e}"))?,
        );
    }

    while rosrust::is_ok() {
        let (lock, wake) = &*inputs;
        let mut guard = lock.lock().expect("inputs lock");
        let frame = loop {
            if let Some(f) = guard.frame.take() {
                break Some(f);
            }
            if !rosrust::is_ok() {
                break None;
            }
            guard = wake
                .wait_timeout(guard, Duration::from_millis(200))
                .expect("inputs lock")
                .0;
        };
        let Some(frame) = frame else { break };
        let camera = guard.camera;
        let stamp = frame.header.stamp.seconds();
        let depth = guard
            .depth
            .take()
            .filter(|(t, _)| (t - stamp).abs() <= depth_slop);
        // The newest pose (stamp 0): frames are answered newest first.
        let sensor_in_map = guard
            .tf
            .lookup(&map_frame, &frame.header.frame_id, 0.0, 0.0)
            .ok();
        drop(guard);
        let answer = answer(
            &detector,
            &frame,
            camera,
            depth.as_ref().map(|d| &d.1),
            sensor_in_map,
            debug.subscriber_count() > 0,
        );
        if let Some((_, d)) = depth {
            // Keep the depth for the next frame too (it may arrive before the next depth image).
            let mut guard = lock.lock().expect("inputs lock");
            if guard.depth.is_none() {
                guard.depth = Some((stamp, d));
            }
        }
        match answer {
            Ok((array, annotated)) => {
                if let Err(e) = detections.send(array) {
                    rosrust::ros_warn!("object_detection_2d: cannot publish detections: {e}");
                }
                if let Some(image) = annotated {
                    if let Err(e) = debug.send(image) {
                        rosrust::ros_warn!("object_detection_2d: cannot publish debug_image: {e}");
                    }
                }
            }
            Err(why) => {
                rosrust::ros_warn!("object_detection_2d: frame skipped: {why}");
            }
        }
    }
    Ok(())
}

/// The detections of one frame and, when `draw`, the annotated image.
fn answer(
    detector: &Detector,
    frame: &sensor_msgs::Image,
    camera: Option<Pinhole>,
    depth: Option<&Depth>,
    sensor_in_map: Option<nalgebra::Isometry3<f64>>,
    draw: bool,
) -> Result<(objsearch_msgs::DetectionArray, Option<sensor_msgs::Image>), String> {
    let camera = camera.ok_or("no camera_info yet")?;
    let bgr = bgr_from_raw(
        &frame.encoding,
        frame.width,
        frame.height,
        frame.step,
        &frame.data,
    )
    .map_err(|e| e.to_string())?;
    let result = detector.detect(&bgr).map_err(|e| e.to_string())?;
    let size = (frame.width as usize, frame.height as usize);
    let mut found = Vec::new();
    for (model, r) in detector.models().iter().zip(&result.models) {
        let Ok(located) = &r.found else { continue };
        let z = convert::face_depth(depth, &located.corners, size.0, size.1);
        match convert::detection(model, located, &camera, z, size, sensor_in_map.as_ref()) {
            Some(d) => found.push(d),
            None => {
                rosrust::ros_warn!(
                    "object_detection_2d: {} found but neither depth nor its size gives a distance",
                    model.description.name
                );
            }
        }
    }
    rosrust::ros_debug!(
        "object_detection_2d: {} of {} models found, {} keypoints, {:.1} ms ({})",
        found.len(),
        detector.models().len(),
        result.keypoints,
        result.times.total_ms(),
        DETECTOR
    );
    let annotated = if draw {
        let image = vision2d_cv::annotate::annotate(&bgr, detector.models(), &result)
            .map_err(|e| e.to_string())?;
        Some(convert::image(&image, &frame.header)?)
    } else {
        None
    };
    Ok((
        objsearch_msgs::DetectionArray {
            header: frame.header.clone(),
            sensor_pose_map: sensor_in_map.as_ref().map_or_else(
                || convert::pose(&nalgebra::Isometry3::identity()),
                convert::pose,
            ),
            has_sensor_pose_map: sensor_in_map.is_some(),
            searched: detector
                .models()
                .iter()
                .map(|m| m.description.name.clone())
                .collect(),
            detections: found,
        },
        annotated,
    ))
}
