//! Object search in a house, one room at a time: paper A's semantic map + per-room POMDP-IR.
//!
//! The information flow of paper A's Fig. 1, each module importing only those before it: the semantic map
//! (the `semanticmap` crate: the knowledge base, a ProbLog program plus accumulated, timestamped perception
//! evidence saved to disk after each run → the room model read from it: places, waypoints, objects, volumes,
//! detector rates, occlusion probabilities → what it has learnt about occlusions) → [`model`] (the POMDP-IR:
//! robot waypoint × one location variable per object, solved by the `pomdp` crate's greedy
//! information-reward backup) → [`search`] (the controller: perceive/move in a [`world`] simulator,
//! observations become `seen/4` evidence in the map, the next run starts from the map's posterior) →
//! [`house`] (many rooms: the map ranks rooms, one small POMDP per room, compared with one flat POMDP over
//! the whole house) and [`kitchen`] (paper A's experiments A–D).
//!
//! How the map and the POMDP stay consistent (paper A §IV-B: run 2 starts from run 1's posterior): the map's
//! `seen/4` rules (maps/objects.pl, which maps/kitchen.pl and maps/house.pl consult) encode the same observation model as the POMDP (detector rates of a
//! fresh view, occlusion by a larger object, persistent per viewpoint), and every view of a run becomes
//! `evidence(seen(Object, Viewpoint, Now, Time), true|false)` with `Time` the run's time. At the end of a run
//! (`Now` = `Time`) the map's joint posterior over the object locations equals the controller's final belief
//! (checked by the tests to 1e-9); the next run, `run_interval` later, starts from the map's posterior at its
//! own `Now`, where older evidence counts less according to the object's mobility (the paper's
//! `0.6 + 0.1·e^{-(T1-T2)/(10M)}` form), and with what the map learnt about each view's occlusion
//! ([`semanticmap::KnowledgeBase::hidden_posterior`]).
//!
//!
//! A run is an episode: the controller re-solves the room's POMDP-IR after every new view and stops when its
//! policy says `doNothing`, whose commits are the run's answer (rewarded once; see [`model`]).
//!
//! Commands: `objsearch experiment kitchen --exp a|b|c|d|all [--seed N] [--seeds K] [--run 1|2] [--out DIR]`
//! and `objsearch experiment house [--out DIR]`.

mod error;
pub mod house;
pub mod kitchen;
pub mod model;
pub mod search;
pub mod world;

pub use error::Error;
pub use model::{PlannerConfig, RoomPomdp};
pub use search::{run_room, solve_and_run, PlanCache, RunRecord, StepRecord};
pub use world::{Robot, World};
