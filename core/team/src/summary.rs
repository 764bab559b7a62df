//! Many trials in parallel and their totals ([`Summary`]).

use crate::error::Error;
use crate::scenario::{Scenario, World};
use crate::sim::{derive_seed, run_trial, TeamConfig, TrialOutcome};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Totals over many trials.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Trials run.
    pub trials: usize,
    /// Fraction of targets localised at each checkpoint.
    pub accuracy: Vec<f64>,
    /// Standard error of each `accuracy` (over trials, each trial's fraction of targets localised).
    pub accuracy_se: Vec<f64>,
    /// Per robot, per cell: how many ticks the robot ended in that cell, over all trials.
    pub visits: Vec<Vec<u64>>,
    /// Over all trials' ticks, the fraction at whose end every robot (R ≥ 2) pursued the same undiscovered
    /// target (Fig. 6's "both robots chase the same target", over whole trials).
    pub same_target: f64,
    /// Fraction of trials in which every robot pursued the same undiscovered target in more than half of
    /// the trial's ticks.
    pub same_target_trials: f64,
    /// Per trial (in trial order), the fraction of targets localised at each checkpoint: trial t of two
    /// methods run with the same seed has the same scenario, so these pair up for paired tests.
    pub localised: Vec<Vec<f64>>,
    /// Calls of the convolutional policy over all trials and robots.
    pub policy_calls: usize,
    /// Fraction of trials in which every target was discovered.
    pub completed: f64,
    /// Fraction of targets first discovered at a wrong cell (belief over the threshold where the target is
    /// not): how often the team's merged evidence is overconfident.
    pub wrong: f64,
}

/// Runs `trials` trials in parallel, trial t from seed `derive_seed(seed, t)`: random scenarios, or `fixed`
/// robots and targets for every trial. Calls `progress` after each trial. Same seed, same summary.
pub fn run_trials(
    world: &World,
    config: &TeamConfig,
    fixed: Option<(&[usize], &[usize])>,
    trials: usize,
    seed: u64,
    progress: impl Fn() + Sync,
) -> Result<Summary, Error> {
    config.validate()?;
    let outcomes: Vec<TrialOutcome> = (0..trials as u64)
        .into_par_iter()
        .map(|t| {
            let trial_seed = derive_seed(seed, t);
            let mut rng = ChaCha8Rng::seed_from_u64(trial_seed);
            let scenario = match fixed {
                Some((r, k)) => Scenario::fixed(world, config, r.to_vec(), k.to_vec(), &mut rng)?,
                None => Scenario::random(world, config, &mut rng)?,
            };
            let out = run_trial(world, config, &scenario, trial_seed);
            progress();
            out
        })
        .collect::<Result<_, _>>()?;
    let n = outcomes.len().max(1) as f64;
    let mut accuracy = vec![0.0; config.checkpoints.len()];
    let mut square = vec![0.0; config.checkpoints.len()];
    let mut visits = vec![vec![0u64; world.grid.len()]; config.robots];
    let (mut completed, mut wrong) = (0usize, 0usize);
    let (mut same_ticks, mut ticks, mut same_trials) = (0usize, 0usize, 0usize);
    for o in &outcomes {
        wrong += o
            .discovered_at
            .iter()
            .zip(&o.targets)
            .filter(|(d, t)| d.is_some_and(|d| d != **t))
            .count();
        for ((a, q), &l) in accuracy.iter_mut().zip(&mut square).zip(&o.localised) {
            let f = l as f64 / config.targets as f64;
            *a += f / n;
            *q += f * f / n;
        }
        for (v, path) in visits.iter_mut().zip(&o.paths) {
            for &c in path {
                v[c] += 1;
            }
        }
        same_ticks += o.same_target_ticks;
        ticks += o.ticks;
        same_trials += (2 * o.same_target_ticks > o.ticks) as usize;
        completed += o.discovered_at.iter().all(|d| d.is_some()) as usize;
    }
    let accuracy_se = accuracy
        .iter()
        .zip(&square)
        .map(|(a, q)| ((q - a * a).max(0.0) / (n - 1.0).max(1.0)).sqrt())
        .collect();
    Ok(Summary {
        trials: outcomes.len(),
        accuracy,
        accuracy_se,
        visits,
        same_target: same_ticks as f64 / ticks.max(1) as f64,
        same_target_trials: same_trials as f64 / n,
        localised: outcomes
            .iter()
            .map(|o| {
                o.localised
                    .iter()
                    .map(|&l| l as f64 / config.targets as f64)
                    .collect()
            })
            .collect(),
        policy_calls: outcomes.iter().flat_map(|o| &o.policy_calls).sum(),
        completed: completed as f64 / n,
        wrong: wrong as f64 / (config.targets as f64 * n),
    })
}
