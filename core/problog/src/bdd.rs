//! A reduced ordered binary decision diagram manager (hash-consed nodes, memoised apply) with
//! weighted model counting in extended-exponent arithmetic.

use rustc_hash::FxHashMap as HashMap;

use crate::num::Ext;
use crate::Error;

/// A BDD node handle. `FALSE` and `TRUE` are the terminals.
pub type NodeId = u32;
/// The constant false.
pub const FALSE: NodeId = 0;
/// The constant true.
pub const TRUE: NodeId = 1;

#[derive(Clone, Copy)]
struct Node {
    var: u32,
    lo: NodeId,
    hi: NodeId,
}

/// Default limit on the number of nodes in one manager.
pub const MAX_NODES: usize = 60_000_000;

/// A BDD manager; variables are ordered by their index.
pub struct Bdd {
    nodes: Vec<Node>,
    unique: HashMap<(u32, NodeId, NodeId), NodeId>,
    cache: HashMap<(u8, NodeId, NodeId), NodeId>,
    /// Node limit; operations fail with [`Error::Limit`] beyond it.
    pub max_nodes: usize,
}

impl Default for Bdd {
    fn default() -> Self {
        Bdd::new()
    }
}

impl Bdd {
    /// An empty manager.
    pub fn new() -> Bdd {
        let term = Node {
            var: u32::MAX,
            lo: 0,
            hi: 0,
        };
        Bdd {
            nodes: vec![term, term],
            unique: HashMap::default(),
            cache: HashMap::default(),
            max_nodes: MAX_NODES,
        }
    }

    /// Removes every node (keeping the allocated capacity, so a reused manager is cheap).
    pub fn clear(&mut self) {
        self.nodes.truncate(2);
        self.unique.clear();
        self.cache.clear();
    }

    /// Number of nodes allocated (terminals included).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether only the terminals exist.
    pub fn is_empty(&self) -> bool {
        self.nodes.len() == 2
    }

    fn mk(&mut self, var: u32, lo: NodeId, hi: NodeId) -> Result<NodeId, Error> {
        if lo == hi {
            return Ok(lo);
        }
        if let Some(&n) = self.unique.get(&(var, lo, hi)) {
            return Ok(n);
        }
        if self.nodes.len() >= self.max_nodes {
            return Err(Error::Limit(format!(
                "decision diagram larger than {} nodes",
                self.max_nodes
            )));
        }
        let id = self.nodes.len() as NodeId;
        self.nodes.push(Node { var, lo, hi });
        self.unique.insert((var, lo, hi), id);
        Ok(id)
    }

    /// The node `if v then hi else lo`; `v` must come before the variables of `lo` and `hi`.
    pub fn node(&mut self, v: u32, lo: NodeId, hi: NodeId) -> Result<NodeId, Error> {
        debug_assert!(v < self.nodes[lo as usize].var && v < self.nodes[hi as usize].var);
        self.mk(v, lo, hi)
    }

    /// The function "variable `v` is true".
    pub fn var(&mut self, v: u32) -> Result<NodeId, Error> {
        self.mk(v, FALSE, TRUE)
    }

    /// Negation.
    pub fn not(&mut self, a: NodeId) -> Result<NodeId, Error> {
        self.apply(2, a, FALSE)
    }

    /// Conjunction.
    pub fn and(&mut self, a: NodeId, b: NodeId) -> Result<NodeId, Error> {
        self.apply(0, a, b)
    }

    /// Disjunction.
    pub fn or(&mut self, a: NodeId, b: NodeId) -> Result<NodeId, Error> {
        self.apply(1, a, b)
    }

    fn apply(&mut self, op: u8, a: NodeId, b: NodeId) -> Result<NodeId, Error> {
        // Terminal cases.
        match op {
            0 => {
                if a == FALSE || b == FALSE {
                    return Ok(FALSE);
                }
                if a == TRUE || a == b {
                    return Ok(b);
                }
                if b == TRUE {
                    return Ok(a);
                }
            }
            1 => {
                if a == TRUE || b == TRUE {
                    return Ok(TRUE);
                }
                if a == FALSE || a == b {
                    return Ok(b);
                }
                if b == FALSE {
                    return Ok(a);
                }
            }
            _ => {
                if a == FALSE {
                    return Ok(TRUE);
                }
                if a == TRUE {
                    return Ok(FALSE);
                }
            }
        }
        let key = if op < 2 && a > b {
            (op, b, a)
        } else {
            (op, a, b)
        };
        if let Some(&r) = self.cache.get(&key) {
            return Ok(r);
        }
        let na = self.nodes[a as usize];
        let nb = self.nodes[b as usize];
        let var = if op == 2 { na.var } else { na.var.min(nb.var) };
        let (a0, a1) = if na.var == var {
            (na.lo, na.hi)
        } else {
            (a, a)
        };
        let (b0, b1) = if op != 2 && nb.var == var {
            (nb.lo, nb.hi)
        } else {
            (b, b)
        };
        let (lo, hi) = stacker::maybe_grow(64 * 1024, 4 * 1024 * 1024, || -> Result<_, Error> {
            Ok((self.apply(op, a0, b0)?, self.apply(op, a1, b1)?))
        })?;
        let r = self.mk(var, lo, hi)?;
        self.cache.insert(key, r);
        Ok(r)
    }

