//! The inference engine: a loaded program, its queries and evidence, and per-component compiled
//! results that are recomputed only where evidence changed.
//!
//! Components are the connected components of the random choice groups that the query and
//! evidence atoms depend on (union-find over groups). Each component is compiled on its own;
//! `P(q | e) = WMC(q ∧ e_C) / WMC(e_C)` with `e_C` the evidence of q's component `C`, since the
//! other components' evidence factors cancel. Adding or retracting evidence grounds only the new
//! atom (tables persist), merges components if needed, and marks one component for recompilation.

use rustc_hash::FxHashMap as HashMap;
use std::rc::Rc;

use crate::bdd::FALSE;
use crate::compile::{compile, support};
use crate::ground::{AtomId, Grounder, Lit};
use crate::parser::parse_program;
use crate::program::{Directive, Program, QUERY_RULE};
use crate::term::{Show, Sym, Term};
use crate::Error;

/// Handle of one query answer (an index into [`Engine::queries`]).
pub type QueryId = usize;

/// One query answer: a ground atom and its text as ProbLog prints it.
#[derive(Clone, Debug)]
pub struct QueryAtom {
    /// The atom.
    pub term: Term,
    /// `str(atom)` as ProbLog 2.3.0 prints it.
    pub text: String,
    /// Its ground atom.
    pub atom: AtomId,
}

#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
enum CompKey {
    /// Keyed by the union-find representative group.
    Group(u32),
    /// An atom that depends on no random choice.
    Constant(AtomId),
}

#[derive(Default)]
struct Component {
    roots: Vec<AtomId>,
    dirty: bool,
    evidence_ln: f64,
}

/// A loaded ProbLog program with incremental evidence.
pub struct Engine {
    grounder: Grounder,
    queries: Vec<QueryAtom>,
    query_index: HashMap<AtomId, QueryId>,
    evidence: HashMap<AtomId, bool>,
    evidence_order: Vec<AtomId>,
    uf: Vec<u32>,
    root_key: HashMap<AtomId, CompKey>,
    /// Number of random groups each root atom depends on (its variable-order key in `recompute`).
    support_len: HashMap<AtomId, usize>,
    comps: HashMap<CompKey, Component>,
    results: Vec<f64>,
    results_dirty: bool,
    scratch: Option<crate::bdd::Bdd>,
    memo: HashMap<crate::bdd::NodeId, crate::num::Ext>,
    pairs: HashMap<(crate::bdd::NodeId, crate::bdd::NodeId), crate::num::Ext>,
}

/// Parses one atom written as ProbLog text (without the final period), e.g. `seen(coke,table,10,5)`.
pub fn parse_atom(text: &str) -> Result<(Term, u32), Error> {
    let mut cs = parse_program(&format!("{text} ."))?;
    if cs.len() != 1 {
        return Err(Error::Grounding(format!("expected one atom, got: {text}")));
    }
    let c = cs.pop().expect("one clause");
    match c.term {
        Term::Atom(_) | Term::App(_) => Ok((c.term, c.nvars)),
        _ => Err(Error::Grounding(format!("not an atom: {text}"))),
    }
}

impl Engine {
    /// Parses and grounds a program's queries and evidence.
    pub fn from_source(src: &str) -> Result<Engine, Error> {
        Engine::new(Program::from_source(src)?)
    }

