//! Acting by one-step lookahead on the solver's α-vectors earns at least their lower bound.

use pomdp::{generators, solve, SolverOptions};
use std::time::Duration;

#[test]
fn rocksample_policy_earns_its_lower_bound() {
    let m = generators::rock_sample_random(4, 4, 1);
    let opts = SolverOptions {
        timeout: Duration::from_secs(3),
        ..Default::default()
    };
    let sol = solve(&m, &opts, &mut |_| {});
    let p = &sol.progress;
    assert!(p.lower <= p.upper + 1e-9 && p.lower > 0.0, "{p:?}");
    let ev = pomdp::simulate::evaluate(&m, &pomdp::simulate::Lookahead(&sol.policy), 3000, 120, 5);
    assert!(
        ev.mean >= p.lower - 3.0 * ev.ci95 - 1e-3,
        "simulated {ev:?} below LB {}",
        p.lower
    );
    assert!(
        ev.mean <= p.upper + 3.0 * ev.ci95 + 1e-3,
        "simulated {ev:?} above UB {}",
        p.upper
    );
}
