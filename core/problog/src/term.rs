//! Terms, interned symbols and ProbLog 2.3.0 compatible term printing.

use rustc_hash::FxHashMap as HashMap;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::rc::Rc;
use std::sync::{OnceLock, RwLock};

/// An interned name (atom, functor or string text). Interning is process-wide.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Sym(u32);

struct Interner {
    ids: HashMap<&'static str, u32>,
    names: Vec<&'static str>,
}

fn interner() -> &'static RwLock<Interner> {
    static INTERNER: OnceLock<RwLock<Interner>> = OnceLock::new();
    INTERNER.get_or_init(|| {
        RwLock::new(Interner {
            ids: HashMap::default(),
            names: Vec::new(),
        })
    })
}

impl Sym {
    /// Interns `name` and returns its symbol.
    pub fn new(name: &str) -> Sym {
        if let Some(&id) = interner().read().expect("interner lock").ids.get(name) {
            return Sym(id);
        }
        let mut guard = interner().write().expect("interner lock");
        if let Some(&id) = guard.ids.get(name) {
            return Sym(id);
        }
        let id = guard.names.len() as u32;
        let leaked: &'static str = Box::leak(name.to_string().into_boxed_str());
        guard.names.push(leaked);
        guard.ids.insert(leaked, id);
        Sym(id)
    }

    /// The interned text.
    pub fn as_str(self) -> &'static str {
        interner().read().expect("interner lock").names[self.0 as usize]
    }
}

impl fmt::Display for Sym {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A compound term `name(args…)`.
#[derive(Debug)]
pub struct App {
    /// The functor's name.
    pub name: Sym,
    /// The arguments (at least one).
    pub args: Box<[Term]>,
    /// Whether the source wrote it in operator notation (`1+2` rather than `+(1,2)`); affects printing only.
    pub op: bool,
}

/// A Prolog term. `Var(i)` is a variable: an index into the grounder's bindings, or a canonical
/// variable number inside table keys and clause templates.
#[derive(Clone, Debug)]
pub enum Term {
    /// A variable.
    Var(u32),
    /// An atom (quoted atoms keep their quotes in the name, as ProbLog 2.3.0 does).
    Atom(Sym),
    /// An integer.
    Int(i64),
    /// A float (always stored rounded to 15 decimals, as ProbLog's `Constant` does).
    Float(f64),
    /// A double-quoted string (the name holds the quotes).
    Str(Sym),
    /// A compound term.
    App(Rc<App>),
}

impl Drop for App {
    // Iterative drop, so that dropping a long list cannot overflow the stack.
    fn drop(&mut self) {
        let mut stack: Vec<Rc<App>> = Vec::new();
        for arg in self.args.iter_mut() {
            if let Term::App(rc) = std::mem::replace(arg, Term::Int(0)) {
                stack.push(rc);
            }
        }
        while let Some(rc) = stack.pop() {
            if let Ok(mut app) = Rc::try_unwrap(rc) {
                for arg in app.args.iter_mut() {
                    if let Term::App(child) = std::mem::replace(arg, Term::Int(0)) {
                        stack.push(child);
                    }
                }
            }
        }
    }
}

impl PartialEq for Term {
    // Iterative, so that comparing deep terms cannot overflow the stack.
    fn eq(&self, other: &Term) -> bool {
        let mut work: Vec<(&Term, &Term)> = vec![(self, other)];
        while let Some((x, y)) = work.pop() {
            let same = match (x, y) {
                (Term::Var(a), Term::Var(b)) => a == b,
                (Term::Atom(a), Term::Atom(b)) => a == b,
                (Term::Int(a), Term::Int(b)) => a == b,
                (Term::Float(a), Term::Float(b)) => a.to_bits() == b.to_bits(),
                (Term::Str(a), Term::Str(b)) => a == b,
                (Term::App(a), Term::App(b)) => {
                    if Rc::ptr_eq(a, b) {
                        true
                    } else if a.name != b.name || a.args.len() != b.args.len() {
                        false
                    } else {
                        work.extend(a.args.iter().zip(b.args.iter()));
                        true
                    }
                }
                _ => false,
            };
            if !same {
                return false;
            }
        }
        true
    }
}

impl Eq for Term {}

impl Hash for Term {
    // Iterative pre-order walk, for the same reason as `eq`.
    fn hash<H: Hasher>(&self, state: &mut H) {
        let mut work: Vec<&Term> = vec![self];
        while let Some(t) = work.pop() {
            match t {
                Term::Var(v) => {
                    0u8.hash(state);
                    v.hash(state)
                }
                Term::Atom(s) => {
                    1u8.hash(state);
                    s.hash(state)
                }
                Term::Int(i) => {
                    2u8.hash(state);
                    i.hash(state)
                }
                Term::Float(x) => {
                    3u8.hash(state);
                    x.to_bits().hash(state)
                }
                Term::Str(s) => {
                    4u8.hash(state);
                    s.hash(state)
                }
                Term::App(a) => {
                    5u8.hash(state);
                    a.name.hash(state);
                    a.args.len().hash(state);
                    work.extend(a.args.iter().rev());
                }
            }
        }
    }
}

impl Term {
    /// An atom with the given name.
    pub fn atom(name: &str) -> Term {
        Term::Atom(Sym::new(name))
    }

