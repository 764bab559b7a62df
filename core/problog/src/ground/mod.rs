//! Relevance-driven grounding: tabled top-down resolution from the queries and evidence.
//!
//! Every call to a user predicate is tabled by its variant. Recursive calls that reach a table
//! still being evaluated consume its current answers, and the leader of each strongly connected
//! group of tables re-runs the group until no new answer appears (linear tabling), so positive
//! cycles terminate and yield every answer. Each answer records its ground rules
//! (`atom :- literals`), giving the ground program that [`crate::compile`] turns into decision
//! diagrams. A probabilistic clause or annotated disjunction gets one random choice group per
//! ground substitution of all its variables (as in ProbLog 2), with probabilities evaluated after
//! the body (flexible probabilities). Tables persist, so grounding more atoms later (new evidence)
//! reuses all earlier work.
//!
//! The module follows those seams: `ground_program` holds the output (atoms, rules, random
//! choice groups); `unify` the variable bindings, unification and term copying; `tables` and
//! `tabling` the call tables and linear tabling; `solve` the resolution of body goals (conjunction,
//! disjunction, negation, calls); `builtin_goals` the built-in predicates; `meta_call` call/N, try_call/N, forall/2
//! and clause/2; `findall` findall/3 and all/3, with `findall_order` replaying ProbLog's order of
//! findall's proofs; `goal_query` a conjunctive goal grounded as a query.

mod builtin_goals;
mod findall;
mod findall_order;
mod goal_query;
mod ground_program;
mod meta_call;
mod solve;
mod subquery;
mod tables;
mod tabling;
mod unify;

use rustc_hash::FxHashMap as HashMap;
use std::rc::Rc;

use crate::program::Program;
use crate::term::{Show, Term};
use crate::Error;

pub use ground_program::{AtomId, Derivation, GroundProgram, Group, GroupId, Lit};
use tables::{TState, Table};

/// Default limit on nested tabled calls.
pub const MAX_CALL_DEPTH: usize = 20_000;
/// Limit on the depth of terms built during grounding.
pub const MAX_TERM_DEPTH: usize = 5_000;

type Sink<'s> = dyn FnMut(&mut Grounder, &[Lit]) -> Result<(), Error> + 's;

/// The grounder: program, tables and the ground program they produced.
pub struct Grounder {
    prog: Rc<Program>,
    /// The ground program accumulated over every grounding call.
    pub gp: GroundProgram,
    bind: Vec<Option<Term>>,
    trail: Vec<u32>,
    tables: Vec<Table>,
    table_ids: HashMap<Term, u32>,
    stack: Vec<u32>,
    members: Vec<u32>,
    epoch: u64,
    answers_added: u64,
    min_hit: usize,
    unify_work: Vec<(Term, Term)>,
    group_ids: HashMap<(u32, Term), GroupId>,
    aux_ids: HashMap<(usize, Term), AtomId>,
    /// Limit on nested tabled calls.
    pub max_depth: usize,
}

fn gerr(msg: impl Into<String>) -> Error {
    Error::Grounding(msg.into())
}

impl Grounder {
    /// A grounder for `prog`.
    pub fn new(prog: Rc<Program>) -> Grounder {
        Grounder {
            prog,
            gp: GroundProgram::default(),
            bind: Vec::new(),
            trail: Vec::new(),
            tables: Vec::new(),
            table_ids: HashMap::default(),
            stack: Vec::new(),
            members: Vec::new(),
            epoch: 0,
            answers_added: 0,
            min_hit: usize::MAX,
            unify_work: Vec::new(),
            group_ids: HashMap::default(),
            aux_ids: HashMap::default(),
            max_depth: MAX_CALL_DEPTH,
        }
    }

    /// The program being grounded.
    pub fn program(&self) -> &Rc<Program> {
        &self.prog
    }

    // ---- top level -------------------------------------------------------------------------

    /// Grounds `atom` (a template with `nvars` clause-local variables) and returns its answers.
    /// Errors for unknown predicates and for built-ins used as queries.
    pub fn ground_atom(&mut self, atom: &Term, nvars: u32) -> Result<Vec<(Term, AtomId)>, Error> {
        let (name, arity) = atom
            .functor()
            .ok_or_else(|| gerr(format!("not an atom: {}", Show(atom))))?;
        let pred = match self.prog.pred_ids.get(&(name, arity)) {
            Some(&p) if self.prog.preds[p].defined => p,
            _ if self.prog.unknown_fails => return Ok(Vec::new()),
            _ => {
                return Err(gerr(format!(
                    "unknown predicate {name}/{arity}: no clauses found"
                )));
            }
        };
        let saved = self.mark();
        let base = self.alloc(nvars);
        let t = Self::instantiate(atom, base);
        let result = self.call(pred, &t).map(|tid| {
            self.tables[tid as usize]
                .answers
                .iter()
                .map(|(a, _, id)| (a.clone(), *id))
                .collect()
        });
        self.undo(saved);
        self.finish_top_level(result.is_err());
        result
    }

    /// Ends a top-level grounding call: after an error, forgets the tables it left unfinished
    /// (their recorded rules stay valid).
    fn finish_top_level(&mut self, failed: bool) {
        if failed {
            for t in &mut self.tables {
                if t.state != TState::Complete {
                    self.table_ids.remove(&t.key);
                    t.state = TState::Complete;
                }
            }
        }
        self.stack.clear();
        self.members.clear();
    }
}
