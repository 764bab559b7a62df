//! Meta-calls: `call/N` (N = 1..9), `try_call/N`, `forall/2`, and `clause/2`. The goal is a term
//! built while grounding; it is compiled like a clause body (with the grounder's own variables)
//! and solved in place, and the rest of the clause body continues from each of its derivations.
//! Calls through `call/N` are tabled like any other call, so cycles through `call` are positive
//! cycles. `findall/3` and `all/3` (in `findall`) compile and solve their goals the same way.

use super::{gerr, Grounder, Lit, Sink};
use crate::builtins::Builtin;
use crate::program::{compile_goal, cut_helper_call, Goal};
use crate::term::{Show, Term};
use crate::{Error, Loc};

impl Grounder {
    /// Compiles a goal term built while grounding. Calls to predicates the program never mentions
    /// are errors (or fail under `:- unknown(fail)`), as in ProbLog.
    pub(super) fn runtime_goal(&self, t: &Term, loc: Loc) -> Result<Goal, Error> {
        let prog = self.prog.clone();
        compile_goal(
            t,
            loc,
            &mut |t, name, arity| match prog.pred_ids.get(&(name, arity)) {
                Some(&pred) => Ok(Goal::Call {
                    term: t.clone(),
                    pred,
                    loc,
                }),
                None if prog.unknown_fails => Ok(Goal::Fail),
                None => Err(gerr(format!(
                    "{loc}: unknown predicate {name}/{arity}: no clauses found"
                ))),
            },
        )
    }

    /// The goal a meta-call runs: `t` (dereferenced) with `extra` appended to its arguments.
    /// `body` allows control constructs (`,`, `;`, as in `findall/3`'s goal, which ProbLog
    /// compiles as a clause body); `call/N` calls its goal as a predicate. `cut/1,2` of
    /// `library(cut)` is the library's soft cut here too.
    pub(super) fn called_goal(
        &self,
        t: &Term,
        extra: &[Term],
        body: bool,
        what: &str,
        loc: Loc,
    ) -> Result<Goal, Error> {
        let goal = self.full(t)?;
        let goal = match &goal {
            Term::Var(_) => {
                return Err(gerr(format!(
                    "{loc}: {what}: instantiation error: the goal is unbound"
                )))
            }
            Term::Atom(name) if !extra.is_empty() => Term::app(*name, extra.to_vec()),
            Term::App(a) if !extra.is_empty() => {
                let mut all = a.args.to_vec();
                all.extend_from_slice(extra);
                Term::app(a.name, all)
            }
            Term::Atom(_) | Term::App(_) => goal.clone(),
            other => {
                return Err(gerr(format!(
                    "{loc}: {what}: the goal is not callable: {}",
                    Show(other)
                )))
            }
        };
        if !body {
            check_called_goal(&goal, loc)?;
            if let Some((n, 1)) = goal.functor() {
                if matches!(n.as_str(), "\\+" | "not") {
                    self.refuse_cut(&goal.args()[0], "under a negated call/N", loc)?;
                }
            }
        }
        let goal = self.expand_cuts(&goal, loc)?;
        self.runtime_goal(&goal, loc)
    }

    /// Refuses `cut/1,2` of `library(cut)` as the goal `t` where ProbLog 2.3.0 answers it
    /// differently from a direct call (`call(\+ cut(G))`, `forall(…, cut(G))`).
    fn refuse_cut(&self, t: &Term, where_: &str, loc: Loc) -> Result<(), Error> {
        match self.deref(t).functor() {
            Some((n, 1..=2)) if self.prog.cut_loaded && n.as_str() == "cut" => Err(gerr(format!(
                "{loc}: unsupported: library(cut) cut/N {where_} (ProbLog 2.3.0 answers it unlike a direct call)"
            ))),
            _ => Ok(()),
        }
    }

    /// `t` with each `cut/1,2` of `library(cut)` in it (under `,`, `;`, `\+`, `not/1`) replaced
    /// by the call of its helper predicate (`program::cut`; the program has one for every cut
    /// term written in it).
    fn expand_cuts(&self, t: &Term, loc: Loc) -> Result<Term, Error> {
        if !self.prog.cut_loaded {
            return Ok(t.clone());
        }
        match t.functor() {
            Some((n, 2)) if matches!(n.as_str(), "," | ";") => {
                let a = t.args();
                Ok(Term::op(
                    n,
                    vec![self.expand_cuts(&a[0], loc)?, self.expand_cuts(&a[1], loc)?],
                ))
            }
            Some((n, 1)) if matches!(n.as_str(), "\\+" | "not") => {
                Ok(Term::op(n, vec![self.expand_cuts(&t.args()[0], loc)?]))
            }
            Some((n, 1..=2)) if n.as_str() == "cut" => match cut_helper_call(t) {
                Some((call, helper, _))
                    if self.prog.pred_ids.contains_key(&(helper, call.args().len())) =>
                {
                    Ok(call)
                }
                _ => Err(gerr(format!(
                    "{loc}: unsupported: library(cut) {} built while grounding (only a cut(G) or cut(G, I) term written in the program can be called)",
                    Show(t)
                ))),
            },
            _ => Ok(t.clone()),
        }
    }

