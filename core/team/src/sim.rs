//! The team simulator: R robots search a grid with obstacles for K static targets, sharing beliefs over a
//! link that drops packets, until every target is found or the travel budget is spent.
//!
//! Time runs in ticks. In each tick every robot in turn merges the packets that reached it; when it has no
//! action it chooses one (a target and a goal cell: the VS-POMDP's "move to and analyse cell i"); it moves
//! one cell towards the goal (or stays and looks when it is there); on reaching the goal (and, with a
//! [`TeamConfig::look_interval`], every so many cells on the way) it analyses the scene from its cell for
//! every target, which ends the action: Eq. 3 sampled from the true target cells, with a detection located
//! near the target (`ObservationModel::sample_located`), an absence updating the belief by Eq. 4 and a
//! detection by Eq. 16 made exact (`Belief::update_located`). Then it broadcasts its packet; each teammate
//! receives it with probability CSR. A target is discovered when a robot's belief in some cell exceeds the
//! threshold; it counts as localised when a robot discovered it at its true cell. Accuracy at a normalised
//! covered distance d is the fraction of targets localised by the last tick at which the robots' mean
//! travelled distance was at most d × map side.

use crate::error::{check, Error};
use crate::merge::Sharing;
use crate::packet::GridInfo;
use crate::path::{first_step, neighbours};
use crate::scenario::{PriorSpec, Scenario, World};
use crate::state::{TargetChoice, TeamState};
use crate::world::{ANALYSIS_COST, FOUND_THRESHOLD, LOOK_INTERVAL, TABLE1_DECOYS};
use gridmap::Pose2;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vsearch::{
    discount_by_distance, DistanceField, HotSpotParams, HotSpotPlanner, Observation, Policy,
    Sensed, View,
};

/// How robots choose targets and cells (the rows of the paper's Table 1, and our extended method).
///
/// **Interpretation.** The paper compares "a policy that randomly selects actions and assigns targets to
/// robots" and "a heuristic policy which selects targets and actions based on the grid cell with the largest
/// belief". An action of the VS-POMDP is "move to and analyze grid cell i" (§3.1). All methods share the
/// same sensing protocol (docs/models.md §5.1: an analysis at the end of every action and every
/// [`TeamConfig::look_interval`] cells on the way, each charged [`TeamConfig::analysis_cost`]), belief
/// updates, packets and merging; they differ only in how a robot picks its target and its goal cell, the
/// cell it walks to along the A* path, one cell per tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Method {
    /// A target assigned at random among the undiscovered ones (when the robot has none or its target was
    /// found); the goal a cell drawn uniformly from the free cells the robot can reach (other than its own),
    /// kept until reached.
    Random,
    /// The target whose belief peak is highest (Eq. 15 without distance; the lowest index among ties, so
    /// robots with equal beliefs pick the same target) and the most probable reachable cell of its belief as
    /// goal, ties broken uniformly at random (as the greedy search of `experiment cc-vs-heuristic`). No
    /// motion costs, no regard for teammates beyond the shared beliefs.
    Heuristic,
    /// The paper's method and nothing else: target choice by Eq. 15 with the paper's "additional cost ...
    /// to trade-off distance of travel ... similar to Equation 9" ([`TargetChoice::paper`]: the Eq. 9b
    /// discount with exponent [`HotSpotParams::gamma`]); the goal from the convolutional policy's action
    /// weights (Eq. 7–9′) for that target's belief, discounted by travel distance (Eq. 9b), through the
    /// hot-spot planner (Eq. 10), replanned after every analysis; beliefs merged by Eq. 13–14. Teammates'
    /// poses and targets in the packets are not used: the paper's packets are {B, f, M}.
    Proposed,
    /// Proposed with our extensions, a separate row never compared with the paper's: target choice and
    /// verification by [`TeamConfig::choice`] (a strong travel exponent γ_t, a teammate's target ranked last,
    /// teammates' surroundings down-weighted, verification of belief peaks above
    /// [`TargetChoice::verify_level`] at the best peak cell, [`TeamState::verify_cell`]), and no second look
    /// from the robot's own cell while exploring.
    ProposedExtensions,
}

