//! `subquery(Goal, P)` and `subquery(Goal, P, Evidence)`: ProbLog 2.3.0's probability of a goal as a
//! number inside the program. As ProbLog does, the goal is grounded and evaluated in a fresh engine
//! over the same clauses, with only the listed evidence (`E` true, `\+ E` false; the program's own
//! `evidence/1,2` does not apply); each answer of a non-ground goal gives one solution, and the
//! subquery itself is deterministic in the calling program.

use std::cell::Cell;

use super::{gerr, Grounder, Lit, Sink};
use crate::program::Goal;
use crate::term::{Show, Term};
use crate::{Engine, Error};

/// Subqueries nested deeper than this (a goal whose subquery reaches itself) are an error.
const MAX_NESTING: usize = 64;

thread_local! {
    static NESTING: Cell<usize> = const { Cell::new(0) };
}

/// `t` with its variables renumbered `Var(0..)` in order of first occurrence.
fn renumber(t: &Term, map: &mut Vec<u32>) -> Term {
    match t {
        Term::Var(v) => {
            let k = map.iter().position(|x| x == v).unwrap_or_else(|| {
                map.push(*v);
                map.len() - 1
            });
            Term::Var(k as u32)
        }
        Term::App(a) => Term::app(a.name, a.args.iter().map(|x| renumber(x, map)).collect()),
        _ => t.clone(),
    }
}

impl Grounder {
    /// Solves `subquery/2,3` (see the module documentation).
    pub(super) fn subquery(
        &mut self,
        args: &[Term],
        loc: crate::Loc,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        let what = format!("subquery/{}", args.len());
        let goal = renumber(&self.full(&args[0])?, &mut Vec::new());
        if !matches!(goal, Term::Atom(_) | Term::App(_)) {
            return Err(gerr(format!(
                "{loc}: {what}: the goal is not callable: {}",
                Show(&goal)
            )));
        }
        let mut evidence = Vec::new();
        if let Some(list) = args.get(2) {
            let list = self.full(list)?;
            let items = match self.list_items(&list) {
                Some((items, tail)) if tail.is_atom("[]") => items,
                _ => {
                    return Err(gerr(format!(
                        "{loc}: {what}: the evidence is not a list: {}",
                        Show(&list)
                    )))
                }
            };
            for e in items {
                let (atom, value) = match e.functor() {
                    Some((n, 1)) if n.as_str() == "\\+" => (e.args()[0].clone(), false),
                    _ => (e.clone(), true),
                };
                if !atom.is_ground() || !matches!(atom, Term::Atom(_) | Term::App(_)) {
                    return Err(gerr(format!(
                        "{loc}: unsupported: {what} with non-ground or non-atomic evidence {}",
                        Show(&e)
                    )));
                }
                evidence.push((atom, value));
            }
        }
        let answers = self
            .evaluate_subquery(&goal, &evidence)
            .map_err(|e| match e {
                Error::Grounding(m) | Error::Probability(m) | Error::InconsistentEvidence(m)
                    if !m.starts_with(|c: char| c.is_ascii_digit()) =>
                {
                    gerr(format!("{loc}: {what} of {}: {m}", Show(&goal)))
                }
                e => e,
            })?;
        for (answer, p) in answers {
            let m = self.mark();
            if self.unify(&args[0], &answer) && self.unify(&args[1], &Term::float(p)) {
                self.solve(conts, lits, sink)?;
            }
            self.undo(m);
        }
        Ok(())
    }

    /// The answers of `goal` with their probabilities given `evidence`, in a fresh engine.
    fn evaluate_subquery(
        &self,
        goal: &Term,
        evidence: &[(Term, bool)],
    ) -> Result<Vec<(Term, f64)>, Error> {
        let depth = NESTING.with(|n| n.get());
        if depth >= MAX_NESTING {
            return Err(Error::Limit(format!(
                "subqueries nested {MAX_NESTING} deep (does {} reach itself through subquery?)",
                Show(goal)
            )));
        }
        NESTING.with(|n| n.set(depth + 1));
        let result = (|| {
            let mut engine = Engine::without_directives(self.prog.clone());
            let ids = engine.add_query(goal)?;
            for (k, (atom, value)) in evidence.iter().enumerate() {
                if evidence[..k].iter().any(|(a, v)| a == atom && v != value) {
                    return Err(Error::InconsistentEvidence(format!(
                        "inconsistent evidence: {} is given as both true and false",
                        Show(atom)
                    )));
                }
                engine.add_evidence(atom, *value)?;
            }
            let probs = engine.probabilities()?.to_vec();
            let mut out = Vec::with_capacity(ids.len());
            for q in ids {
                let term = engine.queries()[q].term.clone();
                if !term.is_ground() {
                    return Err(gerr(format!(
                        "unsupported: a non-ground answer {}",
                        Show(&term)
                    )));
                }
                out.push((term, probs[q]));
            }
            Ok(out)
        })();
        NESTING.with(|n| n.set(depth));
        result
    }
}
