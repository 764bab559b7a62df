//! The run is an episode that ends with doNothing, whose commits are the answer, rewarded once. Under the
//! old formulation (commits rewarded at every step, doNothing a zero-cost self-loop) the answer was worth
//! r_c/(1 − γ) = 20 r_c, and the robot of Exp. A seed 0, run 2, sure of the cereal (1.000) and of the coke
//! (0.975) after viewing both sides of Table 1, still walked to Table 2 to raise the coke to 0.987.

use pomdp::{solve, Belief, SolverOptions};
use roomsearch::model::{RoomAction, RoomState};
use roomsearch::{PlannerConfig, RoomPomdp};
use semanticmap::RoomModel;

mod common;

fn kitchen() -> (RoomModel, RoomPomdp, PlannerConfig) {
    let (_kb, room, prior) = common::kitchen();
    let cfg = PlannerConfig::default();
    let rp = RoomPomdp::build(&room, &cfg, &prior).unwrap();
    (room, rp, cfg)
}

fn solve_at(rp: &RoomPomdp, cfg: &PlannerConfig, b: &Belief) -> (usize, f64, f64) {
    let opts = SolverOptions {
        max_trials: Some(cfg.max_trials),
        target_gap: cfg.target_gap,
        ..Default::default()
    };
    let sol = solve(&rp.with_belief(b).unwrap().model, &opts, &mut |_| {});
    (
        sol.policy.action(b).unwrap(),
        sol.progress.lower,
        sol.progress.upper,
    )
}

#[test]
fn a_sure_robot_stops_and_the_answer_is_rewarded_once() {
    let (room, rp, cfg) = kitchen();
    let wp = |n: &str| room.waypoints.iter().position(|w| w.name == n).unwrap();
    let obj = |n: &str| room.objects.iter().position(|o| o.name == n).unwrap();
    let (cereal, coke) = (obj("cereal"), obj("coke"));
    // After viewing Table 1 from both sides: cereal surely on Table 1, coke there with 0.975.
    let (south, north) = (wp("table_1_south"), wp("table_1_north"));
    let viewed =
        (1u32 << rp.viewpoint_index(south).unwrap()) | (1 << rp.viewpoint_index(north).unwrap());
    let coke_belief = [0.975, 0.0125, 0.0125];
    let mut dense = vec![0.0; rp.model.n_states()];
    for (l, &p) in coke_belief.iter().enumerate() {
        let mut locations = vec![0; 2];
        locations[cereal] = 0;
        locations[coke] = l;
        let s = rp.encode(&RoomState {
            waypoint: north,
            viewed,
            fresh: false,
            locations,
        });
        dense[s] = p;
    }
    let sure = Belief::from_dense(&dense).unwrap();
    let (a, lower, upper) = solve_at(&rp, &cfg, &sure);
    assert_eq!(
        rp.action(a),
        RoomAction::DoNothing,
        "{}",
        rp.model.action_names()[a]
    );
    // The best the run can still earn is the answer, once: at most r_c per object (not r_c/(1 − γ)).
    let answer = cfg.commit_reward * (1.0 + (0.975 - (1.0 - 0.975) * 9.0));
    assert!(
        (lower - answer).abs() < 1e-9 && upper <= 2.0 * cfg.commit_reward + 1e-9,
        "bounds [{lower}, {upper}], answer {answer}"
    );
    // From the uniform prior, at the entrance, the robot searches.
    let (a, lower, _) = solve_at(&rp, &cfg, rp.model.initial());
    assert!(
        matches!(rp.action(a), RoomAction::Move(_)),
        "{}",
        rp.model.action_names()[a]
    );
    assert!(lower > 0.0 && lower < 2.0 * cfg.commit_reward, "{lower}");
}
