//! The proofs of a `findall/3` goal as ProbLog 2.3.0 finds them, in its order.
//!
//! ProbLog grounds a findall goal into a fresh formula that keeps every node (`keep_all`,
//! `keep_duplicates`): facts (also deterministic ones) and built-in results become atoms, every
//! conjunction of two non-trivial parts a new node, and an answer with several proofs a new
//! disjunction. Its list elements are the branches of that formula's and/or structure, sorted by
//! the newest atom or conjunction node in each (a negation counts as its negative index). This
//! module replays ProbLog's evaluation to number the nodes as it does: depth first, clauses in
//! order, a call's results collected (and merged into disjunctions) before the first is passed
//! on, a disjunction's likewise, built-ins' result atoms made before their first result is used,
//! and calls answered from a per-findall cache of complete calls. The branches' leaves take their
//! truth values from our own grounding (a probabilistic fact's atom, a negation's literal).
//!
//! Replayed: conjunctions, disjunctions, negation, built-ins other than meta-calls, and calls to
//! non-recursive predicates defined by rules without probabilities and by ground facts and
//! body-less annotated disjunctions whose heads no other clause of the predicate can give. Other
//! goals are refused as "unsupported".

use super::{gerr, Grounder, Lit};
use crate::program::Goal;
use crate::term::{Show, Term};
use crate::{Error, Loc};
use rustc_hash::FxHashMap as HashMap;

/// A node of the replayed formula: 0 is true, a negative index the negation of a node.
type Node = i64;
/// `None` is false.
type Res = Option<Node>;
const TRUE: Node = 0;

/// A node of the replayed formula; an atom holds under its literals of our grounding (empty:
/// certainly).
#[derive(Clone, Debug)]
enum FNode {
    Atom(Vec<Lit>),
    Conj(Vec<Node>),
    Disj(Vec<Node>),
}

/// Atom identities ProbLog reuses nodes by.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
enum AtomKey {
    /// A fact or annotated-disjunction head (clause, head).
    Fact(u32, u32),
    /// A built-in result, by its name.
    Name(Term),
}

/// The replayed formula and the replay's state.
#[derive(Default)]
pub(super) struct Formula {
    nodes: Vec<FNode>,
    atoms: HashMap<AtomKey, Node>,
    /// Complete calls (variant → answers with their nodes).
    cache: HashMap<Term, Vec<(Term, Res)>>,
    /// Calls being evaluated (a repeat is recursion, refused).
    active: Vec<Term>,
    /// Our literals for each negation node handed out (`None`: the negation is false).
    negations: HashMap<Node, Option<Vec<Lit>>>,
}

impl Formula {
    fn push(&mut self, n: FNode) -> Node {
        self.nodes.push(n);
        self.nodes.len() as Node
    }

    fn atom(&mut self, key: AtomKey, value: Vec<Lit>) -> Node {
        if let Some(&n) = self.atoms.get(&key) {
            return n;
        }
        let n = self.push(FNode::Atom(value));
        self.atoms.insert(key, n);
        n
    }

    /// ProbLog's `add_and`/`add_or` with its compaction (`keep_duplicates`, no reuse).
    fn compound(&mut self, conj: bool, children: Vec<Res>) -> Res {
        let (absorbing, neutral) = if conj {
            (None, Some(TRUE))
        } else {
            (Some(TRUE), None)
        };
        if children.contains(&absorbing) {
            return absorbing;
        }
        let kept: Vec<Node> = children
            .into_iter()
            .filter(|c| *c != neutral)
            .map(|c| c.expect("false filtered or absorbing"))
            .collect();
        match kept.len() {
            0 => return neutral,
            1 => return Some(kept[0]),
            _ => {}
        }
        let distinct: rustc_hash::FxHashSet<Node> = kept.iter().copied().collect();
        let magnitudes: rustc_hash::FxHashSet<Node> = kept.iter().map(|c| c.abs()).collect();
        if distinct.len() > magnitudes.len() {
            return absorbing;
        }
        Some(self.push(if conj {
            FNode::Conj(kept)
        } else {
            FNode::Disj(kept)
        }))
    }