    /// Solves `goal` (whose terms use the grounder's variables) on top of `lits`, and calls
    /// `each` with the literals of each of its derivations, with the bindings it made.
    pub(super) fn solve_each(
        &mut self,
        goal: &Goal,
        lits: &mut Vec<Lit>,
        each: &mut Sink<'_>,
    ) -> Result<(), Error> {
        let mut inner: Vec<(&Goal, u32)> = vec![(goal, 0)];
        let m = self.mark();
        let r = self.solve(&mut inner, lits, each);
        self.undo(m);
        r
    }

    /// Solves `goal`, then the continuation `conts` from each of its derivations.
    pub(super) fn solve_then(
        &mut self,
        goal: &Goal,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        self.solve_each(goal, lits, &mut |g: &mut Grounder, l: &[Lit]| {
            let mut l = l.to_vec();
            g.solve(conts, &mut l, sink)
        })
    }

    /// `call(G, A1, …, An)`: `G` with `A1 … An` appended to its arguments, called as a goal.
    /// `try_call/N` (`fails`) fails where the goal cannot be called at all.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn meta_call(
        &mut self,
        args: &[Term],
        fails: bool,
        loc: Loc,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        let what = format!("{}/{}", if fails { "try_call" } else { "call" }, args.len());
        match self.called_goal(&args[0], &args[1..], false, &what, loc) {
            Ok(g) => self.solve_then(&g, conts, lits, sink),
            // ProbLog's try_call catches the errors of setting the call up; a refusal stays one.
            Err(e) if fails && !e.to_string().contains("unsupported") => Ok(()),
            Err(e) => Err(e),
        }
    }

    /// `forall(A, B)`, which ProbLog defines as `\+ (call(A), \+ call(B))`.
    pub(super) fn forall(
        &mut self,
        args: &[Term],
        loc: Loc,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        for a in &args[..2] {
            let a = self.full(a)?;
            self.refuse_cut(&a, "inside forall/2", loc)?;
        }
        let call = |t: &Term| Goal::Builtin {
            builtin: Builtin::Call(0),
            args: vec![t.clone()],
            loc,
        };
        let g = Goal::Not(Box::new(Goal::Conj(vec![
            call(&args[0]),
            Goal::Not(Box::new(call(&args[1]))),
        ])));
        self.solve_then(&g, conts, lits, sink)
    }

    /// `clause(Head, Body)` for a callable `Head`: each clause of its predicate whose head and body
    /// unify with them (a probabilistic fact gives back its atom and `true`, certainly, as in
    /// ProbLog). ProbLog prints the variables such an answer keeps by its internal numbering
    /// (`V_0`) and gives probabilistic rules and ADs back in its own encoding: both refused.
    pub(super) fn clause_of(
        &mut self,
        args: &[Term],
        loc: Loc,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        let head = self.full(&args[0])?;
        let pred = match &head {
            Term::Var(_) => {
                return Err(gerr(format!(
                    "{loc}: unsupported: clause/2 with an unbound head"
                )))
            }
            Term::Atom(_) | Term::App(_) => self.prog.pred_of(&head),
            other => {
                return Err(gerr(format!(
                    "{loc}: clause/2: the head is not callable: {}",
                    Show(other)
                )))
            }
        };
        let Some(pred) = pred else {
            return Ok(());
        };
        let prog = self.prog.clone();
        for &(cid, hi) in &prog.preds[pred].heads {
            let clause = &prog.clauses[cid as usize];
            let m = self.mark();
            let base = self.alloc(clause.nvars);
            let h = Self::instantiate(&clause.heads[hi as usize].atom, base);
            let b = match &clause.body_term {
                Some(b) => Self::instantiate(b, base),
                None => Term::atom("true"),
            };
            if self.unify(&args[0], &h) && self.unify(&args[1], &b) {
                let fact = clause.heads.len() == 1 && clause.body_term.is_none();
                if clause.is_probabilistic() && !fact {
                    self.undo(m);
                    return Err(gerr(format!(
                        "{loc}: unsupported: clause/2 of the probabilistic clause at {}",
                        clause.loc
                    )));
                }
                if !self.full(&h)?.is_ground() || !self.full(&b)?.is_ground() {
                    self.undo(m);
                    return Err(gerr(format!(
                        "{loc}: unsupported: clause/2 of the clause at {} with variables left unbound",
                        clause.loc
                    )));
                }
                self.solve(conts, lits, sink)?;
            }
            self.undo(m);
        }
        Ok(())
    }
}

/// ProbLog's `call/N` calls its goal as a predicate: a conjunction or disjunction (also under
/// `\+`) is an unknown predicate `,/2` or `;/2` there, so it is an error here too.
fn check_called_goal(t: &Term, loc: Loc) -> Result<(), Error> {
    match t.functor() {
        Some((n, 1)) if matches!(n.as_str(), "\\+" | "not") => {
            check_called_goal(&t.args()[0], loc)
        }
        Some((n, 2)) if matches!(n.as_str(), "," | ";" | "->") => Err(gerr(format!(
            "{loc}: unknown predicate {n}/2: no clauses found (call/N does not take control constructs)"
        ))),
        _ => Ok(()),
    }
}
