//! Paper B's multirobot search (Table 1, Figs. 5, 6 and 8): `team-table1`, `team-fig5`, `team-fig6` and
//! `office`, and what they and `bench team` share: the family's flags ([`TeamArgs`]), building the world
//! (trained baseline → kernel → convolutional policy, [`Baseline`]) and running a data point with a progress
//! bar ([`run_point`]).

pub mod fig5;
pub mod fig6;
pub mod office;
pub mod table1;

use crate::grid::{self, TrainArgs};
use crate::output::progress;
use std::path::Path;
use std::time::Instant;
use team::{Method, PriorSpec, SensorWorld, Summary, TargetChoice, TeamConfig, World};
use vsearch::{HotSpotParams, ObservationModel, SearchGrid, TabularPolicy};

/// Flags common to the team experiments.
#[derive(clap::Args, Clone, Debug)]
pub struct TeamArgs {
    /// Trials per data point [default: 1000; team-fig6: 100].
    #[arg(long)]
    pub trials: Option<usize>,
    /// Seed of training and trials.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Communication success rate (fraction of broadcasts received).
    #[arg(long, default_value_t = 0.5)]
    pub csr: f64,
    /// A cell holds a target when its belief exceeds this (see docs/models.md §5).
    #[arg(long, default_value_t = TeamConfig::default().threshold)]
    pub threshold: f64,
    /// Distance charged for a tick without a move (looking again from the same cell).
    #[arg(long, default_value_t = TeamConfig::default().look_cost)]
    pub look_cost: f64,
    /// Distance-equivalent charged for every analysis, the same for every method (c_a).
    #[arg(long, default_value_t = TeamConfig::default().analysis_cost)]
    pub analysis_cost: f64,
    /// A moving robot also analyses the scene every this many cells on the way to its goal, the same for
    /// every method (k; 0: only at the end of each action; see docs/models.md §5).
    #[arg(long, default_value_t = TeamConfig::default().look_interval)]
    pub look_interval: usize,
    /// Mass of each prior bump (a 3x3 Gaussian on a target's true cell and on each decoy), relative to the
    /// uniform part's 1.
    #[arg(long, default_value_t = 0.2)]
    pub bias: f64,
    /// Prior bumps on random cells besides the one on the target's true cell [default: team-table1 and
    /// bench team `team::TABLE1_DECOYS` ("prior belief assigned to multiple areas"), team-fig5 and
    /// team-fig6 0].
    #[arg(long)]
    pub decoys: Option<usize>,
    /// Proposed + extensions: exponent of the travel discount in target choice (Eq. 15 traded off against
    /// distance; the paper's Proposed uses the Eq. 9b exponent --gamma).
    #[arg(long, default_value_t = TargetChoice::default().gamma)]
    pub target_gamma: f64,
    /// Factor on a target a teammate pursues from closer by.
    #[arg(long, default_value_t = TargetChoice::default().teammate_factor)]
    pub teammate_factor: f64,
    /// Factor on the belief of cells nearer to a teammate than to the robot.
    #[arg(long, default_value_t = TargetChoice::default().territory_factor)]
    pub territory_factor: f64,
    /// Belief above which a robot goes to verify its target's most probable cell (1: never).
    #[arg(long, default_value_t = TargetChoice::default().verify_level)]
    pub verify_level: f64,
    /// Random seeds of the hot-spot hill climbing.
    #[arg(long, default_value_t = TeamConfig::default().hot_spots.seeds)]
    pub hot_spot_seeds: usize,
    /// Hot spots in the Eq. 10 path search (all orders are tried); 1 goes to the best hot spot.
    #[arg(long, default_value_t = TeamConfig::default().hot_spots.max_hot_spots)]
    pub max_hot_spots: usize,
    /// Exponent γ of the action weights' distance discount (Eq. 9b).
    #[arg(long, default_value_t = TeamConfig::default().hot_spots.gamma)]
    pub gamma: f64,
    /// Side of the open map whose trained baseline policy gives the kernel.
    #[arg(long, default_value_t = 7)]
    pub baseline_side: usize,
    /// Kernel side (odd; smaller maps get the largest odd side that fits).
    #[arg(long, default_value_t = 5)]
    pub kernel: usize,
    #[command(flatten)]
    pub sensor: TeamSensorArgs,
    #[command(flatten)]
    pub train: TrainArgs,
}

impl TeamArgs {
    /// The trials per data point, `default` unless given.
    pub fn trials_or(&self, default: usize) -> usize {
        self.trials.unwrap_or(default)
    }

    /// The team configuration of `method` with `robots` robots and `targets` targets, checkpoints `checkpoints`.
    pub fn config(
        &self,
        method: Method,
        robots: usize,
        targets: usize,
        checkpoints: Vec<f64>,
    ) -> Result<TeamConfig, String> {
        let config = TeamConfig {
            robots,
            targets,
            method,
            csr: self.csr,
            checkpoints,
            threshold: self.threshold,
            look_cost: self.look_cost,
            analysis_cost: self.analysis_cost,
            look_interval: self.look_interval,
            prior: PriorSpec {
                bias: self.bias,
                decoys: self.decoys.unwrap_or(0),
            },
            choice: TargetChoice {
                gamma: self.target_gamma,
                teammate_factor: self.teammate_factor,
                territory_factor: self.territory_factor,
                verify_level: self.verify_level,
            },
            hot_spots: HotSpotParams {
                seeds: self.hot_spot_seeds,
                max_hot_spots: self.max_hot_spots,
                gamma: self.gamma,
            },
            ..TeamConfig::default()
        };
        config.validate().map_err(|e| e.to_string())?;
        Ok(config)
    }
}

