//! `objsearch experiment office`: paper B Fig. 8, the search on a department floor (three labs, 13 offices,
//! a conference room: `maps/office_floor.*`), with doors that close during a run.
//!
//! The floor's occupancy grid is downsampled to search cells; one robot (`--robots`) starts in the lobby
//! and searches for one target placed uniformly at random on a free cell (not a doorway) with the team
//! experiments' sensing and convolutional policy (the team simulator, no prior knowledge). Each
//! trial runs twice on the same target and seed: with every door open, and with K random room doors closing
//! at a random tick in the first half of the travel budget (`team::run_trial_with_changes`): the robot then
//! senses and replans on the new map, a closed door an obstacle for motion and sight. Both runs are the same,
//! draw for draw, until the doors close, so the two columns differ only by the doors.
//!
//! Measured (`objsearch experiment office`, seed 1, 1000 trials, 48×15 cells of 1 m, 352 free, 3 of 18
//! room doors closing; about 7 s on 2 cores): accuracy at distance 1 / 2 / 4 / 8, doors open 0.290 / 0.470
//! / 0.895 / 0.963, doors closing 0.284 / 0.469 / 0.843 / 0.889; 12 % of targets are shut in, and 3–4 % of
//! trials end with a discovery at a wrong cell (nearly all next to the target). `--robots 2` (the second
//! starts next to the first, CSR 0.5): 0.259 / 0.479 / 0.889 / 0.966 open, 0.260 / 0.470 / 0.836 / 0.924
//! closing: a second robot from the same start adds little before distance 8 on this floor.

use super::team_common::{self, Baseline, TeamArgs};
use super::vs_common;
use gridmap::layout::Layout;
use plotters::prelude::*;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;
use team::{MapChange, Method, Scenario, TeamConfig, TrialOutcome, World};
use vsearch::{DistanceField, SearchGrid, SearchGridParams, Traversability};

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
    #[command(flatten)]
    team: TeamArgs,
}

/// The office floor as search cells.
pub struct OfficeFloor {
    /// The search grid, every door open, in unit cells (one move = one cell, as the team simulator counts);
    /// free cells only where the start can reach.
    pub grid: SearchGrid,
    /// Each door of the layout with its free search cells (at least one).
    pub doors: Vec<(String, Vec<usize>)>,
    /// The robot's start cell.
    pub start: usize,
}

/// Doors that lead from the lobby outside or into the corridor: they never close (a closed lobby door
/// would end the search before it starts).
const LOBBY_DOORS: [&str; 2] = ["lobby_door", "entrance_door"];

impl OfficeFloor {
    /// Downsamples `map` (drawn from `layout`) to cells of `cell` m, an obstacle when more than
    /// `obstacle_fraction` of its pixels are occupied, and finds each door's cells and the cell of the
    /// waypoint `start`. Fails when a door has no free cell or the start is not on a free cell.
    pub fn new(
        map: &gridmap::OccupancyGrid,
        layout: &Layout,
        cell: f64,
        obstacle_fraction: f64,
        start: &str,
    ) -> Result<Self, String> {
        let params = SearchGridParams {
            cell_size: cell,
            obstacle_fraction,
            ..SearchGridParams::default()
        };
        let grid = SearchGrid::from_occupancy(map, &params).map_err(|e| e.to_string())?;
        let step = map.resolution / 2.0;
        let mut doors = Vec::new();
        for door in &layout.doors {
            let r = door.rect;
            let mut cells = Vec::new();
            let mut y = r[1] + step / 2.0;
            while y < r[3] {
                let mut x = r[0] + step / 2.0;
                while x < r[2] {
                    if let Some(c) = grid.cell_at_world(x, y) {
                        if !grid.is_blocked(c) && !cells.contains(&c) {
                            cells.push(c);
                        }
                    }
                    x += step;
                }
                y += step;
            }
            if cells.is_empty() {
                return Err(format!(
                    "door {} has no free search cell at {cell} m cells (obstacle fraction {obstacle_fraction})",
                    door.name
                ));
            }
            cells.sort_unstable();
            doors.push((door.name.clone(), cells));
        }
        let waypoint = layout
            .waypoint_named(start)
            .ok_or_else(|| format!("the layout has no waypoint {start}"))?;
        let start_cell = grid
            .cell_at_world(waypoint.at[0], waypoint.at[1])
            .filter(|&c| !grid.is_blocked(c))
            .ok_or_else(|| format!("waypoint {start} is not on a free search cell"))?;
        // The team simulator moves on unit cells (one move = one cell), so the same cells, unit-sized; free
        // cells the start cannot reach (outside the building) become obstacles: no target is there.
        let unit = SearchGrid::from_blocked(grid.width(), grid.height(), grid.blocked().to_vec())
            .map_err(|e| e.to_string())?;
        let field = DistanceField::new(&Traversability::from_search_grid(&unit), start_cell)
            .map_err(|e| e.to_string())?;
        let outside: Vec<usize> = unit
            .free_cells()
            .filter(|&c| !field.get(c).is_finite())
            .collect();
        let unit = unit
            .with_cells_blocked(&outside)
            .map_err(|e| e.to_string())?;
        Ok(OfficeFloor {
            grid: unit,
            doors,
            start: start_cell,
        })
    }

