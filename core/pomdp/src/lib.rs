#![warn(missing_docs)]
//! Discrete POMDPs for objsearch's planners.
//!
//! The pipeline, each module importing only those before it: [`belief`] (beliefs) and `error` ([`Error`])
//! → [`info_variable`] (POMDP-IR variables) and [`belief_reward`] (ρPOMDP belief-dependent rewards), the
//! data of the two reward extensions → [`model`] (the sparse model [`Pomdp`] and the belief update) → its
//! readers ([`cassandra`]: the `.pomdp` text format; [`pomdpx`]: the factored POMDPX XML format,
//! flattened; [`generators`]: Tiger and RockSample(n, k) built in code) and [`policy`] (α-vector policies
//! and SARSOP's XML policy format) → [`ir`] (POMDP-IR joint actions over a model and a policy), [`solver`]
//! (an offline point-based solver with lower and upper bounds, SARSOP/HSVI2 style, handling both reward
//! extensions inside its backups), [`pomcp`] (online Monte-Carlo tree search over a generative model) and
//! [`simulate`] (seeded, parallel policy evaluation).

pub mod belief;
pub mod belief_reward;
pub mod cassandra;
mod error;
pub mod generators;
pub mod info_variable;
pub mod ir;
pub mod model;
pub mod policy;
pub mod pomcp;
pub mod pomdpx;
pub mod simulate;
pub mod solver;

pub use belief::Belief;
pub use belief_reward::BeliefReward;
pub use error::{Error, ParseError};
pub use info_variable::InfoVariable;
pub use model::{Pomdp, PomdpSpec};
pub use policy::{AlphaPolicy, AlphaVector};
pub use solver::{backup, point_based_iteration, solve, Clock, Progress, Solution, SolverOptions};
