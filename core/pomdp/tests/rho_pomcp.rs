//! ρPOMDP (negative-entropy reward via tangent α-vectors) and POMCP.

use pomdp::pomcp::{Generative, Pomcp, PomcpOptions};
use pomdp::BeliefReward;
use pomdp::{generators, solve, Belief, Pomdp, PomdpSpec, SolverOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Duration;

/// Visual search on 4 cells: the target stays put; `look(i)` reports present with 0.8 if the target is in
/// cell i and 0.1 otherwise; `wait` observes nothing useful. No state reward: only ρ = negative entropy.
fn search(weight: f64) -> Pomdp {
    let n = 4;
    let mut spec = PomdpSpec {
        states: (0..n).map(|i| format!("cell{i}")).collect(),
        actions: (0..n)
            .map(|i| format!("look{i}"))
            .chain(["wait".to_string()])
            .collect(),
        observations: vec!["present".into(), "absent".into()],
        discount: 0.9,
        ..Default::default()
    };
    for a in 0..=n {
        spec.transitions
            .push((0..n).map(|s| vec![(s, 1.0)]).collect());
        spec.observation_probs.push(
            (0..n)
                .map(|s| {
                    let p = if a == n {
                        0.5
                    } else if s == a {
                        0.8
                    } else {
                        0.1
                    };
                    vec![(0, p), (1, 1.0 - p)]
                })
                .collect(),
        );
        spec.rewards.push(vec![0.0; n]);
    }
    Pomdp::new(spec)
        .unwrap()
        .with_belief_reward(BeliefReward::NegativeEntropy { weight })
        .unwrap()
}

#[test]
fn tangents_lower_bound_negative_entropy() {
    let rho = BeliefReward::NegativeEntropy { weight: 0.5 };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut t = vec![0.0; 5];
    for _ in 0..200 {
        let b = Belief::from_dense(&(0..5).map(|_| rng.gen::<f64>().powi(3)).collect::<Vec<_>>())
            .unwrap();
        let c = Belief::from_dense(&(0..5).map(|_| rng.gen::<f64>()).collect::<Vec<_>>()).unwrap();
        rho.tangent(&b, &mut t);
        assert!(c.dot(&t) <= rho.value(&c) + 1e-12);
        assert!((b.dot(&t) - rho.value(&b)).abs() < 1e-6);
    }
    assert!(rho.validate().is_ok());
    assert!(BeliefReward::NegativeEntropy { weight: -1.0 }
        .validate()
        .is_err());
}

#[test]
fn entropy_reward_prefers_informative_actions() {
    let w = (1.0 - 0.9) / 0.9;
    let m = search(w);
    let opts = SolverOptions {
        timeout: Duration::from_secs(1),
        target_gap: 1e-3,
        ..Default::default()
    };
    let sol = solve(&m, &opts, &mut |_| {});
    let p = &sol.progress;
    assert!(p.lower <= p.upper + 1e-9, "{p:?}");
    // Waiting forever earns ρ(b0) every step: ln(1/4)·w / (1 − γ). Looking must do better.
    let wait_value = -w * (4f64).ln() / (1.0 - 0.9);
    assert!(p.lower > wait_value + 0.1, "{p:?} vs waiting {wait_value}");
    assert!(
        sol.policy.action(m.initial()).unwrap() < 4,
        "should look, not wait"
    );
    // Simulated returns (ρ of the belief at each step) agree with the bounds.
    let ev = pomdp::simulate::evaluate(&m, &sol.policy, 2000, 80, 11);
    assert!(
        ev.mean >= p.lower - 3.0 * ev.ci95 - 0.05 && ev.mean <= p.upper + 3.0 * ev.ci95 + 0.05,
        "{ev:?} vs {p:?}"
    );
}

/// Tiger with a domain rollout policy (listen), the usual way POMCP is given knowledge.
struct ListeningTiger(Pomdp);

impl Generative for ListeningTiger {
    type State = usize;
    fn n_actions(&self) -> usize {
        self.0.n_actions()
    }
    fn discount(&self) -> f64 {
        self.0.discount()
    }
    fn sample_initial(&self, rng: &mut ChaCha8Rng) -> usize {
        self.0.initial().sample(rng)
    }
    fn step(&self, s: &usize, a: usize, rng: &mut ChaCha8Rng) -> (usize, usize, f64) {
        self.0.step(*s, a, rng)
    }
    fn rollout_action(&self, _s: &usize, _rng: &mut ChaCha8Rng) -> usize {
        0
    }
}

#[test]
fn pomcp_plays_tiger_well() {
    let model = ListeningTiger(generators::tiger());
    let m = &model.0;
    let mut total = 0.0;
    let episodes = 20;
    for e in 0..episodes {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(100 + e);
        let mut planner = Pomcp::new(
            &model,
            PomcpOptions {
                simulations: 1000,
                exploration: 100.0,
                max_depth: 40,
                seed: e,
            },
        );
        let mut s = m.initial().sample(&mut rng);
        let mut disc = 1.0;
        for _ in 0..20 {
            let a = planner.search();
            let (s2, o, r) = m.step(s, a, &mut rng);
            total += disc * r;
            disc *= m.discount();
            s = s2;
            planner.update(a, o).unwrap();
        }
    }
    let mean = total / episodes as f64;
    // Listening forever gives about −12.8 over 20 steps; the optimal policy about +10.
    assert!(mean > 0.0, "POMCP mean return {mean}");
}
