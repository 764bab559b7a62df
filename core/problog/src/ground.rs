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

use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};
use std::rc::Rc;

use crate::builtins::{self, Builtin, Num};
use crate::program::{Goal, IndexKey, Program};
use crate::term::{Show, Sym, Term};
use crate::Error;

/// Index of a ground atom in [`GroundProgram::atoms`].
pub type AtomId = u32;
/// Index of a random choice group in [`GroundProgram::groups`].
pub type GroupId = u32;

/// A literal of a ground rule body.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Lit {
    /// The atom is true.
    Pos(AtomId),
    /// The atom is false.
    Neg(AtomId),
    /// Choice `index` of the group was made.
    Choice(GroupId, u32),
}

/// A random choice: one ground instance of a probabilistic clause or annotated disjunction.
/// Its choices are mutually exclusive; with probability `1 - sum(probs)` none is made.
#[derive(Clone, Debug)]
pub struct Group {
    /// Probability of each head.
    pub probs: Vec<f64>,
}

/// The ground program found so far.
#[derive(Clone, Debug, Default)]
pub struct GroundProgram {
    /// Ground atoms (internal auxiliary atoms are `'$aux'(N)`).
    pub atoms: Vec<Term>,
    /// Atom ids by term.
    pub atom_ids: HashMap<Term, AtomId>,
    /// Rules per atom: each body is a sorted conjunction of literals (empty = fact).
    pub rules: Vec<Vec<Box<[Lit]>>>,
    /// Atoms that have an empty-body rule (certainly true).
    pub certain: Vec<bool>,
    /// Random choice groups.
    pub groups: Vec<Group>,
    rule_set: HashSet<(AtomId, Box<[Lit]>)>,
}

impl GroundProgram {
    fn atom(&mut self, t: Term) -> AtomId {
        if let Some(&id) = self.atom_ids.get(&t) {
            return id;
        }
        let id = self.atoms.len() as AtomId;
        self.atoms.push(t.clone());
        self.atom_ids.insert(t, id);
        self.rules.push(Vec::new());
        self.certain.push(false);
        id
    }

