//! `library(cut)`: ProbLog 2.3.0's indexed soft cut. `cut(r(A…))` tries the clauses of `r/N+1`
//! in the order of their first argument (the index, sorted in ProbLog's standard order, not in
//! file order) and takes the first one that succeeds: index `i_k` answers when `r(i_k, A…)`
//! succeeds and no `r(i_j, A…)` with `j < k` does (A… as in the call). `cut(r(A…), I)` also
//! gives the index; with `I` bound it is `r(I, A…)`. This is what ProbLog's `cut.pl` computes
//! (`all/3` over `clause/2`, `sort/2`, then `\+ (Value = Index, call(RCall))` in turn); here each
//! cut target becomes a helper predicate whose clauses are written out once the program is read.

use super::{err, Builder};
use crate::parser::{Loc, ParsedClause};
use crate::program::Goal;
use crate::term::{Show, Sym, Term};
use crate::Error;

/// One `cut/1` or `cut/2` target: the indexed predicate and the helper that implements the cut.
#[derive(Clone, Debug)]
pub(super) struct CutTarget {
    /// Name and arity (index included) of the indexed predicate.
    indexed: (Sym, usize),
    /// `cut/2` (the index is the helper's first argument).
    with_index: bool,
    /// The helper predicate's name.
    helper: Sym,
    /// The first call, for errors.
    loc: Loc,
}

fn app(name: &str, args: Vec<Term>) -> Term {
    Term::app(Sym::new(name), args)
}

/// `g_1, …, g_n` (`true` for none).
fn conj(goals: Vec<Term>) -> Term {
    let mut it = goals.into_iter().rev();
    let Some(last) = it.next() else {
        return Term::atom("true");
    };
    it.fold(last, |acc, g| app(",", vec![g, acc]))
}

impl Builder {
    /// The goal for `cut/1,2` when `library(cut)` is loaded, else `None`.
    pub(super) fn cut_goal(&mut self, t: &Term, loc: Loc) -> Result<Option<Goal>, Error> {
        let Some((name, arity @ 1..=2)) = t.functor() else {
            return Ok(None);
        };
        if !self.prog.cut_loaded || name.as_str() != "cut" {
            return Ok(None);
        }
        let Some(term) = self.register_cut(t, loc) else {
            return Err(err(
                loc,
                format!(
                    "unsupported: library(cut) cut/{arity} of a goal that is not a callable term: {}",
                    Show(&t.args()[0])
                ),
            ));
        };
        let pred = self.pred_id(term.functor().expect("helper call").0, term.args().len());
        Ok(Some(Goal::Call { term, pred, loc }))
    }

    /// Registers the cut helpers for every `cut/1,2` term written in `t` (also as an argument,
    /// as in `call(cut(G))`), so that a meta-call reaching it calls the same helper.
    pub(super) fn register_cut_terms(&mut self, t: &Term, loc: Loc) {
        if !self.prog.cut_loaded {
            return;
        }
        let mut stack = vec![t];
        while let Some(t) = stack.pop() {
            if let Some((name, 1..=2)) = t.functor() {
                if name.as_str() == "cut" {
                    if let Some(term) = self.register_cut(t, loc) {
                        let (helper, n) = term.functor().expect("helper call");
                        self.pred_id(helper, n);
                    }
                }
            }
            stack.extend(t.args());
        }
    }

    /// Registers the helper of the cut term `t` (`cut(G)` or `cut(G, I)`, `G` callable) and
    /// returns the call of it that `t` stands for.
    fn register_cut(&mut self, t: &Term, loc: Loc) -> Option<Term> {
        let (term, helper, indexed) = cut_helper_call(t)?;
        if !self.cuts.iter().any(|c| c.helper == helper) {
            self.cuts.push(CutTarget {
                indexed,
                with_index: t.args().len() == 2,
                helper,
                loc,
            });
        }
        Some(term)
    }

