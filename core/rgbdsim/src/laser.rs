//! The simulated planar laser: rays in the horizontal plane of the laser's frame, cast against every solid
//! (walls, closed doors, furniture, and objects if they reach the laser's height).

use nalgebra::{Isometry3, Point3, Vector3};

use crate::noise::{Gaussian, NoiseModel};
use crate::scene::{first_hit, Scene};
use crate::RgbdError;

/// The laser's beams and range limits (sensor_msgs/LaserScan's fields).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaserConfig {
    /// Angle of the first beam (rad, counter-clockwise from the laser's +x).
    pub angle_min: f64,
    /// Angle of the last beam (rad).
    pub angle_max: f64,
    /// Number of beams (at least 2).
    pub beams: usize,
    /// Nearest reading (m).
    pub range_min: f64,
    /// Farthest reading (m).
    pub range_max: f64,
}

impl Default for LaserConfig {
    /// A Hokuyo URG-04LX-like scanner: 240° in 0.36° steps, 0.02–5.6 m.
    fn default() -> LaserConfig {
        LaserConfig {
            angle_min: -120f64.to_radians(),
            angle_max: 120f64.to_radians(),
            beams: 667,
            range_min: 0.02,
            range_max: 5.6,
        }
    }
}

impl LaserConfig {
    /// Checks the beams and the range limits; the error names the bad value.
    pub fn validate(&self) -> Result<(), RgbdError> {
        if self.beams < 2 || self.beams > 100_000 {
            return Err(RgbdError::Invalid(format!(
                "laser beams must be 2 to 100000, got {}",
                self.beams
            )));
        }
        if !(self.angle_min.is_finite()
            && self.angle_max.is_finite()
            && self.angle_min < self.angle_max
            && self.angle_max - self.angle_min <= std::f64::consts::TAU)
        {
            return Err(RgbdError::Invalid(format!(
                "laser angles [{}, {}] must be finite, increasing and span at most 2π",
                self.angle_min, self.angle_max
            )));
        }
        if !(self.range_min.is_finite()
            && self.range_min >= 0.0
            && self.range_max > self.range_min
            && self.range_max.is_finite())
        {
            return Err(RgbdError::Invalid(format!(
                "laser range [{}, {}] must be finite with 0 <= min < max",
                self.range_min, self.range_max
            )));
        }
        Ok(())
    }

    /// The angle between neighbouring beams (rad).
    pub fn angle_increment(&self) -> f64 {
        (self.angle_max - self.angle_min) / (self.beams - 1) as f64
    }
}

/// One scan from a laser at `laser_in_map` (map ← laser): a range per beam, with Gaussian noise; +∞ where no
/// surface is within `range_max`, −∞ where the surface is nearer than `range_min` (REP 117).
pub fn scan(
    scene: &Scene,
    laser_in_map: &Isometry3<f64>,
    config: &LaserConfig,
    noise: &NoiseModel,
    gauss: &mut Gaussian,
) -> Vec<f32> {
    let origin = laser_in_map * Point3::origin();
    (0..config.beams)
        .map(|i| {
            let a = config.angle_min + i as f64 * config.angle_increment();
            let dir = laser_in_map * Vector3::new(a.cos(), a.sin(), 0.0);
            match first_hit(scene, &origin, &dir, config.range_max) {
                None => f32::INFINITY,
                Some((_, t)) if t < config.range_min => f32::NEG_INFINITY,
                Some((_, t)) => {
                    let r = t + noise.laser_sigma * gauss.sample() as f64;
                    r.clamp(config.range_min, config.range_max) as f32
                }
            }
        })
        .collect()
}
