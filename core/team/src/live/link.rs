//! The lossy link between the robots of a team, as the team simulator draws it: each delivery of a broadcast
//! to a teammate happens with probability CSR, drawn from a seeded stream.

use crate::error::{check, Error};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A link that delivers each packet to each receiver with probability `csr`.
#[derive(Debug)]
pub struct Link {
    csr: f64,
    rng: ChaCha8Rng,
}

impl Link {
    /// A link of communication success rate `csr` ∈ [0, 1], drawing from `seed`.
    pub fn new(csr: f64, seed: u64) -> Result<Self, Error> {
        check((0.0..=1.0).contains(&csr), "csr", || {
            format!("must be in [0, 1], got {csr}")
        })?;
        Ok(Link {
            csr,
            rng: ChaCha8Rng::seed_from_u64(seed),
        })
    }

    /// True when this delivery gets through (as the simulator: never at CSR 0, one draw otherwise).
    pub fn delivers(&mut self) -> bool {
        self.csr > 0.0 && self.rng.gen::<f64>() < self.csr
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delivers_about_csr_of_the_packets_the_same_for_the_same_seed_and_none_at_zero() {
        let mut a = Link::new(0.5, 3).unwrap();
        let mut b = Link::new(0.5, 3).unwrap();
        let got: Vec<bool> = (0..2000).map(|_| a.delivers()).collect();
        assert_eq!(got, (0..2000).map(|_| b.delivers()).collect::<Vec<_>>());
        let rate = got.iter().filter(|&&d| d).count() as f64 / 2000.0;
        assert!((rate - 0.5).abs() < 0.05, "{rate}");
        let mut zero = Link::new(0.0, 3).unwrap();
        assert!((0..100).all(|_| !zero.delivers()));
        let mut one = Link::new(1.0, 3).unwrap();
        assert!((0..100).all(|_| one.delivers()));
        assert!(Link::new(1.5, 3).unwrap_err().to_string().contains("csr"));
    }
}
