//! The sparse discrete POMDP model and the belief update.

use crate::belief::{sample_index, Belief};
use crate::belief_reward::BeliefReward;
use crate::info_variable::InfoVariable;
use crate::Error;
use rand::Rng;

/// Rows of a sparse row-major matrix (compressed sparse rows), `f64` values, `u32` column indices.
#[derive(Clone, Debug, Default)]
pub struct SparseRows {
    ptr: Vec<u32>,
    idx: Vec<u32>,
    val: Vec<f64>,
}

impl SparseRows {
    /// Builds from one list of `(column, value)` per row; zero values are dropped, columns sorted.
    pub fn from_rows(rows: &[Vec<(usize, f64)>]) -> Self {
        let mut out = SparseRows {
            ptr: Vec::with_capacity(rows.len() + 1),
            ..Default::default()
        };
        out.ptr.push(0);
        for row in rows {
            let mut r: Vec<(usize, f64)> = row.iter().copied().filter(|&(_, v)| v != 0.0).collect();
            r.sort_by_key(|&(c, _)| c);
            for (c, v) in r {
                out.idx.push(c as u32);
                out.val.push(v);
            }
            out.ptr.push(out.idx.len() as u32);
        }
        out
    }

    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.ptr.len() - 1
    }

    /// Row `i`: its column indices and values.
    #[inline]
    pub fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let (a, b) = (self.ptr[i] as usize, self.ptr[i + 1] as usize);
        (&self.idx[a..b], &self.val[a..b])
    }

    /// Number of stored (non-zero) entries.
    pub fn nnz(&self) -> usize {
        self.idx.len()
    }
}

/// Everything needed to build a [`Pomdp`]: names, discount, and sparse T, O, R as plain lists.
#[derive(Clone, Debug, Default)]
pub struct PomdpSpec {
    /// State names (their count is |S|).
    pub states: Vec<String>,
    /// Action names.
    pub actions: Vec<String>,
    /// Observation names.
    pub observations: Vec<String>,
    /// Discount factor γ in (0, 1).
    pub discount: f64,
    /// `transitions[a][s]` = list of `(s', T(s'|s,a))`.
    pub transitions: Vec<Vec<Vec<(usize, f64)>>>,
    /// `observation_probs[a][s']` = list of `(o, O(o|s',a))`.
    pub observation_probs: Vec<Vec<Vec<(usize, f64)>>>,
    /// `rewards[a][s]` = R(s,a) (expected immediate reward).
    pub rewards: Vec<Vec<f64>>,
    /// Initial belief as a dense vector (renormalised); `None` = uniform.
    pub initial: Option<Vec<f64>>,
}

/// Tolerance on probability row sums.
pub const PROB_TOLERANCE: f64 = 1e-5;

/// A discrete POMDP with sparse transition and observation matrices.
///
/// Rewards are R(s,a) (any R(s,a,s',o) has been collapsed by expectation). Optional extensions:
/// information-reward variables (POMDP-IR) and a belief-dependent reward (ρPOMDP).
#[derive(Clone, Debug)]
pub struct Pomdp {
    state_names: Vec<String>,
    action_names: Vec<String>,
    obs_names: Vec<String>,
    discount: f64,
    initial: Belief,
    trans: Vec<SparseRows>,
    obs: Vec<SparseRows>,
    reward: Vec<Vec<f64>>,
    info_vars: Vec<InfoVariable>,
    belief_reward: Option<BeliefReward>,
    observed_classes: Option<Vec<u32>>,
    final_actions: Option<Vec<bool>>,
}

fn check_rows(
    what: &str,
    rows: &[Vec<(usize, f64)>],
    n_cols: usize,
) -> Result<Vec<Vec<(usize, f64)>>, Error> {
    let mut out = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let mut sum = 0.0;
        for &(c, v) in row {
            if c >= n_cols {
                return Err(Error::Index {
                    what: format!("{what} row {i}"),
                    index: c,
                    bound: n_cols,
                });
            }
            if v < 0.0 || !v.is_finite() {
                return Err(Error::NotStochastic {
                    what: format!("{what} row {i}"),
                    sum: v,
                });
            }
            sum += v;
        }
        if (sum - 1.0).abs() > PROB_TOLERANCE {
            return Err(Error::NotStochastic {
                what: format!("{what} row {i}"),
                sum,
            });
        }
        out.push(row.iter().map(|&(c, v)| (c, v / sum)).collect());
    }
    Ok(out)
}

