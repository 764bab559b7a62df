//! What the grid-search nodes (`vs_planner`, `grid_camera_sim`, `team_relay`) share: the search grid's and
//! the sensor's parameters (read the same way by the planner and the simulated detector), and the
//! conversions of `objsearch_msgs/DetectionArray` and `objsearch_msgs/TeamBelief` to `team`'s types.

use gridmap::Pose2;
use rosrust_msg::{geometry_msgs, nav_msgs, objsearch_msgs};
use team::live::{Place, Reading, Sighting};
use team::{GridInfo, TeamPacket, TEAM_SENSOR};
use vsearch::{ObservationModel, SearchGridParams};

/// A whole-number parameter ≥ 0 (`default` when it is not set).
pub fn whole(name: &str, default: usize) -> Result<usize, String> {
    let v = crate::number(name, default as f64)?;
    if v >= 0.0 && v.fract() == 0.0 && v < u32::MAX as f64 {
        Ok(v as usize)
    } else {
        Err(format!(
            "parameter {name} must be a whole number ≥ 0, got {v}"
        ))
    }
}

/// How map cells become search cells: `~cell_size` (m, 1.0), `~obstacle_fraction` (0.1: the office floor's
/// 0.15 m walls fill a tenth of a 1 m cell), `~occupied_threshold` (percent, 65).
pub fn search_grid_params() -> Result<SearchGridParams, String> {
    let threshold = crate::number("~occupied_threshold", 65.0)?;
    if !(1.0..=100.0).contains(&threshold) || threshold.fract() != 0.0 {
        return Err(format!(
            "parameter ~occupied_threshold must be a whole percent in 1..=100, got {threshold}"
        ));
    }
    Ok(SearchGridParams {
        cell_size: crate::positive("~cell_size", 1.0)?,
        obstacle_fraction: crate::number("~obstacle_fraction", 0.1)?,
        occupied_threshold: threshold as i8,
    })
}

/// The sensor's Eq. 3 constants, in search cells: `~eta`, `~sigma`, `~range`, `~fov` (rad), `~beta_block`,
/// `~false_positive`, `~locate_sigma`, `~locate_growth`; each defaults to the team experiments' world
/// (`team::TEAM_SENSOR`). Checked; the error names the first constant out of range.
pub fn observation_model() -> Result<ObservationModel, String> {
    let d = TEAM_SENSOR;
    let m = ObservationModel {
        eta: crate::number("~eta", d.eta)?,
        sigma: crate::number("~sigma", d.sigma)?,
        range: crate::number("~range", d.range)?,
        fov: crate::number("~fov", d.fov)?,
        beta_block: crate::number("~beta_block", d.beta_block)?,
        false_positive: crate::number("~false_positive", d.false_positive)?,
        locate_sigma: crate::number("~locate_sigma", d.locate_sigma)?,
        locate_growth: crate::number("~locate_growth", d.locate_growth)?,
    };
    m.validate().map_err(|e| format!("parameter ~{e}"))?;
    Ok(m)
}

/// A detector's message as a reading: the sensor's pose (required), the names searched, and each detection
/// under its instance id (its class when the id is empty), located by range and bearing when its range is
/// not 0, else by its map pose when it has one, else without location.
pub fn reading(msg: &objsearch_msgs::DetectionArray) -> Result<Reading, String> {
    if !msg.has_sensor_pose_map {
        return Err("it has no sensor pose in the map (has_sensor_pose_map is false)".into());
    }
    let sensor = crate::pose2(&msg.sensor_pose_map).map_err(|e| format!("sensor pose: {e}"))?;
    let sightings = msg
        .detections
        .iter()
        .map(|d| Sighting {
            name: if d.instance_id.is_empty() {
                d.object_class.clone()
            } else {
                d.instance_id.clone()
            },
            place: if d.range != 0.0 {
                Place::RangeBearing {
                    range: d.range as f64,
                    bearing: d.bearing as f64,
                }
            } else if d.has_pose_map {
                Place::Map {
                    x: d.pose_map.position.x,
                    y: d.pose_map.position.y,
                }
            } else {
                Place::Unknown
            },
        })
        .collect();
    Ok(Reading {
        sensor,
        searched: msg.searched.clone(),
        sightings,
    })
}

