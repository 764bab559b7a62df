//! `grid_camera_sim`: the simulated object detector of paper B's grid search (the `vs_vision` stand-in of
//! `launch/office_search.launch`), over `team::live::GridCamera`: Eq. 3 sampled from where the targets really
//! are, exactly as the team experiments simulate an analysis, each detection reported by range and bearing
//! from the sensor.
//!
//! Usage: `grid_camera_sim _targets:="coke:40.5,13.0 …" [_seed:=0] [_look_period:=1.0] [_rate:=10]
//! [_frame_id:=base_link] [_map_frame:=map]`, the search grid's and sensor's parameters as vs_planner reads
//! them (`~cell_size`, `~obstacle_fraction`, `~eta`, `~range`, …; README). Subscribes `map` (a new map, e.g. a
//! door closed, changes what the camera sees through) and `base_pose_ground_truth` (nav_msgs/Odometry in
//! `~map_frame`). Publishes one objsearch_msgs/DetectionArray on `detections` each time the robot enters a new
//! search cell, and every `~look_period` s while it stands still: every target searched, the seen ones with
//! `range`, `bearing` and `pose_map`.

use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use gridmap::Pose2;
use node_support::grid_search as gs;
use rosrust_msg::{nav_msgs, objsearch_msgs};
use team::live::GridCamera;

fn main() -> ExitCode {
    node_support::run("grid_camera_sim", run)
}

/// What the callbacks and the loop share.
struct Shared {
    camera: Option<GridCamera>,
    pose: Option<(Pose2, bool)>,
}

fn run() -> Result<(), String> {
    node_support::init("grid_camera_sim")?;
    let targets = parse_targets(&node_support::string("~targets", ""))?;
    let count = targets.len();
    let seed = gs::whole("~seed", 0)? as u64;
    let look_period = node_support::positive("~look_period", 1.0)?;
    let rate = node_support::positive("~rate", 10.0)?;
    let frame_id = node_support::string("~frame_id", "base_link");
    let map_frame = node_support::string("~map_frame", "map");
    let params = gs::search_grid_params()?;
    let model = gs::observation_model()?;
    let shared = Arc::new(Mutex::new(Shared {
        camera: None,
        pose: None,
    }));
    let sub = |what: &str, e: rosrust::error::Error| format!("cannot subscribe to {what}: {e}");
    let in_frame = |got: &str, frame: &str| {
        let got = got.trim_start_matches('/');
        (got.is_empty() || got == frame)
            .then_some(())
            .ok_or_else(|| format!("it is in frame {got:?}, not {frame:?}"))
    };
    let _map_sub = {
        let (shared, map_frame) = (shared.clone(), map_frame.clone());
        rosrust::subscribe("map", 1, move |msg: nav_msgs::OccupancyGrid| {
            let map = in_frame(&msg.header.frame_id, &map_frame)
                .and_then(|()| node_support::occupancy_grid(&msg));
            let mut s = shared.lock().expect("camera lock");
            let done = map.and_then(|map| match s.camera.as_mut() {
                Some(camera) => camera.set_map(&map).map_err(|e| e.to_string()),
                None => GridCamera::new(&map, params, model, &targets, seed)
                    .map(|c| s.camera = Some(c))
                    .map_err(|e| e.to_string()),
            });
            match done {
                Ok(()) => {
                    rosrust::ros_info!("grid_camera_sim: map taken");
                }
                Err(why) => {
                    rosrust::ros_err!("grid_camera_sim: map ignored: {why}");
                }
            }
        })
        .map_err(|e| sub("map", e))?
    };
    let _pose_sub = {
        let (shared, map_frame) = (shared.clone(), map_frame.clone());
        rosrust::subscribe(
            "base_pose_ground_truth",
            5,
            move |msg: nav_msgs::Odometry| {
                let pose = in_frame(&msg.header.frame_id, &map_frame)
                    .and_then(|()| node_support::pose2(&msg.pose.pose));
                match pose {
                    Ok(p) => {
                        let t = &msg.twist.twist;
                        let stopped = t.linear.x.abs() < 1e-6 && t.angular.z.abs() < 1e-6;
                        shared.lock().expect("camera lock").pose = Some((p, stopped));
                    }
                    Err(why) => {
                        rosrust::ros_warn!("grid_camera_sim: pose ignored: {why}");
                    }
                }
            },
        )
        .map_err(|e| sub("base_pose_ground_truth", e))?
    };
    let publisher = rosrust::publish::<objsearch_msgs::DetectionArray>("detections", 10)
        .map_err(|e| format!("cannot advertise detections: {e}"))?;
    rosrust::ros_info!("grid_camera_sim: {count} targets, seed {seed}");

    let rate = rosrust::rate(rate);
    let mut last: Option<(usize, Instant)> = None;
    while rosrust::is_ok() {
        let reading = {
            let mut s = shared.lock().expect("camera lock");
            let pose = s.pose;
            match (s.camera.as_mut(), pose) {
                (Some(camera), Some((pose, stopped))) => {
                    let cell = camera.geometry().cell_at_world(pose.x, pose.y);
                    let due = match (cell, last) {
                        (None, _) => false,
                        (Some(_), None) => true,
                        (Some(c), Some((lc, at))) => {
                            c != lc
                                || (stopped && at.elapsed() >= Duration::from_secs_f64(look_period))
                        }
                    };
                    if due {
                        last = cell.map(|c| (c, Instant::now()));
                        camera.read(pose)
                    } else {
                        None
                    }
                }
                _ => None,
            }
        };
        if let Some(r) = reading {
            for d in &r.sightings {
                rosrust::ros_info!("grid_camera_sim: sees {} ({:?})", d.name, d.place);
            }
            let msg = gs::detection_array(&r, &frame_id, "grid_camera_sim");
            if let Err(e) = publisher.send(msg) {
                rosrust::ros_err!("grid_camera_sim: cannot publish detections: {e}");
            }
        }
        rate.sleep();
    }
    Ok(())
}

/// `name:x,y` items, space-separated.
fn parse_targets(text: &str) -> Result<Vec<(String, f64, f64)>, String> {
    let targets: Vec<(String, f64, f64)> = text
        .split_whitespace()
        .map(|item| {
            let bad = || format!("~targets: '{item}' is not name:x,y");
            let (name, at) = item.split_once(':').ok_or_else(bad)?;
            let (x, y) = at.split_once(',').ok_or_else(bad)?;
            let x: f64 = x.parse().map_err(|_| bad())?;
            let y: f64 = y.parse().map_err(|_| bad())?;
            if name.is_empty() || !x.is_finite() || !y.is_finite() {
                return Err(bad());
            }
            Ok((name.to_string(), x, y))
        })
        .collect::<Result<_, String>>()?;
    if targets.is_empty() {
        return Err("~targets is empty: say where the targets are (name:x,y …)".into());
    }
    Ok(targets)
}
