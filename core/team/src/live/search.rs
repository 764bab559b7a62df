//! One robot's search on live inputs: the state behind paper B's `vs_planner` node.

use super::reading::{
    cell_of_place, nearest_free_cell, replacement_cells, unit_cells, Place, Reading,
};
use crate::error::{Error, PacketError};
use crate::packet::{GridInfo, TeamPacket};
use crate::scenario::World;
use crate::sim::{Rules, TeamConfig};
use crate::state::{Receipt, TeamState};
use gridmap::{OccupancyGrid, Pose2};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use vsearch::{
    Belief, DistanceField, HotSpotPlanner, Observation, ObservationModel, SearchGrid,
    SearchGridParams, TabularPolicy, Traversability, View,
};

/// What a live search is set up with (the node's parameters).
#[derive(Clone, Debug)]
pub struct LiveSetup {
    /// This robot's id in its packets.
    pub robot_id: String,
    /// The target names (detections are matched to them by instance id or class).
    pub targets: Vec<String>,
    /// How map cells become search cells.
    pub grid: SearchGridParams,
    /// Eq. 3, for the belief updates (in search cells).
    pub model: ObservationModel,
    /// Method, found threshold, hot-spot planning, target choice, action-map decay; `robots` and `targets`
    /// are set from this setup, the fields that only trials use (CSR, checkpoints, costs) are not read.
    pub config: TeamConfig,
    /// Side of the kernel extracted from the baseline policy (odd).
    pub kernel_side: usize,
    /// This robot's index in its team (the tie-break of target choice).
    pub preference: usize,
    /// Seed of the hot-spot planner's hill climbing.
    pub seed: u64,
}

/// The next action: a target, the goal cell and the Eq. 10 path of hot spots that begins with it.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The target pursued (index into the targets).
    pub target: usize,
    /// The cell to go to and analyse.
    pub goal: usize,
    /// The robot's cell when it planned.
    pub from: usize,
    /// The hot spots in visiting order, `goal` first.
    pub route: Vec<usize>,
}

/// What one reading did.
#[derive(Clone, Debug, PartialEq)]
pub struct Observed {
    /// The cell analysed (the sensor's).
    pub view: usize,
    /// Targets this reading made discovered (index, cell).
    pub discovered: Vec<(usize, usize)>,
    /// Parts of the reading that were not used, and why (unknown names, unusable locations).
    pub ignored: Vec<String>,
}

/// One target's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Answer {
    /// The target's name.
    pub name: String,
    /// True when it is discovered (its belief passed the threshold here or at a teammate).
    pub found: bool,
    /// The cell: where this robot discovered it, else its most probable cell.
    pub cell: usize,
    /// The belief in that cell.
    pub confidence: f64,
}

/// One robot's grid search on live inputs (paper B §3, Fig. 10's `vs_planner`): a belief and discovery flag
/// per target over the map's search cells ([`TeamState`]), updated by readings (Eq. 4 for a target searched
/// and not seen, Eq. 16 for a located detection, Eq. 4 with o = present for one without location) and
/// teammates' packets (Eq. 13, 14); actions chosen exactly as the team simulator chooses them
/// (convolutional policy, Eq. 9b motion costs on A* distances, hot spots and the Eq. 10 path, Eq. 15 target
/// choice), replanned after every reading, on a new map and when a goal could not be reached.
///
/// The search area is the free search cells the robot's start reaches on the first map (as the office
/// experiment's floor): cells outside it (beyond the building's walls) are obstacles for good. A new map
/// (a door closed or opened) keeps the beliefs; a goal the robot could not reach is not chosen again until
/// the next map.
pub struct LiveSearch {
    params: SearchGridParams,
    info: GridInfo,
    /// The map's search cells (geometry in metres), the cells outside the search area obstacles.
    geometry: SearchGrid,
    /// Cells outside the search area.
    outside: Vec<usize>,
    world: World,
    config: TeamConfig,
    planner: HotSpotPlanner,
    state: TeamState,
    rng: ChaCha8Rng,
    weights: Vec<f64>,
    unreachable: Vec<usize>,
    found_at: Vec<Option<usize>>,
    analyses: usize,
}

