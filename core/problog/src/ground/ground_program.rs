//! The ground program: ground atoms, their rules over literals, and the random choice groups.

use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

use crate::term::Term;

/// Index of a ground atom in [`GroundProgram::atoms`].
pub type AtomId = u32;
/// Index of a random choice group in [`GroundProgram::groups`].
pub type GroupId = u32;

/// A literal of a ground rule body.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Lit {
    /// The atom is true.
    Pos(AtomId),
    /// The atom is false.
    Neg(AtomId),
    /// Choice `index` of the group was made.
    Choice(GroupId, u32),
}

/// One derivation of an answer: the clause (index in the program) and the rule body it gave.
pub type Derivation = (u32, Box<[Lit]>);

/// A random choice: one ground instance of a probabilistic clause or annotated disjunction.
/// Its choices are mutually exclusive; with probability `1 - sum(probs)` none is made.
#[derive(Clone, Debug)]
pub struct Group {
    /// Probability of each head.
    pub probs: Vec<f64>,
}

/// The ground program found so far.
#[derive(Clone, Debug, Default)]
pub struct GroundProgram {
    /// Ground atoms (internal auxiliary atoms are `'$aux'(N)`).
    pub atoms: Vec<Term>,
    /// Atom ids by term.
    pub atom_ids: HashMap<Term, AtomId>,
    /// Rules per atom: each body is a sorted conjunction of literals (empty = fact).
    pub rules: Vec<Vec<Box<[Lit]>>>,
    /// Atoms that have an empty-body rule (certainly true).
    pub certain: Vec<bool>,
    /// Random choice groups.
    pub groups: Vec<Group>,
    /// Every rule body recorded for a non-ground answer atom with the clause that derived it,
    /// also those that an empty body made redundant. ProbLog keeps a non-ground answer per
    /// clause and refuses it when one of them is probabilistic.
    pub nonground_rules: HashMap<AtomId, Vec<Derivation>>,
    rule_set: HashSet<(AtomId, Box<[Lit]>)>,
}

impl GroundProgram {
    pub(super) fn atom(&mut self, t: Term) -> AtomId {
        if let Some(&id) = self.atom_ids.get(&t) {
            return id;
        }
        let id = self.atoms.len() as AtomId;
        self.atoms.push(t.clone());
        self.atom_ids.insert(t, id);
        self.rules.push(Vec::new());
        self.certain.push(false);
        id
    }

    /// A new atom for `t` that is not shared by term (an answer of one call of an
    /// instantiation-sensitive predicate).
    pub(super) fn fresh_atom(&mut self, t: Term) -> AtomId {
        let id = self.atoms.len() as AtomId;
        self.atoms.push(t);
        self.rules.push(Vec::new());
        self.certain.push(false);
        id
    }

    /// A new atom named `t` that is certainly true.
    pub fn certain_atom(&mut self, t: Term) -> AtomId {
        let id = self.fresh_atom(t);
        self.add_rule(id, Box::new([]));
        id
    }

    /// A new atom named `t` that holds exactly when atom `a` does not (a query `\+ A`).
    pub fn negation_atom(&mut self, t: Term, a: AtomId) -> AtomId {
        let id = self.fresh_atom(t);
        self.add_rule(id, Box::new([Lit::Neg(a)]));
        id
    }

    pub(super) fn add_rule(&mut self, atom: AtomId, body: Box<[Lit]>) {
        if self.certain[atom as usize] {
            return;
        }
        if self.rule_set.insert((atom, body.clone())) {
            if body.is_empty() {
                self.certain[atom as usize] = true;
                self.rules[atom as usize] = vec![body];
            } else {
                self.rules[atom as usize].push(body);
            }
        }
    }
}
