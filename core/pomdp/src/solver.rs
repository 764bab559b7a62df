//! Offline point-based solver in the style of SARSOP / HSVI2.
//!
//! - Lower bound: a set of α-vectors, initialised with the blind (fixed-action) policies, improved by
//!   point-based backups at sampled beliefs.
//! - Upper bound: the fast informed bound (FIB) plus sawtooth interpolation over belief–value points.
//! - Sampling: trials from b0 that follow the upper bound's best action and the observation with the largest
//!   weighted excess gap, stopping when SARSOP's targets (propagated from the root's lower bound) are met.
//! - Pruning: vectors not maximal at any sampled belief are dropped, and a new vector removes the vector it
//!   pointwise dominates. Every vector stays a valid lower bound, but the sub-plans of kept vectors may be
//!   gone, so taking the maximal vector's action can earn less than LB(b0) (it does on Tag); acting by
//!   one-step lookahead on the vectors ([`crate::simulate::Lookahead`]) earns it.
//! - Anytime: stops at a time limit, a target gap, or a target lower bound; the current α-vectors are always a
//!   valid policy.
//!
//! Information-reward variables (POMDP-IR) and a belief-dependent reward (ρPOMDP) are handled inside the
//! backups: the best commit/null choice per variable is picked greedily at each belief, and ρ contributes its
//! tangent α-vector at the belief.

use crate::model::{Belief, Pomdp};
use crate::policy::{AlphaPolicy, AlphaVector};
use std::time::{Duration, Instant};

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

/// Longest sampling trial.
const MAX_DEPTH: usize = 500;
/// Fraction of the root gap a trial aims to close.
const KAPPA_DEFAULT: f64 = 0.95;
/// Smallest fraction, reached after repeated stalled trials.
const KAPPA_MIN: f64 = 0.05;

/// Class of α-vectors searched at every belief.
const GLOBAL: u32 = u32::MAX;

struct Alpha {
    values: Vec<f64>,
    action: u32,
    /// The observed class of the belief it was built at ([`GLOBAL`] if none).
    class: u32,
}

struct UbPoint {
    belief: Belief,
    /// Bit (s mod 128) set for every state in the support: a point whose support is not inside b's support
    /// cannot tighten the bound at b, and the signature test rejects most of those at once.
    signature: u128,
    value: f64,
    /// value − belief·corner, ≤ 0 when the point is useful.
    delta: f64,
}

fn signature(b: &Belief) -> u128 {
    b.idx.iter().fold(0u128, |acc, &i| acc | 1u128 << (i % 128))
}

struct Node {
    belief: Belief,
    children: Vec<(u32, u32)>,
    /// This node's upper-bound point, once it has one (a node owns at most one point).
    ub_point: Option<u32>,
    /// Upper-bound Q-values from this node's last upper backup (stale values stay valid upper bounds).
    q_upper: Vec<f64>,
}

/// Unnormalised successor beliefs b^{a,o}(s') = O(o|s',a) Σ_s T(s'|s,a) b(s), for every o.
struct Successors {
    idx: Vec<Vec<u32>>,
    p: Vec<Vec<f64>>,
    mass: Vec<f64>,
    active: Vec<u32>,
    acc: Vec<f64>,
    touched: Vec<u32>,
}

impl Successors {
    fn new(ns: usize, no: usize) -> Self {
        Successors {
            idx: vec![Vec::new(); no],
            p: vec![Vec::new(); no],
            mass: vec![0.0; no],
            active: Vec::new(),
            acc: vec![0.0; ns],
            touched: Vec::new(),
        }
    }