    /// Grounds a parsed program's queries and evidence.
    pub fn new(program: Program) -> Result<Engine, Error> {
        let prog = Rc::new(program);
        let mut e = Engine::without_directives(prog.clone());
        let mut given: HashMap<&Term, bool> = HashMap::default();
        for (d, value) in &prog.evidence {
            if given.insert(&d.atom, *value).is_some_and(|v| v != *value) {
                return Err(Error::InconsistentEvidence(format!(
                    "{}: inconsistent evidence: {} is given as both true and false",
                    d.loc,
                    Show(&d.atom)
                )));
            }
            e.add_evidence(&d.atom, *value)
                .map_err(|err| locate(err, d.loc))?;
        }
        let ev: Vec<(AtomId, bool)> = e
            .evidence_order
            .iter()
            .map(|a| (*a, e.evidence[a]))
            .collect();
        let mut propagated = None;
        let mut queries = prog.queries.clone();
        queries.extend(e.rule_queries()?);
        for q in &queries {
            let nvars = max_var(&q.atom);
            if let Some((n, 1)) = q.atom.functor() {
                if matches!(n.as_str(), "\\+" | "not") {
                    e.add_negated_query(&q.atom.args()[0], nvars)
                        .map_err(|err| locate(err, q.loc))?;
                    continue;
                }
            }
            if nvars == 0 {
                e.add_query_template(&q.atom, 0)
                    .map_err(|err| locate(err, q.loc))?;
                continue;
            }
            // Like `problog FILE`, leave out answers of non-ground queries that the evidence
            // makes certainly false.
            let answers = e
                .grounder
                .ground_atom(&q.atom, nvars)
                .map_err(|err| locate(err, q.loc))?;
            let p = propagated
                .get_or_insert_with(|| crate::propagate::Propagated::new(&e.grounder.gp, &ev));
            if answers.is_empty() {
                // ProbLog lists a non-ground query without answers with probability 0.
                let named = name_variables(&q.atom, nvars);
                let id = e.atom_for_unprovable(&named);
                e.add_answer(named, id, nvars, None)?;
            }
            for (term, id) in answers {
                if !p.is_false(&e.grounder.gp, id) {
                    e.add_answer(term, id, nvars, Some(p))
                        .map_err(|err| locate(err, q.loc))?;
                }
            }
        }
        Ok(e)
    }

    /// An engine over `prog` that ignores its `query` and `evidence` directives (`subquery/2,3`
    /// evaluates its goal in one).
    pub(crate) fn without_directives(prog: Rc<Program>) -> Engine {
        Engine {
            grounder: Grounder::new(prog),
            queries: Vec::new(),
            query_index: HashMap::default(),
            evidence: HashMap::default(),
            evidence_order: Vec::new(),
            uf: Vec::new(),
            root_key: HashMap::default(),
            support_len: HashMap::default(),
            comps: HashMap::default(),
            results: Vec::new(),
            results_dirty: true,
            scratch: None,
            memo: HashMap::default(),
            pairs: HashMap::default(),
        }
    }

    /// The queries that rules `query(Q) :- Body` define: one per answer of the body.
    fn rule_queries(&mut self) -> Result<Vec<Directive>, Error> {
        let prog = self.grounder.program().clone();
        let Some(&pid) = prog
            .pred_ids
            .get(&(Sym::new(QUERY_RULE), 1))
            .filter(|&&p| prog.preds[p].defined)
        else {
            return Ok(Vec::new());
        };
        let loc = prog.clauses[prog.preds[pid].heads[0].0 as usize].loc;
        let template = Term::app(Sym::new(QUERY_RULE), vec![Term::Var(0)]);
        let answers = self
            .grounder
            .ground_atom(&template, 1)
            .map_err(|err| locate(err, loc))?;
        Ok(answers
            .into_iter()
            .map(|(t, _)| Directive {
                atom: t.args()[0].clone(),
                loc,
            })
            .collect())
    }

