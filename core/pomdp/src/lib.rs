#![warn(missing_docs)]
//! Discrete POMDPs for objsearch's planners.
//!
//! - [`model`]: the sparse model ([`Pomdp`]), beliefs and the belief update.
//! - [`cassandra`]: the `.pomdp` text format; [`pomdpx`]: the factored POMDPX (XML) format, flattened.
//! - [`solver`]: an offline point-based solver with lower and upper bounds (SARSOP/HSVI2 style).
//! - [`policy`]: α-vector policies and SARSOP's XML policy format.
//! - [`ir`]: POMDP-IR information-reward actions; [`rho`]: belief-dependent rewards (ρPOMDP).
//! - [`pomcp`]: online Monte-Carlo tree search over a generative model.
//! - [`simulate`]: seeded, parallel policy evaluation.
//! - [`generators`]: Tiger and RockSample(n, k) built in code (for tests and examples).

pub mod cassandra;
pub mod generators;
pub mod ir;
pub mod model;
pub mod policy;
pub mod pomcp;
pub mod pomdpx;
pub mod rho;
pub mod simulate;
pub mod solver;

pub use model::{Belief, ModelError, Pomdp, PomdpSpec};
pub use policy::{AlphaPolicy, AlphaVector};
pub use solver::{backup, point_based_iteration, solve, Clock, Progress, Solution, SolverOptions};
