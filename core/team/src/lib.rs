//! Multirobot visual search (paper B §3.5, `shared/spec/models.md` §4): each robot keeps a belief and a
//! discovery flag per target and an action map, broadcasts them over an unreliable link, and merges what it
//! receives; a simulator runs robot teams on grids with obstacles for the paper's Table 1 and Figs. 5–6.
//!
//! - [`TeamState`]: {B_i, f_i} per target (Eq. 11), the action map M (Eq. 12, optionally decaying), the merge
//!   of a teammate's [`TeamPacket`] (Eq. 13 with visit-count trust weights, Eq. 14), stale and invalid packets
//!   refused ([`Receipt`], [`PacketError`]), target choice (Eq. 15) traded off against A* distance.
//! - [`TeamPacket`]: field for field `objsearch_msgs/TeamBelief`, with a compact binary encoding.
//! - [`run_trial`], [`run_trials`]: the team simulator (R robots, K targets, CSR, travel budget, seeded);
//!   [`run_trial_with_changes`] with doors that close during a trial ([`MapChange`]).
//!
//! # How the paper's §4.2 set-up is read (Table 1, Figs. 5–6)
//! - Sensing: Eq. 3 with the team world's calibrated constants [`TEAM_SENSOR`] (η = 0.96, σ = 6.8 cells,
//!   range 8 cells, 360°, β_block = 0.05, false positives 0.002) both to simulate and to update. An action
//!   is "move to and analyse cell i": a robot analyses the scene at the end of each action
//!   ([`LOOK_INTERVAL`] = 0), for every target (targets are distinguishable, observations independent); a
//!   miss updates by Eq. 4, a detection, located near the target (σ_loc = 0.5 cells), by Eq. 16 made exact
//!   (`vsearch::Belief::update_located`).
//! - Prior ([`PriorSpec`]): Fig. 5's "Gaussian bias (20 %) ... in a 3×3 area around every target" is a 3×3
//!   Gaussian bump of mass 0.2 (relative to the uniform part's 1) on each target's own cell in that target's
//!   belief, then normalised; Table 1's "prior belief was assigned to multiple areas in the map (including
//!   the target location)" adds the same bump on [`TABLE1_DECOYS`] = 4 random decoy cells (five areas, one
//!   true).
//! - Distance: all robots move at the same speed, one cell per tick (diagonals √2, a look in place costs
//!   one cell); normalised covered distance = the robots' mean travelled distance / map side.
//! - Accuracy: the fraction of targets localised, i.e. discovered (belief > [`FOUND_THRESHOLD`] = 0.9 in a
//!   cell) by some robot at the true cell, by the last tick within the distance.
//! - Baselines: see [`Method`] (Random: uniformly random reachable goal cells; Heuristic: the most probable
//!   cell of the target with the highest peak). CSR 0.5 in Table 1; CSR = 0 makes every robot search exactly
//!   as it would alone (tested), so "the team with CSR 0" is "independent robots".
//!
//! # Calibration of the simulated world
//! The paper gives none of its sensing constants (range, σ, η, location noise, found-threshold), nor how
//! often a robot analyses or how many prior areas Table 1 has. They were calibrated on the paper's two
//! baseline rows of Table 1, Random and Heuristic, which depend on no design choice of the Proposed
//! method, by least squares over their eight numbers (seeds 1–3), before Proposed was run with them; see
//! [`TEAM_SENSOR`] for the search, the rounds and `scripts/calibrate-team-world.sh`. The pick leaves, mean
//! of seeds 1–3 at distance 0.5 / 1.0 / 1.5 / 2.0, Random 0.033 / 0.197 / 0.375 / 0.541 and Heuristic
//! 0.088 / 0.346 / 0.571 / 0.763 against the paper's 0.033 / 0.171 / 0.382 / 0.537 and 0.079 / 0.334 /
//! 0.549 / 0.817 (mean squared-gap sum 0.0055).
//!
//! Proposed, in that world (`objsearch experiment team-table1 --seed S`, mean of seeds 1–3): 0.536 / 0.810
//! / 0.938 / 0.964 (the paper 0.153 / 0.544 / 0.825 / 0.957), above the paper and Heuristic at every
//! distance on each seed (lowest at 2.0: 0.961 on seed 1). Its settings were chosen afterwards, on other
//! seeds (11–13): a strong travel discount in target choice and verification ([`TargetChoice::gamma`] = 5),
//! a teammate's target ranked last ([`TargetChoice::teammate_factor`] = 0) by a total precedence order,
//! and verification of belief peaks as soon as the belief is no longer uniform
//! ([`TargetChoice::verify_level`]). 3 % of its targets (Heuristic 3 %, Random 2 %) are declared at a
//! neighbouring cell, after which nobody looks for them again: that caps every row near 0.97.

mod error;
pub mod office;
mod packet;
mod path;
mod sim;
mod state;

pub use error::{PacketError, TeamError};
pub use packet::{GridInfo, TeamPacket};
pub use path::{first_step, neighbours};
pub use sim::{
    derive_seed, run_trial, run_trial_with_changes, run_trials, MapChange, Method, PriorSpec,
    Scenario, Summary, TeamConfig, TrialOutcome, World, FOUND_THRESHOLD, LOOK_INTERVAL,
    TABLE1_DECOYS, TEAM_SENSOR,
};
pub use state::{Receipt, Sharing, TargetChoice, TeamState, Teammate};