    fn compute(&mut self, m: &Pomdp, b: &Belief, a: usize) {
        for &o in &self.active {
            self.idx[o as usize].clear();
            self.p[o as usize].clear();
            self.mass[o as usize] = 0.0;
        }
        self.active.clear();
        let t = m.transitions(a);
        for (&s, &pb) in b.idx.iter().zip(&b.p) {
            let (ti, tv) = t.row(s as usize);
            for (&s2, &pt) in ti.iter().zip(tv) {
                let slot = &mut self.acc[s2 as usize];
                if *slot == 0.0 {
                    self.touched.push(s2);
                }
                *slot += pb * pt;
            }
        }
        self.touched.sort_unstable();
        let orows = m.observation_rows(a);
        for &s2 in &self.touched {
            let x = self.acc[s2 as usize];
            self.acc[s2 as usize] = 0.0;
            let (oi, ov) = orows.row(s2 as usize);
            for (&o, &po) in oi.iter().zip(ov) {
                let o_us = o as usize;
                if self.idx[o_us].is_empty() {
                    self.active.push(o);
                }
                let w = x * po;
                self.idx[o_us].push(s2);
                self.p[o_us].push(w);
                self.mass[o_us] += w;
            }
        }
        self.touched.clear();
        self.active.sort_unstable();
    }

    fn normalised(&self, o: usize) -> Belief {
        let m = self.mass[o];
        Belief {
            idx: self.idx[o].clone(),
            p: self.p[o].iter().map(|x| x / m).collect(),
        }
    }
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

    /// Blind-policy lower bound: α_a = R_a + γ T_a α_a, iterated from a constant lower bound (each iterate is
    /// a valid lower bound).
    fn init_lower(&mut self, deadline: f64) {
        let rho_min = self.m.belief_reward().map_or(0.0, |r| r.minimum(self.ns));
        for a in 0..self.na {
            let r: Vec<f64> = self.m.reward(a).iter().map(|x| x + rho_min).collect();
            let rmin = r.iter().cloned().fold(f64::INFINITY, f64::min);
            let is_final = self.m.is_final(a);
            // A final action earns R(s,a) and nothing after it.
            let mut v = if is_final {
                r.clone()
            } else {
                vec![rmin / (1.0 - self.gamma); self.ns]
            };
            let t = self.m.transitions(a);
            for _ in 0..if is_final { 0 } else { 2000 } {
                let mut change: f64 = 0.0;
                for s in 0..self.ns {
                    let (ti, tv) = t.row(s);
                    let nv = r[s]
                        + self.gamma
                            * ti.iter()
                                .zip(tv)
                                .map(|(&j, &p)| p * v[j as usize])
                                .sum::<f64>();
                    change = change.max((nv - v[s]).abs());
                    v[s] = nv;
                }
                if change < 1e-9 || self.elapsed() > deadline {
                    break;
                }
            }
            self.push_alpha(Alpha {
                values: v,
                action: a as u32,
                class: GLOBAL,
            });
        }
        // Keep only blind vectors maximal somewhere on the corners or at b0.
        let b0 = self.nodes[0].belief.clone();
        let keep = self.maximal_set(std::slice::from_ref(&b0), true);
        self.retain_alphas(&keep);
    }