impl LiveSearch {
    /// Starts a search on `map` with the robot at `start` (map frame), the policy extended from the trained
    /// `baseline`, every target's prior uniform over the search area.
    pub fn new(
        setup: LiveSetup,
        baseline: &TabularPolicy,
        map: &OccupancyGrid,
        start: (f64, f64),
    ) -> Result<Self, Error> {
        let mut config = setup.config;
        config.robots = 1;
        config.targets = setup.targets.len();
        config.validate()?;
        setup.model.validate()?;
        let geometry = SearchGrid::from_occupancy(map, &setup.grid)?;
        let start_cell = nearest_free_cell(&geometry, start.0, start.1).ok_or_else(|| {
            Error::InvalidParameter {
                name: "start",
                message: format!("({}, {}) is outside the map", start.0, start.1),
            }
        })?;
        let unit = unit_cells(&geometry)?;
        let field = DistanceField::new(&Traversability::from_search_grid(&unit), start_cell)?;
        let outside: Vec<usize> = unit
            .free_cells()
            .filter(|&c| !field.get(c).is_finite())
            .collect();
        let geometry = geometry.with_cells_blocked(&outside)?;
        let grid = unit_cells(&geometry)?;
        let world = World::from_baseline(grid, setup.model, baseline, setup.kernel_side)?;
        let info = GridInfo::of(&geometry);
        let priors = vec![Belief::uniform(&world.grid); config.targets];
        let state = TeamState::new(
            setup.robot_id,
            &world.grid,
            info,
            setup.targets,
            priors,
            config.decay,
            setup.preference,
        )?
        .with_sharing(config.sharing);
        Ok(LiveSearch {
            params: setup.grid,
            info,
            outside,
            weights: vec![0.0; world.grid.len()],
            world,
            planner: HotSpotPlanner::new(config.hot_spots)?,
            found_at: vec![None; config.targets],
            config,
            state,
            rng: ChaCha8Rng::seed_from_u64(setup.seed),
            unreachable: Vec::new(),
            analyses: 0,
            geometry,
        })
    }

    /// Takes a new map (a door closed or opened): motion, sight and policy follow it, beliefs are kept,
    /// goals found unreachable may be chosen again. Fails, changing nothing, for a map whose search grid
    /// has another size.
    pub fn set_map(&mut self, map: &OccupancyGrid) -> Result<(), Error> {
        let geometry = replacement_cells(map, &self.params, &self.geometry)?;
        let geometry = geometry.with_cells_blocked(&self.outside)?;
        let grid = unit_cells(&geometry)?;
        let mut policy = self.world.policy.clone();
        policy.set_map(&grid)?;
        let world = World::new(grid, self.world.model, policy)?;
        self.state.set_grid(&world.grid)?;
        self.world = world;
        self.geometry = geometry;
        self.unreachable.clear();
        Ok(())
    }

    /// Applies one reading to every target's belief, counts the view in the action map and flags the
    /// targets it makes discovered. Fails, changing nothing, when the sensor is outside the map.
    pub fn observe(&mut self, reading: &Reading) -> Result<Observed, Error> {
        let s = reading.sensor;
        let cell =
            nearest_free_cell(&self.geometry, s.x, s.y).ok_or_else(|| Error::InvalidParameter {
                name: "sensor pose",
                message: format!("({}, {}) is not on the search grid", s.x, s.y),
            })?;
        let view = View {
            cell,
            heading: if s.yaw.is_finite() { s.yaw } else { 0.0 },
        };
        let model = self.world.model;
        let mut ignored = Vec::new();
        for sighting in &reading.sightings {
            if !self.state.targets().contains(&sighting.name) {
                ignored.push(format!("{} is not a target", sighting.name));
            }
        }
        let names = self.state.targets().to_vec();
        for (i, name) in names.iter().enumerate() {
            let seen: Vec<Place> = reading
                .sightings
                .iter()
                .filter(|d| &d.name == name)
                .map(|d| d.place)
                .collect();
            if seen.is_empty() {
                if reading.searched.contains(name) {
                    self.state.observe(&model, view, i, Observation::Absent);
                }
                continue;
            }
            for place in seen {
                match cell_of_place(&self.geometry, s, place) {
                    Ok(Some(at)) => {
                        self.state.observe_located(&model, view, i, at)?;
                    }
                    Ok(None) => {
                        self.state.observe(&model, view, i, Observation::Present);
                    }
                    Err(why) => ignored.push(format!("detection of {name}: {why}")),
                }
            }
        }
        self.state.record_view(&model, view);
        self.state.decay_action_map();
        self.analyses += 1;
        let discovered = self.state.update_discoveries(self.config.threshold);
        for &(i, c) in &discovered {
            self.found_at[i] = Some(c);
        }
        Ok(Observed {
            view: cell,
            discovered,
            ignored,
        })
    }