    /// `enumerate_branches`: each branch's sort key and leaves.
    fn branches(&self, index: Res, anc: &mut Vec<Node>, out: &mut Vec<(Node, Vec<Res>)>) {
        let Some(index) = index else {
            out.push((0, Vec::new()));
            return;
        };
        if anc.contains(&index) {
            out.push((0, Vec::new()));
        } else if index == TRUE {
            out.push((0, vec![Some(TRUE)]));
        } else if index < 0 {
            out.push((index, vec![Some(index)]));
        } else {
            match &self.nodes[index as usize - 1] {
                FNode::Atom(_) => out.push((index, vec![Some(index)])),
                FNode::Disj(cs) => {
                    anc.push(index);
                    for &c in cs {
                        self.branches(Some(c), anc, out);
                    }
                    anc.pop();
                }
                FNode::Conj(cs) => {
                    anc.push(index);
                    let mut acc: Vec<(Node, Vec<Res>)> = vec![(index, Vec::new())];
                    for &c in cs {
                        let mut bs = Vec::new();
                        self.branches(Some(c), anc, &mut bs);
                        let mut next = Vec::with_capacity(acc.len() * bs.len());
                        for (m, l) in &acc {
                            for (bm, bl) in &bs {
                                let mut leaves = l.clone();
                                leaves.extend_from_slice(bl);
                                next.push(((*m).max(*bm), leaves));
                            }
                        }
                        acc = next;
                    }
                    anc.pop();
                    out.extend(acc);
                }
            }
        }
    }

    /// A branch's leaves as our literals (`None`: the branch is false), as ProbLog's
    /// `copy_node` and `add_and` read them into the main formula.
    fn branch_value(&self, leaves: &[Res]) -> Option<Vec<Lit>> {
        if leaves.is_empty() {
            return None;
        }
        let mut lits = Vec::new();
        for &leaf in leaves {
            let leaf = leaf?;
            if leaf == TRUE {
                continue;
            }
            if leaf < 0 {
                // Every negation handed out has our literals.
                lits.extend_from_slice(self.negations.get(&leaf)?.as_ref()?);
                continue;
            }
            match &self.nodes[leaf as usize - 1] {
                FNode::Atom(l) => lits.extend_from_slice(l),
                other => unreachable!("compound leaf {other:?}"),
            }
        }
        Some(lits)
    }
}

/// Continuation of the replay: called with each result's node, the bindings in place.
type Each<'s> = dyn FnMut(&mut Grounder, &mut Formula, Res) -> Result<(), Error> + 's;

impl Grounder {
    /// The proofs of `findall(Pattern, Goal, _)` as ProbLog lists them: each element's pattern
    /// instance and literals (empty: certain), false proofs left out.
    pub(super) fn findall_proofs(
        &mut self,
        pattern: &Term,
        goal_term: &Term,
        goal: &Goal,
        loc: Loc,
    ) -> Result<Vec<(Term, Vec<Lit>)>, Error> {
        let mut f = Formula::default();
        let key_of = Term::app(
            crate::term::Sym::new("$answer"),
            vec![pattern.clone(), goal_term.clone()],
        );
        // The findall head's define: answers collected, then merged.
        let mut answers: Vec<(Term, Term, Vec<Res>)> = Vec::new();
        self.replay(&mut f, goal, 0, loc, &mut |g, _f, n| {
            let key = g.full(&key_of)?;
            match answers.iter_mut().find(|(k, _, _)| *k == key) {
                Some((_, _, ns)) => ns.push(n),
                None => answers.push((key, g.full(pattern)?, vec![n])),
            }
            Ok(())
        })?;
        let mut branches: Vec<(Node, Term, Vec<Res>)> = Vec::new();
        for (_, t, ns) in answers {
            let n = f.compound(false, ns);
            let mut bs = Vec::new();
            f.branches(n, &mut Vec::new(), &mut bs);
            branches.extend(bs.into_iter().map(|(m, l)| (m, t.clone(), l)));
        }
        branches.sort_by_key(|b| b.0);
        Ok(branches
            .into_iter()
            .filter_map(|(_, t, l)| f.branch_value(&l).map(|v| (t, v)))
            .collect())
    }

