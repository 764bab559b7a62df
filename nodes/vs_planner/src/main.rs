//! `vs_planner`: paper B's grid visual-search planner (Fig. 10) on one robot, a thin node over
//! `team::live::LiveSearch` (beliefs, Eq. 4/16 updates, packets, the convolutional policy with motion costs and
//! hot spots) that sends its goals through `node_support::move_base_client` (goal dispatch).
//!
//! Usage: `vs_planner [_baseline:=BASELINE.json] [_targets:="coke"] …` (parameters: README and
//! `config/vs_planner.yaml`). Subscribes `map` (nav_msgs/OccupancyGrid, latched; a new one replans),
//! `detections` (objsearch_msgs/DetectionArray: every reading updates every target's belief, then the robot
//! replans), `base_pose_ground_truth` (nav_msgs/Odometry in the map frame: where the robot is),
//! `teammate_beliefs` (objsearch_msgs/TeamBelief from teammates: merged, bad packets logged and ignored).
//! Publishes `belief_map/<target>` (latched nav_msgs/OccupancyGrid heat maps, 0–100 = belief / max), `plan`
//! (latched nav_msgs/Path: the robot, then the hot spots in visiting order), `current_goal` (latched
//! geometry_msgs/PoseStamped), `team_belief` (objsearch_msgs/TeamBelief after each reading), `search_result`
//! (latched objsearch_msgs/SearchResult when every target is found or `~max_time` ran out). Goals go to the
//! `move_base` action through the goal-dispatch client; a goal that ends not arrived, rejected or timed out is
//! not chosen again until the next map, and the robot replans at once.

mod outputs;

use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use goaldispatch::Outcome;
use gridmap::{OccupancyGrid, Pose2};
use node_support::grid_search as gs;
use node_support::move_base_client::{timeouts_from_params, MoveBaseClient};
use outputs::Outputs;
use rosrust_msg::{nav_msgs, objsearch_msgs};
use team::live::{LiveSearch, LiveSetup};
use team::{Method, PriorSpec, TeamConfig};
use vsearch::{HotSpotParams, TabularPolicy};

fn main() -> ExitCode {
    node_support::run("vs_planner", run)
}

/// The search and what the node keeps beside it, behind one lock.
struct Search {
    /// Set when the first map and pose are in.
    live: Option<LiveSearch>,
    /// The newest map not yet given to the search.
    map: Option<OccupancyGrid>,
    /// The robot's last pose.
    pose: Option<Pose2>,
    /// The goal in progress: dispatch id and cell.
    goal: Option<(String, usize)>,
    /// Replan at the next turn of the main loop.
    replan: bool,
    /// Metres travelled since the search started.
    distance: f64,
    started: Option<Instant>,
    done: bool,
}

