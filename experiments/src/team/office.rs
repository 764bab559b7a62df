//! `objsearch experiment office`: paper B Fig. 8, the search on a department floor (three labs, 13 offices,
//! a conference room: `maps/office_floor.*`), with doors that close during a run.
//!
//! The scenario is `team::office` ([`OfficeFloor`], [`run_pairs`]): the floor's occupancy grid is
//! downsampled to search cells; one robot (`--robots`) starts in the lobby and searches for one target placed
//! uniformly at random on a free cell (not a doorway) with the team experiments' sensing and convolutional
//! policy (the team simulator, no prior knowledge). Each trial runs twice on the same target and seed: with
//! every door open, and with K random room doors closing at a random tick in the first half of the travel
//! budget; both runs are the same, draw for draw, until the doors close, so the two columns differ only by
//! the doors. This module prints the table and draws the accuracy chart, the visit heat map and one trial.
//!
//! Measured (`objsearch experiment office`, seed 1, 1000 trials, 48×15 cells of 1 m, 352 free, 3 of 18
//! room doors closing; 2 min 17 s wall on 2 cores beside a CI run), the paper's Proposed: accuracy at
//! distance 1 / 2 / 4 / 8, doors open 0.059 / 0.074 / 0.079 / 0.080, doors closing 0.062 / 0.073 / 0.076 /
//! 0.076; 12 % of targets are shut in. With the 7×7 baseline's flat kernel the robot, once it has looked
//! around, finds its own cell the only hot spot left and stays (the same behaviour `vs_planner` shows on
//! the floor). `--method extensions` runs our "Proposed + extensions" row instead, a separate row (same
//! seed and trials): 0.128 / 0.242 / 0.452 / 0.923 open, 0.122 / 0.238 / 0.436 / 0.802 closing, 7 % of
//! trials ending with a discovery at a wrong cell (4 % next to the target).
use super::{Baseline, TeamArgs};
use crate::chart::{self, CellPaths, Legend, LineChart, Scale, Series};
use crate::output::{create_out_dir, progress, write_csv};
use std::path::{Path, PathBuf};
use std::time::Instant;
use team::office::{accuracy, run_pairs, OfficeFloor, TrialPair};
use team::{Method, TrialOutcome};
use vsearch::SearchGrid;

/// Flags of `experiment office`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The floor's occupancy grid (map_server YAML).
    #[arg(long, default_value = "maps/office_floor.yaml")]
    map: PathBuf,
    /// The floor's layout (rooms, doors, waypoints), the source of the map.
    #[arg(long, default_value = "maps/office_floor.layout.yaml")]
    layout: PathBuf,
    /// Side of a search cell (m).
    #[arg(long, default_value_t = 1.0)]
    cell: f64,
    /// A search cell is an obstacle when more than this fraction of its pixels are occupied. Not "most":
    /// the floor's walls are 0.15 m thick, so at 1 m cells a majority rule would erase every wall.
    #[arg(long, default_value_t = 0.1)]
    obstacle_fraction: f64,
    /// Robots, starting at the start waypoint and the free cells nearest to it.
    #[arg(long, default_value_t = 1)]
    robots: usize,
    /// Room doors that close during a run (0: doors stay open).
    #[arg(long, default_value_t = 3)]
    close_doors: usize,
    /// Normalised covered distances (travelled distance / longer side of the grid) at which accuracy is
    /// recorded; the last is the travel budget.
    #[arg(long, value_delimiter = ',', default_value = "1,2,4,8")]
    distances: Vec<f64>,
    /// Waypoint of the layout where the robot starts.
    #[arg(long, default_value = "entrance")]
    start: String,
    /// Output folder for the CSV, PNGs and the trained baseline.
    #[arg(long, default_value = "results/office")]
    out: PathBuf,
    /// The method (proposed: the paper's; extensions: our Proposed + extensions row).
    #[arg(long, default_value = "proposed", value_parser = super::parse_method)]
    method: Method,
    #[command(flatten)]
    team: TeamArgs,
}

