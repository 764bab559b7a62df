//! The client's behaviour, event by event, with the clock passed as a number: every actionlib GoalStatus
//! transition, the timers, lost results, other goals' messages, a vanished and a restarted server.

use goaldispatch::{
    Command, Config, Dispatcher, Event, GoalState, Level, Outcome, Pose2, Report, ServerStatus,
};

const POSE: Pose2 = Pose2 {
    x: 1.0,
    y: 2.0,
    yaw: 0.5,
};

fn st(id: &str, code: u8, text: &str) -> ServerStatus {
    ServerStatus {
        id: id.to_string(),
        code,
        text: text.to_string(),
    }
}

fn reports(cmds: &[Command]) -> Vec<&Report> {
    cmds.iter()
        .filter_map(|c| match c {
            Command::Report(r) => Some(r),
            _ => None,
        })
        .collect()
}

fn the_report(cmds: &[Command]) -> Report {
    let r = reports(cmds);
    assert_eq!(r.len(), 1, "one report expected in {cmds:?}");
    r[0].clone()
}

fn sent_goals(cmds: &[Command]) -> Vec<String> {
    cmds.iter()
        .filter_map(|c| match c {
            Command::SendGoal { id, .. } => Some(id.clone()),
            _ => None,
        })
        .collect()
}

fn cancels(cmds: &[Command]) -> Vec<String> {
    cmds.iter()
        .filter_map(|c| match c {
            Command::Cancel { id } => Some(id.clone()),
            _ => None,
        })
        .collect()
}

fn warnings(cmds: &[Command]) -> Vec<String> {
    cmds.iter()
        .filter_map(|c| match c {
            Command::Log(Level::Warn, l) => Some(l.clone()),
            _ => None,
        })
        .collect()
}

/// A dispatcher with the default timeouts and the server up at t = 0 (a status and a goal subscriber).
fn up() -> Dispatcher {
    let mut d = Dispatcher::new("/test-1.5", Config::default()).unwrap();
    d.handle(0.0, Event::GoalListeners(1));
    d.handle(0.0, Event::Status(vec![]));
    d
}

/// `up()` with one goal sent at t = 0 and shown ACTIVE in the status at t = 0.2.
fn sent() -> (Dispatcher, String) {
    let mut d = up();
    let (id, cmds) = d.send(0.0, POSE);
    assert_eq!(sent_goals(&cmds), vec![id.clone()]);
    assert!(reports(&d.handle(0.2, Event::Status(vec![st(&id, 1, "")]))).is_empty());
    (d, id)
}

#[test]
fn a_goal_waits_for_a_status_and_a_subscriber_before_it_is_sent() {
    let mut d = Dispatcher::new("/p", Config::default()).unwrap();
    let (id, cmds) = d.send(0.0, POSE);
    assert!(sent_goals(&cmds).is_empty());
    assert!(d.active().is_some_and(|g| !g.sent));
    // A status alone is not enough: nothing subscribes to the goal topic yet (the goal would be lost).
    assert!(sent_goals(&d.handle(1.0, Event::Status(vec![]))).is_empty());
    assert!(d.server_down(1.0).unwrap().contains("subscribes"));
    let cmds = d.handle(1.1, Event::GoalListeners(1));
    assert_eq!(sent_goals(&cmds), vec![id.clone()]);
    assert!(d.server_down(1.1).is_none());
    assert!(d.active().is_some_and(|g| g.sent && g.id == id));
    // A subscriber alone is not enough either.
    let mut d = Dispatcher::new("/p", Config::default()).unwrap();
    d.send(0.0, POSE);
    assert!(sent_goals(&d.handle(0.5, Event::GoalListeners(1))).is_empty());
    assert!(d.server_down(0.5).unwrap().contains("no status"));
}

