//! The nodes' one tf buffer: the transforms of `/tf` (a few seconds of history per frame) and `/tf_static`,
//! and the lookup of one frame's pose in another at a time, interpolating between the samples around it.

use std::collections::{HashMap, VecDeque};

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use rosrust_msg::{geometry_msgs, tf2_msgs};

/// How much history a dynamic frame keeps (s).
const HISTORY: f64 = 10.0;
/// The longest chain of frames a lookup follows (a loop in the tree ends there).
const MAX_CHAIN: usize = 64;

/// One frame's link to its parent.
struct Link {
    parent: String,
    /// Stamped transforms parent ← child, oldest first; one unstamped sample for a static link.
    samples: VecDeque<(f64, Isometry3<f64>)>,
    is_static: bool,
}

/// The known transforms, by child frame.
#[derive(Default)]
pub struct TfBuffer {
    links: HashMap<String, Link>,
}

/// A transform message as an isometry, after checking it is finite with a (nearly) unit quaternion.
pub fn isometry(t: &geometry_msgs::Transform) -> Result<Isometry3<f64>, String> {
    let (v, q) = (&t.translation, &t.rotation);
    if ![v.x, v.y, v.z].iter().all(|c| c.is_finite()) {
        return Err("translation is not finite".into());
    }
    let norm = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
    if !(norm.is_finite() && (norm - 1.0).abs() < 1e-2) {
        return Err(format!(
            "rotation ({}, {}, {}, {}) is not a unit quaternion",
            q.x, q.y, q.z, q.w
        ));
    }
    Ok(Isometry3::from_parts(
        Translation3::new(v.x, v.y, v.z),
        UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z)),
    ))
}

/// Strips the leading '/' tf2 ignores.
fn frame(name: &str) -> &str {
    name.strip_prefix('/').unwrap_or(name)
}

impl TfBuffer {
    /// Records every transform of a `/tf` (or, `is_static`, `/tf_static`) message; returns, for each one
    /// skipped, the link and why.
    pub fn insert_message(&mut self, msg: &tf2_msgs::TFMessage, is_static: bool) -> Vec<String> {
        msg.transforms
            .iter()
            .filter_map(|t| {
                isometry(&t.transform)
                    .and_then(|iso| {
                        self.insert(
                            &t.header.frame_id,
                            &t.child_frame_id,
                            t.header.stamp.seconds(),
                            iso,
                            is_static,
                        )
                    })
                    .err()
                    .map(|why| format!("'{}' <- '{}': {why}", t.header.frame_id, t.child_frame_id))
            })
            .collect()
    }

    /// Records `parent ← child` at `stamp` (s); a static transform replaces the frame's link for good. Fails
    /// (recording nothing) on empty frame names or a frame that would be its own parent.
    pub fn insert(
        &mut self,
        parent: &str,
        child: &str,
        stamp: f64,
        transform: Isometry3<f64>,
        is_static: bool,
    ) -> Result<(), String> {
        let (parent, child) = (frame(parent), frame(child));
        if parent.is_empty() || child.is_empty() || parent == child {
            return Err(format!(
                "transform '{parent}' <- '{child}' needs two different, non-empty frames"
            ));
        }
        let link = self.links.entry(child.to_string()).or_insert_with(|| Link {
            parent: parent.to_string(),
            samples: VecDeque::new(),
            is_static,
        });
        if is_static || link.is_static || link.parent != parent {
            link.samples.clear();
        }
        link.parent = parent.to_string();
        link.is_static = is_static;
        if !is_static {
            // Samples arrive in order; one from the past (another publisher, a bag restart) restarts the history.
            if link.samples.back().is_some_and(|&(t, _)| t > stamp) {
                link.samples.clear();
            }
            while link
                .samples
                .front()
                .is_some_and(|&(t, _)| t < stamp - HISTORY)
            {
                link.samples.pop_front();
            }
        }
        link.samples.push_back((stamp, transform));
        Ok(())
    }

