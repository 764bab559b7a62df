//! `findall/3` with ProbLog 2.3.0's semantics.
//!
//! ProbLog grounds the goal into a formula of its own, takes every proof of every answer (each
//! branch of its and/or structure), and makes one list per subset of the uncertain proofs: the
//! list of the selected proofs' pattern instances, which holds when exactly those proofs hold (the
//! selected ones true, the others false). Certain proofs are in every list. Its list order is the
//! order of the proofs' newest nodes in that formula. We reproduce that order exactly for goals
//! that are conjunctions of built-ins and calls to predicates defined by facts only (no two facts
//! with the same ground head): there each proof's newest node is created in the order the proofs
//! are found. Any other goal is refused as "unsupported", never answered in a guessed order.

use super::{gerr, AtomId, Grounder, Lit, Sink};
use crate::program::Goal;
use crate::term::{Show, Sym, Term};
use crate::{Error, Loc};

/// At most this many uncertain proofs (ProbLog enumerates 2^n lists).
const MAX_UNCERTAIN_PROOFS: usize = 20;

impl Grounder {
    /// `findall(Pattern, Goal, List)`.
    pub(super) fn findall(
        &mut self,
        args: &[Term],
        loc: Loc,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        let goal_term = self.full(&args[1])?;
        if matches!(goal_term, Term::Var(_)) {
            return Err(gerr(format!(
                "{loc}: findall/3: instantiation error: the goal is unbound"
            )));
        }
        match self.list_items(&args[2]) {
            Some(_) => {}
            None => {
                return Err(gerr(format!(
                    "{loc}: findall/3: the third argument is neither a variable nor a list: {}",
                    Show(&self.full(&args[2])?)
                )))
            }
        }
        let goal = self.runtime_goal(&goal_term, loc)?;
        if let Err(why) = self.findall_shape(&goal) {
            return Err(gerr(format!("{loc}: unsupported: findall/3 over {why}")));
        }
        // Every proof of the goal, in the order found: its pattern instance and literals.
        let mut proofs: Vec<(Term, Vec<Lit>)> = Vec::new();
        {
            let pattern = &args[0];
            let mut inner: Vec<(&Goal, u32)> = vec![(&goal, 0)];
            let mut sub_lits = Vec::new();
            let m = self.mark();
            let mut collect = |g: &mut Grounder, l: &[Lit]| {
                proofs.push((g.full(pattern)?, l.to_vec()));
                Ok(())
            };
            let r = self.solve(&mut inner, &mut sub_lits, &mut collect);
            self.undo(m);
            r?;
        }
        if let Some((t, _)) = proofs.iter().find(|(t, _)| !t.is_ground()) {
            return Err(gerr(format!(
                "{loc}: unsupported: findall/3 with a non-ground answer {}",
                Show(t)
            )));
        }
        let uncertain: Vec<usize> = (0..proofs.len())
            .filter(|&i| !proofs[i].1.is_empty())
            .collect();
        if uncertain.len() > MAX_UNCERTAIN_PROOFS {
            return Err(Error::Limit(format!(
                "{loc}: findall/3 over {} uncertain proofs (ProbLog makes 2^{} lists)",
                uncertain.len(),
                uncertain.len()
            )));
        }
        // The negation of each uncertain proof: one literal, or an auxiliary atom for a conjunction.
        let negated: Vec<Lit> = uncertain
            .iter()
            .map(|&i| self.negated_proof(&proofs[i].1))
            .collect();
        for mask in 0..(1u32 << uncertain.len()) {
            let selected = |k: usize| mask & (1 << k) != 0;
            let mut body: Vec<Lit> = Vec::new();
            let mut items: Vec<Term> = Vec::new();
            let mut k = 0;
            for (i, (t, l)) in proofs.iter().enumerate() {
                if l.is_empty() {
                    items.push(t.clone());
                    continue;
                }
                debug_assert_eq!(uncertain[k], i);
                if selected(k) {
                    items.push(t.clone());
                    body.extend_from_slice(l);
                } else {
                    body.push(negated[k]);
                }
                k += 1;
            }
            let list = Term::list(items, Term::atom("[]"));
            let m = self.mark();
            if self.unify(&args[2], &list) {
                let depth = lits.len();
                lits.extend_from_slice(&body);
                let r = self.solve(conts, lits, sink);
                lits.truncate(depth);
                r?;
            }
            self.undo(m);
        }
        Ok(())
    }

    /// Why ProbLog's list order could differ from the order we find the proofs in, if it could.
    fn findall_shape(&self, goal: &Goal) -> Result<(), String> {
        match goal {
            Goal::True | Goal::Fail => Ok(()),
            Goal::Conj(gs) => gs.iter().try_for_each(|g| self.findall_shape(g)),
            Goal::Disj(_) => Err("a disjunction".into()),
            Goal::Not(_) => Err("a negation".into()),
            Goal::Builtin { builtin, .. } if builtin.is_meta() => {
                Err("a nested call/N, forall/2 or findall/3".into())
            }
            Goal::Builtin { .. } => Ok(()),
            Goal::Call { pred, .. } => self.facts_only(*pred),
        }
    }

    /// Whether a predicate is defined by facts only, no two of them with the same head.
    fn facts_only(&self, pred: usize) -> Result<(), String> {
        let p = &self.prog.preds[pred];
        let name = || format!("{}/{}", p.name.map(|s| s.as_str()).unwrap_or("?"), p.arity);
        let mut heads = rustc_hash::FxHashSet::default();
        for &(cid, hi) in &p.heads {
            let clause = &self.prog.clauses[cid as usize];
            if !matches!(clause.body, Goal::True) {
                return Err(format!("a goal that calls the rules of {}", name()));
            }
            let head = &clause.heads[hi as usize].atom;
            if !head.is_ground() {
                return Err(format!(
                    "a goal that calls the non-ground facts of {}",
                    name()
                ));
            }
            if !heads.insert(head.clone()) {
                return Err(format!(
                    "a goal that calls {} with a repeated fact {}",
                    name(),
                    Show(head)
                ));
            }
        }
        Ok(())
    }

    /// A literal that holds exactly when the conjunction `proof` does not.
    fn negated_proof(&mut self, proof: &[Lit]) -> Lit {
        match proof {
            [Lit::Pos(a)] => return Lit::Neg(*a),
            [Lit::Neg(a)] => return Lit::Pos(*a),
            _ => {}
        }
        let mut body = proof.to_vec();
        body.sort_unstable();
        body.dedup();
        let key = Term::app(
            Sym::new("$findall_proof"),
            body.iter().map(lit_key).collect(),
        );
        let aux: AtomId = match self.aux_ids.get(&(0, key.clone())) {
            Some(&a) => a,
            None => {
                let n = self.aux_ids.len() as i64;
                let a = self
                    .gp
                    .atom(Term::app(Sym::new("'$aux'"), vec![Term::Int(n)]));
                self.gp.add_rule(a, body.into_boxed_slice());
                self.aux_ids.insert((0, key), a);
                a
            }
        };
        Lit::Neg(aux)
    }
}

fn lit_key(l: &Lit) -> Term {
    match *l {
        Lit::Pos(a) => Term::Int(a as i64),
        Lit::Neg(a) => Term::Int(-(a as i64) - 1),
        Lit::Choice(g, i) => Term::app(
            Sym::new("c"),
            vec![Term::Int(g as i64), Term::Int(i as i64)],
        ),
    }
}
