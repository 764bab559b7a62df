//! The broadcast packet: field for field the `objsearch_msgs/TeamBelief` message, with a compact binary
//! encoding for links that carry bytes.

use crate::error::PacketError;
use crate::merge::Heard;
use gridmap::Pose2;
use vsearch::SearchGrid;

/// Geometry of the search grid, as `nav_msgs/MapMetaData` carries it (without `map_load_time`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GridInfo {
    /// Columns (`MapMetaData.width`).
    pub width: u32,
    /// Rows (`MapMetaData.height`).
    pub height: u32,
    /// Cell side in metres (`MapMetaData.resolution`).
    pub resolution: f32,
    /// Pose of cell (0, 0)'s lower-left corner (`MapMetaData.origin`, yaw only).
    pub origin: Pose2,
}

impl GridInfo {
    /// The geometry of `grid`: its size, cell side, and the lower-left corner of cell (0, 0).
    pub fn of(grid: &vsearch::SearchGrid) -> Self {
        let (cx, cy) = grid.cell_centre_world(0);
        let half = grid.cell_size() / 2.0;
        GridInfo {
            width: grid.width() as u32,
            height: grid.height() as u32,
            resolution: grid.cell_size() as f32,
            origin: Pose2 {
                x: cx - half,
                y: cy - half,
                yaw: 0.0,
            },
        }
    }
}

/// One robot's broadcast (paper B §3.5): every target's belief and discovery flag, and the action map.
///
/// Fields map one to one onto `objsearch_msgs/TeamBelief`: `stamp` and `frame_id` are its `header`,
/// `robot_pose` its `geometry_msgs/Pose` (planar: z = 0, quaternion from yaw), the rest have the message's
/// names and types. Beliefs are target-major (`beliefs[i * width * height + j]` is cell j of target i).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TeamPacket {
    /// `header.stamp`, seconds.
    pub stamp: f64,
    /// `header.frame_id`, normally `"map"`.
    pub frame_id: String,
    /// The sender's robot id.
    pub robot_id: String,
    /// The sender's broadcast counter, +1 per packet.
    pub sequence: u32,
    /// The search grid's geometry.
    pub grid: GridInfo,
    /// The sender's pose when it sent the packet.
    pub robot_pose: Pose2,
    /// Target names.
    pub targets: Vec<String>,
    /// Beliefs, target-major, each target's block summing to 1.
    pub beliefs: Vec<f32>,
    /// Discovery flag per target (f_i of Eq. 14).
    pub discovered: Vec<bool>,
    /// Visit counts per cell (m_j of Eq. 13, possibly decayed).
    pub action_map: Vec<f32>,
    /// Index into `targets` of the target the sender pursues, −1 for none.
    pub current_target: i32,
}

impl TeamPacket {
    /// The compact binary encoding (bincode: little-endian fixed-width numbers, length-prefixed arrays);
    /// a 15×15 grid with two targets takes about 2.8 kB.
    pub fn to_bytes(&self) -> Vec<u8> {
        bincode::serialize(self).expect("a packet of plain fields always serialises")
    }

    /// Decodes [`TeamPacket::to_bytes`]; truncated or garbled bytes give [`PacketError::Malformed`].
    /// The contents are checked only when the packet is received ([`crate::TeamState::receive`]).
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, PacketError> {
        bincode::deserialize(bytes).map_err(|e| PacketError::Malformed(e.to_string()))
    }

