//! Paper B's single-robot trial (Fig. 4): one robot searches one target on a grid with a travel budget, by
//! the convolutional policy with motion costs and hot-spot paths ([`Method::Cc`]), greedily or at random; the
//! most probable cell is the answer, scored at each budget.
//!
//! **Sensing** (Eq. 16): every method's analyses report detections with their global location, as the
//! paper's camera does (robot pose + range + bearing): [`ObservationModel::sample_located`] and
//! [`Belief::update_sensed`]. With Eq. 3 detections alone, a hit only says "somewhere within range of the
//! analysed cell" (the answer stays on the analysed cell, often not the target's) while a miss near the
//! prior's peak moves the answer off it.
//!
//! **Prior**: uniform plus a Gaussian share centred on a cell drawn from the same Gaussian around the true
//! target, so that the prior is calibrated (centring it on the target would give the answer away).
//!
//! **Distance discount** (Eq. 9b, w' = w / (1 + d)^γ): [`FIG4_GAMMA`] = 2, not the library's default 1. The
//! CC weights are the belief smoothed by a kernel that is almost all centre, so a Gaussian bump of the prior
//! is a bump of w; with γ = 1 the peak of w' stays on the bump's core even from afar, and the robot spends its
//! first looks there. A look at the core is nearly worthless for the score: a miss knocks the most probable
//! cell off the core onto an arbitrary neighbour, while a look one to three cells off the core on the robot's
//! side (a hit pins the target, a miss leaves the core the answer) is worth about ten times as much, and it is
//! reached sooner. γ = 2 moves the peak of w' to that near flank, so CC's first looks come earlier and count.

use crate::{
    select_action, Belief, ConvPolicy, DistanceField, Error, HotSpotParams, HotSpotPlanner, Kernel,
    ObservationModel, Policy, SearchGrid, Selection, Traversability, View,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The exponent γ of the Eq. 9b distance discount in the Fig. 4 trial (see the module documentation).
pub const FIG4_GAMMA: f64 = 2.0;

/// The single-robot search strategies of Fig. 4.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Convolutional policy, Eq. 9b motion costs, hot-spot path (Eq. 10).
    Cc,
    /// Go to the most probable cell (ties broken at random).
    Greedy,
    /// Go to a uniformly drawn reachable cell.
    Random,
}

impl Method {
    /// All methods, in table order.
    pub const ALL: [Method; 3] = [Method::Cc, Method::Greedy, Method::Random];

    /// The name in tables and plots.
    pub fn name(self) -> &'static str {
        match self {
            Method::Cc => "CC",
            Method::Greedy => "greedy",
            Method::Random => "random",
        }
    }
}

/// Everything a trial needs, shared by all trials of an experiment.
pub struct TrialSetup {
    /// The search grid.
    pub grid: SearchGrid,
    /// Where the robot can drive.
    pub trav: Traversability,
    /// Eq. 3.
    pub model: ObservationModel,
    /// The CC policy on `grid`.
    pub cc: ConvPolicy,
    /// The hot-spot planner.
    pub planner: HotSpotPlanner,
    /// Cost of one analysis (cells).
    pub look_cost: f64,
    /// Analyses per trial at most.
    pub max_looks: usize,
    /// Gaussian share of the prior.
    pub prior_share: f64,
    /// Gaussian spread of the prior (cells).
    pub prior_sigma: f64,
}

/// One trial's scores at each budget.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialScores {
    /// Distance (cells) from the most probable cell to the target.
    pub error: Vec<f64>,
    /// Belief-weighted distance to the target, Σ_j B(j) d(j, target).
    pub weighted: Vec<f64>,
    /// Cells analysed within the budget.
    pub looks: Vec<usize>,
}

impl TrialSetup {
    /// The Fig. 4 setup on an open `side`×`side` map from a trained kernel: γ = [`FIG4_GAMMA`], looks cost one
    /// cell, at most 500 looks, prior 70 % uniform + 30 % Gaussian of spread 1.5 cells.
    pub fn open(side: usize, kernel: &Kernel, model: ObservationModel) -> Result<Self, Error> {
        let grid = SearchGrid::open(side, side)?;
        let trav = Traversability::from_search_grid(&grid);
        let cc = ConvPolicy::new(kernel, &grid)?;
        Ok(TrialSetup {
            grid,
            trav,
            model,
            cc,
            planner: HotSpotPlanner::new(HotSpotParams {
                gamma: FIG4_GAMMA,
                ..HotSpotParams::default()
            })?,
            look_cost: 1.0,
            max_looks: 500,
            prior_share: 0.3,
            prior_sigma: 1.5,
        })
    }

