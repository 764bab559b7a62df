//! The state machine: one goal in progress at most, the server's liveness, and the timers.

use std::collections::VecDeque;

use crate::{Command, Config, Event, GoalState, Level, Outcome, Pose2, Report, ServerStatus};

/// How many ids of reported goals are remembered, so that late messages about them are recognised.
const REMEMBERED: usize = 64;

/// The goal in progress, as the planner may look at it.
#[derive(Clone, Debug, PartialEq)]
pub struct ActiveGoal {
    /// Its id.
    pub id: String,
    /// Where it is to go (map frame).
    pub pose: Pose2,
    /// Whether it was published (false while it waits for the server).
    pub sent: bool,
    /// Whether a cancel was requested.
    pub cancelling: bool,
    /// The server's last word on it (`None` before the server showed it).
    pub state: Option<GoalState>,
    /// The base's position in the last feedback on it.
    pub base: Option<Pose2>,
}

/// The goal in progress with its timers.
#[derive(Clone, Debug)]
struct Tracked {
    view: ActiveGoal,
    /// When the planner sent it.
    created: f64,
    /// When it was published.
    sent_at: Option<f64>,
    /// When a cancel was published.
    cancel_at: Option<f64>,
    /// Whether the server has shown it (status, feedback or result).
    acknowledged: bool,
    /// Whether it was published a second time because the server did not show the first.
    resent: bool,
    /// Since when the status list shows it ended, and the server's text (the result is due).
    ended_in_status: Option<(f64, GoalState, String)>,
    /// Since when the status lists lack it after showing it.
    missing_since: Option<f64>,
}

/// The actionlib client of one action server (see the crate docs).
#[derive(Clone, Debug)]
pub struct Dispatcher {
    config: Config,
    id_prefix: String,
    sent: u64,
    last_status: Option<f64>,
    goal_listeners: usize,
    /// Whether the server was up at the last event (for the log lines of the transitions).
    was_up: bool,
    current: Option<Tracked>,
    reported: VecDeque<String>,
}

impl Dispatcher {
    /// A client whose goal ids are `{id_prefix}-1`, `{id_prefix}-2`, …; `config` must be valid
    /// ([`Config::validate`]).
    pub fn new(id_prefix: &str, config: Config) -> Result<Dispatcher, String> {
        config.validate()?;
        Ok(Dispatcher {
            config,
            id_prefix: id_prefix.to_string(),
            sent: 0,
            last_status: None,
            goal_listeners: 0,
            was_up: false,
            current: None,
            reported: VecDeque::new(),
        })
    }

    /// Why the server is not up at `now` (no status yet or for too long, nothing subscribes to the goal
    /// topic); `None` when it is up.
    pub fn server_down(&self, now: f64) -> Option<String> {
        match self.last_status {
            None => Some("the server has sent no status".to_string()),
            Some(t) if now - t > self.config.status_timeout => Some(format!(
                "the server has sent no status for {:.1} s",
                now - t
            )),
            _ if self.goal_listeners == 0 => {
                Some("nothing subscribes to the goal topic".to_string())
            }
            _ => None,
        }
    }

    /// The goal in progress (waiting for the server, sent, or being cancelled).
    pub fn active(&self) -> Option<&ActiveGoal> {
        self.current.as_ref().map(|t| &t.view)
    }

    /// Takes a new goal at `now`: it replaces the goal in progress (reported [`Outcome::Replaced`]) and is
    /// published as soon as the server is up (at once when it is). A pose that is not finite is reported
    /// [`Outcome::Rejected`] at once. Returns the new goal's id.
    pub fn send(&mut self, now: f64, pose: Pose2) -> (String, Vec<Command>) {
        self.sent += 1;
        let id = format!("{}-{}", self.id_prefix, self.sent);
        let mut out = Vec::new();
        if let Some(old) = self.current.take() {
            let reason = format!("replaced by goal {id}");
            self.report(now, old, Outcome::Replaced, reason, &mut out);
        }
        let goal = Tracked {
            view: ActiveGoal {
                id: id.clone(),
                pose,
                sent: false,
                cancelling: false,
                state: None,
                base: None,
            },
            created: now,
            sent_at: None,
            cancel_at: None,
            acknowledged: false,
            resent: false,
            ended_in_status: None,
            missing_since: None,
        };
        if [pose.x, pose.y, pose.yaw].iter().all(|v| v.is_finite()) {
            self.current = Some(goal);
            self.step(now, &mut out);
        } else {
            let reason = format!(
                "the pose ({}, {}, yaw {}) is not finite",
                pose.x, pose.y, pose.yaw
            );
            self.report(now, goal, Outcome::Rejected, reason, &mut out);
        }
        (id, out)
    }

