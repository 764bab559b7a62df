//! Linear tabling: calls are answered from their variant's table; the leader of each strongly
//! connected group of tables re-runs the group until no new answer appears. Answers record their
//! ground rules, with one random choice group per ground substitution of a probabilistic clause.

use rustc_hash::FxHashSet as HashSet;

use super::{gerr, AtomId, Grounder, Group, GroupId, Lit, TState, Table};
use crate::builtins;
use crate::program::{Goal, IndexKey};
use crate::term::{Show, Sym, Term};
use crate::Error;

impl Grounder {
    pub(super) fn note_dependency(&mut self, low: usize) {
        if let Some(&top) = self.stack.last() {
            let t = &mut self.tables[top as usize];
            t.low = t.low.min(low);
            t.loop_dep = true;
        }
        self.min_hit = self.min_hit.min(low);
    }

    pub(super) fn call(&mut self, pred: usize, t: &Term) -> Result<u32, Error> {
        let (key, key_vars) = self.canonical(t)?;
        let tid = match self.table_ids.get(&key) {
            Some(&tid) => {
                match self.tables[tid as usize].state {
                    TState::Complete => return Ok(tid),
                    TState::Evaluating(pos) => {
                        self.note_dependency(pos);
                        return Ok(tid);
                    }
                    TState::Incomplete { epoch, low } => {
                        if epoch == self.epoch {
                            self.note_dependency(low);
                            return Ok(tid);
                        }
                    }
                }
                tid
            }
            None => {
                let tid = self.tables.len() as u32;
                self.tables.push(Table::new(pred, key.clone(), key_vars));
                self.table_ids.insert(key, tid);
                tid
            }
        };
        self.eval(tid)?;
        Ok(tid)
    }

    pub(super) fn eval(&mut self, tid: u32) -> Result<(), Error> {
        if self.stack.len() >= self.max_depth {
            return Err(Error::Limit(format!(
                "more than {} nested calls while grounding (deep or unbounded recursion)",
                self.max_depth
            )));
        }
        let pos = self.stack.len();
        self.stack.push(tid);
        let members_start = self.members.len();
        loop {
            {
                let t = &mut self.tables[tid as usize];
                t.state = TState::Evaluating(pos);
                t.low = pos;
                t.loop_dep = false;
            }
            let before = self.answers_added;
            let r = stacker::maybe_grow(256 * 1024, 8 * 1024 * 1024, || self.run_clauses(tid));
            if let Err(e) = r {
                self.stack.truncate(pos);
                return Err(e);
            }
            let (low, loop_dep) = {
                let t = &self.tables[tid as usize];
                (t.low, t.loop_dep)
            };
            if low < pos {
                self.tables[tid as usize].state = TState::Incomplete {
                    epoch: self.epoch,
                    low,
                };
                self.stack.pop();
                self.members.push(tid);
                if let Some(&parent) = self.stack.last() {
                    let p = &mut self.tables[parent as usize];
                    p.low = p.low.min(low);
                    p.loop_dep = true;
                }
                return Ok(());
            }
            if !loop_dep || self.answers_added == before {
                break;
            }
            self.epoch += 1;
        }
        let done: Vec<u32> = self.members.drain(members_start..).chain([tid]).collect();
        for &m in &done {
            self.tables[m as usize].state = TState::Complete;
        }
        for m in done {
            self.publish(m);
        }
        self.stack.pop();
        self.epoch += 1;
        Ok(())
    }

    /// Makes a completed table of an instantiation-sensitive predicate the answer of later ground
    /// calls, as ProbLog's call cache does: a ground call's answer is its atom; a non-ground
    /// call whose answers are all ground makes each answer atom the result of that ground call,
    /// replacing an earlier one.
    fn publish(&mut self, tid: u32) {
        let t = &self.tables[tid as usize];
        if !self.prog.preds[t.pred].instantiation_sensitive {
            return;
        }
        if t.key_vars == 0 {
            if let Some(&(_, _, atom)) = t.answers.first() {
                self.gp.atom_ids.insert(t.key.clone(), atom);
            }
            return;
        }
        if t.answers.iter().any(|&(_, nv, _)| nv > 0) {
            return;
        }
        let pred = t.pred;
        for (answer, _, atom) in t.answers.clone() {
            self.gp.atom_ids.insert(answer.clone(), atom);
            let g = match self.table_ids.get(&answer) {
                Some(&g) if self.tables[g as usize].state == TState::Complete => g,
                Some(_) => continue,
                None => {
                    let g = self.tables.len() as u32;
                    self.tables.push(Table::new(pred, answer.clone(), 0));
                    self.table_ids.insert(answer.clone(), g);
                    g
                }
            };
            let gt = &mut self.tables[g as usize];
            gt.answers = vec![(answer, 0, atom)];
            gt.answer_set = HashSet::from_iter([atom]);
            gt.answer_atoms.clear();
        }
    }

