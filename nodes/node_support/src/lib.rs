//! What every objsearch ROS node shares, so that each node's `main.rs` holds only its topics and conversions.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use gridmap::layout::Layout;
use gridmap::Pose2;
use rosrust_msg::{geometry_msgs, nav_msgs, objsearch_msgs, std_msgs};

pub mod grid_search;
pub mod move_base_client;
pub mod tf;

/// Runs a node's body: on failure prints `<name>: <message>` on stderr and exits with status 1 (roslaunch
/// shows it; `required="true"` nodes then bring the launch down). Before the process ends it waits until the
/// master no longer lists the node (see [`wait_until_unregistered`]).
pub fn run(name: &str, body: impl FnOnce() -> Result<(), String>) -> ExitCode {
    let code = match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{name}: {message}");
            ExitCode::FAILURE
        }
    };
    wait_until_unregistered(Duration::from_millis(500));
    code
}

/// Waits (at most `limit`) until the master lists none of this node's publications, subscriptions or
/// services. rosrust unregisters a topic when its last handle is dropped, and a subscription callback that
/// holds publishers is dropped by the subscription's own thread after `main` has returned: without this
/// wait the process could end first and leave the node registered at the master. Returns at once when the
/// node never connected or the master cannot be reached.
fn wait_until_unregistered(limit: Duration) {
    if !rosrust::is_initialized() {
        return;
    }
    let me = rosrust::name();
    let deadline = Instant::now() + limit;
    while Instant::now() < deadline {
        let Ok(state) = rosrust::state() else { return };
        let listed = [&state.publishers, &state.subscribers, &state.services]
            .into_iter()
            .flatten()
            .any(|topic| topic.connections.contains(&me));
        if !listed {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Connects to the ROS master as node `name` and makes sure the process ends within 1 s of SIGINT or SIGTERM
/// (rosrust turns both into a shutdown request): a watchdog thread exits the process 0.8 s after the request
/// when the node's own code has not returned by then (a long computation, a wait that does not poll
/// [`rosrust::is_ok`]). Nothing is lost by that: every file a node writes is written new and renamed over.
pub fn init(name: &str) -> Result<(), String> {
    rosrust::try_init(name).map_err(|e| format!("cannot reach the ROS master: {e}"))?;
    let name = name.to_string();
    std::thread::spawn(move || {
        while rosrust::is_ok() {
            std::thread::sleep(Duration::from_millis(50));
        }
        std::thread::sleep(Duration::from_millis(800));
        eprintln!("{name}: shut down (its work was interrupted)");
        std::process::exit(0);
    });
    Ok(())
}

/// Why a wait ended without a value.
#[derive(Debug, PartialEq, Eq)]
pub enum WaitEnd {
    /// The node was asked to shut down (SIGINT, SIGTERM, or rosrust's shutdown).
    Shutdown,
    /// The deadline passed.
    Timeout,
    /// The sender is gone.
    Disconnected,
}

/// Waits for the next value on `rx` until `deadline`, waking every 100 ms to notice a shutdown request.
pub fn recv_until<T>(rx: &Receiver<T>, deadline: Instant) -> Result<T, WaitEnd> {
    loop {
        if !rosrust::is_ok() {
            return Err(WaitEnd::Shutdown);
        }
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Err(WaitEnd::Timeout);
        }
        match rx.recv_timeout(left.min(Duration::from_millis(100))) {
            Ok(v) => return Ok(v),
            Err(RecvTimeoutError::Timeout) => continue,
            Err(RecvTimeoutError::Disconnected) => return Err(WaitEnd::Disconnected),
        }
    }
}

/// Sleeps `d`, waking every 100 ms; false when a shutdown was requested meanwhile.
pub fn sleep(d: Duration) -> bool {
    let end = Instant::now() + d;
    while rosrust::is_ok() {
        let left = end.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return true;
        }
        std::thread::sleep(left.min(Duration::from_millis(100)));
    }
    false
}

/// The semantic map's knowledge-base file for this node: the `~kb` parameter, or, when it is unset or empty
/// (the launch files' default), the default file of this node's namespace: `semantic_map_kb.pl` in the root
/// namespace, `robot1_semantic_map_kb.pl` in `/robot1` (namespaced maps never share a file by default). A
/// relative path is in the working directory ($ROS_HOME under roslaunch).
pub fn kb_file() -> PathBuf {
    let kb = string("~kb", "");
    PathBuf::from(if kb.is_empty() {
        kb_file_for(&rosrust::name())
    } else {
        kb
    })
}

/// The default of [`kb_file`] for the node named `full_name` (e.g. `/robot1/semantic_map`).
fn kb_file_for(full_name: &str) -> String {
    let ns = full_name.rsplit_once('/').map_or("", |(ns, _)| ns);
    let prefix: String = ns
        .split('/')
        .filter(|s| !s.is_empty())
        .map(|s| format!("{s}_"))
        .collect();
    format!("{prefix}semantic_map_kb.pl")
}

/// The node's single positional argument (a file), ROS remappings (`name:=value`, which roslaunch appends)
/// left out; anything else is an error showing `usage`.
pub fn one_file_argument(usage: &str) -> Result<PathBuf, String> {
    let positional: Vec<String> = rosrust::args().into_iter().skip(1).collect();
    match positional.as_slice() {
        [one] => Ok(PathBuf::from(one)),
        _ => Err(format!(
            "usage: {usage} (got {} positional arguments)",
            positional.len()
        )),
    }
}

/// A numeric parameter (`default` when it is not set); a value that is not a number is an error naming it.
pub fn number(name: &str, default: f64) -> Result<f64, String> {
    match rosrust::param(name) {
        Some(p) if p.exists().unwrap_or(false) => p
            .get::<f64>()
            .map_err(|e| format!("parameter {name} must be a number: {e}")),
        _ => Ok(default),
    }
}

/// A numeric parameter that must be finite and positive.
pub fn positive(name: &str, default: f64) -> Result<f64, String> {
    let v = number(name, default)?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!(
            "parameter {name} must be a positive number, got {v}"
        ))
    }
}

