//! `semantic_map`: paper A's semantic map as a ROS node, over `semanticmap::LiveMap` (the knowledge base, its
//! ProbLog reasoning and its file).
//!
//! Usage: `semantic_map MAP.pl [_kb:=FILE] [_fresh:=false] [_layout:=LAYOUT.yaml] [_seconds_per_unit:=60]
//! [_clock_tolerance:=60] [_viewpoint_tolerance:=0.5] [_camera_fov:=58] [_camera_min_range:=0.3]
//! [_camera_max_range:=4] [_place_margin:=0.15]`. Continues the knowledge base saved in `~kb` (unset or
//! empty: `semantic_map_kb.pl` in the node's working directory, `$ROS_HOME` under roslaunch, prefixed by the
//! node's namespace: `robot1_semantic_map_kb.pl` in `/robot1`) or starts it from `MAP.pl`; `~fresh` starts it
//! from `MAP.pl` even when the file exists (the old file is kept as `FILE.old`). A corrupt file is reported and
//! left alone (exit status 1). At start it says which file it continues and how many observations it holds.
//!
//! Subscribes `detections` (objsearch_msgs/DetectionArray): a reading taken from one of the map's viewpoints
//! (the waypoint of `~layout` nearest to `sensor_pose_map`, within `~viewpoint_tolerance` metres) with the
//! place that viewpoint views in the camera's view (`gridmap::view`: the place's centre inside the horizontal
//! field of view `~camera_fov` degrees about the sensor's viewing axis, +z of an optical frame, +x of any other
//! (`node_support::viewing_pose`), between `~camera_min_range` and `~camera_max_range` metres, the line of
//! sight free of walls and other furniture; a reading taken on the way, looking elsewhere, is ignored with the
//! reason) becomes evidence `seen(Object, Viewpoint, Now, Time)` for every object in `searched` (an instance,
//! or a class standing for the room's instances of it; true when a detection names it, by `instance_id` or,
//! when that is empty, by a class the room has one instance of), at the reading's stamp in units of
//! `~seconds_per_unit` seconds (the knowledge base's clock; older evidence weighs less). The reading is checked
//! item by item: an unknown name, an ambiguous class-only detection, a detection with a confidence outside
//! [0, 1] or one whose `pose_map` (when it has one) is not on the viewed place (its footprint grown by
//! `~place_margin` metres) is refused by name and its object left out, the rest recorded. A zero stamp means "now" (this node's clock). The clock
//! is monotonic and bounded: a reading stamped more than `~clock_tolerance` seconds after this node's present,
//! or that much before the newest evidence, is refused; one less before the newest evidence is recorded at
//! the newest evidence's time (said in the log). The knowledge base is saved after every reading. Publishes,
//! latched, `object_beliefs` (objsearch_msgs/BeliefArray: every object in every room, over the room's places
//! and `p_none`) at start and after every reading; serves `get_room_prior` (objsearch_msgs/GetRoomPrior).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::{Arc, Mutex};

use gridmap::layout::Layout;
use gridmap::view::{Camera, Visibility};
use rosrust_msg::objsearch_msgs;
use semanticmap::{LiveMap, Marginal, Sighting};

fn main() -> ExitCode {
    node_support::run("semantic_map", run)
}

/// The map, its layout (for viewpoint and place positions), what the camera sees of it and the clock
/// conversion.
struct Node {
    map: LiveMap,
    layout: Layout,
    visibility: Visibility,
    /// How far outside a place's footprint a detection still counts as on it (m).
    place_margin: f64,
    seconds_per_unit: f64,
    /// `~clock_tolerance` in the knowledge base's units (rounded up).
    tolerance_units: i64,
    viewpoint_tolerance: f64,
    /// None once the node is shutting down (dropping it unregisters it).
    beliefs: Option<rosrust::Publisher<objsearch_msgs::BeliefArray>>,
}