    /// `query(\+ A)`: one answer `\+ A'` per answer `A'` of `A` with the complementary
    /// probability, or `\+ A` itself with probability 1 when `A` has no answer.
    fn add_negated_query(&mut self, atom: &Term, nvars: u32) -> Result<(), Error> {
        let not = |t: Term| Term::op(Sym::new("\\+"), vec![t]);
        let answers = self.grounder.ground_atom(atom, nvars)?;
        // ProbLog prints a negated query as `\+p(a)`.
        let text = |t: &Term| format!("\\+{}", Show(t));
        if answers.is_empty() {
            let named = name_variables(atom, nvars);
            let id = self.grounder.gp.certain_atom(not(named.clone()));
            self.add_ground_answer_as(not(named.clone()), id, text(&named));
        }
        for (t, id) in answers {
            if !t.is_ground() {
                return Err(Error::Grounding(format!(
                    "non-ground query answer {} (ProbLog: NonGroundQuery)",
                    Show(&not(t))
                )));
            }
            let neg = self.grounder.gp.negation_atom(not(t.clone()), id);
            self.add_ground_answer_as(not(t.clone()), neg, text(&t));
        }
        self.results_dirty = true;
        Ok(())
    }

    /// The query answers, in the order they were found.
    pub fn queries(&self) -> &[QueryAtom] {
        &self.queries
    }

    /// Adds `query(atom)`; a non-ground atom adds one query per answer. Returns their ids.
    pub fn add_query(&mut self, atom: &Term) -> Result<Vec<QueryId>, Error> {
        let nvars = max_var(atom);
        self.add_query_template(atom, nvars)
    }

    fn add_query_template(&mut self, atom: &Term, nvars: u32) -> Result<Vec<QueryId>, Error> {
        let answers = self.grounder.ground_atom(atom, nvars)?;
        let mut ids = Vec::new();
        let answers = if answers.is_empty() && atom.is_ground() {
            // A ground query with no proof has probability 0 (ProbLog prints it).
            vec![(atom.clone(), self.atom_for_unprovable(atom))]
        } else {
            answers
        };
        for (term, id) in answers {
            ids.extend(self.add_answer(term, id, nvars, None)?);
        }
        self.results_dirty = true;
        Ok(ids)
    }

    /// Adds the queries a rule `pattern :- goal` would define, one per distinct ground instance of
    /// `pattern` (`nvars` clause-local variables, shared by both), without changing the program:
    /// e.g. the joint `located(coke,kitchen,L0), located(cereal,kitchen,L1)` with pattern
    /// `s(L0,L1)`. Returns the instances' ids (their [`QueryAtom::term`] is the instance); adding
    /// the same pattern and goal again returns the same ids.
    pub fn add_goal_query(
        &mut self,
        pattern: &Term,
        goal: &Term,
        nvars: u32,
    ) -> Result<Vec<QueryId>, Error> {
        let answers = self.grounder.ground_goal(pattern, goal, nvars)?;
        Ok(answers
            .into_iter()
            .map(|(term, id)| self.add_ground_answer(term, id))
            .collect())
    }

    /// Registers one ground query answer (already grounded as atom `id`).
    /// A non-ground answer is accepted when it is certainly true, as ProbLog accepts it: ProbLog
    /// keeps one answer per clause that derived it, each must be certain (given the evidence,
    /// when `propagated`), and each is listed with its variables named `X<n+1>`, `X<n+2>`, … for
    /// a query with `query_vars` = n variables (numbered on for the next clause's answer).
    fn add_answer(
        &mut self,
        term: Term,
        id: AtomId,
        query_vars: u32,
        propagated: Option<&crate::propagate::Propagated>,
    ) -> Result<Vec<QueryId>, Error> {
        if term.is_ground() {
            return Ok(vec![self.add_ground_answer(term, id)]);
        }
        let gp = &self.grounder.gp;
        let mut by_clause: Vec<(u32, Vec<&[Lit]>)> = Vec::new();
        for (c, b) in gp.nonground_rules.get(&id).map_or(&[][..], |b| &b[..]) {
            match by_clause.iter_mut().find(|(k, _)| k == c) {
                Some((_, bs)) => bs.push(b),
                None => by_clause.push((*c, vec![b])),
            }
        }
        let certain = |bodies: &[&[Lit]]| match propagated {
            Some(p) => p.any_true(gp, bodies),
            None => bodies.iter().any(|b| b.is_empty()),
        };
        if by_clause.is_empty() || !by_clause.iter().all(|(_, bs)| certain(bs)) {
            return Err(Error::Grounding(format!(
                "non-ground query answer {} is probabilistic (ProbLog: NonGroundQuery)",
                Show(&term)
            )));
        }
        let nv = max_var(&term);
        let mut ids = Vec::new();
        for k in 0..by_clause.len() as u32 {
            let named = name_variables(&term, query_vars + k * nv);
            let atom = self.grounder.gp.certain_atom(named.clone());
            ids.push(self.add_ground_answer(named, atom));
        }
        Ok(ids)
    }

