//! `room_planner`: paper A's per-room POMDP-IR controller (`roomsearch::run_room`) on a robot. It starts from
//! the semantic map's knowledge base (the file `semantic_map` saves; read, never written), solves the room's
//! POMDP-IR, sends the robot to viewpoints through the `move_base` action, takes the detector's next report
//! (`detections`, objsearch_msgs/DetectionArray) as each view's observation, and stops when its policy says
//! `doNothing`. The semantic map records the same reports, so the next run starts from the posterior.
//!
//! Usage: `room_planner MAP.pl [_room:=kitchen] [_kb:=FILE] [_layout:=LAYOUT.yaml] [_seconds_per_unit:=60]
//! [_server_timeout:=30] [_status_timeout:=5] [_goal_timeout:=300] [_ack_timeout:=5] [_result_grace:=2]
//! [_view_timeout:=15]` (`~kb` defaults to the semantic map's default file in this namespace; the timeouts, in
//! seconds, are `node_support::move_base_client`'s, except `~view_timeout`: how long a view waits for the
//! detector's report). Goals go through `node_support::move_base_client`, the actionlib
//! client every planner uses: it sends no goal before move_base is there (a status message on
//! `move_base/status` and a subscriber on `move_base/goal`; an error after `~server_timeout` s), and a goal
//! in progress fails as soon as move_base stops (no status for `~status_timeout` s, or nothing subscribes to
//! the goals any more), is rejected or aborted, or takes longer than `~goal_timeout` s. Publishes its final
//! beliefs and committed answers on `planner_beliefs` (objsearch_msgs/BeliefArray, latched), says them in one
//! line (object at place), then stays up so that they remain available; a failed move or a view without a
//! report within `~view_timeout` s ends the run with an error (exit status 1). SIGINT/SIGTERM end every wait within 1 s.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

use gridmap::layout::Layout;
use node_support::move_base_client::{self, MoveBaseClient, Outcome};
use node_support::WaitEnd;
use roomsearch::{PlanCache, PlannerConfig, Robot};
use rosrust_msg::objsearch_msgs;
use semanticmap::{KnowledgeBase, ObjectClasses, RoomModel, Sighting};

fn main() -> ExitCode {
    node_support::run("room_planner", run)
}

/// A detector report: when, where the sensor was, what it searched for and what it reported.
struct Report {
    stamp: f64,
    x: f64,
    y: f64,
    searched: Vec<String>,
    sightings: Vec<Sighting>,
}

/// The robot as the controller sees it: move_base goals and the detector's reports.
struct RosRobot {
    layout: Layout,
    classes: ObjectClasses,
    move_base: MoveBaseClient,
    reports: Receiver<Report>,
    arrived_at: f64,
    /// How long a view waits for its report.
    view_timeout: Duration,
}

impl Robot for RosRobot {
    fn start_run(&mut self) {}

    fn move_to(&mut self, room: &RoomModel, w: usize) -> Result<(), roomsearch::Error> {
        let name = &room.waypoints[w].name;
        let fail = |why: String| roomsearch::Error::Room(format!("moving to {name}: {why}"));
        let pose = self
            .layout
            .waypoint_named(name)
            .ok_or_else(|| fail("the layout has no such waypoint".into()))?
            .pose();
        if let Some(why) = self.move_base.server_down() {
            return Err(fail(format!("move_base is not there: {why}")));
        }
        let id = self.move_base.send(pose);
        rosrust::ros_info!("room_planner: goal {id}: {name}");
        loop {
            let slice = Instant::now() + Duration::from_secs(1);
            match self.move_base.next_report(slice) {
                Ok(r) if r.id != id => continue,
                Ok(r) if r.outcome == Outcome::Arrived => {
                    self.arrived_at = rosrust::now().seconds();
                    return Ok(());
                }
                Ok(r) => {
                    return Err(fail(format!(
                        "{:?} after {:.1} s: {}",
                        r.outcome, r.elapsed, r.reason
                    )))
                }
                Err(WaitEnd::Timeout) => continue,
                Err(end) => return Err(fail(format!("interrupted ({end:?})"))),
            }
        }
    }

    fn view(&mut self, room: &RoomModel, w: usize) -> Result<Option<Vec<bool>>, roomsearch::Error> {
        if room.waypoints[w].views.is_none() {
            return Ok(None);
        }
        let name = room.waypoints[w].name.as_str();
        if self.layout.waypoint_named(name).is_none() {
            return Err(roomsearch::Error::Room(format!(
                "the layout has no waypoint {name}"
            )));
        }
        let deadline = Instant::now() + self.view_timeout;
        loop {
            let r = node_support::recv_until(&self.reports, deadline).map_err(|end| {
                roomsearch::Error::Room(match end {
                    WaitEnd::Timeout => format!(
                        "no detector report from {name} within {} s (~view_timeout)",
                        self.view_timeout.as_secs_f64()
                    ),
                    end => format!("waiting for a report from {name}: interrupted ({end:?})"),
                })
            })?;
            // A report of this view: taken here, after the robot arrived (0.5 s of slack for clocks).
            let taken_here = self.layout.nearest_waypoint(r.x, r.y, 0.3, [name]) == Some(name);
            if taken_here && r.stamp >= self.arrived_at - 0.5 {
                // Names checked as the semantic map checks them (a class-only detection names the room's
                // one instance of its class); an object the report leaves undecided counts as not seen.
                let resolved = semanticmap::resolve(room, &self.classes, &r.searched, &r.sightings);
                for why in &resolved.refused {
                    rosrust::ros_warn!("room_planner: report from {name}: refused {why}");
                }
                let seen = |o: &str| resolved.results.iter().any(|(x, s)| x == o && *s);
                return Ok(Some(room.objects.iter().map(|o| seen(&o.name)).collect()));
            }
        }
    }
}