    /// One trial of `method`: robot and target placed from `placement_seed` (shared by the methods), actions
    /// and observations from `seed`. Scores are taken just before the first step that would overspend each
    /// budget (budgets in increasing order), or after `max_looks` analyses.
    pub fn run_trial(
        &self,
        method: Method,
        budgets: &[f64],
        placement_seed: u64,
        seed: u64,
    ) -> Result<TrialScores, Error> {
        let grid = &self.grid;
        let mut place = ChaCha8Rng::seed_from_u64(placement_seed);
        let free: Vec<usize> = grid.free_cells().collect();
        let standable: Vec<usize> = free
            .iter()
            .copied()
            .filter(|&c| self.trav.is_traversable(c))
            .collect();
        if standable.is_empty() {
            return Err(Error::InvalidParameter {
                name: "map",
                message: "no cell of the map is traversable for the robot".into(),
            });
        }
        let mut robot = standable[place.gen_range(0..standable.len())];
        let target = free[place.gen_range(0..free.len())];
        let closeness: Vec<f64> = free
            .iter()
            .map(|&c| {
                let d = grid.cell_distance(c, target);
                (-d * d / (2.0 * self.prior_sigma * self.prior_sigma)).exp()
            })
            .collect();
        let centre =
            free[select_action(&closeness, Selection::Sample, &mut place).ok_or_else(|| {
                Error::InvalidParameter {
                    name: "prior_sigma",
                    message: "the prior's Gaussian has no mass".into(),
                }
            })?];
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut belief =
            Belief::uniform_plus_gaussian(grid, centre, self.prior_sigma, self.prior_share)?;
        let mut weights = vec![0.0; grid.len()];
        let mut scores = TrialScores {
            error: Vec::with_capacity(budgets.len()),
            weighted: Vec::with_capacity(budgets.len()),
            looks: Vec::with_capacity(budgets.len()),
        };
        let (mut spent, mut looks) = (0.0, 0usize);
        while scores.error.len() < budgets.len() {
            if looks == self.max_looks {
                let answer = belief.argmax();
                while scores.error.len() < budgets.len() {
                    scores.error.push(grid.cell_distance(answer, target));
                    scores.weighted.push(belief.weighted_distance(grid, target));
                    scores.looks.push(looks);
                }
                break;
            }
            let field = DistanceField::new(&self.trav, robot)?;
            let cell = match method {
                Method::Cc => {
                    self.cc.action_weights(&belief, &mut weights);
                    let path = self
                        .planner
                        .plan_with_field(grid, &self.trav, &weights, &field, &mut rng)?;
                    path.next().unwrap_or(robot)
                }
                Method::Greedy => {
                    // The most probable reachable cell; ties (common: cells never in view keep equal
                    // beliefs) are broken uniformly at random.
                    let mut best: Vec<usize> = Vec::new();
                    let mut top = f64::NEG_INFINITY;
                    for &c in &free {
                        let p = belief.get(c);
                        if !field.get(c).is_finite() || p < top {
                            continue;
                        }
                        if p > top {
                            top = p;
                            best.clear();
                        }
                        best.push(c);
                    }
                    best[rng.gen_range(0..best.len())]
                }
                Method::Random => loop {
                    let c = free[rng.gen_range(0..free.len())];
                    if field.get(c).is_finite() {
                        break c;
                    }
                },
            };
            let cost = field.get(cell) + self.look_cost;
            while scores.error.len() < budgets.len() && spent + cost > budgets[scores.error.len()] {
                let answer = belief.argmax();
                scores.error.push(grid.cell_distance(answer, target));
                scores.weighted.push(belief.weighted_distance(grid, target));
                scores.looks.push(looks);
            }
            spent += cost;
            looks += 1;
            robot = cell;
            let view = View::at(cell);
            let sensed = self.model.sample_located(grid, view, target, &mut rng);
            belief.update_sensed(grid, &self.model, view, sensed)?;
        }
        Ok(scores)
    }
}