    /// Registers one ground query answer (already grounded as atom `id`).
    fn add_ground_answer(&mut self, term: Term, id: AtomId) -> QueryId {
        let text = Show(&term).to_string();
        self.add_ground_answer_as(term, id, text)
    }

    /// [`Engine::add_ground_answer`] printed as `text`.
    fn add_ground_answer_as(&mut self, term: Term, id: AtomId, text: String) -> QueryId {
        if let Some(&q) = self.query_index.get(&id) {
            return q;
        }
        let q = self.queries.len();
        self.queries.push(QueryAtom {
            text,
            term,
            atom: id,
        });
        self.query_index.insert(id, q);
        self.attach_root(id);
        self.results_dirty = true;
        q
    }

    fn atom_for_unprovable(&mut self, atom: &Term) -> AtomId {
        let gp = &mut self.grounder.gp;
        if let Some(&id) = gp.atom_ids.get(atom) {
            return id;
        }
        let id = gp.atoms.len() as AtomId;
        gp.atoms.push(atom.clone());
        gp.atom_ids.insert(atom.clone(), id);
        gp.rules.push(Vec::new());
        gp.certain.push(false);
        id
    }

    /// Sets evidence `atom = value` (replacing earlier evidence on the same atom). The atom must
    /// be ground; it is grounded now if it was never needed before.
    pub fn add_evidence(&mut self, atom: &Term, value: bool) -> Result<(), Error> {
        if !atom.is_ground() {
            return Err(Error::Grounding(format!(
                "unsupported: non-ground evidence {}",
                Show(atom)
            )));
        }
        let answers = self.grounder.ground_atom(atom, 0)?;
        let id = match answers.first() {
            Some(&(_, id)) => id,
            None => self.atom_for_unprovable(atom),
        };
        if self.evidence.insert(id, value).is_none() {
            self.evidence_order.push(id);
        }
        self.attach_root(id);
        self.mark_dirty(id);
        Ok(())
    }

    /// Removes evidence on `atom`; returns whether there was any.
    pub fn retract_evidence(&mut self, atom: &Term) -> Result<bool, Error> {
        let Some(&id) = self.grounder.gp.atom_ids.get(atom) else {
            return Ok(false);
        };
        if self.evidence.remove(&id).is_none() {
            return Ok(false);
        }
        self.evidence_order.retain(|&a| a != id);
        self.mark_dirty(id);
        Ok(true)
    }

    /// Adds evidence written as text, e.g. `add_evidence_text("seen(coke,table,10,5)", true)`.
    pub fn add_evidence_text(&mut self, atom: &str, value: bool) -> Result<(), Error> {
        let (t, _) = parse_atom(atom)?;
        self.add_evidence(&t, value)
    }

    fn find(&mut self, g: u32) -> u32 {
        let mut r = g;
        while self.uf[r as usize] != r {
            r = self.uf[r as usize];
        }
        let mut c = g;
        while self.uf[c as usize] != r {
            let n = self.uf[c as usize];
            self.uf[c as usize] = r;
            c = n;
        }
        r
    }

    fn key_of(&mut self, root: AtomId) -> CompKey {
        match self.root_key[&root] {
            CompKey::Group(g) => CompKey::Group(self.find(g)),
            k => k,
        }
    }

