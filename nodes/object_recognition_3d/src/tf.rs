//! A small tf buffer: the transforms of `/tf_static` (kept for good) and `/tf` (the last 10 s of each frame),
//! and the lookup of one frame in another at a reading's stamp (the nearest `/tf` entry, refused when further
//! than a tolerance from the stamp: the pose would be stale).

use std::collections::{HashMap, VecDeque};

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use rosrust_msg::{geometry_msgs, tf2_msgs};

/// How long `/tf` entries are kept (s).
const HISTORY: f64 = 10.0;

/// One parent ← child transform.
#[derive(Clone, Debug)]
struct Link {
    parent: String,
    stamp: f64,
    transform: Isometry3<f64>,
}

/// The transforms received so far.
#[derive(Default)]
pub struct TfBuffer {
    fixed: HashMap<String, Link>,
    moving: HashMap<String, VecDeque<Link>>,
}

/// `parent ← child` of a geometry_msgs/Transform, or why it is unusable.
fn isometry(t: &geometry_msgs::Transform) -> Result<Isometry3<f64>, String> {
    let (v, q) = (&t.translation, &t.rotation);
    let q = Quaternion::new(q.w, q.x, q.y, q.z);
    let n = q.norm();
    if !([v.x, v.y, v.z].iter().all(|c| c.is_finite()) && n.is_finite() && n > 1e-6) {
        return Err("a non-finite translation or a zero rotation".into());
    }
    Ok(Isometry3::from_parts(
        Translation3::new(v.x, v.y, v.z),
        UnitQuaternion::from_quaternion(q),
    ))
}

/// A frame name without a leading '/' (tf2 names have none).
fn frame(name: &str) -> &str {
    name.trim_start_matches('/')
}

impl TfBuffer {
    /// Adds the transforms of a TFMessage (`fixed`: from `/tf_static`); returns why an entry was skipped.
    pub fn insert(&mut self, msg: &tf2_msgs::TFMessage, fixed: bool) -> Vec<String> {
        let mut skipped = Vec::new();
        for t in &msg.transforms {
            let child = frame(&t.child_frame_id).to_string();
            let transform = match isometry(&t.transform) {
                Ok(x) => x,
                Err(why) => {
                    skipped.push(format!("{} ← {child}: {why}", t.header.frame_id));
                    continue;
                }
            };
            let link = Link {
                parent: frame(&t.header.frame_id).to_string(),
                stamp: t.header.stamp.seconds(),
                transform,
            };
            if fixed {
                self.fixed.insert(child, link);
            } else {
                let history = self.moving.entry(child).or_default();
                if history.back().is_some_and(|l| l.stamp > link.stamp + 1.0) {
                    history.clear(); // the clock went back (a restarted simulation)
                }
                let newest = link.stamp;
                history.push_back(link);
                while history.front().is_some_and(|l| l.stamp < newest - HISTORY) {
                    history.pop_front();
                }
            }
        }
        skipped
    }

    /// The parent link of `child` at `stamp`: the fixed one, or the nearest `/tf` entry within `tolerance`.
    fn link(&self, child: &str, stamp: f64, tolerance: f64) -> Result<Option<&Link>, String> {
        if let Some(l) = self.fixed.get(child) {
            return Ok(Some(l));
        }
        let Some(history) = self.moving.get(child) else {
            return Ok(None);
        };
        let nearest = history
            .iter()
            .min_by(|a, b| (a.stamp - stamp).abs().total_cmp(&(b.stamp - stamp).abs()));
        match nearest {
            Some(l) if (l.stamp - stamp).abs() <= tolerance => Ok(Some(l)),
            Some(l) => Err(format!(
                "the transform {} ← {child} nearest to the reading's stamp {stamp:.3} is from {:.3} \
                 (more than {tolerance} s away)",
                l.parent, l.stamp
            )),
            None => Ok(None),
        }
    }