    /// The next action from the robot's position `robot` (map frame), or `None` when every target is
    /// discovered. Fails when the position is outside the map.
    pub fn plan(&mut self, robot: (f64, f64)) -> Result<Option<Plan>, Error> {
        let from = nearest_free_cell(&self.geometry, robot.0, robot.1).ok_or_else(|| {
            Error::InvalidParameter {
                name: "robot pose",
                message: format!("({}, {}) is not on the search grid", robot.0, robot.1),
            }
        })?;
        if self.state.all_discovered() {
            return Ok(None);
        }
        let field = DistanceField::new(&self.world.trav, from)?;
        let rules = Rules {
            world: &self.world,
            config: &self.config,
            planner: &self.planner,
        };
        let action = rules.choose_action(
            &mut self.state,
            &mut self.rng,
            &field,
            &self.unreachable,
            &mut self.weights,
        )?;
        Ok(action.and_then(|a| {
            Some(Plan {
                target: self.state.current_target()?,
                goal: a.goal,
                from,
                route: a.route,
            })
        }))
    }

    /// Records that the robot could not reach `cell` (the base reported not arrived or rejected): it is not
    /// chosen again until the next map.
    pub fn goal_failed(&mut self, cell: usize) {
        if cell < self.world.grid.len() && !self.unreachable.contains(&cell) {
            self.unreachable.push(cell);
        }
    }

    /// Merges a teammate's packet (Eq. 13, 14) and flags what it makes discovered; a bad or stale packet
    /// changes nothing (see [`TeamState::receive`]).
    pub fn receive(&mut self, packet: &TeamPacket) -> Result<Receipt, PacketError> {
        let receipt = self.state.receive(packet)?;
        self.state.update_discoveries(self.config.threshold);
        Ok(receipt)
    }

    /// This robot's packet now (stamp in seconds, the robot at `pose`), the next sequence number.
    pub fn packet(&mut self, stamp: f64, pose: Pose2) -> TeamPacket {
        self.state.packet(stamp, pose)
    }

    /// Target `i`'s belief as a heat map, one value per cell: −1 (unknown) on obstacles, else
    /// round(100 · B(j) / max B) (0 everywhere when the belief holds no mass).
    pub fn heat_map(&self, i: usize) -> Vec<i8> {
        let b = self.state.belief(i).probs();
        let top = b.iter().copied().fold(0.0, f64::max);
        b.iter()
            .enumerate()
            .map(|(j, &p)| {
                if self.world.grid.is_blocked(j) {
                    -1
                } else if top > 0.0 {
                    (100.0 * p / top).round() as i8
                } else {
                    0
                }
            })
            .collect()
    }

    /// Every target's answer now.
    pub fn answers(&self) -> Vec<Answer> {
        (0..self.state.targets().len())
            .map(|i| {
                let b = self.state.belief(i);
                let cell = self.found_at[i].unwrap_or_else(|| b.argmax());
                Answer {
                    name: self.state.targets()[i].clone(),
                    found: self.state.discovered()[i],
                    cell,
                    confidence: b.get(cell),
                }
            })
            .collect()
    }

    /// True when every target is discovered.
    pub fn all_found(&self) -> bool {
        self.state.all_discovered()
    }

    /// The grid's geometry as packets and heat maps carry it.
    pub fn grid_info(&self) -> GridInfo {
        self.info
    }

    /// The centre of cell `c` in the map frame.
    pub fn cell_centre(&self, c: usize) -> (f64, f64) {
        self.geometry.cell_centre_world(c)
    }

    /// The team state (beliefs, flags, action map, teammates).
    pub fn state(&self) -> &TeamState {
        &self.state
    }

    /// Readings applied so far.
    pub fn analyses(&self) -> usize {
        self.analyses
    }
}