#[test]
fn a_goal_without_a_server_is_reported_after_the_server_timeout_and_not_before() {
    let cfg = Config {
        server_timeout: 10.0,
        ..Config::default()
    };
    let mut d = Dispatcher::new("/p", cfg).unwrap();
    let (id, _) = d.send(0.0, POSE);
    assert!(reports(&d.handle(9.9, Event::Tick)).is_empty());
    let r = the_report(&d.handle(10.1, Event::Tick));
    assert_eq!(
        (r.id.as_str(), r.outcome),
        (id.as_str(), Outcome::ServerVanished)
    );
    assert!(r.reason.contains("no server within 10 s"), "{}", r.reason);
    assert!((r.elapsed - 10.1).abs() < 1e-9);
    assert_eq!(r.pose, POSE);
    assert!(d.active().is_none());
}

#[test]
fn goal_ids_are_unique_and_carry_the_prefix() {
    let mut d = up();
    let ids: Vec<String> = (0..5).map(|i| d.send(i as f64, POSE).0).collect();
    let mut unique = ids.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), 5);
    assert!(ids.iter().all(|i| i.starts_with("/test-1.5-")));
}

#[test]
fn every_terminal_result_maps_to_its_outcome() {
    for (code, outcome, text) in [
        (3, Outcome::Arrived, "reached the goal"),
        (4, Outcome::NotArrived, "no path"),
        (5, Outcome::Rejected, "wrong frame"),
        (2, Outcome::NotArrived, "preempted by someone"),
        (8, Outcome::NotArrived, "recalled by someone"),
        (9, Outcome::NotArrived, "lost"),
    ] {
        let (mut d, id) = sent();
        let r = the_report(&d.handle(3.0, Event::Result(st(&id, code, text))));
        assert_eq!(r.outcome, outcome, "code {code}");
        assert!(r.reason.contains(text), "code {code}: {}", r.reason);
        assert!((r.elapsed - 3.0).abs() < 1e-9);
        assert!(d.active().is_none());
        // Nothing more is reported for that goal, whatever comes later.
        assert!(reports(&d.handle(3.1, Event::Result(st(&id, 3, "")))).is_empty());
        assert!(reports(&d.handle(100.0, Event::Status(vec![]))).is_empty());
    }
}

#[test]
fn non_terminal_states_are_tracked_and_never_reported() {
    let (mut d, id) = sent();
    for (t, code, state) in [
        (0.4, 0, GoalState::Pending),
        (0.6, 1, GoalState::Active),
        (0.8, 6, GoalState::Preempting),
        (1.0, 7, GoalState::Recalling),
    ] {
        assert!(reports(&d.handle(t, Event::Status(vec![st(&id, code, "")]))).is_empty());
        assert_eq!(d.active().unwrap().state, Some(state));
    }
    // A result whose status is not an end is logged, not taken.
    let cmds = d.handle(1.2, Event::Result(st(&id, 1, "")));
    assert!(reports(&cmds).is_empty());
    assert!(warnings(&cmds)[0].contains("not an end"));
    // A code actionlib does not define is logged and changes nothing.
    let cmds = d.handle(1.4, Event::Status(vec![st(&id, 42, "")]));
    assert!(warnings(&cmds)[0].contains("status code 42"));
    assert_eq!(d.active().unwrap().state, Some(GoalState::Recalling));
    let cmds = d.handle(1.5, Event::Result(st(&id, 200, "")));
    assert!(reports(&cmds).is_empty() && warnings(&cmds)[0].contains("200"));
    assert!(d.active().is_some());
}

#[test]
fn feedback_tracks_the_base_of_this_goal_only() {
    let (mut d, id) = sent();
    let here = Pose2 {
        x: 0.5,
        y: 0.7,
        yaw: 0.1,
    };
    d.handle(0.5, Event::Feedback(st(&id, 1, ""), Some(here)));
    assert_eq!(d.active().unwrap().base, Some(here));
    let elsewhere = Pose2 {
        x: 9.0,
        y: 9.0,
        yaw: 0.0,
    };
    d.handle(0.6, Event::Feedback(st("other", 1, ""), Some(elsewhere)));
    assert_eq!(d.active().unwrap().base, Some(here));
    // Feedback without a usable pose keeps the last one.
    d.handle(0.7, Event::Feedback(st(&id, 1, ""), None));
    assert_eq!(d.active().unwrap().base, Some(here));
}