/// The team experiments' sensor: one of the worlds of docs/models.md §5 (`--world`), each Eq. 3
/// constant overridable by its flag. (The single-robot experiments keep vsearch's defaults,
/// `grid::SensorArgs`.)
#[derive(clap::Args, Clone, Debug)]
pub struct TeamSensorArgs {
    /// The sensitivity world: sensor range 3 (short), 5 (medium) or 8 (long) cells, the other constants by
    /// the rule of docs/models.md §5.
    #[arg(long, default_value = "medium", value_parser = parse_world)]
    pub world: SensorWorld,
    /// Detection rate at distance zero (η) [default: the world's].
    #[arg(long)]
    pub eta: Option<f64>,
    /// Spread of detection with distance (σ, cells) [default: the world's].
    #[arg(long)]
    pub sigma: Option<f64>,
    /// Sensor range (cells) [default: the world's].
    #[arg(long)]
    pub range: Option<f64>,
    /// P(present) through an obstacle (β_block) [default: the world's].
    #[arg(long)]
    pub beta_block: Option<f64>,
    /// False-positive rate outside the view [default: the world's].
    #[arg(long)]
    pub false_positive: Option<f64>,
    /// Spread of a detection's reported location at range 0 (σ_0, cells) [default: the world's].
    #[arg(long)]
    pub locate_sigma: Option<f64>,
    /// Growth of the location spread per cell of range (g) [default: the world's].
    #[arg(long)]
    pub locate_growth: Option<f64>,
}

impl TeamSensorArgs {
    /// The observation model these flags describe (360° field of view), checked.
    pub fn model(&self) -> Result<ObservationModel, String> {
        let w = self.world.model();
        let m = ObservationModel {
            eta: self.eta.unwrap_or(w.eta),
            sigma: self.sigma.unwrap_or(w.sigma),
            range: self.range.unwrap_or(w.range),
            beta_block: self.beta_block.unwrap_or(w.beta_block),
            false_positive: self.false_positive.unwrap_or(w.false_positive),
            locate_sigma: self.locate_sigma.unwrap_or(w.locate_sigma),
            locate_growth: self.locate_growth.unwrap_or(w.locate_growth),
            ..w
        };
        m.validate().map_err(|e| e.to_string())?;
        Ok(m)
    }
}

/// Parses a world name (short, medium, long).
fn parse_world(name: &str) -> Result<SensorWorld, String> {
    SensorWorld::ALL
        .into_iter()
        .find(|w| w.name().eq_ignore_ascii_case(name))
        .ok_or_else(|| format!("unknown world '{name}' (short, medium, long)"))
}

/// The trained baseline policy and the observation model every world of an experiment shares.
pub struct Baseline {
    /// The baseline policy of the small open map.
    pub policy: TabularPolicy,
    /// Eq. 3.
    pub model: ObservationModel,
    kernel_side: usize,
}

impl Baseline {
    /// Trains the baseline (saved as JSON in `out`).
    pub fn train(args: &TeamArgs, out: &Path) -> Result<Self, String> {
        let model = args.sensor.model()?;
        let config = args.train.config(args.seed);
        let (policy, _) = grid::train_open_baseline(args.baseline_side, &model, &config, out)?;
        Ok(Baseline {
            policy,
            model,
            kernel_side: args.kernel,
        })
    }

    /// The world on `grid`: the kernel (at most the map's size) extended to it.
    pub fn world(&self, grid: SearchGrid) -> Result<World, team::Error> {
        World::from_baseline(grid, self.model, &self.policy, self.kernel_side)
    }

    /// [`Baseline::world`] on an open `side`×`side` map, the error as a message.
    pub fn open_world(&self, side: usize) -> Result<World, String> {
        let grid = SearchGrid::open(side, side).map_err(|e| e.to_string())?;
        self.world(grid).map_err(|e| e.to_string())
    }
}

/// Runs one data point with a progress bar labelled `label`; returns the summary and the seconds taken.
pub fn run_point(
    world: &World,
    config: &TeamConfig,
    fixed: Option<(&[usize], &[usize])>,
    trials: usize,
    seed: u64,
    label: &str,
) -> Result<(Summary, f64), String> {
    let bar = progress(trials as u64, label);
    let start = Instant::now();
    let summary = team::run_trials(world, config, fixed, trials, seed, || bar.inc(1))
        .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    Ok((summary, start.elapsed().as_secs_f64()))
}

/// Parses a row name (case-insensitive; "extensions" for Proposed + extensions).
pub(super) fn parse_method(name: &str) -> Result<Method, String> {
    if name.eq_ignore_ascii_case("extensions") {
        return Ok(Method::ProposedExtensions);
    }
    Method::ALL
        .into_iter()
        .find(|m| m.name().eq_ignore_ascii_case(name))
        .ok_or_else(|| format!("unknown method '{name}' (random, heuristic, proposed, extensions)"))
}