    /// A compound term in functional notation (or an atom when `args` is empty).
    pub fn app(name: Sym, args: Vec<Term>) -> Term {
        if args.is_empty() {
            Term::Atom(name)
        } else {
            Term::App(Rc::new(App {
                name,
                args: args.into_boxed_slice(),
                op: false,
            }))
        }
    }

    /// A compound term written in operator notation.
    pub fn op(name: Sym, args: Vec<Term>) -> Term {
        Term::App(Rc::new(App {
            name,
            args: args.into_boxed_slice(),
            op: true,
        }))
    }

    /// A float constant, rounded to 15 decimals like ProbLog's `Constant`.
    pub fn float(x: f64) -> Term {
        Term::Float(round15(x))
    }

    /// The list `[items… | tail]`.
    pub fn list(items: Vec<Term>, tail: Term) -> Term {
        let dot = Sym::new(".");
        let mut t = tail;
        for item in items.into_iter().rev() {
            t = Term::app(dot, vec![item, t]);
        }
        t
    }

    /// Name and arity, for atoms and compounds.
    pub fn functor(&self) -> Option<(Sym, usize)> {
        match self {
            Term::Atom(s) => Some((*s, 0)),
            Term::App(a) => Some((a.name, a.args.len())),
            _ => None,
        }
    }

    /// The arguments of a compound (empty for anything else).
    pub fn args(&self) -> &[Term] {
        match self {
            Term::App(a) => &a.args,
            _ => &[],
        }
    }

    /// True when the term contains no variable.
    pub fn is_ground(&self) -> bool {
        let mut stack = vec![self];
        while let Some(t) = stack.pop() {
            match t {
                Term::Var(_) => return false,
                Term::App(a) => stack.extend(a.args.iter()),
                _ => {}
            }
        }
        true
    }

