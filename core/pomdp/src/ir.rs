//! POMDP-IR: information-reward actions (Spaan, Veiga, Lima 2015; models.md §2).
//!
//! Each tracked variable (for example an object's location) adds a factored action component
//! A_i ∈ {commit(l) for each value l, null}. commit(l) earns +r_c if the variable has value l and −r_i otherwise;
//! null earns 0. These components change neither state nor observations, so the best choice at a belief is
//! myopic: commit(l) iff b(l) > β = r_i / (r_c + r_i). The solver picks it greedily per belief point inside
//! each backup ([`crate::InfoVariable::best_choice`]), so the joint action space is never enumerated.
//!
//! Building and solving a model (a one-waypoint room where a cup is on the table or absent):
//!
//! ```
//! use pomdp::ir::best_joint_action;
//! use pomdp::{solve, Belief, InfoVariable, Pomdp, PomdpSpec, SolverOptions};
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

use crate::policy::AlphaPolicy;
use crate::{Belief, Error, Pomdp, PomdpSpec};

/// A domain action together with the information-reward choice of every tracked variable.
#[derive(Clone, Debug, PartialEq)]
pub struct JointAction {
    /// The domain action index.
    pub action: usize,
    /// Per tracked variable: `Some(value)` = commit(value), `None` = null.
    pub commits: Vec<Option<usize>>,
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
pub fn flatten_joint_actions(model: &Pomdp) -> Result<Pomdp, Error> {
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
pub fn best_joint_action(model: &Pomdp, policy: &AlphaPolicy, b: &Belief) -> Option<JointAction> {
    policy.action(b).map(|a| joint_action(model, a, b))
}