    /// Weighted model count of `f`: `weights[v]` is the probability that variable `v` is true.
    /// `memo` is scratch space reused between calls.
    pub fn wmc(&self, f: NodeId, weights: &[(Ext, Ext)], memo: &mut HashMap<NodeId, Ext>) -> Ext {
        memo.clear();
        // Iterative post-order walk.
        let mut stack = vec![(f, false)];
        while let Some((n, expanded)) = stack.pop() {
            if n <= TRUE || memo.contains_key(&n) {
                continue;
            }
            let node = self.nodes[n as usize];
            if expanded {
                let val = |x: NodeId, memo: &HashMap<NodeId, Ext>| match x {
                    FALSE => Ext::ZERO,
                    TRUE => Ext::ONE,
                    _ => memo[&x],
                };
                let (p, q) = weights[node.var as usize];
                let v = p
                    .times(val(node.hi, memo))
                    .plus(q.times(val(node.lo, memo)));
                memo.insert(n, v);
            } else {
                stack.push((n, true));
                stack.push((node.hi, false));
                stack.push((node.lo, false));
            }
        }
        match f {
            FALSE => Ext::ZERO,
            TRUE => Ext::ONE,
            _ => memo[&f],
        }
    }
}

impl Bdd {
    /// Weighted model count of `a ∧ b` without building the conjunction. `single` must hold the
    /// counts of `b`'s nodes (as left by [`Bdd::wmc`] of `b`); `pairs` is scratch space.
    pub fn wmc_and(
        &self,
        a: NodeId,
        b: NodeId,
        weights: &[(Ext, Ext)],
        single: &HashMap<NodeId, Ext>,
        pairs: &mut HashMap<(NodeId, NodeId), Ext>,
    ) -> Ext {
        pairs.clear();
        let mut own = HashMap::default();
        self.wmc_and_rec(a, b, weights, single, &mut own, pairs)
    }

    fn wmc_and_rec(
        &self,
        a: NodeId,
        b: NodeId,
        weights: &[(Ext, Ext)],
        single: &HashMap<NodeId, Ext>,
        own: &mut HashMap<NodeId, Ext>,
        pairs: &mut HashMap<(NodeId, NodeId), Ext>,
    ) -> Ext {
        if a == FALSE || b == FALSE {
            return Ext::ZERO;
        }
        if a == TRUE {
            return if b == TRUE { Ext::ONE } else { single[&b] };
        }
        if b == TRUE || a == b {
            if let Some(&v) = own.get(&a) {
                return v;
            }
            let v = self.wmc(a, weights, &mut HashMap::default());
            own.insert(a, v);
            return v;
        }
        if let Some(&v) = pairs.get(&(a, b)) {
            return v;
        }
        let na = self.nodes[a as usize];
        let nb = self.nodes[b as usize];
        let var = na.var.min(nb.var);
        let (a0, a1) = if na.var == var {
            (na.lo, na.hi)
        } else {
            (a, a)
        };
        let (b0, b1) = if nb.var == var {
            (nb.lo, nb.hi)
        } else {
            (b, b)
        };
        let (p, q) = weights[var as usize];
        let v = stacker::maybe_grow(64 * 1024, 4 * 1024 * 1024, || {
            let hi = self.wmc_and_rec(a1, b1, weights, single, own, pairs);
            let lo = self.wmc_and_rec(a0, b0, weights, single, own, pairs);
            p.times(hi).plus(q.times(lo))
        });
        pairs.insert((a, b), v);
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_models() {
        let mut b = Bdd::new();
        let x = b.var(0).unwrap();
        let y = b.var(1).unwrap();
        let f = b.or(x, y).unwrap();
        let nf = b.not(f).unwrap();
        let w = vec![
            (Ext::from_f64(0.5), Ext::from_f64(0.5)),
            (Ext::from_f64(0.2), Ext::from_f64(0.8)),
        ];
        let mut memo = HashMap::default();
        assert!((b.wmc(f, &w, &mut memo).to_f64() - 0.6).abs() < 1e-15);
        assert!((b.wmc(nf, &w, &mut memo).to_f64() - 0.4).abs() < 1e-15);
        let g = b.and(f, nf).unwrap();
        assert_eq!(g, FALSE);
        b.wmc(f, &w, &mut memo);
        let mut pairs = HashMap::default();
        let xf = b.wmc_and(x, f, &w, &memo, &mut pairs).to_f64();
        assert!((xf - 0.5).abs() < 1e-15);
        let nx = b.not(x).unwrap();
        let nxf = b.wmc_and(nx, f, &w, &memo, &mut pairs).to_f64();
        assert!((nxf - 0.1).abs() < 1e-15);
    }
}