impl Pomdp {
    /// Validates a spec (sizes, indices, rows summing to 1 within 1e-5, then renormalised) and builds the model.
    pub fn new(spec: PomdpSpec) -> Result<Pomdp, Error> {
        let (ns, na, no) = (
            spec.states.len(),
            spec.actions.len(),
            spec.observations.len(),
        );
        if ns == 0 || na == 0 || no == 0 {
            return Err(Error::Invalid(
                "a POMDP needs at least one state, action and observation".into(),
            ));
        }
        if !(spec.discount > 0.0 && spec.discount < 1.0) {
            return Err(Error::Invalid(format!(
                "discount must be in (0, 1), found {}",
                spec.discount
            )));
        }
        let size = |what: &str, expected: usize, found: usize| {
            if expected != found {
                Err(Error::Size {
                    what: what.into(),
                    expected,
                    found,
                })
            } else {
                Ok(())
            }
        };
        size("transitions (actions)", na, spec.transitions.len())?;
        size("observations (actions)", na, spec.observation_probs.len())?;
        size("rewards (actions)", na, spec.rewards.len())?;
        let mut trans = Vec::with_capacity(na);
        let mut obs = Vec::with_capacity(na);
        for a in 0..na {
            let an = &spec.actions[a];
            size(&format!("T({an})"), ns, spec.transitions[a].len())?;
            size(&format!("O({an})"), ns, spec.observation_probs[a].len())?;
            size(&format!("R({an})"), ns, spec.rewards[a].len())?;
            if let Some(s) = spec.rewards[a].iter().position(|r| !r.is_finite()) {
                return Err(Error::Invalid(format!("R({an}) state {s} is not finite")));
            }
            trans.push(SparseRows::from_rows(&check_rows(
                &format!("T({an})"),
                &spec.transitions[a],
                ns,
            )?));
            obs.push(SparseRows::from_rows(&check_rows(
                &format!("O({an})"),
                &spec.observation_probs[a],
                no,
            )?));
        }
        let initial = match &spec.initial {
            None => Belief::uniform(ns),
            Some(v) => {
                size("start", ns, v.len())?;
                if v.iter().any(|x| *x < 0.0 || !x.is_finite()) {
                    return Err(Error::Invalid("start: negative or non-finite entry".into()));
                }
                Belief::from_dense(v)
                    .ok_or_else(|| Error::Invalid("start: no positive entry".into()))?
            }
        };
        Ok(Pomdp {
            state_names: spec.states,
            action_names: spec.actions,
            obs_names: spec.observations,
            discount: spec.discount,
            initial,
            trans,
            obs,
            reward: spec.rewards,
            info_vars: Vec::new(),
            belief_reward: None,
            observed_classes: None,
            final_actions: None,
        })
    }

    /// Adds POMDP-IR information-reward variables (each validated against |S|).
    pub fn with_info_variables(mut self, vars: Vec<InfoVariable>) -> Result<Pomdp, Error> {
        for v in &vars {
            v.validate(self.n_states())?;
        }
        self.info_vars = vars;
        Ok(self)
    }

    /// Adds a belief-dependent reward ρ(b) earned at every step (ρPOMDP).
    pub fn with_belief_reward(mut self, rho: BeliefReward) -> Result<Pomdp, Error> {
        rho.validate().map_err(Error::Invalid)?;
        self.belief_reward = Some(rho);
        Ok(self)
    }

    /// Declares a class per state such that the agent always knows the class (e.g. the joint value of the
    /// fully observed variables of a factored model). The solver then searches, at a belief inside one class,
    /// only the α-vectors built in that class (SARSOP's MOMDP idea, on the flat model). A wrong declaration
    /// cannot make bounds invalid, only slower to improve.
    pub fn with_observed_classes(mut self, classes: Vec<u32>) -> Result<Pomdp, Error> {
        if classes.len() != self.n_states() {
            return Err(Error::Size {
                what: "observed classes".into(),
                expected: self.n_states(),
                found: classes.len(),
            });
        }
        self.observed_classes = Some(classes);
        Ok(self)
    }

    /// Makes the model episodic (POMDP-IR with a final answer): an action flagged `true` ends the episode
    /// (nothing is earned after it, whatever its transitions say) and only these final actions earn the
    /// information rewards, so the commit/null choices are the answer given when the episode ends, counted
    /// once. Without this declaration every action earns them at every step (plain POMDP-IR).
    pub fn with_final_actions(mut self, is_final: Vec<bool>) -> Result<Pomdp, Error> {
        if is_final.len() != self.n_actions() {
            return Err(Error::Size {
                what: "final actions".into(),
                expected: self.n_actions(),
                found: is_final.len(),
            });
        }
        if !is_final.iter().any(|&f| f) {
            return Err(Error::Invalid(
                "final actions: no action is flagged final".into(),
            ));
        }
        self.final_actions = Some(is_final);
        Ok(self)
    }

    /// Whether action `a` ends the episode (see [`Pomdp::with_final_actions`]).
    pub fn is_final(&self, a: usize) -> bool {
        self.final_actions.as_ref().is_some_and(|f| f[a])
    }

