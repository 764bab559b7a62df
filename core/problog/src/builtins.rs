//! Built-in predicates (which exist, which are refused) and arithmetic with ProbLog's (Python's)
//! semantics: `/` is true division, `//` floors, `mod`/`rem` take the divisor's sign, `**`/`^` is
//! Python's `pow`.

use crate::term::Term;

/// The built-in predicates the engine evaluates itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Builtin {
    /// `=/2`.
    Unify,
    /// `\=/2`.
    NotUnify,
    /// `==/2`.
    Same,
    /// `\==/2`.
    NotSame,
    /// `is/2`.
    Is,
    /// `</2`.
    Lt,
    /// `>/2`.
    Gt,
    /// `=</2`.
    Le,
    /// `>=/2`.
    Ge,
    /// `=:=/2`.
    NumEq,
    /// `=\=/2`.
    NumNe,
    /// `var/1`.
    Var,
    /// `nonvar/1`.
    Nonvar,
    /// `atom/1`.
    Atom,
    /// `atomic/1`.
    Atomic,
    /// `number/1`.
    Number,
    /// `integer/1`.
    Integer,
    /// `float/1`.
    Float,
    /// `compound/1`.
    Compound,
    /// `callable/1`.
    Callable,
    /// `ground/1`.
    Ground,
    /// `is_list/1`.
    IsList,
    /// `length/2`.
    Length,
    /// `subquery/2,3`: a goal's probability as a number (`ground::subquery`).
    Subquery,
    /// `between/3`.
    Between,
    /// `succ/2`.
    Succ,
    /// `plus/3`.
    Plus,
    /// `sort/2` (of a list of ground terms).
    Sort,
    /// `call/N` for N = 1..9 (and `once/1`, which is `call/1` in ProbLog 2.3.0): the goal with
    /// this many extra arguments appended.
    Call(usize),
    /// `forall/2`, as ProbLog defines it: `\+ (call(A), \+ call(B))`.
    Forall,
    /// `clause/2` (of deterministic clauses, with a callable head).
    ClauseOf,
    /// `findall/3` with ProbLog's semantics over probabilistic facts (see `ground::findall`).
    Findall,
    /// `all/3` (`false`) and `all_or_none/3` (`true`: the empty list too): one list per set of
    /// the goal's answers (see `ground::findall`).
    All {
        /// Whether the empty list is an answer (`all_or_none/3`).
        or_none: bool,
    },
    /// `try_call/N` for N = 1..9: `call/N`, except that a goal which cannot be called (unbound,
    /// not callable, an unknown predicate) fails instead of being an error.
    TryCall(usize),
    /// `enum_groups/3` (of a list of `Group-Value` pairs, `false`) and `enum_groups/4` (of a
    /// list of groups and a list of values, `true`): each group, first seen first, with its
    /// values, as library(lists)'s Python externs do.
    EnumGroups {
        /// The groups and the values are two lists (`enum_groups/4`).
        two_lists: bool,
    },
}

impl Builtin {
    /// Whether the built-in calls one of its arguments as a goal (call/N, try_call/N, forall/2,
    /// findall/3, all/3), so that which predicates it reaches is only known while grounding.
    pub fn is_meta(self) -> bool {
        matches!(
            self,
            Builtin::Call(_)
                | Builtin::TryCall(_)
                | Builtin::Forall
                | Builtin::Findall
                | Builtin::All { .. }
        )
    }
}

