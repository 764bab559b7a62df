//! Knowledge compilation of one component of the ground program into a BDD.
//!
//! Variables: each choice group gets consecutive BDD variables `b_0..b_k` with
//! `P(b_i) = p_i / (1 - p_0 - … - p_{i-1})`; choice `i` is `¬b_0 ∧ … ∧ ¬b_{i-1} ∧ b_i`, which makes
//! the choices of an annotated disjunction mutually exclusive with exactly the right
//! probabilities and no constraint to condition on. Atoms are compiled strongly connected
//! component by component (dependencies first); a component with positive cycles is solved by
//! least-fixpoint iteration on canonical BDDs, which is the least-model semantics of ProbLog.
//! Negative cycles are refused.

use rustc_hash::FxHashMap as HashMap;

use crate::bdd::{Bdd, NodeId, FALSE, TRUE};
use crate::ground::{AtomId, GroundProgram, GroupId, Lit};
use crate::num::Ext;
use crate::Error;

/// The compiled form of a set of root atoms.
pub struct Compiled {
    /// The manager holding every node.
    pub bdd: Bdd,
    /// The BDD of each root atom.
    pub roots: HashMap<AtomId, NodeId>,
    /// `(P(var), 1 - P(var))` per BDD variable.
    pub weights: Vec<(Ext, Ext)>,
}

/// The random groups an atom's truth depends on (deterministic atoms contribute none), in
/// depth-first discovery order, each with the highest choice index used.
pub fn support(gp: &GroundProgram, roots: &[AtomId]) -> Vec<(GroupId, u32)> {
    let mut seen: rustc_hash::FxHashSet<AtomId> = rustc_hash::FxHashSet::default();
    let mut group_pos: HashMap<GroupId, usize> = HashMap::default();
    let mut groups: Vec<(GroupId, u32)> = Vec::new();
    let mut stack: Vec<AtomId> = Vec::new();
    for &r in roots {
        if !seen.insert(r) {
            continue;
        }
        stack.push(r);
        while let Some(a) = stack.pop() {
            // Push in reverse so the first literal is explored first.
            let mut next = Vec::new();
            for body in &gp.rules[a as usize] {
                for lit in body.iter() {
                    match *lit {
                        Lit::Pos(b) | Lit::Neg(b) => {
                            if seen.insert(b) {
                                next.push(b);
                            }
                        }
                        Lit::Choice(g, i) => match group_pos.get(&g) {
                            Some(&k) => groups[k].1 = groups[k].1.max(i),
                            None => {
                                group_pos.insert(g, groups.len());
                                groups.push((g, i));
                            }
                        },
                    }
                }
            }
            stack.extend(next.into_iter().rev());
        }
    }
    groups
}

struct Builder<'a> {
    gp: &'a GroundProgram,
    bdd: Bdd,
    var_base: HashMap<GroupId, u32>,
    choice_cache: HashMap<(GroupId, u32), NodeId>,
    node: HashMap<AtomId, NodeId>,
}

impl Builder<'_> {
    fn choice(&mut self, g: GroupId, i: u32) -> Result<NodeId, Error> {
        if let Some(&n) = self.choice_cache.get(&(g, i)) {
            return Ok(n);
        }
        let base = self.var_base[&g];
        // ¬b_0 ∧ … ∧ ¬b_{i-1} ∧ b_i is a chain in variable order: build it node by node.
        let mut n = self.bdd.node(base + i, FALSE, TRUE)?;
        for k in (0..i).rev() {
            n = self.bdd.node(base + k, n, FALSE)?;
        }
        self.choice_cache.insert((g, i), n);
        Ok(n)
    }

    fn lit(&mut self, l: Lit) -> Result<NodeId, Error> {
        match l {
            Lit::Pos(a) => Ok(self.node.get(&a).copied().unwrap_or(FALSE)),
            Lit::Neg(a) => {
                let n = self.node.get(&a).copied().unwrap_or(FALSE);
                self.bdd.not(n)
            }
            Lit::Choice(g, i) => self.choice(g, i),
        }
    }

    fn rules(&mut self, a: AtomId) -> Result<NodeId, Error> {
        let gp = self.gp;
        let mut acc = FALSE;
        for body in &gp.rules[a as usize] {
            let mut conj = TRUE;
            for &l in body.iter() {
                let n = self.lit(l)?;
                conj = self.bdd.and(conj, n)?;
                if conj == FALSE {
                    break;
                }
            }
            acc = self.bdd.or(acc, conj)?;
            if acc == TRUE {
                break;
            }
        }
        Ok(acc)
    }
}

fn deps(gp: &GroundProgram, a: AtomId) -> impl Iterator<Item = (AtomId, bool)> + '_ {
    gp.rules[a as usize].iter().flat_map(|b| {
        b.iter().filter_map(|l| match *l {
            Lit::Pos(x) => Some((x, true)),
            Lit::Neg(x) => Some((x, false)),
            Lit::Choice(..) => None,
        })
    })
}