    /// Whether this is the atom `name`.
    pub fn is_atom(&self, name: &str) -> bool {
        matches!(self, Term::Atom(s) if s.as_str() == name)
    }
}

/// Rounds like Python's `round(x, 15)` (ProbLog applies it to every float constant).
pub fn round15(x: f64) -> f64 {
    if !x.is_finite() || x.abs() >= 1e15 {
        return x;
    }
    format!("{x:.15}").parse().unwrap_or(x)
}

/// Python's `repr(float)`: shortest round-trip digits, fixed notation for exponents in [-4, 16).
pub fn python_float(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let sci = format!("{x:e}");
    let (mant, exp) = sci.split_once('e').expect("exponent format");
    let exp: i32 = exp.parse().expect("exponent");
    let (sign, mant) = match mant.strip_prefix('-') {
        Some(m) => ("-", m),
        None => ("", mant),
    };
    let digits: String = mant.chars().filter(|c| *c != '.').collect();
    if x == 0.0 {
        return format!("{sign}0.0");
    }
    if (-4..16).contains(&exp) {
        let n = digits.len() as i32;
        if exp < 0 {
            format!("{sign}0.{}{}", "0".repeat((-exp - 1) as usize), digits)
        } else if exp + 1 >= n {
            format!("{sign}{}{}.0", digits, "0".repeat((exp + 1 - n) as usize))
        } else {
            let (a, b) = digits.split_at((exp + 1) as usize);
            format!("{sign}{a}.{b}")
        }
    } else {
        let m = if digits.len() == 1 {
            digits.clone()
        } else {
            format!("{}.{}", &digits[..1], &digits[1..])
        };
        let esign = if exp < 0 { '-' } else { '+' };
        format!("{sign}{m}e{esign}{:02}", exp.abs())
    }
}

/// Operator table shared by the parser and the printer: (priority, type) for prefix and infix use.
pub mod ops {
    /// Infix operator `name`: priority and type (`xfx`, `xfy`, `yfx`).
    pub fn infix(name: &str) -> Option<(u32, &'static str)> {
        Some(match name {
            ":-" | "<-" | "-->" => (1200, "xfx"),
            ";" => (1100, "xfy"),
            "->" => (1050, "xfy"),
            "," => (1000, "xfy"),
            "::" => (1000, "xfx"),
            "=" | "\\=" | "==" | "\\==" | "@<" | "@>" | "@=<" | "@>=" | "=.." | "is" | "=:="
            | "=\\=" | "<" | ">" | "=<" | ">=" => (700, "xfx"),
            ":" => (600, "xfy"),
            "+" | "-" | "/\\" | "\\/" | "xor" => (500, "yfx"),
            "*" | "/" | "//" | "rem" | "mod" | "<<" | ">>" | "div" => (400, "yfx"),
            "**" => (200, "xfx"),
            "^" => (200, "xfy"),
            _ => return None,
        })
    }

    /// Prefix operator `name`: priority and type (`fy`, `fx`).
    pub fn prefix(name: &str) -> Option<(u32, &'static str)> {
        Some(match name {
            ":-" | "?-" => (1200, "fx"),
            "\\+" => (900, "fy"),
            "-" | "+" | "\\" => (200, "fy"),
            _ => return None,
        })
    }
}

/// Prints terms as ProbLog 2.3.0's `str(term)` does (lists `[a, b | c]`, no spaces after argument
/// commas, operators without spaces, parentheses by priority).
pub struct Show<'a>(pub &'a Term);

impl fmt::Display for Show<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut out = String::new();
        write_term(&mut out, self.0);
        f.write_str(&out)
    }
}

fn op_priority(t: &Term) -> Option<(u32, &'static str)> {
    match t {
        Term::App(a) if a.op => {
            let name = a.name.as_str();
            match a.args.len() {
                1 => ops::prefix(name),
                2 => ops::infix(name),
                _ => None,
            }
        }
        Term::App(a) if a.args.len() == 2 && (a.name.as_str() == "," || a.name.as_str() == ";") => {
            ops::infix(a.name.as_str())
        }
        _ => None,
    }
}

fn is_conj(t: &Term, name: &str) -> bool {
    matches!(t, Term::App(a) if a.args.len() == 2 && a.name.as_str() == name)
}

fn word_op(op: &str) -> bool {
    op.as_bytes()
        .first()
        .is_some_and(|c| c.is_ascii_lowercase())
}

/// Appends an operator's name, with spaces around it when it is a word (`is`, `mod`, `xor`).
fn write_op(out: &mut String, name: &str) {
    if word_op(name) {
        out.push(' ');
        out.push_str(name);
        out.push(' ');
    } else {
        out.push_str(name);
    }
}

