//! The one way objsearch's planners send goals to `move_base`: [`goaldispatch::Dispatcher`] (the actionlib
//! client's state machine) over the action's five topics `ACTION/{goal,cancel,status,feedback,result}`, linked
//! into the planner's process. Reports of how each goal ended come in order from [`MoveBaseClient::next_report`].
//! The client is `Sync`: share it (an `Arc`) between a planner's callbacks and its main loop.
//!
//! Timeouts come from [`timeouts_from_params`] (the private parameters `~server_timeout`, `~status_timeout`,
//! `~goal_timeout`, `~ack_timeout`, `~result_grace`; defaults in [`goaldispatch::Config`]). The dispatcher's
//! clock is the wall clock (monotonic), so a stopped simulation clock cannot hide a vanished server.

use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex, Weak};
use std::time::{Duration, Instant};

/// What planners use with the client, so that they need no other crate for it.
pub use goaldispatch::{ActiveGoal, Config, Outcome, Pose2, Report};
use goaldispatch::{Command, Dispatcher, Event, Level, ServerStatus};
use rosrust_msg::{actionlib_msgs, geometry_msgs, move_base_msgs};

use crate::WaitEnd;

/// How often the client checks its timers and the goal topic's subscribers.
const TICK: Duration = Duration::from_millis(100);

/// What the topic callbacks and the timer thread share.
struct Shared {
    dispatcher: Mutex<Dispatcher>,
    goals: rosrust::Publisher<move_base_msgs::MoveBaseActionGoal>,
    cancels: rosrust::Publisher<actionlib_msgs::GoalID>,
    reports: Sender<Report>,
    frame: String,
    action: String,
    start: Instant,
}

impl Shared {
    fn now(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// Runs `f` on the dispatcher at the current time and carries out the commands it returns.
    fn with(&self, f: impl FnOnce(&mut Dispatcher, f64) -> Vec<Command>) {
        let mut d = self.dispatcher.lock().expect("dispatcher lock");
        let commands = f(&mut d, self.now());
        for c in commands {
            self.carry_out(c);
        }
    }

    fn carry_out(&self, c: Command) {
        let who = format!("{}: {} client", rosrust::name(), self.action);
        match c {
            Command::SendGoal { id, pose } => {
                let msg = move_base_msgs::MoveBaseActionGoal {
                    header: crate::header(""),
                    goal_id: actionlib_msgs::GoalID {
                        stamp: rosrust::now(),
                        id: id.clone(),
                    },
                    goal: move_base_msgs::MoveBaseGoal {
                        target_pose: geometry_msgs::PoseStamped {
                            header: crate::header(&self.frame),
                            pose: crate::pose_msg(pose),
                        },
                    },
                };
                match self.goals.send(msg) {
                    Ok(()) => {
                        rosrust::ros_info!(
                            "{who}: goal {id}: ({:.2}, {:.2}, yaw {:.2}) in {}",
                            pose.x,
                            pose.y,
                            pose.yaw,
                            self.frame
                        );
                    }
                    Err(e) => {
                        rosrust::ros_err!("{who}: cannot publish goal {id}: {e}");
                    }
                }
            }
            Command::Cancel { id } => {
                let msg = actionlib_msgs::GoalID {
                    stamp: rosrust::Time::default(),
                    id: id.clone(),
                };
                if let Err(e) = self.cancels.send(msg) {
                    rosrust::ros_err!("{who}: cannot publish the cancel of goal {id}: {e}");
                }
            }
            Command::Report(r) => {
                rosrust::ros_info!(
                    "{who}: goal {}: {:?} after {:.1} s: {}",
                    r.id,
                    r.outcome,
                    r.elapsed,
                    r.reason
                );
                // The planner may have dropped its receiver; the report is logged all the same.
                let _ = self.reports.send(r);
            }
            Command::Log(Level::Info, line) => {
                rosrust::ros_info!("{who}: {line}");
            }
            Command::Log(Level::Warn, line) => {
                rosrust::ros_warn!("{who}: {line}");
            }
        }
    }
}

/// An actionlib client of one `move_base_msgs/MoveBaseAction` server (see the module docs).
pub struct MoveBaseClient {
    shared: Arc<Shared>,
    reports: Mutex<Receiver<Report>>,
    _subscribers: Vec<rosrust::Subscriber>,
}

impl MoveBaseClient {
    /// A client of the action server at `action` (e.g. `move_base`, resolved like any topic name in the
    /// node's namespace), sending goals in `frame` (e.g. `map`), with the timeouts `config`.
    pub fn new(action: &str, frame: &str, config: Config) -> Result<MoveBaseClient, String> {
        let prefix = format!("{}-{:.6}", rosrust::name(), rosrust::now().seconds());
        let dispatcher = Dispatcher::new(&prefix, config)?;
        let topic = |leaf: &str| format!("{action}/{leaf}");
        let adv = |t: String, e: rosrust::error::Error| format!("cannot advertise {t}: {e}");
        let (tx, reports) = channel();
        let shared = Arc::new(Shared {
            dispatcher: Mutex::new(dispatcher),
            goals: rosrust::publish(&topic("goal"), 10).map_err(|e| adv(topic("goal"), e))?,
            cancels: rosrust::publish(&topic("cancel"), 10).map_err(|e| adv(topic("cancel"), e))?,
            reports: tx,
            frame: frame.to_string(),
            action: action.to_string(),
            start: Instant::now(),
        });
        let sub = |t: String, e: rosrust::error::Error| format!("cannot subscribe to {t}: {e}");
        let weak = Arc::downgrade(&shared);
        let on = move |event: Event| {
            if let Some(s) = weak.upgrade() {
                s.with(|d, now| d.handle(now, event));
            }
        };
        let subscribers = vec![
            {
                let on = on.clone();
                rosrust::subscribe(
                    &topic("status"),
                    10,
                    move |m: actionlib_msgs::GoalStatusArray| {
                        on(Event::Status(
                            m.status_list.iter().map(server_status).collect(),
                        ))
                    },
                )
                .map_err(|e| sub(topic("status"), e))?
            },
            {
                let on = on.clone();
                rosrust::subscribe(
                    &topic("feedback"),
                    10,
                    move |m: move_base_msgs::MoveBaseActionFeedback| {
                        let base = crate::pose2(&m.feedback.base_position.pose).ok();
                        on(Event::Feedback(server_status(&m.status), base))
                    },
                )
                .map_err(|e| sub(topic("feedback"), e))?
            },
            rosrust::subscribe(
                &topic("result"),
                10,
                move |m: move_base_msgs::MoveBaseActionResult| {
                    on(Event::Result(server_status(&m.status)))
                },
            )
            .map_err(|e| sub(topic("result"), e))?,
        ];
        spawn_timer(Arc::downgrade(&shared));
        Ok(MoveBaseClient {
            shared,
            reports: Mutex::new(reports),
            _subscribers: subscribers,
        })
    }