fn run() -> Result<(), String> {
    let map_path = node_support::one_file_argument(
        "room_planner MAP.pl [_room:=kitchen] [_kb:=FILE] [_layout:=LAYOUT.yaml] [_seconds_per_unit:=60]",
    )?;
    node_support::init("room_planner")?;
    let room = node_support::string("~room", "kitchen");
    let kb_path: PathBuf = node_support::kb_file();
    let timeouts = move_base_client::timeouts_from_params()?;
    let server_timeout = timeouts.server_timeout;
    let default_layout = map_path.with_extension("layout.yaml");
    let layout_path = node_support::string("~layout", &default_layout.to_string_lossy());
    let layout = gridmap::layout::load_layout(std::path::Path::new(&layout_path))
        .map_err(|e| e.to_string())?;
    let seconds_per_unit = node_support::positive("~seconds_per_unit", 60.0)?;
    let view_timeout = node_support::positive("~view_timeout", 15.0)?;
    let view_timeout = Duration::try_from_secs_f64(view_timeout)
        .map_err(|e| format!("parameter ~view_timeout {view_timeout}: {e}"))?;
    let mut kb = if kb_path.exists() {
        KnowledgeBase::load(&kb_path)
    } else {
        KnowledgeBase::from_map_file(&map_path)
    }
    .map_err(|e| e.to_string())?;
    rosrust::ros_info!(
        "room_planner: room {room}, from the knowledge base {} ({} observations)",
        if kb_path.exists() {
            kb_path.display().to_string()
        } else {
            format!("{} (not there yet: the map's prior)", kb_path.display())
        },
        kb.observations().len()
    );
    let classes = ObjectClasses::of(&kb).map_err(|e| e.to_string())?;
    let now = (rosrust::now().seconds() / seconds_per_unit).floor() as i64;
    kb.set_now(now.max(kb.now())).map_err(|e| e.to_string())?;

    let move_base = MoveBaseClient::new("move_base", "map", timeouts)?;
    let (report_tx, reports) = channel();
    let _reports = rosrust::subscribe(
        "detections",
        20,
        move |msg: objsearch_msgs::DetectionArray| {
            if msg.has_sensor_pose_map {
                let _ = report_tx.send(Report {
                    stamp: msg.header.stamp.seconds(),
                    x: msg.sensor_pose_map.position.x,
                    y: msg.sensor_pose_map.position.y,
                    searched: msg.searched,
                    sightings: msg.detections.iter().map(node_support::sighting).collect(),
                });
            }
        },
    )
    .map_err(|e| format!("cannot subscribe to detections: {e}"))?;
    let mut beliefs = rosrust::publish::<objsearch_msgs::BeliefArray>("planner_beliefs", 1)
        .map_err(|e| format!("cannot advertise planner_beliefs: {e}"))?;
    beliefs.set_latching(true);
    let mut robot = RosRobot {
        layout,
        classes: classes.clone(),
        move_base,
        reports,
        arrived_at: 0.0,
        view_timeout,
    };
    // No goal before move_base is there: it sends status and takes goals.
    if let Err(why) = robot
        .move_base
        .wait_for_server(Duration::from_secs_f64(server_timeout))
    {
        return if rosrust::is_ok() { Err(why) } else { Ok(()) };
    }

    let cfg = PlannerConfig::default();
    let (record, _joint) =
        roomsearch::run_room(&mut kb, &room, &mut robot, &cfg, &PlanCache::new())
            .map_err(|e| e.to_string())?;
    let answers: Vec<String> = record
        .objects
        .iter()
        .zip(&record.answer)
        .map(|(o, a)| match a {
            Some(place) => format!("{o} at {place}"),
            None => format!("{o} not found"),
        })
        .collect();
    rosrust::ros_info!(
        "room_planner: committed after {} steps: {} (path {}; planning {:.2} s CPU)",
        record.steps.len(),
        answers.join(", "),
        record.path.join(" -> "),
        record.solve_seconds
    );
    // The run's location values are the room's places, then `none`.
    let n_places = record.locations.len() - 1;
    let places = &record.locations[..n_places];
    let msg = objsearch_msgs::BeliefArray {
        header: node_support::header("map"),
        source: format!("pomdp_ir/{room}"),
        step: record.steps.len() as u32,
        beliefs: record
            .objects
            .iter()
            .zip(record.final_beliefs())
            .zip(&record.answer)
            .map(|((object, b), answer)| {
                node_support::object_belief(
                    &robot.layout,
                    &room,
                    object,
                    classes.class_of(object).unwrap_or_default(),
                    places,
                    &b[..n_places],
                    b[n_places],
                    answer.as_deref(),
                )
            })
            .collect(),
    };
    beliefs
        .send(msg)
        .map_err(|e| format!("cannot publish planner_beliefs: {e}"))?;
    rosrust::spin();
    Ok(())
}