    /// `root ← frame` and the root's name, following parents up from `frame`.
    fn to_root(
        &self,
        name: &str,
        stamp: f64,
        tolerance: f64,
    ) -> Result<(String, Isometry3<f64>), String> {
        let mut current = frame(name).to_string();
        let mut pose = Isometry3::identity();
        for _ in 0..64 {
            match self.link(&current, stamp, tolerance)? {
                Some(l) => {
                    pose = l.transform * pose;
                    current = l.parent.clone();
                }
                None => return Ok((current, pose)),
            }
        }
        Err(format!("the tf tree has a loop through {current}"))
    }

    /// `target ← source` at `stamp`; fails naming the frames when they are not connected or a transform on
    /// the way is stale.
    pub fn lookup(
        &self,
        target: &str,
        source: &str,
        stamp: f64,
        tolerance: f64,
    ) -> Result<Isometry3<f64>, String> {
        let (source_root, root_from_source) = self.to_root(source, stamp, tolerance)?;
        let (target_root, root_from_target) = self.to_root(target, stamp, tolerance)?;
        if source_root != target_root {
            return Err(format!(
                "no tf from {source} to {target} (their trees end at {source_root} and {target_root})"
            ));
        }
        Ok(root_from_target.inverse() * root_from_source)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, Vector3};

    fn stamped(
        parent: &str,
        child: &str,
        stamp: f64,
        xyz: [f64; 3],
        yaw: f64,
    ) -> tf2_msgs::TFMessage {
        let (s, c) = (yaw / 2.0).sin_cos();
        tf2_msgs::TFMessage {
            transforms: vec![geometry_msgs::TransformStamped {
                header: rosrust_msg::std_msgs::Header {
                    seq: 0,
                    stamp: rosrust::Time::from_nanos((stamp * 1e9) as i64),
                    frame_id: parent.into(),
                },
                child_frame_id: child.into(),
                transform: geometry_msgs::Transform {
                    translation: geometry_msgs::Vector3 {
                        x: xyz[0],
                        y: xyz[1],
                        z: xyz[2],
                    },
                    rotation: geometry_msgs::Quaternion {
                        x: 0.0,
                        y: 0.0,
                        z: s,
                        w: c,
                    },
                },
            }],
        }
    }

    #[test]
    fn a_chain_of_static_and_moving_frames_is_composed() {
        let mut tf = TfBuffer::default();
        tf.insert(&stamped("map", "odom", 10.0, [0.0; 3], 0.0), false);
        tf.insert(
            &stamped(
                "odom",
                "base_link",
                10.0,
                [2.0, 1.0, 0.0],
                std::f64::consts::FRAC_PI_2,
            ),
            false,
        );
        tf.insert(
            &stamped("/base_link", "camera_link", 0.0, [0.1, 0.0, 1.2], 0.0),
            true,
        );
        let t = tf.lookup("map", "camera_link", 10.05, 0.2).unwrap();
        let p = t * Point3::origin();
        assert!(
            (p.coords - Vector3::new(2.0, 1.1, 1.2)).norm() < 1e-9,
            "{p}"
        );
        let back = tf.lookup("camera_link", "map", 10.0, 0.2).unwrap();
        assert!(((back * t).translation.vector).norm() < 1e-9);
    }

    #[test]
    fn stale_and_unconnected_frames_are_refused_by_name() {
        let mut tf = TfBuffer::default();
        tf.insert(&stamped("map", "base_link", 10.0, [0.0; 3], 0.0), false);
        tf.insert(&stamped("base_link", "camera", 0.0, [0.0; 3], 0.0), true);
        let err = tf.lookup("map", "camera", 12.0, 0.2).unwrap_err();
        assert!(err.contains("more than 0.2 s away"), "{err}");
        let err = tf.lookup("map", "laser", 10.0, 0.2).unwrap_err();
        assert!(err.contains("no tf from laser to map"), "{err}");
        let mut bad = stamped("map", "x", 10.0, [f64::NAN, 0.0, 0.0], 0.0);
        assert_eq!(tf.insert(&bad, false).len(), 1);
        bad.transforms[0].transform.translation.x = 0.0;
        bad.transforms[0].transform.rotation.w = 0.0;
        bad.transforms[0].transform.rotation.z = 0.0;
        assert_eq!(tf.insert(&bad, false).len(), 1);
    }
}
