//! Variable bindings with a trail, unification, and copying terms in and out of the binding store
//! (instantiating clause templates, resolving to canonical call and answer terms).

use std::rc::Rc;

use super::{Grounder, MAX_TERM_DEPTH};
use crate::term::Term;
use crate::Error;

impl Grounder {
    pub(super) fn deref(&self, t: &Term) -> Term {
        let mut cur = t.clone();
        while let Term::Var(v) = cur {
            match &self.bind[v as usize] {
                Some(b) => cur = b.clone(),
                None => return cur,
            }
        }
        cur
    }

    pub(super) fn alloc(&mut self, n: u32) -> u32 {
        let base = self.bind.len() as u32;
        self.bind.resize(self.bind.len() + n as usize, None);
        base
    }

    pub(super) fn mark(&self) -> (usize, usize) {
        (self.trail.len(), self.bind.len())
    }

    pub(super) fn undo(&mut self, (t, b): (usize, usize)) {
        while self.trail.len() > t {
            let v = self.trail.pop().expect("trail");
            if (v as usize) < self.bind.len() {
                self.bind[v as usize] = None;
            }
        }
        self.bind.truncate(b);
    }

    pub(super) fn set(&mut self, v: u32, t: Term) {
        self.bind[v as usize] = Some(t);
        self.trail.push(v);
    }

    pub(super) fn unify(&mut self, a: &Term, b: &Term) -> bool {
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

    pub(super) fn unify_pairs(&mut self, work: &mut Vec<(Term, Term)>) -> bool {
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
    pub(super) fn instantiate(t: &Term, base: u32) -> Term {
        Self::instantiate_rec(t, base).0
    }

    /// `instantiate`, also telling whether anything changed (ground subterms are shared).
    pub(super) fn instantiate_rec(t: &Term, base: u32) -> (Term, bool) {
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
    pub(super) fn resolve(
        &self,
        t: &Term,
        canon: &mut Option<&mut Vec<u32>>,
        depth: usize,
    ) -> Result<Term, Error> {
        Ok(self.resolve_rec(t, canon, depth)?.0)
    }

    /// `resolve`, also telling whether the result differs from `t` (so unchanged subterms are
    /// shared instead of copied or compared).
    pub(super) fn resolve_rec(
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

    pub(super) fn canonical(&self, t: &Term) -> Result<(Term, u32), Error> {
        let mut map = Vec::new();
        let r = self.resolve(t, &mut Some(&mut map), 0)?;
        Ok((r, map.len() as u32))
    }

    pub(super) fn full(&self, t: &Term) -> Result<Term, Error> {
        self.resolve(t, &mut None, 0)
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