impl Method {
    /// The paper's three rows, in the order of its Table 1.
    pub const ALL: [Method; 3] = [Method::Random, Method::Heuristic, Method::Proposed];

    /// The paper's rows and the extensions row.
    pub const WITH_EXTENSIONS: [Method; 4] = [
        Method::Random,
        Method::Heuristic,
        Method::Proposed,
        Method::ProposedExtensions,
    ];

    /// The name used in tables and files.
    pub fn name(self) -> &'static str {
        match self {
            Method::Random => "Random",
            Method::Heuristic => "Heuristic",
            Method::Proposed => "Proposed",
            Method::ProposedExtensions => "Proposed + extensions",
        }
    }
}

/// A component of the Proposed methods left out, to see what each contributes (the other ablations of
/// Table 1 are settings: "no merge" is [`Sharing::FlagsOnly`], "CSR 1" is [`TeamConfig::csr`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Ablation {
    /// The method as it is.
    #[default]
    None,
    /// No hot spots: the goal is the reachable cell of the highest Eq. 9b-discounted action weight, not the
    /// first hot spot of the best Eq. 10 path.
    NoHotSpots,
    /// No second look from where the robot stands: its own cell's action weight is set to 0 before the goal
    /// is chosen (what [`Method::ProposedExtensions`] always does).
    NoSecondLook,
}

/// Everything about a team search but the layout.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TeamConfig {
    /// Number of robots R.
    pub robots: usize,
    /// Number of targets K.
    pub targets: usize,
    /// How robots choose targets and cells.
    pub method: Method,
    /// Communication success rate: the probability that a teammate receives a broadcast.
    pub csr: f64,
    /// What packets carry (the paper: the current beliefs).
    pub sharing: Sharing,
    /// Normalised covered distances (mean distance travelled / map side) at which accuracy is recorded,
    /// increasing; the last is the travel budget.
    pub checkpoints: Vec<f64>,
    /// A cell holds a target when its belief exceeds this (default [`FOUND_THRESHOLD`]).
    pub threshold: f64,
    /// `c_stay`: distance charged for a tick in which the robot does not move (it looks again from its
    /// cell): one cell of travel time (docs/models.md §5.1).
    pub look_cost: f64,
    /// `c_a`: distance-equivalent charged for every analysis, the same for every method (default
    /// [`ANALYSIS_COST`]).
    pub analysis_cost: f64,
    /// `k`: a moving robot also analyses the scene after every `look_interval` cells on the way to its goal,
    /// the same for every method (default [`LOOK_INTERVAL`] = 1); 0: only at the end of each action.
    pub look_interval: usize,
    /// The targets' prior.
    pub prior: PriorSpec,
    /// Target choice and verification of [`Method::ProposedExtensions`] ([`Method::Proposed`] uses
    /// [`TargetChoice::paper`]).
    pub choice: TargetChoice,
    /// Hot-spot planning of [`Method::Proposed`] and [`Method::ProposedExtensions`].
    pub hot_spots: HotSpotParams,
    /// A component of [`Method::Proposed`] left out (Table 1's ablation); [`Ablation::None`] by default.
    pub ablation: Ablation,
    /// Action-map decay per tick (1 for static targets).
    pub decay: f64,
    /// Ticks after which a trial stops whatever the distance (a guard for robots that stay put).
    pub max_ticks: usize,
}

