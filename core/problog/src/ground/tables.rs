//! Call tables: one per call variant, with its answers and its evaluation state.

use rustc_hash::FxHashSet as HashSet;

use super::AtomId;
use crate::term::Term;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum TState {
    Evaluating(usize),
    Incomplete { epoch: u64, low: usize },
    Complete,
}

#[derive(Debug)]
pub(super) struct Table {
    pub(super) pred: usize,
    pub(super) key: Term,
    pub(super) key_vars: u32,
    pub(super) answers: Vec<(Term, u32, AtomId)>,
    pub(super) answer_set: HashSet<AtomId>,
    pub(super) state: TState,
    pub(super) low: usize,
    pub(super) loop_dep: bool,
}
