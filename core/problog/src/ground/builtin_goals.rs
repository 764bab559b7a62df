//! Built-in predicates as goals: unification, arithmetic, comparisons, type tests, `between/3`,
//! `length/2` and `sort/2` (the meta-calls are in `meta_call` and `findall`).

use super::{gerr, Grounder, Lit, Sink};
use crate::builtins::{self, Builtin, Num};
use crate::program::Goal;
use crate::term::Term;
use crate::Error;

impl Grounder {
    pub(super) fn builtin<'g>(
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
            Call(_) => self.meta_call(args, false, loc, conts, lits, sink),
            TryCall(_) => self.meta_call(args, true, loc, conts, lits, sink),
            Forall => self.forall(args, loc, conts, lits, sink),
            Findall | All { .. } => self.findall(b, args, loc, conts, lits, sink),
            EnumGroups { two_lists } => self.enum_groups(two_lists, args, loc, conts, lits, sink),
            ClauseOf => self.clause_of(args, loc, conts, lits, sink),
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
            Sort => {
                let list = self.full(&args[0])?;
                let items = match self.list_items(&list) {
                    Some((items, tail)) if tail.is_atom("[]") => items,
                    _ => {
                        return Err(gerr(format!(
                            "{loc}: sort/2: the first argument is not a list"
                        )))
                    }
                };
                if !items.iter().all(Term::is_ground) {
                    return Err(gerr(format!(
                        "{loc}: unsupported: sort/2 of a list with variables"
                    )));
                }
                let mut items = items;
                items.sort_by(builtins::standard_order);
                items.dedup();
                let sorted = Term::list(items, Term::atom("[]"));
                let m = self.mark();
                let r = if self.unify(&args[1], &sorted) {
                    self.solve(conts, lits, sink)
                } else {
                    Ok(())
                };
                self.undo(m);
                r
            }
            Subquery => self.subquery(args, loc, conts, lits, sink),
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
                            "{loc}: unsupported: between/3 with an infinite bound"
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
    pub(super) fn list_items(&self, t: &Term) -> Option<(Vec<Term>, Term)> {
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
    pub(super) fn length(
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
                        "{loc}: unsupported: length/2 with a partial list and unbound length"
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

    /// `enum_groups(+Groups, +Values, -Group, -GroupValues)` (`two_lists`) and
    /// `enum_groups(+Pairs, -Group, -GroupValues)` (pairs such as `G-V`): one answer per distinct
    /// group, in the order groups are first seen, with its values in list order (library(lists)'s
    /// Python externs; `zip` stops at the shorter list).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn enum_groups(
        &mut self,
        two_lists: bool,
        args: &[Term],
        loc: crate::Loc,
        conts: &mut Vec<(&Goal, u32)>,
        lits: &mut Vec<Lit>,
        sink: &mut Sink<'_>,
    ) -> Result<(), Error> {
        let list = |g: &Grounder, t: &Term| -> Result<Vec<Term>, Error> {
            match g.list_items(t) {
                Some((items, tail)) if tail.is_atom("[]") => {
                    items.iter().map(|i| g.full(i)).collect()
                }
                _ => Err(gerr(format!(
                    "{loc}: enum_groups/{}: expected a list, got {}",
                    args.len(),
                    crate::term::Show(&g.full(t)?)
                ))),
            }
        };
        let pairs: Vec<(Term, Term)> = if two_lists {
            let values = list(self, &args[1])?;
            list(self, &args[0])?.into_iter().zip(values).collect()
        } else {
            list(self, &args[0])?
                .into_iter()
                .map(|p| match p.args() {
                    [g, v] => Ok((g.clone(), v.clone())),
                    _ => Err(gerr(format!(
                        "{loc}: enum_groups/3: not a pair: {}",
                        crate::term::Show(&p)
                    ))),
                })
                .collect::<Result<_, _>>()?
        };
        let mut groups: Vec<(Term, Vec<Term>)> = Vec::new();
        for (g, v) in pairs {
            match groups.iter_mut().find(|(h, _)| *h == g) {
                Some((_, vs)) => vs.push(v),
                None => groups.push((g, vec![v])),
            }
        }
        for (g, vs) in groups {
            let m = self.mark();
            let (group, values) = (&args[args.len() - 2], &args[args.len() - 1]);
            if self.unify(group, &g) && self.unify(values, &Term::list(vs, Term::atom("[]"))) {
                let r = self.solve(conts, lits, sink);
                if r.is_err() {
                    self.undo(m);
                    return r;
                }
            }
            self.undo(m);
        }
        Ok(())
    }
}
