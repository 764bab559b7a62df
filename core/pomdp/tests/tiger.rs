//! Tiger: exact value and α-vectors; simulated returns agree with the bounds.

mod common;
use pomdp::{generators, solve, Belief, SolverOptions};
use std::time::Duration;

fn solve_tiger() -> pomdp::Solution {
    let m = generators::tiger();
    let opts = SolverOptions {
        timeout: Duration::from_secs(20),
        target_gap: 1e-5,
        ..Default::default()
    };
    solve(&m, &opts, &mut |_| {})
}

#[test]
fn tiger_value_and_alpha_vectors() {
    let sol = solve_tiger();
    let v = sol.policy.value(&Belief::uniform(2));
    assert!((v - 19.3711).abs() < 1e-3, "V*(uniform) = {v}");
    assert!(sol.progress.upper - sol.progress.lower <= 1e-5);
    // The optimal vectors of the README: (action, values).
    let expected = [
        (0, [19.3711, 19.3711]),
        (0, [3.0145, 24.6954]),
        (0, [24.6954, 3.0145]),
        (1, [-81.5975, 28.4025]),
        (2, [28.4025, -81.5975]),
    ];
    for (a, vals) in expected {
        let found = sol.policy.vectors.iter().any(|v| {
            v.action == a
                && (v.values[0] - vals[0]).abs() < 2e-3
                && (v.values[1] - vals[1]).abs() < 2e-3
        });
        assert!(
            found,
            "missing vector {a} {vals:?} in {:?}",
            sol.policy.vectors
        );
    }
}

#[test]
fn tiger_simulated_return_agrees_with_bounds() {
    let sol = solve_tiger();
    let m = generators::tiger();
    let ev = pomdp::simulate::evaluate(&m, &sol.policy, 4000, 100, 7);
    assert!(
        (ev.mean - sol.progress.lower).abs() < 3.0 * ev.ci95 + 0.1,
        "simulated {} ± {} vs LB {}",
        ev.mean,
        ev.ci95,
        sol.progress.lower
    );
    // Deterministic under the seed, independent of threads.
    let again = pomdp::simulate::evaluate(&m, &sol.policy, 4000, 100, 7);
    assert_eq!(ev, again);
}

#[test]
fn tiger_file_from_data_dir() {
    let Some(d) = common::data_dir("tiger_file_from_data_dir") else {
        return;
    };
    let m = pomdp::cassandra::read(&d.join("Tiger.pomdp")).unwrap();
    let g = generators::tiger();
    for a in 0..3 {
        assert_eq!(m.reward(a), g.reward(a));
    }
    let x = pomdp::pomdpx::read(&d.join("Tiger.pomdpx")).unwrap();
    for a in 0..3 {
        assert_eq!(x.reward(a), g.reward(a));
        for s in 0..2 {
            for s2 in 0..2 {
                assert!((x.transition_prob(s, a, s2) - g.transition_prob(s, a, s2)).abs() < 1e-12);
                assert!(
                    (x.observation_prob(a, s, s2) - g.observation_prob(a, s, s2)).abs() < 1e-12
                );
            }
        }
    }
}
