//! Multirobot visual search (paper B §3.5, `shared/spec/models.md` §4): each robot keeps a belief and a
//! discovery flag per target and an action map, broadcasts them over an unreliable link, and merges what it
//! receives; a simulator runs robot teams on grids with obstacles for the paper's Table 1 and Figs. 5–6.
//!
//! - [`TeamState`]: {B_i, f_i} per target (Eq. 11), the action map M (Eq. 12, optionally decaying), the merge
//!   of a teammate's [`TeamPacket`] (Eq. 13 with visit-count trust weights, Eq. 14), stale and invalid packets
//!   refused ([`Receipt`], [`PacketError`]), target choice (Eq. 15) traded off against A* distance.
//! - [`TeamPacket`]: field for field `objsearch_msgs/TeamBelief`, with a compact binary encoding.
//! - [`run_trial`], [`run_trials`]: the team simulator (R robots, K targets, CSR, travel budget, seeded).
//!
//! # How the paper's §4.2 set-up is read (Table 1, Figs. 5–6)
//! - Sensing: vsearch's Eq. 3 defaults (η = 0.9, σ = 1 cell, range 2 cells, β_block = 0.05, false
//!   positives 0.01) both to simulate and to update; every tick a robot analyses the scene from its cell for
//!   every target (targets are distinguishable, observations independent); a miss updates by Eq. 4, a
//!   detection by Eq. 16 at the cell where range and bearing put the target.
//! - Prior ([`PriorSpec`]): Fig. 5's "Gaussian bias (20 %) ... in a 3×3 area around every target" is a 3×3
//!   Gaussian bump of mass 0.2 (relative to the uniform part's 1) on each target's own cell in that target's
//!   belief, then normalised; Table 1's "prior belief was assigned to multiple areas in the map (including
//!   the target location)" adds the same bump on 2 random decoy cells (three areas, one true).
//! - Distance: all robots move at the same speed, one cell per tick (diagonals √2, a look in place costs
//!   one cell); normalised covered distance = the robots' mean travelled distance / map side.
//! - Accuracy: the fraction of targets localised, i.e. discovered (belief > 0.8 in a cell) by some robot
//!   at the true cell, by the last tick within the distance.
//! - Baselines: see [`Method`] (Random: uniformly random reachable goal cells; Heuristic: the most probable
//!   cell of the target with the highest peak). CSR 0.5 in Table 1; CSR = 0 makes every robot search exactly
//!   as it would alone (tested), so "the team with CSR 0" is "independent robots".
//!
//! # Known gap to the paper's Table 1
//! With these sensing constants a target counts as localised only after about six detections near it (σ = 1
//! cell spreads each Eq. 16 update over the neighbours, and the threshold is 0.8), so a robot must dwell
//! near a target; a policy that never dwells (uniformly random goals, as the paper's Random) localises
//! about 0.05 of the targets by distance 2.0 where the paper reports 0.537. The paper's sensing constants
//! are not given; `objsearch experiment team-table1 --sigma … --threshold … --decoys …` measures the
//! sensitivity.

mod error;
mod packet;
mod path;
mod sim;
mod state;

pub use error::{PacketError, TeamError};
pub use packet::{GridInfo, TeamPacket};
pub use path::{first_step, neighbours};
pub use sim::{
    derive_seed, run_trial, run_trials, Method, PriorSpec, Scenario, Summary, TeamConfig,
    TrialOutcome, World, TEAM_SENSOR,
};
pub use state::{Receipt, Sharing, TargetChoice, TeamState, Teammate};
