//! `goal_dispatch`: the move_base action client (`node_support::move_base_client`, the state machine
//! `goaldispatch`) as a node, for programs that do not link it: it takes goals as poses and reports how each
//! one ended.
//!
//! Usage: `goal_dispatch [_action:=move_base] [_frame:=map] [_server_timeout:=30] [_status_timeout:=5]
//! [_goal_timeout:=300] [_ack_timeout:=5] [_result_grace:=2]` (seconds; see `goaldispatch::Config`).
//! Subscribes `goal_dispatch/goal` (geometry_msgs/PoseStamped in `~frame`, or no frame: a new goal replaces
//! the one in progress) and `goal_dispatch/cancel` (actionlib_msgs/GoalID: that goal id, or the goal in
//! progress when the id is empty). Publishes `goal_dispatch/accepted` (actionlib_msgs/GoalID: the id given to
//! each goal taken) and `goal_dispatch/report` (objsearch_msgs/GoalReport, one per goal: arrived, cancelled,
//! replaced, not arrived, rejected, server vanished or timed out, with the reason). A goal in another frame or
//! with an unusable pose is reported REJECTED with an empty id. Talks to the server on `ACTION/goal`,
//! `ACTION/cancel`, `ACTION/status`, `ACTION/feedback` and `ACTION/result`.

use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};

use node_support::move_base_client::{self, MoveBaseClient, Outcome, Pose2, Report};
use node_support::WaitEnd;
use rosrust_msg::{actionlib_msgs, geometry_msgs, objsearch_msgs};

fn main() -> ExitCode {
    node_support::run("goal_dispatch", run)
}

fn run() -> Result<(), String> {
    node_support::init("goal_dispatch")?;
    let action = node_support::string("~action", "move_base");
    let frame = node_support::string("~frame", "map");
    let timeouts = move_base_client::timeouts_from_params()?;
    let client = Arc::new(MoveBaseClient::new(&action, &frame, timeouts)?);
    let adv = |t: &str, e: rosrust::error::Error| format!("cannot advertise {t}: {e}");
    let reports = rosrust::publish::<objsearch_msgs::GoalReport>("goal_dispatch/report", 10)
        .map_err(|e| adv("goal_dispatch/report", e))?;
    let accepted = rosrust::publish::<actionlib_msgs::GoalID>("goal_dispatch/accepted", 10)
        .map_err(|e| adv("goal_dispatch/accepted", e))?;
    let reports = Arc::new(reports);
    let sub = |t: &str, e: rosrust::error::Error| format!("cannot subscribe to {t}: {e}");
    let _goals = {
        let (client, reports, frame) = (client.clone(), reports.clone(), frame.clone());
        rosrust::subscribe(
            "goal_dispatch/goal",
            10,
            move |msg: geometry_msgs::PoseStamped| match goal_pose(&msg, &frame) {
                Ok(pose) => {
                    let id = client.send(pose);
                    let taken = actionlib_msgs::GoalID {
                        stamp: rosrust::now(),
                        id,
                    };
                    if let Err(e) = accepted.send(taken) {
                        rosrust::ros_err!(
                            "goal_dispatch: cannot publish goal_dispatch/accepted: {e}"
                        );
                    }
                }
                Err(why) => {
                    rosrust::ros_warn!("goal_dispatch: goal rejected: {why}");
                    let refused = objsearch_msgs::GoalReport {
                        header: node_support::header(&frame),
                        id: String::new(),
                        outcome: objsearch_msgs::GoalReport::REJECTED,
                        reason: why,
                        goal: msg,
                        elapsed: 0.0,
                    };
                    publish(&reports, refused);
                }
            },
        )
        .map_err(|e| sub("goal_dispatch/goal", e))?
    };
    let _cancels = {
        let client = client.clone();
        rosrust::subscribe(
            "goal_dispatch/cancel",
            10,
            move |msg: actionlib_msgs::GoalID| {
                let id = if msg.id.is_empty() {
                    client.active().map(|g| g.id)
                } else {
                    Some(msg.id)
                };
                match id {
                    Some(id) => client.cancel(&id),
                    None => {
                        rosrust::ros_warn!(
                            "goal_dispatch: cancel of the goal in progress ignored: there is none"
                        );
                    }
                }
            },
        )
        .map_err(|e| sub("goal_dispatch/cancel", e))?
    };
    rosrust::ros_info!("goal_dispatch: goals in {frame} to the {action} action server");
    loop {
        match client.next_report(Instant::now() + Duration::from_secs(1)) {
            Ok(r) => publish(&reports, report_msg(&r, &frame)),
            Err(WaitEnd::Timeout) => {}
            Err(WaitEnd::Shutdown | WaitEnd::Disconnected) => return Ok(()),
        }
    }
}

/// The planar pose of a goal in `frame` (or no frame); an error names what is wrong with it.
fn goal_pose(msg: &geometry_msgs::PoseStamped, frame: &str) -> Result<Pose2, String> {
    let got = msg.header.frame_id.trim_start_matches('/');
    if !got.is_empty() && got != frame {
        return Err(format!(
            "the goal is in frame {got:?}, goals go in {frame:?}"
        ));
    }
    node_support::pose2(&msg.pose).map_err(|e| format!("the goal's {e}"))
}

fn report_msg(r: &Report, frame: &str) -> objsearch_msgs::GoalReport {
    let outcome = match r.outcome {
        Outcome::Arrived => objsearch_msgs::GoalReport::ARRIVED,
        Outcome::Cancelled => objsearch_msgs::GoalReport::CANCELLED,
        Outcome::Replaced => objsearch_msgs::GoalReport::REPLACED,
        Outcome::NotArrived => objsearch_msgs::GoalReport::NOT_ARRIVED,
        Outcome::Rejected => objsearch_msgs::GoalReport::REJECTED,
        Outcome::ServerVanished => objsearch_msgs::GoalReport::SERVER_VANISHED,
        Outcome::TimedOut => objsearch_msgs::GoalReport::TIMED_OUT,
    };
    objsearch_msgs::GoalReport {
        header: node_support::header(frame),
        id: r.id.clone(),
        outcome,
        reason: r.reason.clone(),
        goal: geometry_msgs::PoseStamped {
            header: node_support::header(frame),
            pose: node_support::pose_msg(r.pose),
        },
        elapsed: r.elapsed,
    }
}

fn publish(
    reports: &rosrust::Publisher<objsearch_msgs::GoalReport>,
    msg: objsearch_msgs::GoalReport,
) {
    if let Err(e) = reports.send(msg) {
        rosrust::ros_err!("goal_dispatch: cannot publish goal_dispatch/report: {e}");
    }
}