/// A string parameter, `default` when it is not set.
pub fn string(name: &str, default: &str) -> String {
    rosrust::param(name)
        .and_then(|p| p.get::<String>().ok())
        .unwrap_or_else(|| default.to_string())
}

/// A detection as the map checks it: its class and instance, and a defect when its confidence is not in
/// [0, 1] (NaN included).
pub fn sighting(d: &objsearch_msgs::Detection) -> semanticmap::Sighting {
    semanticmap::Sighting {
        class: d.object_class.clone(),
        instance: d.instance_id.clone(),
        defect: (!(0.0..=1.0).contains(&d.confidence))
            .then(|| format!("confidence {} is not in [0, 1]", d.confidence)),
    }
}

/// A header stamped now in `frame`.
pub fn header(frame: &str) -> std_msgs::Header {
    std_msgs::Header {
        seq: 0,
        stamp: rosrust::now(),
        frame_id: frame.to_string(),
    }
}

/// A planar pose as a ROS pose (z = 0, rotation about z).
pub fn pose_msg(p: Pose2) -> geometry_msgs::Pose {
    let half = p.yaw / 2.0;
    geometry_msgs::Pose {
        position: geometry_msgs::Point {
            x: p.x,
            y: p.y,
            z: 0.0,
        },
        orientation: geometry_msgs::Quaternion {
            x: 0.0,
            y: 0.0,
            z: half.sin(),
            w: half.cos(),
        },
    }
}

/// The grid of a nav_msgs/OccupancyGrid (its origin's yaw taken from the quaternion), within gridmap's bounds
/// (`gridmap::check_grid_geometry`) and with exactly one value per cell.
pub fn occupancy_grid(msg: &nav_msgs::OccupancyGrid) -> Result<gridmap::OccupancyGrid, String> {
    let (w, h) = (msg.info.width as usize, msg.info.height as usize);
    let resolution = msg.info.resolution as f64;
    gridmap::check_grid_geometry(w, h, resolution)?;
    if w * h != msg.data.len() {
        return Err(format!(
            "{} cells of data for a {w} x {h} grid",
            msg.data.len()
        ));
    }
    let origin = pose2(&msg.info.origin).map_err(|e| format!("origin: {e}"))?;
    Ok(gridmap::OccupancyGrid {
        width: w,
        height: h,
        resolution,
        origin,
        data: msg.data.clone(),
    })
}

/// Why `p` cannot be read as a pose in the plane: an orientation that is not a unit quaternion, or a position
/// that is not finite.
fn check_planar_pose(p: &geometry_msgs::Pose) -> Result<(), String> {
    let q = &p.orientation;
    let norm = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
    if !(norm.is_finite() && (norm - 1.0).abs() < 1e-2) {
        return Err(format!(
            "orientation ({}, {}, {}, {}) is not a unit quaternion",
            q.x, q.y, q.z, q.w
        ));
    }
    if !(p.position.x.is_finite() && p.position.y.is_finite()) {
        return Err("position is not finite".to_string());
    }
    Ok(())
}

/// A ROS pose in the plane: its position and the yaw of its orientation, which must be a unit quaternion.
pub fn pose2(p: &geometry_msgs::Pose) -> Result<Pose2, String> {
    check_planar_pose(p)?;
    let q = &p.orientation;
    let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    Ok(Pose2 {
        x: p.position.x,
        y: p.position.y,
        yaw,
    })
}

/// A sensor's pose in the plane as it looks: its position and the heading of the axis it looks along, which is
/// +z in an optical frame (REP 103: a frame id ending in `_optical_frame`) and +x in any other frame. The
/// orientation must be a unit quaternion, and the axis must not point straight up or down.
pub fn viewing_pose(frame_id: &str, p: &geometry_msgs::Pose) -> Result<Pose2, String> {
    check_planar_pose(p)?;
    let q = &p.orientation;
    let rotation =
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
    let axis = if frame_id.ends_with("_optical_frame") {
        nalgebra::Vector3::z()
    } else {
        nalgebra::Vector3::x()
    };
    let ahead = rotation * axis;
    if ahead.x.hypot(ahead.y) < 1e-3 {
        return Err(format!(
            "the sensor frame {frame_id:?} looks straight up or down: no heading in the plane"
        ));
    }
    Ok(Pose2 {
        x: p.position.x,
        y: p.position.y,
        yaw: ahead.y.atan2(ahead.x),
    })
}