fn run() -> Result<(), String> {
    node_support::init("vs_planner")?;
    let setup = read_setup()?;
    let baseline_path = node_support::string("~baseline", "");
    if baseline_path.is_empty() {
        return Err("parameter ~baseline (the trained baseline policy, JSON) is not set".into());
    }
    let baseline = TabularPolicy::load(std::path::Path::new(&baseline_path))
        .map_err(|e| format!("~baseline {baseline_path}: {e}"))?;
    let frame = node_support::string("~global_frame", "map");
    let max_time = node_support::number("~max_time", 0.0)?;
    let look_wait = node_support::positive("~look_wait", 2.0)?;
    let client = Arc::new(MoveBaseClient::new(
        "move_base",
        &frame,
        timeouts_from_params()?,
    )?);
    let out = Arc::new(Outputs::new(&setup.targets, &frame)?);
    let search = Arc::new(Mutex::new(Search {
        live: None,
        map: None,
        pose: None,
        goal: None,
        replan: false,
        distance: 0.0,
        started: None,
        done: false,
    }));
    let sub = |what: &str, e: rosrust::error::Error| format!("cannot subscribe to {what}: {e}");

    let _map_sub = {
        let (search, frame) = (search.clone(), frame.clone());
        rosrust::subscribe("map", 1, move |msg: nav_msgs::OccupancyGrid| {
            let got = msg.header.frame_id.trim_start_matches('/');
            let map = if !got.is_empty() && got != frame {
                Err(format!("it is in frame {got:?}, not {frame:?}"))
            } else {
                node_support::occupancy_grid(&msg)
            };
            match map {
                Ok(map) => {
                    let mut s = search.lock().expect("search lock");
                    s.map = Some(map);
                    s.replan = true;
                }
                Err(why) => {
                    rosrust::ros_err!("vs_planner: map ignored: {why}");
                }
            }
        })
        .map_err(|e| sub("map", e))?
    };
    let _pose_sub = {
        let (search, frame) = (search.clone(), frame.clone());
        rosrust::subscribe(
            "base_pose_ground_truth",
            5,
            move |msg: nav_msgs::Odometry| {
                let got = msg.header.frame_id.trim_start_matches('/');
                let pose = if !got.is_empty() && got != frame {
                    Err(format!("it is in frame {got:?}, not {frame:?}"))
                } else {
                    node_support::pose2(&msg.pose.pose)
                };
                match pose {
                    Ok(p) => {
                        let mut s = search.lock().expect("search lock");
                        if let (Some(last), Some(_)) = (s.pose, s.started) {
                            s.distance += (p.x - last.x).hypot(p.y - last.y);
                        }
                        s.pose = Some(p);
                    }
                    Err(why) => {
                        rosrust::ros_warn!("vs_planner: robot pose ignored: {why}");
                    }
                }
            },
        )
        .map_err(|e| sub("base_pose_ground_truth", e))?
    };
    let _detections_sub = {
        let (search, out) = (search.clone(), out.clone());
        rosrust::subscribe(
            "detections",
            20,
            move |msg: objsearch_msgs::DetectionArray| {
                let mut s = search.lock().expect("search lock");
                let Some(live) = s.live.as_mut() else {
                    rosrust::ros_warn!("vs_planner: reading ignored: no map and robot pose yet");
                    return;
                };
                let observed =
                    gs::reading(&msg).and_then(|r| live.observe(&r).map_err(|e| e.to_string()));
                match observed {
                    Ok(o) => {
                        for why in &o.ignored {
                            rosrust::ros_warn!("vs_planner: part of a reading ignored: {why}");
                        }
                        for &(i, cell) in &o.discovered {
                            let (x, y) = live.cell_centre(cell);
                            rosrust::ros_info!(
                                "vs_planner: found {} at ({x:.1}, {y:.1}) after {} readings",
                                live.state().targets()[i],
                                live.analyses()
                            );
                        }
                        let pose = s.pose.unwrap_or(msg_pose(&msg));
                        let live = s.live.as_mut().expect("checked above");
                        out.beliefs(live, pose);
                        s.replan = true;
                    }
                    Err(why) => {
                        rosrust::ros_warn!("vs_planner: reading ignored: {why}");
                    }
                }
            },
        )
        .map_err(|e| sub("detections", e))?
    };
    let _team_sub = {
        let (search, out) = (search.clone(), out.clone());
        rosrust::subscribe(
            "teammate_beliefs",
            20,
            move |msg: objsearch_msgs::TeamBelief| {
                let mut s = search.lock().expect("search lock");
                let Some(live) = s.live.as_mut() else {
                    return;
                };
                let before = live.state().discovered().to_vec();
                let receipt = gs::team_packet(&msg)
                    .map_err(|e| format!("packet from {}: {e}", msg.robot_id))
                    .and_then(|p| live.receive(&p).map_err(|e| e.to_string()));
                match receipt {
                    Ok(_) => {
                        out.heat_maps(live);
                        if live.state().discovered() != before.as_slice() {
                            s.replan = true;
                        }
                    }
                    Err(why) => {
                        rosrust::ros_warn!("vs_planner: teammate packet ignored: {why}");
                    }
                }
            },
        )
        .map_err(|e| sub("teammate_beliefs", e))?
    };

    rosrust::ros_info!(
        "vs_planner: {} searching for {:?} with baseline {baseline_path}",
        setup.robot_id,
        setup.targets
    );
    let mut setup = Some(setup);
    let mut look_until: Option<Instant> = None;
    while rosrust::is_ok() {
        // How the last goal ended.
        while let Ok(report) = client.next_report(Instant::now()) {
            let mut s = search.lock().expect("search lock");
            let ours = s.goal.as_ref().is_some_and(|(id, _)| *id == report.id);
            if !ours {
                continue;
            }
            let (_, cell) = s.goal.take().expect("checked");
            match report.outcome {
                Outcome::Arrived => look_until = Some(Instant::now() + secs(look_wait)),
                Outcome::Cancelled | Outcome::Replaced => {}
                Outcome::ServerVanished => {
                    rosrust::ros_warn!("vs_planner: {}; waiting for move_base", report.reason);
                    s.replan = true;
                }
                Outcome::NotArrived | Outcome::Rejected | Outcome::TimedOut => {
                    rosrust::ros_warn!(
                        "vs_planner: goal not reached ({:?}: {}); replanning without it",
                        report.outcome,
                        report.reason
                    );
                    if let Some(live) = s.live.as_mut() {
                        live.goal_failed(cell);
                    }
                    s.replan = true;
                }
            }
        }
        // Arrived and no reading came within ~look_wait: plan again anyway.
        if look_until.is_some_and(|t| Instant::now() > t) {
            look_until = None;
            search.lock().expect("search lock").replan = true;
        }
        {
            let mut s = search.lock().expect("search lock");
            start_or_update(&mut s, &mut setup, &baseline, &out);
            let timed_out = max_time > 0.0
                && s.started
                    .is_some_and(|t| t.elapsed().as_secs_f64() > max_time);
            if !s.done
                && s.live.is_some()
                && (s.live.as_ref().is_some_and(|l| l.all_found()) || timed_out)
            {
                finish(
                    &mut s,
                    &client,
                    &out,
                    if timed_out { "time" } else { "found" },
                );
            } else if s.replan && !s.done && client.server_down().is_none() {
                s.replan = false;
                look_until = None;
                plan(&mut s, &client, &out);
            }
        }
        if !node_support::sleep(Duration::from_millis(100)) {
            break;
        }
    }
    Ok(())
}