impl Default for TeamConfig {
    /// Table 1's setting in the world of docs/models.md §5: 2 robots, 2 targets, CSR 0.5, packets
    /// with the current beliefs, checkpoints 0.5 … 2.0, [`FOUND_THRESHOLD`], [`LOOK_INTERVAL`],
    /// [`ANALYSIS_COST`], prior bumps of 0.2 on the true cell and [`TABLE1_DECOYS`] decoys ([`PriorSpec`]).
    /// The hot-spot planner climbs from 60 seeds and searches the best Eq. 10 path through up to 3 hot
    /// spots (the size of the paper's Fig. 2 example), with the Eq. 9b exponent γ = 1.
    fn default() -> Self {
        TeamConfig {
            robots: 2,
            targets: 2,
            method: Method::Proposed,
            csr: 0.5,
            sharing: Sharing::Current,
            checkpoints: vec![0.5, 1.0, 1.5, 2.0],
            threshold: FOUND_THRESHOLD,
            look_cost: 1.0,
            analysis_cost: ANALYSIS_COST,
            look_interval: LOOK_INTERVAL,
            prior: PriorSpec {
                bias: 0.2,
                decoys: TABLE1_DECOYS,
            },
            choice: TargetChoice::default(),
            hot_spots: HotSpotParams {
                seeds: 60,
                max_hot_spots: 3,
                gamma: 1.0,
            },
            ablation: Ablation::None,
            decay: 1.0,
            max_ticks: 10_000,
        }
    }
}

impl TeamConfig {
    /// Checks the parameters, naming the first out of range.
    pub fn validate(&self) -> Result<(), Error> {
        check(self.robots >= 1, "robots", || "need at least one".into())?;
        check(self.targets >= 1, "targets", || "need at least one".into())?;
        check((0.0..=1.0).contains(&self.csr), "csr", || {
            format!("must be in [0, 1], got {}", self.csr)
        })?;
        check(
            !self.checkpoints.is_empty()
                && self.checkpoints.iter().all(|c| c.is_finite() && *c >= 0.0)
                && self.checkpoints.windows(2).all(|w| w[0] < w[1]),
            "checkpoints",
            || {
                format!(
                    "must be increasing non-negative numbers, got {:?}",
                    self.checkpoints
                )
            },
        )?;
        check(
            self.threshold > 0.0 && self.threshold < 1.0,
            "threshold",
            || format!("must be in (0, 1), got {}", self.threshold),
        )?;
        check(
            self.look_cost.is_finite() && self.look_cost > 0.0,
            "look cost",
            || format!("must be positive, got {}", self.look_cost),
        )?;
        check(
            self.analysis_cost.is_finite() && self.analysis_cost >= 0.0,
            "analysis cost",
            || format!("must be non-negative, got {}", self.analysis_cost),
        )?;
        check(
            self.prior.bias.is_finite() && self.prior.bias >= 0.0,
            "prior bias",
            || format!("must be non-negative, got {}", self.prior.bias),
        )?;
        check(self.decay > 0.0 && self.decay <= 1.0, "decay", || {
            format!("must be in (0, 1], got {}", self.decay)
        })?;
        check(self.max_ticks > 0, "max ticks", || {
            "must be positive".into()
        })?;
        self.choice.validate()?;
        self.hot_spots.validate()?;
        Ok(())
    }
}

/// What happened in one trial.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialOutcome {
    /// Targets localised (discovered at their true cell) by each checkpoint.
    pub localised: Vec<usize>,
    /// Cells each robot stood in after each tick (its start not included).
    pub paths: Vec<Vec<usize>>,
    /// Distance each robot was charged (cells travelled, ticks without a move at `look_cost`, analyses at
    /// `analysis_cost`).
    pub distance: Vec<f64>,
    /// Scene analyses each robot ran.
    pub analyses: Vec<usize>,
    /// How often each robot asked the convolutional policy for action weights.
    pub policy_calls: Vec<usize>,
    /// Ticks at whose end every robot (R ≥ 2) was pursuing the same undiscovered target: Fig. 6's "both
    /// robots chase the same target", measured over the whole trial.
    pub same_target_ticks: usize,
    /// Per target: the cell where it was first discovered, if it was.
    pub discovered_at: Vec<Option<usize>>,
    /// True cell of each target.
    pub targets: Vec<usize>,
    /// Ticks run.
    pub ticks: usize,
}