    /// Writes out the clauses of every cut helper, now that all clauses of the indexed
    /// predicates are known.
    pub(super) fn finish_cuts(&mut self) -> Result<(), Error> {
        for target in std::mem::take(&mut self.cuts) {
            let (pred, arity) = target.indexed;
            let indices =
                cut_indices(&self.prog, pred, arity).map_err(|why| err(target.loc, why))?;
            let first = u32::from(target.with_index);
            let args: Vec<Term> = (first..first + arity as u32 - 1).map(Term::Var).collect();
            let index = target.with_index.then_some(Term::Var(0));
            let mut head = index.iter().cloned().collect::<Vec<_>>();
            head.extend(args.iter().cloned());
            let head = Term::app(target.helper, head);
            let hid = self.pred_id(target.helper, head.args().len());
            self.prog.preds[hid].defined = true;
            for body in cut_bodies(&indices, pred, index.as_ref(), &args) {
                self.add(ParsedClause {
                    term: app(":-", vec![head.clone(), conj(body)]),
                    nvars: first + arity as u32 - 1,
                    var_names: Vec::new(),
                    loc: target.loc,
                })?;
            }
        }
        Ok(())
    }
}

/// For a cut term `cut(r(A…))` or `cut(r(A…), I)`: the call of its helper predicate, the
/// helper's name and the indexed predicate `r/N+1`; `None` if `r(A…)` is not callable.
pub(crate) fn cut_helper_call(t: &Term) -> Option<(Term, Sym, (Sym, usize))> {
    let call = &t.args()[0];
    let (pred, n) = call.functor()?;
    let with_index = t.args().len() == 2;
    let helper = Sym::new(&format!(
        "$cut{}({pred}/{})",
        if with_index { "2" } else { "" },
        n + 1
    ));
    let mut args = Vec::with_capacity(n + 1);
    if with_index {
        args.push(t.args()[1].clone());
    }
    args.extend(call.args().iter().cloned());
    Some((Term::app(helper, args), helper, (pred, n + 1)))
}

/// The indices (first arguments) of the clauses of `pred/arity`, in ProbLog's standard order
/// without duplicates.
fn cut_indices(prog: &super::Program, pred: Sym, arity: usize) -> Result<Vec<Term>, String> {
    let mut indices: Vec<Term> = Vec::new();
    if let Some(&pid) = prog.pred_ids.get(&(pred, arity)) {
        for &(cid, hi) in &prog.preds[pid].heads {
            let index = &prog.clauses[cid as usize].heads[hi as usize].atom.args()[0];
            if !index.is_ground() {
                return Err(format!(
                    "unsupported: library(cut) over {pred}/{arity}: a clause's index (first argument) is not ground: {}",
                    Show(index)
                ));
            }
            indices.push(index.clone());
        }
    }
    indices.sort_by(crate::builtins::standard_order);
    indices.dedup_by(|a, b| crate::builtins::standard_order(a, b).is_eq());
    Ok(indices)
}

/// The bodies of the soft cut over the `indices` of `pred`: with `index` given (`cut/2`), a bound
/// index calls its clause directly; otherwise index `i_k` is tried when no `i_j`, `j < k`, succeeds.
fn cut_bodies(indices: &[Term], pred: Sym, index: Option<&Term>, args: &[Term]) -> Vec<Vec<Term>> {
    let indexed = |i: Term| -> Term {
        let mut a = vec![i];
        a.extend(args.iter().cloned());
        Term::app(pred, a)
    };
    let mut bodies = Vec::new();
    if let Some(i) = index {
        bodies.push(vec![app("nonvar", vec![i.clone()]), indexed(i.clone())]);
    }
    for (k, i) in indices.iter().enumerate() {
        let mut body = Vec::new();
        if let Some(v) = index {
            body.push(app("var", vec![v.clone()]));
        }
        for j in &indices[..k] {
            body.push(app("\\+", vec![indexed(j.clone())]));
        }
        if let Some(v) = index {
            body.push(app("=", vec![v.clone(), i.clone()]));
        }
        body.push(indexed(i.clone()));
        bodies.push(body);
    }
    bodies
}
