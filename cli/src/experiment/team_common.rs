//! What the multirobot experiments (paper B Table 1, Figs. 5–6) and `bench team` share: the team flags,
//! building the world (trained baseline → kernel → convolutional policy), running a point with a progress
//! bar, and the visit heat map.

use super::vs_common::{self, TrainArgs};
use plotters::prelude::*;
use std::path::Path;
use std::time::Instant;
use team::{Method, PriorSpec, Summary, TargetChoice, TeamConfig, World};
use vsearch::{ConvPolicy, HotSpotParams, Kernel, ObservationModel, SearchGrid, TabularPolicy};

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
    /// A cell holds a target when its belief exceeds this (calibrated, see `team::TEAM_SENSOR`).
    #[arg(long, default_value_t = TeamConfig::default().threshold)]
    pub threshold: f64,
    /// Distance charged for looking again from the same cell.
    #[arg(long, default_value_t = 1.0)]
    pub look_cost: f64,
    /// A moving robot also analyses the scene every this many cells on the way to its goal (0: only at the
    /// goal; calibrated, see `team::TEAM_SENSOR`).
    #[arg(long, default_value_t = TeamConfig::default().look_interval)]
    pub look_interval: usize,
    /// Mass of each prior bump (a 3x3 Gaussian on a target's true cell and on each decoy), relative to the
    /// uniform part's 1.
    #[arg(long, default_value_t = 0.2)]
    pub bias: f64,
    /// Prior bumps on random cells besides the one on the target's true cell [default: team-table1 and
    /// bench team the calibrated `team::TABLE1_DECOYS` ("prior belief assigned to multiple areas"),
    /// team-fig5 and team-fig6 0].
    #[arg(long)]
    pub decoys: Option<usize>,
    /// Exponent of the travel discount in target choice (Eq. 15 traded off against distance).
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

/// The team experiments' Eq. 3 constants, as flags. Their defaults are the team's calibrated simulated
/// world ([`team::TEAM_SENSOR`]), not the single-robot experiments' (`vs_common::SensorArgs`), so that
/// calibrating the team world leaves Figs. 3–4 as they are.
#[derive(clap::Args, Clone, Debug)]
pub struct TeamSensorArgs {
    /// Detection rate at distance zero (η).
    #[arg(long, default_value_t = team::TEAM_SENSOR.eta)]
    pub eta: f64,
    /// Spread of detection with distance (σ, cells).
    #[arg(long, default_value_t = team::TEAM_SENSOR.sigma)]
    pub sigma: f64,
    /// Sensor range (cells).
    #[arg(long, default_value_t = team::TEAM_SENSOR.range)]
    pub range: f64,
    /// P(present) through an obstacle (β_block).
    #[arg(long, default_value_t = team::TEAM_SENSOR.beta_block)]
    pub beta_block: f64,
    /// False-positive rate outside the view.
    #[arg(long, default_value_t = team::TEAM_SENSOR.false_positive)]
    pub false_positive: f64,
    /// Spread of a detection's reported location around the target (σ_loc, cells; 0: exact).
    #[arg(long, default_value_t = team::TEAM_SENSOR.locate_sigma)]
    pub locate_sigma: f64,
}

impl TeamSensorArgs {
    /// The observation model these flags describe (360° field of view), checked.
    pub fn model(&self) -> Result<ObservationModel, String> {
        let flags = vs_common::SensorArgs {
            eta: self.eta,
            sigma: self.sigma,
            range: self.range,
            beta_block: self.beta_block,
            false_positive: self.false_positive,
        };
        flags.model_over(ObservationModel {
            locate_sigma: self.locate_sigma,
            ..team::TEAM_SENSOR
        })
    }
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
        let (policy, _) = vs_common::train_open_baseline(args.baseline_side, &model, &config, out)?;
        Ok(Baseline {
            policy,
            model,
            kernel_side: args.kernel,
        })
    }

    /// The world on `grid`: the kernel (at most the map's size) extended to it.
    pub fn world(&self, grid: SearchGrid) -> Result<World, String> {
        let fit = grid.width().min(grid.height()).min(self.kernel_side);
        let side = if fit.is_multiple_of(2) { fit - 1 } else { fit };
        let kernel = Kernel::extract(&self.policy, side.max(1), true).map_err(|e| e.to_string())?;
        let policy = ConvPolicy::new(&kernel, &grid).map_err(|e| e.to_string())?;
        World::new(grid, self.model, policy).map_err(|e| e.to_string())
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
    let bar = vs_common::progress(trials as u64, label);
    let start = Instant::now();
    let summary = team::run_trials(world, config, fixed, trials, seed, || bar.inc(1))
        .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    Ok((summary, start.elapsed().as_secs_f64()))
}

/// Draws one visit heat map per robot side by side into a PNG: obstacles dark blue, targets dark red, robot
/// starts red, every other cell coloured from blue (never visited) to red (most visited) along the spectrum,
/// on a logarithmic scale (the target cells, where robots look again and again, would swamp a linear one).
pub fn visit_heat_map(
    path: &Path,
    title: &str,
    grid: &SearchGrid,
    visits: &[Vec<u64>],
    starts: &[usize],
    targets: &[usize],
) -> Result<(), String> {
    crate::font::register();
    let err = |e: String| format!("{}: {e}", path.display());
    let cell = 24i32;
    let (w, h) = (grid.width() as i32, grid.height() as i32);
    let panel = (w * cell + 40, h * cell + 70);
    let size = ((panel.0 * visits.len() as i32) as u32, panel.1 as u32 + 40);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| err(e.to_string()))?;
    let panels = root.split_evenly((1, visits.len()));
    for (r, (area, counts)) in panels.iter().zip(visits).enumerate() {
        let max = counts.iter().copied().max().unwrap_or(0).max(1) as f64;
        area.draw(&Text::new(
            format!("robot {} (max {} visits)", r + 1, max as u64),
            (20, 5),
            ("sans-serif", 18),
        ))
        .map_err(|e| err(e.to_string()))?;
        for (j, &count) in counts.iter().enumerate() {
            let (x, y) = grid.coords(j);
            let (px, py) = (20 + x as i32 * cell, 35 + (h - 1 - y as i32) * cell);
            let colour = if grid.is_blocked(j) {
                RGBColor(0, 0, 110)
            } else if targets.contains(&j) {
                RGBColor(120, 0, 0)
            } else if starts.get(r) == Some(&j) {
                RGBColor(255, 40, 40)
            } else {
                spectrum((1.0 + count as f64).ln() / (1.0 + max).ln())
            };
            area.draw(&Rectangle::new(
                [(px, py), (px + cell - 1, py + cell - 1)],
                colour.filled(),
            ))
            .map_err(|e| err(e.to_string()))?;
        }
    }
    root.present().map_err(|e| err(e.to_string()))
}

/// Blue (0) → cyan → green → yellow → red (1).
fn spectrum(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let (r, g, b) = if t < 0.25 {
        (0.0, 4.0 * t, 1.0)
    } else if t < 0.5 {
        (0.0, 1.0, 1.0 - 4.0 * (t - 0.25))
    } else if t < 0.75 {
        (4.0 * (t - 0.5), 1.0, 0.0)
    } else {
        (1.0, 1.0 - 4.0 * (t - 0.75), 0.0)
    };
    RGBColor((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8)
}
