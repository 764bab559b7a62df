//! Paper B Fig. 8's scenario: one or more robots search a department floor (three labs, 13 offices, a
//! conference room: `maps/office_floor.*`) for one target, with doors that close during a run.
//!
//! [`OfficeFloor`] downsamples the floor's occupancy grid to search cells and finds each door's cells and
//! the start. Each trial ([`run_pairs`]) runs twice on the same target and seed: with every door open, and
//! with K random room doors closing at a random tick in the first half of the travel budget
//! ([`run_trial_with_changes`](crate::run_trial_with_changes)): the robots then sense and replan on the new
//! map, a closed door an obstacle for motion and sight. Both runs are the same, draw for draw, until the
//! doors close, so they differ only by the doors.

use crate::error::check;
use crate::{MapChange, Scenario, TeamConfig, TeamError, TrialOutcome, World};
use gridmap::layout::Layout;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use vsearch::{DistanceField, SearchGrid, SearchGridParams, Traversability};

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
    ) -> Result<Self, TeamError> {
        let params = SearchGridParams {
            cell_size: cell,
            obstacle_fraction,
            ..SearchGridParams::default()
        };
        let grid = SearchGrid::from_occupancy(map, &params)?;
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
            check(!cells.is_empty(), "cell", || {
                format!(
                    "door {} has no free search cell at {cell} m cells (obstacle fraction {obstacle_fraction})",
                    door.name
                )
            })?;
            cells.sort_unstable();
            doors.push((door.name.clone(), cells));
        }
        let waypoint = layout
            .waypoint_named(start)
            .ok_or_else(|| invalid("start", format!("the layout has no waypoint {start}")))?;
        let start_cell = grid
            .cell_at_world(waypoint.at[0], waypoint.at[1])
            .filter(|&c| !grid.is_blocked(c))
            .ok_or_else(|| {
                invalid(
                    "start",
                    format!("waypoint {start} is not on a free search cell"),
                )
            })?;
        // The team simulator moves on unit cells (one move = one cell), so the same cells, unit-sized; free
        // cells the start cannot reach (outside the building) become obstacles: no target is there.
        let unit = SearchGrid::from_blocked(grid.width(), grid.height(), grid.blocked().to_vec())?;
        let field = DistanceField::new(&Traversability::from_search_grid(&unit), start_cell)?;
        let outside: Vec<usize> = unit
            .free_cells()
            .filter(|&c| !field.get(c).is_finite())
            .collect();
        let unit = unit.with_cells_blocked(&outside)?;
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
    pub fn closed(&self, closed: &[usize]) -> Result<SearchGrid, TeamError> {
        let cells: Vec<usize> = closed
            .iter()
            .flat_map(|&d| self.doors[d].1.iter().copied())
            .collect();
        Ok(self.grid.with_cells_blocked(&cells)?)
    }

    /// The start cells of `robots` robots: the start and the free cells nearest to it (not doorways).
    pub fn starts(&self, robots: usize) -> Result<Vec<usize>, TeamError> {
        let field = DistanceField::new(&Traversability::from_search_grid(&self.grid), self.start)?;
        let mut cells: Vec<usize> = self
            .grid
            .free_cells()
            .filter(|&c| !self.is_door(c))
            .collect();
        cells.sort_by(|&a, &b| field.get(a).total_cmp(&field.get(b)).then(a.cmp(&b)));
        check(robots <= cells.len(), "robots", || {
            format!("{robots} robots do not fit on the floor")
        })?;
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

/// Runs `trials` trial pairs in parallel (trial t from [`derive_seed`](crate::derive_seed)`(seed, t)`), calling `progress`
/// after each. `world_on` builds the world (policy) on a grid. Same seed, same pairs.
pub fn run_pairs(
    floor: &OfficeFloor,
    world_on: &(dyn Fn(SearchGrid) -> Result<World, TeamError> + Sync),
    config: &TeamConfig,
    close_doors: usize,
    trials: usize,
    seed: u64,
    progress: impl Fn() + Sync,
) -> Result<Vec<TrialPair>, TeamError> {
    let open = world_on(floor.grid.clone())?;
    let starts = floor.starts(config.robots)?;
    let targets = floor.target_cells(&starts);
    let closable = floor.closable();
    check(close_doors <= closable.len(), "close_doors", || {
        format!(
            "{close_doors} doors to close, but the floor has {} doors that may close",
            closable.len()
        )
    })?;
    let side = floor.grid.width().max(floor.grid.height()) as f64;
    let budget_ticks = (config.checkpoints.last().copied().unwrap_or(0.0) * side) as usize;
    (0..trials as u64)
        .into_par_iter()
        .map(|t| {
            let trial_seed = crate::derive_seed(seed, t);
            let mut rng = ChaCha8Rng::seed_from_u64(trial_seed);
            let plan = plan_trial(&targets, &closable, close_doors, budget_ticks / 2, &mut rng);
            let scenario =
                Scenario::fixed(&open, config, starts.clone(), vec![plan.target], &mut rng)?;
            let run = |changes: &[MapChange]| {
                crate::run_trial_with_changes(&open, config, &scenario, trial_seed, changes)
            };
            let open_out = run(&[])?;
            let closed_grid = floor.closed(&plan.doors)?;
            let trav = Traversability::from_search_grid(&closed_grid);
            let field = DistanceField::new(&trav, floor.start)?;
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

/// An [`TeamError::InvalidParameter`] naming `name`.
fn invalid(name: &'static str, message: String) -> TeamError {
    TeamError::InvalidParameter { name, message }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    use vsearch::{ConvPolicy, Kernel, TabularPolicy};

    fn floor() -> OfficeFloor {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let (map, _) = gridmap::load_map(&root.join("maps/office_floor.yaml")).unwrap();
        let layout =
            gridmap::layout::load_layout(&root.join("maps/office_floor.layout.yaml")).unwrap();
        OfficeFloor::new(&map, &layout, 1.0, 0.1, "entrance").unwrap()
    }

    /// A world with a hand-made kernel (looks where the belief is): no training in tests.
    fn world_on(grid: SearchGrid) -> Result<World, TeamError> {
        let base = SearchGrid::open(5, 5).unwrap();
        let n = base.len();
        let w: Vec<f64> = (0..n * n)
            .map(|k| (-(base.cell_distance(k / n, k % n).powi(2)) / 0.5).exp())
            .collect();
        let kernel = Kernel::extract(&TabularPolicy::new(&base, w).unwrap(), 3, true).unwrap();
        let policy = ConvPolicy::new(&kernel, &grid).unwrap();
        World::new(grid, crate::TEAM_SENSOR, policy)
    }

    fn config() -> TeamConfig {
        TeamConfig {
            robots: 1,
            targets: 1,
            checkpoints: vec![1.0, 4.0],
            prior: crate::PriorSpec {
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