/// One simulated robot.
struct Robot {
    state: TeamState,
    cell: usize,
    distance: f64,
    goal: Option<usize>,
    since_look: usize,
    analyses: usize,
    policy_calls: usize,
    rng: ChaCha8Rng,
    inbox: Vec<crate::TeamPacket>,
    path: Vec<usize>,
}

/// The seed of stream `stream` of trial seed `seed` (SplitMix64 mixing).
pub fn derive_seed(seed: u64, stream: u64) -> u64 {
    let mut z = seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(stream.wrapping_mul(0xD1B5_4A32_D192_ED03))
        .wrapping_add(0x2545_F491_4F6C_DD1D);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Runs one trial of `scenario`. Each robot draws from its own stream, keyed by `seed` and its start cell,
/// and the link from another, so a robot that receives nothing (CSR = 0) moves and observes exactly as it
/// would searching alone.
pub fn run_trial(
    world: &World,
    config: &TeamConfig,
    scenario: &Scenario,
    seed: u64,
) -> Result<TrialOutcome, Error> {
    run_trial_with_changes(world, config, scenario, seed, &[])
}

/// A change of the map during a trial (doors closing or opening): from tick `tick` on (1-based), robots
/// move, sense and plan on `world` instead.
#[derive(Clone, Debug)]
pub struct MapChange {
    /// The first tick run on the new world. The change waits while a robot stands on a cell that is an
    /// obstacle in the new world (a door closes once nobody is in the doorway).
    pub tick: usize,
    /// The world after the change: same grid size, sensor and policy kind as the trial's.
    pub world: World,
}

/// [`run_trial`] on a map that changes: `changes`, in increasing `tick`, replace the world the robots move,
/// sense and plan on (the simulated detections, each robot's line of sight and A* paths) and make every
/// robot choose a new goal. Beliefs are kept. With no changes it is [`run_trial`], draw for draw.
pub fn run_trial_with_changes(
    world: &World,
    config: &TeamConfig,
    scenario: &Scenario,
    seed: u64,
    changes: &[MapChange],
) -> Result<TrialOutcome, Error> {
    config.validate()?;
    check(
        changes.windows(2).all(|w| w[0].tick <= w[1].tick)
            && changes.iter().all(|c| {
                c.world.grid.width() == world.grid.width()
                    && c.world.grid.height() == world.grid.height()
            }),
        "map changes",
        || "must be in increasing tick order, on grids of the trial's size".into(),
    )?;
    check(
        scenario.robots.len() == config.robots && scenario.targets.len() == config.targets,
        "scenario",
        || {
            format!(
                "{} robots and {} targets, the config has {} and {}",
                scenario.robots.len(),
                scenario.targets.len(),
                config.robots,
                config.targets
            )
        },
    )?;
    let grid = &world.grid;
    let info = GridInfo::of(grid);
    let names: Vec<String> = (0..config.targets).map(|i| format!("target_{i}")).collect();
    let mut robots = scenario
        .robots
        .iter()
        .enumerate()
        .map(|(r, &cell)| {
            Ok(Robot {
                state: TeamState::new(
                    format!("robot_{r}"),
                    grid,
                    info,
                    names.clone(),
                    scenario.priors.clone(),
                    config.decay,
                    r,
                )?
                .with_sharing(config.sharing),
                cell,
                distance: 0.0,
                goal: None,
                since_look: 0,
                analyses: 0,
                policy_calls: 0,
                rng: ChaCha8Rng::seed_from_u64(derive_seed(seed, 1 + cell as u64)),
                inbox: Vec::new(),
                path: Vec::new(),
            })
        })
        .collect::<Result<Vec<_>, Error>>()?;
    let mut link = ChaCha8Rng::seed_from_u64(derive_seed(seed, 0));
    let planner = HotSpotPlanner::new(config.hot_spots)?;
    let side = grid.width().max(grid.height()) as f64;
    let budget = config.checkpoints.last().copied().unwrap_or(0.0) * side;
    let mut localised = vec![0; config.checkpoints.len()];
    let mut discovered_at: Vec<Option<usize>> = vec![None; config.targets];
    let mut correct = vec![false; config.targets];
    let mut same_target_ticks = 0;
    let mut weights = vec![0.0; grid.len()];
    let mut ticks = 0;
    let mut world = world;
    let mut pending = changes;
    let mean_distance =
        |robots: &[Robot]| robots.iter().map(|r| r.distance).sum::<f64>() / robots.len() as f64;
    while ticks < config.max_ticks
        && discovered_at.iter().any(|d| d.is_none())
        && mean_distance(&robots) < budget
    {
        ticks += 1;
        while let Some(change) = pending.first() {
            let doorway_clear = robots.iter().all(|r| !change.world.grid.is_blocked(r.cell));
            if change.tick > ticks || !doorway_clear {
                break;
            }
            world = &change.world;
            for robot in &mut robots {
                robot.state.set_grid(&world.grid)?;
                robot.goal = None;
            }
            pending = &pending[1..];
        }
        for r in 0..robots.len() {
            let mut events = Vec::new();
            let robot = &mut robots[r];
            for p in std::mem::take(&mut robot.inbox) {
                robot.state.receive(&p)?;
            }
            events.extend(robot.state.update_discoveries(config.threshold));
            if !robot.state.all_discovered() {
                step_robot(
                    world,
                    config,
                    &planner,
                    robot,
                    &mut weights,
                    &scenario.targets,
                )?;
                events.extend(robot.state.update_discoveries(config.threshold));
            }
            for &(i, cell) in &events {
                discovered_at[i].get_or_insert(cell);
                correct[i] |= cell == scenario.targets[i];
            }
            let robot = &mut robots[r];
            let (x, y) = grid.cell_centre_world(robot.cell);
            let packet = robot.state.packet(ticks as f64, Pose2 { x, y, yaw: 0.0 });
            for (q, mate) in robots.iter_mut().enumerate() {
                if q != r && config.csr > 0.0 && link.gen::<f64>() < config.csr {
                    mate.inbox.push(packet.clone());
                }
            }
        }
        let first = robots[0].state.current_target();
        if config.robots >= 2
            && first.is_some_and(|t| discovered_at[t].is_none())
            && robots.iter().all(|q| q.state.current_target() == first)
        {
            same_target_ticks += 1;
        }
        let mean = mean_distance(&robots);
        let count = correct.iter().filter(|&&c| c).count();
        for (slot, &c) in localised.iter_mut().zip(&config.checkpoints) {
            if mean <= c * side + 1e-9 {
                *slot = count;
            }
        }
    }
    Ok(TrialOutcome {
        localised,
        paths: robots
            .iter_mut()
            .map(|r| std::mem::take(&mut r.path))
            .collect(),
        distance: robots.iter().map(|r| r.distance).collect(),
        analyses: robots.iter().map(|r| r.analyses).collect(),
        policy_calls: robots.iter().map(|r| r.policy_calls).collect(),
        same_target_ticks,
        discovered_at,
        targets: scenario.targets.clone(),
        ticks,
    })
}

/// One robot's turn: choose an action (target and goal cell) when it has none, move one cell towards the
/// goal (or stay and look again when it is there), and on reaching the goal (or every
/// [`TeamConfig::look_interval`] cells) analyse the scene for every target and update the action map. Every
/// analysis ends the action: the robot chooses anew on its next turn (§3.3: "replan after every
/// observation"), as it does when its target was discovered or the map changed.
fn step_robot(
    world: &World,
    config: &TeamConfig,
    planner: &HotSpotPlanner,
    robot: &mut Robot,
    weights: &mut [f64],
    truth: &[usize],
) -> Result<(), Error> {
    let (grid, trav) = (&world.grid, &world.trav);
    let field = DistanceField::new(trav, robot.cell)?;
    let pursued = robot
        .state
        .current_target()
        .filter(|&t| !robot.state.discovered()[t]);
    let goal = match (robot.goal, pursued) {
        (Some(goal), Some(_)) => goal,
        _ => {
            let rules = Rules {
                world,
                config,
                planner,
            };
            let Some(action) =
                rules.choose_action(&mut robot.state, &mut robot.rng, &field, &[], weights)?
            else {
                return Ok(());
            };
            robot.policy_calls += usize::from(action.policy_called);
            robot.goal = Some(action.goal);
            action.goal
        }
    };
    let next = first_step(grid, trav, &field, goal).unwrap_or(robot.cell);
    robot.distance += if next == robot.cell {
        config.look_cost
    } else {
        neighbours(grid, trav, robot.cell)
            .into_iter()
            .find(|&(n, _)| n == next)
            .map_or(1.0, |(_, step)| step)
    };
    robot.cell = next;
    robot.path.push(next);
    robot.since_look += 1;
    if next != goal && robot.since_look != config.look_interval {
        return Ok(());
    }
    robot.since_look = 0;
    robot.analyses += 1;
    robot.distance += config.analysis_cost;
    // The action ends at its goal; an analysis on the way ends it too for the methods that choose by the
    // belief (§3.3: "replan after every observation"); Random's choice ignores the belief, so its action
    // runs to its goal.
    if next == goal || config.method != Method::Random {
        robot.goal = None;
    }
    let state = &mut robot.state;
    let view = View::at(next);
    for (i, &t) in truth.iter().enumerate() {
        match world.model.sample_located(grid, view, t, &mut robot.rng) {
            Sensed::DetectedAt(at) => {
                state.observe_located(&world.model, view, i, at)?;
            }
            Sensed::Absent => {
                state.observe(&world.model, view, i, Observation::Absent);
            }
        }
    }
    state.record_view(&world.model, view);
    state.decay_action_map();
    Ok(())
}
/// What a robot chooses by: the world it plans on, the team configuration (method, hot-spot planning,
/// target choice) and the hot-spot planner. One way to choose for the simulator and for a live robot
/// ([`crate::live::LiveSearch`]).
pub(crate) struct Rules<'a> {
    /// The map, sensor and policy.
    pub world: &'a World,
    /// The method and its parameters.
    pub config: &'a TeamConfig,
    /// The hot-spot planner of `config.hot_spots`.
    pub planner: &'a HotSpotPlanner,
}