/// Runs the experiment.
pub fn run(args: Args) -> Result<(), String> {
    create_out_dir(&args.out)?;
    let (map, _) = gridmap::load_map(&args.map).map_err(|e| e.to_string())?;
    let layout = gridmap::layout::load_layout(&args.layout).map_err(|e| e.to_string())?;
    let floor = OfficeFloor::new(
        &map,
        &layout,
        args.cell,
        args.obstacle_fraction,
        &args.start,
    )
    .map_err(|e| e.to_string())?;
    let g = &floor.grid;
    println!(
        "office floor: {}x{} search cells of {} m ({} free), {} doors ({} may close), start at {:?}",
        g.width(),
        g.height(),
        args.cell,
        g.free_count(),
        floor.doors.len(),
        floor.closable().len(),
        g.coords(floor.start)
    );
    if args.close_doors > floor.closable().len() {
        return Err(format!(
            "--close-doors {}: the floor has {} doors that may close",
            args.close_doors,
            floor.closable().len()
        ));
    }
    let baseline = Baseline::train(&args.team, &args.out)?;
    let mut team_args = args.team.clone();
    team_args.bias = 0.0;
    let config = team_args.config(args.method, args.robots, 1, args.distances.clone())?;
    let trials = args.team.trials_or(1000);
    let bar = progress(trials as u64, "office floor");
    let start = Instant::now();
    let world_on = |grid: SearchGrid| baseline.world(grid);
    let pairs = run_pairs(
        &floor,
        &world_on,
        &config,
        args.close_doors,
        trials,
        args.team.seed,
        || bar.inc(1),
    )
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    let k = config.checkpoints.len();
    let open = accuracy(&pairs.iter().map(|p| &p.open).collect::<Vec<_>>(), k);
    let closing = accuracy(&pairs.iter().map(|p| &p.closing).collect::<Vec<_>>(), k);
    let shut_in = pairs.iter().filter(|p| p.shut_in).count();
    println!(
        "{}, {} robot(s), 1 target (uniform, no prior), {trials} trials, {} of {} room doors close at a \
         random tick in the first half of the budget ({secs:.1} s)",
        args.method.name(),
        args.robots,
        args.close_doors,
        floor.closable().len()
    );
    println!("  distance   doors open   doors closing");
    let mut rows = Vec::new();
    for (i, d) in config.checkpoints.iter().enumerate() {
        println!("  {d:>8}   {:>10.3}   {:>13.3}", open[i], closing[i]);
        rows.push(vec![
            d.to_string(),
            format!("{:.4}", open[i]),
            format!("{:.4}", closing[i]),
        ]);
    }
    let n = trials.max(1) as f64;
    let wrong = |pick: fn(&TrialPair) -> &TrialOutcome, near: bool| {
        pairs
            .iter()
            .map(pick)
            .filter(|o| {
                o.discovered_at[0].is_some_and(|c| {
                    c != o.targets[0] && (!near || g.cell_distance(c, o.targets[0]) < 1.5)
                })
            })
            .count() as f64
            / n
    };
    println!(
        "  trials ended by a discovery at a wrong cell: open {:.3}, closing {:.3} (next to the target: {:.3}, {:.3})",
        wrong(|p| &p.open, false),
        wrong(|p| &p.closing, false),
        wrong(|p| &p.open, true),
        wrong(|p| &p.closing, true)
    );
    println!(
        "  targets shut behind a closed door: {:.3} of trials",
        shut_in as f64 / n
    );
    let csv = args.out.join("office.csv");
    write_csv(&csv, &["distance", "open", "closing"], &rows)?;
    let series = |label: &str, acc: &[f64]| Series {
        label: label.to_string(),
        points: config
            .checkpoints
            .iter()
            .copied()
            .zip(acc.iter().copied())
            .collect(),
    };
    let chart = args.out.join("office_accuracy.png");
    let title = format!(
        "Office floor: {} robot(s), {trials} trials, {} doors closing",
        args.robots, args.close_doors
    );
    chart::line_chart(
        &chart,
        &LineChart {
            title: &title,
            x_label: "normalised covered distance",
            y_label: "fraction of targets localised",
            scale: Scale::Linear,
            legend: Legend::LowerRight,
        },
        &[
            series("doors open", &open),
            series("doors closing", &closing),
        ],
    )?;
    let mut visits = vec![vec![0u64; g.len()]; config.robots];
    for p in &pairs {
        for (v, path) in visits.iter_mut().zip(&p.closing.paths) {
            for &c in path {
                v[c] += 1;
            }
        }
    }
    let heat = args.out.join("office_visits.png");
    let starts = floor.starts(config.robots).map_err(|e| e.to_string())?;
    chart::visit_heat_map(
        &heat,
        &format!("Office floor: visits over {trials} trials, doors closing (start red)"),
        g,
        &visits,
        &starts,
        &[],
    )?;
    let path_png = args.out.join("office_path.png");
    if let Some(first) = pairs.first() {
        draw_trial(&path_png, &floor, &starts, first)?;
    }
    println!(
        "wrote {}, {}, {} and {}",
        csv.display(),
        chart.display(),
        heat.display(),
        path_png.display()
    );
    Ok(())
}

/// Draws the floor with one trial's path (doors closing): obstacles grey, open doors green, closed doors
/// red, the robots' paths from `starts`, the target.
fn draw_trial(
    path: &Path,
    floor: &OfficeFloor,
    starts: &[usize],
    pair: &TrialPair,
) -> Result<(), String> {
    let g = &floor.grid;
    let found = pair.closing.localised.last().copied().unwrap_or(0) > 0;
    let names: Vec<&str> = pair
        .plan
        .doors
        .iter()
        .map(|&d| floor.doors[d].0.as_str())
        .collect();
    let which = if names.len() <= 4 {
        names.join(", ")
    } else {
        format!("{} doors", names.len())
    };
    let title = format!(
        "trial 1: {which} (red) close at tick {}; target {}",
        pair.plan.close_tick,
        if found { "localised" } else { "not localised" }
    );
    let closed: Vec<usize> = pair
        .plan
        .doors
        .iter()
        .flat_map(|&d| floor.doors[d].1.iter().copied())
        .collect();
    let colour = |c: usize| {
        if closed.contains(&c) {
            (220, 30, 30)
        } else if floor.is_door(c) {
            (120, 200, 120)
        } else if g.is_blocked(c) {
            (90, 90, 90)
        } else {
            (245, 245, 245)
        }
    };
    chart::grid_with_paths(
        path,
        &CellPaths {
            title: &title,
            grid: g,
            colour: &colour,
            paths: starts
                .iter()
                .zip(&pair.closing.paths)
                .map(|(&from, cells)| (from, cells.as_slice()))
                .collect(),
            target: pair.plan.target,
        },
    )
}
