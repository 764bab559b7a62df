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
        if !self.cut_loaded || name.as_str() != "cut" {
            return Ok(None);
        }
        let call = &t.args()[0];
        let Some((pred, n)) = call.functor() else {
            return Err(err(
                loc,
                format!(
                    "unsupported: library(cut) cut/{arity} of a goal that is not a callable term: {}",
                    Show(call)
                ),
            ));
        };
        let with_index = arity == 2;
        let helper = Sym::new(&format!(
            "$cut{}({pred}/{})",
            if with_index { "2" } else { "" },
            n + 1
        ));
        if !self.cuts.iter().any(|c| c.helper == helper) {
            self.cuts.push(CutTarget {
                indexed: (pred, n + 1),
                with_index,
                helper,
                loc,
            });
        }
        let mut args = Vec::with_capacity(n + 1);
        if with_index {
            args.push(t.args()[1].clone());
        }
        args.extend(call.args().iter().cloned());
        let term = Term::app(helper, args);
        let pred = self.pred_id(helper, term.args().len());
        Ok(Some(Goal::Call { term, pred, loc }))
    }

    /// Writes out the clauses of every cut helper, now that all clauses of the indexed
    /// predicates are known.
    pub(super) fn finish_cuts(&mut self) -> Result<(), Error> {
        for target in std::mem::take(&mut self.cuts) {
            let (pred, arity) = target.indexed;
            let mut indices: Vec<Term> = Vec::new();
            if let Some(&pid) = self.prog.pred_ids.get(&(pred, arity)) {
                for &(cid, hi) in &self.prog.preds[pid].heads {
                    let index = &self.prog.clauses[cid as usize].heads[hi as usize]
                        .atom
                        .args()[0];
                    if !index.is_ground() {
                        return Err(err(
                            target.loc,
                            format!(
                                "unsupported: library(cut) over {pred}/{arity}: a clause's index (first argument) is not ground: {}",
                                Show(index)
                            ),
                        ));
                    }
                    indices.push(index.clone());
                }
            }
            indices.sort_by(crate::builtins::standard_order);
            indices.dedup_by(|a, b| crate::builtins::standard_order(a, b).is_eq());
            let n = arity - 1;
            let first = u32::from(target.with_index);
            let args: Vec<Term> = (first..first + n as u32).map(Term::Var).collect();
            let indexed = |i: Term| -> Term {
                let mut a = vec![i];
                a.extend(args.iter().cloned());
                Term::app(pred, a)
            };
            let head = {
                let mut a = Vec::new();
                if target.with_index {
                    a.push(Term::Var(0));
                }
                a.extend(args.iter().cloned());
                Term::app(target.helper, a)
            };
            let mut bodies = Vec::new();
            if target.with_index {
                bodies.push(vec![
                    app("nonvar", vec![Term::Var(0)]),
                    indexed(Term::Var(0)),
                ]);
            }
            for (k, i) in indices.iter().enumerate() {
                let mut body = Vec::new();
                if target.with_index {
                    body.push(app("var", vec![Term::Var(0)]));
                }
                for j in &indices[..k] {
                    body.push(app("\\+", vec![indexed(j.clone())]));
                }
                if target.with_index {
                    body.push(app("=", vec![Term::Var(0), i.clone()]));
                }
                body.push(indexed(i.clone()));
                bodies.push(body);
            }
            let hid = self.pred_id(target.helper, head.args().len());
            self.prog.preds[hid].defined = true;
            for body in bodies {
                self.add(ParsedClause {
                    term: app(":-", vec![head.clone(), conj(body)]),
                    nvars: first + n as u32,
                    var_names: Vec::new(),
                    loc: target.loc,
                })?;
            }
        }
        Ok(())
    }
}