    fn mark_dirty(&mut self, root: AtomId) {
        let k = self.key_of(root);
        if let Some(c) = self.comps.get_mut(&k) {
            c.dirty = true;
        }
        self.results_dirty = true;
    }

    /// Puts a root atom (query or evidence) into its component, merging components as needed.
    fn attach_root(&mut self, root: AtomId) {
        if self.root_key.contains_key(&root) {
            return;
        }
        let groups = support(&self.grounder.gp, &[root]);
        self.support_len.insert(root, groups.len());
        while self.uf.len() < self.grounder.gp.groups.len() {
            let n = self.uf.len() as u32;
            self.uf.push(n);
        }
        let key = if groups.is_empty() {
            CompKey::Constant(root)
        } else {
            let first = self.find(groups[0].0);
            let mut rep = first;
            let mut merged: Vec<CompKey> = Vec::new();
            for &(g, _) in &groups[1..] {
                let r = self.find(g);
                if r != rep {
                    merged.push(CompKey::Group(r));
                    self.uf[r as usize] = rep;
                }
            }
            rep = self.find(rep);
            // Move the roots of merged components into the surviving one.
            let mut roots = Vec::new();
            for k in merged
                .into_iter()
                .chain(std::iter::once(CompKey::Group(first)))
            {
                if let Some(c) = self.comps.remove(&k) {
                    roots.extend(c.roots);
                }
            }
            let comp = self.comps.entry(CompKey::Group(rep)).or_default();
            comp.roots.extend(roots);
            CompKey::Group(rep)
        };
        self.root_key.insert(root, key);
        let comp = self.comps.entry(key).or_default();
        comp.roots.push(root);
        comp.dirty = true;
        self.results_dirty = true;
    }

    fn recompute(&mut self, key: CompKey) -> Result<(), Error> {
        let comp = self.comps.get(&key).expect("component");
        let mut ev: Vec<(AtomId, bool)> = comp
            .roots
            .iter()
            .filter_map(|r| self.evidence.get(r).map(|&v| (*r, v)))
            .collect();
        ev.sort_unstable();
        ev.dedup();
        let mut qs: Vec<AtomId> = comp
            .roots
            .iter()
            .copied()
            .filter(|r| self.query_index.contains_key(r))
            .collect();
        qs.sort_unstable();
        qs.dedup();
        // Variable order: evidence atoms with the fewest random groups first, so variables are
        // introduced in dependency order (e.g. larger objects before the ones they occlude).
        let mut roots: Vec<AtomId> = ev.iter().map(|e| e.0).collect();
        if roots.len() > 1 {
            roots.sort_unstable_by_key(|&r| (self.support_len[&r], r));
        }
        roots.extend(qs.iter().copied());
        let bdd = self.scratch.take().unwrap_or_default();
        let mut c = compile(&self.grounder.gp, &roots, bdd)?;
        let mut e = crate::bdd::TRUE;
        for &(a, v) in &ev {
            let n = c.roots[&a];
            let l = if v { n } else { c.bdd.not(n)? };
            e = c.bdd.and(e, l)?;
        }
        let mut memo = std::mem::take(&mut self.memo);
        let pe = c.bdd.wmc(e, &c.weights, &mut memo);
        if e == FALSE || pe.is_zero() {
            let names: Vec<String> = ev
                .iter()
                .map(|(a, v)| {
                    format!(
                        "evidence({},{})",
                        Show(&self.grounder.gp.atoms[*a as usize]),
                        v
                    )
                })
                .collect();
            return Err(Error::InconsistentEvidence(format!(
                "inconsistent evidence (probability 0): {}",
                names.join(", ")
            )));
        }
        self.results.resize(self.queries.len(), 0.0);
        for &q in &qs {
            let n = c.roots[&q];
            let pq = c.bdd.wmc_and(n, e, &c.weights, &memo, &mut self.pairs);
            self.results[self.query_index[&q]] = pq.ratio(pe).clamp(0.0, 1.0);
        }
        self.memo = memo;
        self.scratch = Some(c.bdd);
        let comp = self.comps.get_mut(&key).expect("component");
        comp.evidence_ln = pe.ln();
        comp.dirty = false;
        Ok(())
    }

