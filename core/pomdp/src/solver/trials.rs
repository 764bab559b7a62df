//! The sampling: SARSOP-style trials from b0 through the belief tree, following the upper bound's best action
//! and the observation with the largest weighted excess gap, then backups along the path; and the anytime
//! loop that runs trials until a time limit, a target gap, a target lower bound or a trial count.

use super::{Progress, Solution, Solver, SolverOptions};
use crate::Belief;

/// Longest sampling trial.
const MAX_DEPTH: usize = 500;
/// Fraction of the root gap a trial aims to close.
const KAPPA_DEFAULT: f64 = 0.95;
/// Smallest fraction, reached after repeated stalled trials.
const KAPPA_MIN: f64 = 0.05;

/// A node of the belief tree the trials grow from b0.
pub(super) struct Node {
    /// The belief (normalised).
    pub(super) belief: Belief,
    /// `(a · |O| + o, child node)` for every successor sampled so far.
    pub(super) children: Vec<(u32, u32)>,
    /// This node's upper-bound point, once it has one (a node owns at most one point).
    pub(super) ub_point: Option<u32>,
    /// Upper-bound Q-values from this node's last upper backup (stale values stay valid upper bounds).
    pub(super) q_upper: Vec<f64>,
}

impl<'m> Solver<'m> {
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

    pub(super) fn run(
        &mut self,
        opts: &SolverOptions,
        report: &mut dyn FnMut(&Progress),
    ) -> Solution {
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
