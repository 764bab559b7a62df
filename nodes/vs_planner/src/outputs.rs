//! What vs_planner publishes: heat maps, plan, goal, packets and the result.

use gridmap::Pose2;
use node_support::grid_search as gs;
use rosrust_msg::{geometry_msgs, nav_msgs, objsearch_msgs};
use team::live::{LiveSearch, Plan};

/// The node's publishers.
pub struct Outputs {
    frame: String,
    heat_maps: Vec<rosrust::Publisher<nav_msgs::OccupancyGrid>>,
    plan: rosrust::Publisher<nav_msgs::Path>,
    goal: rosrust::Publisher<geometry_msgs::PoseStamped>,
    team: rosrust::Publisher<objsearch_msgs::TeamBelief>,
    result: rosrust::Publisher<objsearch_msgs::SearchResult>,
}

impl Outputs {
    /// Advertises every topic (`belief_map/<target>` for each of `targets`), positions in `frame`.
    pub fn new(targets: &[String], frame: &str) -> Result<Self, String> {
        fn latched<T: rosrust::Message>(topic: &str) -> Result<rosrust::Publisher<T>, String> {
            let mut p =
                rosrust::publish(topic, 2).map_err(|e| format!("cannot advertise {topic}: {e}"))?;
            p.set_latching(true);
            Ok(p)
        }
        Ok(Outputs {
            frame: frame.to_string(),
            heat_maps: targets
                .iter()
                .map(|t| latched(&format!("belief_map/{t}")))
                .collect::<Result<_, _>>()?,
            plan: latched("plan")?,
            goal: latched("current_goal")?,
            team: rosrust::publish("team_belief", 10)
                .map_err(|e| format!("cannot advertise team_belief: {e}"))?,
            result: latched("search_result")?,
        })
    }

    /// Every target's heat map.
    pub fn heat_maps(&self, live: &LiveSearch) {
        let info = gs::map_meta(live.grid_info());
        for (i, publisher) in self.heat_maps.iter().enumerate() {
            let msg = nav_msgs::OccupancyGrid {
                header: node_support::header(&self.frame),
                info: info.clone(),
                data: live.heat_map(i),
            };
            warn_on(publisher.send(msg), "belief_map");
        }
    }

    /// After a reading: the heat maps and this robot's packet (the robot at `pose`).
    pub fn beliefs(&self, live: &mut LiveSearch, pose: Pose2) {
        self.heat_maps(live);
        let packet = live.packet(rosrust::now().seconds(), pose);
        warn_on(self.team.send(gs::team_belief(&packet)), "team_belief");
    }

    /// A new plan: the path (robot, then the hot spots in visiting order) and the goal `goal`.
    pub fn plan(&self, live: &LiveSearch, plan: &Plan, robot: Pose2, goal: Pose2) {
        let stamped = |p: Pose2| geometry_msgs::PoseStamped {
            header: node_support::header(&self.frame),
            pose: node_support::pose_msg(p),
        };
        let mut poses = vec![stamped(robot)];
        for &c in &plan.route {
            let (x, y) = live.cell_centre(c);
            poses.push(stamped(Pose2 { x, y, yaw: 0.0 }));
        }
        let path = nav_msgs::Path {
            header: node_support::header(&self.frame),
            poses,
        };
        warn_on(self.plan.send(path), "plan");
        warn_on(self.goal.send(stamped(goal)), "current_goal");
    }

    /// The final result.
    pub fn result(&self, live: &LiveSearch, reason: &str, distance: f64, time: f64) {
        let answers = live.answers();
        let msg = objsearch_msgs::SearchResult {
            header: node_support::header(&self.frame),
            robot_id: live.state().robot_id().to_string(),
            reason: reason.to_string(),
            targets: answers.iter().map(|a| a.name.clone()).collect(),
            found: answers.iter().map(|a| a.found).collect(),
            cells: answers.iter().map(|a| a.cell as u32).collect(),
            positions: answers
                .iter()
                .map(|a| {
                    let (x, y) = live.cell_centre(a.cell);
                    gs::point(x, y)
                })
                .collect(),
            confidence: answers.iter().map(|a| a.confidence).collect(),
            grid: gs::map_meta(live.grid_info()),
            distance,
            time,
            analyses: live.analyses() as u32,
        };
        warn_on(self.result.send(msg), "search_result");
    }
}

/// Logs a failed publish.
fn warn_on(sent: Result<(), rosrust::error::Error>, topic: &str) {
    if let Err(e) = sent {
        rosrust::ros_err!("vs_planner: cannot publish {topic}: {e}");
    }
}