/// Appends the ProbLog rendering of `t` to `out`.
pub fn write_term(out: &mut String, t: &Term) {
    match t {
        Term::Var(v) => {
            out.push_str("_G");
            out.push_str(&v.to_string());
        }
        Term::Atom(s) | Term::Str(s) => out.push_str(s.as_str()),
        Term::Int(i) => out.push_str(&i.to_string()),
        Term::Float(x) => out.push_str(&python_float(*x)),
        Term::App(a) => {
            let name = a.name.as_str();
            let n = a.args.len();
            if name == "." && n == 2 {
                out.push('[');
                write_term(out, &a.args[0]);
                let mut tail = &a.args[1];
                while let Term::App(b) = tail {
                    if b.name.as_str() == "." && b.args.len() == 2 {
                        out.push_str(", ");
                        write_term(out, &b.args[0]);
                        tail = &b.args[1];
                    } else {
                        break;
                    }
                }
                if !tail.is_atom("[]") {
                    out.push_str(" | ");
                    write_term(out, tail);
                }
                out.push(']');
            } else if name == "," && n == 2 {
                out.push('(');
                let mut cur = t;
                loop {
                    let (l, r) = (&cur.args()[0], &cur.args()[1]);
                    write_paren_or(out, l);
                    out.push_str(", ");
                    if is_conj(r, ",") {
                        cur = r;
                    } else {
                        write_paren_or(out, r);
                        break;
                    }
                }
                out.push(')');
            } else if name == ";" && n == 2 {
                let mut cur = t;
                loop {
                    write_term(out, &cur.args()[0]);
                    out.push_str("; ");
                    let r = &cur.args()[1];
                    if is_conj(r, ";") {
                        cur = r;
                    } else {
                        write_term(out, r);
                        break;
                    }
                }
            } else if a.op && n == 1 && ops::prefix(name).is_some() && name != "\\+" {
                write_op(out, name);
                write_term(out, &a.args[0]);
            } else if let (true, 2, Some((prio, kind))) = (a.op, n, ops::infix(name)) {
                let (l, r) = (&a.args[0], &a.args[1]);
                let lp = op_priority(l).map(|p| p.0);
                let left_bare = lp.is_none_or(|p| p < prio || (p == prio && kind == "yfx"));
                let rp = op_priority(r).map(|p| p.0);
                let right_bare = rp.is_none_or(|p| p < prio || (p == prio && kind == "xfy"));
                write_maybe_paren(out, l, left_bare);
                write_op(out, name);
                write_maybe_paren(out, r, right_bare);
            } else {
                out.push_str(name);
                out.push('(');
                for (i, arg) in a.args.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    write_term(out, arg);
                }
                out.push(')');
            }
        }
    }
}

fn write_paren_or(out: &mut String, t: &Term) {
    if is_conj(t, ";") {
        out.push('(');
        write_term(out, t);
        out.push(')');
    } else {
        write_term(out, t);
    }
}

fn write_maybe_paren(out: &mut String, t: &Term, bare: bool) {
    // A conjunction prints its own parentheses; ProbLog prints a disjunction operand bare.
    if bare || is_conj(t, ",") || is_conj(t, ";") {
        write_term(out, t);
    } else {
        out.push('(');
        write_term(out, t);
        out.push(')');
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn python_float_repr() {
        assert_eq!(python_float(1.0), "1.0");
        assert_eq!(python_float(1e100), "1e+100");
        assert_eq!(python_float(1.5e-7), "1.5e-07");
        assert_eq!(python_float(1e-5), "1e-05");
        assert_eq!(python_float(0.0001), "0.0001");
        assert_eq!(python_float(1e16), "1e+16");
        assert_eq!(python_float(1e15), "1000000000000000.0");
        assert_eq!(python_float(-2.5), "-2.5");
        assert_eq!(python_float(123.456), "123.456");
        assert_eq!(python_float(-0.0), "-0.0");
        assert_eq!(
            python_float(1.2345678901234568e17),
            "1.2345678901234568e+17"
        );
    }

    #[test]
    fn rounding_matches_problog_constants() {
        assert_eq!(round15(0.1 + 0.2), 0.3);
        assert_eq!(round15(2.5), 2.5);
    }
}
