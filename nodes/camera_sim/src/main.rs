//! `camera_sim`: a simulated object detector (the papers' `vs_vision` stand-in) over `roomsearch::World`:
//! where the objects really are, the detector's true- and false-positive rates and the occlusion of a small
//! object by a larger one, all read from the semantic map `MAP.pl`.
//!
//! Usage: `camera_sim MAP.pl [_truth:="coke:table_2 cereal:table_1"] [_seed:=0] [_layout:=LAYOUT.yaml]
//! [_rate:=5]`. Objects not named in `~truth` are in no place of the map. Subscribes `base_pose_ground_truth`
//! (nav_msgs/Odometry, from base_sim); each time the robot comes to a stop within 0.1 m of a viewpoint of
//! the layout, publishes one objsearch_msgs/DetectionArray on `detections` (every object searched, the
//! reported ones as detections with `instance_id` and the place's centre as `pose_map`). One run: a view's
//! result is drawn once and repeats when the robot comes back.

use std::process::ExitCode;
use std::sync::{Arc, Mutex};

use roomsearch::World;
use rosrust_msg::{geometry_msgs, nav_msgs, objsearch_msgs};
use semanticmap::{KnowledgeBase, RoomModel};

fn main() -> ExitCode {
    node_support::run("camera_sim", run)
}

fn run() -> Result<(), String> {
    let map_path = node_support::one_file_argument(
        "camera_sim MAP.pl [_truth:=\"coke:table_2 cereal:table_1\"] [_seed:=0] [_layout:=LAYOUT.yaml] [_rate:=5]",
    )?;
    let kb = KnowledgeBase::from_map_file(&map_path).map_err(|e| e.to_string())?;
    let rooms = RoomModel::all_from_kb(&kb).map_err(|e| e.to_string())?;
    rosrust::try_init("camera_sim").map_err(|e| format!("cannot reach the ROS master: {e}"))?;
    let default_layout = map_path.with_extension("layout.yaml");
    let layout_path = node_support::string("~layout", &default_layout.to_string_lossy());
    let layout = gridmap::layout::load_layout(std::path::Path::new(&layout_path))
        .map_err(|e| e.to_string())?;
    let truth = node_support::string("~truth", "");
    let seed = node_support::number("~seed", 0.0)?;
    if !(seed >= 0.0 && seed.fract() == 0.0) {
        return Err(format!("~seed must be a whole number ≥ 0, got {seed}"));
    }
    let rate = node_support::positive("~rate", 5.0)?;

    // The ground truth: every object the map looks for, at its place in ~truth or nowhere.
    let mut placement: Vec<(String, Option<String>)> = Vec::new();
    for o in rooms.iter().flat_map(|r| &r.objects) {
        if !placement.iter().any(|p| p.0 == o.name) {
            placement.push((o.name.clone(), None));
        }
    }
    for item in truth.split_whitespace() {
        let (object, place) = item
            .split_once(':')
            .ok_or_else(|| format!("~truth: '{item}' is not object:place"))?;
        let slot = placement
            .iter_mut()
            .find(|p| p.0 == object)
            .ok_or_else(|| format!("~truth: {object} is not an object the map looks for"))?;
        if !rooms.iter().any(|r| r.places.iter().any(|p| p == place)) {
            return Err(format!("~truth: {place} is not a place of the map"));
        }
        slot.1 = Some(place.to_string());
    }
    let refs: Vec<(&str, Option<&str>)> = placement
        .iter()
        .map(|(o, p)| (o.as_str(), p.as_deref()))
        .collect();
    let mut world = World::new(&refs, seed as u64);
    world.start_run();

    // Viewpoints: (room index, waypoint index, name), each in the layout.
    let mut viewpoints = Vec::new();
    for (r, room) in rooms.iter().enumerate() {
        for (w, wp) in room.waypoints.iter().enumerate() {
            if wp.views.is_some() {
                if layout.waypoint_named(&wp.name).is_none() {
                    return Err(format!("{layout_path}: no waypoint {}", wp.name));
                }
                viewpoints.push((r, w, wp.name.as_str()));
            }
        }
    }

    let odom: Arc<Mutex<Option<nav_msgs::Odometry>>> = Arc::new(Mutex::new(None));
    let _sub = {
        let odom = odom.clone();
        rosrust::subscribe(
            "base_pose_ground_truth",
            5,
            move |msg: nav_msgs::Odometry| {
                *odom.lock().expect("odometry lock") = Some(msg);
            },
        )
        .map_err(|e| format!("cannot subscribe to base_pose_ground_truth: {e}"))?
    };
    let publisher = rosrust::publish::<objsearch_msgs::DetectionArray>("detections", 10)
        .map_err(|e| format!("cannot advertise detections: {e}"))?;
    rosrust::ros_info!(
        "camera_sim: truth [{truth}], seed {seed}, {} viewpoints",
        viewpoints.len()
    );

    let rate = rosrust::rate(rate);
    let mut reported_at: Option<String> = None;
    while rosrust::is_ok() {
        let current = odom.lock().expect("odometry lock").clone();
        if let Some(o) = current {
            let p = &o.pose.pose.position;
            let t = &o.twist.twist;
            let stopped = t.linear.x.abs() < 1e-6 && t.angular.z.abs() < 1e-6;
            let here = layout
                .nearest_waypoint(p.x, p.y, 0.1, viewpoints.iter().map(|v| v.2))
                .and_then(|name| viewpoints.iter().find(|v| v.2 == name));
            match (here, stopped) {
                (Some(&(r, w, name)), true) if reported_at.as_deref() != Some(name) => {
                    let room = &rooms[r];
                    let seen = world.view(room, w).unwrap_or_default();
                    let place = &room.places[room.waypoints[w].views.expect("a viewpoint")];
                    let centre = layout.furniture_named(place).map(|f| f.centre());
                    let msg = reading(room, &seen, &o.pose.pose, centre);
                    if let Err(e) = publisher.send(msg) {
                        rosrust::ros_err!("camera_sim: cannot publish detections: {e}");
                    }
                    rosrust::ros_info!("camera_sim: at {name}: {seen:?}");
                    reported_at = Some(name.to_string());
                }
                (None, _) => reported_at = None,
                _ => {}
            }
        }
        rate.sleep();
    }
    Ok(())
}

/// The DetectionArray of one view: every object of the room searched, the reported ones detected.
fn reading(
    room: &RoomModel,
    seen: &[bool],
    sensor: &geometry_msgs::Pose,
    place_centre: Option<(f64, f64)>,
) -> objsearch_msgs::DetectionArray {
    let detections = room
        .objects
        .iter()
        .zip(seen)
        .filter(|(_, &s)| s)
        .map(|(o, _)| {
            let (x, y) = place_centre.unwrap_or((0.0, 0.0));
            objsearch_msgs::Detection {
                instance_id: o.name.clone(),
                confidence: 1.0,
                pose_map: node_support::pose_msg(gridmap::Pose2 { x, y, yaw: 0.0 }),
                has_pose_map: place_centre.is_some(),
                detector: "camera_sim".into(),
                ..Default::default()
            }
        })
        .collect();
    objsearch_msgs::DetectionArray {
        header: node_support::header("camera"),
        sensor_pose_map: sensor.clone(),
        has_sensor_pose_map: true,
        searched: room.objects.iter().map(|o| o.name.clone()).collect(),
        detections,
    }
}
