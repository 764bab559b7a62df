//! Multirobot visual search (paper B §3.5, `shared/spec/models.md` §4): each robot keeps a belief and a
//! discovery flag per target and an action map, broadcasts them over an unreliable link, and merges what it
//! receives; a simulator runs robot teams on grids with obstacles for the paper's Table 1 and Figs. 5–6.
//!
//! - [`TeamState`]: {B_i, f_i} per target (Eq. 11), the action map M (Eq. 12, optionally decaying), the merge
//!   of a teammate's [`TeamPacket`] (Eq. 13 with visit-count trust weights, Eq. 14), stale and invalid packets
//!   refused ([`Receipt`], [`PacketError`]), target choice (Eq. 15) traded off against A* distance.
//! - [`TeamPacket`]: field for field `objsearch_msgs/TeamBelief`, with a compact binary encoding.
//! - [`run_trial`], [`run_trials`]: the team simulator (R robots, K targets, CSR, travel budget, seeded).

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
    TrialOutcome, World,
};
pub use state::{Receipt, TargetChoice, TeamState, Teammate};