    /// The doors that may close: all but the lobby's.
    pub fn closable(&self) -> Vec<usize> {
        (0..self.doors.len())
            .filter(|&d| !LOBBY_DOORS.contains(&self.doors[d].0.as_str()))
            .collect()
    }

    /// True when cell `c` is in a doorway.
    pub fn is_door(&self, c: usize) -> bool {
        self.doors.iter().any(|(_, cells)| cells.contains(&c))
    }

    /// The grid with the doors `closed` (indices into `doors`) closed.
    pub fn closed(&self, closed: &[usize]) -> Result<SearchGrid, String> {
        let cells: Vec<usize> = closed
            .iter()
            .flat_map(|&d| self.doors[d].1.iter().copied())
            .collect();
        self.grid
            .with_cells_blocked(&cells)
            .map_err(|e| e.to_string())
    }

    /// The start cells of `robots` robots: the start and the free cells nearest to it (not doorways).
    pub fn starts(&self, robots: usize) -> Result<Vec<usize>, String> {
        let field = DistanceField::new(&Traversability::from_search_grid(&self.grid), self.start)
            .map_err(|e| e.to_string())?;
        let mut cells: Vec<usize> = self
            .grid
            .free_cells()
            .filter(|&c| !self.is_door(c))
            .collect();
        cells.sort_by(|&a, &b| field.get(a).total_cmp(&field.get(b)).then(a.cmp(&b)));
        if robots > cells.len() {
            return Err(format!("{robots} robots do not fit on the floor"));
        }
        cells.truncate(robots);
        Ok(cells)
    }

    /// The cells a target may be on: free, not a doorway, not one of `starts`.
    pub fn target_cells(&self, starts: &[usize]) -> Vec<usize> {
        self.grid
            .free_cells()
            .filter(|&c| !starts.contains(&c) && !self.is_door(c))
            .collect()
    }
}

/// What one trial drew: the target, and when and which doors close.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialPlan {
    /// The target's cell.
    pub target: usize,
    /// The tick from which the doors are closed.
    pub close_tick: usize,
    /// The doors that close (indices into [`OfficeFloor::doors`]).
    pub doors: Vec<usize>,
}

/// Both runs of one trial.
pub struct TrialPair {
    /// What was drawn.
    pub plan: TrialPlan,
    /// Every door open.
    pub open: TrialOutcome,
    /// Doors closing.
    pub closing: TrialOutcome,
    /// True when the closed doors shut the target away from the start.
    pub shut_in: bool,
}

/// Draws trial `t`'s plan: target uniform over `targets`, the closing tick uniform in 1 ..= `close_by`,
/// `k` distinct doors of `closable`.
pub fn plan_trial(
    targets: &[usize],
    closable: &[usize],
    k: usize,
    close_by: usize,
    rng: &mut impl Rng,
) -> TrialPlan {
    let target = targets[rng.gen_range(0..targets.len())];
    let close_tick = rng.gen_range(1..=close_by.max(1));
    let mut doors: Vec<usize> = closable.choose_multiple(rng, k).copied().collect();
    doors.sort_unstable();
    TrialPlan {
        target,
        close_tick,
        doors,
    }
}

