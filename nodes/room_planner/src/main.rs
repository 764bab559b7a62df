//! `room_planner`: paper A's per-room POMDP-IR controller (`roomsearch::run_room`) on a robot. It starts from
//! the semantic map's knowledge base (the file `semantic_map` saves; read, never written), solves the room's
//! POMDP-IR, sends the robot to viewpoints through the `move_base` action, takes the detector's next report
//! (`detections`, objsearch_msgs/DetectionArray) as each view's observation, and stops when its policy says
//! `doNothing`. The semantic map records the same reports, so the next run starts from the posterior.
//!
//! Usage: `room_planner MAP.pl [_room:=kitchen] [_kb:=FILE] [_layout:=LAYOUT.yaml] [_seconds_per_unit:=60]`.
//! Publishes its final beliefs and committed answers on `planner_beliefs` (objsearch_msgs/BeliefArray,
//! latched), then stays up so that they remain available; a failed move or a view without a report within
//! 15 s ends the run with an error (exit status 1).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

use gridmap::layout::Layout;
use roomsearch::{PlanCache, PlannerConfig, Robot};
use rosrust_msg::{actionlib_msgs, geometry_msgs, move_base_msgs, objsearch_msgs};
use semanticmap::{KnowledgeBase, RoomModel};

fn main() -> ExitCode {
    node_support::run("room_planner", run)
}

/// A detector report: when, where the sensor was, and which objects it reported.
struct Report {
    stamp: f64,
    x: f64,
    y: f64,
    seen: Vec<String>,
}

/// The robot as the controller sees it: move_base goals and the detector's reports.
struct RosRobot {
    layout: Layout,
    goals: rosrust::Publisher<move_base_msgs::MoveBaseActionGoal>,
    results: Receiver<(String, u8, String)>,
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
            let left = deadline.saturating_duration_since(Instant::now());
            let (got, status, text) = self
                .results
                .recv_timeout(left)
                .map_err(|_| fail("no move_base result within 180 s".into()))?;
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
            let left = deadline.saturating_duration_since(Instant::now());
            let r = self.reports.recv_timeout(left).map_err(|_| {
                roomsearch::Error::Room(format!("no detector report from {name} within 15 s"))
            })?;
            // A report of this view: taken here, after the robot arrived (0.5 s of slack for clocks).
            let taken_here = self.layout.nearest_waypoint(r.x, r.y, 0.3, [name]) == Some(name);
            if taken_here && r.stamp >= self.arrived_at - 0.5 {
                return Ok(Some(
                    room.objects
                        .iter()
                        .map(|o| r.seen.contains(&o.name))
                        .collect(),
                ));
            }
        }
    }
}

fn run() -> Result<(), String> {
    let map_path = node_support::one_file_argument(
        "room_planner MAP.pl [_room:=kitchen] [_kb:=FILE] [_layout:=LAYOUT.yaml] [_seconds_per_unit:=60]",
    )?;
    rosrust::try_init("room_planner").map_err(|e| format!("cannot reach the ROS master: {e}"))?;
    let room = node_support::string("~room", "kitchen");
    let kb_path = PathBuf::from(node_support::string("~kb", "semantic_map_kb.pl"));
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
                    seen: msg.detections.into_iter().map(|d| d.instance_id).collect(),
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
    // Give the subscribers and move_base time to connect before the first goal.
    let connected = Instant::now() + Duration::from_secs(10);
    while goals.subscriber_count() == 0 && Instant::now() < connected {
        std::thread::sleep(Duration::from_millis(100));
    }

    let mut robot = RosRobot {
        layout,
        goals,
        results,
        reports,
        sent: 0,
        arrived_at: 0.0,
    };
    let cfg = PlannerConfig::default();
    let (record, _joint) =
        roomsearch::run_room(&mut kb, &room, &mut robot, &cfg, &PlanCache::new())
            .map_err(|e| e.to_string())?;
    rosrust::ros_info!(
        "room_planner: {} steps, path {}, answer {:?}, planning {:.2} s CPU",
        record.steps.len(),
        record.path.join(" -> "),
        record.answer,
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