#[test]
fn feedback_alone_acknowledges_a_goal() {
    let mut d = up();
    let (id, _) = d.send(0.0, POSE);
    for i in 1..=40 {
        let t = i as f64 * 0.25;
        d.handle(t, Event::Feedback(st(&id, 1, ""), None));
        // Statuses keep coming but (a server that lists goals late) do not show it yet.
        assert!(
            reports(&d.handle(t, Event::Status(vec![]))).is_empty(),
            "t {t}"
        );
    }
}

#[test]
fn a_new_goal_replaces_the_one_in_progress_and_its_late_result_is_dropped() {
    let (mut d, old) = sent();
    let (new, cmds) = d.send(1.0, POSE);
    let r = the_report(&cmds);
    assert_eq!(
        (r.id.as_str(), r.outcome),
        (old.as_str(), Outcome::Replaced)
    );
    assert!(r.reason.contains(&new));
    assert_eq!(sent_goals(&cmds), vec![new.clone()]);
    // The server preempts the old goal: its result is expected and changes nothing.
    let cmds = d.handle(1.1, Event::Result(st(&old, 2, "preempted by a new goal")));
    assert!(cmds.is_empty(), "{cmds:?}");
    assert_eq!(d.active().unwrap().id, new);
    let r = the_report(&d.handle(5.0, Event::Result(st(&new, 3, "reached the goal"))));
    assert_eq!((r.id, r.outcome), (new, Outcome::Arrived));
}

#[test]
fn a_goal_waiting_for_the_server_is_replaced_without_being_sent() {
    let mut d = Dispatcher::new("/p", Config::default()).unwrap();
    let (a, _) = d.send(0.0, POSE);
    let (b, cmds) = d.send(1.0, POSE);
    assert_eq!(the_report(&cmds).outcome, Outcome::Replaced);
    d.handle(2.0, Event::GoalListeners(1));
    assert_eq!(sent_goals(&d.handle(2.0, Event::Status(vec![]))), vec![b]);
    assert_ne!(a, d.active().unwrap().id);
}

#[test]
fn a_cancelled_goal_is_reported_when_the_server_confirms() {
    for code in [2, 8] {
        let (mut d, id) = sent();
        let cmds = d.cancel(1.0, &id);
        assert_eq!(cancels(&cmds), vec![id.clone()]);
        assert!(reports(&cmds).is_empty());
        assert!(d.active().unwrap().cancelling);
        // A second cancel publishes nothing more.
        assert!(cancels(&d.cancel(1.1, &id)).is_empty());
        let r = the_report(&d.handle(1.5, Event::Result(st(&id, code, "cancelled"))));
        assert_eq!(r.outcome, Outcome::Cancelled, "code {code}");
    }
}

#[test]
fn a_cancel_that_races_the_arrival_reports_the_arrival() {
    let (mut d, id) = sent();
    d.cancel(1.0, &id);
    let r = the_report(&d.handle(1.1, Event::Result(st(&id, 3, "reached the goal"))));
    assert_eq!(r.outcome, Outcome::Arrived);
}

#[test]
fn an_unconfirmed_cancel_is_reported_after_the_ack_timeout() {
    let (mut d, id) = sent();
    d.cancel(1.0, &id);
    for i in 1..=24 {
        let t = 1.0 + i as f64 * 0.2;
        assert!(reports(&d.handle(t, Event::Status(vec![st(&id, 1, "")]))).is_empty());
    }
    let r = the_report(&d.handle(6.1, Event::Status(vec![st(&id, 1, "")])));
    assert_eq!(r.outcome, Outcome::Cancelled);
    assert!(r.reason.contains("did not confirm"));
}

#[test]
fn a_goal_cancelled_before_it_was_sent_is_reported_at_once() {
    let mut d = Dispatcher::new("/p", Config::default()).unwrap();
    let (id, _) = d.send(0.0, POSE);
    let cmds = d.cancel(0.5, &id);
    assert!(cancels(&cmds).is_empty());
    assert_eq!(the_report(&cmds).outcome, Outcome::Cancelled);
    d.handle(1.0, Event::GoalListeners(1));
    assert!(sent_goals(&d.handle(1.0, Event::Status(vec![]))).is_empty());
}

