//! `base_sim`: a simulated robot base that stands in for the robot, its wheels and `move_base` (Debian ships
//! neither move_base nor Stage). The simulation itself is `basesim` (pure Rust); this node only converts.
//!
//! Subscribes `map` (nav_msgs/OccupancyGrid, e.g. from our map_server; a new map replans the goal in
//! progress), `move_base/goal` (move_base_msgs/MoveBaseActionGoal), `move_base/cancel`
//! (actionlib_msgs/GoalID) and `move_base_simple/goal` (geometry_msgs/PoseStamped, as rviz's "2D Nav Goal"
//! sends it). Publishes, like stage_ros and move_base: `odom` and `base_pose_ground_truth` (nav_msgs/Odometry),
//! `/tf` (map → odom, the identity: odometry is perfect; odom → base_link), `move_base/status`,
//! `move_base/feedback`, `move_base/result` and the plan of the goal in progress on `move_base/plan`
//! (nav_msgs/Path), so that actionlib clients (Python's `SimpleActionClient`, our planner) and rviz work
//! unchanged.
//!
//! Private parameters: `~x`, `~y`, `~yaw` (start pose in the map frame, default 0), `~rate` (Hz, 20),
//! `~robot_radius` (m, 0.2), `~max_linear` (m/s, 0.5), `~max_angular` (rad/s, 1.5), `~xy_tolerance` (m,
//! 0.05), `~yaw_tolerance` (rad, 0.05), `~global_frame` (map), `~odom_frame` (odom), `~base_frame`
//! (base_link). Goals in another frame than the global frame are rejected.

use std::process::ExitCode;
use std::sync::{Arc, Mutex};

use basesim::{Base, BaseConfig, GoalEnd, GoalState, GoalTracker};
use gridmap::Pose2;
use rosrust_msg::{actionlib_msgs, geometry_msgs, move_base_msgs, nav_msgs, tf2_msgs};

fn main() -> ExitCode {
    node_support::run("base_sim", run)
}

/// The node's parameters.
struct Params {
    start: Pose2,
    rate: f64,
    base: BaseConfig,
    global_frame: String,
    odom_frame: String,
    base_frame: String,
}

impl Params {
    fn read() -> Result<Params, String> {
        let d = BaseConfig::default();
        let base = BaseConfig {
            robot_radius: node_support::number("~robot_radius", d.robot_radius)?,
            max_linear: node_support::number("~max_linear", d.max_linear)?,
            max_angular: node_support::number("~max_angular", d.max_angular)?,
            xy_tolerance: node_support::number("~xy_tolerance", d.xy_tolerance)?,
            yaw_tolerance: node_support::number("~yaw_tolerance", d.yaw_tolerance)?,
            ..d
        };
        let rate = node_support::number("~rate", 20.0)?;
        if !(rate.is_finite() && rate > 0.0 && rate <= 1000.0) {
            return Err(format!("~rate must be in (0, 1000] Hz, got {rate}"));
        }
        Ok(Params {
            start: Pose2 {
                x: node_support::number("~x", 0.0)?,
                y: node_support::number("~y", 0.0)?,
                yaw: node_support::number("~yaw", 0.0)?,
            },
            rate,
            base,
            global_frame: node_support::string("~global_frame", "map"),
            odom_frame: node_support::string("~odom_frame", "odom"),
            base_frame: node_support::string("~base_frame", "base_link"),
        })
    }
}

/// The publishers, shared by the callbacks and the main loop.
struct Outputs {
    odom: rosrust::Publisher<nav_msgs::Odometry>,
    ground_truth: rosrust::Publisher<nav_msgs::Odometry>,
    tf: rosrust::Publisher<tf2_msgs::TFMessage>,
    status: rosrust::Publisher<actionlib_msgs::GoalStatusArray>,
    feedback: rosrust::Publisher<move_base_msgs::MoveBaseActionFeedback>,
    result: rosrust::Publisher<move_base_msgs::MoveBaseActionResult>,
    plan: rosrust::Publisher<nav_msgs::Path>,
}

/// The simulation state behind one lock.
struct Sim {
    base: Base,
    goals: GoalTracker,
}

