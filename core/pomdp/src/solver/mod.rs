//! Offline point-based solver in the style of SARSOP / HSVI2, one module per part:
//!
//! - Lower bound (`lower`): a set of α-vectors, initialised with the blind (fixed-action) policies, improved
//!   by point-based backups at sampled beliefs.
//! - Upper bound (`upper`): the fast informed bound (FIB) plus sawtooth interpolation over belief–value
//!   points.
//! - Sampling (`trials`, over the successor beliefs of `successors`): trials from b0 that follow the upper
//!   bound's best action and the observation with the largest weighted excess gap, stopping when SARSOP's
//!   targets (propagated from the root's lower bound) are met.
//! - Pruning (`prune`): vectors not maximal at any sampled belief are dropped, and a new vector removes the
//!   vector it pointwise dominates. Every vector stays a valid lower bound, but the sub-plans of kept vectors may be
//!   gone, so taking the maximal vector's action can earn less than LB(b0) (it does on Tag); acting by
//!   one-step lookahead on the vectors ([`crate::simulate::Lookahead`]) earns it.
//! - Anytime (`trials`): stops at a time limit, a target gap, or a target lower bound; the current α-vectors are always a
//!   valid policy.
//!
//! Information-reward variables (POMDP-IR) and a belief-dependent reward (ρPOMDP) are handled inside the
//! backups: the best commit/null choice per variable is picked greedily at each belief, and ρ contributes its
//! tangent α-vector at the belief.

mod lower;
mod prune;
mod successors;
mod trials;
mod upper;

use crate::policy::{AlphaPolicy, AlphaVector};
use crate::{Belief, Pomdp};
use std::time::{Duration, Instant};
use successors::Successors;
use trials::Node;
use upper::UbPoint;

/// How the solver measures time (its budget and the times it reports).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Clock {
    /// CPU time of the calling thread (the solver is single-threaded): SARSOP's convention, and robust to a
    /// machine shared with other jobs.
    ThreadCpu,
    /// Wall-clock time.
    Wall,
}

/// CPU seconds used by the calling thread.
fn thread_cpu_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec we pass.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc == 0 {
        ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
    } else {
        0.0
    }
}

/// Solver settings.
#[derive(Clone, Debug)]
pub struct SolverOptions {
    /// Time budget (measured by `clock`).
    pub timeout: Duration,
    /// The clock for the budget and the reported times.
    pub clock: Clock,
    /// Stop when UB(b0) − LB(b0) ≤ this.
    pub target_gap: f64,
    /// Stop as soon as LB(b0) ≥ this (used to time how long reaching a reference value takes).
    pub target_lower: Option<f64>,
    /// Minimum interval between progress reports.
    pub progress_interval: Duration,
    /// Stop after this many sampling trials: a fixed amount of work, so the result does not depend on the
    /// machine's speed (as long as `timeout` does not stop the solver first).
    pub max_trials: Option<usize>,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            timeout: Duration::from_secs(60),
            clock: Clock::ThreadCpu,
            target_gap: 1e-3,
            target_lower: None,
            progress_interval: Duration::from_secs(1),
            max_trials: None,
        }
    }
}

/// A snapshot of the solver's state.
#[derive(Clone, Debug, PartialEq)]
pub struct Progress {
    /// Seconds since the solver started, by the solver's clock.
    pub elapsed: f64,
    /// Wall-clock seconds since the solver started.
    pub wall: f64,
    /// Lower bound at b0.
    pub lower: f64,
    /// Upper bound at b0.
    pub upper: f64,
    /// Number of α-vectors.
    pub n_alpha: usize,
    /// Number of sampled beliefs (belief-tree nodes).
    pub n_beliefs: usize,
    /// Number of sampling trials so far.
    pub n_trials: usize,
}