    /// Fast informed bound, Gauss–Seidel from Rmax/(1−γ) (every sweep is a valid upper bound).
    fn init_upper(&mut self, deadline: f64, report: &mut dyn FnMut(&Progress), last: &mut f64) {
        let (ns, na, no) = (self.ns, self.na, self.m.n_observations());
        let rbar: Vec<f64> = (0..ns * na)
            .map(|k| {
                let a = k % na;
                let info = if self.m.earns_info_rewards(a) {
                    self.info_upper
                } else {
                    0.0
                };
                self.m.reward(a)[k / na] + info + self.rho_upper
            })
            .collect();
        let rmax = rbar.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        self.fib = vec![rmax / (1.0 - self.gamma); ns * na];
        let mut acc = vec![0.0; no * na];
        let mut active: Vec<usize> = Vec::new();
        let mut seen = vec![false; no];
        let scale = (rmax - self.m.reward_range().0).abs().max(1e-9);
        for _sweep in 0..5000 {
            let mut change: f64 = 0.0;
            for a in 0..na {
                if self.m.is_final(a) {
                    // Nothing after a final action: Q(s,a) = its reward bound, set once.
                    for s in 0..ns {
                        self.fib[s * na + a] = rbar[s * na + a];
                    }
                    continue;
                }
                let (t, orows) = (self.m.transitions(a), self.m.observation_rows(a));
                for s in 0..ns {
                    let (ti, tv) = t.row(s);
                    for (&s2, &pt) in ti.iter().zip(tv) {
                        let q = &self.fib[s2 as usize * na..(s2 as usize + 1) * na];
                        let (oi, ov) = orows.row(s2 as usize);
                        for (&o, &po) in oi.iter().zip(ov) {
                            let o = o as usize;
                            if !seen[o] {
                                seen[o] = true;
                                active.push(o);
                            }
                            let w = pt * po;
                            let row = &mut acc[o * na..(o + 1) * na];
                            for (x, &qv) in row.iter_mut().zip(q) {
                                *x += w * qv;
                            }
                        }
                    }
                    let mut sum = 0.0;
                    for &o in &active {
                        let row = &mut acc[o * na..(o + 1) * na];
                        sum += row.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                        row.fill(0.0);
                        seen[o] = false;
                    }
                    active.clear();
                    let nv = rbar[s * na + a] + self.gamma * sum;
                    let old = self.fib[s * na + a];
                    // Keep monotone (numerical safety): never raise a valid upper bound.
                    if nv < old {
                        change = change.max(old - nv);
                        self.fib[s * na + a] = nv;
                    }
                }
            }
            let now = self.elapsed();
            if self.wall() - *last >= 1.0 {
                *last = self.wall();
                self.corner = self.corner_from_fib();
                let p = self.snapshot();
                report(&p);
            }
            if change < 1e-5 * scale || now > deadline {
                break;
            }
        }
        self.corner = self.corner_from_fib();
    }

