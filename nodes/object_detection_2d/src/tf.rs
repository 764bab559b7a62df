//! The newest transforms of `/tf` and `/tf_static` as a tree (child → parent), and the pose of one frame in
//! another by walking it. No interpolation in time: the detector asks for the newest pose of the camera, which
//! is what base_sim and rgbd_sim publish at their rates.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use rosrust_msg::geometry_msgs;
use std::collections::HashMap;

/// child frame → (parent frame, parent ← child).
#[derive(Default)]
pub struct TfTree {
    edges: HashMap<String, (String, Isometry3<f64>)>,
}

/// A transform message as an isometry; `None` when it is not finite or its quaternion is zero.
pub fn isometry(t: &geometry_msgs::Transform) -> Option<Isometry3<f64>> {
    let (v, r) = (&t.translation, &t.rotation);
    let q = Quaternion::new(r.w, r.x, r.y, r.z);
    let values = [v.x, v.y, v.z, r.w, r.x, r.y, r.z];
    if !values.iter().all(|x| x.is_finite()) || q.norm() < 1e-9 {
        return None;
    }
    Some(Isometry3::from_parts(
        Translation3::new(v.x, v.y, v.z),
        UnitQuaternion::from_quaternion(q),
    ))
}

fn strip(frame: &str) -> &str {
    frame.trim_start_matches('/')
}

impl TfTree {
    /// Adds (or replaces) the transforms of a `/tf` or `/tf_static` message; malformed ones are skipped and
    /// counted in the result.
    pub fn add(&mut self, transforms: &[geometry_msgs::TransformStamped]) -> usize {
        let mut bad = 0;
        for t in transforms {
            let (parent, child) = (strip(&t.header.frame_id), strip(&t.child_frame_id));
            match isometry(&t.transform) {
                Some(iso) if !parent.is_empty() && !child.is_empty() && parent != child => {
                    self.edges
                        .insert(child.to_string(), (parent.to_string(), iso));
                }
                _ => bad += 1,
            }
        }
        bad
    }

    /// `target ← frame`, when `frame`'s chain of parents reaches `target` (at most 32 links).
    pub fn lookup(&self, target: &str, frame: &str) -> Option<Isometry3<f64>> {
        let (target, mut frame) = (strip(target), strip(frame));
        let mut pose = Isometry3::identity();
        for _ in 0..32 {
            if frame == target {
                return Some(pose);
            }
            let (parent, t) = self.edges.get(frame)?;
            pose = t * pose;
            frame = parent;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stamped(parent: &str, child: &str, x: f64, yaw: f64) -> geometry_msgs::TransformStamped {
        let mut t = geometry_msgs::TransformStamped::default();
        t.header.frame_id = parent.into();
        t.child_frame_id = child.into();
        t.transform.translation.x = x;
        t.transform.rotation.z = (yaw / 2.0).sin();
        t.transform.rotation.w = (yaw / 2.0).cos();
        t
    }

    #[test]
    fn chains_compose_and_missing_links_fail() {
        let mut tree = TfTree::default();
        let bad = tree.add(&[
            stamped("map", "odom", 1.0, 0.0),
            stamped("odom", "base_link", 2.0, std::f64::consts::FRAC_PI_2),
            stamped("/base_link", "camera", 0.5, 0.0),
            stamped("a", "a", 0.0, 0.0),
        ]);
        assert_eq!(bad, 1);
        let p = tree.lookup("map", "camera").unwrap();
        let v = p.translation.vector;
        assert!(
            (v.x - 3.0).abs() < 1e-9 && (v.y - 0.5).abs() < 1e-9,
            "{v:?}"
        );
        assert!(tree.lookup("map", "laser").is_none());
        assert!(tree.lookup("camera", "map").is_none());
        let mut broken = stamped("map", "x", f64::NAN, 0.0);
        assert_eq!(tree.add(std::slice::from_mut(&mut broken)), 1);
    }
}
