//! Grounding a conjunctive goal as a query: the answers a rule `Pattern :- Goal` would have,
//! without adding the rule to the program (whose tables stay valid).

use rustc_hash::FxHashSet as HashSet;

use super::{AtomId, Grounder, Lit};
use crate::term::{Show, Sym, Term};
use crate::{Error, Loc};

impl Grounder {
    /// Grounds `goal` (a clause body with `nvars` clause-local variables, shared with `pattern`)
    /// and returns one atom per distinct instance of `pattern` over its derivations, in the order
    /// found: the atom holds exactly when one of that instance's derivations does. Grounding the
    /// same pattern and goal again gives the same atoms.
    pub fn ground_goal(
        &mut self,
        pattern: &Term,
        goal: &Term,
        nvars: u32,
    ) -> Result<Vec<(Term, AtomId)>, Error> {
        let saved = self.mark();
        let base = self.alloc(nvars);
        let pattern_at = Self::instantiate(pattern, base);
        let goal_at = Self::instantiate(goal, base);
        let mut proofs: Vec<(Term, Vec<Lit>)> = Vec::new();
        let result = self.runtime_goal(&goal_at, Loc::default()).and_then(|g| {
            let mut conts = vec![(&g, 0)];
            let mut lits = Vec::new();
            let mut collect = |gr: &mut Grounder, l: &[Lit]| {
                proofs.push((gr.full(&pattern_at)?, l.to_vec()));
                Ok(())
            };
            self.solve(&mut conts, &mut lits, &mut collect)
        });
        self.undo(saved);
        self.finish_top_level(result.is_err());
        result?;
        let mut answers: Vec<(Term, AtomId)> = Vec::new();
        let mut found: HashSet<AtomId> = HashSet::default();
        for (instance, mut body) in proofs {
            if !instance.is_ground() {
                return Err(Error::Grounding(format!(
                    "non-ground query answer {} of {}",
                    Show(&instance),
                    Show(goal)
                )));
            }
            body.sort_unstable();
            body.dedup();
            let contradictory = body
                .iter()
                .any(|l| matches!(l, Lit::Neg(a) if body.contains(&Lit::Pos(*a))));
            let key = Term::app(
                Sym::new("$goal_query"),
                vec![instance.clone(), goal.clone()],
            );
            let atom = self.gp.atom(key);
            if !contradictory {
                self.gp.add_rule(atom, body.into_boxed_slice());
            }
            if found.insert(atom) {
                answers.push((instance, atom));
            }
        }
        Ok(answers)
    }
}
