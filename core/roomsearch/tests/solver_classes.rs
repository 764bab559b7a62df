//! The kitchen's POMDP-IR with its states grouped by everything the robot knows (waypoint, views taken,
//! fresh bit): the grouping under which the pomdp solver's backup once found no α-vector for a pruned group
//! and used a stale index (a panic in `compute_backup`; `best_alpha` now falls back to all vectors). This
//! solve exercises that grouping; it did not reproduce the panic with the old code at this work limit.

use pomdp::{solve, SolverOptions};
use roomsearch::{PlannerConfig, RoomPomdp};

mod common;

#[test]
fn kitchen_solves_with_states_grouped_by_all_the_robot_knows() {
    let (_kb, room, prior) = common::kitchen();
    let rp = RoomPomdp::build(&room, &PlannerConfig::default(), &prior).unwrap();
    let mut known = std::collections::HashMap::new();
    let classes: Vec<u32> = (0..rp.model.n_states())
        .map(|s| {
            let st = rp.decode(s);
            let n = known.len() as u32;
            *known.entry((st.waypoint, st.viewed, st.fresh)).or_insert(n)
        })
        .collect();
    let model = rp.model.clone().with_observed_classes(classes).unwrap();
    let opts = SolverOptions {
        max_trials: Some(400),
        ..Default::default()
    };
    let p = solve(&model, &opts, &mut |_| {}).progress;
    assert!(p.lower.is_finite() && p.lower <= p.upper + 1e-9, "{p:?}");
}