    fn corner_from_fib(&self) -> Vec<f64> {
        (0..self.ns)
            .map(|s| {
                self.fib[s * self.na..(s + 1) * self.na]
                    .iter()
                    .cloned()
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect()
    }

    #[inline]
    fn dot_alpha(values: &[f64], idx: &[u32], p: &[f64]) -> f64 {
        let mut x = 0.0;
        for (&i, &q) in idx.iter().zip(p) {
            x += q * values[i as usize];
        }
        x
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

    /// max_α Σ p α[idx] over the α-vectors relevant to the support: (value, index).
    fn best_alpha(&self, idx: &[u32], p: &[f64]) -> (f64, usize) {
        let mut best = (f64::NEG_INFINITY, 0);
        let class = self.class_of(idx);
        if class == GLOBAL {
            for (k, al) in self.alphas.iter().enumerate() {
                let x = Self::dot_alpha(&al.values, idx, p);
                if x > best.0 {
                    best = (x, k);
                }
            }
        } else {
            for &k in self.global.iter().chain(&self.groups[class as usize]) {
                let x = Self::dot_alpha(&self.alphas[k as usize].values, idx, p);
                if x > best.0 {
                    best = (x, k as usize);
                }
            }
            // A class whose vectors were all pruned (no tree belief of that class was left) and no global
            // vector: every α-vector is a lower bound everywhere, so fall back to all of them instead of
            // returning −∞ with a meaningless index.
            if best.0 == f64::NEG_INFINITY {
                for (k, al) in self.alphas.iter().enumerate() {
                    let x = Self::dot_alpha(&al.values, idx, p);
                    if x > best.0 {
                        best = (x, k);
                    }
                }
            }
        }
        best
    }

    fn push_alpha(&mut self, a: Alpha) {
        let k = self.alphas.len() as u32;
        if a.class == GLOBAL {
            self.global.push(k);
        } else {
            self.groups[a.class as usize].push(k);
        }
        self.alphas.push(a);
    }

    fn lower(&self, b: &Belief) -> (f64, usize) {
        self.best_alpha(&b.idx, &b.p)
    }

    /// Upper bound of an (possibly unnormalised) sparse vector: min(FIB, sawtooth); positively homogeneous.
    fn upper_raw(&mut self, idx: &[u32], p: &[f64]) -> f64 {
        let na = self.na;
        let mut fib_best = f64::NEG_INFINITY;
        for a in 0..na {
            let mut x = 0.0;
            for (&i, &q) in idx.iter().zip(p) {
                x += q * self.fib[i as usize * na + a];
            }
            fib_best = fib_best.max(x);
        }
        let mut base = 0.0;
        let mut sig = 0u128;
        for (&i, &q) in idx.iter().zip(p) {
            self.dense[i as usize] = q;
            base += q * self.corner[i as usize];
            sig |= 1u128 << (i % 128);
        }
        let mut best_delta = 0.0;
        let class = self.class_of(idx);
        let all = 0..self.points.len() as u32;
        let group: &[u32] = if class == GLOBAL {
            &[]
        } else {
            &self.point_groups[class as usize]
        };
        let candidates: Box<dyn Iterator<Item = u32>> = if class == GLOBAL {
            Box::new(all)
        } else {
            Box::new(group.iter().copied())
        };
        for k in candidates {
            let pt = &self.points[k as usize];
            if pt.delta >= best_delta || pt.signature & !sig != 0 {
                continue;
            }
            // The point can only lower the bound if ratio > best_delta / delta: stop as soon as it cannot.
            let threshold = best_delta / pt.delta;
            let mut ratio = f64::INFINITY;
            for (&i, &q) in pt.belief.idx.iter().zip(&pt.belief.p) {
                let r = self.dense[i as usize] / q;
                if r < ratio {
                    ratio = r;
                    if ratio <= threshold {
                        break;
                    }
                }
            }
            if ratio <= threshold {
                continue;
            }
            let d = ratio * pt.delta;
            if d < best_delta {
                best_delta = d;
            }
        }
        for &i in idx {
            self.dense[i as usize] = 0.0;
        }
        fib_best.min(base + best_delta)
    }

    fn upper(&mut self, b: &Belief) -> f64 {
        self.upper_raw(&b.idx, &b.p)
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

    /// Upper-bound backup at a node: Q_U(b,a) for every action (kept in the node), and the node's point set to
    /// max_a Q_U(b,a) if that tightens the bound. Returns the node's upper bound.
    fn backup_upper(&mut self, node: usize) -> f64 {
        let b = std::mem::replace(
            &mut self.nodes[node].belief,
            Belief {
                idx: Vec::new(),
                p: Vec::new(),
            },
        );
        let mut q = std::mem::take(&mut self.nodes[node].q_upper);
        q.clear();
        for a in 0..self.na {
            let mut v = b.dot(self.m.reward(a)) + self.extras(&b, a);
            if self.m.is_final(a) {
                q.push(v);
                continue;
            }
            self.succ.compute(self.m, &b, a);
            let active = std::mem::take(&mut self.succ.active);
            let mut fut = 0.0;
            for &o in &active {
                let idx = std::mem::take(&mut self.succ.idx[o as usize]);
                let p = std::mem::take(&mut self.succ.p[o as usize]);
                fut += self.upper_raw(&idx, &p);
                self.succ.idx[o as usize] = idx;
                self.succ.p[o as usize] = p;
            }
            self.succ.active = active;
            v += self.gamma * fut;
            q.push(v);
        }
        let best = q.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let current = self.upper(&b);
        let result = if best < current - 1e-12 * (1.0 + current.abs()) {
            if b.idx.len() == 1 {
                let s = b.idx[0] as usize;
                self.corner[s] = best;
                let corner = &self.corner;
                for pt in &mut self.points {
                    pt.delta = pt.value - pt.belief.dot(corner);
                }
            } else {
                let delta = best - b.dot(&self.corner);
                match self.nodes[node].ub_point {
                    Some(k) => {
                        let pt = &mut self.points[k as usize];
                        pt.value = best;
                        pt.delta = delta;
                    }
                    None => {
                        let k = self.points.len() as u32;
                        self.nodes[node].ub_point = Some(k);
                        let class = self.class_of(&b.idx);
                        if class != GLOBAL {
                            self.point_groups[class as usize].push(k);
                        }
                        self.points.push(UbPoint {
                            signature: signature(&b),
                            belief: b.clone(),
                            value: best,
                            delta,
                        });
                    }
                }
            }
            best
        } else {
            current
        };
        self.nodes[node].belief = b;
        self.nodes[node].q_upper = q;
        result
    }

    /// The point-based backup at b against the current α-set: (the new vector's values, its action).
    fn compute_backup(&mut self, b: &Belief) -> (Vec<f64>, usize) {
        let (mut best_q, mut best_a) = (f64::NEG_INFINITY, 0);
        let info: f64 = self
            .m
            .info_variables()
            .iter()
            .map(|v| v.best_choice(b).1)
            .sum();
        for a in 0..self.na {
            let mut v = b.dot(self.m.reward(a));
            if self.m.earns_info_rewards(a) {
                v += info;
            }
            if self.m.is_final(a) {
                if v > best_q {
                    best_q = v;
                    best_a = a;
                }
                continue;
            }
            self.succ.compute(self.m, b, a);
            let mut top = (0.0, 0u32);
            for &o in &self.succ.active {
                let o = o as usize;
                let (x, k) = self.best_alpha(&self.succ.idx[o], &self.succ.p[o]);
                v += self.gamma * x;
                self.choice[o] = k as u32;
                if self.succ.mass[o] > top.0 {
                    top = (self.succ.mass[o], k as u32);
                }
            }
            if v > best_q {
                best_q = v;
                best_a = a;
                // Unobserved observations get the vector of the most likely one.
                self.best_choice.fill(top.1);
                for &o in &self.succ.active {
                    self.best_choice[o as usize] = self.choice[o as usize];
                }
            }
        }
        let a = best_a;
        if self.m.is_final(a) {
            // α(s) = R(s,a) + extras: nothing follows a final action.
            let mut values = self.m.reward(a).to_vec();
            self.add_extras(b, a, &mut values);
            return (values, a);
        }
        // v(s') = Σ_o O(o|s',a) α_{c(o)}(s'); α(s) = R(s,a) + γ Σ_s' T(s'|s,a) v(s') + extras.
        let orows = self.m.observation_rows(a);
        for s2 in 0..self.ns {
            let (oi, ov) = orows.row(s2);
            let mut x = 0.0;
            for (&o, &po) in oi.iter().zip(ov) {
                x += po * self.alphas[self.best_choice[o as usize] as usize].values[s2];
            }
            self.vbuf[s2] = x;
        }
        let t = self.m.transitions(a);
        let r = self.m.reward(a);
        let mut values = Vec::with_capacity(self.ns);
        for (s, &rs) in r.iter().enumerate() {
            let (ti, tv) = t.row(s);
            let mut x = 0.0;
            for (&j, &pt) in ti.iter().zip(tv) {
                x += pt * self.vbuf[j as usize];
            }
            values.push(rs + self.gamma * x);
        }
        self.add_extras(b, a, &mut values);
        (values, a)
    }

    /// Adds to an α-vector the reward extras of domain action `a` backed up at b: the greedy IR choices' state
    /// rewards (if `a` earns them) and ρ's tangent at b.
    fn add_extras(&mut self, b: &Belief, a: usize, values: &mut [f64]) {
        if self.m.earns_info_rewards(a) {
            for v in self.m.info_variables() {
                v.add_choice_rewards(v.best_choice(b).0, values);
            }
        }
        if let Some(rho) = self.m.belief_reward() {
            rho.tangent(b, &mut self.vbuf);
            for (x, t) in values.iter_mut().zip(&self.vbuf) {
                *x += t;
            }
        }
    }

    /// Point-based lower-bound backup at b; adds the new α-vector if it improves LB(b). Returns LB(b).
    fn backup_lower(&mut self, b: &Belief) -> f64 {
        let (values, a) = self.compute_backup(b);
        let new_val = b.dot(&values);
        let (cur, cur_k) = self.lower(b);
        if new_val > cur + 1e-10 * (1.0 + cur.abs()) {
            let class = self.class_of(&b.idx);
            let alpha = Alpha {
                values,
                action: a as u32,
                class,
            };
            // Pointwise dominance: the new vector replaces the one it beats everywhere (same class only).
            let old = &self.alphas[cur_k];
            if old.class == class && old.values.iter().zip(&alpha.values).all(|(o, n)| n >= o) {
                self.alphas[cur_k] = alpha;
            } else {
                self.push_alpha(alpha);
            }
            new_val
        } else {
            cur
        }
    }

    /// Marks α-vectors maximal at any of `beliefs` (and at every corner if `corners`).
    fn maximal_set(&self, beliefs: &[Belief], corners: bool) -> Vec<bool> {
        let mut keep = vec![false; self.alphas.len()];
        for b in beliefs {
            keep[self.lower(b).1] = true;
        }
        if corners {
            for s in 0..self.ns {
                let mut best = (f64::NEG_INFINITY, 0);
                for (k, a) in self.alphas.iter().enumerate() {
                    if a.values[s] > best.0 {
                        best = (a.values[s], k);
                    }
                }
                keep[best.1] = true;
            }
        }
        keep
    }

    fn retain_alphas(&mut self, keep: &[bool]) {
        let mut k = 0;
        self.alphas.retain(|_| {
            k += 1;
            keep[k - 1]
        });
        self.global.clear();
        for g in &mut self.groups {
            g.clear();
        }
        for (k, a) in self.alphas.iter().enumerate() {
            if a.class == GLOBAL {
                self.global.push(k as u32);
            } else {
                self.groups[a.class as usize].push(k as u32);
            }
        }
    }

    /// Drops α-vectors that are not maximal at any sampled belief.
    fn prune(&mut self) {
        let mut keep = vec![false; self.alphas.len()];
        for n in &self.nodes {
            keep[self.best_alpha(&n.belief.idx, &n.belief.p).1] = true;
        }
        self.retain_alphas(&keep);
    }

    fn child(&mut self, node: usize, a: usize, o: usize) -> usize {
        let key = (a * self.m.n_observations() + o) as u32;
        if let Some(&(_, c)) = self.nodes[node].children.iter().find(|(k, _)| *k == key) {
            return c as usize;
        }
        let b = self.succ.normalised(o);
        let id = self.nodes.len();
        self.nodes.push(Node {
            belief: b,
            children: Vec::new(),
            ub_point: None,
            q_upper: Vec::new(),
        });
        self.nodes[node].children.push((key, id as u32));
        id
    }

    /// One SARSOP-style sampling trial from the root, then backups along the path in reverse. Uses the
    /// solver's scratch buffers (no allocation except for new tree nodes and α-vectors).
    fn trial(&mut self, eps: f64) {
        let gamma = self.gamma;
        let mut path = std::mem::take(&mut self.path);
        let mut kids = std::mem::take(&mut self.kids);
        let mut q = std::mem::take(&mut self.qbuf);
        path.clear();
        let mut node = 0usize;
        let l0 = {
            let b0 = &self.nodes[0].belief;
            self.best_alpha(&b0.idx, &b0.p).0
        };
        let (mut lt, mut ut) = (l0, l0 + eps);
        let mut scale = eps; // ε γ^{-t}
        loop {
            let ub = if self.nodes[node].q_upper.is_empty() {
                self.backup_upper(node)
            } else {
                let b = std::mem::take(&mut self.nodes[node].belief);
                let u = self.upper_raw(&b.idx, &b.p);
                self.nodes[node].belief = b;
                u
            };
            q.clear();
            q.extend_from_slice(&self.nodes[node].q_upper);
            let b = std::mem::take(&mut self.nodes[node].belief);
            let lb = self.best_alpha(&b.idx, &b.p).0;
            path.push(node);
            if ub <= ut.max(lb + scale) || path.len() > MAX_DEPTH {
                self.nodes[node].belief = b;
                break;
            }
            let a = (0..self.na)
                .max_by(|&x, &y| q[x].total_cmp(&q[y]))
                .unwrap_or(0);
            if self.m.is_final(a) {
                // The episode ends here: nothing to explore below.
                self.nodes[node].belief = b;
                break;
            }
            self.succ.compute(self.m, &b, a);
            kids.clear();
            for k in 0..self.succ.active.len() {
                let o = self.succ.active[k] as usize;
                let m = self.succ.mass[o];
                let idx = std::mem::take(&mut self.succ.idx[o]);
                let p = std::mem::take(&mut self.succ.p[o]);
                let u = self.upper_raw(&idx, &p) / m;
                let l = self.best_alpha(&idx, &p).0 / m;
                self.succ.idx[o] = idx;
                self.succ.p[o] = p;
                kids.push((o, m, l, u));
            }
            let next_scale = scale / gamma;
            let best = kids.iter().copied().max_by(|x, y| {
                (x.1 * (x.3 - x.2 - next_scale)).total_cmp(&(y.1 * (y.3 - y.2 - next_scale)))
            });
            let r = b.dot(self.m.reward(a)) + self.extras(&b, a);
            self.nodes[node].belief = b;
            let Some((o_star, p_star, _, _)) = best else {
                break;
            };
            let (mut sum_l, mut sum_u) = (0.0, 0.0);
            for &(o, m, l, u) in &kids {
                if o != o_star {
                    sum_l += m * l;
                    sum_u += m * u;
                }
            }
            let l_prime = lt.max(lb);
            let u_prime = ut.max(lb + scale);
            lt = (l_prime - r - gamma * sum_l) / (gamma * p_star);
            ut = (u_prime - r - gamma * sum_u) / (gamma * p_star);
            scale = next_scale;
            node = self.child(node, a, o_star);
        }
        for &n in path.iter().rev() {
            let b = std::mem::take(&mut self.nodes[n].belief);
            self.backup_lower(&b);
            self.nodes[n].belief = b;
            self.backup_upper(n);
        }
        self.path = path;
        self.kids = kids;
        self.qbuf = q;
        self.n_trials += 1;
    }

    fn run(&mut self, opts: &SolverOptions, report: &mut dyn FnMut(&Progress)) -> Solution {
        let limit = opts.timeout.as_secs_f64();
        let interval = opts.progress_interval.as_secs_f64();
        self.init_lower(limit * 0.1);
        let mut last = self.wall();
        self.init_upper(limit * 0.3, report, &mut last);
        let mut reached = None;
        let mut last_prune_size = self.alphas.len().max(16);
        let mut kappa = KAPPA_DEFAULT;
        loop {
            let b0 = self.nodes[0].belief.clone();
            let lb = self.lower(&b0).0;
            let ub = self.upper(&b0);
            let now = self.elapsed();
            if reached.is_none() && opts.target_lower.is_some_and(|t| lb >= t) {
                reached = Some(now);
            }
            let done = ub - lb <= opts.target_gap
                || now >= limit
                || reached.is_some()
                || opts.max_trials.is_some_and(|t| self.n_trials >= t);
            if self.wall() - last >= interval || done {
                last = self.wall();
                let p = self.snapshot();
                report(&p);
            }
            if done {
                break;
            }
            // Trials aim at closing most of the root gap (SARSOP's target U = L + ε); when a trial leaves the
            // root's bounds unchanged the next one aims lower (deeper), back to the default after progress.
            let eps = ((ub - lb) * kappa).max(opts.target_gap * 0.5);
            self.trial(eps);
            let (nlb, nub) = (self.lower(&b0).0, self.upper(&b0));
            let stalled =
                nlb <= lb + 1e-12 * (1.0 + lb.abs()) && nub >= ub - 1e-12 * (1.0 + ub.abs());
            kappa = if stalled {
                (kappa * 0.5).max(KAPPA_MIN)
            } else {
                KAPPA_DEFAULT
            };
            if self.alphas.len() > last_prune_size + last_prune_size / 5 {
                self.prune();
                last_prune_size = self.alphas.len().max(16);
            }
        }
        self.prune();
        let progress = self.snapshot();
        Solution {
            policy: self.policy(),
            progress,
            reached_target_at: reached,
        }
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