fn run() -> Result<(), String> {
    let map_path = node_support::one_file_argument(
        "semantic_map MAP.pl [_kb:=FILE] [_fresh:=false] [_layout:=LAYOUT.yaml] [_seconds_per_unit:=60] \
         [_clock_tolerance:=60] [_viewpoint_tolerance:=0.5] [_camera_fov:=58] [_camera_min_range:=0.3] \
         [_camera_max_range:=4] [_place_margin:=0.15]",
    )?;
    node_support::init("semantic_map")?;
    let kb_path = node_support::kb_file();
    let fresh = rosrust::param("~fresh")
        .and_then(|p| p.get::<bool>().ok())
        .unwrap_or(false);
    let default_layout = map_path.with_extension("layout.yaml");
    let layout_path = PathBuf::from(node_support::string(
        "~layout",
        &default_layout.to_string_lossy(),
    ));
    let layout = gridmap::layout::load_layout(&layout_path).map_err(|e| e.to_string())?;
    let camera = Camera {
        fov: node_support::positive("~camera_fov", 58.0)?.to_radians(),
        min_range: node_support::number("~camera_min_range", 0.3)?,
        max_range: node_support::positive("~camera_max_range", 4.0)?,
    };
    let visibility =
        Visibility::new(&layout, camera).map_err(|e| format!("the camera parameters: {e}"))?;
    let place_margin = node_support::number("~place_margin", 0.15)?;
    if !(place_margin.is_finite() && place_margin >= 0.0) {
        return Err(format!("~place_margin must be ≥ 0 m, got {place_margin}"));
    }
    let existed = kb_path.exists();
    if fresh && existed {
        let old = PathBuf::from(format!("{}.old", kb_path.display()));
        std::fs::rename(&kb_path, &old).map_err(|e| {
            format!(
                "cannot move {} aside to {}: {e}",
                kb_path.display(),
                old.display()
            )
        })?;
        rosrust::ros_info!(
            "semantic_map: fresh start: the old knowledge base is kept as {}",
            old.display()
        );
    }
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
    let seconds_per_unit = node_support::positive("~seconds_per_unit", 60.0)?;
    let clock_tolerance = node_support::positive("~clock_tolerance", 60.0)?;
    let node = Arc::new(Mutex::new(Node {
        map,
        layout,
        visibility,
        place_margin,
        seconds_per_unit,
        tolerance_units: (clock_tolerance / seconds_per_unit).ceil() as i64,
        viewpoint_tolerance: node_support::positive("~viewpoint_tolerance", 0.5)?,
        beliefs: Some(beliefs),
    }));
    {
        let n = node.lock().expect("node lock");
        let obs = n.map.kb().observations().len();
        if existed && !fresh {
            rosrust::ros_info!(
                "semantic_map: continuing the knowledge base {} ({obs} observations, clock at {}) on {} ({} rooms)",
                kb_path.display(),
                n.map.kb().now(),
                map_path.display(),
                n.map.rooms().len()
            );
        } else {
            rosrust::ros_info!(
                "semantic_map: a new knowledge base {} from {} ({} rooms, no observations)",
                kb_path.display(),
                map_path.display(),
                n.map.rooms().len()
            );
        }
        let present = n.units(rosrust::now());
        if n.map.kb().now() > present + n.tolerance_units {
            rosrust::ros_warn!(
                "semantic_map: the knowledge base's clock ({}) is ahead of the present ({present}): readings \
                 before it will be refused; start a new one with _fresh:=true (fresh:=true in the launch files)",
                n.map.kb().now()
            );
        }
        n.publish_beliefs();
    }

    let detections = {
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
    let prior = {
        let node = node.clone();
        rosrust::service::<objsearch_msgs::GetRoomPrior, _>("get_room_prior", move |req| {
            let n = node.lock().expect("node lock");
            Ok(match n.prior(&req) {
                Ok(res) => res,
                Err(message) => objsearch_msgs::GetRoomPriorRes {
                    success: false,
                    message,
                    beliefs: Vec::new(),
                    volumes: Vec::new(),
                },
            })
        })
        .map_err(|e| format!("cannot advertise get_room_prior: {e}"))?
    };
    rosrust::spin();
    // Unregister from the master: the callbacks hold the node (and its publisher), so drop them explicitly.
    drop(detections);
    drop(prior);
    node.lock().expect("node lock").beliefs = None;
    Ok(())
}

impl Node {
    /// A ROS time in the knowledge base's units.
    fn units(&self, t: rosrust::Time) -> i64 {
        (t.seconds() / self.seconds_per_unit).floor() as i64
    }

    /// Records one reading as evidence, item by item.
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
        let now = rosrust::now();
        let present = self.units(now);
        let zero = msg.header.stamp.nanos() == 0;
        let stamped = if zero {
            present
        } else {
            self.units(msg.header.stamp)
        };
        let time = self
            .map
            .reading_time(stamped, present, self.tolerance_units)
            .map_err(|e| format!("stamp {:.3} s: {e}", msg.header.stamp.seconds()))?;
        let room = self
            .map
            .room_of_viewpoint(&viewpoint)
            .ok_or_else(|| format!("{viewpoint} is not a viewpoint of a room"))?;
        let place = room
            .waypoints
            .iter()
            .find(|w| w.name == viewpoint)
            .and_then(|w| w.views)
            .map(|p| room.places[p].as_str())
            .ok_or_else(|| format!("{viewpoint} views no place"))?;
        let sensor = node_support::viewing_pose(&msg.header.frame_id, &msg.sensor_pose_map)
            .map_err(|e| format!("sensor_pose_map: {e}"))?;
        self.visibility
            .place_in_view(sensor, place)
            .map_err(|why| {
                format!(
                    "from {viewpoint}: {place} is not in the camera's view (sensor at ({:.2}, {:.2}) heading \
                     {:.0}°): {why}",
                    sensor.x,
                    sensor.y,
                    sensor.yaw.to_degrees()
                )
            })?;
        let sightings: Vec<Sighting> = msg
            .detections
            .iter()
            .map(|d| self.sighting_on(d, place))
            .collect();
        let resolved = semanticmap::resolve(room, self.map.classes(), &msg.searched, &sightings);
        for why in &resolved.refused {
            rosrust::ros_warn!("semantic_map: from {viewpoint}: refused {why}");
        }
        if resolved.results.is_empty() {
            return Err(format!(
                "from {viewpoint}: nothing in it names an object the map looks for"
            ));
        }
        self.map
            .record(&viewpoint, &resolved.results, time)
            .map_err(|e| e.to_string())?;
        let when = if zero {
            format!("at {time} (stamp 0: taken as now)")
        } else if time != stamped {
            format!(
                "at {time} (stamped {stamped}, before the newest evidence: recorded at its time)"
            )
        } else {
            format!("at {time}")
        };
        rosrust::ros_info!(
            "semantic_map: from {viewpoint} {when}: {}",
            resolved
                .results
                .iter()
                .map(|(o, s)| format!("{o} {}", if *s { "seen" } else { "not seen" }))
                .collect::<Vec<_>>()
                .join(", ")
        );
        Ok(())
    }

    /// A detection as a sighting, defective when it is located in the map away from `place` (the viewed one).
    fn sighting_on(&self, d: &objsearch_msgs::Detection, place: &str) -> Sighting {
        let mut s = node_support::sighting(d);
        if s.defect.is_none() && d.has_pose_map {
            let (x, y) = (d.pose_map.position.x, d.pose_map.position.y);
            let on = self.visibility.place_at(x, y, self.place_margin);
            if on != Some(place) {
                s.defect = Some(format!(
                    "it is at ({x:.2}, {y:.2}) in the map, on {}, not on {place}, the place in view",
                    on.unwrap_or("no place")
                ));
            }
        }
        s
    }

    /// Answers get_room_prior; an error message names what is wrong with the request.
    fn prior(
        &self,
        req: &objsearch_msgs::GetRoomPriorReq,
    ) -> Result<objsearch_msgs::GetRoomPriorRes, String> {
        // The knowledge base's units; bounded so that ages stay far from integer overflow.
        if !(req.time.is_finite() && req.time.abs() <= 1e15) {
            return Err(format!(
                "time {} is not a number within ±1e15 units of the knowledge base's clock",
                req.time
            ));
        }
        for (i, o) in req.objects.iter().enumerate() {
            if req.objects[..i].contains(o) {
                return Err(format!("objects names {o} twice"));
            }
        }
        let m = self
            .map
            .marginals(&req.room, &req.objects, req.time.floor() as i64)
            .map_err(|e| e.to_string())?;
        Ok(objsearch_msgs::GetRoomPriorRes {
            success: true,
            message: String::new(),
            volumes: m.iter().map(|b| b.volume).collect(),
            beliefs: m.iter().map(|b| self.belief_msg(b)).collect(),
        })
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
            self.map.classes().class_of(&m.object).unwrap_or_default(),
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
        rosrust::ros_info!(
            "semantic_map: beliefs: {}",
            msg.beliefs
                .iter()
                .map(|b| {
                    let places: Vec<String> = b
                        .locations
                        .iter()
                        .zip(&b.probabilities)
                        .map(|(l, p)| format!("{l} {p:.2}"))
                        .chain(std::iter::once(format!("none {:.2}", b.p_none)))
                        .collect();
                    format!("{} at {}", b.object, places.join(", "))
                })
                .collect::<Vec<_>>()
                .join("; ")
        );
        if let Some(publisher) = &self.beliefs {
            if let Err(e) = publisher.send(msg) {
                rosrust::ros_err!("semantic_map: cannot publish object_beliefs: {e}");
            }
        }
    }
}
