//! Grid visual search: the VS-POMDP of paper B §3.1–3.3 (see `shared/spec/models.md` §3), in pure Rust.
//!
//! - [`SearchGrid`]: search cells over an occupancy grid, with line of sight by ray casting.
//! - [`ObservationModel`]: Eq. 3 (β_block when the line of sight is blocked, η·exp(−d²/2σ²) in range and field
//!   of view, p_fp outside); [`Belief`]: Eq. 4 and the Eq. 16 detection-at-a-location update, entropy;
//!   [`ObservationModel::sample_located`] simulates reports ([`Sensed`]) whose detections carry the location
//!   a camera gives them, and [`Belief::update_sensed`] applies Eq. 4 to misses and Eq. 16 to detections.
//! - [`TabularPolicy`] and [`train_baseline`]: the stochastic weight matrix W\[state\]\[action\] of a small map,
//!   optimised for expected entropy reduction by policy gradient.
//! - [`Kernel`], [`ConvPolicy`]: kernel extraction (Eq. 8), default weights (Eq. 9, 9'), policy extension
//!   (Eq. 7) evaluated as a convolution of the belief map, never as an N×N matrix.
//! - [`Traversability`], [`DistanceField`]: 8-connected shortest paths on the occupancy grid with obstacles
//!   inflated by the robot radius; [`discount_by_distance`] (Eq. 9b); [`hot_spots`] and [`best_hot_spot_path`]
//!   (Eq. 10); [`HotSpotPlanner`] ties them together and replans after every observation.
//!
//! Every piece takes cell indices `y * width + x` (row 0 at the bottom, as in `nav_msgs/OccupancyGrid`), so a
//! team of robots can share one grid, one observation model and one policy and keep one [`Belief`] per target.

mod baseline;
mod belief;
mod conv;
mod error;
mod grid;
mod hotspot;
mod motion;
mod policy;
mod sensing;
pub mod trial;

pub use baseline::{train_baseline, TrainConfig, TrainReport};
pub use belief::Belief;
pub use conv::{ConvPolicy, Kernel};
pub use error::Error;
pub use grid::{SearchGrid, SearchGridParams};
pub use hotspot::{
    best_hot_spot_path, hot_spots, path_value, HotSpotParams, HotSpotPath, HotSpotPlanner,
};
pub use motion::{discount_by_distance, DistanceField, Traversability};
pub use policy::{select_action, Policy, Selection, TabularPolicy};
pub use sensing::{Observation, ObservationModel, Sensed, View};
