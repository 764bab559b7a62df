//! Multirobot visual search (paper B §3.5, docs/models.md §4): each robot keeps a belief and a
//! discovery flag per target and an action map, broadcasts them over an unreliable link, and merges what it
//! receives; a simulator runs robot teams on grids with obstacles for the paper's Table 1 and Figs. 5–6.
//!
//! - [`TeamState`] (`state.rs`): {B_i, f_i} per target (Eq. 11), the action map M (Eq. 12, optionally decaying), the merge
//!   of a teammate's [`TeamPacket`] (Eq. 13 with visit-count trust weights, Eq. 14), stale and invalid packets
//!   refused ([`Receipt`], [`PacketError`]), target choice (Eq. 15) traded off against A* distance.
//! - [`TeamPacket`]: field for field `objsearch_msgs/TeamBelief`, with a compact binary encoding.
//! - [`run_trial`], [`run_trials`]: the team simulator (R robots, K targets, CSR, travel budget, seeded);
//!   [`run_trial_with_changes`] with doors that close during a trial ([`MapChange`]).
//! - [`live`]: the same search on live inputs (readings by range and bearing, packets, maps that change),
//!   the model behind the `vs_planner` node, and the simulated detector of `grid_camera_sim`.
//!
//! # How the paper's §4.2 set-up is read (Table 1, Figs. 5–6)
//! - Sensing (docs/models.md §5): one protocol for every method, an analysis at the end of each
//!   action and every [`LOOK_INTERVAL`] cells on the way, each charged [`ANALYSIS_COST`]; Eq. 3 with the
//!   world's constants ([`SensorWorld`], default [`TEAM_SENSOR`]: range 5 cells, 360°, location noise
//!   growing with range) both to simulate and to update; a miss updates by Eq. 4, a located detection by
//!   Eq. 16 made exact (`vsearch::Belief::update_located`).
//! - The world was fixed by a rule written down (and committed) before the paper's Proposed method ran in
//!   it: from the paper's text and a plausible camera, no constant chosen by looking at Table 1.
//! - Prior ([`PriorSpec`]): Fig. 5's "Gaussian bias (20 %) ... in a 3×3 area around every target" is a 3×3
//!   Gaussian bump of mass 0.2 (relative to the uniform part's 1) on each target's own cell in that target's
//!   belief, then normalised; Table 1's "prior belief was assigned to multiple areas in the map (including
//!   the target location)" adds the same bump on [`TABLE1_DECOYS`] = 2 random decoy cells (three areas, one
//!   true).
//! - Distance: all robots move at the same speed, one cell per tick (diagonals √2, a tick without a move
//!   one cell, every analysis [`ANALYSIS_COST`]); normalised covered distance = the robots' mean charged
//!   distance / map side.
//! - Accuracy: the fraction of targets localised, i.e. discovered (belief > [`FOUND_THRESHOLD`] = 0.8 in a
//!   cell) by some robot at the true cell, by the last tick within the distance.
//! - Methods: see [`Method`]: Random, Heuristic, the paper's Proposed (convolutional policy, Eq. 9b, hot
//!   spots, Eq. 13–15, packets {B, f, M}) and, as a separate row, Proposed + extensions. CSR 0.5 in Table
//!   1; CSR = 0 makes every robot search exactly as it would alone (tested).

mod error;
pub mod live;
mod merge;
pub mod office;
mod packet;
mod path;
mod scenario;
mod sim;
mod state;
mod summary;
mod world;

pub use error::{Error, PacketError};
pub use merge::Sharing;
pub use packet::{GridInfo, TeamPacket};
pub use path::{first_step, neighbours};
pub use scenario::{PriorSpec, Scenario, World};
pub use sim::{
    derive_seed, run_trial, run_trial_with_changes, Ablation, MapChange, Method, TeamConfig,
    TrialOutcome,
};
pub use state::{Receipt, TargetChoice, TeamState, Teammate};
pub use summary::{run_trials, Summary};
pub use world::{
    SensorWorld, ANALYSIS_COST, FOUND_THRESHOLD, LOOK_INTERVAL, TABLE1_DECOYS, TEAM_SENSOR,
};
