//! Pruning the lower bound: α-vectors not maximal at any sampled belief are dropped (a new vector replacing
//! the one it pointwise dominates is done in the backup itself).

use super::{Solver, GLOBAL};
use crate::Belief;

impl<'m> Solver<'m> {
    /// Marks α-vectors maximal at any of `beliefs` (and at every corner if `corners`).
    pub(super) fn maximal_set(&self, beliefs: &[Belief], corners: bool) -> Vec<bool> {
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

    pub(super) fn retain_alphas(&mut self, keep: &[bool]) {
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
    pub(super) fn prune(&mut self) {
        let mut keep = vec![false; self.alphas.len()];
        for n in &self.nodes {
            keep[self.best_alpha(&n.belief.idx, &n.belief.p).1] = true;
        }
        self.retain_alphas(&keep);
    }
}
