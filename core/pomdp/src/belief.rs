//! Beliefs: probability distributions over a model's states, stored sparsely.

use rand::Rng;

/// A probability distribution over states, stored sparsely (sorted state indices, positive masses).
/// `Default` is the empty vector (not a distribution; a placeholder for buffers).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Belief {
    /// State indices with positive probability, ascending.
    pub idx: Vec<u32>,
    /// Their probabilities (same length as `idx`).
    pub p: Vec<f64>,
}

impl Belief {
    /// The uniform belief over `n` states.
    pub fn uniform(n: usize) -> Self {
        Belief {
            idx: (0..n as u32).collect(),
            p: vec![1.0 / n as f64; n],
        }
    }

    /// All mass on state `s`.
    pub fn point(s: usize) -> Self {
        Belief {
            idx: vec![s as u32],
            p: vec![1.0],
        }
    }

    /// From a dense vector (negative or zero entries dropped), renormalised; `None` if nothing is positive.
    pub fn from_dense(v: &[f64]) -> Option<Self> {
        let total: f64 = v.iter().filter(|&&x| x > 0.0).sum();
        if total <= 0.0 || !total.is_finite() {
            return None;
        }
        let mut b = Belief {
            idx: Vec::new(),
            p: Vec::new(),
        };
        for (i, &x) in v.iter().enumerate() {
            if x > 0.0 {
                b.idx.push(i as u32);
                b.p.push(x / total);
            }
        }
        Some(b)
    }

    /// The dense vector of length `n`.
    pub fn to_dense(&self, n: usize) -> Vec<f64> {
        let mut v = vec![0.0; n];
        for (&i, &p) in self.idx.iter().zip(&self.p) {
            v[i as usize] = p;
        }
        v
    }

    /// Probability of state `s`.
    pub fn get(&self, s: usize) -> f64 {
        match self.idx.binary_search(&(s as u32)) {
            Ok(k) => self.p[k],
            Err(_) => 0.0,
        }
    }

    /// Inner product with a dense vector.
    #[inline]
    pub fn dot(&self, v: &[f64]) -> f64 {
        self.idx
            .iter()
            .zip(&self.p)
            .map(|(&i, &p)| p * v[i as usize])
            .sum()
    }

    /// Shannon entropy in nats.
    pub fn entropy(&self) -> f64 {
        -self
            .p
            .iter()
            .filter(|&&p| p > 0.0)
            .map(|&p| p * p.ln())
            .sum::<f64>()
    }

    /// Samples a state.
    pub fn sample<R: Rng>(&self, rng: &mut R) -> usize {
        sample_index(&self.idx, &self.p, rng)
    }
}

/// Samples from a sparse distribution given as parallel index/probability slices.
pub(crate) fn sample_index<R: Rng>(idx: &[u32], p: &[f64], rng: &mut R) -> usize {
    let total: f64 = p.iter().sum();
    let mut u = rng.gen::<f64>() * total;
    for (&i, &q) in idx.iter().zip(p) {
        if u < q {
            return i as usize;
        }
        u -= q;
    }
    *idx.last().expect("sampling from an empty distribution") as usize
}
