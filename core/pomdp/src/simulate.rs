//! Policy evaluation by simulation: seeded, parallel over episodes, mean discounted return ± 95% CI.

use crate::{Belief, Pomdp};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Anything that picks a domain action from a belief.
pub trait BeliefPolicy: Sync {
    /// The action to take at belief `b`.
    fn act(&self, model: &Pomdp, b: &Belief) -> usize;
}

impl BeliefPolicy for crate::policy::AlphaPolicy {
    fn act(&self, _model: &Pomdp, b: &Belief) -> usize {
        self.action(b).unwrap_or(0)
    }
}

/// Summary of simulated episodes.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Number of episodes.
    pub runs: usize,
    /// Mean discounted return.
    pub mean: f64,
    /// Half-width of the 95% confidence interval of the mean (1.96 · standard error).
    pub ci95: f64,
}

/// Runs one episode of at most `steps` steps from a state drawn from b0; returns the discounted return.
/// Rewards include the greedy information rewards and the belief-dependent reward when the model has them.
pub fn episode(model: &Pomdp, policy: &dyn BeliefPolicy, steps: usize, seed: u64) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut b = model.initial().clone();
    let mut s = b.sample(&mut rng);
    let (mut total, mut disc) = (0.0, 1.0);
    let extras = !model.info_variables().is_empty() || model.belief_reward().is_some();
    for _ in 0..steps {
        let a = policy.act(model, &b);
        let (s2, o, r) = model.step(s, a, &mut rng);
        let mut r = r;
        if extras {
            r += model.belief_reward_value(&b, a) - b.dot(model.reward(a));
        }
        total += disc * r;
        if model.is_final(a) {
            break;
        }
        disc *= model.discount();
        s = s2;
        match model.update(&b, a, o) {
            Some((nb, _)) => b = nb,
            None => break,
        }
    }
    total
}

/// Simulates `runs` episodes in parallel; episode i uses seed `seed + i`, so results do not depend on the
/// number of threads.
pub fn evaluate(
    model: &Pomdp,
    policy: &dyn BeliefPolicy,
    runs: usize,
    steps: usize,
    seed: u64,
) -> Evaluation {
    let returns: Vec<f64> = (0..runs as u64)
        .into_par_iter()
        .map(|i| episode(model, policy, steps, seed.wrapping_add(i)))
        .collect();
    summarize(&returns)
}

/// Mean and 95% CI half-width of a sample.
pub fn summarize(x: &[f64]) -> Evaluation {
    let n = x.len();
    if n == 0 {
        return Evaluation {
            runs: 0,
            mean: f64::NAN,
            ci95: f64::NAN,
        };
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let var = if n > 1 {
        x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    Evaluation {
        runs: n,
        mean,
        ci95: 1.96 * (var / n as f64).sqrt(),
    }
}

/// Acts by one-step lookahead on an α-vector lower bound: argmax_a R(b,a) + γ Σ_o P(o|b,a) V_L(b^{a,o}).
/// More robust than taking the action of the maximal vector when the set has been pruned.
pub struct Lookahead<'p>(pub &'p crate::policy::AlphaPolicy);

impl BeliefPolicy for Lookahead<'_> {
    fn act(&self, model: &Pomdp, b: &Belief) -> usize {
        let mut best = (f64::NEG_INFINITY, 0);
        for a in 0..model.n_actions() {
            let mut q = model.belief_reward_value(b, a);
            // Nothing follows a final action.
            for o in 0..if model.is_final(a) {
                0
            } else {
                model.n_observations()
            } {
                if let Some((nb, p)) = model.update(b, a, o) {
                    q += model.discount() * p * self.0.value(&nb);
                }
            }
            if q > best.0 {
                best = (q, a);
            }
        }
        best.1
    }
}
