//! Evidence propagation as `problog FILE` does it (its default `--propagate-evidence`): the
//! evidence values are pushed down the ground program (a false atom falsifies its rules; a rule
//! with one undecided literal left takes that literal's value; a true atom with one possible rule
//! makes all its literals true; a made choice excludes the other choices of its group), and answers
//! of non-ground queries that this makes certainly false are not reported. It changes which
//! zero-probability answers are listed, never a probability.

use rustc_hash::FxHashMap as HashMap;

use crate::ground::{AtomId, GroundProgram, GroupId, Lit};

/// Values fixed by propagating the evidence.
#[derive(Default)]
pub struct Propagated {
    atoms: HashMap<AtomId, bool>,
    choices: HashMap<(GroupId, u32), bool>,
}

enum Item {
    Atom(AtomId, bool),
    Choice(GroupId, u32, bool),
}

fn push_lit(queue: &mut Vec<Item>, l: Lit, v: bool) {
    match l {
        Lit::Pos(a) => queue.push(Item::Atom(a, v)),
        Lit::Neg(a) => queue.push(Item::Atom(a, !v)),
        Lit::Choice(g, i) => queue.push(Item::Choice(g, i, v)),
    }
}

impl Propagated {
    fn lit(&self, l: Lit) -> Option<bool> {
        match l {
            Lit::Pos(a) => self.atoms.get(&a).copied(),
            Lit::Neg(a) => self.atoms.get(&a).map(|v| !v),
            Lit::Choice(g, i) => self.choices.get(&(g, i)).copied(),
        }
    }

    /// Propagates `evidence` through `gp`.
    pub fn new(gp: &GroundProgram, evidence: &[(AtomId, bool)]) -> Propagated {
        let mut p = Propagated::default();
        let mut queue: Vec<Item> = evidence.iter().map(|&(a, v)| Item::Atom(a, v)).collect();
        while let Some(item) = queue.pop() {
            match item {
                Item::Choice(g, i, v) => {
                    if p.choices.contains_key(&(g, i)) {
                        continue;
                    }
                    p.choices.insert((g, i), v);
                    if v {
                        for j in 0..gp.groups[g as usize].probs.len() as u32 {
                            if j != i {
                                queue.push(Item::Choice(g, j, false));
                            }
                        }
                    }
                }
                Item::Atom(a, v) => {
                    if p.atoms.contains_key(&a) {
                        continue;
                    }
                    p.atoms.insert(a, v);
                    let rules = &gp.rules[a as usize];
                    if v {
                        let open: Vec<&Box<[Lit]>> = rules
                            .iter()
                            .filter(|b| !b.iter().any(|&l| p.lit(l) == Some(false)))
                            .collect();
                        if open.len() == 1 {
                            for &l in open[0].iter() {
                                if p.lit(l).is_none() {
                                    push_lit(&mut queue, l, true);
                                }
                            }
                        }
                    } else {
                        for body in rules {
                            if body.iter().any(|&l| p.lit(l) == Some(false)) {
                                continue;
                            }
                            let open: Vec<Lit> = body
                                .iter()
                                .copied()
                                .filter(|&l| p.lit(l) != Some(true))
                                .collect();
                            if open.len() == 1 {
                                push_lit(&mut queue, open[0], false);
                            }
                        }
                    }
                }
            }
        }
        p
    }

    /// Whether `a` is certainly false given the propagated values.
    pub fn is_false(&self, gp: &GroundProgram, a: AtomId) -> bool {
        let mut memo = HashMap::default();
        self.false_rec(gp, a, &mut memo, 0)
    }

    fn false_rec(
        &self,
        gp: &GroundProgram,
        a: AtomId,
        memo: &mut HashMap<AtomId, Option<bool>>,
        depth: usize,
    ) -> bool {
        if let Some(&v) = self.atoms.get(&a) {
            return !v;
        }
        match memo.get(&a) {
            Some(Some(v)) => return *v,
            Some(None) => return false,
            None => {}
        }
        if depth > 10_000 {
            return false;
        }
        memo.insert(a, None);
        let result = gp.rules[a as usize].iter().all(|body| {
            body.iter().any(|&l| match l {
                Lit::Pos(b) => self.false_rec(gp, b, memo, depth + 1),
                Lit::Neg(b) => self.atoms.get(&b) == Some(&true),
                Lit::Choice(g, i) => self.choices.get(&(g, i)) == Some(&false),
            })
        });
        memo.insert(a, Some(result));
        result
    }

    /// Whether some rule body in `bodies` is certainly true given the propagated values.
    pub fn any_true(&self, gp: &GroundProgram, bodies: &[&[Lit]]) -> bool {
        let mut visiting = Vec::new();
        bodies.iter().any(|b| self.body_true(gp, b, &mut visiting))
    }

    fn body_true(&self, gp: &GroundProgram, body: &[Lit], visiting: &mut Vec<AtomId>) -> bool {
        body.iter().all(|&l| match l {
            Lit::Pos(b) => self.atom_true(gp, b, visiting),
            Lit::Neg(b) => self.atoms.get(&b) == Some(&false),
            Lit::Choice(g, i) => self.choices.get(&(g, i)) == Some(&true),
        })
    }

    fn atom_true(&self, gp: &GroundProgram, a: AtomId, visiting: &mut Vec<AtomId>) -> bool {
        if gp.certain[a as usize] || self.atoms.get(&a) == Some(&true) {
            return true;
        }
        if visiting.contains(&a) || visiting.len() > 10_000 {
            return false;
        }
        visiting.push(a);
        let r = gp.rules[a as usize]
            .iter()
            .any(|b| self.body_true(gp, b, visiting));
        visiting.pop();
        r
    }
}
