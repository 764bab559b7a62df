//! The lower bound: α-vectors, initialised with the blind (fixed-action) policies and improved by point-based
//! backups at sampled beliefs (with the greedy POMDP-IR choices and ρ's tangent inside each backup).

use super::{Alpha, Solver, GLOBAL};
use crate::Belief;

impl<'m> Solver<'m> {
    /// Blind-policy lower bound: α_a = R_a + γ T_a α_a, iterated from a constant lower bound (each iterate is
    /// a valid lower bound).
    pub(super) fn init_lower(&mut self, deadline: f64) {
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

    #[inline]
    fn dot_alpha(values: &[f64], idx: &[u32], p: &[f64]) -> f64 {
        let mut x = 0.0;
        for (&i, &q) in idx.iter().zip(p) {
            x += q * values[i as usize];
        }
        x
    }

    /// max_α Σ p α[idx] over the α-vectors relevant to the support: (value, index).
    pub(super) fn best_alpha(&self, idx: &[u32], p: &[f64]) -> (f64, usize) {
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

    pub(super) fn lower(&self, b: &Belief) -> (f64, usize) {
        self.best_alpha(&b.idx, &b.p)
    }

    /// The point-based backup at b against the current α-set: (the new vector's values, its action).
    pub(super) fn compute_backup(&mut self, b: &Belief) -> (Vec<f64>, usize) {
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
    pub(super) fn backup_lower(&mut self, b: &Belief) -> f64 {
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
}