    fn unsupported(&self, loc: Loc, what: String) -> Error {
        gerr(format!("{loc}: unsupported: findall/3 over {what}"))
    }

    /// Replays ProbLog's evaluation of `goal`.
    fn replay(
        &mut self,
        f: &mut Formula,
        goal: &Goal,
        base: u32,
        loc: Loc,
        each: &mut Each<'_>,
    ) -> Result<(), Error> {
        match goal {
            Goal::True => {
                let n = f.atom(AtomKey::Name(Term::atom("true")), Vec::new());
                each(self, f, Some(n))
            }
            Goal::Fail => Ok(()),
            Goal::Conj(gs) => self.replay_conj(f, gs, base, loc, each),
            Goal::Disj(gs) => self.replay_disj(f, gs, base, loc, each),
            Goal::Not(g) => self.replay_not(f, g, base, loc, each),
            Goal::Builtin { builtin, .. } if builtin.is_meta() => {
                Err(self.unsupported(loc, "a nested call/N, forall/2, findall/3 or all/3".into()))
            }
            Goal::Builtin {
                builtin,
                args,
                loc: bloc,
            } => {
                let args: Vec<Term> = args.iter().map(|a| Self::instantiate(a, base)).collect();
                let args = &args;
                let key_of =
                    Term::app(crate::term::Sym::new(&format!("{builtin:?}")), args.clone());
                let mut results: Vec<Term> = Vec::new();
                let mut uncertain = false;
                let mut collect = |g: &mut Grounder, l: &[Lit]| {
                    uncertain |= !l.is_empty();
                    results.push(g.full(&key_of)?);
                    Ok(())
                };
                self.builtin(
                    *builtin,
                    args,
                    *bloc,
                    &mut Vec::new(),
                    &mut Vec::new(),
                    &mut collect,
                )?;
                if uncertain {
                    return Err(
                        self.unsupported(loc, format!("the probabilistic built-in {builtin:?}"))
                    );
                }
                let nodes: Vec<Node> = results
                    .iter()
                    .map(|r| f.atom(AtomKey::Name(r.clone()), Vec::new()))
                    .collect();
                for (r, n) in results.iter().zip(nodes) {
                    let m = self.mark();
                    let ok = self.unify(&key_of, r);
                    debug_assert!(ok, "a built-in's result unifies with its call");
                    let res = each(self, f, Some(n));
                    self.undo(m);
                    res?;
                }
                Ok(())
            }
            Goal::Call { term, pred, .. } => {
                let term = Self::instantiate(term, base);
                self.replay_call(f, &term, *pred, loc, each)
            }
        }
    }

    /// `a, b, …` as ProbLog's right-nested binary conjunctions.
    fn replay_conj(
        &mut self,
        f: &mut Formula,
        gs: &[Goal],
        base: u32,
        loc: Loc,
        each: &mut Each<'_>,
    ) -> Result<(), Error> {
        match gs {
            [] => each(self, f, Some(TRUE)),
            [g] => self.replay(f, g, base, loc, each),
            [g, rest @ ..] => self.replay(f, g, base, loc, &mut |s, f, n1| {
                if n1.is_none() {
                    return Ok(());
                }
                s.replay_conj(f, rest, base, loc, &mut |s, f, n2| match f
                    .compound(true, vec![n1, n2])
                {
                    None => Ok(()),
                    n => each(s, f, n),
                })
            }),
        }
    }