/// A reading as a detector's message stamped now in `frame_id`: the sensor's pose, the names searched, each
/// sighting by range and bearing (and its map point), detector `detector`, confidence 1.
pub fn detection_array(
    reading: &Reading,
    frame_id: &str,
    detector: &str,
) -> objsearch_msgs::DetectionArray {
    let s = reading.sensor;
    let detections = reading
        .sightings
        .iter()
        .map(|d| {
            let (range, bearing) = match d.place {
                Place::RangeBearing { range, bearing } => (range, bearing),
                _ => (0.0, 0.0),
            };
            let (x, y) = (
                s.x + range * (s.yaw + bearing).cos(),
                s.y + range * (s.yaw + bearing).sin(),
            );
            objsearch_msgs::Detection {
                instance_id: d.name.clone(),
                confidence: 1.0,
                pose_sensor: crate::pose_msg(Pose2 {
                    x: range * bearing.cos(),
                    y: range * bearing.sin(),
                    yaw: 0.0,
                }),
                pose_map: crate::pose_msg(Pose2 { x, y, yaw: 0.0 }),
                has_pose_map: true,
                range: range as f32,
                bearing: bearing as f32,
                detector: detector.to_string(),
                ..Default::default()
            }
        })
        .collect();
    objsearch_msgs::DetectionArray {
        header: crate::header(frame_id),
        sensor_pose_map: crate::pose_msg(s),
        has_sensor_pose_map: true,
        searched: reading.searched.clone(),
        detections,
    }
}

/// A search grid's geometry as `nav_msgs/MapMetaData` (load time now).
pub fn map_meta(info: GridInfo) -> nav_msgs::MapMetaData {
    nav_msgs::MapMetaData {
        map_load_time: rosrust::now(),
        resolution: info.resolution,
        width: info.width,
        height: info.height,
        origin: crate::pose_msg(info.origin),
    }
}

/// A team packet as the `objsearch_msgs/TeamBelief` message, field for field.
pub fn team_belief(p: &TeamPacket) -> objsearch_msgs::TeamBelief {
    let mut header = crate::header(&p.frame_id);
    header.stamp = rosrust::Time::from_nanos((p.stamp * 1e9).round() as i64);
    objsearch_msgs::TeamBelief {
        header,
        robot_id: p.robot_id.clone(),
        sequence: p.sequence,
        grid: map_meta(p.grid),
        robot_pose: crate::pose_msg(p.robot_pose),
        targets: p.targets.clone(),
        beliefs: p.beliefs.clone(),
        discovered: p.discovered.clone(),
        action_map: p.action_map.clone(),
        current_target: p.current_target,
    }
}

/// A `objsearch_msgs/TeamBelief` message as a team packet; fails for a pose that is not a planar pose (the
/// contents are checked when the packet is merged).
pub fn team_packet(m: &objsearch_msgs::TeamBelief) -> Result<TeamPacket, String> {
    let origin = crate::pose2(&m.grid.origin).map_err(|e| format!("grid origin: {e}"))?;
    let robot_pose = crate::pose2(&m.robot_pose).map_err(|e| format!("robot pose: {e}"))?;
    Ok(TeamPacket {
        stamp: m.header.stamp.seconds(),
        frame_id: m.header.frame_id.clone(),
        robot_id: m.robot_id.clone(),
        sequence: m.sequence,
        grid: GridInfo {
            width: m.grid.width,
            height: m.grid.height,
            resolution: m.grid.resolution,
            origin,
        },
        robot_pose,
        targets: m.targets.clone(),
        beliefs: m.beliefs.clone(),
        discovered: m.discovered.clone(),
        action_map: m.action_map.clone(),
        current_target: m.current_target,
    })
}

/// A point in the plane as a `geometry_msgs/Point` (z = 0).
pub fn point(x: f64, y: f64) -> geometry_msgs::Point {
    geometry_msgs::Point { x, y, z: 0.0 }
}
