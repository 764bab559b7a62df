//! The upper bound: the fast informed bound (FIB) plus sawtooth interpolation over belief–value points, one
//! point per belief-tree node, improved by upper-bound backups along the trials.

use super::{Progress, Solver, GLOBAL};
use crate::Belief;

/// A belief–value point of the sawtooth upper bound.
pub(super) struct UbPoint {
    belief: Belief,
    /// Bit (s mod 128) set for every state in the support: a point whose support is not inside b's support
    /// cannot tighten the bound at b, and the signature test rejects most of those at once.
    signature: u128,
    value: f64,
    /// value − belief·corner, ≤ 0 when the point is useful.
    delta: f64,
}

/// The support signature of `b` (see [`UbPoint::signature`]).
fn signature(b: &Belief) -> u128 {
    b.idx.iter().fold(0u128, |acc, &i| acc | 1u128 << (i % 128))
}

impl<'m> Solver<'m> {
    /// Fast informed bound, Gauss–Seidel from Rmax/(1−γ) (every sweep is a valid upper bound).
    pub(super) fn init_upper(
        &mut self,
        deadline: f64,
        report: &mut dyn FnMut(&Progress),
        last: &mut f64,
    ) {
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

    /// Upper bound of an (possibly unnormalised) sparse vector: min(FIB, sawtooth); positively homogeneous.
    pub(super) fn upper_raw(&mut self, idx: &[u32], p: &[f64]) -> f64 {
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

    pub(super) fn upper(&mut self, b: &Belief) -> f64 {
        self.upper_raw(&b.idx, &b.p)
    }

    /// Upper-bound backup at a node: Q_U(b,a) for every action (kept in the node), and the node's point set to
    /// max_a Q_U(b,a) if that tightens the bound. Returns the node's upper bound.
    pub(super) fn backup_upper(&mut self, node: usize) -> f64 {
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
}
