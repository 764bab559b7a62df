//! Paper B's search on live inputs (the `vs_planner` and `grid_camera_sim` nodes' models, tested without
//! ROS): readings as detectors report them and their conversion to search cells ([`Reading`],
//! [`cell_of_place`]), one robot's search over them ([`LiveSearch`]: beliefs, packets, actions chosen as the
//! team simulator chooses them), and a simulated detector that reports by range and bearing
//! ([`GridCamera`]), and the lossy link between teammates ([`Link`], `team_relay`).

mod camera;
mod link;
mod reading;
mod search;

pub use camera::GridCamera;
pub use link::Link;
pub use reading::{
    cell_of_place, nearest_free_cell, range_bearing_of_cell, Place, Reading, Sighting,
};
pub use search::{Answer, LiveSearch, LiveSetup, Observed, Plan};

#[cfg(test)]
mod tests;
