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
//! - Sensing: Eq. 3 with the team world's calibrated constants [`TEAM_SENSOR`] (η = 0.9, σ = 3 cells,
//!   range 6 cells, 360°, β_block = 0.05, false positives 0.3) both to simulate and to update; every tick
//!   a robot analyses the scene from its cell for every target (targets are distinguishable, observations
//!   independent); a miss updates by Eq. 4, a detection by Eq. 16 at the cell where range and bearing put
//!   the target.
//! - Prior ([`PriorSpec`]): Fig. 5's "Gaussian bias (20 %) ... in a 3×3 area around every target" is a 3×3
//!   Gaussian bump of mass 0.2 (relative to the uniform part's 1) on each target's own cell in that target's
//!   belief, then normalised; Table 1's "prior belief was assigned to multiple areas in the map (including
//!   the target location)" adds the same bump on 2 random decoy cells (three areas, one true).
//! - Distance: all robots move at the same speed, one cell per tick (diagonals √2, a look in place costs
//!   one cell); normalised covered distance = the robots' mean travelled distance / map side.
//! - Accuracy: the fraction of targets localised, i.e. discovered (belief > [`FOUND_THRESHOLD`] = 0.25 in a
//!   cell) by some robot
//!   at the true cell, by the last tick within the distance.
//! - Baselines: see [`Method`] (Random: uniformly random reachable goal cells; Heuristic: the most probable
//!   cell of the target with the highest peak). CSR 0.5 in Table 1; CSR = 0 makes every robot search exactly
//!   as it would alone (tested), so "the team with CSR 0" is "independent robots".
//!
//! # Calibration of the simulated world
//! The paper gives none of its sensing constants (range, σ, η, field of view, found-threshold). They were
//! calibrated on the paper's Random row of Table 1 alone, the row that depends on no design choice of
//! ours, by least squares over its four distances (seeds 1–3), before Heuristic and Proposed were run with
//! them; see [`TEAM_SENSOR`] for the rounds, the fit and `scripts/calibrate-team-sensor.sh`. The best
//! candidate, a noisy sensor that needs many detections, leaves Random 0.040 / 0.219 / 0.378 / 0.476
//! against the paper's 0.033 / 0.171 / 0.382 / 0.537 (mean squared-gap sum 0.0062; the constants before,
//! found by rounds 1–3 alone, 0.0257).
//!
//! Measured once with the calibrated world, not tuned after (`objsearch experiment team-table1 --seed S`,
//! mean of seeds 1–3 at distance 0.5 / 1.0 / 1.5 / 2.0): Random 0.040 / 0.219 / 0.378 / 0.476, Heuristic
//! 0.139 / 0.487 / 0.668 / 0.767, Proposed 0.124 / 0.498 / 0.701 / 0.786 (the paper: 0.033 / 0.171 / 0.382
//! / 0.537, 0.079 / 0.334 / 0.549 / 0.817, 0.153 / 0.544 / 0.825 / 0.957). Proposed (which verifies a belief
//! peak by standing on it, [`TargetChoice::verify_level`]) beats Heuristic from 1.0 on, not at 0.5, and stays
//! below the paper: the calibrated sensor localises a target only to about a cell, and 0.11–0.14 of
//! Proposed's targets (Heuristic 0.10–0.12, Random 0.19) are declared at a neighbouring cell (printed by
//! team-table1), after which nobody looks for them again.

mod error;
mod packet;
mod path;
mod sim;
mod state;

pub use error::{PacketError, TeamError};
pub use packet::{GridInfo, TeamPacket};
pub use path::{first_step, neighbours};
pub use sim::{
    derive_seed, run_trial, run_trial_with_changes, run_trials, MapChange, Method, PriorSpec,
    Scenario, Summary, TeamConfig, TrialOutcome, World, FOUND_THRESHOLD, TEAM_SENSOR,
};
pub use state::{Receipt, Sharing, TargetChoice, TeamState, Teammate};
