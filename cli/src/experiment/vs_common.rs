//! What the grid visual-search experiments and benchmark share: sensor and training flags, seeds, progress
//! bars, CSV files and line charts.

use indicatif::{ProgressBar, ProgressStyle};
use plotters::prelude::*;
use std::path::Path;
use std::time::Instant;
use vsearch::{ObservationModel, SearchGrid, TabularPolicy, TrainConfig};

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

/// A progress bar on stderr.
pub fn progress(len: u64, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{msg:>24} [{bar:40}] {pos}/{len} ({elapsed}, eta {eta})")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.set_message(what.to_string());
    bar
}

/// Creates the output folder.
pub fn create_out_dir(out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))
}

/// Writes a CSV file with a header row.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<String>]) -> Result<(), String> {
    let mut text = header.join(",");
    text.push('\n');
    for row in rows {
        text.push_str(&row.join(","));
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// One curve of a line chart.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points, in x order.
    pub points: Vec<(f64, f64)>,
}

/// Draws `series` as lines with markers into a PNG at `path`, the legend in the upper or lower right corner.
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    legend_at_top: bool,
) -> Result<(), String> {
    crate::font::register();
    let err = |e: String| format!("{}: {e}", path.display());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in series.iter().flat_map(|s| s.points.iter()) {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    let pad = ((y1 - y0) * 0.08).max(1e-3);
    let (y0, y1) = ((y0 - pad).max(0.0), y1 + pad);
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 16))
        .draw()
        .map_err(|e| err(e.to_string()))?;
    let colours = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];
    for (i, s) in series.iter().enumerate() {
        let colour = colours[i % colours.len()];
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                colour.stroke_width(2),
            ))
            .map_err(|e| err(e.to_string()))?
            .label(s.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        chart
            .draw_series(s.points.iter().map(|&p| Circle::new(p, 4, colour.filled())))
            .map_err(|e| err(e.to_string()))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .position(if legend_at_top {
            SeriesLabelPosition::UpperRight
        } else {
            SeriesLabelPosition::LowerRight
        })
        .draw()
        .map_err(|e| err(e.to_string()))?;
    root.present().map_err(|e| err(e.to_string()))
}
