//! The baseline policy of a small map: REINFORCE policy gradient on expected entropy reduction.

use crate::belief::{entropy_of as entropy, Belief};
use crate::error::{check, Error};
use crate::grid::SearchGrid;
use crate::policy::TabularPolicy;
use crate::sensing::{Observation, ObservationModel, View};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// How the baseline policy is trained.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrainConfig {
    /// Policy invocations per episode; 0 means one per free cell (the horizon of Fig. 3).
    pub horizon: usize,
    /// Gradient steps.
    pub iterations: usize,
    /// Simulated episodes per gradient step.
    pub episodes_per_iteration: usize,
    /// Adam step size on the logits θ (W\[s\] = softmax(θ\[s\])).
    pub learning_rate: f64,
    /// Credit discount λ ∈ (0, 1]: an action is credited with Σ_k λ^k r_{t+k} (λ = 1: the full
    /// return-to-go). λ < 1 trades a little bias for much less gradient variance.
    pub credit_discount: f64,
    /// Seed of the episodes (targets, actions, observations).
    pub seed: u64,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            horizon: 0,
            iterations: 300,
            episodes_per_iteration: 48,
            learning_rate: 0.1,
            credit_discount: 0.5,
            seed: 1,
        }
    }
}

/// What training did.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrainReport {
    /// Mean entropy reduction over the horizon (nats) of the episodes of each gradient step.
    pub mean_return: Vec<f64>,
    /// The horizon used.
    pub horizon: usize,
}

/// One step of an episode: the belief before it, the action, and p(a | B).
struct Step {
    belief: Vec<f64>,
    action: usize,
    p_action: f64,
}

/// Trains the stochastic baseline policy W\[s\]\[a\] = softmax_a(θ\[s\]\[a\]) of `grid` by REINFORCE: episodes start
/// from the uniform belief with the target in a uniformly drawn free cell; the policy acts by
/// p(a | B) = Σ_s B(s) W\[s\]\[a\]; the reward is the entropy reduction of each belief update (Eq. 4), so an
/// episode's return is H(B_0) − H(B_T); the per-time-step batch mean of the returns-to-go is the baseline.
/// Episodes run in parallel; each draws from its own ChaCha8 stream derived from `config.seed`, and gradients
/// are summed in episode order, so the result depends on the seed only.
pub fn train_baseline(
    grid: &SearchGrid,
    model: &ObservationModel,
    config: &TrainConfig,
) -> Result<(TabularPolicy, TrainReport), Error> {
    model.validate()?;
    check(config.iterations > 0, "iterations", || {
        "must be at least 1".into()
    })?;
    check(
        config.episodes_per_iteration > 1,
        "episodes_per_iteration",
        || "must be at least 2 (the baseline is a batch mean)".into(),
    )?;
    check(
        config.learning_rate.is_finite() && config.learning_rate > 0.0,
        "learning_rate",
        || format!("must be positive, got {}", config.learning_rate),
    )?;
    check(
        config.credit_discount > 0.0 && config.credit_discount <= 1.0,
        "credit_discount",
        || format!("must be in (0, 1], got {}", config.credit_discount),
    )?;
    let n = grid.len();
    let horizon = if config.horizon == 0 {
        grid.free_count()
    } else {
        config.horizon
    };
    let free: Vec<usize> = grid.free_cells().collect();
    // P(present | target in s, analysing a), dense: present[a * n + s].
    let mut present = vec![0.0; n * n];
    for &a in &free {
        for &s in &free {
            present[a * n + s] = model.p_present(grid, View::at(a), s);
        }
    }
    let mut theta = vec![0.0; n * n];
    let (mut m1, mut m2) = (vec![0.0; n * n], vec![0.0; n * n]);
    let (beta1, beta2, eps) = (0.9, 0.999, 1e-8);
    let mut master = ChaCha8Rng::seed_from_u64(config.seed);
    let mut report = TrainReport {
        mean_return: Vec::with_capacity(config.iterations),
        horizon,
    };
    for it in 0..config.iterations {
        let w = softmax_rows(&theta, grid);
        let seeds: Vec<u64> = (0..config.episodes_per_iteration)
            .map(|_| master.gen())
            .collect();
        let episodes: Vec<(Vec<Step>, Vec<f64>)> = seeds
            .par_iter()
            .map(|&seed| run_episode(grid, &free, &present, &w, horizon, seed))
            .collect();
        // Returns-to-go and their per-step batch mean.
        let returns: Vec<Vec<f64>> = episodes
            .iter()
            .map(|(_, rewards)| {
                let mut g = vec![0.0; rewards.len()];
                let mut acc = 0.0;
                for t in (0..rewards.len()).rev() {
                    acc = rewards[t] + config.credit_discount * acc;
                    g[t] = acc;
                }
                g
            })
            .collect();
        let batch = episodes.len() as f64;
        let mean_g: Vec<f64> = (0..horizon)
            .map(|t| returns.iter().map(|g| g[t]).sum::<f64>() / batch)
            .collect();
        report.mean_return.push(
            episodes
                .iter()
                .map(|(_, r)| r.iter().sum::<f64>())
                .sum::<f64>()
                / batch,
        );
        let grads: Vec<Vec<f64>> = episodes
            .par_iter()
            .zip(&returns)
            .map(|((steps, _), g)| {
                let mut grad = vec![0.0; n * n];
                for (t, step) in steps.iter().enumerate() {
                    let adv = g[t] - mean_g[t];
                    accumulate_log_grad(&mut grad, &w, step, adv, n);
                }
                grad
            })
            .collect();
        let mut grad = vec![0.0; n * n];
        for g in &grads {
            for (a, b) in grad.iter_mut().zip(g) {
                *a += b / batch;
            }
        }
        // Adam ascent.
        let t = (it + 1) as i32;
        let (c1, c2) = (1.0 - f64::powi(beta1, t), 1.0 - f64::powi(beta2, t));
        for k in 0..n * n {
            m1[k] = beta1 * m1[k] + (1.0 - beta1) * grad[k];
            m2[k] = beta2 * m2[k] + (1.0 - beta2) * grad[k] * grad[k];
            theta[k] += config.learning_rate * (m1[k] / c1) / ((m2[k] / c2).sqrt() + eps);
        }
    }
    let policy = TabularPolicy::new(grid, softmax_rows(&theta, grid))?;
    Ok((policy, report))
}

