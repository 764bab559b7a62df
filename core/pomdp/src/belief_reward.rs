//! ρPOMDP: rewards that depend on the belief itself (Araya-López et al. 2010), e.g. negative entropy for
//! active information gathering (the VS-POMDP's entropy-reduction reward, docs/models.md §3).
//!
//! The solver lower-bounds a convex ρ by tangent α-vectors taken at each backed-up belief, and upper-bounds it
//! by ρ's values at the simplex corners (convexity).

use crate::Belief;

/// Mixing weight with the uniform distribution used to keep tangents finite at zero-probability states.
const TANGENT_SMOOTHING: f64 = 1e-9;

/// A convex belief-dependent reward earned at every step, in addition to R(s,a).
#[derive(Clone, Debug, PartialEq)]
pub enum BeliefReward {
    /// ρ(b) = weight · Σ_s b(s) ln b(s) (weight ≥ 0). With weight = (1 − γ)/γ, maximising the discounted sum
    /// of ρ equals maximising the discounted entropy reductions H(b_{t}) − H(b_{t+1}) up to the constant H(b0).
    NegativeEntropy {
        /// Scale of the reward.
        weight: f64,
    },
}

impl BeliefReward {
    /// ρ(b).
    pub fn value(&self, b: &Belief) -> f64 {
        match self {
            BeliefReward::NegativeEntropy { weight } => -weight * b.entropy(),
        }
    }

    /// Writes into `out` (length |S|) a tangent α-vector at `b`: α·b' ≤ ρ(b') for every belief b', with
    /// (nearly) equality at b. For negative entropy α(s) = weight · ln q(s), q = b smoothed towards uniform
    /// (Gibbs' inequality makes it a lower bound for any distribution q).
    pub fn tangent(&self, b: &Belief, out: &mut [f64]) {
        match self {
            BeliefReward::NegativeEntropy { weight } => {
                let n = out.len() as f64;
                let floor = TANGENT_SMOOTHING / n;
                out.fill(weight * floor.ln());
                for (&s, &p) in b.idx.iter().zip(&b.p) {
                    out[s as usize] = weight * ((1.0 - TANGENT_SMOOTHING) * p + floor).ln();
                }
            }
        }
    }

    /// The largest value of ρ at a simplex corner (an upper bound of ρ everywhere, by convexity).
    pub fn corner_max(&self) -> f64 {
        match self {
            BeliefReward::NegativeEntropy { .. } => 0.0,
        }
    }

    /// The smallest value of ρ over the simplex of `n` states (a lower bound of ρ everywhere).
    pub fn minimum(&self, n: usize) -> f64 {
        match self {
            BeliefReward::NegativeEntropy { weight } => -weight * (n as f64).ln(),
        }
    }

    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        match self {
            BeliefReward::NegativeEntropy { weight } if *weight >= 0.0 && weight.is_finite() => {
                Ok(())
            }
            BeliefReward::NegativeEntropy { weight } => Err(format!(
                "negative-entropy weight must be ≥ 0 (convex ρ), found {weight}"
            )),
        }
    }
}