fn run() -> Result<(), String> {
    node_support::init("base_sim")?;
    let params = Arc::new(Params::read()?);
    let base = Base::new(params.start, params.base.clone()).map_err(|e| e.to_string())?;
    let sim = Arc::new(Mutex::new(Sim {
        base,
        goals: GoalTracker::new("base_sim", 5.0),
    }));
    let adv = |what: &str, e: rosrust::error::Error| format!("cannot advertise {what}: {e}");
    let out = Arc::new(Outputs {
        odom: rosrust::publish("odom", 10).map_err(|e| adv("odom", e))?,
        ground_truth: rosrust::publish("base_pose_ground_truth", 10)
            .map_err(|e| adv("base_pose_ground_truth", e))?,
        tf: rosrust::publish("/tf", 100).map_err(|e| adv("/tf", e))?,
        status: rosrust::publish("move_base/status", 10).map_err(|e| adv("move_base/status", e))?,
        feedback: rosrust::publish("move_base/feedback", 10)
            .map_err(|e| adv("move_base/feedback", e))?,
        result: rosrust::publish("move_base/result", 10).map_err(|e| adv("move_base/result", e))?,
        plan: rosrust::publish("move_base/plan", 1).map_err(|e| adv("move_base/plan", e))?,
    });
    let sub = |what: &str, e: rosrust::error::Error| format!("cannot subscribe to {what}: {e}");

    let _map_sub = {
        let (sim, out, params) = (sim.clone(), out.clone(), params.clone());
        rosrust::subscribe("map", 1, move |msg: nav_msgs::OccupancyGrid| {
            let grid = match to_grid(&msg, &params.global_frame) {
                Ok(g) => g,
                Err(why) => {
                    rosrust::ros_err!("base_sim: ignoring the map: {why}");
                    return;
                }
            };
            let mut s = sim.lock().expect("simulation lock");
            let ended = s.base.set_map(&grid);
            rosrust::ros_info!(
                "base_sim: map {} x {} at {} m/cell",
                grid.width,
                grid.height,
                grid.resolution
            );
            if let Some(GoalEnd::Failed(why)) = ended {
                finish(&mut s, &out, GoalState::Aborted, &why);
            } else if s.base.goal().is_some() {
                publish_plan(&s.base, &out, &params);
            }
        })
        .map_err(|e| sub("map", e))?
    };
    let _goal_sub = {
        let (sim, out, params) = (sim.clone(), out.clone(), params.clone());
        rosrust::subscribe(
            "move_base/goal",
            10,
            move |msg: move_base_msgs::MoveBaseActionGoal| {
                let mut s = sim.lock().expect("simulation lock");
                take_goal(&mut s, &out, &params, &msg.goal_id, &msg.goal.target_pose);
            },
        )
        .map_err(|e| sub("move_base/goal", e))?
    };
    let _simple_goal_sub = {
        let (sim, out, params) = (sim.clone(), out.clone(), params.clone());
        rosrust::subscribe(
            "move_base_simple/goal",
            10,
            move |msg: geometry_msgs::PoseStamped| {
                let mut s = sim.lock().expect("simulation lock");
                let id = actionlib_msgs::GoalID {
                    stamp: rosrust::now(),
                    id: String::new(),
                };
                take_goal(&mut s, &out, &params, &id, &msg);
            },
        )
        .map_err(|e| sub("move_base_simple/goal", e))?
    };
    let _cancel_sub = {
        let (sim, out) = (sim.clone(), out.clone());
        rosrust::subscribe(
            "move_base/cancel",
            10,
            move |msg: actionlib_msgs::GoalID| {
                let mut s = sim.lock().expect("simulation lock");
                let now = rosrust::now().seconds();
                let ended = s.goals.cancel(&msg.id, msg.stamp.seconds(), now);
                if !ended.is_empty() {
                    s.base.stop();
                } else if !msg.id.is_empty() {
                    rosrust::ros_warn!(
                        "base_sim: cancel of goal {:?} ignored: no goal in progress has that id",
                        msg.id
                    );
                }
                for g in &ended {
                    send_result(&out, g);
                }
            },
        )
        .map_err(|e| sub("move_base/cancel", e))?
    };

    rosrust::ros_info!(
        "base_sim: start ({:.2}, {:.2}, yaw {:.2}) in {}, {} Hz",
        params.start.x,
        params.start.y,
        params.start.yaw,
        params.global_frame,
        params.rate
    );
    let rate = rosrust::rate(params.rate);
    let status_every = (params.rate / 5.0).round().max(1.0) as u64; // the status list at ~5 Hz
    let mut last = rosrust::now().seconds();
    let mut tick: u64 = 0;
    while rosrust::is_ok() {
        let now = rosrust::now().seconds();
        let dt = (now - last).clamp(0.0, 0.2);
        last = now;
        {
            let mut s = sim.lock().expect("simulation lock");
            match s.base.step(dt) {
                Some(GoalEnd::Reached) => {
                    finish(&mut s, &out, GoalState::Succeeded, "reached the goal")
                }
                Some(GoalEnd::Failed(why)) => finish(&mut s, &out, GoalState::Aborted, &why),
                None => {}
            }
            publish_state(&s, &out, &params);
            if tick.is_multiple_of(status_every) {
                publish_status(&mut s, &out, now);
            }
        }
        tick += 1;
        rate.sleep();
    }
    Ok(())
}

