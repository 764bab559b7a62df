//! The goal bookkeeping of an actionlib action server with one goal at a time, as `move_base` runs it
//! (actionlib's SimpleActionServer policy): a new goal preempts the one in progress, a cancel request
//! preempts the goals it names, every goal ends exactly once with a terminal status, and finished goals stay
//! in the status list for a while so that clients see how they ended.
//!
//! Cancel requests follow actionlib's rules: an empty id and a zero stamp cancel every goal, an id cancels that
//! goal, a non-zero stamp cancels every goal stamped at or before it. (A cancel that arrives before its goal is
//! not remembered: such a goal is accepted when it arrives.)
//!
//! A goal's status is a [`GoalState`]; this server uses Active and the terminal Preempted, Succeeded, Aborted
//! and Rejected.

pub use goalstatus::GoalState;

/// A goal the server knows about.
#[derive(Clone, Debug, PartialEq)]
pub struct Goal {
    /// The goal's id (the client's, or one the server made up when it was empty).
    pub id: String,
    /// The client's stamp of the goal id (seconds).
    pub stamp: f64,
    /// Where it stands.
    pub status: GoalState,
    /// Why it ended (empty while active).
    pub text: String,
    /// When it ended (seconds), `None` while active.
    pub ended_at: Option<f64>,
}

/// The goals of one action server.
#[derive(Clone, Debug)]
pub struct GoalTracker {
    goals: Vec<Goal>,
    keep_for: f64,
    made_up_ids: u64,
    name: String,
}

impl GoalTracker {
    /// A tracker that keeps finished goals in the status list for `keep_for` seconds (actionlib's
    /// `status_list_timeout`, 5 s by default); `name` prefixes the ids it makes up.
    pub fn new(name: &str, keep_for: f64) -> Self {
        GoalTracker {
            goals: Vec::new(),
            keep_for,
            made_up_ids: 0,
            name: name.to_string(),
        }
    }

    /// The goal in progress.
    pub fn active(&self) -> Option<&Goal> {
        self.goals.iter().find(|g| g.status == GoalState::Active)
    }

    /// Accepts a new goal at time `now`: it becomes the active goal, and the previous active goal (returned)
    /// is preempted. A goal whose id is already known is a duplicate: nothing changes and `None` is returned
    /// as the id.
    pub fn accept(&mut self, id: &str, stamp: f64, now: f64) -> (Option<String>, Vec<Goal>) {
        if !id.is_empty() && self.goals.iter().any(|g| g.id == id) {
            return (None, Vec::new());
        }
        let ended = self.end_where(
            |g| g.status == GoalState::Active,
            GoalState::Preempted,
            "preempted by a new goal",
            now,
        );
        let id = self.id_for(id, now);
        self.goals.push(Goal {
            id: id.clone(),
            stamp,
            status: GoalState::Active,
            text: String::new(),
            ended_at: None,
        });
        (Some(id), ended)
    }

    /// Records a goal refused at time `now` without touching the goal in progress.
    pub fn reject(&mut self, id: &str, stamp: f64, now: f64, why: &str) -> Goal {
        let goal = Goal {
            id: self.id_for(id, now),
            stamp,
            status: GoalState::Rejected,
            text: why.to_string(),
            ended_at: Some(now),
        };
        self.goals.push(goal.clone());
        goal
    }

    /// Applies a cancel request (actionlib's rules, see the module docs); returns the goals it preempted.
    pub fn cancel(&mut self, id: &str, stamp: f64, now: f64) -> Vec<Goal> {
        let all = id.is_empty() && stamp == 0.0;
        let id = id.to_string();
        self.end_where(
            |g| {
                g.status == GoalState::Active
                    && (all || g.id == id || (stamp != 0.0 && g.stamp <= stamp))
            },
            GoalState::Preempted,
            "cancelled",
            now,
        )
    }

    /// Ends the goal in progress with a terminal `status` and its reason; returns it (`None` when idle).
    pub fn finish(&mut self, status: GoalState, why: &str, now: f64) -> Option<Goal> {
        debug_assert!(status.is_terminal());
        self.end_where(|g| g.status == GoalState::Active, status, why, now)
            .pop()
    }