/// Runs `trials` trial pairs in parallel (trial t from `team::derive_seed(seed, t)`), calling `progress`
/// after each. `world_on` builds the world (policy) on a grid. Same seed, same pairs.
pub fn run_pairs(
    floor: &OfficeFloor,
    world_on: &(dyn Fn(SearchGrid) -> Result<World, String> + Sync),
    config: &TeamConfig,
    close_doors: usize,
    trials: usize,
    seed: u64,
    progress: impl Fn() + Sync,
) -> Result<Vec<TrialPair>, String> {
    let open = world_on(floor.grid.clone())?;
    let starts = floor.starts(config.robots)?;
    let targets = floor.target_cells(&starts);
    let closable = floor.closable();
    if close_doors > closable.len() {
        return Err(format!(
            "--close-doors {close_doors}: the floor has {} doors that may close",
            closable.len()
        ));
    }
    let side = floor.grid.width().max(floor.grid.height()) as f64;
    let budget_ticks = (config.checkpoints.last().copied().unwrap_or(0.0) * side) as usize;
    (0..trials as u64)
        .into_par_iter()
        .map(|t| {
            let trial_seed = team::derive_seed(seed, t);
            let mut rng = ChaCha8Rng::seed_from_u64(trial_seed);
            let plan = plan_trial(&targets, &closable, close_doors, budget_ticks / 2, &mut rng);
            let scenario =
                Scenario::fixed(&open, config, starts.clone(), vec![plan.target], &mut rng)
                    .map_err(|e| e.to_string())?;
            let run = |changes: &[MapChange]| {
                team::run_trial_with_changes(&open, config, &scenario, trial_seed, changes)
                    .map_err(|e| e.to_string())
            };
            let open_out = run(&[])?;
            let closed_grid = floor.closed(&plan.doors)?;
            let trav = Traversability::from_search_grid(&closed_grid);
            let field = DistanceField::new(&trav, floor.start).map_err(|e| e.to_string())?;
            let shut_in = !field.get(plan.target).is_finite();
            let changes = if plan.doors.is_empty() {
                Vec::new()
            } else {
                vec![MapChange {
                    tick: plan.close_tick,
                    world: world_on(closed_grid)?,
                }]
            };
            let closing = run(&changes)?;
            progress();
            Ok(TrialPair {
                plan,
                open: open_out,
                closing,
                shut_in,
            })
        })
        .collect()
}

/// Fraction of trials whose target was localised by each checkpoint.
pub fn accuracy(outcomes: &[&TrialOutcome], checkpoints: usize) -> Vec<f64> {
    let n = outcomes.len().max(1) as f64;
    (0..checkpoints)
        .map(|k| outcomes.iter().map(|o| o.localised[k] as f64).sum::<f64>() / n)
        .collect()
}