/// The pose of a level sensor in frame `frame_id` at `p`, looking along heading `p.yaw` (the inverse of
/// [`viewing_pose`]): turned by the yaw about z, and for an optical frame also turned from the body
/// convention (x ahead, z up) to the optical one (z ahead, x right, y down).
pub fn sensor_pose_msg(frame_id: &str, p: Pose2) -> geometry_msgs::Pose {
    let mut rotation =
        nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), p.yaw);
    if frame_id.ends_with("_optical_frame") {
        rotation *= nalgebra::UnitQuaternion::from_euler_angles(
            -std::f64::consts::FRAC_PI_2,
            0.0,
            -std::f64::consts::FRAC_PI_2,
        );
    }
    geometry_msgs::Pose {
        position: geometry_msgs::Point {
            x: p.x,
            y: p.y,
            z: 0.0,
        },
        orientation: geometry_msgs::Quaternion {
            x: rotation.i,
            y: rotation.j,
            z: rotation.k,
            w: rotation.w,
        },
    }
}

/// One object's belief over a room's places as a message, the places' centres taken from `layout` (NaN for a
/// place the layout lacks).
#[allow(clippy::too_many_arguments)]
pub fn object_belief(
    layout: &Layout,
    room: &str,
    object: &str,
    object_class: &str,
    places: &[String],
    probabilities: &[f64],
    p_none: f64,
    committed: Option<&str>,
) -> objsearch_msgs::ObjectBelief {
    objsearch_msgs::ObjectBelief {
        object: object.to_string(),
        object_class: object_class.to_string(),
        room: room.to_string(),
        locations: places.to_vec(),
        positions: places
            .iter()
            .map(|p| {
                let (x, y) = layout
                    .furniture_named(p)
                    .map_or((f64::NAN, f64::NAN), |f| f.centre());
                geometry_msgs::Point { x, y, z: 0.0 }
            })
            .collect(),
        probabilities: probabilities.to_vec(),
        p_none,
        committed: committed.unwrap_or_default().to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn namespaced_nodes_get_their_own_default_knowledge_base() {
        assert_eq!(kb_file_for("/semantic_map"), "semantic_map_kb.pl");
        assert_eq!(kb_file_for("/room_planner"), "semantic_map_kb.pl");
        assert_eq!(
            kb_file_for("/robot1/semantic_map"),
            "robot1_semantic_map_kb.pl"
        );
        assert_eq!(
            kb_file_for("/team/robot2/room_planner"),
            "team_robot2_semantic_map_kb.pl"
        );
    }

    fn pose_of(q: nalgebra::UnitQuaternion<f64>) -> geometry_msgs::Pose {
        geometry_msgs::Pose {
            position: geometry_msgs::Point {
                x: 1.0,
                y: 2.0,
                z: 1.2,
            },
            orientation: geometry_msgs::Quaternion {
                x: q.i,
                y: q.j,
                z: q.k,
                w: q.w,
            },
        }
    }

    #[test]
    fn an_optical_frame_looks_along_z_any_other_along_x() {
        use nalgebra::{UnitQuaternion, Vector3};
        // camera_link -> optical frame (REP 103), pitched 0.45 rad down, on a base turned to +y.
        let optical = UnitQuaternion::from_euler_angles(
            -std::f64::consts::FRAC_PI_2,
            0.0,
            -std::f64::consts::FRAC_PI_2,
        );
        let base = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
        let pitch = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.45);
        let camera = pose_of(base * pitch * optical);
        let v = viewing_pose("camera_rgb_optical_frame", &camera).unwrap();
        assert!((v.yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{v:?}");
        assert_eq!((v.x, v.y), (1.0, 2.0));
        // A body frame looks along its x axis.
        let body = viewing_pose("base_link", &pose_of(base)).unwrap();
        assert!(
            (body.yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-9,
            "{body:?}"
        );
        let down = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
        let err = viewing_pose("base_link", &pose_of(down)).unwrap_err();
        assert!(err.contains("straight up or down"), "{err}");
        for frame in ["camera_rgb_optical_frame", "base_link"] {
            let p = Pose2 {
                x: 3.0,
                y: -1.0,
                yaw: -2.5,
            };
            let back = viewing_pose(frame, &sensor_pose_msg(frame, p)).unwrap();
            assert!((back.yaw - p.yaw).abs() < 1e-9, "{frame}: {back:?}");
        }
        let mut bad = camera.clone();
        bad.orientation.w = 3.0;
        assert!(viewing_pose("camera_rgb_optical_frame", &bad)
            .unwrap_err()
            .contains("unit quaternion"));
    }
}