/// Strongly connected components of the atoms reachable from `roots`, dependencies first
/// (iterative Tarjan).
fn sccs(gp: &GroundProgram, roots: &[AtomId]) -> Vec<Vec<AtomId>> {
    let mut index: HashMap<AtomId, (usize, usize)> = HashMap::default(); // (index, lowlink)
    let mut on_stack: HashMap<AtomId, bool> = HashMap::default();
    let mut stack: Vec<AtomId> = Vec::new();
    let mut out = Vec::new();
    let mut counter = 0;
    for &r in roots {
        if index.contains_key(&r) {
            continue;
        }
        let mut work: Vec<(AtomId, Vec<AtomId>, usize)> = Vec::new();
        index.insert(r, (counter, counter));
        counter += 1;
        stack.push(r);
        on_stack.insert(r, true);
        work.push((r, deps(gp, r).map(|d| d.0).collect(), 0));
        while let Some((v, succ, i)) = work.last_mut() {
            let v = *v;
            if *i < succ.len() {
                let w = succ[*i];
                *i += 1;
                match index.get(&w) {
                    None => {
                        index.insert(w, (counter, counter));
                        counter += 1;
                        stack.push(w);
                        on_stack.insert(w, true);
                        work.push((w, deps(gp, w).map(|d| d.0).collect(), 0));
                    }
                    Some(&(wi, _)) => {
                        if on_stack.get(&w).copied().unwrap_or(false) {
                            let e = index.get_mut(&v).expect("indexed");
                            e.1 = e.1.min(wi);
                        }
                    }
                }
            } else {
                work.pop();
                let (vi, vl) = index[&v];
                if let Some((parent, _, _)) = work.last() {
                    let p = index.get_mut(parent).expect("indexed");
                    p.1 = p.1.min(vl);
                }
                if vl == vi {
                    let mut comp = Vec::new();
                    loop {
                        let w = stack.pop().expect("scc stack");
                        on_stack.insert(w, false);
                        comp.push(w);
                        if w == v {
                            break;
                        }
                    }
                    out.push(comp);
                }
            }
        }
    }
    out
}

/// Compiles the given root atoms (one component) into `bdd` (cleared first; pass a reused
/// manager to keep its allocations).
pub fn compile(gp: &GroundProgram, roots: &[AtomId], mut bdd: Bdd) -> Result<Compiled, Error> {
    bdd.clear();
    let groups = support(gp, roots);
    let mut var_base = HashMap::default();
    let mut weights = Vec::new();
    for &(g, max_i) in &groups {
        var_base.insert(g, weights.len() as u32);
        let probs = &gp.groups[g as usize].probs;
        let mut rest = 1.0f64;
        // The last head of a group whose probabilities sum to 1 is certain once the others are
        // false (exactly, as in ProbLog, not 1 - 2e-16 from the rounding of `rest`).
        let sums_to_one = (probs.iter().sum::<f64>() - 1.0).abs() < 1e-12;
        for (i, &p) in probs.iter().take(max_i as usize + 1).enumerate() {
            let w = if sums_to_one && i + 1 == probs.len() {
                1.0
            } else if rest <= 0.0 {
                0.0
            } else {
                (p / rest).clamp(0.0, 1.0)
            };
            weights.push((Ext::from_f64(w), Ext::from_f64(1.0 - w)));
            rest -= p;
        }
    }
    let mut b = Builder {
        gp,
        bdd,
        var_base,
        choice_cache: HashMap::default(),
        node: HashMap::default(),
    };
    for comp in sccs(gp, roots) {
        let cyclic = comp.len() > 1 || deps(gp, comp[0]).any(|(d, _)| d == comp[0]);
        if !cyclic {
            let n = b.rules(comp[0])?;
            b.node.insert(comp[0], n);
            continue;
        }
        let members: rustc_hash::FxHashSet<AtomId> = comp.iter().copied().collect();
        for &a in &comp {
            if deps(gp, a).any(|(d, pos)| !pos && members.contains(&d)) {
                return Err(Error::Grounding(format!(
                    "unsupported: negation in a cycle (through {})",
                    crate::term::Show(&gp.atoms[a as usize])
                )));
            }
        }
        for &a in &comp {
            b.node.insert(a, FALSE);
        }
        loop {
            let mut changed = false;
            for &a in &comp {
                let n = b.rules(a)?;
                if b.node[&a] != n {
                    b.node.insert(a, n);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }
    let roots = roots
        .iter()
        .map(|&r| (r, b.node.get(&r).copied().unwrap_or(FALSE)))
        .collect();
    Ok(Compiled {
        bdd: b.bdd,
        roots,
        weights,
    })
}
