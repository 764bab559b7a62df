//! `objsearch experiment team-fig6`: paper B Fig. 6. Two robots localise two targets on a 20×20 map with
//! obstacles, no prior knowledge, the same layout in every trial, each trial until both targets are found:
//! a heat map of cell visits per robot.

use super::{run_point, Baseline, TeamArgs};
use crate::chart;
use crate::output::{create_out_dir, write_csv};
use std::path::PathBuf;
use team::{Method, Summary};
use vsearch::SearchGrid;

/// Flags of `experiment team-fig6`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder for the CSV, PNG and the trained baseline.
    #[arg(long, default_value = "results/team-fig6")]
    out: PathBuf,
    /// Travel budget (normalised covered distance) after which a trial stops even if a target is missing.
    #[arg(long, default_value_t = 10.0)]
    budget: f64,
    #[command(flatten)]
    team: TeamArgs,
}

/// The Fig. 6 map: 20×20 with two walls with gaps and three blocks; robots start in opposite corners.
pub struct Fig6Layout {
    /// The grid.
    pub grid: SearchGrid,
    /// Robot start cells.
    pub robots: Vec<usize>,
    /// Target cells.
    pub targets: Vec<usize>,
}

impl Fig6Layout {
    /// Builds the layout.
    pub fn new() -> Result<Self, String> {
        let side = 20;
        let mut blocked = vec![false; side * side];
        let mut block = |x0: usize, x1: usize, y0: usize, y1: usize| {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    blocked[y * side + x] = true;
                }
            }
        };
        block(2, 8, 10, 10); // wall, gap at x = 9..11
        block(12, 17, 10, 10);
        block(10, 10, 1, 6); // wall in the lower half
        block(4, 6, 4, 6); // blocks
        block(13, 15, 14, 16);
        block(5, 6, 15, 16);
        let grid = SearchGrid::from_blocked(side, side, blocked).map_err(|e| e.to_string())?;
        let robots = vec![grid.index(1, 1), grid.index(18, 18)];
        let targets = vec![grid.index(16, 4), grid.index(3, 14)];
        Ok(Fig6Layout {
            grid,
            robots,
            targets,
        })
    }
}

/// The Fig. 6 properties of a run.
pub struct Fig6Stats {
    /// Visits to obstacle cells, all robots (must be 0).
    pub obstacle_visits: u64,
    /// Mean visits per free cell within 2 cells of a target over the mean of the other free cells.
    pub near_target_ratio: f64,
    /// Fraction of trials in which both robots were pursuing the first target found when it was found.
    pub same_target: f64,
}

/// Computes the Fig. 6 properties.
pub fn stats(layout: &Fig6Layout, summary: &Summary) -> Fig6Stats {
    let g = &layout.grid;
    let total: Vec<u64> = (0..g.len())
        .map(|j| summary.visits.iter().map(|v| v[j]).sum())
        .collect();
    let obstacle_visits = (0..g.len())
        .filter(|&j| g.is_blocked(j))
        .map(|j| total[j])
        .sum();
    let near = |j: usize| layout.targets.iter().any(|&t| g.cell_distance(j, t) <= 2.0);
    let mean = |pick: &dyn Fn(usize) -> bool| {
        let cells: Vec<usize> = g.free_cells().filter(|&j| pick(j)).collect();
        cells.iter().map(|&j| total[j] as f64).sum::<f64>() / cells.len().max(1) as f64
    };
    let near_mean = mean(&|j| near(j));
    let far_mean = mean(&|j| !near(j));
    Fig6Stats {
        obstacle_visits,
        near_target_ratio: near_mean / far_mean.max(1e-12),
        same_target: summary.all_chased_first_found,
    }
}

/// Runs the experiment.
pub fn run(args: Args) -> Result<(), String> {
    create_out_dir(&args.out)?;
    let layout = Fig6Layout::new()?;
    let baseline = Baseline::train(&args.team, &args.out)?;
    let world = baseline
        .world(layout.grid.clone())
        .map_err(|e| e.to_string())?;
    let mut team_args = args.team.clone();
    team_args.bias = 0.0;
    let config = team_args.config(Method::Proposed, 2, 2, vec![args.budget])?;
    let trials = args.team.trials_or(100);
    let (summary, secs) = run_point(
        &world,
        &config,
        Some((&layout.robots, &layout.targets)),
        trials,
        args.team.seed,
        "Fig. 6",
    )?;
    let s = stats(&layout, &summary);
    println!("Fig. 6: 2 robots, 2 targets, 20x20 with obstacles, no prior, {trials} trials ({secs:.1} s)");
    println!(
        "  targets localised:                        {:.3}",
        summary.accuracy[0]
    );
    println!(
        "  trials with both targets found:           {:.3}",
        summary.completed
    );
    println!(
        "  visits to obstacle cells:                 {}",
        s.obstacle_visits
    );
    println!(
        "  visits near targets / elsewhere (per cell): {:.2}",
        s.near_target_ratio
    );
    println!(
        "  trials where both robots chased the first target found: {:.3} (paper: hardly any)",
        s.same_target
    );
    let g = &layout.grid;
    let mut rows = Vec::new();
    for j in 0..g.len() {
        let (x, y) = g.coords(j);
        let mut row = vec![
            x.to_string(),
            y.to_string(),
            (g.is_blocked(j) as u8).to_string(),
        ];
        row.extend(summary.visits.iter().map(|v| v[j].to_string()));
        rows.push(row);
    }
    let csv = args.out.join("fig6.csv");
    write_csv(
        &csv,
        &["x", "y", "obstacle", "robot1_visits", "robot2_visits"],
        &rows,
    )?;
    let png = args.out.join("fig6.png");
    chart::visit_heat_map(
        &png,
        &format!("Fig. 6: visits over {trials} trials (obstacles dark blue, targets dark red, starts red)"),
        g,
        &summary.visits,
        &layout.robots,
        &layout.targets,
    )?;
    println!("wrote {} and {}", csv.display(), png.display());
    Ok(())
}