/// The built-in `name/arity`, if the engine implements it.
pub fn lookup(name: &str, arity: usize) -> Option<Builtin> {
    use Builtin::*;
    Some(match (name, arity) {
        ("=", 2) => Unify,
        ("\\=", 2) => NotUnify,
        ("==", 2) => Same,
        ("\\==", 2) => NotSame,
        ("is", 2) => Is,
        ("<", 2) => Lt,
        (">", 2) => Gt,
        ("=<", 2) => Le,
        (">=", 2) => Ge,
        ("=:=", 2) => NumEq,
        ("=\\=", 2) => NumNe,
        ("var", 1) => Var,
        ("nonvar", 1) => Nonvar,
        ("atom", 1) => Atom,
        ("atomic", 1) => Atomic,
        ("number", 1) => Number,
        ("integer", 1) => Integer,
        ("float", 1) => Float,
        ("compound", 1) => Compound,
        ("callable", 1) => Callable,
        ("ground", 1) => Ground,
        ("is_list", 1) => IsList,
        ("length", 2) => Length,
        ("subquery", 2 | 3) => Subquery,
        ("between", 3) => Between,
        ("succ", 2) => Succ,
        ("plus", 3) => Plus,
        ("sort", 2) => Sort,
        ("call", n @ 1..=9) => Call(n - 1),
        // ProbLog 2.3.0's once/1 is its call/1: every answer, not just the first.
        ("once", 1) => Call(0),
        ("forall", 2) => Forall,
        ("findall", 3) => Findall,
        ("all", 3) => All { or_none: false },
        ("all_or_none", 3) => All { or_none: true },
        ("try_call", n @ 1..=9) => TryCall(n - 1),
        ("enum_groups", 3) => EnumGroups { two_lists: false },
        ("enum_groups", 4) => EnumGroups { two_lists: true },
        ("clause", 2) => ClauseOf,
        _ => return None,
    })
}

/// ProbLog built-ins this engine refuses with "unsupported" rather than mis-evaluating.
pub fn is_unsupported(name: &str, arity: usize) -> bool {
    matches!(
        (name, arity),
        ("call", _)
            | ("call_nc", _)
            | ("=..", 2)
            | ("arg", 3)
            | ("functor", 3)
            | ("compare", 3)
            | ("@<", 2)
            | ("@>", 2)
            | ("@=<", 2)
            | ("@>=", 2)
            | ("=@=", 2)
            | ("assert", 1)
            | ("asserta", 1)
            | ("assertz", 1)
            | ("retract", 1)
            | ("write", _)
            | ("writeln", _)
            | ("writenl", _)
            | ("nl", 0)
            | ("debugprint", _)
            | ("atom_number", 2)
            | ("atom_codes", 2)
            | ("atom_chars", 2)
            | ("atom_length", 2)
            | ("consult", 1)
            | ("use_module", _)
            | ("dbreference", 1)
            | ("rational", 1)
            | ("simple", 1)
            | ("primitive", 1)
    )
}

/// A number: integer or float.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Num {
    /// Integer.
    I(i64),
    /// Float.
    F(f64),
}

impl Num {
    /// As a float.
    pub fn as_f64(self) -> f64 {
        match self {
            Num::I(i) => i as f64,
            Num::F(x) => x,
        }
    }

    /// As a term (floats rounded like ProbLog constants).
    pub fn to_term(self) -> Term {
        match self {
            Num::I(i) => Term::Int(i),
            Num::F(x) => Term::float(x),
        }
    }
}

/// Numeric comparison with Python semantics (ints and floats compare by value).
pub fn compare(a: Num, b: Num) -> std::cmp::Ordering {
    match (a, b) {
        (Num::I(x), Num::I(y)) => x.cmp(&y),
        _ => a
            .as_f64()
            .partial_cmp(&b.as_f64())
            .unwrap_or(std::cmp::Ordering::Equal),
    }
}

fn overflow() -> String {
    "unsupported: integer overflow (ProbLog uses unbounded integers)".into()
}

fn int_pow(a: i64, b: i64) -> Result<Num, String> {
    if b < 0 {
        return Ok(Num::F((a as f64).powf(b as f64)));
    }
    let e = u32::try_from(b).map_err(|_| overflow())?;
    a.checked_pow(e).map(Num::I).ok_or_else(overflow)
}

