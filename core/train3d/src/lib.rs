//! Training views and evaluation scenes for 3D object recognition, rendered by `rgbdsim` (pure Rust).
//!
//! [`views::object_model`] renders one solid alone from a ring of viewpoints without noise and merges the views
//! into a point model in the solid's own frame (centre at the origin, +z up): the shapes the simulator draws
//! are the shapes the recogniser learns. [`scenes::table_scene`] renders a seeded table-top scene with the
//! targets, clutter and occlusion through the robot's camera, with Kinect-like noise, and says where each
//! target is and how much of it is visible.

pub mod scenes;
pub mod views;
