//! `semantic_map`: paper A's semantic map as a ROS node, over `semanticmap::LiveMap` (the knowledge base, its
//! ProbLog reasoning and its file).
//!
//! Usage: `semantic_map MAP.pl [_kb:=FILE] [_layout:=LAYOUT.yaml] [_seconds_per_unit:=60]
//! [_viewpoint_tolerance:=0.5]`. Continues the knowledge base saved in `~kb` (default `semantic_map_kb.pl` in
//! the node's working directory, `$ROS_HOME` under roslaunch) or starts it from `MAP.pl`; a corrupt file is
//! reported and left alone (exit status 1).
//!
//! Subscribes `detections` (objsearch_msgs/DetectionArray): a reading taken from one of the map's viewpoints
//! (the waypoint of `~layout` nearest to `sensor_pose_map`, within `~viewpoint_tolerance` metres) becomes
//! evidence `seen(Object, Viewpoint, Now, Time)` for every object in `searched` (true when a detection has
//! that `instance_id`), at the reading's stamp in units of `~seconds_per_unit` seconds (the knowledge base's
//! clock; older evidence weighs less). The knowledge base is saved after every reading. Publishes, latched,
//! `object_beliefs` (objsearch_msgs/BeliefArray: every object in every room, over the room's places and
//! `p_none`) at start and after every reading; serves `get_room_prior` (objsearch_msgs/GetRoomPrior).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::{Arc, Mutex};

use gridmap::layout::Layout;
use rosrust_msg::objsearch_msgs;
use semanticmap::{LiveMap, Marginal};

fn main() -> ExitCode {
    node_support::run("semantic_map", run)
}

/// The map, its layout (for viewpoint and place positions) and the clock conversion.
struct Node {
    map: LiveMap,
    layout: Layout,
    seconds_per_unit: f64,
    viewpoint_tolerance: f64,
    beliefs: rosrust::Publisher<objsearch_msgs::BeliefArray>,
}

fn run() -> Result<(), String> {
    let map_path = node_support::one_file_argument(
        "semantic_map MAP.pl [_kb:=FILE] [_layout:=LAYOUT.yaml] [_seconds_per_unit:=60] \
         [_viewpoint_tolerance:=0.5]",
    )?;
    rosrust::try_init("semantic_map").map_err(|e| format!("cannot reach the ROS master: {e}"))?;
    let kb_path = PathBuf::from(node_support::string("~kb", "semantic_map_kb.pl"));
    let default_layout = map_path.with_extension("layout.yaml");
    let layout_path = PathBuf::from(node_support::string(
        "~layout",
        &default_layout.to_string_lossy(),
    ));
    let layout = gridmap::layout::load_layout(&layout_path).map_err(|e| e.to_string())?;
    let map = LiveMap::open(&map_path, &kb_path).map_err(|e| e.to_string())?;
    for room in map.rooms() {
        for w in room.waypoints.iter().filter(|w| w.views.is_some()) {
            if layout.waypoint_named(&w.name).is_none() {
                return Err(format!(
                    "{}: the map's viewpoint {} is not a waypoint of the layout",
                    layout_path.display(),
                    w.name
                ));
            }
        }
    }
    let mut beliefs = rosrust::publish("object_beliefs", 1)
        .map_err(|e| format!("cannot advertise object_beliefs: {e}"))?;
    beliefs.set_latching(true);
    let node = Arc::new(Mutex::new(Node {
        map,
        layout,
        seconds_per_unit: node_support::positive("~seconds_per_unit", 60.0)?,
        viewpoint_tolerance: node_support::positive("~viewpoint_tolerance", 0.5)?,
        beliefs,
    }));
    node.lock().expect("node lock").publish_beliefs();

    let _detections = {
        let node = node.clone();
        rosrust::subscribe(
            "detections",
            20,
            move |msg: objsearch_msgs::DetectionArray| {
                let mut n = node.lock().expect("node lock");
                match n.take(&msg) {
                    Ok(()) => n.publish_beliefs(),
                    Err(why) => {
                        rosrust::ros_warn!("semantic_map: reading ignored: {why}");
                    }
                }
            },
        )
        .map_err(|e| format!("cannot subscribe to detections: {e}"))?
    };
    let _prior = {
        let node = node.clone();
        rosrust::service::<objsearch_msgs::GetRoomPrior, _>("get_room_prior", move |req| {
            let n = node.lock().expect("node lock");
            let now = req.time.floor() as i64; // already in the knowledge base's units
            Ok(match n.map.marginals(&req.room, &req.objects, now) {
                Ok(m) => objsearch_msgs::GetRoomPriorRes {
                    success: true,
                    message: String::new(),
                    volumes: m.iter().map(|b| b.volume).collect(),
                    beliefs: m.iter().map(|b| n.belief_msg(b)).collect(),
                },
                Err(e) => objsearch_msgs::GetRoomPriorRes {
                    success: false,
                    message: e.to_string(),
                    beliefs: Vec::new(),
                    volumes: Vec::new(),
                },
            })
        })
        .map_err(|e| format!("cannot advertise get_room_prior: {e}"))?
    };
    {
        let n = node.lock().expect("node lock");
        rosrust::ros_info!(
            "semantic_map: {} ({} rooms), knowledge base {} ({} observations)",
            map_path.display(),
            n.map.rooms().len(),
            kb_path.display(),
            n.map.kb().observations().len()
        );
    }
    rosrust::spin();
    Ok(())
}