impl std::fmt::Display for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "time {:8.2}s (wall {:7.1}s)  LB {:12.6}  UB {:12.6}  gap {:10.6}  #alpha {:6}  #beliefs {:7}  #trials {:6}",
            self.elapsed,
            self.wall,
            self.lower,
            self.upper,
            self.upper - self.lower,
            self.n_alpha,
            self.n_beliefs,
            self.n_trials
        )
    }
}

/// The solver's result: the policy and the final bounds.
#[derive(Clone, Debug)]
pub struct Solution {
    /// The lower-bound α-vectors (the policy).
    pub policy: AlphaPolicy,
    /// Final bounds and counters.
    pub progress: Progress,
    /// Seconds at which LB(b0) first reached `target_lower`, if it did.
    pub reached_target_at: Option<f64>,
}

/// Solves `model` from its initial belief. `report` is called with a progress snapshot at least every
/// `progress_interval` of wall-clock time (while the sampling runs; the bound initialisation reports once a
/// second too) and once at the end.
pub fn solve(model: &Pomdp, opts: &SolverOptions, report: &mut dyn FnMut(&Progress)) -> Solution {
    let mut s = Solver::new(model, opts.clock);
    s.run(opts, report)
}

/// Class of α-vectors searched at every belief.
const GLOBAL: u32 = u32::MAX;

struct Alpha {
    values: Vec<f64>,
    action: u32,
    /// The observed class of the belief it was built at ([`GLOBAL`] if none).
    class: u32,
}

struct Solver<'m> {
    m: &'m Pomdp,
    ns: usize,
    na: usize,
    gamma: f64,
    clock: Clock,
    start_wall: Instant,
    start_cpu: f64,
    alphas: Vec<Alpha>,
    /// Indices of the α-vectors per observed class, and of the global ones.
    groups: Vec<Vec<u32>>,
    global: Vec<u32>,
    /// FIB Q-values, layout [s * na + a].
    fib: Vec<f64>,
    corner: Vec<f64>,
    points: Vec<UbPoint>,
    /// Indices of the upper-bound points per observed class (a point helps only inside its class).
    point_groups: Vec<Vec<u32>>,
    nodes: Vec<Node>,
    succ: Successors,
    dense: Vec<f64>,
    vbuf: Vec<f64>,
    choice: Vec<u32>,
    best_choice: Vec<u32>,
    n_trials: usize,
    path: Vec<usize>,
    kids: Vec<(usize, f64, f64, f64)>,
    qbuf: Vec<f64>,
    /// Upper bound of the information rewards at any belief (earned by the actions that earn them).
    info_upper: f64,
    /// Upper bound of the belief-dependent reward ρ at any belief.
    rho_upper: f64,
}

impl<'m> Solver<'m> {
    fn new(m: &'m Pomdp, clock: Clock) -> Self {
        let (ns, na, no) = (m.n_states(), m.n_actions(), m.n_observations());
        let info_upper: f64 = m.info_variables().iter().map(|v| v.max_reward()).sum();
        let rho_upper = m.belief_reward().map_or(0.0, |r| r.corner_max());
        Solver {
            m,
            ns,
            na,
            gamma: m.discount(),
            clock,
            start_wall: Instant::now(),
            start_cpu: thread_cpu_seconds(),
            alphas: Vec::new(),
            groups: vec![
                Vec::new();
                m.observed_classes()
                    .map_or(0, |c| c.iter().max().map_or(0, |&x| x as usize + 1))
            ],
            global: Vec::new(),
            fib: Vec::new(),
            corner: Vec::new(),
            points: Vec::new(),
            point_groups: vec![
                Vec::new();
                m.observed_classes()
                    .map_or(0, |c| c.iter().max().map_or(0, |&x| x as usize + 1))
            ],
            nodes: vec![Node {
                belief: m.initial().clone(),
                children: Vec::new(),
                ub_point: None,
                q_upper: Vec::new(),
            }],
            succ: Successors::new(ns, no),
            dense: vec![0.0; ns],
            vbuf: vec![0.0; ns],
            choice: vec![0; no],
            best_choice: vec![0; no],
            n_trials: 0,
            path: Vec::new(),
            kids: Vec::new(),
            qbuf: Vec::new(),
            info_upper,
            rho_upper,
        }
    }