    /// `a ; b ; …` as ProbLog's right-nested binary disjunctions, each collecting its results
    /// (by the instance of the goal's terms) before passing them on.
    fn replay_disj(
        &mut self,
        f: &mut Formula,
        gs: &[Goal],
        base: u32,
        loc: Loc,
        each: &mut Each<'_>,
    ) -> Result<(), Error> {
        let [g, rest @ ..] = gs else {
            return Ok(());
        };
        if rest.is_empty() {
            return self.replay(f, g, base, loc, each);
        }
        let mut terms = Vec::new();
        for g in gs {
            goal_terms(g, &mut terms);
        }
        let terms: Vec<Term> = terms.iter().map(|t| Self::instantiate(t, base)).collect();
        let key_of = Term::app(crate::term::Sym::new("$context"), terms);
        let mut results: Vec<(Term, Vec<Res>)> = Vec::new();
        let mut collect = |s: &mut Grounder, _f: &mut Formula, n: Res| {
            let key = s.full(&key_of)?;
            match results.iter_mut().find(|(k, _)| *k == key) {
                Some((_, ns)) => ns.push(n),
                None => results.push((key, vec![n])),
            }
            Ok(())
        };
        self.replay(f, g, base, loc, &mut collect)?;
        self.replay_disj(f, rest, base, loc, &mut collect)?;
        let merged: Vec<(Term, Res)> = results
            .into_iter()
            .map(|(k, ns)| (k, f.compound(false, ns)))
            .collect();
        self.deliver(f, &key_of, merged, each)
    }

    /// `\+ G`: `G` evaluated completely; the negation of its disjunction, or of a new atom
    /// that ProbLog gives probability `False` when `G` has no result.
    fn replay_not(
        &mut self,
        f: &mut Formula,
        g: &Goal,
        base: u32,
        loc: Loc,
        each: &mut Each<'_>,
    ) -> Result<(), Error> {
        let mut nodes: Vec<Res> = Vec::new();
        self.replay(f, g, base, loc, &mut |_s, _f, n| {
            if n.is_some() && !nodes.contains(&n) {
                nodes.push(n);
            }
            Ok(())
        })?;
        // Our literals for the negation, at these bindings.
        let ours: Option<Vec<Lit>> = self.negation(g, base)?.map(|l| l.into_iter().collect());
        // No result: ProbLog's negation is true (its `keep_all` flag is not seen there).
        if nodes.is_empty() {
            return each(self, f, Some(TRUE));
        }
        match f.compound(false, nodes) {
            Some(TRUE) | None => Ok(()),
            Some(n) => {
                f.negations.insert(-n, ours);
                each(self, f, Some(-n))
            }
        }
    }

    /// A call to a user predicate: answered from the cache, or its clauses evaluated in order and
    /// their results collected (by answer) before the first is passed on.
    fn replay_call(
        &mut self,
        f: &mut Formula,
        term: &Term,
        pred: usize,
        loc: Loc,
        each: &mut Each<'_>,
    ) -> Result<(), Error> {
        if !self.prog.preds[pred].defined {
            // An unknown predicate: the error (or failure under `unknown(fail)`) our solver gives.
            let call = Goal::Call {
                term: term.clone(),
                pred,
                loc,
            };
            return self.solve_each(
                &call,
                &mut Vec::new(),
                &mut |_g: &mut Grounder, _l: &[Lit]| Ok(()),
            );
        }
        let (variant, _) = self.canonical(term)?;
        let results = match f.cache.get(&variant) {
            Some(r) => r.clone(),
            None => {
                if f.active.contains(&variant) {
                    return Err(
                        self.unsupported(loc, format!("the recursive call {}", Show(&variant)))
                    );
                }
                f.active.push(variant.clone());
                let r = self.replay_clauses(f, term, pred, loc);
                f.active.pop();
                let r = r?;
                f.cache.insert(variant, r.clone());
                r
            }
        };
        self.deliver(f, term, results, each)
    }

    /// Passes collected results on in order (each bound into `term`); false ones are dropped.
    fn deliver(
        &mut self,
        f: &mut Formula,
        term: &Term,
        results: Vec<(Term, Res)>,
        each: &mut Each<'_>,
    ) -> Result<(), Error> {
        for (r, n) in results.into_iter().filter(|(_, n)| n.is_some()) {
            let m = self.mark();
            let ok = self.unify(term, &r);
            debug_assert!(ok, "a result unifies with its call");
            let res = each(self, f, n);
            self.undo(m);
            res?;
        }
        Ok(())
    }