impl Node {
    /// Records one reading as evidence.
    fn take(&mut self, msg: &objsearch_msgs::DetectionArray) -> Result<(), String> {
        if !msg.has_sensor_pose_map {
            return Err(
                "it has no sensor pose in the map frame (has_sensor_pose_map is false)".into(),
            );
        }
        let p = &msg.sensor_pose_map.position;
        let viewpoint = self.viewpoint_near(p.x, p.y).ok_or_else(|| {
            format!(
                "the sensor at ({:.2}, {:.2}) is not within {} m of a viewpoint of the map",
                p.x, p.y, self.viewpoint_tolerance
            )
        })?;
        let results: Vec<(String, bool)> = msg
            .searched
            .iter()
            .map(|o| {
                (
                    o.clone(),
                    msg.detections.iter().any(|d| &d.instance_id == o),
                )
            })
            .collect();
        let time = (msg.header.stamp.seconds() / self.seconds_per_unit).floor() as i64;
        self.map
            .record(&viewpoint, &results, time)
            .map_err(|e| e.to_string())?;
        rosrust::ros_info!(
            "semantic_map: from {viewpoint} at {time}: {}",
            results
                .iter()
                .map(|(o, s)| format!("{o} {}", if *s { "seen" } else { "not seen" }))
                .collect::<Vec<_>>()
                .join(", ")
        );
        Ok(())
    }

    /// The map's viewpoint nearest to (x, y), if within the tolerance.
    fn viewpoint_near(&self, x: f64, y: f64) -> Option<String> {
        let viewpoints = self
            .map
            .rooms()
            .iter()
            .flat_map(|r| r.waypoints.iter().filter(|w| w.views.is_some()))
            .map(|w| w.name.as_str());
        self.layout
            .nearest_waypoint(x, y, self.viewpoint_tolerance, viewpoints)
            .map(str::to_string)
    }

    fn belief_msg(&self, m: &Marginal) -> objsearch_msgs::ObjectBelief {
        node_support::object_belief(
            &self.layout,
            &m.room,
            &m.object,
            &m.places,
            &m.probabilities,
            m.p_none,
            None,
        )
    }

    /// Publishes every object's belief in every room at the knowledge base's clock.
    fn publish_beliefs(&self) {
        let now = self.map.kb().now();
        let mut beliefs = Vec::new();
        for room in self.map.rooms() {
            match self.map.marginals(&room.name, &[], now) {
                Ok(m) => beliefs.extend(m.iter().map(|b| self.belief_msg(b))),
                Err(e) => {
                    rosrust::ros_err!("semantic_map: room {}: {e}", room.name);
                }
            }
        }
        let msg = objsearch_msgs::BeliefArray {
            header: node_support::header("map"),
            source: "semantic_map".into(),
            step: 0,
            beliefs,
        };
        if let Err(e) = self.beliefs.send(msg) {
            rosrust::ros_err!("semantic_map: cannot publish object_beliefs: {e}");
        }
    }
}
