//! POMDP-IR: information-reward actions (Spaan, Veiga, Lima 2015; models.md §2).
//!
//! Each tracked variable (for example an object's location) adds a factored action component
//! A_i ∈ {commit(l) for each value l, null}. commit(l) earns +r_c if the variable has value l and −r_i otherwise;
//! null earns 0. These components change neither state nor observations, so the best choice at a belief is
//! myopic: commit(l) iff b(l) > β = r_i / (r_c + r_i). The solver picks it greedily per belief point inside
//! each backup ([`InfoVariable::best_choice`]), so the joint action space is never enumerated.
//!
//! Building and solving a model (a one-waypoint room where a cup is on the table or absent):
//!
//! ```
//! use pomdp::ir::{best_joint_action, InfoVariable};
//! use pomdp::{solve, Belief, Pomdp, PomdpSpec, SolverOptions};
//! // States: cup on the table (0) or absent (1). Actions: perceive (−0.1), doNothing (0).
//! let spec = PomdpSpec {
//!     states: vec!["table".into(), "none".into()],
//!     actions: vec!["perceive".into(), "doNothing".into()],
//!     observations: vec!["yes".into(), "no".into(), "nothing".into()],
//!     discount: 0.95,
//!     transitions: vec![vec![vec![(0, 1.0)], vec![(1, 1.0)]]; 2],
//!     observation_probs: vec![
//!         vec![vec![(0, 0.8), (1, 0.2)], vec![(0, 0.05), (1, 0.95)]],
//!         vec![vec![(2, 1.0)], vec![(2, 1.0)]],
//!     ],
//!     rewards: vec![vec![-0.1, -0.1], vec![0.0, 0.0]],
//!     initial: Some(vec![0.5, 0.5]),
//! };
//! let cup = InfoVariable {
//!     name: "cup".into(),
//!     value_names: vec!["table".into(), "none".into()],
//!     state_value: vec![0, 1],
//!     reward_correct: 1.0,
//!     penalty_incorrect: 9.0, // β = 0.9
//! };
//! let model = Pomdp::new(spec).unwrap().with_info_variables(vec![cup]).unwrap();
//! let opts = SolverOptions { timeout: std::time::Duration::from_secs(1), ..Default::default() };
//! let policy = solve(&model, &opts, &mut |_| {}).policy;
//! // Unsure: perceive and commit to nothing; sure: commit to "table".
//! let act = best_joint_action(&model, &policy, model.initial()).unwrap();
//! assert_eq!((act.action, act.commits.clone()), (0, vec![None]));
//! let sure = Belief::from_dense(&[0.97, 0.03]).unwrap();
//! assert_eq!(best_joint_action(&model, &policy, &sure).unwrap().commits, vec![Some(0)]);
//! ```

use crate::model::{Belief, ModelError, Pomdp, PomdpSpec};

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

/// A domain action together with the information-reward choice of every tracked variable.
#[derive(Clone, Debug, PartialEq)]
pub struct JointAction {
    /// The domain action index.
    pub action: usize,
    /// Per tracked variable: `Some(value)` = commit(value), `None` = null.
    pub commits: Vec<Option<usize>>,
}

impl InfoVariable {
    /// β = r_i / (r_c + r_i): commit(l) is chosen iff b(l) > β.
    pub fn threshold(&self) -> f64 {
        self.penalty_incorrect / (self.reward_correct + self.penalty_incorrect)
    }

    pub(crate) fn validate(&self, n_states: usize) -> Result<(), ModelError> {
        if self.state_value.len() != n_states {
            return Err(ModelError::Size {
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
            return Err(ModelError::Index {
                what: format!("info variable {} value", self.name),
                index: v as usize,
                bound: self.value_names.len(),
            });
        }
        if !(self.reward_correct > 0.0 && self.penalty_incorrect >= 0.0) {
            return Err(ModelError::Invalid(format!(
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

/// The greedy joint action at `b` for a domain action: every variable's best commit/null choice.
pub fn joint_action(model: &Pomdp, action: usize, b: &Belief) -> JointAction {
    JointAction {
        action,
        commits: model
            .info_variables()
            .iter()
            .map(|v| v.best_choice(b).0)
            .collect(),
    }
}

/// Reference construction: the flat POMDP whose actions are all joint actions (domain action × every
/// variable's choice), rewards summed. Exponential in the number of variables; the solver never needs it. It
/// exists to check the greedy backup. Action `j` decodes as: domain action = j / Π(|values_i| + 1), then each
/// variable's choice in mixed radix (last variable fastest), choice index |values_i| = null.
pub fn flatten_joint_actions(model: &Pomdp) -> Result<Pomdp, ModelError> {
    let vars = model.info_variables();
    let radix: Vec<usize> = vars.iter().map(|v| v.value_names.len() + 1).collect();
    let n_choices: usize = radix.iter().product();
    let ns = model.n_states();
    let mut spec = PomdpSpec {
        states: model.state_names().to_vec(),
        observations: model.observation_names().to_vec(),
        discount: model.discount(),
        initial: Some(model.initial().to_dense(ns)),
        ..Default::default()
    };
    for a in 0..model.n_actions() {
        let (t, o) = (model.transitions(a), model.observation_rows(a));
        let t_rows: Vec<Vec<(usize, f64)>> = (0..ns)
            .map(|s| {
                let (i, v) = t.row(s);
                i.iter()
                    .map(|&x| x as usize)
                    .zip(v.iter().copied())
                    .collect()
            })
            .collect();
        let o_rows: Vec<Vec<(usize, f64)>> = (0..ns)
            .map(|s| {
                let (i, v) = o.row(s);
                i.iter()
                    .map(|&x| x as usize)
                    .zip(v.iter().copied())
                    .collect()
            })
            .collect();
        for j in 0..n_choices {
            let mut rest = j;
            let mut choices = vec![None; vars.len()];
            let mut label = model.action_names()[a].clone();
            for (k, v) in vars.iter().enumerate().rev() {
                let c = rest % radix[k];
                rest /= radix[k];
                choices[k] = (c < v.value_names.len()).then_some(c);
            }
            let mut r = model.reward(a).to_vec();
            for (v, &c) in vars.iter().zip(&choices) {
                v.add_choice_rewards(c, &mut r);
                label.push_str(&match c {
                    Some(l) => format!("+commit({}={})", v.name, v.value_names[l]),
                    None => format!("+null({})", v.name),
                });
            }
            spec.actions.push(label);
            spec.transitions.push(t_rows.clone());
            spec.observation_probs.push(o_rows.clone());
            spec.rewards.push(r);
        }
    }
    Pomdp::new(spec)
}

/// The policy's joint action at `b`: the domain action of the best α-vector plus the greedy commit/null
/// choices; `None` for an empty policy.
pub fn best_joint_action(
    model: &Pomdp,
    policy: &crate::policy::AlphaPolicy,
    b: &Belief,
) -> Option<JointAction> {
    policy.action(b).map(|a| joint_action(model, a, b))
}