    /// Checks a received packet against the receiver: `robot_id`, its `grid` and its `targets`. Returns, for
    /// each of the packet's targets, the receiver's index, and the packet as Eq. 13 uses it (beliefs
    /// normalised on the receiver's free cells). Fails, naming the sender and the problem, for a packet from
    /// `robot_id` itself, an unknown or repeated target, another grid size, arrays of the wrong length,
    /// negative or non-finite values, a belief with no mass on the free cells, or a bad `current_target`.
    pub(crate) fn check(
        &self,
        robot_id: &str,
        grid: &SearchGrid,
        targets: &[String],
    ) -> Result<(Vec<usize>, Heard), PacketError> {
        let robot = || self.robot_id.clone();
        if self.robot_id == robot_id {
            return Err(PacketError::OwnPacket { robot: robot() });
        }
        let n = grid.len();
        if self.grid.width as usize != grid.width() || self.grid.height as usize != grid.height() {
            return Err(PacketError::GridSize {
                robot: robot(),
                got_width: self.grid.width,
                got_height: self.grid.height,
                width: grid.width(),
                height: grid.height(),
            });
        }
        let mut index = Vec::with_capacity(self.targets.len());
        for (k, name) in self.targets.iter().enumerate() {
            if self.targets[..k].contains(name) {
                return Err(PacketError::DuplicateTarget {
                    robot: robot(),
                    target: name.clone(),
                });
            }
            match targets.iter().position(|t| t == name) {
                Some(i) => index.push(i),
                None => {
                    return Err(PacketError::UnknownTarget {
                        robot: robot(),
                        target: name.clone(),
                        known: targets.to_vec(),
                    })
                }
            }
        }
        let lengths = [
            ("beliefs", self.beliefs.len(), self.targets.len() * n),
            ("discovered", self.discovered.len(), self.targets.len()),
            ("action_map", self.action_map.len(), n),
        ];
        for (what, got, expected) in lengths {
            if got != expected {
                return Err(PacketError::Length {
                    robot: robot(),
                    what,
                    got,
                    expected,
                });
            }
        }
        let bad = |v: f32| !(v.is_finite() && v >= 0.0);
        if let Some((j, &v)) = self.action_map.iter().enumerate().find(|(_, &v)| bad(v)) {
            return Err(PacketError::BadValue {
                robot: robot(),
                what: "action_map".into(),
                index: j,
                value: v,
            });
        }
        if self.current_target < -1 || self.current_target >= self.targets.len() as i32 {
            return Err(PacketError::CurrentTarget {
                robot: robot(),
                index: self.current_target,
                count: self.targets.len(),
            });
        }
        let mut heard = Heard {
            beliefs: vec![None; targets.len()],
            action_map: self.action_map.iter().map(|&m| m as f64).collect(),
        };
        for (k, &i) in index.iter().enumerate() {
            let block = &self.beliefs[k * n..(k + 1) * n];
            if let Some((j, &v)) = block.iter().enumerate().find(|(_, &v)| bad(v)) {
                return Err(PacketError::BadValue {
                    robot: robot(),
                    what: format!("beliefs of {}", self.targets[k]),
                    index: j,
                    value: v,
                });
            }
            let values: Vec<f64> = (0..n)
                .map(|j| {
                    if grid.is_blocked(j) {
                        0.0
                    } else {
                        block[j] as f64
                    }
                })
                .collect();
            let sum: f64 = values.iter().sum();
            if !(sum > 0.0 && sum.is_finite()) {
                return Err(PacketError::NoMass {
                    robot: robot(),
                    target: self.targets[k].clone(),
                });
            }
            heard.beliefs[i] = Some(values.iter().map(|v| v / sum).collect());
        }
        Ok((index, heard))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn packet() -> TeamPacket {
        TeamPacket {
            stamp: 12.5,
            frame_id: "map".into(),
            robot_id: "robot_1".into(),
            sequence: 7,
            grid: GridInfo {
                width: 2,
                height: 1,
                resolution: 0.5,
                origin: Pose2 {
                    x: -1.0,
                    y: 2.0,
                    yaw: 0.0,
                },
            },
            robot_pose: Pose2::default(),
            targets: vec!["coke".into()],
            beliefs: vec![0.25, 0.75],
            discovered: vec![false],
            action_map: vec![1.0, 0.0],
            current_target: 0,
        }
    }

    #[test]
    fn bytes_round_trip_and_garbage_is_an_error() {
        let p = packet();
        let bytes = p.to_bytes();
        assert_eq!(TeamPacket::from_bytes(&bytes).unwrap(), p);
        let err = TeamPacket::from_bytes(&bytes[..bytes.len() - 3]).unwrap_err();
        assert!(matches!(err, PacketError::Malformed(_)), "{err}");
        assert!(err.to_string().contains("does not decode"));
    }
}