/// Handles a new goal: rejects it when it is in the wrong frame or malformed, else preempts the goal in
/// progress and starts driving (or aborts at once when there is no way there).
fn take_goal(
    s: &mut Sim,
    out: &Outputs,
    params: &Params,
    id: &actionlib_msgs::GoalID,
    target: &geometry_msgs::PoseStamped,
) {
    let now = rosrust::now().seconds();
    let frame = target.header.frame_id.trim_start_matches('/');
    let refused = if !frame.is_empty() && frame != params.global_frame {
        Some(format!(
            "the goal is in frame '{frame}', this base takes goals in '{}'",
            params.global_frame
        ))
    } else if !s.base.has_map() {
        Some("no map received yet on the map topic".to_string())
    } else {
        None
    };
    let pose = node_support::pose2(&target.pose);
    let refused = refused.or_else(|| pose.as_ref().err().map(|e| format!("the goal's {e}")));
    if let Some(why) = refused {
        rosrust::ros_warn!("base_sim: goal rejected: {why}");
        let goal = s.goals.reject(&id.id, id.stamp.seconds(), now, &why);
        send_result(out, &goal);
        return;
    }
    let pose = pose.expect("checked above");
    let (accepted, preempted) = s.goals.accept(&id.id, id.stamp.seconds(), now);
    for g in &preempted {
        send_result(out, g);
    }
    let Some(accepted) = accepted else {
        rosrust::ros_warn!(
            "base_sim: goal {:?} ignored: a goal with that id was already taken",
            id.id
        );
        return;
    };
    match s.base.start(pose) {
        Ok(()) => {
            rosrust::ros_info!(
                "base_sim: goal {accepted}: ({:.2}, {:.2}, yaw {:.2})",
                pose.x,
                pose.y,
                pose.yaw
            );
            publish_plan(&s.base, out, params);
        }
        Err(why) => finish(s, out, GoalState::Aborted, &why.to_string()),
    }
}

/// Ends the goal in progress and publishes its result.
fn finish(s: &mut Sim, out: &Outputs, status: GoalState, why: &str) {
    if let Some(goal) = s.goals.finish(status, why, rosrust::now().seconds()) {
        if status == GoalState::Aborted {
            rosrust::ros_warn!("base_sim: goal {} aborted: {why}", goal.id);
        }
        send_result(out, &goal);
    }
}

fn goal_status(g: &basesim::Goal) -> actionlib_msgs::GoalStatus {
    actionlib_msgs::GoalStatus {
        goal_id: actionlib_msgs::GoalID {
            stamp: rosrust::Time::from_nanos((g.stamp * 1e9).round() as i64),
            id: g.id.clone(),
        },
        status: g.status as u8,
        text: g.text.clone(),
    }
}

fn send_result(out: &Outputs, g: &basesim::Goal) {
    let msg = move_base_msgs::MoveBaseActionResult {
        header: node_support::header(""),
        status: goal_status(g),
        result: move_base_msgs::MoveBaseResult {},
    };
    if let Err(e) = out.result.send(msg) {
        rosrust::ros_err!("base_sim: cannot publish move_base/result: {e}");
    }
}