/// W\[s\] = softmax over the free actions of θ\[s\]; obstacle rows and columns are zero.
fn softmax_rows(theta: &[f64], grid: &SearchGrid) -> Vec<f64> {
    let n = grid.len();
    let mut w = vec![0.0; n * n];
    for s in grid.free_cells() {
        let row = &theta[s * n..(s + 1) * n];
        let max = grid
            .free_cells()
            .map(|a| row[a])
            .fold(f64::NEG_INFINITY, f64::max);
        let mut sum = 0.0;
        for a in grid.free_cells() {
            let e = (row[a] - max).exp();
            w[s * n + a] = e;
            sum += e;
        }
        for a in grid.free_cells() {
            w[s * n + a] /= sum;
        }
    }
    w
}

/// Simulates one episode with policy `w`; returns its steps and per-step entropy reductions.
fn run_episode(
    grid: &SearchGrid,
    free: &[usize],
    present: &[f64],
    w: &[f64],
    horizon: usize,
    seed: u64,
) -> (Vec<Step>, Vec<f64>) {
    let n = grid.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let target = free[rng.gen_range(0..free.len())];
    let mut b = Belief::uniform(grid).probs().to_vec();
    let mut h = entropy(&b);
    let mut p = vec![0.0; n];
    let mut steps = Vec::with_capacity(horizon);
    let mut rewards = Vec::with_capacity(horizon);
    for _ in 0..horizon {
        p.iter_mut().for_each(|v| *v = 0.0);
        for (s, &bs) in b.iter().enumerate() {
            if bs > 0.0 {
                for (pa, ws) in p.iter_mut().zip(&w[s * n..(s + 1) * n]) {
                    *pa += bs * ws;
                }
            }
        }
        let total: f64 = p.iter().sum();
        let mut u = rng.gen::<f64>() * total;
        let mut action = free[free.len() - 1];
        for &a in free {
            if u < p[a] {
                action = a;
                break;
            }
            u -= p[a];
        }
        let obs = if rng.gen::<f64>() < present[action * n + target] {
            Observation::Present
        } else {
            Observation::Absent
        };
        steps.push(Step {
            belief: b.clone(),
            action,
            p_action: p[action] / total,
        });
        let mut z = 0.0;
        for &s in free {
            let pr = present[action * n + s];
            b[s] *= match obs {
                Observation::Present => pr,
                Observation::Absent => 1.0 - pr,
            };
            z += b[s];
        }
        b.iter_mut().for_each(|v| *v /= z);
        let h_next = entropy(&b);
        rewards.push(h - h_next);
        h = h_next;
    }
    (steps, rewards)
}

/// grad += adv · ∂ log p(a | B) / ∂θ, where ∂p(a | B)/∂θ\[s\]\[a'\] = B(s) · W\[s\]\[a\] · (\[a' = a\] − W\[s\]\[a'\]).
fn accumulate_log_grad(grad: &mut [f64], w: &[f64], step: &Step, adv: f64, n: usize) {
    if adv == 0.0 {
        return;
    }
    let a = step.action;
    for (s, &bs) in step.belief.iter().enumerate() {
        if bs == 0.0 {
            continue;
        }
        let row = &w[s * n..(s + 1) * n];
        let c = adv * bs * row[a] / step.p_action;
        let g = &mut grad[s * n..(s + 1) * n];
        for (gk, wk) in g.iter_mut().zip(row) {
            *gk -= c * wk;
        }
        g[a] += c;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn training_improves_entropy_reduction_and_is_deterministic() {
        let g = SearchGrid::open(4, 4).unwrap();
        let m = ObservationModel::default();
        let cfg = TrainConfig {
            iterations: 60,
            episodes_per_iteration: 16,
            horizon: 8,
            ..Default::default()
        };
        let (p1, r1) = train_baseline(&g, &m, &cfg).unwrap();
        let (p2, _) = train_baseline(&g, &m, &cfg).unwrap();
        assert_eq!(p1, p2);
        let first: f64 = r1.mean_return[..10].iter().sum::<f64>() / 10.0;
        let last: f64 = r1.mean_return[50..].iter().sum::<f64>() / 10.0;
        assert!(last > first, "{first} -> {last}");
        let bad = TrainConfig {
            episodes_per_iteration: 1,
            ..cfg
        };
        assert!(train_baseline(&g, &m, &bad).is_err());
    }
}