    /// Whether action `a` earns the information rewards: every action of a plain POMDP-IR, only the final
    /// actions of an episodic one.
    pub fn earns_info_rewards(&self, a: usize) -> bool {
        self.final_actions.as_ref().is_none_or(|f| f[a])
    }

    /// The observed class of every state, if declared.
    pub fn observed_classes(&self) -> Option<&[u32]> {
        self.observed_classes.as_deref()
    }

    /// Replaces the initial belief.
    pub fn with_initial(mut self, b: Belief) -> Result<Pomdp, Error> {
        if b.idx.iter().any(|&s| s as usize >= self.n_states()) || b.idx.is_empty() {
            return Err(Error::Invalid("initial belief: bad state index".into()));
        }
        self.initial = b;
        Ok(self)
    }

    /// |S|.
    pub fn n_states(&self) -> usize {
        self.state_names.len()
    }
    /// |A| (domain actions; information-reward choices are not counted).
    pub fn n_actions(&self) -> usize {
        self.action_names.len()
    }
    /// |O|.
    pub fn n_observations(&self) -> usize {
        self.obs_names.len()
    }
    /// State names.
    pub fn state_names(&self) -> &[String] {
        &self.state_names
    }
    /// Action names.
    pub fn action_names(&self) -> &[String] {
        &self.action_names
    }
    /// Observation names.
    pub fn observation_names(&self) -> &[String] {
        &self.obs_names
    }
    /// Discount γ.
    pub fn discount(&self) -> f64 {
        self.discount
    }
    /// The initial belief b0.
    pub fn initial(&self) -> &Belief {
        &self.initial
    }
    /// T(·|·,a) as sparse rows indexed by s.
    pub fn transitions(&self, a: usize) -> &SparseRows {
        &self.trans[a]
    }
    /// O(·|·,a) as sparse rows indexed by s'.
    pub fn observation_rows(&self, a: usize) -> &SparseRows {
        &self.obs[a]
    }
    /// R(·,a) as a dense vector over states.
    pub fn reward(&self, a: usize) -> &[f64] {
        &self.reward[a]
    }
    /// The POMDP-IR information variables (empty for a plain POMDP).
    pub fn info_variables(&self) -> &[InfoVariable] {
        &self.info_vars
    }
    /// The belief-dependent reward, if any.
    pub fn belief_reward(&self) -> Option<&BeliefReward> {
        self.belief_reward.as_ref()
    }

    /// T(s'|s,a).
    pub fn transition_prob(&self, s: usize, a: usize, s2: usize) -> f64 {
        let (idx, val) = self.trans[a].row(s);
        idx.binary_search(&(s2 as u32)).map_or(0.0, |k| val[k])
    }
    /// O(o|s',a).
    pub fn observation_prob(&self, a: usize, s2: usize, o: usize) -> f64 {
        let (idx, val) = self.obs[a].row(s2);
        idx.binary_search(&(o as u32)).map_or(0.0, |k| val[k])
    }

    /// Expected immediate reward at belief b for domain action a, including the greedy information rewards
    /// (if `a` earns them) and the belief-dependent reward.
    pub fn belief_reward_value(&self, b: &Belief, a: usize) -> f64 {
        let mut r = b.dot(&self.reward[a]);
        if self.earns_info_rewards(a) {
            for v in &self.info_vars {
                r += v.best_choice(b).1;
            }
        }
        if let Some(rho) = &self.belief_reward {
            r += rho.value(b);
        }
        r
    }

    /// Bayes update: the belief after doing `a` and seeing `o`, with P(o|b,a); `None` if P(o|b,a) = 0.
    pub fn update(&self, b: &Belief, a: usize, o: usize) -> Option<(Belief, f64)> {
        let mut dense = vec![0.0; self.n_states()];
        for (&s, &p) in b.idx.iter().zip(&b.p) {
            let (idx, val) = self.trans[a].row(s as usize);
            for (&s2, &t) in idx.iter().zip(val) {
                dense[s2 as usize] += p * t;
            }
        }
        for (s2, x) in dense.iter_mut().enumerate() {
            if *x > 0.0 {
                *x *= self.observation_prob(a, s2, o);
            }
        }
        let total: f64 = dense.iter().sum();
        if total <= 0.0 {
            return None;
        }
        Belief::from_dense(&dense).map(|nb| (nb, total))
    }

    /// Samples (s', o, r) from state s under action a (r = R(s,a)).
    pub fn step<R: Rng>(&self, s: usize, a: usize, rng: &mut R) -> (usize, usize, f64) {
        let (idx, val) = self.trans[a].row(s);
        let s2 = sample_index(idx, val, rng);
        let (oi, ov) = self.obs[a].row(s2);
        let o = sample_index(oi, ov, rng);
        (s2, o, self.reward[a][s])
    }

    /// Smallest and largest R(s,a) over all states and domain actions.
    pub fn reward_range(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for r in &self.reward {
            for &x in r {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
        (lo, hi)
    }
}