#[test]
fn cancels_of_unknown_or_finished_ids_are_logged_and_change_nothing() {
    let (mut d, id) = sent();
    let cmds = d.cancel(1.0, "nobody's goal");
    assert!(cancels(&cmds).is_empty() && reports(&cmds).is_empty());
    assert!(warnings(&cmds)[0].contains("no such goal"));
    assert!(!d.active().unwrap().cancelling);
    d.handle(2.0, Event::Result(st(&id, 3, "")));
    let cmds = d.cancel(2.5, &id);
    assert!(warnings(&cmds)[0].contains("already over"));
    assert!(cancels(&cmds).is_empty());
}

#[test]
fn a_goal_that_takes_too_long_is_cancelled_and_reported_timed_out() {
    let cfg = Config {
        goal_timeout: 20.0,
        ..Config::default()
    };
    let mut d = Dispatcher::new("/p", cfg).unwrap();
    d.handle(0.0, Event::GoalListeners(1));
    d.handle(0.0, Event::Status(vec![]));
    let (id, _) = d.send(0.0, POSE);
    let mut t = 0.0;
    while t < 19.9 {
        t += 0.2;
        assert!(
            reports(&d.handle(t, Event::Status(vec![st(&id, 1, "")]))).is_empty(),
            "t {t}"
        );
    }
    let cmds = d.handle(20.1, Event::Status(vec![st(&id, 1, "")]));
    assert_eq!(the_report(&cmds).outcome, Outcome::TimedOut);
    assert_eq!(cancels(&cmds), vec![id.clone()]);
    // The server's PREEMPTED result for it comes late and is dropped.
    assert!(d.handle(20.3, Event::Result(st(&id, 2, ""))).is_empty());
}

#[test]
fn a_server_that_stops_sending_status_has_vanished() {
    let (mut d, id) = sent();
    assert!(reports(&d.handle(5.1, Event::Tick)).is_empty());
    let cmds = d.handle(5.3, Event::Tick);
    let r = the_report(&cmds);
    assert_eq!((r.id, r.outcome), (id, Outcome::ServerVanished));
    assert!(r.reason.contains("no status for 5.1 s"), "{}", r.reason);
    assert!(warnings(&cmds).iter().any(|w| w.contains("vanished")));
    assert!(d.server_down(5.3).is_some());
}

#[test]
fn a_server_that_nothing_subscribes_for_any_more_has_vanished() {
    let (mut d, id) = sent();
    let r = the_report(&d.handle(1.0, Event::GoalListeners(0)));
    assert_eq!((r.id, r.outcome), (id, Outcome::ServerVanished));
    assert!(r.reason.contains("subscribes"));
}

#[test]
fn a_lost_result_is_taken_from_the_status_list() {
    let (mut d, id) = sent();
    assert!(reports(&d.handle(1.0, Event::Status(vec![st(&id, 3, "reached")]))).is_empty());
    assert!(reports(&d.handle(2.9, Event::Status(vec![st(&id, 3, "reached")]))).is_empty());
    let r = the_report(&d.handle(3.1, Event::Status(vec![st(&id, 3, "reached")])));
    assert_eq!(r.outcome, Outcome::Arrived);
    assert!(r.reason.contains("status list"));
    // An aborted goal whose result is lost is not arrived.
    let (mut d, id) = sent();
    d.handle(1.0, Event::Status(vec![st(&id, 4, "blocked")]));
    let r = the_report(&d.handle(3.5, Event::Tick));
    assert_eq!(r.outcome, Outcome::NotArrived);
    assert!(r.reason.contains("blocked"));
}

#[test]
fn a_result_just_after_the_status_shows_the_end_is_reported_once() {
    let (mut d, id) = sent();
    d.handle(1.0, Event::Status(vec![st(&id, 3, "reached")]));
    let r = the_report(&d.handle(1.2, Event::Result(st(&id, 3, "reached"))));
    assert_eq!(r.outcome, Outcome::Arrived);
    assert!(!r.reason.contains("status list"));
    assert!(reports(&d.handle(10.0, Event::Status(vec![]))).is_empty());
}

