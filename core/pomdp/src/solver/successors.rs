//! Successor beliefs b^{a,o} of a belief for every observation at once, in reused buffers (shared by the
//! backups of both bounds and by the trials).

use crate::{Belief, Pomdp};

/// Unnormalised successor beliefs b^{a,o}(s') = O(o|s',a) Σ_s T(s'|s,a) b(s), for every o.
pub(super) struct Successors {
    pub(super) idx: Vec<Vec<u32>>,
    pub(super) p: Vec<Vec<f64>>,
    pub(super) mass: Vec<f64>,
    pub(super) active: Vec<u32>,
    acc: Vec<f64>,
    touched: Vec<u32>,
}

impl Successors {
    pub(super) fn new(ns: usize, no: usize) -> Self {
        Successors {
            idx: vec![Vec::new(); no],
            p: vec![Vec::new(); no],
            mass: vec![0.0; no],
            active: Vec::new(),
            acc: vec![0.0; ns],
            touched: Vec::new(),
        }
    }

    pub(super) fn compute(&mut self, m: &Pomdp, b: &Belief, a: usize) {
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

    pub(super) fn normalised(&self, o: usize) -> Belief {
        let m = self.mass[o];
        Belief {
            idx: self.idx[o].clone(),
            p: self.p[o].iter().map(|x| x / m).collect(),
        }
    }
}
