//! The actionlib client of `move_base` (one goal at a time, as actionlib's `SimpleActionClient` runs it) as a
//! pure state machine, so that every planner sends its goals the same way and the protocol is tested without
//! ROS.
//!
//! Events go in ([`Dispatcher::handle`] for what the server publishes and for time passing,
//! [`Dispatcher::send`] and [`Dispatcher::cancel`] for the planner's requests), commands come out
//! ([`Command`]: publish a goal, publish a cancel, a [`Report`] of how a goal ended, a log line). Every call
//! takes the time `now` in seconds from a clock of the caller's choosing (monotonic; the ROS adapter uses the
//! wall clock, tests a number), so that every timeout is tested by passing a number.
//!
//! What the client does:
//! - a goal waits until the server is up: a status message within [`Config::status_timeout`] and a subscriber
//!   on the goal topic; after [`Config::server_timeout`] without a server it is reported
//!   [`Outcome::ServerVanished`];
//! - every goal gets a new id (`PREFIX-N`; the adapter's prefix holds the node's name and start time, so ids
//!   stay unique across restarts of the client);
//! - the server's status list, feedback and results are matched by goal id: messages about other ids (other
//!   clients' goals, goals this client already reported) never touch the goal in progress;
//! - a new goal replaces the one in progress (reported [`Outcome::Replaced`]; the server preempts it);
//! - a cancel is published and confirmed by the server's result, or reported after [`Config::ack_timeout`];
//! - a goal that is not over within [`Config::goal_timeout`] is cancelled and reported [`Outcome::TimedOut`];
//! - a server that stops publishing status for [`Config::status_timeout`], or that nothing subscribes to the
//!   goal topic of any more, has vanished: the goal in progress is reported [`Outcome::ServerVanished`];
//! - a lost result (the status list shows the goal ended, no result follows within [`Config::result_grace`])
//!   is reported from the status; a goal the server forgets (a restarted server's status list lacks it) is
//!   reported [`Outcome::NotArrived`];
//! - a goal the server does not show within [`Config::ack_timeout`] is sent once more under the same id
//!   (actionlib servers ignore a repeated id; a publisher may keep the connection of a server that died and
//!   came back until a write to it fails), and reported [`Outcome::NotArrived`] when it is not shown within
//!   another [`Config::ack_timeout`].

#![warn(missing_docs)]

mod dispatcher;

pub use dispatcher::{ActiveGoal, Dispatcher};
pub use goalstatus::GoalState;
pub use gridmap::Pose2;

/// The client's timeouts, in seconds; [`Config::default`] holds the documented defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// How long a goal waits for the server to be up before it is reported [`Outcome::ServerVanished`] (30).
    pub server_timeout: f64,
    /// No status message for this long, and the server is gone (5; move_base publishes status at 5 Hz or more).
    pub status_timeout: f64,
    /// How long a goal may take from being sent until it is over, before it is cancelled and reported
    /// [`Outcome::TimedOut`] (300).
    pub goal_timeout: f64,
    /// How long the server has to show a sent goal (in its status, feedback or result) and to confirm a cancel (5).
    pub ack_timeout: f64,
    /// How long the result may lag behind a status list that shows the goal ended or no longer shows it (2).
    pub result_grace: f64,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            server_timeout: 30.0,
            status_timeout: 5.0,
            goal_timeout: 300.0,
            ack_timeout: 5.0,
            result_grace: 2.0,
        }
    }
}

impl Config {
    /// Every timeout must be a finite positive number of seconds; the error names the first that is not.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("server_timeout", self.server_timeout),
            ("status_timeout", self.status_timeout),
            ("goal_timeout", self.goal_timeout),
            ("ack_timeout", self.ack_timeout),
            ("result_grace", self.result_grace),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "{name} must be a positive number of seconds, got {v}"
                ));
            }
        }
        Ok(())
    }
}

/// One goal's status as the server publishes it (an actionlib_msgs/GoalStatus).
#[derive(Clone, Debug, PartialEq)]
pub struct ServerStatus {
    /// The goal's id.
    pub id: String,
    /// The GoalStatus code (checked by [`GoalState::from_code`]).
    pub code: u8,
    /// The server's text (why it ended).
    pub text: String,
}

/// What the server publishes, and time passing.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A status list (`move_base/status`): the server's heartbeat.
    Status(Vec<ServerStatus>),
    /// Feedback on one goal (`move_base/feedback`), with the base's position when it is known.
    Feedback(ServerStatus, Option<Pose2>),
    /// The result of one goal (`move_base/result`).
    Result(ServerStatus),
    /// How many subscribers the goal topic has (the server listens when there is at least one).
    GoalListeners(usize),
    /// Time passed (timeouts are checked on every event; this one carries nothing else).
    Tick,
}

/// How a goal ended, from the planner's side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The server reached the goal (SUCCEEDED).
    Arrived = 1,
    /// Cancelled on the planner's request.
    Cancelled = 2,
    /// Replaced by the planner's next goal before it was over.
    Replaced = 3,
    /// The server gave up or lost the goal (ABORTED, preempted by someone else, forgotten, never shown).
    NotArrived = 4,
    /// The server refused the goal (REJECTED), or the client did (a pose that is not finite).
    Rejected = 5,
    /// The server was not there within [`Config::server_timeout`], or stopped while the goal was in progress.
    ServerVanished = 6,
    /// Not over within [`Config::goal_timeout`] (the client cancelled it).
    TimedOut = 7,
}

/// How one goal ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The goal's id.
    pub id: String,
    /// Where it was to go (map frame).
    pub pose: Pose2,
    /// How it ended.
    pub outcome: Outcome,
    /// Why, in words (the server's text when it gave one).
    pub reason: String,
    /// Seconds from [`Dispatcher::send`] to this report.
    pub elapsed: f64,
}

/// A log line's level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Something the operator may want to know (the server came up).
    Info,
    /// Something went wrong or was ignored (a cancel of an unknown id, the server vanished).
    Warn,
}

/// What the caller must do.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Publish this goal (`move_base/goal`), stamped now.
    SendGoal {
        /// The goal id.
        id: String,
        /// Where to go (map frame).
        pose: Pose2,
    },
    /// Publish a cancel request for this goal id (`move_base/cancel`).
    Cancel {
        /// The goal id.
        id: String,
    },
    /// A goal is over: hand the report to the planner.
    Report(Report),
    /// Log a line.
    Log(Level, String),
}