    pub(super) fn run_clauses(&mut self, tid: u32) -> Result<(), Error> {
        let prog = self.prog.clone();
        let (pred, key, key_vars) = {
            let t = &self.tables[tid as usize];
            (t.pred, t.key.clone(), t.key_vars)
        };
        let saved = self.mark();
        let kbase = self.alloc(key_vars);
        let call = Self::instantiate(&key, kbase);
        let p = &prog.preds[pred];
        let first = call.args().first().map(|a| self.deref(a));
        let heads: Vec<(u32, u32)> = match first.as_ref().and_then(IndexKey::of) {
            Some(k) => {
                let mut v: Vec<(u32, u32)> = p.index.get(&k).cloned().unwrap_or_default();
                v.extend_from_slice(&p.var_heads);
                v.sort_unstable();
                v
            }
            None => p.heads.clone(),
        };
        for (cid, hi) in heads {
            let clause = &prog.clauses[cid as usize];
            let m = self.mark();
            let base = self.alloc(clause.nvars);
            let head = Self::instantiate(&clause.heads[hi as usize].atom, base);
            if self.unify(&head, &call) {
                let mut conts: Vec<(&Goal, u32)> = vec![(&clause.body, base)];
                let mut lits = Vec::new();
                let call_ref = &call;
                let mut sink =
                    |g: &mut Grounder, lits: &[Lit]| g.record(tid, cid, hi, base, call_ref, lits);
                self.solve(&mut conts, &mut lits, &mut sink)?;
            }
            self.undo(m);
        }
        self.undo(saved);
        Ok(())
    }

    pub(super) fn record(
        &mut self,
        tid: u32,
        cid: u32,
        hi: u32,
        base: u32,
        call: &Term,
        lits: &[Lit],
    ) -> Result<(), Error> {
        let prog = self.prog.clone();
        let clause = &prog.clauses[cid as usize];
        let (answer, nv) = self.canonical(call)?;
        let mut body: Vec<Lit> = lits.to_vec();
        if clause.is_probabilistic() {
            if nv > 0 {
                return Err(gerr(format!(
                    "{}: non-ground probabilistic clause: {}",
                    clause.loc,
                    Show(&answer)
                )));
            }
            let vars: Vec<Term> = (0..clause.nvars).map(|k| Term::Var(base + k)).collect();
            let (subst, _) = self.canonical(&Term::app(Sym::new("$subst"), vars))?;
            let gid = match self.group_ids.get(&(cid, subst.clone())) {
                Some(&g) => g,
                None => {
                    let mut probs = Vec::with_capacity(clause.heads.len());
                    for h in &clause.heads {
                        let pt = Self::instantiate(h.prob.as_ref().expect("probabilistic"), base);
                        let deref = |t: &Term| self.deref(t);
                        let p = builtins::eval(&pt, &deref, 0).map_err(|e| {
                            gerr(format!(
                                "{}: probability of {}: {e}",
                                clause.loc,
                                Show(&self.full(&h.atom).unwrap_or(h.atom.clone()))
                            ))
                        })?;
                        let p = crate::term::round15(p.as_f64());
                        if !(0.0..=1.0).contains(&p) {
                            let head = Self::instantiate(&h.atom, base);
                            return Err(Error::Probability(format!(
                                "{}: invalid probability: {} of {} is outside [0, 1]",
                                clause.loc,
                                crate::term::python_float(p),
                                Show(&self.full(&head)?)
                            )));
                        }
                        probs.push(p);
                    }
                    let sum: f64 = probs.iter().sum();
                    if sum > 1.0 + 1e-9 {
                        return Err(Error::Probability(format!(
                            "{}: invalid probability: the annotated disjunction's probabilities sum to {} > 1",
                            clause.loc,
                            crate::term::python_float(sum)
                        )));
                    }
                    let g = self.gp.groups.len() as GroupId;
                    self.gp.groups.push(Group { probs });
                    self.group_ids.insert((cid, subst), g);
                    g
                }
            };
            body.push(Lit::Choice(gid, hi));
        }
        body.sort_unstable();
        body.dedup();
        if body.iter().any(|l| matches!(l, Lit::Pos(_)))
            && body.iter().any(|l| matches!(l, Lit::Neg(_)))
        {
            let pos: HashSet<AtomId> = body
                .iter()
                .filter_map(|l| if let Lit::Pos(a) = l { Some(*a) } else { None })
                .collect();
            if body
                .iter()
                .any(|l| matches!(l, Lit::Neg(a) if pos.contains(a)))
            {
                return Ok(());
            }
        }
        let t = &mut self.tables[tid as usize];
        let atom = if prog.preds[t.pred].instantiation_sensitive {
            match t.answer_atoms.get(&answer) {
                Some(&a) => a,
                None => {
                    let a = self.gp.fresh_atom(answer.clone());
                    t.answer_atoms.insert(answer.clone(), a);
                    a
                }
            }
        } else {
            self.gp.atom(answer.clone())
        };
        if nv > 0 {
            let bodies = self.gp.nonground_rules.entry(atom).or_default();
            if !bodies.iter().any(|(c, b)| *c == cid && **b == body[..]) {
                bodies.push((cid, body.clone().into_boxed_slice()));
            }
        }
        self.gp.add_rule(atom, body.into_boxed_slice());
        if t.answer_set.insert(atom) {
            t.answers.push((answer, nv, atom));
            self.answers_added += 1;
        }
        Ok(())
    }
}