    /// Sends the base to `pose` (in the client's frame): the goal in progress, if any, is replaced; the goal
    /// is published once the server is up. Returns the goal's id; its [`Report`] comes from
    /// [`Self::next_report`].
    pub fn send(&self, pose: Pose2) -> String {
        let mut id = String::new();
        self.shared.with(|d, now| {
            let (new_id, commands) = d.send(now, pose);
            id = new_id;
            commands
        });
        id
    }

    /// Asks to cancel goal `id` (its report, normally `Cancelled`, follows from [`Self::next_report`]); an id that
    /// is not the goal in progress is logged and ignored.
    pub fn cancel(&self, id: &str) {
        self.shared.with(|d, now| d.cancel(now, id));
    }

    /// The next report of how a goal ended (one per goal sent, in order), waiting until `deadline` at most
    /// (a deadline of now only looks); wakes every 100 ms to notice a shutdown request.
    pub fn next_report(&self, deadline: Instant) -> Result<Report, WaitEnd> {
        let reports = self.reports.lock().expect("reports lock");
        if let Ok(r) = reports.try_recv() {
            return Ok(r);
        }
        crate::recv_until(&reports, deadline)
    }

    /// Why the server is not up now (no status for `status_timeout` s, or nothing subscribes to the goal
    /// topic); `None` when it is.
    pub fn server_down(&self) -> Option<String> {
        let d = self.shared.dispatcher.lock().expect("dispatcher lock");
        d.server_down(self.shared.now())
    }

    /// Waits until the server is up, at most `timeout` (logging why every 5 s); an error says why it is
    /// not, or that the node is shutting down.
    pub fn wait_for_server(&self, timeout: Duration) -> Result<(), String> {
        let end = Instant::now() + timeout;
        let mut said = Instant::now();
        while let Some(why) = self.server_down() {
            if Instant::now() > end {
                return Err(format!(
                    "no {} server within {:.0} s: {why}",
                    self.shared.action,
                    timeout.as_secs_f64()
                ));
            }
            if said.elapsed() > Duration::from_secs(5) {
                rosrust::ros_info!(
                    "{}: waiting for the {} server ({why})",
                    rosrust::name(),
                    self.shared.action
                );
                said = Instant::now();
            }
            if !crate::sleep(TICK) {
                return Err("shutting down".to_string());
            }
        }
        Ok(())
    }

    /// The goal in progress: id, pose, whether sent or being cancelled, the server's state, the base's
    /// position from the last feedback.
    pub fn active(&self) -> Option<ActiveGoal> {
        let d = self.shared.dispatcher.lock().expect("dispatcher lock");
        d.active().cloned()
    }
}

/// Ticks the dispatcher every [`TICK`] with the goal topic's subscriber count, until the client is dropped.
fn spawn_timer(shared: Weak<Shared>) {
    std::thread::spawn(move || {
        while let Some(s) = shared.upgrade() {
            let listeners = s.goals.subscriber_count();
            s.with(|d, now| {
                let mut commands = d.handle(now, Event::GoalListeners(listeners));
                commands.extend(d.handle(now, Event::Tick));
                commands
            });
            drop(s);
            std::thread::sleep(TICK);
        }
    });
}

fn server_status(s: &actionlib_msgs::GoalStatus) -> ServerStatus {
    ServerStatus {
        id: s.goal_id.id.clone(),
        code: s.status,
        text: s.text.clone(),
    }
}

/// The client's timeouts from the node's private parameters `~server_timeout`, `~status_timeout`,
/// `~goal_timeout`, `~ack_timeout` and `~result_grace` (seconds; each defaults to [`Config::default`]'s).
pub fn timeouts_from_params() -> Result<Config, String> {
    let d = Config::default();
    Ok(Config {
        server_timeout: crate::positive("~server_timeout", d.server_timeout)?,
        status_timeout: crate::positive("~status_timeout", d.status_timeout)?,
        goal_timeout: crate::positive("~goal_timeout", d.goal_timeout)?,
        ack_timeout: crate::positive("~ack_timeout", d.ack_timeout)?,
        result_grace: crate::positive("~result_grace", d.result_grace)?,
    })
}

#[cfg(test)]
mod tests {
    /// Planners share one client between their callbacks and their main loop.
    #[test]
    fn the_client_can_be_shared_between_threads() {
        fn shareable<T: Send + Sync>() {}
        shareable::<super::MoveBaseClient>();
    }
}
