//! `team_relay`: the lossy link of a team (paper B §3.5) as a node: forwards each robot's
//! objsearch_msgs/TeamBelief to every teammate, each delivery kept with probability `~csr`, drawn from a seeded
//! stream (`team::live::Link`, as the team simulator draws it).
//!
//! Usage: `team_relay _robots:="robot1 robot2" [_csr:=0.5] [_seed:=0]`. Subscribes `/ROBOT/team_belief` for each
//! robot and publishes what gets through on `/ROBOT/teammate_beliefs` of the others. A packet whose `robot_id`
//! is not the robot whose topic it came on is logged with the sender and dropped; the receivers check the rest
//! (grid, values, targets, sequence) and log and ignore bad packets themselves.

use std::process::ExitCode;
use std::sync::{Arc, Mutex};

use rosrust_msg::objsearch_msgs::TeamBelief;
use team::live::Link;

fn main() -> ExitCode {
    node_support::run("team_relay", run)
}

fn run() -> Result<(), String> {
    node_support::init("team_relay")?;
    let robots: Vec<String> = node_support::string("~robots", "")
        .split_whitespace()
        .map(String::from)
        .collect();
    if robots.len() < 2 {
        return Err(format!(
            "parameter ~robots must name at least two robots, got {robots:?}"
        ));
    }
    let csr = node_support::number("~csr", 0.5)?;
    let seed = node_support::grid_search::whole("~seed", 0)? as u64;
    let link = Arc::new(Mutex::new(
        Link::new(csr, seed).map_err(|e| format!("~{e}"))?,
    ));
    let outs = robots
        .iter()
        .map(|r| {
            let topic = format!("/{r}/teammate_beliefs");
            rosrust::publish::<TeamBelief>(&topic, 20)
                .map_err(|e| format!("cannot advertise {topic}: {e}"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let outs = Arc::new(outs);
    let mut subs = Vec::new();
    for (k, robot) in robots.iter().enumerate() {
        let (link, outs, robot, robots) =
            (link.clone(), outs.clone(), robot.clone(), robots.clone());
        let topic = format!("/{robot}/team_belief");
        let sub = rosrust::subscribe(&topic, 20, move |msg: TeamBelief| {
            if msg.robot_id != robot {
                rosrust::ros_warn!(
                    "team_relay: packet from {:?} on {robot}'s topic dropped: the sender is not {robot}",
                    msg.robot_id
                );
                return;
            }
            for (q, out) in outs.iter().enumerate() {
                if q == k || !link.lock().expect("link lock").delivers() {
                    continue;
                }
                if let Err(e) = out.send(msg.clone()) {
                    rosrust::ros_err!("team_relay: cannot forward to {}: {e}", robots[q]);
                }
            }
        })
        .map_err(|e| format!("cannot subscribe to {topic}: {e}"))?;
        subs.push(sub);
    }
    rosrust::ros_info!("team_relay: {robots:?}, CSR {csr}, seed {seed}");
    rosrust::spin();
    Ok(())
}