    /// Asks to cancel goal `id` at `now`: a goal still waiting for the server is reported
    /// [`Outcome::Cancelled`] at once; a sent one gets a cancel request and is reported when the server
    /// confirms (or after [`Config::ack_timeout`]). An id that is not the goal in progress is logged and ignored.
    pub fn cancel(&mut self, now: f64, id: &str) -> Vec<Command> {
        let mut out = Vec::new();
        match self.current.take() {
            Some(mut g) if g.view.id == id => {
                if !g.view.sent {
                    let reason = "cancelled before it was sent".to_string();
                    self.report(now, g, Outcome::Cancelled, reason, &mut out);
                } else {
                    if g.cancel_at.is_none() {
                        g.cancel_at = Some(now);
                        g.view.cancelling = true;
                        out.push(Command::Cancel { id: id.to_string() });
                    }
                    self.current = Some(g);
                }
            }
            other => {
                self.current = other;
                let why = if self.reported.iter().any(|r| r == id) {
                    format!("cancel of goal {id:?} ignored: it is already over")
                } else {
                    format!("cancel of goal {id:?} ignored: no such goal was sent by this client")
                };
                out.push(Command::Log(Level::Warn, why));
            }
        }
        self.step(now, &mut out);
        out
    }

    /// Takes what the server published (or a tick) at `now`, then checks every timer.
    pub fn handle(&mut self, now: f64, event: Event) -> Vec<Command> {
        let mut out = Vec::new();
        match event {
            Event::Status(list) => {
                self.last_status = Some(now);
                self.status(now, &list, &mut out);
            }
            Event::Feedback(status, base) => self.feedback(status, base, &mut out),
            Event::Result(status) => self.result(now, status, &mut out),
            Event::GoalListeners(n) => self.goal_listeners = n,
            Event::Tick => {}
        }
        self.step(now, &mut out);
        out
    }

    /// The status list: the goal in progress is acknowledged, seen ending, or missed; other ids are ignored.
    fn status(&mut self, now: f64, list: &[ServerStatus], out: &mut Vec<Command>) {
        let Some(g) = self.current.as_mut().filter(|g| g.view.sent) else {
            return;
        };
        let Some(s) = list.iter().find(|s| s.id == g.view.id) else {
            if g.acknowledged {
                g.missing_since.get_or_insert(now);
            }
            return;
        };
        let Some(state) = GoalState::from_code(s.code) else {
            out.push(unknown_code(s));
            return;
        };
        g.acknowledged = true;
        g.missing_since = None;
        g.view.state = Some(state);
        if state.is_terminal() {
            if g.ended_in_status.is_none() {
                g.ended_in_status = Some((now, state, s.text.clone()));
            }
        } else {
            g.ended_in_status = None;
        }
    }

    fn feedback(&mut self, s: ServerStatus, base: Option<Pose2>, out: &mut Vec<Command>) {
        let Some(g) = self
            .current
            .as_mut()
            .filter(|g| g.view.sent && g.view.id == s.id)
        else {
            return;
        };
        match GoalState::from_code(s.code) {
            Some(state) => {
                g.acknowledged = true;
                g.missing_since = None;
                if !state.is_terminal() {
                    g.view.state = Some(state);
                }
                if base.is_some() {
                    g.view.base = base;
                }
            }
            None => out.push(unknown_code(&s)),
        }
    }

    /// A result: ends the goal in progress when it is about it; late results of reported goals are
    /// expected (a replaced goal's PREEMPTED) and dropped, results of other clients' goals logged.
    fn result(&mut self, now: f64, s: ServerStatus, out: &mut Vec<Command>) {
        let ours = self
            .current
            .as_ref()
            .is_some_and(|g| g.view.sent && g.view.id == s.id);
        if !ours {
            if !self.reported.iter().any(|r| *r == s.id) {
                out.push(Command::Log(
                    Level::Info,
                    format!(
                        "result for goal {:?} ignored: not a goal in progress of this client",
                        s.id
                    ),
                ));
            }
            return;
        }
        match GoalState::from_code(s.code) {
            Some(state) if state.is_terminal() => {
                let g = self.current.take().expect("checked above");
                let (outcome, reason) = ended(state, &s.text, g.cancel_at.is_some());
                self.report(now, g, outcome, reason, out);
            }
            Some(state) => out.push(Command::Log(
                Level::Warn,
                format!(
                    "result for goal {:?} ignored: its status {state:?} is not an end",
                    s.id
                ),
            )),
            None => out.push(unknown_code(&s)),
        }
    }