#[test]
fn stale_statuses_and_results_of_other_goals_change_nothing() {
    let (mut d, id) = sent();
    // The status list also holds other clients' and older goals, ended or not.
    let list = vec![
        st("old-goal", 3, "reached"),
        st("other-client", 4, "aborted"),
        st(&id, 1, ""),
        st("other-active", 1, ""),
    ];
    for i in 0..20 {
        assert!(reports(&d.handle(1.0 + i as f64 * 0.2, Event::Status(list.clone()))).is_empty());
    }
    assert_eq!(d.active().unwrap().state, Some(GoalState::Active));
    let cmds = d.handle(5.0, Event::Result(st("other-client", 3, "")));
    assert!(reports(&cmds).is_empty());
    assert!(matches!(&cmds[..], [Command::Log(Level::Info, l)] if l.contains("other-client")));
    assert_eq!(d.active().unwrap().id, id);
}

#[test]
fn a_goal_the_server_forgets_after_a_quick_restart_is_not_arrived() {
    let (mut d, id) = sent();
    // The server restarts within the status timeout: its new status lists lack the goal.
    let mut t = 0.2;
    while t < 2.1 {
        t += 0.2;
        assert!(
            reports(&d.handle(t, Event::Status(vec![st("new-server-goal", 1, "")]))).is_empty()
        );
    }
    let r = the_report(&d.handle(2.5, Event::Status(vec![])));
    assert_eq!((r.id, r.outcome), (id, Outcome::NotArrived));
    assert!(r.reason.contains("restarted"), "{}", r.reason);
}

#[test]
fn a_goal_that_comes_back_into_the_status_list_is_not_lost() {
    let (mut d, id) = sent();
    d.handle(1.0, Event::Status(vec![]));
    d.handle(2.0, Event::Status(vec![st(&id, 1, "")]));
    assert!(reports(&d.handle(4.5, Event::Status(vec![st(&id, 1, "")]))).is_empty());
}

#[test]
fn a_goal_the_server_never_shows_is_sent_again_once_then_cancelled_and_not_arrived() {
    let mut d = up();
    let (id, _) = d.send(0.0, POSE);
    let mut t = 0.0;
    while t < 4.7 {
        t += 0.2;
        let cmds = d.handle(t, Event::Status(vec![]));
        assert!(
            reports(&cmds).is_empty() && sent_goals(&cmds).is_empty(),
            "t {t}"
        );
    }
    // Not shown within the ack timeout (5 s): the same goal goes out once more, with a warning.
    let cmds = d.handle(5.1, Event::Status(vec![]));
    assert!(reports(&cmds).is_empty());
    assert_eq!(sent_goals(&cmds), vec![id.clone()]);
    assert!(warnings(&cmds)[0].contains("sent again"), "{cmds:?}");
    while t < 9.9 {
        t += 0.2;
        let cmds = d.handle(t, Event::Status(vec![]));
        assert!(
            reports(&cmds).is_empty() && sent_goals(&cmds).is_empty(),
            "t {t}"
        );
    }
    let cmds = d.handle(10.2, Event::Status(vec![]));
    assert_eq!(the_report(&cmds).outcome, Outcome::NotArrived);
    assert_eq!(cancels(&cmds), vec![id]);
    assert!(sent_goals(&cmds).is_empty());
}

#[test]
fn a_goal_shown_after_it_was_sent_again_arrives() {
    let mut d = up();
    let (id, _) = d.send(0.0, POSE);
    d.handle(2.5, Event::Status(vec![]));
    assert_eq!(
        sent_goals(&d.handle(5.1, Event::Status(vec![]))),
        vec![id.clone()]
    );
    d.handle(5.5, Event::Status(vec![st(&id, 1, "")]));
    let cmds = d.handle(6.0, Event::Result(st(&id, 3, "")));
    assert_eq!(the_report(&cmds).outcome, Outcome::Arrived);
}