    fn replay_clauses(
        &mut self,
        f: &mut Formula,
        term: &Term,
        pred: usize,
        loc: Loc,
    ) -> Result<Vec<(Term, Res)>, Error> {
        let prog = self.prog.clone();
        let p = &prog.preds[pred];
        let mut results: Vec<(Term, Vec<Res>)> = Vec::new();
        let mut add = |r: Term, n: Res| match results.iter_mut().find(|(k, _)| *k == r) {
            Some((_, ns)) => ns.push(n),
            None => results.push((r, vec![n])),
        };
        for &(cid, hi) in &p.heads {
            let clause = &prog.clauses[cid as usize];
            let head = &clause.heads[hi as usize];
            let fact = matches!(clause.body, Goal::True);
            if !fact && clause.is_probabilistic() {
                return Err(
                    self.unsupported(loc, format!("the probabilistic rule at {}", clause.loc))
                );
            }
            if fact && !head.atom.is_ground() {
                return Err(
                    self.unsupported(loc, format!("the non-ground fact {}", Show(&head.atom)))
                );
            }
            let m = self.mark();
            let base = self.alloc(clause.nvars);
            let h = Self::instantiate(&head.atom, base);
            if self.unify(term, &h) {
                if fact {
                    let value = self.fact_value(pred, cid, hi, loc)?;
                    let n = f.atom(AtomKey::Fact(cid, hi), value);
                    add(self.full(term)?, Some(n));
                } else {
                    let mut found: Vec<(Term, Res)> = Vec::new();
                    let r = self.replay(f, &clause.body, base, loc, &mut |s, _f, n| {
                        found.push((s.full(term)?, n));
                        Ok(())
                    });
                    if let Err(e) = r {
                        self.undo(m);
                        return Err(e);
                    }
                    for (t, n) in found {
                        add(t, n);
                    }
                }
            }
            self.undo(m);
        }
        if let Some((t, _)) = results.iter().find(|(t, _)| !t.is_ground()) {
            return Err(self.unsupported(
                loc,
                format!("a goal with the non-ground answer {}", Show(t)),
            ));
        }
        Ok(results
            .into_iter()
            .map(|(t, ns)| {
                let n = f.compound(false, ns);
                (t, n)
            })
            .collect())
    }

    /// The value of a ground fact or body-less AD head: our literals for its atom, which stand
    /// for this fact alone when no other clause of the predicate can give the same head.
    fn fact_value(&mut self, pred: usize, cid: u32, hi: u32, loc: Loc) -> Result<Vec<Lit>, Error> {
        let prog = self.prog.clone();
        let clause = &prog.clauses[cid as usize];
        let head = &clause.heads[hi as usize].atom;
        if clause.heads[hi as usize].prob.is_none() {
            return Ok(Vec::new());
        }
        for &(c2, h2) in &prog.preds[pred].heads {
            if (c2, h2) == (cid, hi) {
                continue;
            }
            let other = &prog.clauses[c2 as usize];
            let m = self.mark();
            let base = self.alloc(other.nvars);
            let o = Self::instantiate(&other.heads[h2 as usize].atom, base);
            let clash = self.unify(head, &o);
            self.undo(m);
            if clash {
                return Err(self.unsupported(
                    loc,
                    format!("a predicate with two clauses for {}", Show(head)),
                ));
            }
        }
        let call = Goal::Call {
            term: head.clone(),
            pred,
            loc,
        };
        let mut lits = Vec::new();
        self.solve_each(
            &call,
            &mut Vec::new(),
            &mut |_g: &mut Grounder, l: &[Lit]| {
                lits = l.to_vec();
                Ok(())
            },
        )?;
        Ok(lits)
    }
}

/// The terms of a goal (calls and built-in arguments), whose instances tell its results apart.
fn goal_terms(g: &Goal, out: &mut Vec<Term>) {
    match g {
        Goal::True | Goal::Fail => {}
        Goal::Conj(gs) | Goal::Disj(gs) => gs.iter().for_each(|g| goal_terms(g, out)),
        Goal::Not(g) => goal_terms(g, out),
        Goal::Builtin { args, .. } => out.extend(args.iter().cloned()),
        Goal::Call { term, .. } => out.push(term.clone()),
    }
}