    /// Publishes a waiting goal when the server is up, and fires every timer that ran out.
    fn step(&mut self, now: f64, out: &mut Vec<Command>) {
        let down = self.server_down(now);
        match (&down, self.was_up) {
            (None, false) => out.push(Command::Log(Level::Info, "the server is up".to_string())),
            (Some(why), true) => out.push(Command::Log(
                Level::Warn,
                format!("the server vanished: {why}"),
            )),
            _ => {}
        }
        self.was_up = down.is_none();
        let Some(mut g) = self.current.take() else {
            return;
        };
        let cfg = self.config.clone();
        let end = match (g.sent_at, &down) {
            (None, None) => {
                g.sent_at = Some(now);
                g.view.sent = true;
                out.push(Command::SendGoal {
                    id: g.view.id.clone(),
                    pose: g.view.pose,
                });
                None
            }
            (None, Some(why)) if now - g.created > cfg.server_timeout => Some((
                Outcome::ServerVanished,
                format!("no server within {} s: {why}", cfg.server_timeout),
            )),
            (None, Some(_)) => None,
            (Some(_), Some(why)) => Some((
                Outcome::ServerVanished,
                format!("the server vanished while the goal was in progress: {why}"),
            )),
            (Some(sent_at), None)
                if !g.acknowledged
                    && !g.resent
                    && g.cancel_at.is_none()
                    && now - sent_at > cfg.ack_timeout =>
            {
                // rosrust drops a subscriber's connection only when a write to it fails, so the first
                // message after a server died and came back can go out on the dead connection alone.
                g.resent = true;
                g.sent_at = Some(now);
                out.push(Command::Log(
                    Level::Warn,
                    format!(
                        "goal {}: the server did not show it within {} s; sent again once",
                        g.view.id, cfg.ack_timeout
                    ),
                ));
                out.push(Command::SendGoal {
                    id: g.view.id.clone(),
                    pose: g.view.pose,
                });
                None
            }
            (Some(sent_at), None) => self.timer_end(now, sent_at, &g, out),
        };
        match end {
            Some((outcome, reason)) => self.report(now, g, outcome, reason, out),
            None => self.current = Some(g),
        }
    }

    /// The end a sent goal's timers call for at `now` (the server being up), publishing a cancel where the
    /// server may still be working on it.
    fn timer_end(
        &self,
        now: f64,
        sent_at: f64,
        g: &Tracked,
        out: &mut Vec<Command>,
    ) -> Option<(Outcome, String)> {
        let cfg = &self.config;
        let cancel = |out: &mut Vec<Command>| {
            out.push(Command::Cancel {
                id: g.view.id.clone(),
            })
        };
        if let Some((since, state, text)) = &g.ended_in_status {
            if now - since > cfg.result_grace {
                let (outcome, reason) = ended(*state, text, g.cancel_at.is_some());
                return Some((
                    outcome,
                    format!("{reason} (from the status list: the result did not arrive)"),
                ));
            }
        }
        if let Some(since) = g.missing_since {
            if now - since > cfg.result_grace {
                return Some((
                    Outcome::NotArrived,
                    format!(
                        "the server dropped the goal from its status list without a result for {:.1} s (restarted?)",
                        now - since
                    ),
                ));
            }
        }
        if let Some(at) = g.cancel_at {
            if now - at > cfg.ack_timeout {
                return Some((
                    Outcome::Cancelled,
                    format!(
                        "the server did not confirm the cancel within {} s",
                        cfg.ack_timeout
                    ),
                ));
            }
            return None;
        }
        if !g.acknowledged && now - sent_at > cfg.ack_timeout {
            cancel(out);
            return Some((
                Outcome::NotArrived,
                format!(
                    "the server did not show the goal in its status, feedback or result within {} s",
                    cfg.ack_timeout
                ),
            ));
        }
        if now - sent_at > cfg.goal_timeout {
            cancel(out);
            return Some((
                Outcome::TimedOut,
                format!("not over within {} s (cancelled)", cfg.goal_timeout),
            ));
        }
        None
    }

    fn report(
        &mut self,
        now: f64,
        g: Tracked,
        outcome: Outcome,
        reason: String,
        out: &mut Vec<Command>,
    ) {
        if self.reported.len() == REMEMBERED {
            self.reported.pop_front();
        }
        self.reported.push_back(g.view.id.clone());
        out.push(Command::Report(Report {
            id: g.view.id,
            pose: g.view.pose,
            outcome,
            reason,
            elapsed: now - g.created,
        }));
    }
}

/// The outcome of a goal the server ended with `state` and `text`; `cancelling` when the client asked to
/// cancel it.
fn ended(state: GoalState, text: &str, cancelling: bool) -> (Outcome, String) {
    let text = if text.is_empty() { "(no text)" } else { text };
    match state {
        GoalState::Succeeded => (Outcome::Arrived, text.to_string()),
        GoalState::Rejected => (Outcome::Rejected, text.to_string()),
        GoalState::Preempted | GoalState::Recalled if cancelling => {
            (Outcome::Cancelled, text.to_string())
        }
        GoalState::Preempted | GoalState::Recalled => (
            Outcome::NotArrived,
            format!("the server preempted the goal (another client's cancel or goal?): {text}"),
        ),
        GoalState::Aborted => (Outcome::NotArrived, format!("the server aborted: {text}")),
        _ => (
            Outcome::NotArrived,
            format!("the server lost the goal: {text}"),
        ),
    }
}

fn unknown_code(s: &ServerStatus) -> Command {
    Command::Log(
        Level::Warn,
        format!(
            "status code {} of goal {:?} ignored: not an actionlib GoalStatus",
            s.code, s.id
        ),
    )
}
