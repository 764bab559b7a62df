//! The simulated robot base behind objsearch's simulator node (`nodes/base_sim`), in pure Rust.
//!
//! [`Base`] is a differential-drive base on an occupancy grid that plans to a goal pose and drives there
//! (what `move_base` plus a robot would do); [`GoalTracker`] keeps the actionlib bookkeeping of the
//! `move_base` action: which goal is active, how each one ended, what the status list shows.

mod action;
mod base;
mod error;

pub use action::{Goal, GoalState, GoalTracker};
pub use base::{wrap, Base, BaseConfig, GoalEnd};
pub use error::Error;