    fn add_rule(&mut self, atom: AtomId, body: Box<[Lit]>) {
        if self.certain[atom as usize] {
            return;
        }
        if self.rule_set.insert((atom, body.clone())) {
            if body.is_empty() {
                self.certain[atom as usize] = true;
                self.rules[atom as usize] = vec![body];
            } else {
                self.rules[atom as usize].push(body);
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum TState {
    Evaluating(usize),
    Incomplete { epoch: u64, low: usize },
    Complete,
}

#[derive(Debug)]
struct Table {
    pred: usize,
    key: Term,
    key_vars: u32,
    answers: Vec<(Term, u32, AtomId)>,
    answer_set: HashSet<AtomId>,
    state: TState,
    low: usize,
    loop_dep: bool,
}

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

    // ---- bindings ----------------------------------------------------------------------------

    fn deref(&self, t: &Term) -> Term {
        let mut cur = t.clone();
        while let Term::Var(v) = cur {
            match &self.bind[v as usize] {
                Some(b) => cur = b.clone(),
                None => return cur,
            }
        }
        cur
    }

    fn alloc(&mut self, n: u32) -> u32 {
        let base = self.bind.len() as u32;
        self.bind.resize(self.bind.len() + n as usize, None);
        base
    }

    fn mark(&self) -> (usize, usize) {
        (self.trail.len(), self.bind.len())
    }

    fn undo(&mut self, (t, b): (usize, usize)) {
        while self.trail.len() > t {
            let v = self.trail.pop().expect("trail");
            if (v as usize) < self.bind.len() {
                self.bind[v as usize] = None;
            }
        }
        self.bind.truncate(b);
    }

    fn set(&mut self, v: u32, t: Term) {
        self.bind[v as usize] = Some(t);
        self.trail.push(v);
    }

    fn unify(&mut self, a: &Term, b: &Term) -> bool {
        let x = self.deref(a);
        let y = self.deref(b);
        match (&x, &y) {
            (Term::Var(i), Term::Var(j)) if i == j => true,
            (Term::Var(i), _) => {
                self.set(*i, y);
                true
            }
            (_, Term::Var(j)) => {
                self.set(*j, x);
                true
            }
            (Term::App(p), Term::App(q)) => {
                if Rc::ptr_eq(p, q) {
                    return true;
                }
                if p.name != q.name || p.args.len() != q.args.len() {
                    return false;
                }
                let mut work = std::mem::take(&mut self.unify_work);
                work.clear();
                work.extend(p.args.iter().cloned().zip(q.args.iter().cloned()));
                let ok = self.unify_pairs(&mut work);
                self.unify_work = work;
                ok
            }
            _ => x == y,
        }
    }

    fn unify_pairs(&mut self, work: &mut Vec<(Term, Term)>) -> bool {
        while let Some((x, y)) = work.pop() {
            let x = self.deref(&x);
            let y = self.deref(&y);
            match (&x, &y) {
                (Term::Var(i), Term::Var(j)) if i == j => {}
                (Term::Var(i), _) => self.set(*i, y.clone()),
                (_, Term::Var(j)) => self.set(*j, x.clone()),
                (Term::App(p), Term::App(q)) => {
                    if Rc::ptr_eq(p, q) {
                        continue;
                    }
                    if p.name != q.name || p.args.len() != q.args.len() {
                        return false;
                    }
                    work.extend(p.args.iter().cloned().zip(q.args.iter().cloned()));
                }
                _ => {
                    if x != y {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Copies a template term, mapping `Var(k)` to `Var(base + k)`.
    fn instantiate(t: &Term, base: u32) -> Term {
        Self::instantiate_rec(t, base).0
    }

    /// `instantiate`, also telling whether anything changed (ground subterms are shared).
    fn instantiate_rec(t: &Term, base: u32) -> (Term, bool) {
        match t {
            Term::Var(k) => (Term::Var(base + k), true),
            Term::App(a) => {
                let mut changed = false;
                let args: Vec<Term> = a
                    .args
                    .iter()
                    .map(|x| {
                        let (r, c) = stacker::maybe_grow(32 * 1024, 1024 * 1024, || {
                            Self::instantiate_rec(x, base)
                        });
                        changed |= c;
                        r
                    })
                    .collect();
                with_args(t, a, args, changed)
            }
            _ => (t.clone(), false),
        }
    }

    /// Fully dereferences `t`; unbound variables are renamed canonically (first occurrence = 0)
    /// when `canon` is given.
    fn resolve(
        &self,
        t: &Term,
        canon: &mut Option<&mut Vec<u32>>,
        depth: usize,
    ) -> Result<Term, Error> {
        Ok(self.resolve_rec(t, canon, depth)?.0)
    }

    /// `resolve`, also telling whether the result differs from `t` (so unchanged subterms are
    /// shared instead of copied or compared).
    fn resolve_rec(
        &self,
        t: &Term,
        canon: &mut Option<&mut Vec<u32>>,
        depth: usize,
    ) -> Result<(Term, bool), Error> {
        if depth > MAX_TERM_DEPTH {
            return Err(Error::Limit(format!(
                "term deeper than {MAX_TERM_DEPTH} levels"
            )));
        }
        Ok(match t {
            Term::Var(_) => {
                let d = self.deref(t);
                match d {
                    Term::Var(v) => match canon {
                        Some(map) => {
                            let k = match map.iter().position(|x| *x == v) {
                                Some(k) => k,
                                None => {
                                    map.push(v);
                                    map.len() - 1
                                }
                            };
                            (Term::Var(k as u32), true)
                        }
                        None => (d, true),
                    },
                    other => (self.resolve_rec(&other, canon, depth + 1)?.0, true),
                }
            }
            Term::App(a) => {
                let mut changed = false;
                let mut args = Vec::with_capacity(a.args.len());
                for x in a.args.iter() {
                    let (r, c) = stacker::maybe_grow(32 * 1024, 1024 * 1024, || {
                        self.resolve_rec(x, canon, depth + 1)
                    })?;
                    changed |= c;
                    args.push(r);
                }
                with_args(t, a, args, changed)
            }
            _ => (t.clone(), false),
        })
    }

    fn canonical(&self, t: &Term) -> Result<(Term, u32), Error> {
        let mut map = Vec::new();
        let r = self.resolve(t, &mut Some(&mut map), 0)?;
        Ok((r, map.len() as u32))
    }

    fn full(&self, t: &Term) -> Result<Term, Error> {
        self.resolve(t, &mut None, 0)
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
        if result.is_err() {
            // Forget tables left unfinished by the error; their recorded rules stay valid.
            for t in &mut self.tables {
                if t.state != TState::Complete {
                    self.table_ids.remove(&t.key);
                    t.state = TState::Complete;
                }
            }
        }
        self.stack.clear();
        self.members.clear();
        result
    }

    // ---- tabling ---------------------------------------------------------------------------

    fn note_dependency(&mut self, low: usize) {
        if let Some(&top) = self.stack.last() {
            let t = &mut self.tables[top as usize];
            t.low = t.low.min(low);
            t.loop_dep = true;
        }
        self.min_hit = self.min_hit.min(low);
    }

    fn call(&mut self, pred: usize, t: &Term) -> Result<u32, Error> {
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
                self.tables.push(Table {
                    pred,
                    key: key.clone(),
                    key_vars,
                    answers: Vec::new(),
                    answer_set: HashSet::default(),
                    state: TState::Complete,
                    low: 0,
                    loop_dep: false,
                });
                self.table_ids.insert(key, tid);
                tid
            }
        };
        self.eval(tid)?;
        Ok(tid)
    }

    fn eval(&mut self, tid: u32) -> Result<(), Error> {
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
        for &m in &self.members[members_start..] {
            self.tables[m as usize].state = TState::Complete;
        }
        self.members.truncate(members_start);
        self.tables[tid as usize].state = TState::Complete;
        self.stack.pop();
        self.epoch += 1;
        Ok(())
    }

    fn run_clauses(&mut self, tid: u32) -> Result<(), Error> {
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

    fn record(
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
        let atom = self.gp.atom(answer.clone());
        self.gp.add_rule(atom, body.into_boxed_slice());
        let t = &mut self.tables[tid as usize];
        if t.answer_set.insert(atom) {
            t.answers.push((answer, nv, atom));
            self.answers_added += 1;
        }
        Ok(())
    }

    // ---- resolution ------------------------------------------------------------------------

    fn solve(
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

    fn solve_goal<'g>(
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
    fn negation(&mut self, g: &Goal, base: u32) -> Result<Option<Option<Lit>>, Error> {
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
                "not supported: negation (\\+) on a goal that depends on itself (negative cycle)",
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
        let key = Term::app(
            Sym::new("$bodies"),
            bodies
                .iter()
                .map(|b| Term::list(b.iter().map(lit_term).collect(), Term::atom("[]")))
                .collect(),
        );
        let gkey = (g as *const Goal as usize, key);
        let aux = match self.aux_ids.get(&gkey) {
            Some(&a) => a,
            None => {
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
        };
        Ok(Some(Some(Lit::Neg(aux))))
    }

    #[allow(clippy::too_many_arguments)]
    fn builtin<'g>(
        &mut self,
        b: Builtin,
        args: &[Term],
        loc: crate::Loc,
        conts: &mut Vec<(&'g Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        let arith = |g: &Grounder, t: &Term| -> Result<Num, Error> {
            let deref = |t: &Term| g.deref(t);
            builtins::eval(t, &deref, 0).map_err(|e| gerr(format!("{loc}: {e}")))
        };
        let test = |ok: bool,
                    g: &mut Grounder,
                    conts: &mut Vec<(&'g Goal, u32)>,
                    lits: &mut Vec<Lit>,
                    sink: &mut Sink<'_>| {
            if ok {
                g.solve(conts, lits, sink)
            } else {
                Ok(())
            }
        };
        use std::cmp::Ordering::*;
        use Builtin::*;
        match b {
            Unify | Is | Succ | Plus | Length => {
                let m = self.mark();
                let ok = match b {
                    Unify => self.unify(&args[0], &args[1]),
                    Is => {
                        let v = arith(self, &args[1])?.to_term();
                        self.unify(&args[0], &v)
                    }
                    Succ => match (self.deref(&args[0]), self.deref(&args[1])) {
                        (Term::Int(a), _) if a >= 0 => self.unify(&args[1], &Term::Int(a + 1)),
                        (Term::Var(_), Term::Int(b)) if b > 0 => {
                            self.unify(&args[0], &Term::Int(b - 1))
                        }
                        (Term::Var(_), Term::Int(0)) => false,
                        _ => return Err(gerr(format!("{loc}: succ/2: invalid arguments"))),
                    },
                    Plus => match (
                        self.deref(&args[0]),
                        self.deref(&args[1]),
                        self.deref(&args[2]),
                    ) {
                        (Term::Int(a), Term::Int(b), _) => self.unify(&args[2], &Term::Int(a + b)),
                        (Term::Int(a), _, Term::Int(c)) => self.unify(&args[1], &Term::Int(c - a)),
                        (_, Term::Int(b), Term::Int(c)) => self.unify(&args[0], &Term::Int(c - b)),
                        _ => return Err(gerr(format!("{loc}: plus/3: instantiation error"))),
                    },
                    Length => return self.length(args, loc, conts, lits, sink, m),
                    _ => unreachable!("unifying builtin"),
                };
                let r = if ok {
                    self.solve(conts, lits, sink)
                } else {
                    Ok(())
                };
                self.undo(m);
                r
            }
            NotUnify => {
                let m = self.mark();
                let ok = self.unify(&args[0], &args[1]);
                self.undo(m);
                test(!ok, self, conts, lits, sink)
            }
            Same | NotSame => {
                let a = self.full(&args[0])?;
                let c = self.full(&args[1])?;
                test((a == c) == (b == Same), self, conts, lits, sink)
            }
            Lt | Gt | Le | Ge | NumEq | NumNe => {
                let x = arith(self, &args[0])?;
                let y = arith(self, &args[1])?;
                let o = builtins::compare(x, y);
                let nan = x.as_f64().is_nan() || y.as_f64().is_nan();
                let ok = !nan
                    && match b {
                        Lt => o == Less,
                        Gt => o == Greater,
                        Le => o != Greater,
                        Ge => o != Less,
                        NumEq => o == Equal,
                        _ => o != Equal,
                    };
                test(ok || (nan && b == NumNe), self, conts, lits, sink)
            }
            Var | Nonvar | Atom | Atomic | Number | Integer | Float | Compound | Callable
            | Ground | IsList => {
                let t = self.deref(&args[0]);
                let ok = match b {
                    Var => matches!(t, Term::Var(_)),
                    Nonvar => !matches!(t, Term::Var(_)),
                    Atom => matches!(t, Term::Atom(_)),
                    Atomic => matches!(
                        t,
                        Term::Atom(_) | Term::Int(_) | Term::Float(_) | Term::Str(_)
                    ),
                    Number => matches!(t, Term::Int(_) | Term::Float(_)),
                    Integer => matches!(t, Term::Int(_)),
                    Float => matches!(t, Term::Float(_)),
                    Compound => matches!(t, Term::App(_)),
                    Callable => matches!(t, Term::App(_) | Term::Atom(_)),
                    Ground => self.full(&t)?.is_ground(),
                    _ => self
                        .list_items(&t)
                        .is_some_and(|(_, tail)| tail.is_atom("[]")),
                };
                test(ok, self, conts, lits, sink)
            }
            Between => {
                let lo = match self.deref(&args[0]) {
                    Term::Int(i) => i,
                    _ => {
                        return Err(gerr(format!(
                            "{loc}: between/3: lower bound must be an integer"
                        )))
                    }
                };
                let hi = match self.deref(&args[1]) {
                    Term::Int(i) => i,
                    t if t.is_atom("inf") => {
                        return Err(gerr(format!(
                            "{loc}: not supported: between/3 with an infinite bound"
                        )))
                    }
                    _ => {
                        return Err(gerr(format!(
                            "{loc}: between/3: upper bound must be an integer"
                        )))
                    }
                };
                match self.deref(&args[2]) {
                    Term::Int(x) => test(lo <= x && x <= hi, self, conts, lits, sink),
                    Term::Var(_) => {
                        for x in lo..=hi {
                            let m = self.mark();
                            if self.unify(&args[2], &Term::Int(x)) {
                                self.solve(conts, lits, sink)?;
                            }
                            self.undo(m);
                        }
                        Ok(())
                    }
                    _ => Err(gerr(format!(
                        "{loc}: between/3: third argument must be an integer"
                    ))),
                }
            }
        }
    }

    /// Items of a (partial) list and its tail, or `None` if `t` is not list-shaped.
    fn list_items(&self, t: &Term) -> Option<(Vec<Term>, Term)> {
        let mut items = Vec::new();
        let mut cur = self.deref(t);
        loop {
            match &cur {
                Term::App(a) if a.name.as_str() == "." && a.args.len() == 2 => {
                    items.push(a.args[0].clone());
                    let next = self.deref(&a.args[1]);
                    cur = next;
                }
                Term::Atom(_) | Term::Var(_) => return Some((items, cur)),
                _ => return None,
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn length(
        &mut self,
        args: &[Term],
        loc: crate::Loc,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
        m: (usize, usize),
    ) -> Result<(), Error> {
        let Some((items, tail)) = self.list_items(&args[0]) else {
            return Ok(());
        };
        let ok = if tail.is_atom("[]") {
            self.unify(&args[1], &Term::Int(items.len() as i64))
        } else if let Term::Var(_) = tail {
            match self.deref(&args[1]) {
                Term::Int(n) if n >= items.len() as i64 => {
                    let extra = (n as usize) - items.len();
                    if extra > crate::parser::MAX_LIST * 10 {
                        return Err(Error::Limit(format!(
                            "{loc}: length/2: list of {n} elements"
                        )));
                    }
                    let vb = self.alloc(extra as u32);
                    let fresh = Term::list(
                        (0..extra as u32).map(|k| Term::Var(vb + k)).collect(),
                        Term::atom("[]"),
                    );
                    self.unify(&tail, &fresh)
                }
                Term::Int(_) => false,
                _ => {
                    return Err(gerr(format!(
                        "{loc}: not supported: length/2 with a partial list and unbound length"
                    )))
                }
            }
        } else {
            false
        };
        let r = if ok {
            self.solve(conts, lits, sink)
        } else {
            Ok(())
        };
        self.undo(m);
        r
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

/// `t` (an application `a`) with its arguments replaced by `args` when any of them `changed`, else `t` itself
/// (ground subterms stay shared); the flag says which.
fn with_args(t: &Term, a: &crate::term::App, args: Vec<Term>, changed: bool) -> (Term, bool) {
    if changed {
        let app = crate::term::App {
            name: a.name,
            args: args.into_boxed_slice(),
            op: a.op,
        };
        (Term::App(Rc::new(app)), true)
    } else {
        (t.clone(), false)
    }
}
