//! One POMDP-IR information variable (Spaan, Veiga, Lima 2015; models.md §2): a state variable with
//! commit/null information-reward actions, and the greedy choice among them at a belief. The model stores
//! these ([`crate::Pomdp::with_info_variables`]); [`crate::ir`] builds on the model (joint actions, the
//! flattened reference model).

use crate::{Belief, Error};

/// One tracked state variable with commit/null information-reward actions.
#[derive(Clone, Debug)]
pub struct InfoVariable {
    /// Variable name (e.g. the object's name).
    pub name: String,
    /// Names of the variable's values (e.g. the object's possible locations, "none").
    pub value_names: Vec<String>,
    /// The variable's value in each state of the model (length |S|).
    pub state_value: Vec<u32>,
    /// r_c: reward for committing to the true value.
    pub reward_correct: f64,
    /// r_i: penalty (a positive number) for committing to a wrong value.
    pub penalty_incorrect: f64,
}

impl InfoVariable {
    /// β = r_i / (r_c + r_i): commit(l) is chosen iff b(l) > β.
    pub fn threshold(&self) -> f64 {
        self.penalty_incorrect / (self.reward_correct + self.penalty_incorrect)
    }

    pub(crate) fn validate(&self, n_states: usize) -> Result<(), Error> {
        if self.state_value.len() != n_states {
            return Err(Error::Size {
                what: format!("info variable {} state_value", self.name),
                expected: n_states,
                found: self.state_value.len(),
            });
        }
        if let Some(&v) = self
            .state_value
            .iter()
            .find(|&&v| v as usize >= self.value_names.len())
        {
            return Err(Error::Index {
                what: format!("info variable {} value", self.name),
                index: v as usize,
                bound: self.value_names.len(),
            });
        }
        if !(self.reward_correct > 0.0 && self.penalty_incorrect >= 0.0) {
            return Err(Error::Invalid(format!(
                "info variable {}: need r_c > 0 and r_i ≥ 0",
                self.name
            )));
        }
        Ok(())
    }

    /// The marginal distribution of this variable under belief `b`.
    pub fn marginal(&self, b: &Belief) -> Vec<f64> {
        let mut m = vec![0.0; self.value_names.len()];
        for (&s, &p) in b.idx.iter().zip(&b.p) {
            m[self.state_value[s as usize] as usize] += p;
        }
        m
    }

    /// The best choice at `b` and its expected reward: `(Some(l), b(l) r_c − (1 − b(l)) r_i)` if that is
    /// positive (i.e. b(l) > β), else `(None, 0)`.
    pub fn best_choice(&self, b: &Belief) -> (Option<usize>, f64) {
        let total: f64 = b.p.iter().sum();
        let m = self.marginal(b);
        let mut best = (None, 0.0);
        for (l, &ml) in m.iter().enumerate() {
            let v = ml * self.reward_correct - (total - ml) * self.penalty_incorrect;
            if v > best.1 {
                best = (Some(l), v);
            }
        }
        best
    }

    /// Adds the reward vector of `choice` (over states) to `out`.
    pub fn add_choice_rewards(&self, choice: Option<usize>, out: &mut [f64]) {
        if let Some(l) = choice {
            for (o, &v) in out.iter_mut().zip(&self.state_value) {
                *o += if v as usize == l {
                    self.reward_correct
                } else {
                    -self.penalty_incorrect
                };
            }
        }
    }

    /// Largest reward any choice can earn in each state (r_c; used by the upper bound).
    pub(crate) fn max_reward(&self) -> f64 {
        self.reward_correct
    }
}