    /// The pose of `source` in `target` at `stamp` (s; 0 = the newest): each dynamic link interpolated between
    /// its samples around `stamp`, or its nearest sample when `stamp` lies at most `tolerance` s outside them.
    /// Fails naming the unknown frame, the frames without a common root, or the link without data at `stamp`.
    /// A frame in itself is the identity, also when tf has never heard of it.
    pub fn lookup(
        &self,
        target: &str,
        source: &str,
        stamp: f64,
        tolerance: f64,
    ) -> Result<Isometry3<f64>, String> {
        if frame(target) == frame(source) {
            return Ok(Isometry3::identity());
        }
        let (root_s, source_in_root) = self.to_root(frame(source), stamp, tolerance)?;
        let (root_t, target_in_root) = self.to_root(frame(target), stamp, tolerance)?;
        if root_s != root_t {
            return Err(format!(
                "frames '{}' and '{}' are not connected (their roots are '{root_s}' and '{root_t}')",
                frame(source),
                frame(target)
            ));
        }
        Ok(target_in_root.inverse() * source_in_root)
    }

    /// The root of `name`'s chain and `name`'s pose in it.
    fn to_root(
        &self,
        name: &str,
        stamp: f64,
        tolerance: f64,
    ) -> Result<(String, Isometry3<f64>), String> {
        if !self.links.contains_key(name) && !self.links.values().any(|l| l.parent == name) {
            return Err(format!("frame '{name}' is unknown to tf"));
        }
        let mut pose = Isometry3::identity();
        let mut current = name.to_string();
        for _ in 0..MAX_CHAIN {
            let Some(link) = self.links.get(&current) else {
                return Ok((current, pose));
            };
            pose = link.at(&current, stamp, tolerance)? * pose;
            current = link.parent.clone();
        }
        Err(format!(
            "tf holds a loop or a chain longer than {MAX_CHAIN} frames above '{name}'"
        ))
    }
}