/// Runs the experiment.
pub fn run(args: Args) -> Result<(), String> {
    vs_common::create_out_dir(&args.out)?;
    let (map, _) = gridmap::load_map(&args.map).map_err(|e| e.to_string())?;
    let layout = gridmap::layout::load_layout(&args.layout).map_err(|e| e.to_string())?;
    let floor = OfficeFloor::new(
        &map,
        &layout,
        args.cell,
        args.obstacle_fraction,
        &args.start,
    )?;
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
    let baseline = Baseline::train(&args.team, &args.out)?;
    let mut team_args = args.team.clone();
    team_args.bias = 0.0;
    let config = team_args.config(Method::Proposed, args.robots, 1, args.distances.clone())?;
    let trials = args.team.trials_or(1000);
    let bar = vs_common::progress(trials as u64, "office floor");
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
    )?;
    bar.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    let k = config.checkpoints.len();
    let open = accuracy(&pairs.iter().map(|p| &p.open).collect::<Vec<_>>(), k);
    let closing = accuracy(&pairs.iter().map(|p| &p.closing).collect::<Vec<_>>(), k);
    let shut_in = pairs.iter().filter(|p| p.shut_in).count();
    println!(
        "{} robot(s), 1 target (uniform, no prior), {trials} trials, {} of {} room doors close at a random \
         tick in the first half of the budget ({secs:.1} s)",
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
    vs_common::write_csv(&csv, &["distance", "open", "closing"], &rows)?;
    let series = |label: &str, acc: &[f64]| vs_common::Series {
        label: label.to_string(),
        points: config
            .checkpoints
            .iter()
            .copied()
            .zip(acc.iter().copied())
            .collect(),
    };
    let chart = args.out.join("office_accuracy.png");
    vs_common::line_chart(
        &chart,
        &format!(
            "Office floor: {} robot(s), {trials} trials, {} doors closing",
            args.robots, args.close_doors
        ),
        "normalised covered distance",
        "fraction of targets localised",
        &[
            series("doors open", &open),
            series("doors closing", &closing),
        ],
        false,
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
    team_common::visit_heat_map(
        &heat,
        &format!("Office floor: visits over {trials} trials, doors closing (start red)"),
        g,
        &visits,
        &floor.starts(config.robots)?,
        &[],
    )?;
    let path_png = args.out.join("office_path.png");
    if let Some(first) = pairs.first() {
        draw_trial(&path_png, &floor, &floor.starts(config.robots)?, first)?;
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
/// red, the robots' paths from `starts` blue, magenta, … (a dot per cell reached), the starts green dots,
/// the target a red one.
fn draw_trial(
    path: &Path,
    floor: &OfficeFloor,
    starts: &[usize],
    pair: &TrialPair,
) -> Result<(), String> {
    crate::font::register();
    let err = |e: String| format!("{}: {e}", path.display());
    let g = &floor.grid;
    let cell = 20i32;
    let (w, h) = (g.width() as i32, g.height() as i32);
    let root = BitMapBackend::new(path, ((w * cell + 40) as u32, (h * cell + 80) as u32))
        .into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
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
    root.draw(&Text::new(title, (20, 10), ("sans-serif", 16)))
        .map_err(|e| err(e.to_string()))?;
    let centre = |c: usize| {
        let (x, y) = g.coords(c);
        (
            20 + x as i32 * cell + cell / 2,
            50 + (h - 1 - y as i32) * cell + cell / 2,
        )
    };
    let closed: Vec<usize> = pair
        .plan
        .doors
        .iter()
        .flat_map(|&d| floor.doors[d].1.iter().copied())
        .collect();
    for c in 0..g.len() {
        let colour = if closed.contains(&c) {
            RGBColor(220, 30, 30)
        } else if floor.is_door(c) {
            RGBColor(120, 200, 120)
        } else if g.is_blocked(c) {
            RGBColor(90, 90, 90)
        } else {
            RGBColor(245, 245, 245)
        };
        let (px, py) = centre(c);
        root.draw(&Rectangle::new(
            [
                (px - cell / 2, py - cell / 2),
                (px + cell / 2 - 1, py + cell / 2 - 1),
            ],
            colour.filled(),
        ))
        .map_err(|e| err(e.to_string()))?;
    }
    let colours = [BLUE, MAGENTA, CYAN, BLACK];
    for (r, (&from, cells)) in starts.iter().zip(&pair.closing.paths).enumerate() {
        let colour = colours[r % colours.len()];
        let mut points = vec![centre(from)];
        points.extend(cells.iter().map(|&c| centre(c)));
        for &p in &points {
            root.draw(&Circle::new(p, 3, colour.filled()))
                .map_err(|e| err(e.to_string()))?;
        }
        root.draw(&PathElement::new(points, colour))
            .map_err(|e| err(e.to_string()))?;
        root.draw(&Circle::new(centre(from), 6, RGBColor(0, 160, 0).filled()))
            .map_err(|e| err(e.to_string()))?;
    }
    root.draw(&Circle::new(
        centre(pair.plan.target),
        6,
        RGBColor(200, 0, 0).filled(),
    ))
    .map_err(|e| err(e.to_string()))?;
    root.present().map_err(|e| err(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use vsearch::{ConvPolicy, Kernel, TabularPolicy};

    fn floor() -> OfficeFloor {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let (map, _) = gridmap::load_map(&root.join("maps/office_floor.yaml")).unwrap();
        let layout =
            gridmap::layout::load_layout(&root.join("maps/office_floor.layout.yaml")).unwrap();
        OfficeFloor::new(&map, &layout, 1.0, 0.1, "entrance").unwrap()
    }

    /// A world with a hand-made kernel (looks where the belief is): no training in tests.
    fn world_on(grid: SearchGrid) -> Result<World, String> {
        let base = SearchGrid::open(5, 5).unwrap();
        let n = base.len();
        let w: Vec<f64> = (0..n * n)
            .map(|k| (-(base.cell_distance(k / n, k % n).powi(2)) / 0.5).exp())
            .collect();
        let kernel = Kernel::extract(&TabularPolicy::new(&base, w).unwrap(), 3, true).unwrap();
        let policy = ConvPolicy::new(&kernel, &grid).unwrap();
        World::new(grid, team::TEAM_SENSOR, policy).map_err(|e| e.to_string())
    }

    fn config() -> TeamConfig {
        TeamConfig {
            robots: 1,
            targets: 1,
            checkpoints: vec![1.0, 4.0],
            prior: team::PriorSpec {
                bias: 0.0,
                decoys: 0,
            },
            ..TeamConfig::default()
        }
    }

    #[test]
    fn doors_are_free_cells_and_a_closed_door_shuts_its_room() {
        let f = floor();
        assert_eq!((f.grid.width(), f.grid.height()), (48, 15));
        assert_eq!(f.doors.len(), 20);
        assert_eq!(f.closable().len(), 18);
        for (name, cells) in &f.doors {
            assert!(cells.iter().all(|&c| !f.grid.is_blocked(c)), "{name}");
        }
        let reach = |grid: &SearchGrid, x: usize, y: usize| {
            let field =
                DistanceField::new(&Traversability::from_search_grid(grid), f.start).unwrap();
            field.get(grid.index(x, y)).is_finite()
        };
        // office_1 spans x 0..4, y 8..14 m; the map's origin is (-3.5, -0.5): its centre is cell (5, 11).
        assert!(reach(&f.grid, 5, 11));
        let d = f
            .doors
            .iter()
            .position(|(n, _)| n == "office_1_door")
            .unwrap();
        let closed = f.closed(&[d]).unwrap();
        assert!(!reach(&closed, 5, 11));
        assert!(reach(&closed, 9, 11), "office_2 stays open");
        assert!(!f.target_cells(&[f.start]).iter().any(|&c| f.is_door(c)));
    }

    #[test]
    fn same_seed_same_runs_closed_doors_never_entered_once_closed_and_no_change_before() {
        let f = floor();
        let a = run_pairs(&f, &world_on, &config(), 4, 12, 3, || ()).unwrap();
        let b = run_pairs(&f, &world_on, &config(), 4, 12, 3, || ()).unwrap();
        for (p, q) in a.iter().zip(&b) {
            assert_eq!(p.plan, q.plan);
            assert_eq!(p.open, q.open);
            assert_eq!(p.closing, q.closing);
            let closed: Vec<usize> = p
                .plan
                .doors
                .iter()
                .flat_map(|&d| f.doors[d].1.iter().copied())
                .collect();
            let path = &p.closing.paths[0];
            assert!(path.iter().all(|&c| !f.grid.is_blocked(c)));
            let from = p.plan.close_tick.saturating_sub(2);
            if let Some(j) = (from..path.len()).find(|&j| !closed.contains(&path[j])) {
                assert!(
                    path[j..].iter().all(|c| !closed.contains(c)),
                    "trial entered a closed door"
                );
            }
            let open = &p.open.paths[0];
            let ahead = p
                .plan
                .close_tick
                .saturating_sub(1)
                .min(path.len())
                .min(open.len());
            assert_eq!(
                path[..ahead],
                open[..ahead],
                "the runs differ before the doors close"
            );
        }
        assert!(a.iter().any(|p| p.shut_in), "some target is shut in");
        let starts = f.starts(2).unwrap();
        assert_eq!(starts[0], f.start);
        assert_eq!(f.grid.cell_distance(starts[0], starts[1]), 1.0);
        let two = TeamConfig {
            robots: 2,
            ..config()
        };
        for p in run_pairs(&f, &world_on, &two, 4, 4, 3, || ()).unwrap() {
            assert_eq!(p.closing.paths.len(), 2);
            assert!(p
                .closing
                .paths
                .iter()
                .flatten()
                .all(|&c| !f.grid.is_blocked(c)));
        }
    }
}
