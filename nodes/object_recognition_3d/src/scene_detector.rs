//! The node's loop mode (`~models`): paper A's pipeline (`pcl_sys::recognize_scene`) on every reading, moved
//! into the robot's base frame by tf, with every model of a model file. Each reading's answer says where the
//! sensor was in the map, searched every model's instance, and names each instance found, with its pose in
//! the sensor frame and in the map.

use std::sync::{Arc, Mutex};

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion};
use pcl_sys::{recognize_scene, Model, ObjectModel, PointCloud, SceneInstance, SegmentationParams};
use rosrust_msg::{geometry_msgs, objsearch_msgs, sensor_msgs};

use crate::convert::{self, Labels};
use node_support::tf::TfBuffer;

/// A prepared model and what a detection of it says.
pub struct Known {
    /// The model file's entry (names, points).
    pub entry: ObjectModel,
    /// Prepared for the pipeline.
    pub model: Model,
    /// The centroid of its points (the detected object's position).
    pub centroid: [f32; 3],
}

/// Everything the loop mode needs.
pub struct SceneDetector {
    /// The models, in the model file's order.
    pub known: Vec<Known>,
    /// Segmentation in the base frame.
    pub segmentation: SegmentationParams,
    /// The transforms received.
    pub tf: Arc<Mutex<TfBuffer>>,
    /// The robot's base frame (+z up) the cloud is moved into.
    pub base_frame: String,
    /// The map frame.
    pub map_frame: String,
    /// How far a `/tf` entry may be from a reading's stamp (s).
    pub tf_tolerance: f64,
    /// `Detection.detector`.
    pub detector: String,
}

fn pose_msg(t: &Isometry3<f64>) -> geometry_msgs::Pose {
    let q = t.rotation.quaternion();
    geometry_msgs::Pose {
        position: geometry_msgs::Point {
            x: t.translation.x,
            y: t.translation.y,
            z: t.translation.z,
        },
        orientation: geometry_msgs::Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        },
    }
}

/// `base ← object` of an instance: the model's pose, moved to the model's centroid.
fn object_in_base(i: &SceneInstance, centroid: [f32; 3]) -> Isometry3<f64> {
    let p = i.instance.pose.map(f64::from);
    let r = Matrix3::new(p[0], p[1], p[2], p[4], p[5], p[6], p[8], p[9], p[10]);
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&r));
    let c = Point3::from(centroid.map(f64::from));
    let moved = rotation * c + nalgebra::Vector3::new(p[3], p[7], p[11]);
    Isometry3::from_parts(Translation3::from(moved.coords), rotation)
}

impl SceneDetector {
    /// The answer to one reading, or why it cannot be used (malformed, no finite point, no tf).
    pub fn detect(
        &self,
        msg: &sensor_msgs::PointCloud2,
    ) -> Result<objsearch_msgs::DetectionArray, String> {
        let sensor = msg.header.frame_id.as_str();
        if sensor.is_empty() {
            return Err("the cloud's header has no frame_id".into());
        }
        let stamp = msg.header.stamp.seconds();
        let (base_from_sensor, map_from_base) = {
            let tf = self.tf.lock().expect("tf lock");
            (
                tf.lookup(&self.base_frame, sensor, stamp, self.tf_tolerance)?,
                tf.lookup(&self.map_frame, &self.base_frame, stamp, self.tf_tolerance)?,
            )
        };
        let cloud = convert::cloud_from_msg(msg)?;
        let moved: Vec<f32> = cloud
            .points()
            .flat_map(|p| {
                let q = base_from_sensor
                    * Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
                [q.x as f32, q.y as f32, q.z as f32]
            })
            .collect();
        let scene = PointCloud::new(moved, None, cloud.width(), cloud.height())
            .map_err(|e| e.to_string())?;
        let models: Vec<&Model> = self.known.iter().map(|k| &k.model).collect();
        let found =
            recognize_scene(&models, &scene, &self.segmentation).map_err(|e| e.to_string())?;
        let sensor_from_base = base_from_sensor.inverse();
        let mut detections = Vec::new();
        let mut said = Vec::new();
        for i in found.accepted() {
            let k = &self.known[i.model];
            let in_base = object_in_base(i, k.centroid);
            let in_sensor = sensor_from_base * in_base;
            let labels = Labels {
                object_class: &k.entry.class,
                instance_id: &k.entry.instance,
                detector: &self.detector,
            };
            let mut d = convert::detection_at(&pose_msg(&in_sensor), i.explained_fraction, &labels);
            d.pose_map = pose_msg(&(map_from_base * in_base));
            d.has_pose_map = true;
            said.push(format!(
                "{} at ({:.2}, {:.2}, {:.2}) in {}",
                k.entry.instance,
                d.pose_map.position.x,
                d.pose_map.position.y,
                d.pose_map.position.z,
                self.map_frame
            ));
            detections.push(d);
        }
        rosrust::ros_info!(
            "object_recognition_3d: {} clusters of {:?} points; found {} ({:.2} s)",
            found.cluster_points.len(),
            found.cluster_points,
            if said.is_empty() {
                "nothing".to_string()
            } else {
                said.join(", ")
            },
            found.total_time().as_secs_f64()
        );
        Ok(objsearch_msgs::DetectionArray {
            header: msg.header.clone(),
            sensor_pose_map: pose_msg(&(map_from_base * base_from_sensor)),
            has_sensor_pose_map: true,
            searched: self
                .known
                .iter()
                .map(|k| k.entry.instance.clone())
                .collect(),
            detections,
        })
    }
}