fn publish_status(s: &mut Sim, out: &Outputs, now: f64) {
    let msg = actionlib_msgs::GoalStatusArray {
        header: node_support::header(""),
        status_list: s.goals.status_list(now).iter().map(goal_status).collect(),
    };
    if let Err(e) = out.status.send(msg) {
        rosrust::ros_err!("base_sim: cannot publish move_base/status: {e}");
    }
}

fn publish_plan(base: &Base, out: &Outputs, params: &Params) {
    let msg = nav_msgs::Path {
        header: node_support::header(&params.global_frame),
        poses: base
            .path()
            .iter()
            .map(|&(x, y)| geometry_msgs::PoseStamped {
                header: node_support::header(&params.global_frame),
                pose: node_support::pose_msg(Pose2 { x, y, yaw: 0.0 }),
            })
            .collect(),
    };
    if let Err(e) = out.plan.send(msg) {
        rosrust::ros_err!("base_sim: cannot publish move_base/plan: {e}");
    }
}

/// Odometry, ground truth, the two transforms and the feedback of the goal in progress.
fn publish_state(s: &Sim, out: &Outputs, params: &Params) {
    let pose = node_support::pose_msg(s.base.pose());
    let (v, w) = s.base.velocity();
    let odom = |frame: &str| nav_msgs::Odometry {
        header: node_support::header(frame),
        child_frame_id: params.base_frame.clone(),
        pose: geometry_msgs::PoseWithCovariance {
            pose: pose.clone(),
            covariance: [0.0; 36],
        },
        twist: geometry_msgs::TwistWithCovariance {
            twist: geometry_msgs::Twist {
                linear: geometry_msgs::Vector3 {
                    x: v,
                    y: 0.0,
                    z: 0.0,
                },
                angular: geometry_msgs::Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: w,
                },
            },
            covariance: [0.0; 36],
        },
    };
    let transform =
        |parent: &str, child: &str, p: &geometry_msgs::Pose| geometry_msgs::TransformStamped {
            header: node_support::header(parent),
            child_frame_id: child.to_string(),
            transform: geometry_msgs::Transform {
                translation: geometry_msgs::Vector3 {
                    x: p.position.x,
                    y: p.position.y,
                    z: p.position.z,
                },
                rotation: p.orientation.clone(),
            },
        };
    let identity = node_support::pose_msg(Pose2::default());
    let tf = tf2_msgs::TFMessage {
        transforms: vec![
            transform(&params.global_frame, &params.odom_frame, &identity),
            transform(&params.odom_frame, &params.base_frame, &pose),
        ],
    };
    let sent = out
        .odom
        .send(odom(&params.odom_frame))
        .and_then(|()| out.ground_truth.send(odom(&params.global_frame)))
        .and_then(|()| out.tf.send(tf));
    if let Err(e) = sent {
        rosrust::ros_err!("base_sim: cannot publish the base's state: {e}");
    }
    if let Some(goal) = s.goals.active() {
        let msg = move_base_msgs::MoveBaseActionFeedback {
            header: node_support::header(""),
            status: goal_status(goal),
            feedback: move_base_msgs::MoveBaseFeedback {
                base_position: geometry_msgs::PoseStamped {
                    header: node_support::header(&params.global_frame),
                    pose,
                },
            },
        };
        if let Err(e) = out.feedback.send(msg) {
            rosrust::ros_err!("base_sim: cannot publish move_base/feedback: {e}");
        }
    }
}

/// The grid of a nav_msgs/OccupancyGrid (its origin's yaw taken from the quaternion), in `frame` (or no frame),
/// within gridmap's bounds.
fn to_grid(msg: &nav_msgs::OccupancyGrid, frame: &str) -> Result<gridmap::OccupancyGrid, String> {
    let got = msg.header.frame_id.trim_start_matches('/');
    if !got.is_empty() && got != frame {
        return Err(format!(
            "the map is in frame {got:?}, this base works in {frame:?}"
        ));
    }
    node_support::occupancy_grid(msg)
}