/// A chosen action: the cell to go to and analyse, and the hot spots of the Eq. 10 path it begins (the goal
/// alone for the methods without hot spots).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Action {
    /// The goal cell.
    pub goal: usize,
    /// The hot spots in visiting order, the goal first.
    pub route: Vec<usize>,
    /// True when the convolutional policy was asked for action weights.
    pub policy_called: bool,
}

impl Rules<'_> {
    /// The robot's next action by its method: sets its target in `state` and returns the action (`None`
    /// when no target is left). `field` holds the distances from the robot's cell; cells in `excluded` (goals
    /// the robot could not reach) are never chosen as goals.
    pub(crate) fn choose_action(
        &self,
        state: &mut TeamState,
        rng: &mut ChaCha8Rng,
        field: &DistanceField,
        excluded: &[usize],
        weights: &mut [f64],
    ) -> Result<Option<Action>, Error> {
        let (world, config) = (self.world, self.config);
        let (grid, trav) = (&world.grid, &world.trav);
        let here = field.source();
        let pursued = state.current_target().filter(|&t| !state.discovered()[t]);
        let mut territory = Vec::new();
        let target = match config.method {
            Method::Random => pursued.or_else(|| {
                let open: Vec<usize> = (0..config.targets)
                    .filter(|&t| !state.discovered()[t])
                    .collect();
                open.choose(rng).copied()
            }),
            Method::Heuristic => {
                let peak = |t: usize| state.belief(t).get(state.belief(t).argmax());
                (0..config.targets)
                    .filter(|&t| !state.discovered()[t])
                    .fold(None, |best: Option<usize>, t| match best {
                        Some(b) if peak(b) >= peak(t) => Some(b),
                        _ => Some(t),
                    })
            }
            Method::Proposed => {
                territory = vec![1.0; grid.len()];
                let paper = TargetChoice::paper(config.hot_spots.gamma);
                state.choose_target(trav, field, &territory, &paper)
            }
            Method::ProposedExtensions => {
                territory = state.territory(trav, field, &config.choice)?;
                state.choose_target(trav, field, &territory, &config.choice)
            }
        };
        state.set_current_target(target);
        let Some(target) = target else {
            return Ok(None);
        };
        let allowed = |c: usize| field.get(c).is_finite() && !excluded.contains(&c);
        let single = |goal: usize| Action {
            goal,
            route: vec![goal],
            policy_called: false,
        };
        let action = match config.method {
            Method::Random => {
                let reachable: Vec<usize> = grid
                    .free_cells()
                    .filter(|&c| c != here && allowed(c))
                    .collect();
                single(reachable.choose(rng).copied().unwrap_or(here))
            }
            Method::Heuristic => {
                let b = state.belief(target).probs();
                let (mut best, mut top) = (Vec::new(), 0.0);
                for c in grid.free_cells().filter(|&c| allowed(c)) {
                    if b[c] > top {
                        (best, top) = (vec![c], b[c]);
                    } else if b[c] == top {
                        best.push(c);
                    }
                }
                single(best.choose(rng).copied().unwrap_or(here))
            }
            Method::Proposed => {
                world.policy.action_weights(state.belief(target), weights);
                if config.ablation == Ablation::NoSecondLook {
                    weights[here] = 0.0;
                }
                excluded.iter().for_each(|&c| weights[c] = 0.0);
                self.explore(weights, field, rng)?
            }
            Method::ProposedExtensions => {
                match state
                    .verify_cell(target, field, &territory, &config.choice)
                    .filter(|c| !excluded.contains(c))
                {
                    Some(cell) => single(cell),
                    None => {
                        world.policy.action_weights(state.belief(target), weights);
                        weights
                            .iter_mut()
                            .zip(&territory)
                            .for_each(|(w, t)| *w *= t);
                        // Exploring, a second look from where the robot stands is worth little.
                        weights[here] = 0.0;
                        excluded.iter().for_each(|&c| weights[c] = 0.0);
                        self.explore(weights, field, rng)?
                    }
                }
            }
        };
        Ok(Some(action))
    }

    /// The action from the policy's action `weights`: the best Eq. 10 path through hot spots, or, with
    /// [`Ablation::NoHotSpots`], the reachable cell of the highest Eq. 9b-discounted weight (the lowest index
    /// among ties); the robot's own cell when no reachable cell has weight.
    fn explore(
        &self,
        weights: &[f64],
        field: &DistanceField,
        rng: &mut ChaCha8Rng,
    ) -> Result<Action, Error> {
        let (grid, trav, config) = (&self.world.grid, &self.world.trav, self.config);
        let robot = field.source();
        let route = if config.ablation == Ablation::NoHotSpots {
            let discounted = discount_by_distance(weights, field, config.hot_spots.gamma);
            let best = discounted
                .iter()
                .enumerate()
                .filter(|&(_, &w)| w > 0.0)
                .fold(None, |best: Option<(usize, f64)>, (j, &w)| match best {
                    Some((_, b)) if b >= w => best,
                    _ => Some((j, w)),
                });
            vec![best.map_or(robot, |(j, _)| j)]
        } else {
            let path = self
                .planner
                .plan_with_field(grid, trav, weights, field, rng)?;
            if path.order.is_empty() {
                vec![robot]
            } else {
                path.order
            }
        };
        Ok(Action {
            goal: route[0],
            route,
            policy_called: true,
        })
    }
}