#[test]
fn after_a_vanished_server_returns_new_goals_go_out_and_old_messages_are_ignored() {
    let (mut d, old) = sent();
    assert_eq!(
        the_report(&d.handle(6.0, Event::Tick)).outcome,
        Outcome::ServerVanished
    );
    // The server is back.
    let cmds = d.handle(8.0, Event::Status(vec![]));
    assert!(matches!(&cmds[..], [Command::Log(Level::Info, l)] if l.contains("up")));
    let (new, cmds) = d.send(8.1, POSE);
    assert_eq!(sent_goals(&cmds), vec![new.clone()]);
    assert!(d
        .handle(8.2, Event::Result(st(&old, 4, "stale")))
        .is_empty());
    d.handle(
        8.3,
        Event::Status(vec![st(&old, 4, "stale"), st(&new, 1, "")]),
    );
    assert_eq!(d.active().unwrap().id, new);
}

#[test]
fn a_pose_that_is_not_finite_is_rejected_without_being_sent() {
    let mut d = up();
    let (id, cmds) = d.send(
        1.0,
        Pose2 {
            x: f64::NAN,
            y: 0.0,
            yaw: 0.0,
        },
    );
    let r = the_report(&cmds);
    assert_eq!((r.id, r.outcome), (id, Outcome::Rejected));
    assert!(sent_goals(&cmds).is_empty());
    assert!(d.active().is_none());
}

#[test]
fn the_server_coming_and_going_is_logged_once_each_way() {
    let mut d = Dispatcher::new("/p", Config::default()).unwrap();
    let mut lines = Vec::new();
    lines.extend(d.handle(0.0, Event::GoalListeners(1)));
    lines.extend(d.handle(0.1, Event::Status(vec![])));
    lines.extend(d.handle(0.3, Event::Status(vec![])));
    lines.extend(d.handle(6.0, Event::Tick));
    lines.extend(d.handle(7.0, Event::Tick));
    let logs: Vec<_> = lines
        .iter()
        .map(|c| match c {
            Command::Log(level, _) => *level,
            other => panic!("unexpected {other:?}"),
        })
        .collect();
    assert_eq!(logs, vec![Level::Info, Level::Warn]);
}

#[test]
fn timeouts_must_be_positive_numbers() {
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let cfg = Config {
            ack_timeout: bad,
            ..Config::default()
        };
        let err = Dispatcher::new("/p", cfg).unwrap_err();
        assert!(err.contains("ack_timeout"), "{err}");
    }
    assert!(Config::default().validate().is_ok());
}

#[test]
fn every_goal_is_reported_exactly_once_in_a_long_mixed_run() {
    let mut d = up();
    let mut ids = Vec::new();
    let mut got: Vec<String> = Vec::new();
    let mut t = 0.0;
    for i in 0..60u32 {
        t += 0.3;
        let mut cmds = Vec::new();
        match i % 6 {
            0 | 3 => {
                let (id, c) = d.send(t, POSE);
                ids.push(id);
                cmds.extend(c);
            }
            1 => cmds.extend(d.cancel(t, ids.last().unwrap())),
            2 => cmds.extend(d.handle(t, Event::Result(st(ids.last().unwrap(), 3, "")))),
            4 => cmds.extend(d.handle(t, Event::Result(st(ids.last().unwrap(), 2, "")))),
            _ => cmds.extend(d.handle(t, Event::Tick)),
        }
        let list = d
            .active()
            .map(|g| vec![st(&g.id, 1, "")])
            .unwrap_or_default();
        cmds.extend(d.handle(t, Event::Status(list)));
        got.extend(reports(&cmds).iter().map(|r| r.id.clone()));
    }
    got.extend(
        reports(&d.handle(t + 400.0, Event::Tick))
            .iter()
            .map(|r| r.id.clone()),
    );
    let mut sorted = got.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(
        sorted.len(),
        got.len(),
        "a goal was reported twice: {got:?}"
    );
    assert_eq!(got.len(), ids.len(), "a goal was never reported");
}
