//! Kinect-like sensor noise, seeded: depth noise whose standard deviation grows with the square of the depth
//! (Nguyen, Izadi & Lovell 2012: σ(z) = 1.2 mm + 1.9 mm · (z − 0.4 m)² for a Kinect v1), no reading nearer
//! than the minimum or beyond the maximum range, holes on the far side of depth edges (where the projector's
//! pattern is shadowed), Gaussian image noise, and Gaussian laser range noise.

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::RgbdError;

/// The noise and range limits of the simulated sensors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseModel {
    /// Depth noise at 0.4 m (m).
    pub depth_sigma_base: f64,
    /// Growth of the depth noise with (z − 0.4 m)² (1/m).
    pub depth_sigma_quadratic: f64,
    /// Nearest valid depth (m); nearer pixels are NaN.
    pub min_depth: f64,
    /// Farthest valid depth (m); farther pixels are NaN.
    pub max_depth: f64,
    /// A pixel is a hole when a 4-neighbour is nearer by more than this fraction of its depth.
    pub edge_jump_ratio: f64,
    /// Image noise per channel (0–255 scale).
    pub rgb_sigma: f64,
    /// Laser range noise (m).
    pub laser_sigma: f64,
}

impl Default for NoiseModel {
    /// A Kinect v1 and a Hokuyo-like laser.
    fn default() -> NoiseModel {
        NoiseModel {
            depth_sigma_base: 0.0012,
            depth_sigma_quadratic: 0.0019,
            min_depth: 0.45,
            max_depth: 5.0,
            edge_jump_ratio: 0.04,
            rgb_sigma: 3.0,
            laser_sigma: 0.01,
        }
    }
}

impl NoiseModel {
    /// No noise and no edge holes (the range limits stay): the exact geometry, for tests and ground truth.
    pub fn exact() -> NoiseModel {
        NoiseModel {
            depth_sigma_base: 0.0,
            depth_sigma_quadratic: 0.0,
            edge_jump_ratio: f64::INFINITY,
            rgb_sigma: 0.0,
            laser_sigma: 0.0,
            ..NoiseModel::default()
        }
    }

    /// Checks that every value is usable; the error names the first bad one.
    pub fn validate(&self) -> Result<(), RgbdError> {
        let non_negative = [
            ("depth_sigma_base", self.depth_sigma_base),
            ("depth_sigma_quadratic", self.depth_sigma_quadratic),
            ("rgb_sigma", self.rgb_sigma),
            ("laser_sigma", self.laser_sigma),
            ("min_depth", self.min_depth),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(RgbdError::Invalid(format!(
                    "noise {name} must be a non-negative number, got {v}"
                )));
            }
        }
        if !(self.max_depth.is_finite() && self.max_depth > self.min_depth) {
            return Err(RgbdError::Invalid(format!(
                "noise max_depth {} must be finite and beyond min_depth {}",
                self.max_depth, self.min_depth
            )));
        }
        if self.edge_jump_ratio.is_nan() || self.edge_jump_ratio <= 0.0 {
            return Err(RgbdError::Invalid(format!(
                "noise edge_jump_ratio must be positive (infinity: no holes), got {}",
                self.edge_jump_ratio
            )));
        }
        Ok(())
    }

    /// The depth noise's standard deviation at depth `z` (m).
    pub fn depth_sigma(&self, z: f64) -> f64 {
        self.depth_sigma_base + self.depth_sigma_quadratic * (z - 0.4) * (z - 0.4)
    }
}

/// Number of entries of the standard normal quantile table the noise draws from.
const TABLE: usize = 1 << 14;

/// A fast, reproducible source of standard normal samples: a seeded ChaCha8 stream indexes a table of the
/// normal distribution's quantiles at (i + ½)/N (exact to the table's resolution; tails beyond ±3.9σ are cut).
pub struct Gaussian {
    rng: ChaCha8Rng,
    table: Vec<f32>,
    bits: u64,
    left: u32,
}

impl Gaussian {
    /// The samples of stream `stream` (e.g. a frame number) of seed `seed`: the same pair, the same samples.
    pub fn new(seed: u64, stream: u64) -> Gaussian {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        let table = (0..TABLE)
            .map(|i| normal_quantile((i as f64 + 0.5) / TABLE as f64) as f32)
            .collect();
        Gaussian {
            rng,
            table,
            bits: 0,
            left: 0,
        }
    }

    /// The next standard normal sample.
    #[inline]
    pub fn sample(&mut self) -> f32 {
        if self.left == 0 {
            self.bits = self.rng.next_u64();
            self.left = 4;
        }
        let i = (self.bits & (TABLE as u64 - 1)) as usize;
        self.bits >>= 16;
        self.left -= 1;
        self.table[i]
    }
}

/// The standard normal quantile function (Acklam's rational approximation, relative error < 1.2e-9).
fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.383_577_518_672_69e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996,
        3.754408661907416,
    ];
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < 0.02425 {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - 0.02425 {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_samples_have_zero_mean_unit_variance_and_repeat_per_seed() {
        let mut g = Gaussian::new(7, 3);
        let xs: Vec<f64> = (0..200_000).map(|_| g.sample() as f64).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "variance {var}");
        let mut again = Gaussian::new(7, 3);
        assert!(xs[..100].iter().all(|&x| x == again.sample() as f64));
        let mut other = Gaussian::new(7, 4);
        assert!(xs[..100].iter().any(|&x| x != other.sample() as f64));
    }

    #[test]
    fn depth_noise_grows_with_depth_squared_and_bad_values_are_named() {
        let n = NoiseModel::default();
        assert!((n.depth_sigma(0.4) - 0.0012).abs() < 1e-12);
        assert!((n.depth_sigma(3.4) - (0.0012 + 0.0019 * 9.0)).abs() < 1e-12);
        let bad = NoiseModel {
            rgb_sigma: -1.0,
            ..n
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("rgb_sigma"));
        let bad = NoiseModel {
            max_depth: 0.1,
            ..n
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("max_depth"));
    }
}