/// Evaluates an arithmetic expression whose variables are already dereferenced by `deref`.
/// Errors name the problem (unbound variable, unknown function, division by zero, domain error).
pub fn eval(t: &Term, deref: &dyn Fn(&Term) -> Term, depth: usize) -> Result<Num, String> {
    if depth > 100_000 {
        return Err("arithmetic expression too deep".into());
    }
    let t = deref(t);
    match &t {
        Term::Int(i) => Ok(Num::I(*i)),
        Term::Float(x) => Ok(Num::F(*x)),
        Term::Var(_) => Err("instantiation error: unbound variable in arithmetic".into()),
        Term::Atom(s) => match s.as_str() {
            "pi" => Ok(Num::F(std::f64::consts::PI)),
            "e" => Ok(Num::F(std::f64::consts::E)),
            "inf" => Ok(Num::F(f64::INFINITY)),
            "nan" => Ok(Num::F(f64::NAN)),
            "epsilon" => Ok(Num::F(f64::EPSILON)),
            other => Err(format!("unknown arithmetic function '{other}'/0")),
        },
        Term::Str(_) => Err(format!(
            "type error: {} is not a number",
            crate::term::Show(&t)
        )),
        Term::App(app) => {
            let name = app.name.as_str();
            let args: Vec<Num> = app
                .args
                .iter()
                .map(|a| eval(a, deref, depth + 1))
                .collect::<Result<_, _>>()?;
            let f = |x: Num| x.as_f64();
            let domain = |v: f64| -> Result<Num, String> {
                if v.is_nan() {
                    Err(format!("arithmetic error: math domain error in {name}"))
                } else {
                    Ok(Num::F(v))
                }
            };
            use Num::{F, I};
            match (name, args.as_slice()) {
                ("+", [a]) => Ok(*a),
                ("-", [I(a)]) => a.checked_neg().map(I).ok_or_else(overflow),
                ("-", [F(a)]) => Ok(F(-a)),
                ("+", [I(a), I(b)]) => a.checked_add(*b).map(I).ok_or_else(overflow),
                ("-", [I(a), I(b)]) => a.checked_sub(*b).map(I).ok_or_else(overflow),
                ("*", [I(a), I(b)]) => a.checked_mul(*b).map(I).ok_or_else(overflow),
                ("+", [a, b]) => Ok(F(f(*a) + f(*b))),
                ("-", [a, b]) => Ok(F(f(*a) - f(*b))),
                ("*", [a, b]) => Ok(F(f(*a) * f(*b))),
                ("/", [a, b]) => {
                    if f(*b) == 0.0 {
                        Err("arithmetic error: division by zero".into())
                    } else {
                        Ok(F(f(*a) / f(*b)))
                    }
                }
                ("//", [I(a), I(b)]) => {
                    if *b == 0 {
                        Err("arithmetic error: division by zero".into())
                    } else {
                        let q = a.checked_div(*b).ok_or_else(overflow)?;
                        Ok(I(if a % b != 0 && ((*a < 0) != (*b < 0)) {
                            q - 1
                        } else {
                            q
                        }))
                    }
                }
                ("//", [a, b]) => {
                    if f(*b) == 0.0 {
                        Err("arithmetic error: division by zero".into())
                    } else {
                        Ok(F((f(*a) / f(*b)).floor()))
                    }
                }
                ("mod" | "rem", [I(a), I(b)]) => {
                    if *b == 0 {
                        Err("arithmetic error: division by zero".into())
                    } else {
                        let r = a % b;
                        Ok(I(if r != 0 && ((r < 0) != (*b < 0)) {
                            r + b
                        } else {
                            r
                        }))
                    }
                }
                ("mod" | "rem", [a, b]) => {
                    let (x, y) = (f(*a), f(*b));
                    if y == 0.0 {
                        Err("arithmetic error: division by zero".into())
                    } else {
                        let r = x % y;
                        Ok(F(if r != 0.0 && ((r < 0.0) != (y < 0.0)) {
                            r + y
                        } else {
                            r
                        }))
                    }
                }
                ("**" | "^", [I(a), I(b)]) => int_pow(*a, *b),
                ("**" | "^", [a, b]) => domain(f(*a).powf(f(*b))),
                ("exp", [a]) => Ok(F(f(*a).exp())),
                ("exp", [a, b]) => domain(f(*a).powf(f(*b))),
                ("log", [a]) => {
                    if f(*a) <= 0.0 {
                        Err("arithmetic error: math domain error in log".into())
                    } else {
                        Ok(F(f(*a).ln()))
                    }
                }
                ("log10", [a]) => {
                    if f(*a) <= 0.0 {
                        Err("arithmetic error: math domain error in log10".into())
                    } else {
                        Ok(F(f(*a).log10()))
                    }
                }
                ("sqrt", [a]) => {
                    if f(*a) < 0.0 {
                        Err("arithmetic error: math domain error in sqrt".into())
                    } else {
                        Ok(F(f(*a).sqrt()))
                    }
                }
                ("sin", [a]) => Ok(F(f(*a).sin())),
                ("cos", [a]) => Ok(F(f(*a).cos())),
                ("tan", [a]) => Ok(F(f(*a).tan())),
                ("atan", [a]) => Ok(F(f(*a).atan())),
                ("atan" | "atan2", [a, b]) => Ok(F(f(*a).atan2(f(*b)))),
                ("abs", [I(a)]) => a.checked_abs().map(I).ok_or_else(overflow),
                ("abs", [F(a)]) => Ok(F(a.abs())),
                ("min", [a, b]) => Ok(if compare(*b, *a) == std::cmp::Ordering::Less {
                    *b
                } else {
                    *a
                }),
                ("max", [a, b]) => Ok(if compare(*b, *a) == std::cmp::Ordering::Greater {
                    *b
                } else {
                    *a
                }),
                ("float", [a]) => Ok(F(f(*a))),
                ("integer", [a]) | ("truncate", [a]) | ("float_integer_part", [a]) => match a {
                    I(i) => Ok(I(*i)),
                    F(x) => Ok(I(x.trunc() as i64)),
                },
                ("floor", [a]) => Ok(I(f(*a).floor() as i64)),
                ("ceiling", [a]) => Ok(I(f(*a).ceil() as i64)),
                ("sign", [a]) => Ok(I(match compare(*a, I(0)) {
                    std::cmp::Ordering::Greater => 1,
                    std::cmp::Ordering::Less => -1,
                    std::cmp::Ordering::Equal => 0,
                })),
                _ => Err(format!(
                    "unsupported: arithmetic function '{name}'/{}",
                    args.len()
                )),
            }
        }
    }
}

