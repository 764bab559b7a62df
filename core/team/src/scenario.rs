//! What a team trial is set in: the shared [`World`] (map, sensor, policy), the targets' prior
//! ([`PriorSpec`]) and the robots' and targets' cells ([`Scenario`]).

use crate::error::{check, Error};
use crate::sim::TeamConfig;
use rand::seq::SliceRandom;
use rand::Rng;
use vsearch::{
    Belief, ConvPolicy, DistanceField, Kernel, ObservationModel, SearchGrid, TabularPolicy,
    Traversability,
};

/// The initial belief of every target (the same for every robot).
///
/// **Interpretation** of the paper's §4.2: for Fig. 5, "a Gaussian bias (20 %) was added to initial belief in a
/// 3×3 area around every target — the belief vector was then normalized": each target's belief starts
/// uniform over the free cells (total 1), a 3×3 Gaussian bump (σ = 1 cell, weights e^{−d²/2} on the free cells
/// of the window) of total `bias` (0.2) is added around that target's true cell, and the belief is
/// normalised. Each robot keeps one belief per target, so "every target" is read as "each target's belief
/// around its own target". For Table 1, "prior belief was assigned to multiple areas in the map (including
/// the target location)": the same bump on the true cell and on `decoys` further free cells drawn at random
/// (not the true cell), so the prior points at several areas of which one holds the target. `bias = 0` is the
/// uninformed (uniform) prior.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PriorSpec {
    /// Mass added in each bump, relative to the uniform part's 1 (non-negative).
    pub bias: f64,
    /// Bumps on random free cells besides the one on the target's true cell.
    pub decoys: usize,
}

impl PriorSpec {
    /// The prior with bumps centred on the cells `areas`.
    pub fn belief(&self, grid: &SearchGrid, areas: &[usize]) -> Result<Belief, Error> {
        let u = 1.0 / grid.free_count() as f64;
        let mut values: Vec<f64> = (0..grid.len())
            .map(|j| if grid.is_blocked(j) { 0.0 } else { u })
            .collect();
        for &c in areas {
            let (cx, cy) = grid.coords(c);
            let mut bump = Vec::with_capacity(9);
            for y in cy.saturating_sub(1)..=(cy + 1).min(grid.height() - 1) {
                for x in cx.saturating_sub(1)..=(cx + 1).min(grid.width() - 1) {
                    let j = grid.index(x, y);
                    if !grid.is_blocked(j) {
                        let d2 = grid.cell_distance(j, c).powi(2);
                        bump.push((j, (-d2 / 2.0).exp()));
                    }
                }
            }
            let total: f64 = bump.iter().map(|b| b.1).sum();
            for (j, w) in bump {
                values[j] += self.bias * w / total;
            }
        }
        let sum: f64 = values.iter().sum();
        values.iter_mut().for_each(|v| *v /= sum);
        Ok(Belief::from_prior(grid, values)?)
    }

    /// The priors of targets in cells `targets`: for each, a bump on its cell plus `decoys` bumps on other
    /// free cells drawn from `rng` (one draw per target).
    pub fn priors(
        &self,
        grid: &SearchGrid,
        targets: &[usize],
        rng: &mut impl Rng,
    ) -> Result<Vec<Belief>, Error> {
        targets
            .iter()
            .map(|&t| {
                let others: Vec<usize> = grid.free_cells().filter(|&c| c != t).collect();
                let mut areas = vec![t];
                areas.extend(others.choose_multiple(rng, self.decoys));
                self.belief(grid, &areas)
            })
            .collect()
    }
}

/// The map, sensor and policy every robot shares.
#[derive(Clone, Debug)]
pub struct World {
    /// The search grid (unit cells: one move = one cell).
    pub grid: SearchGrid,
    /// Where robots can drive.
    pub trav: Traversability,
    /// Eq. 3, both for simulating detections and for the robots' belief updates.
    pub model: ObservationModel,
    /// The convolutional policy on `grid`.
    pub policy: ConvPolicy,
}

impl World {
    /// A world on `grid` (robots drive on its free cells).
    pub fn new(
        grid: SearchGrid,
        model: ObservationModel,
        policy: ConvPolicy,
    ) -> Result<Self, Error> {
        model.validate()?;
        let trav = Traversability::from_search_grid(&grid);
        Ok(World {
            grid,
            trav,
            model,
            policy,
        })
    }

    /// A world on `grid` whose policy extends the kernel of side `kernel_side` (odd; at most the map's
    /// size: smaller maps get the largest odd side that fits) extracted from the trained `baseline`, with
    /// rotations (Eq. 7–9′): how every paper-B experiment and the live planner build their policy.
    pub fn from_baseline(
        grid: SearchGrid,
        model: ObservationModel,
        baseline: &TabularPolicy,
        kernel_side: usize,
    ) -> Result<Self, Error> {
        let fit = grid.width().min(grid.height()).min(kernel_side);
        let side = if fit.is_multiple_of(2) { fit - 1 } else { fit };
        let kernel = Kernel::extract(baseline, side.max(1), true)?;
        let policy = ConvPolicy::new(&kernel, &grid)?;
        World::new(grid, model, policy)
    }
}

/// Where robots start and targets are, and the targets' priors.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Start cell of each robot.
    pub robots: Vec<usize>,
    /// True cell of each target.
    pub targets: Vec<usize>,
    /// Prior belief of each target.
    pub priors: Vec<Belief>,
}

impl Scenario {
    /// Distinct random free cells for robots and targets (no two in one cell, all reachable from the first
    /// robot), and priors per `config.prior`.
    pub fn random(world: &World, config: &TeamConfig, rng: &mut impl Rng) -> Result<Self, Error> {
        let free: Vec<usize> = world.grid.free_cells().collect();
        let n = config.robots + config.targets;
        check(free.len() >= n, "robots and targets", || {
            format!("{n} do not fit in {} free cells", free.len())
        })?;
        let first = *free.choose(rng).expect("free cells exist");
        let field = DistanceField::new(&world.trav, first)?;
        let mut reachable: Vec<usize> = free
            .into_iter()
            .filter(|&c| c != first && field.get(c).is_finite())
            .collect();
        check(reachable.len() + 1 >= n, "robots and targets", || {
            format!(
                "{n} do not fit in the {} cells reachable from cell {first}",
                reachable.len() + 1
            )
        })?;
        reachable.shuffle(rng);
        let mut cells = vec![first];
        cells.extend_from_slice(&reachable[..n - 1]);
        let targets = cells.split_off(config.robots);
        let priors = config.prior.priors(&world.grid, &targets, rng)?;
        Ok(Scenario {
            robots: cells,
            targets,
            priors,
        })
    }

    /// A fixed layout with priors per `config.prior` (extra areas drawn from `rng`).
    pub fn fixed(
        world: &World,
        config: &TeamConfig,
        robots: Vec<usize>,
        targets: Vec<usize>,
        rng: &mut impl Rng,
    ) -> Result<Self, Error> {
        let mut cells = robots.clone();
        cells.extend(&targets);
        for (k, &c) in cells.iter().enumerate() {
            world.grid.check_cell(c)?;
            check(world.trav.is_traversable(c), "layout", || {
                format!("cell {c} is an obstacle")
            })?;
            check(!cells[..k].contains(&c), "layout", || {
                format!("cell {c} holds two robots or targets")
            })?;
        }
        let priors = config.prior.priors(&world.grid, &targets, rng)?;
        Ok(Scenario {
            robots,
            targets,
            priors,
        })
    }
}