    /// The status list at time `now`: the active goal and the goals that ended less than `keep_for` ago.
    pub fn status_list(&mut self, now: f64) -> &[Goal] {
        let keep_for = self.keep_for;
        self.goals
            .retain(|g| g.ended_at.map_or(true, |t| now - t < keep_for));
        &self.goals
    }

    fn end_where(
        &mut self,
        pick: impl Fn(&Goal) -> bool,
        status: GoalState,
        why: &str,
        now: f64,
    ) -> Vec<Goal> {
        let mut ended = Vec::new();
        for g in self.goals.iter_mut().filter(|g| pick(g)) {
            g.status = status;
            g.text = why.to_string();
            g.ended_at = Some(now);
            ended.push(g.clone());
        }
        ended
    }

    fn id_for(&mut self, id: &str, now: f64) -> String {
        if !id.is_empty() {
            return id.to_string();
        }
        self.made_up_ids += 1;
        format!("{}-{}-{:.3}", self.name, self.made_up_ids, now)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_goal_preempts_the_active_one_and_each_goal_ends_once() {
        let mut t = GoalTracker::new("base_sim", 5.0);
        let (a, ended) = t.accept("a", 1.0, 1.0);
        assert_eq!(a.as_deref(), Some("a"));
        assert!(ended.is_empty());
        let (b, ended) = t.accept("b", 2.0, 2.0);
        assert_eq!(b.as_deref(), Some("b"));
        assert_eq!(ended.len(), 1);
        assert_eq!(
            (ended[0].id.as_str(), ended[0].status),
            ("a", GoalState::Preempted)
        );
        assert_eq!(t.active().map(|g| g.id.as_str()), Some("b"));
        let done = t.finish(GoalState::Succeeded, "", 3.0).unwrap();
        assert_eq!((done.id.as_str(), done.status), ("b", GoalState::Succeeded));
        assert!(
            t.finish(GoalState::Aborted, "again", 3.5).is_none(),
            "a goal ends once"
        );
        assert!(t.cancel("", 0.0, 4.0).is_empty(), "nothing left to cancel");
    }

    #[test]
    fn cancel_follows_actionlibs_id_and_stamp_rules() {
        let mut t = GoalTracker::new("base_sim", 5.0);
        t.accept("a", 10.0, 10.0);
        assert!(t.cancel("other", 0.0, 11.0).is_empty());
        assert!(
            t.cancel("", 9.0, 11.0).is_empty(),
            "stamped before the goal"
        );
        let ended = t.cancel("", 10.0, 11.0);
        assert_eq!(
            (ended[0].id.as_str(), ended[0].status),
            ("a", GoalState::Preempted)
        );
        t.accept("b", 12.0, 12.0);
        assert_eq!(t.cancel("b", 0.0, 13.0).len(), 1);
        t.accept("c", 14.0, 14.0);
        assert_eq!(
            t.cancel("", 0.0, 15.0).len(),
            1,
            "empty id and zero stamp cancel everything"
        );
        assert!(t.active().is_none());
    }

    #[test]
    fn duplicates_are_ignored_empty_ids_are_made_up_and_old_goals_leave_the_list() {
        let mut t = GoalTracker::new("base_sim", 5.0);
        t.accept("a", 1.0, 1.0);
        assert_eq!(t.accept("a", 1.0, 1.5), (None, Vec::new()));
        assert_eq!(t.active().map(|g| g.id.as_str()), Some("a"));
        let (made_up, _) = t.accept("", 0.0, 2.0);
        assert!(made_up.unwrap().starts_with("base_sim-1-"));
        let rejected = t.reject("r", 2.5, 2.5, "wrong frame");
        assert_eq!(rejected.status, GoalState::Rejected);
        assert!(
            t.active().is_some(),
            "a rejection leaves the active goal alone"
        );
        assert_eq!(t.status_list(3.0).len(), 3);
        t.finish(GoalState::Aborted, "no path", 4.0);
        let ids: Vec<&str> = t.status_list(7.6).iter().map(|g| g.id.as_str()).collect();
        assert_eq!(
            ids.len(),
            1,
            "a (ended at 2.0) and r (2.5) are gone, {ids:?}"
        );
        assert!(t.status_list(9.5).is_empty());
    }
}
