//! Paper A's semantic map (§III-B), without the planner: what the house is and what perception has shown.
//!
//! The pipeline, each module importing only those before it: `inference` (the knowledge base's ProbLog engine,
//! kept between questions and updated incrementally) → [`kb`] (the knowledge base: a ProbLog program
//! plus accumulated, timestamped perception evidence, saved to disk after each change) → [`room`] (a room
//! model read from the map: places, waypoints, objects, volumes, detector rates, occlusion probabilities) →
//! [`occlusion`] (what the map has learnt about which view hides which object, [`HiddenBelief`]) and
//! [`live`] (the map as a long-running service, what the `semantic_map` ROS node wraps).
//!
//! The per-room POMDP that plans with this map is the `roomsearch` crate; this crate does not depend on it
//! or on the `pomdp` crate.

#![warn(missing_docs)]

mod error;
mod inference;
pub mod kb;
pub mod live;
pub mod occlusion;
pub mod reading;
pub mod room;

pub use error::Error;
pub use kb::{read_map, KnowledgeBase, Observation};
pub use live::{LiveMap, Marginal};
pub use occlusion::HiddenBelief;
pub use reading::{resolve, ObjectClasses, Resolved, Sighting};
pub use room::{RoomModel, SoughtObject, Waypoint};