/// Starts the search once the first map and pose are in; gives a newer map to a running search.
fn start_or_update(
    s: &mut Search,
    setup: &mut Option<LiveSetup>,
    baseline: &TabularPolicy,
    out: &Outputs,
) {
    let Some(map) = s.map.take() else {
        return;
    };
    match (s.live.as_mut(), s.pose) {
        (Some(live), _) => match live.set_map(&map) {
            Ok(()) => {
                rosrust::ros_info!("vs_planner: new map: replanning");
                out.heat_maps(live);
            }
            Err(e) => {
                rosrust::ros_err!("vs_planner: map ignored: {e}");
            }
        },
        (None, Some(pose)) => {
            let Some(config) = setup.take() else {
                return;
            };
            match LiveSearch::new(config.clone(), baseline, &map, (pose.x, pose.y)) {
                Ok(live) => {
                    let info = live.grid_info();
                    rosrust::ros_info!(
                        "vs_planner: searching {} x {} cells of {} m from ({:.1}, {:.1})",
                        info.width,
                        info.height,
                        info.resolution,
                        pose.x,
                        pose.y
                    );
                    out.heat_maps(&live);
                    s.live = Some(live);
                    s.started = Some(Instant::now());
                    s.distance = 0.0;
                }
                Err(e) => {
                    rosrust::ros_err!("vs_planner: cannot search this map: {e}");
                    *setup = Some(config);
                }
            }
        }
        (None, None) => s.map = Some(map),
    }
}

