//! A simulated RGB-D camera and laser for the simulated robot, pure Rust.
//!
//! A world ([`world`]: a floor layout of `gridmap::layout` extruded by a world file, plus textured objects on
//! furniture) becomes a [`Scene`] of solids; [`Rig::capture`] ray-casts it from a pinhole camera on the robot
//! into an rgb8 image, a depth image in metres with Kinect-like noise and per-pixel ground-truth labels
//! ([`Frame`]), [`cloud::xyzrgb_bytes`] turns a frame into an organised XYZRGB cloud, and [`Rig::scan`] casts
//! the planar laser. All noise is seeded: the same seed and frame number give the same data.

pub mod camera;
pub mod cloud;
pub mod laser;
pub mod noise;
pub mod render;
pub mod scene;
pub mod texture;
pub mod world;

use std::path::PathBuf;

pub use camera::{Intrinsics, Mount};
pub use laser::LaserConfig;
pub use noise::NoiseModel;
pub use render::{Frame, NO_SOLID};
pub use scene::{Scene, Shape, Solid};
pub use world::{Placement, World};

/// What can go wrong loading a world or changing it.
#[derive(Debug, thiserror::Error)]
pub enum RgbdError {
    /// A file could not be read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A file is malformed or its content is inconsistent.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the entry.
        message: String,
    },
    /// A value is out of range; the message names it.
    #[error("{0}")]
    Invalid(String),
    /// A name that the world does not have.
    #[error("unknown {what} {name:?} (known: {})", known.join(", "))]
    Unknown {
        /// `object`, `door` or `furniture`.
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The names there are.
        known: Vec<String>,
    },
}

/// The sensors on the robot: the camera and its mount, the laser, their noise and its seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Rig {
    /// The camera's intrinsics.
    pub intrinsics: Intrinsics,
    /// Where the camera and the laser sit on the base.
    pub mount: Mount,
    /// The laser's beams and range.
    pub laser: LaserConfig,
    /// Noise of both sensors.
    pub noise: NoiseModel,
    /// Seed of all noise.
    pub seed: u64,
}

impl Default for Rig {
    /// A Kinect-like camera and a Hokuyo-like laser on the default mount, seed 0.
    fn default() -> Rig {
        Rig {
            intrinsics: Intrinsics::kinect(),
            mount: Mount::default(),
            laser: LaserConfig::default(),
            noise: NoiseModel::default(),
            seed: 0,
        }
    }
}

impl Rig {
    /// Checks the noise and the laser's configuration.
    pub fn validate(&self) -> Result<(), RgbdError> {
        self.noise.validate()?;
        self.laser.validate()
    }

    /// The camera's frame number `n` with the base at (x, y, yaw) in the map.
    pub fn capture(&self, scene: &Scene, base: (f64, f64, f64), n: u64) -> Frame {
        let pose = self.mount.optical_in_map(base.0, base.1, base.2);
        let mut gauss = noise::Gaussian::new(self.seed, 2 * n);
        render::render(scene, &self.intrinsics, &pose, &self.noise, &mut gauss)
    }

    /// The laser's scan number `n` with the base at (x, y, yaw) in the map.
    pub fn scan(&self, scene: &Scene, base: (f64, f64, f64), n: u64) -> Vec<f32> {
        let pose = camera::base_in_map(base.0, base.1, base.2) * self.mount.base_to_laser();
        let mut gauss = noise::Gaussian::new(self.seed, 2 * n + 1);
        laser::scan(scene, &pose, &self.laser, &self.noise, &mut gauss)
    }
}