    fn elapsed(&self) -> f64 {
        match self.clock {
            Clock::ThreadCpu => thread_cpu_seconds() - self.start_cpu,
            Clock::Wall => self.start_wall.elapsed().as_secs_f64(),
        }
    }

    fn wall(&self) -> f64 {
        self.start_wall.elapsed().as_secs_f64()
    }

    /// The current lower-bound vectors as a policy.
    fn policy(&self) -> AlphaPolicy {
        AlphaPolicy {
            n_states: self.ns,
            vectors: self
                .alphas
                .iter()
                .map(|a| AlphaVector {
                    action: a.action as usize,
                    values: a.values.clone(),
                })
                .collect(),
        }
    }

    fn snapshot(&mut self) -> Progress {
        let b0 = self.nodes[0].belief.clone();
        Progress {
            elapsed: self.elapsed(),
            wall: self.wall(),
            lower: self.lower(&b0).0,
            upper: self.upper(&b0),
            n_alpha: self.alphas.len(),
            n_beliefs: self.nodes.len(),
            n_trials: self.n_trials,
        }
    }

    /// The observed class containing the whole support, or [`GLOBAL`].
    fn class_of(&self, idx: &[u32]) -> u32 {
        match (self.m.observed_classes(), idx.first()) {
            (Some(c), Some(&first)) => {
                let k = c[first as usize];
                if idx.iter().all(|&i| c[i as usize] == k) {
                    k
                } else {
                    GLOBAL
                }
            }
            _ => GLOBAL,
        }
    }

    /// Reward extras of domain action `a` at b: the greedy IR choices (if `a` earns them) and ρ.
    fn extras(&self, b: &Belief, a: usize) -> f64 {
        let mut r = 0.0;
        if self.m.earns_info_rewards(a) {
            for v in self.m.info_variables() {
                r += v.best_choice(b).1;
            }
        }
        if let Some(rho) = self.m.belief_reward() {
            r += rho.value(b);
        }
        r
    }
}

/// Point-based value iteration over a fixed belief set: the blind-policy lower bound, then `sweeps` rounds of
/// lower-bound backups at every belief in order, keeping the vectors maximal at some belief of the set. Deterministic; used to compare models backup by backup (for
/// example the greedy POMDP-IR backup against the flattened joint-action model) and for planners that know the
/// beliefs they care about.
pub fn point_based_iteration(model: &Pomdp, beliefs: &[Belief], sweeps: usize) -> AlphaPolicy {
    let mut s = Solver::new(model, Clock::Wall);
    s.init_lower(f64::INFINITY);
    for _ in 0..sweeps {
        for b in beliefs {
            s.backup_lower(b);
        }
        let keep = s.maximal_set(beliefs, false);
        s.retain_alphas(&keep);
    }
    s.policy()
}

/// One point-based backup at `b` against the vectors of `policy` (which must be over the model's states):
/// the backed-up α-vector and its value at `b`. With information variables, each variable's commit/null
/// choice is the greedy one at `b`; the returned vector's action is the domain action.
pub fn backup(model: &Pomdp, policy: &AlphaPolicy, b: &Belief) -> (f64, AlphaVector) {
    let mut s = Solver::new(model, Clock::Wall);
    s.alphas = policy
        .vectors
        .iter()
        .map(|v| Alpha {
            values: v.values.clone(),
            action: v.action as u32,
            class: GLOBAL,
        })
        .collect();
    s.global = (0..s.alphas.len() as u32).collect();
    if s.alphas.is_empty() {
        s.init_lower(f64::INFINITY);
    }
    let (values, action) = s.compute_backup(b);
    (b.dot(&values), AlphaVector { action, values })
}