/// Chooses the next action from the robot's pose and sends its goal unless it is the goal in progress.
fn plan(s: &mut Search, client: &MoveBaseClient, out: &Outputs) {
    let (Some(live), Some(pose)) = (s.live.as_mut(), s.pose) else {
        return;
    };
    let plan = match live.plan((pose.x, pose.y)) {
        Ok(Some(plan)) => plan,
        Ok(None) => return,
        Err(e) => {
            rosrust::ros_err!("vs_planner: cannot plan: {e}");
            return;
        }
    };
    if s.goal.as_ref().is_some_and(|(_, cell)| *cell == plan.goal) {
        return;
    }
    let (x, y) = live.cell_centre(plan.goal);
    let yaw = if plan.goal == plan.from {
        pose.yaw
    } else {
        (y - pose.y).atan2(x - pose.x)
    };
    let id = client.send(Pose2 { x, y, yaw });
    out.plan(live, &plan, pose, Pose2 { x, y, yaw });
    s.goal = Some((id, plan.goal));
}

/// Ends the search: cancels the goal in progress and publishes the result.
fn finish(s: &mut Search, client: &MoveBaseClient, out: &Outputs, reason: &str) {
    s.done = true;
    if let Some((id, _)) = s.goal.take() {
        client.cancel(&id);
    }
    let time = s.started.map_or(0.0, |t| t.elapsed().as_secs_f64());
    if let Some(live) = s.live.as_ref() {
        out.result(live, reason, s.distance, time);
        rosrust::ros_info!(
            "vs_planner: search over ({reason}): {:?}, {:.1} m in {time:.1} s, {} readings",
            live.answers()
                .iter()
                .map(|a| (
                    a.name.as_str(),
                    a.found,
                    live.cell_centre(a.cell),
                    a.confidence
                ))
                .collect::<Vec<_>>(),
            s.distance,
            live.analyses()
        );
    }
}

/// The sensor pose of a reading (where the robot was when it looked), for packets before any odometry.
fn msg_pose(msg: &objsearch_msgs::DetectionArray) -> Pose2 {
    node_support::pose2(&msg.sensor_pose_map).unwrap_or_default()
}

fn secs(s: f64) -> Duration {
    Duration::from_secs_f64(s)
}

/// The search's parameters (README: vs_planner).
fn read_setup() -> Result<LiveSetup, String> {
    let targets: Vec<String> = node_support::string("~targets", "")
        .split_whitespace()
        .map(String::from)
        .collect();
    if targets.is_empty() {
        return Err("parameter ~targets (the target names, space-separated) is empty".into());
    }
    let default_id = rosrust::name()
        .trim_start_matches('/')
        .split('/')
        .next()
        .unwrap_or("robot")
        .to_string();
    let method = match node_support::string("~method", "proposed_extensions").as_str() {
        "proposed" => Method::Proposed,
        "proposed_extensions" => Method::ProposedExtensions,
        other => {
            return Err(format!(
                "parameter ~method must be proposed (the paper's) or proposed_extensions, got {other:?}"
            ))
        }
    };
    let d = TeamConfig::default();
    let config = TeamConfig {
        method,
        threshold: node_support::number("~found_threshold", d.threshold)?,
        hot_spots: HotSpotParams {
            seeds: gs::whole("~hot_spot_seeds", d.hot_spots.seeds)?,
            max_hot_spots: gs::whole("~max_hot_spots", d.hot_spots.max_hot_spots)?,
            gamma: node_support::number("~gamma", d.hot_spots.gamma)?,
        },
        prior: PriorSpec {
            bias: 0.0,
            decoys: 0,
        },
        ..d
    };
    Ok(LiveSetup {
        robot_id: node_support::string("~robot_id", &default_id),
        targets,
        grid: gs::search_grid_params()?,
        model: gs::observation_model()?,
        config,
        kernel_side: gs::whole("~kernel", 5)?,
        preference: gs::whole("~preference", 0)?,
        seed: gs::whole("~seed", 0)? as u64,
    })
}
