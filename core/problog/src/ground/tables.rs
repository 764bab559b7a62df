//! Call tables: one per call variant, with its answers and its evaluation state.

use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

use super::AtomId;
use crate::term::Term;

/// Where a table is in its evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum TState {
    /// On the call stack at this position.
    Evaluating(usize),
    /// Evaluated once, but depends on a table lower on the stack (its SCC leader).
    Incomplete { epoch: u64, low: usize },
    /// All answers found.
    Complete,
}

/// The table of one call variant.
#[derive(Debug)]
pub(super) struct Table {
    /// The predicate called.
    pub(super) pred: usize,
    /// The call, variables renamed canonically.
    pub(super) key: Term,
    /// Number of variables in `key`.
    pub(super) key_vars: u32,
    /// Answers: term (canonical variables), its variable count, its ground atom.
    pub(super) answers: Vec<(Term, u32, AtomId)>,
    /// The atoms of `answers`.
    pub(super) answer_set: HashSet<AtomId>,
    /// Answer atoms by term, for an instantiation-sensitive predicate (whose answers are atoms of
    /// this call, not shared with other calls).
    pub(super) answer_atoms: HashMap<Term, AtomId>,
    /// Evaluation state.
    pub(super) state: TState,
    /// Lowest stack position it depends on during its current evaluation.
    pub(super) low: usize,
    /// Whether its current evaluation consumed an unfinished table.
    pub(super) loop_dep: bool,
}

impl Table {
    /// A table for `key` not evaluated yet (marked complete until evaluation starts).
    pub(super) fn new(pred: usize, key: Term, key_vars: u32) -> Table {
        Table {
            pred,
            key,
            key_vars,
            answers: Vec::new(),
            answer_set: HashSet::default(),
            answer_atoms: HashMap::default(),
            state: TState::Complete,
            low: 0,
            loop_dep: false,
        }
    }
}
