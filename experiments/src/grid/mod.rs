//! Paper B's single-robot grid search (Figs. 3–4): `cc-vs-baseline` and `cc-vs-heuristic`, and what they
//! and `bench vsearch` share: the family's flags ([`GridArgs`]: trials, seed, sensor, training), training the
//! baseline policy of an open map, and the trial seeds.

pub mod cc_vs_baseline;
pub mod cc_vs_heuristic;

use std::path::Path;
use std::time::Instant;
use vsearch::{ObservationModel, SearchGrid, TabularPolicy, TrainConfig};

/// The flags every grid experiment has.
#[derive(clap::Args, Clone, Debug)]
pub struct GridArgs {
    /// Trials per policy or method (each trial gives one point per budget).
    #[arg(long, default_value_t = 1000)]
    pub trials: usize,
    /// Seed of training and trials.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub sensor: SensorArgs,
    #[command(flatten)]
    pub train: TrainArgs,
}

/// The Eq. 3 constants, as command-line flags.
#[derive(clap::Args, Clone, Debug)]
pub struct SensorArgs {
    /// Detection rate at distance zero (η).
    #[arg(long, default_value_t = 0.9)]
    pub eta: f64,
    /// Spread of detection with distance (σ, cells).
    #[arg(long, default_value_t = 1.0)]
    pub sigma: f64,
    /// Sensor range (cells).
    #[arg(long, default_value_t = 2.0)]
    pub range: f64,
    /// P(present) through an obstacle (β_block).
    #[arg(long, default_value_t = 0.05)]
    pub beta_block: f64,
    /// False-positive rate outside the view.
    #[arg(long, default_value_t = 0.01)]
    pub false_positive: f64,
}

impl SensorArgs {
    /// The observation model these flags describe, checked.
    pub fn model(&self) -> Result<ObservationModel, String> {
        self.model_over(ObservationModel::default())
    }

    /// `base` with these flags' constants (the rest, e.g. the field of view, from `base`), checked.
    pub fn model_over(&self, base: ObservationModel) -> Result<ObservationModel, String> {
        let m = ObservationModel {
            eta: self.eta,
            sigma: self.sigma,
            range: self.range,
            beta_block: self.beta_block,
            false_positive: self.false_positive,
            ..base
        };
        m.validate().map_err(|e| e.to_string())?;
        Ok(m)
    }
}

/// How the baseline policies are trained (policy gradient), as flags.
#[derive(clap::Args, Clone, Debug)]
pub struct TrainArgs {
    /// Gradient steps of the baseline policy.
    #[arg(long, default_value_t = TrainConfig::default().iterations)]
    pub iterations: usize,
    /// Simulated episodes per gradient step.
    #[arg(long, default_value_t = TrainConfig::default().episodes_per_iteration)]
    pub episodes: usize,
    /// Adam step size.
    #[arg(long, default_value_t = TrainConfig::default().learning_rate)]
    pub learning_rate: f64,
    /// Credit discount λ of the policy gradient (1 = full return-to-go).
    #[arg(long, default_value_t = TrainConfig::default().credit_discount)]
    pub credit_discount: f64,
}

impl TrainArgs {
    /// The training configuration for `seed`.
    pub fn config(&self, seed: u64) -> TrainConfig {
        TrainConfig {
            horizon: 0,
            iterations: self.iterations,
            episodes_per_iteration: self.episodes,
            learning_rate: self.learning_rate,
            credit_discount: self.credit_discount,
            seed,
        }
    }
}

/// Trains the baseline policy of an open `side`×`side` map, saves it as JSON in `out`, and returns it with
/// the seconds training took.
pub fn train_open_baseline(
    side: usize,
    model: &ObservationModel,
    config: &TrainConfig,
    out: &Path,
) -> Result<(TabularPolicy, f64), String> {
    let grid = SearchGrid::open(side, side).map_err(|e| e.to_string())?;
    eprintln!(
        "training the {side}x{side} baseline policy ({} gradient steps x {} episodes)…",
        config.iterations, config.episodes_per_iteration
    );
    let start = Instant::now();
    let (policy, report) =
        vsearch::train_baseline(&grid, model, config).map_err(|e| e.to_string())?;
    let secs = start.elapsed().as_secs_f64();
    let first = report.mean_return.first().copied().unwrap_or(0.0);
    let last = report.mean_return.last().copied().unwrap_or(0.0);
    eprintln!(
        "  {secs:.1} s; mean entropy reduction over {} steps: {first:.3} -> {last:.3} nats",
        report.horizon
    );
    let path = out.join(format!("baseline-{side}x{side}.json"));
    policy.save(&path).map_err(|e| e.to_string())?;
    Ok((policy, secs))
}

/// The seed of trial `trial` of stream `stream` (one stream per policy), mixed from the experiment's seed with
/// SplitMix64 so that streams never overlap in practice.
pub fn trial_seed(seed: u64, stream: u64, trial: u64) -> u64 {
    let mut z = seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(stream.wrapping_mul(0xD1B5_4A32_D192_ED03))
        .wrapping_add(trial.wrapping_mul(0x94D0_49BB_1331_11EB))
        .wrapping_add(0x2545_F491_4F6C_DD1D);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