    fn refresh(&mut self) -> Result<(), Error> {
        if !self.results_dirty {
            return Ok(());
        }
        let mut dirty: Vec<CompKey> = self
            .comps
            .iter()
            .filter(|(_, c)| c.dirty)
            .map(|(k, _)| *k)
            .collect();
        dirty.sort_by_key(|k| match k {
            CompKey::Group(g) => (0, *g),
            CompKey::Constant(a) => (1, *a),
        });
        for k in dirty {
            self.recompute(k)?;
        }
        self.results_dirty = false;
        Ok(())
    }

    /// `P(query | evidence)` for every query, indexed like [`Engine::queries`]. Only components
    /// whose evidence changed since the last call are recompiled.
    pub fn probabilities(&mut self) -> Result<&[f64], Error> {
        self.refresh()?;
        Ok(&self.results)
    }

    /// `P(query | evidence)` for one query.
    pub fn probability(&mut self, q: QueryId) -> Result<f64, Error> {
        self.refresh()?;
        Ok(self.results[q])
    }

    /// Every query answer with its probability, as `(text, probability)`.
    /// Two answers with the same text (different calls of an instantiation-sensitive
    /// predicate) give one row with the later answer's probability, as ProbLog's query table does.
    pub fn query_all(&mut self) -> Result<Vec<(String, f64)>, Error> {
        self.refresh()?;
        let mut rows: Vec<(String, f64)> = Vec::with_capacity(self.queries.len());
        let mut row_of: HashMap<&str, usize> = HashMap::default();
        for (q, &p) in self.queries.iter().zip(&self.results) {
            match row_of.get(q.text.as_str()) {
                Some(&r) => rows[r].1 = p,
                None => {
                    row_of.insert(&q.text, rows.len());
                    rows.push((q.text.clone(), p));
                }
            }
        }
        Ok(rows)
    }

    /// Natural log of the probability of all evidence (sum over components).
    pub fn evidence_log_probability(&mut self) -> Result<f64, Error> {
        self.refresh()?;
        let mut keys: Vec<CompKey> = Vec::new();
        for &a in &self.evidence_order.clone() {
            let k = self.key_of(a);
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
        Ok(keys.iter().map(|k| self.comps[k].evidence_ln).sum())
    }

    /// Number of independently compiled components.
    pub fn component_count(&self) -> usize {
        self.comps.len()
    }

    /// The grounder (tables and ground program), for inspection.
    pub fn grounder(&self) -> &Grounder {
        &self.grounder
    }
}

fn max_var(t: &Term) -> u32 {
    let mut m = 0;
    let mut stack = vec![t];
    while let Some(x) = stack.pop() {
        match x {
            Term::Var(v) => m = m.max(v + 1),
            Term::App(a) => stack.extend(a.args.iter()),
            _ => {}
        }
    }
    m
}

/// `t` with each variable `Var(k)` replaced by the atom `X<n+1+k>`, as ProbLog names the variables
/// of a query with `n` variables in its output.
fn name_variables(t: &Term, n: u32) -> Term {
    match t {
        Term::Var(k) => Term::atom(&format!("X{}", n + 1 + k)),
        Term::App(a) => Term::App(std::rc::Rc::new(crate::term::App {
            name: a.name,
            args: a.args.iter().map(|x| name_variables(x, n)).collect(),
            op: a.op,
        })),
        _ => t.clone(),
    }
}

fn locate(err: Error, loc: crate::Loc) -> Error {
    match err {
        Error::Grounding(m)
            if !m.contains(':') || m.starts_with("unknown") || m.starts_with("unsupported") =>
        {
            Error::Grounding(format!("{loc}: {m}"))
        }
        e => e,
    }
}