/// ProbLog 2.3.0's standard order of (ground) terms, its `struct_cmp`: numbers < strings <
/// atoms and compound terms; compound terms by arity, then name, then arguments. Numbers of
/// equal value put the float first; numbers of different value compare as their printed text
/// (ProbLog's comparison falls through to the functor's text there: `10` sorts before `9`).
pub fn standard_order(a: &Term, b: &Term) -> std::cmp::Ordering {
    use std::cmp::Ordering;
    fn rank(t: &Term) -> u8 {
        match t {
            Term::Var(_) => 0,
            Term::Int(_) | Term::Float(_) => 1,
            Term::Str(_) => 2,
            Term::Atom(_) | Term::App(_) => 3,
        }
    }
    fn number_text(t: &Term) -> String {
        match t {
            Term::Int(i) => i.to_string(),
            Term::Float(x) => crate::term::python_float(*x),
            _ => String::new(),
        }
    }
    match rank(a).cmp(&rank(b)) {
        Ordering::Equal => {}
        o => return o,
    }
    match (a, b) {
        (Term::Var(x), Term::Var(y)) => x.cmp(y),
        (Term::Int(_) | Term::Float(_), _) => {
            let value = |t: &Term| match t {
                Term::Int(i) => *i as f64,
                Term::Float(x) => *x,
                _ => f64::NAN,
            };
            if value(a) == value(b) {
                match (a, b) {
                    (Term::Float(_), Term::Int(_)) => Ordering::Less,
                    (Term::Int(_), Term::Float(_)) => Ordering::Greater,
                    _ => Ordering::Equal,
                }
            } else {
                number_text(a).cmp(&number_text(b))
            }
        }
        (Term::Str(x), Term::Str(y)) => x.as_str().cmp(y.as_str()),
        _ => {
            let (na, aa) = a.functor().expect("callable");
            let (nb, ab) = b.functor().expect("callable");
            aa.cmp(&ab)
                .then_with(|| na.as_str().cmp(nb.as_str()))
                .then_with(|| {
                    a.args()
                        .iter()
                        .zip(b.args())
                        .map(|(x, y)| standard_order(x, y))
                        .find(|o| *o != Ordering::Equal)
                        .unwrap_or(Ordering::Equal)
                })
        }
    }
}
