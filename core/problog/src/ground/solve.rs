//! Resolution of clause bodies: conjunction, disjunction, negation and calls to tabled predicates,
//! collecting the literals of each derivation.

use super::{gerr, AtomId, Grounder, Lit, Sink};
use crate::program::Goal;
use crate::term::{Sym, Term};
use crate::Error;

impl Grounder {
    pub(super) fn solve(
        &mut self,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        let Some((goal, base)) = conts.pop() else {
            return sink(self, lits);
        };
        let depth = conts.len();
        let result = self.solve_goal(goal, base, conts, lits, sink);
        conts.truncate(depth);
        conts.push((goal, base));
        result
    }

    pub(super) fn solve_goal<'g>(
        &mut self,
        goal: &'g Goal,
        base: u32,
        conts: &mut Vec<(&'g Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        match goal {
            Goal::True => self.solve(conts, lits, sink),
            Goal::Fail => Ok(()),
            Goal::Conj(gs) => {
                for g in gs.iter().rev() {
                    conts.push((g, base));
                }
                self.solve(conts, lits, sink)
            }
            Goal::Disj(gs) => {
                let depth = conts.len();
                for g in gs {
                    conts.push((g, base));
                    let m = self.mark();
                    self.solve(conts, lits, sink)?;
                    self.undo(m);
                    conts.truncate(depth);
                }
                Ok(())
            }
            Goal::Not(g) => match self.negation(g, base)? {
                None => Ok(()),
                Some(None) => self.solve(conts, lits, sink),
                Some(Some(lit)) => {
                    lits.push(lit);
                    let r = self.solve(conts, lits, sink);
                    lits.pop();
                    r
                }
            },
            Goal::Call { term, pred, loc } => {
                if !self.prog.preds[*pred].defined {
                    if self.prog.unknown_fails {
                        return Ok(());
                    }
                    let p = &self.prog.preds[*pred];
                    return Err(gerr(format!(
                        "{loc}: unknown predicate {}/{}: no clauses found",
                        p.name.expect("named"),
                        p.arity
                    )));
                }
                let t = Self::instantiate(term, base);
                let tid = self.call(*pred, &t)?;
                let mut i = 0;
                loop {
                    let (ans, nv, atom) = {
                        let tb = &self.tables[tid as usize];
                        match tb.answers.get(i) {
                            Some(a) => a.clone(),
                            None => break,
                        }
                    };
                    i += 1;
                    let m = self.mark();
                    let ans = if nv > 0 {
                        let b = self.alloc(nv);
                        Self::instantiate(&ans, b)
                    } else {
                        ans
                    };
                    if self.unify(&t, &ans) {
                        if self.gp.certain[atom as usize] {
                            self.solve(conts, lits, sink)?;
                        } else {
                            lits.push(Lit::Pos(atom));
                            let r = self.solve(conts, lits, sink);
                            lits.pop();
                            r?;
                        }
                    }
                    self.undo(m);
                }
                Ok(())
            }
            Goal::Builtin { builtin, args, loc } => {
                let args: Vec<Term> = args.iter().map(|a| Self::instantiate(a, base)).collect();
                self.builtin(*builtin, &args, *loc, conts, lits, sink)
            }
        }
    }

    /// Evaluates `\+ g`: `None` if it certainly fails, `Some(None)` if it certainly succeeds,
    /// `Some(Some(lit))` if it holds exactly when `lit` does.
    pub(super) fn negation(&mut self, g: &Goal, base: u32) -> Result<Option<Option<Lit>>, Error> {
        let outer_hit = std::mem::replace(&mut self.min_hit, usize::MAX);
        let depth = self.stack.len();
        let mut bodies: Vec<Vec<Lit>> = Vec::new();
        let mut certain = false;
        {
            let mut conts: Vec<(&Goal, u32)> = vec![(g, base)];
            let mut lits = Vec::new();
            let m = self.mark();
            let mut sink = |_: &mut Grounder, l: &[Lit]| {
                if l.is_empty() {
                    certain = true;
                } else {
                    bodies.push(l.to_vec());
                }
                Ok(())
            };
            let r = self.solve(&mut conts, &mut lits, &mut sink);
            self.undo(m);
            r?;
        }
        let hit = self.min_hit;
        self.min_hit = outer_hit.min(hit);
        if hit < depth {
            return Err(gerr(
                "unsupported: negation (\\+) on a goal that depends on itself (negative cycle)",
            ));
        }
        if certain {
            return Ok(None);
        }
        if bodies.is_empty() {
            return Ok(Some(None));
        }
        if bodies.len() == 1 && bodies[0].len() == 1 {
            match bodies[0][0] {
                Lit::Pos(a) => return Ok(Some(Some(Lit::Neg(a)))),
                Lit::Neg(a) => return Ok(Some(Some(Lit::Pos(a)))),
                Lit::Choice(..) => {}
            }
        }
        for b in &mut bodies {
            b.sort_unstable();
            b.dedup();
        }
        bodies.sort();
        bodies.dedup();
        let aux = self.aux_or(g as *const Goal as usize, bodies);
        Ok(Some(Some(Lit::Neg(aux))))
    }
}

impl Grounder {
    /// The auxiliary atom that holds exactly when one of `bodies` (sorted, no duplicates) does:
    /// one per `tag` (what made it) and set of bodies, its rules written once.
    pub(super) fn aux_or(&mut self, tag: usize, bodies: Vec<Vec<Lit>>) -> AtomId {
        let key = Term::app(
            Sym::new("$bodies"),
            bodies
                .iter()
                .map(|b| Term::list(b.iter().map(lit_term).collect(), Term::atom("[]")))
                .collect(),
        );
        let gkey = (tag, key);
        if let Some(&a) = self.aux_ids.get(&gkey) {
            return a;
        }
        let n = self.aux_ids.len() as i64;
        let a = self
            .gp
            .atom(Term::app(Sym::new("'$aux'"), vec![Term::Int(n)]));
        for b in bodies {
            self.gp.add_rule(a, b.into_boxed_slice());
        }
        self.aux_ids.insert(gkey, a);
        a
    }
}

fn lit_term(l: &Lit) -> Term {
    match *l {
        Lit::Pos(a) => Term::Int(a as i64),
        Lit::Neg(a) => Term::Int(-(a as i64) - 1),
        Lit::Choice(g, i) => Term::app(
            Sym::new("c"),
            vec![Term::Int(g as i64), Term::Int(i as i64)],
        ),
    }
}
