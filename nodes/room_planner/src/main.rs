//! `room_planner`: paper A's per-room POMDP-IR controller (`roomsearch::run_room`) on a robot. It starts from
//! the semantic map's knowledge base (the file `semantic_map` saves; read, never written), solves the room's
//! POMDP-IR, sends the robot to viewpoints through the `move_base` action, takes the detector's next report
//! (`detections`, objsearch_msgs/DetectionArray) as each view's observation, and stops when its policy says
//! `doNothing`. The semantic map records the same reports, so the next run starts from the posterior.
//!
//! Usage: `room_planner MAP.pl [_room:=kitchen] [_kb:=FILE] [_layout:=LAYOUT.yaml] [_seconds_per_unit:=60]
//! [_server_timeout:=30]` (`~kb` defaults to the semantic map's default file in this namespace).
//! It sends no goal before move_base is there (a status message on `move_base/status` and a subscriber on
//! `move_base/goal`; an error after `~server_timeout` s), and a goal in progress fails as soon as move_base
//! stops (no status for 5 s, or nothing subscribes to the goals any more). Publishes its final beliefs and
//! committed answers on `planner_beliefs` (objsearch_msgs/BeliefArray, latched), says them in one line (object
//! at place), then stays up so that they remain available; a failed move or a view without a report within
//! 15 s ends the run with an error (exit status 1). SIGINT/SIGTERM end every wait within 1 s.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::mpsc::{channel, Receiver};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use gridmap::layout::Layout;
use node_support::WaitEnd;
use roomsearch::{PlanCache, PlannerConfig, Robot};
use rosrust_msg::{actionlib_msgs, geometry_msgs, move_base_msgs, objsearch_msgs};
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
    goals: rosrust::Publisher<move_base_msgs::MoveBaseActionGoal>,
    results: Receiver<(String, u8, String)>,
    /// When the last move_base status arrived (None before the first).
    last_status: Arc<Mutex<Option<Instant>>>,
    reports: Receiver<Report>,
    sent: usize,
    arrived_at: f64,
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
        if let Some(why) = self.move_base_gone() {
            return Err(fail(why));
        }
        self.sent += 1;
        let id = format!("room_planner-{}", self.sent);
        let now = rosrust::now();
        let goal = move_base_msgs::MoveBaseActionGoal {
            header: node_support::header(""),
            goal_id: actionlib_msgs::GoalID {
                stamp: now,
                id: id.clone(),
            },
            goal: move_base_msgs::MoveBaseGoal {
                target_pose: geometry_msgs::PoseStamped {
                    header: node_support::header("map"),
                    pose: node_support::pose_msg(pose),
                },
            },
        };
        self.goals.send(goal).map_err(|e| fail(e.to_string()))?;
        rosrust::ros_info!("room_planner: goal {id}: {name}");
        let deadline = Instant::now() + Duration::from_secs(180);
        loop {
            let slice = (Instant::now() + Duration::from_secs(1)).min(deadline);
            let (got, status, text) = match node_support::recv_until(&self.results, slice) {
                Ok(r) => r,
                Err(WaitEnd::Timeout) if Instant::now() < deadline => {
                    if let Some(why) = self.move_base_gone() {
                        return Err(fail(why));
                    }
                    continue;
                }
                Err(WaitEnd::Timeout) => {
                    return Err(fail("no move_base result within 180 s".into()))
                }
                Err(end) => return Err(fail(format!("interrupted ({end:?})"))),
            };
            if got != id {
                continue;
            }
            if status != actionlib_msgs::GoalStatus::SUCCEEDED {
                return Err(fail(format!(
                    "move_base ended with status {status}: {text}"
                )));
            }
            self.arrived_at = rosrust::now().seconds();
            return Ok(());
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
        let deadline = Instant::now() + Duration::from_secs(15);
        loop {
            let r = node_support::recv_until(&self.reports, deadline).map_err(|end| {
                roomsearch::Error::Room(match end {
                    WaitEnd::Timeout => format!("no detector report from {name} within 15 s"),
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

impl RosRobot {
    /// Why move_base is not there (never was, or stopped): no status for 5 s, or nothing takes goals.
    fn move_base_gone(&self) -> Option<String> {
        let last = *self.last_status.lock().expect("status lock");
        match last {
            None => Some("move_base has sent no status on move_base/status".into()),
            Some(t) if t.elapsed() > Duration::from_secs(5) => Some(format!(
                "move_base stopped: no status on move_base/status for {:.0} s",
                t.elapsed().as_secs_f64()
            )),
            _ if self.goals.subscriber_count() == 0 => {
                Some("move_base stopped: nothing subscribes to move_base/goal".into())
            }
            _ => None,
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
    let server_timeout = node_support::positive("~server_timeout", 30.0)?;
    let default_layout = map_path.with_extension("layout.yaml");
    let layout_path = node_support::string("~layout", &default_layout.to_string_lossy());
    let layout = gridmap::layout::load_layout(std::path::Path::new(&layout_path))
        .map_err(|e| e.to_string())?;
    let seconds_per_unit = node_support::positive("~seconds_per_unit", 60.0)?;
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

    let (result_tx, results) = channel();
    let _results = rosrust::subscribe(
        "move_base/result",
        10,
        move |msg: move_base_msgs::MoveBaseActionResult| {
            let _ = result_tx.send((msg.status.goal_id.id, msg.status.status, msg.status.text));
        },
    )
    .map_err(|e| format!("cannot subscribe to move_base/result: {e}"))?;
    let last_status = Arc::new(Mutex::new(None));
    let _status = {
        let last_status = last_status.clone();
        rosrust::subscribe(
            "move_base/status",
            10,
            move |_: actionlib_msgs::GoalStatusArray| {
                *last_status.lock().expect("status lock") = Some(Instant::now());
            },
        )
        .map_err(|e| format!("cannot subscribe to move_base/status: {e}"))?
    };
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
    let goals = rosrust::publish("move_base/goal", 10)
        .map_err(|e| format!("cannot advertise move_base/goal: {e}"))?;
    let mut beliefs = rosrust::publish::<objsearch_msgs::BeliefArray>("planner_beliefs", 1)
        .map_err(|e| format!("cannot advertise planner_beliefs: {e}"))?;
    beliefs.set_latching(true);
    let mut robot = RosRobot {
        layout,
        classes: classes.clone(),
        goals,
        results,
        last_status,
        reports,
        sent: 0,
        arrived_at: 0.0,
    };
    // No goal before move_base is there: it sends status and takes goals.
    let connected = Instant::now() + Duration::from_secs_f64(server_timeout);
    let mut said = Instant::now();
    while let Some(why) = robot.move_base_gone() {
        if Instant::now() > connected {
            return Err(format!("no move_base within {server_timeout} s: {why}"));
        }
        if said.elapsed() > Duration::from_secs(5) {
            rosrust::ros_info!("room_planner: waiting for move_base ({why})");
            said = Instant::now();
        }
        if !node_support::sleep(Duration::from_millis(100)) {
            return Ok(());
        }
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
