//! `findall/3`, `all/3` and `all_or_none/3` with ProbLog 2.3.0's semantics.
//!
//! Both make one list per subset of the goal's uncertain elements: the list of the selected
//! elements' pattern instances, which holds when exactly those elements hold (the selected ones
//! true, the others false). Certain elements are in every list.
//!
//! - `findall/3`'s elements are the goal's *proofs* (ProbLog grounds the goal into a formula of
//!   its own and takes every branch of its and/or structure), in the order of the proofs' newest
//!   nodes in that formula, which `findall_order` replays (and refuses the goals it cannot).
//! - `all/3`'s elements are the goal's *answers* (one per instance of the pattern and the goal's
//!   variables, holding when one of its proofs does), in the order ProbLog's call collects them:
//!   the order their first proofs are found. `all/3` has no empty list; `all_or_none/3` has.

use super::{gerr, Grounder, Lit, Sink};
use crate::builtins::Builtin;
use crate::program::Goal;
use crate::term::{Show, Sym, Term};
use crate::{Error, Loc};

/// At most this many uncertain elements (ProbLog enumerates 2^n lists).
const MAX_UNCERTAIN: usize = 20;

/// Tags of the auxiliary atoms (`Grounder::aux_or`) made here (clause body goals are tagged by
/// their address, never this small).
const TAG_NOT_PROOF: usize = 0;
const TAG_ANSWER: usize = 1;

impl Grounder {
    /// `findall(Pattern, Goal, List)` (`Builtin::Findall`) or `all/3`, `all_or_none/3`.
    pub(super) fn findall(
        &mut self,
        which: Builtin,
        args: &[Term],
        loc: Loc,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        let name = match which {
            Builtin::All { or_none: false } => "all/3",
            Builtin::All { or_none: true } => "all_or_none/3",
            _ => "findall/3",
        };
        let goal_term = self.full(&args[1])?;
        if self.list_items(&args[2]).is_none() {
            return Err(gerr(format!(
                "{loc}: {name}: the third argument is neither a variable nor a list: {}",
                Show(&self.full(&args[2])?)
            )));
        }
        let goal = self.called_goal(&goal_term, &[], true, name, loc)?;
        let elements: Vec<(Term, Vec<Lit>)> = if which == Builtin::Findall {
            self.findall_proofs(&args[0], &goal_term, &goal, loc)?
        } else {
            // Every proof of the goal, in the order found: its pattern instance, the instance of
            // the goal's variables (which tells answers apart) and its literals.
            let key_of = Term::app(Sym::new("$answer"), vec![args[0].clone(), goal_term]);
            let mut proofs: Vec<(Term, Term, Vec<Lit>)> = Vec::new();
            self.solve_each(
                &goal,
                &mut Vec::new(),
                &mut |g: &mut Grounder, l: &[Lit]| {
                    proofs.push((g.full(&args[0])?, g.full(&key_of)?, l.to_vec()));
                    Ok(())
                },
            )?;
            self.answers(proofs)
        };
        if let Some((t, _)) = elements.iter().find(|(t, _)| !t.is_ground()) {
            return Err(gerr(format!(
                "{loc}: unsupported: {name} with a non-ground answer {}",
                Show(t)
            )));
        }
        let allow_empty = which != Builtin::All { or_none: false };
        self.sublists(&elements, allow_empty, &args[2], loc, conts, lits, sink)
    }

    /// The answers among `proofs` (first seen first), each holding when one of its proofs does.
    fn answers(&mut self, proofs: Vec<(Term, Term, Vec<Lit>)>) -> Vec<(Term, Vec<Lit>)> {
        let mut order: Vec<(Term, Term)> = Vec::new();
        let mut bodies: rustc_hash::FxHashMap<Term, Vec<Vec<Lit>>> = Default::default();
        for (t, key, l) in proofs {
            let b = bodies.entry(key.clone()).or_default();
            if b.is_empty() {
                order.push((t, key));
            }
            b.push(l);
        }
        order
            .into_iter()
            .map(|(t, key)| {
                let mut b = bodies.remove(&key).expect("answer's proofs");
                if b.iter().any(Vec::is_empty) {
                    return (t, Vec::new());
                }
                if b.len() == 1 {
                    return (t, b.pop().expect("one proof"));
                }
                for p in &mut b {
                    p.sort_unstable();
                    p.dedup();
                }
                b.sort();
                b.dedup();
                (t, vec![Lit::Pos(self.aux_or(TAG_ANSWER, b))])
            })
            .collect()
    }

    /// Solves the continuation once per subset of the uncertain `elements`, with `list` unified
    /// with the list of the selected ones (and the certain ones), under the literals that make
    /// exactly those hold. ProbLog's order of subsets: from all selected down to none.
    #[allow(clippy::too_many_arguments)]
    fn sublists(
        &mut self,
        elements: &[(Term, Vec<Lit>)],
        allow_empty: bool,
        list: &Term,
        loc: Loc,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        let uncertain: Vec<usize> = (0..elements.len())
            .filter(|&i| !elements[i].1.is_empty())
            .collect();
        if uncertain.len() > MAX_UNCERTAIN {
            return Err(Error::Limit(format!(
                "{loc}: findall/3 or all/3 over {} uncertain elements (ProbLog makes 2^{} lists)",
                uncertain.len(),
                uncertain.len()
            )));
        }
        // The negation of each uncertain element: one literal, or an auxiliary atom.
        let negated: Vec<Lit> = uncertain
            .iter()
            .map(|&i| self.negated(&elements[i].1))
            .collect();
        for mask in (0..(1u32 << uncertain.len())).rev() {
            let selected = |k: usize| mask & (1 << k) != 0;
            let mut body: Vec<Lit> = Vec::new();
            let mut items: Vec<Term> = Vec::new();
            let mut k = 0;
            for (t, l) in elements {
                if l.is_empty() {
                    items.push(t.clone());
                    continue;
                }
                if selected(k) {
                    items.push(t.clone());
                    body.extend_from_slice(l);
                } else {
                    body.push(negated[k]);
                }
                k += 1;
            }
            if items.is_empty() && !allow_empty {
                continue;
            }
            let items = Term::list(items, Term::atom("[]"));
            let m = self.mark();
            if self.unify(list, &items) {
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

    /// A literal that holds exactly when the conjunction `proof` does not.
    fn negated(&mut self, proof: &[Lit]) -> Lit {
        match proof {
            [Lit::Pos(a)] => return Lit::Neg(*a),
            [Lit::Neg(a)] => return Lit::Pos(*a),
            _ => {}
        }
        let mut body = proof.to_vec();
        body.sort_unstable();
        body.dedup();
        Lit::Neg(self.aux_or(TAG_NOT_PROOF, vec![body]))
    }
}