impl Link {
    /// parent ← child at `stamp`.
    fn at(&self, child: &str, stamp: f64, tolerance: f64) -> Result<Isometry3<f64>, String> {
        let (&(first_t, first), &(last_t, last)) = match (self.samples.front(), self.samples.back())
        {
            (Some(a), Some(b)) => (a, b),
            _ => return Err(format!("no transform '{}' <- '{child}' yet", self.parent)),
        };
        if self.is_static || stamp == 0.0 {
            return Ok(last);
        }
        if stamp >= last_t {
            return if stamp - last_t <= tolerance {
                Ok(last)
            } else {
                Err(format!(
                    "transform '{}' <- '{child}' is {:.3} s older than the data (tolerance {tolerance} s)",
                    self.parent,
                    stamp - last_t
                ))
            };
        }
        if stamp <= first_t {
            return if first_t - stamp <= tolerance {
                Ok(first)
            } else {
                Err(format!(
                    "the data is {:.3} s older than tf's history of '{}' <- '{child}'",
                    first_t - stamp,
                    self.parent
                ))
            };
        }
        let after = self.samples.partition_point(|&(t, _)| t <= stamp);
        let (t0, a) = self.samples[after - 1];
        let (t1, b) = self.samples[after];
        let s = if t1 > t0 {
            (stamp - t0) / (t1 - t0)
        } else {
            1.0
        };
        Ok(a.lerp_slerp(&b, s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn shift(x: f64, y: f64) -> Isometry3<f64> {
        Isometry3::translation(x, y, 0.0)
    }

    fn buffer() -> TfBuffer {
        let mut tf = TfBuffer::default();
        tf.insert("map", "odom", 5.0, Isometry3::identity(), false)
            .unwrap();
        tf.insert("map", "odom", 14.0, Isometry3::identity(), false)
            .unwrap();
        tf.insert("odom", "base_link", 10.0, shift(1.0, 0.0), false)
            .unwrap();
        tf.insert("odom", "base_link", 11.0, shift(2.0, 0.0), false)
            .unwrap();
        let turn = Isometry3::new(Vector3::new(0.0, 0.0, 1.0), Vector3::z() * 0.5);
        tf.insert("/base_link", "camera", 0.0, turn, true).unwrap();
        tf
    }

    #[test]
    fn chains_interpolate_dynamic_links_and_take_static_ones_as_they_are() {
        let tf = buffer();
        let p = tf.lookup("map", "camera", 10.5, 0.1).unwrap();
        assert!((p.translation.vector - Vector3::new(1.5, 0.0, 1.0)).norm() < 1e-9);
        assert!((p.rotation.angle() - 0.5).abs() < 1e-9);
        let newest = tf.lookup("/map", "camera", 0.0, 0.1).unwrap();
        assert!((newest.translation.x - 2.0).abs() < 1e-9);
        // The inverse direction, and a frame in itself.
        let back = tf.lookup("camera", "map", 10.5, 0.1).unwrap();
        assert!((back * p).translation.vector.norm() < 1e-9);
        assert_eq!(
            tf.lookup("odom", "odom", 10.5, 0.1).unwrap(),
            Isometry3::identity()
        );
        assert_eq!(
            tf.lookup("/nowhere", "nowhere", 0.0, 0.1).unwrap(),
            Isometry3::identity()
        );
        // Within the tolerance past the newest sample: the newest.
        assert!(
            (tf.lookup("map", "base_link", 11.05, 0.1)
                .unwrap()
                .translation
                .x
                - 2.0)
                .abs()
                < 1e-9
        );
    }

    #[test]
    fn unknown_frames_stale_data_and_bad_links_are_refused_with_a_reason() {
        let mut tf = buffer();
        let err = tf.lookup("map", "laser", 10.5, 0.1).unwrap_err();
        assert!(err.contains("'laser' is unknown"), "{err}");
        let err = tf.lookup("map", "camera", 12.0, 0.1).unwrap_err();
        assert!(err.contains("1.000 s older than the data"), "{err}");
        let err = tf.lookup("map", "camera", 5.0, 0.1).unwrap_err();
        assert!(err.contains("older than tf's history"), "{err}");
        tf.insert("world", "elsewhere", 0.0, Isometry3::identity(), true)
            .unwrap();
        let err = tf.lookup("map", "elsewhere", 10.5, 0.1).unwrap_err();
        assert!(err.contains("not connected"), "{err}");
        assert!(tf
            .insert("a", "a", 0.0, Isometry3::identity(), false)
            .is_err());
        assert!(tf
            .insert("", "b", 0.0, Isometry3::identity(), false)
            .is_err());
        // A loop ends at the chain limit instead of hanging.
        tf.insert("loop_b", "loop_a", 0.0, Isometry3::identity(), true)
            .unwrap();
        tf.insert("loop_a", "loop_b", 0.0, Isometry3::identity(), true)
            .unwrap();
        assert!(tf
            .lookup("map", "loop_a", 0.0, 0.1)
            .unwrap_err()
            .contains("loop"));
    }

    #[test]
    fn history_is_bounded_and_restarts_when_time_goes_back() {
        let mut tf = TfBuffer::default();
        for i in 0..100 {
            tf.insert("map", "base", i as f64, shift(i as f64, 0.0), false)
                .unwrap();
        }
        assert!(tf.links["base"].samples.len() <= 12);
        tf.insert("map", "base", 1.0, shift(-1.0, 0.0), false)
            .unwrap();
        assert_eq!(
            tf.links["base"].samples.len(),
            1,
            "a bag replay restarts time"
        );
        let p = tf.lookup("map", "base", 1.0, 0.1).unwrap();
        assert!((p.translation.x + 1.0).abs() < 1e-9);
    }

    #[test]
    fn transform_messages_are_checked() {
        let mut t = geometry_msgs::Transform::default();
        t.rotation.w = 1.0;
        assert!(isometry(&t).is_ok());
        t.translation.x = f64::NAN;
        assert!(isometry(&t).unwrap_err().contains("not finite"));
        t.translation.x = 0.0;
        t.rotation.w = 0.0;
        assert!(isometry(&t).unwrap_err().contains("unit quaternion"));
    }

    #[test]
    fn a_message_records_its_good_transforms_and_names_the_bad_ones() {
        let link = |parent: &str, child: &str, x: f64| {
            let mut t = geometry_msgs::TransformStamped::default();
            t.header.frame_id = parent.into();
            t.child_frame_id = child.into();
            t.transform.translation.x = x;
            t.transform.rotation.w = 1.0;
            t
        };
        let msg = tf2_msgs::TFMessage {
            transforms: vec![
                link("base_link", "camera_link", 0.2),
                link("base_link", "laser", f64::NAN),
                link("map", "map", 0.0),
            ],
        };
        let mut buffer = TfBuffer::default();
        let skipped = buffer.insert_message(&msg, true);
        assert_eq!(skipped.len(), 2, "{skipped:?}");
        assert!(skipped[0].contains("'base_link' <- 'laser'") && skipped[0].contains("not finite"));
        assert!(skipped[1].contains("two different"));
        let pose = buffer.lookup("base_link", "camera_link", 5.0, 0.0).unwrap();
        assert!((pose.translation.x - 0.2).abs() < 1e-12);
        assert!(buffer.lookup("base_link", "laser", 0.0, 0.0).is_err());
    }
}
