//! The crate's error type.

/// Why the base cannot be set up or cannot take a goal; every variant says what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A [`crate::BaseConfig`] value is out of range (the message names the field and its value).
    #[error("{0}")]
    InvalidConfig(String),
    /// A goal coordinate is NaN or infinite.
    #[error("the goal ({x}, {y}, yaw {yaw}) is not finite")]
    GoalNotFinite {
        /// The goal's x.
        x: f64,
        /// The goal's y.
        y: f64,
        /// The goal's heading.
        yaw: f64,
    },
    /// A goal arrived before any map.
    #[error("no map received yet")]
    NoMap,
    /// No path to the goal on the current map.
    #[error(transparent)]
    Plan(#[from] gridmap::Error),
}
