//! The clause database: parsed clauses turned into rules, probabilistic clauses, annotated
//! disjunctions, queries and evidence, with first-argument indexing.

use rustc_hash::FxHashMap as HashMap;
use std::path::{Path, PathBuf};

use crate::builtins::Builtin;
use crate::library::Library;
use crate::parser::{parse_program, Loc, ParsedClause};
use crate::term::{Sym, Term};
use crate::Error;

/// A body goal, compiled from the clause body term. Terms use clause-local variables.
#[derive(Clone, Debug)]
pub enum Goal {
    /// `true`.
    True,
    /// `fail` / `false`.
    Fail,
    /// `A, B, …`.
    Conj(Vec<Goal>),
    /// `A ; B ; …`.
    Disj(Vec<Goal>),
    /// `\+ G` or `not(G)`.
    Not(Box<Goal>),
    /// A call to a user predicate.
    Call {
        /// The goal term.
        term: Term,
        /// Index of the predicate in [`Program::preds`].
        pred: usize,
        /// Where the clause containing the call starts.
        loc: Loc,
    },
    /// A call to a built-in predicate.
    Builtin {
        /// Which.
        builtin: Builtin,
        /// The goal's arguments.
        args: Vec<Term>,
        /// Where the clause containing the call starts.
        loc: Loc,
    },
}

/// One head of a clause: `prob::head` (or just `head` for a deterministic clause).
#[derive(Clone, Debug)]
pub struct Head {
    /// The probability expression, if annotated.
    pub prob: Option<Term>,
    /// The head atom.
    pub atom: Term,
}

/// A clause: one head (rule, fact, probabilistic clause) or several (annotated disjunction).
#[derive(Clone, Debug)]
pub struct Clause {
    /// The heads; more than one only for annotated disjunctions.
    pub heads: Vec<Head>,
    /// The body.
    pub body: Goal,
    /// The body as ProbLog stores it, for `clause/2`; `None` for a fact (written without a body).
    pub body_term: Option<Term>,
    /// Number of clause-local variables.
    pub nvars: u32,
    /// Where the clause starts in the source.
    pub loc: Loc,
}

impl Goal {
    /// Whether the goal itself succeeds or fails depending on how instantiated its arguments are
    /// (not just on their values): `\+`, `\=`, `==`, `\==` and the type tests.
    pub fn is_instantiation_test(&self) -> bool {
        use Builtin::*;
        match self {
            Goal::Not(_) => true,
            Goal::Builtin { builtin, .. } => matches!(
                builtin,
                NotUnify
                    | Same
                    | NotSame
                    | Var
                    | Nonvar
                    | Atom
                    | Atomic
                    | Number
                    | Integer
                    | Float
                    | Compound
                    | Callable
                    | Ground
                    | IsList
            ),
            _ => false,
        }
    }
}

impl Clause {
    /// Whether this clause introduces a random choice.
    pub fn is_probabilistic(&self) -> bool {
        self.heads[0].prob.is_some()
    }
}

/// First-argument index key.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum IndexKey {
    /// An atom, string or functor name with arity.
    Name(Sym, usize),
    /// An integer.
    Int(i64),
    /// A float, by bits.
    Float(u64),
    /// A string.
    Str(Sym),
}

impl IndexKey {
    /// The key of a (dereferenced) first argument, or `None` for a variable.
    pub fn of(t: &Term) -> Option<IndexKey> {
        Some(match t {
            Term::Var(_) => return None,
            Term::Atom(s) => IndexKey::Name(*s, 0),
            Term::Int(i) => IndexKey::Int(*i),
            Term::Float(x) => IndexKey::Float(x.to_bits()),
            Term::Str(s) => IndexKey::Str(*s),
            Term::App(a) => IndexKey::Name(a.name, a.args.len()),
        })
    }
}

/// A user predicate and the clause heads defining it.
#[derive(Clone, Debug, Default)]
pub struct Pred {
    /// Name.
    pub name: Option<Sym>,
    /// Arity.
    pub arity: usize,
    /// All (clause, head index) pairs, in source order.
    pub heads: Vec<(u32, u32)>,
    /// Heads by first-argument key.
    pub index: HashMap<IndexKey, Vec<(u32, u32)>>,
    /// Heads whose first argument is a variable.
    pub var_heads: Vec<(u32, u32)>,
    /// Whether any clause defines the predicate (false when only called).
    pub defined: bool,
    /// Whether its answers are kept per call, as ProbLog keeps them, instead of shared by term:
    /// true when it reaches, or is reached from, a predicate with `==`, `\==`, `\=`, a type
    /// test or a negation, where answers can depend on how instantiated a call is.
    pub instantiation_sensitive: bool,
}

/// A query or evidence directive.
#[derive(Clone, Debug)]
pub struct Directive {
    /// The atom (clause-local variables allowed for queries).
    pub atom: Term,
    /// Where.
    pub loc: Loc,
}

/// A parsed, checked ProbLog program.
#[derive(Clone, Debug, Default)]
pub struct Program {
    /// All clauses.
    pub clauses: Vec<Clause>,
    /// User predicates.
    pub preds: Vec<Pred>,
    /// Predicate index by name and arity.
    pub pred_ids: HashMap<(Sym, usize), usize>,
    /// `query(…)` directives in source order.
    pub queries: Vec<Directive>,
    /// `evidence(…)` directives with their value, in source order.
    pub evidence: Vec<(Directive, bool)>,
    /// `:- unknown(fail).`: calls to predicates without clauses fail instead of being errors.
    pub unknown_fails: bool,
    /// `:- use_module(library(cut))` was read: `cut/1,2` are the library's soft cut, also when
    /// reached through a meta-call.
    pub cut_loaded: bool,
}

/// The predicate that holds the rules `query(Q) :- Body` (a name no program can write).
pub const QUERY_RULE: &str = "'$query'";

mod consult;
mod csv_db;
mod cut;
pub(crate) use cut::cut_helper_call;

struct Builder {
    prog: Program,
    /// Libraries loaded so far.
    loaded: Vec<Library>,
    /// Predicates of loaded libraries that are refused when called, with the reason.
    refused: HashMap<(Sym, usize), String>,
    /// The file whose clauses are being read (consulted files resolve against its directory).
    file: Option<PathBuf>,
    /// Files read so far (canonical paths), so that each is read once.
    loaded_files: Vec<PathBuf>,
    /// The `cut/1,2` targets called so far ([`cut`]).
    cuts: Vec<cut::CutTarget>,
    /// The main program's directory (`csv_load/2` resolves against it, as ProbLog does).
    root_dir: PathBuf,
    /// `:- use_module(library(db))` was read.
    db_loaded: bool,
    /// The clauses of `'$db_match'/2` were added ([`csv_db`]).
    db_match_defined: bool,
    /// The `'$db_alias'(plain, 'quoted')` facts added so far.
    db_aliases: rustc_hash::FxHashSet<(Term, Term)>,
}

fn err(loc: Loc, msg: impl Into<String>) -> Error {
    Error::Clause {
        loc,
        msg: msg.into(),
    }
}

fn is_callable(t: &Term) -> bool {
    matches!(t, Term::Atom(_) | Term::App(_))
}

impl Builder {
    fn pred_id(&mut self, name: Sym, arity: usize) -> usize {
        if let Some(&id) = self.prog.pred_ids.get(&(name, arity)) {
            return id;
        }
        let id = self.prog.preds.len();
        self.prog.preds.push(Pred {
            name: Some(name),
            arity,
            ..Pred::default()
        });
        self.prog.pred_ids.insert((name, arity), id);
        id
    }

    fn add(&mut self, pc: ParsedClause) -> Result<(), Error> {
        let loc = pc.loc;
        let t = &pc.term;
        if let Some((name, 1)) = t.functor() {
            if name.as_str() == ":-" {
                return self.directive(&t.args()[0], loc);
            }
            if name.as_str() == "query" {
                self.prog.queries.push(Directive {
                    atom: check_atom(&t.args()[0], loc, "query")?,
                    loc,
                });
                return Ok(());
            }
            if name.as_str() == "evidence" {
                self.evidence(&t.args()[0], true, loc)?;
                return Ok(());
            }
        }
        if let Some((name, 2)) = t.functor() {
            if name.as_str() == "evidence" {
                let value = match &t.args()[1] {
                    v if v.is_atom("true") => true,
                    v if v.is_atom("false") => false,
                    _ => return Err(err(loc, "evidence value must be true or false")),
                };
                return self.evidence(&t.args()[0], value, loc);
            }
        }
        let (head, body) = match t.functor() {
            // ProbLog reads `Head <- Body` as `Head :- Body`.
            Some((n, 2)) if matches!(n.as_str(), ":-" | "<-") => (&t.args()[0], Some(&t.args()[1])),
            _ => (t, None),
        };
        // `query(Q) :- Body`: each answer of the body makes `Q` a query ([`QUERY_RULE`]).
        let renamed;
        let head = match head.functor() {
            Some((n, 1)) if n.as_str() == "query" => {
                renamed = Term::app(Sym::new(QUERY_RULE), head.args().to_vec());
                &renamed
            }
            _ => head,
        };
        let heads = self.heads(head, loc)?;
        let body_term = body.map(stored_body);
        let body = match body {
            Some(b) => self.goal(b, loc)?,
            None => Goal::True,
        };
        let cid = self.prog.clauses.len() as u32;
        for (hi, h) in heads.iter().enumerate() {
            let (name, arity) = h.atom.functor().expect("checked callable");
            if crate::builtins::lookup(name.as_str(), arity).is_some()
                || matches!(name.as_str(), "," | ";" | "\\+" | "not" | ":-")
            {
                return Err(err(
                    loc,
                    format!("cannot redefine built-in predicate {name}/{arity}"),
                ));
            }
            let pid = self.pred_id(name, arity);
            let pred = &mut self.prog.preds[pid];
            pred.defined = true;
            let entry = (cid, hi as u32);
            pred.heads.push(entry);
            match h.atom.args().first().and_then(IndexKey::of) {
                Some(k) => pred.index.entry(k).or_default().push(entry),
                None => {
                    if arity == 0 {
                        pred.index
                            .entry(IndexKey::Name(name, 0))
                            .or_default()
                            .push(entry);
                    } else {
                        pred.var_heads.push(entry)
                    }
                }
            }
        }
        self.prog.clauses.push(Clause {
            heads,
            body,
            body_term,
            nvars: pc.nvars,
            loc,
        });
        Ok(())
    }

    fn evidence(&mut self, atom: &Term, value: bool, loc: Loc) -> Result<(), Error> {
        let atom = check_atom(atom, loc, "evidence")?;
        if !atom.is_ground() {
            return Err(err(loc, "unsupported: non-ground evidence"));
        }
        self.prog.evidence.push((Directive { atom, loc }, value));
        Ok(())
    }

    fn directive(&mut self, d: &Term, loc: Loc) -> Result<(), Error> {
        if let Some(files) = consult::consulted_files(d) {
            return self.consult(&files, loc);
        }
        if let Some(r) = self.db_directive(d, loc) {
            return r;
        }
        if let Some((n, 1)) = d.functor() {
            if n.as_str() == "unknown" {
                return match &d.args()[0] {
                    v if v.is_atom("fail") => {
                        self.prog.unknown_fails = true;
                        Ok(())
                    }
                    v if v.is_atom("error") => {
                        self.prog.unknown_fails = false;
                        Ok(())
                    }
                    v => Err(err(
                        loc,
                        format!(
                            "unknown/1 takes fail or error, not {}",
                            crate::term::Show(v)
                        ),
                    )),
                };
            }
            if n.as_str() == "use_module" {
                let arg = &d.args()[0];
                if let Some((l, 1)) = arg.functor() {
                    let lib = match &arg.args()[0] {
                        Term::Atom(name) if l.as_str() == "library" => {
                            Library::named(name.as_str())
                        }
                        _ => None,
                    };
                    if let Some(lib) = lib {
                        return self.load(lib);
                    }
                    if l.as_str() == "library" && arg.args()[0].is_atom("cut") {
                        self.prog.cut_loaded = true;
                        return Ok(());
                    }
                    if l.as_str() == "library" && arg.args()[0].is_atom("db") {
                        self.db_loaded = true;
                        return Ok(());
                    }
                }
                let shown = crate::term::Show(arg).to_string();
                let what = if shown.trim_matches('\'').ends_with(".py") {
                    format!("Python externs (use_module of {shown})")
                } else {
                    format!("module {shown}")
                };
                return Err(err(loc, format!("unsupported: {what}")));
            }
        }
        Err(err(
            loc,
            format!("unsupported: directive :- {}", crate::term::Show(d)),
        ))
    }

    /// Loads a library's clauses (once).
    fn load(&mut self, lib: Library) -> Result<(), Error> {
        if self.loaded.contains(&lib) {
            return Ok(());
        }
        self.loaded.push(lib);
        for &used in lib.uses() {
            self.load(used)?;
        }
        for &(name, arity, why) in lib.refused() {
            self.refused.insert(
                (Sym::new(name), arity),
                format!("{}) {why}", format!("{lib:?}").to_lowercase()),
            );
        }
        for pc in parse_program(lib.source()).expect("library parses") {
            self.add(pc)?;
        }
        Ok(())
    }

    fn heads(&mut self, head: &Term, loc: Loc) -> Result<Vec<Head>, Error> {
        let mut parts = Vec::new();
        let mut cur = head;
        while let Some((n, 2)) = cur.functor() {
            if n.as_str() != ";" {
                break;
            }
            parts.push(&cur.args()[0]);
            cur = &cur.args()[1];
        }
        parts.push(cur);
        let mut heads = Vec::new();
        for p in parts {
            let h = match p.functor() {
                Some((n, 2)) if n.as_str() == "::" => Head {
                    prob: Some(p.args()[0].clone()),
                    atom: p.args()[1].clone(),
                },
                _ => Head {
                    prob: None,
                    atom: p.clone(),
                },
            };
            if !is_callable(&h.atom) {
                return Err(err(
                    loc,
                    format!("clause head is not an atom: {}", crate::term::Show(&h.atom)),
                ));
            }
            if let Some(Term::Atom(s)) = h.prob.as_ref() {
                return Err(err(loc, format!("unsupported: probability annotation {s}")));
            }
            heads.push(h);
        }
        if heads.len() > 1 && heads.iter().any(|h| h.prob.is_none()) {
            return Err(err(
                loc,
                "every head of an annotated disjunction needs a probability",
            ));
        }
        Ok(heads)
    }

    fn goal(&mut self, t: &Term, loc: Loc) -> Result<Goal, Error> {
        self.register_cut_terms(t, loc);
        compile_goal(t, loc, &mut |t, name, arity| {
            if let Some(g) = self.cut_goal(t, loc)? {
                return Ok(g);
            }
            if let Some(why) = self.refused.get(&(name, arity)) {
                return Err(err(
                    loc,
                    format!("unsupported: {name}/{arity} (in ProbLog's library({why})"),
                ));
            }
            Ok(Goal::Call {
                term: t.clone(),
                pred: self.pred_id(name, arity),
                loc,
            })
        })
    }
}

/// Compiles a clause body term into a goal. `call_of` gives the goal of a call to a user
/// predicate (the program builder registers the predicate; a meta-call made while grounding looks
/// it up). A variable goal `G` is `call(G)`.
pub(crate) fn compile_goal(
    t: &Term,
    loc: Loc,
    call_of: &mut dyn FnMut(&Term, Sym, usize) -> Result<Goal, Error>,
) -> Result<Goal, Error> {
    // Flatten conjunctions and disjunctions iteratively (long bodies are common).
    let flatten = |t: &Term, op: &str| -> Vec<Term> {
        let mut out = Vec::new();
        let mut cur = t.clone();
        loop {
            match cur.functor() {
                Some((n, 2)) if n.as_str() == op => {
                    out.push(cur.args()[0].clone());
                    let next = cur.args()[1].clone();
                    cur = next;
                }
                _ => {
                    out.push(cur);
                    return out;
                }
            }
        }
    };
    match t {
        Term::Var(_) => Ok(Goal::Builtin {
            builtin: Builtin::Call(0),
            args: vec![t.clone()],
            loc,
        }),
        Term::Int(_) | Term::Float(_) | Term::Str(_) => Err(err(
            loc,
            format!("goal is not callable: {}", crate::term::Show(t)),
        )),
        Term::Atom(_) | Term::App(_) => {
            let (name, arity) = t.functor().expect("callable");
            match (name.as_str(), arity) {
                ("true", 0) => Ok(Goal::True),
                ("fail", 0) | ("false", 0) => Ok(Goal::Fail),
                (",", 2) => Ok(Goal::Conj(
                    flatten(t, ",")
                        .iter()
                        .map(|g| compile_goal(g, loc, call_of))
                        .collect::<Result<_, _>>()?,
                )),
                (";", 2) => {
                    let alts = flatten(t, ";");
                    if alts
                        .iter()
                        .any(|a| matches!(a.functor(), Some((n, 2)) if n.as_str() == "->"))
                    {
                        return Err(err(loc, "unsupported: if-then-else (->)"));
                    }
                    Ok(Goal::Disj(
                        alts.iter()
                            .map(|g| compile_goal(g, loc, call_of))
                            .collect::<Result<_, _>>()?,
                    ))
                }
                ("\\+", 1) | ("not", 1) => Ok(Goal::Not(Box::new(compile_goal(
                    &t.args()[0],
                    loc,
                    call_of,
                )?))),
                ("->", 2) | ("*->", 2) => Err(err(loc, "unsupported: if-then-else (->)")),
                ("!", 0) => Err(err(loc, "unsupported: cut (!)")),
                ("::", 2) => Err(err(loc, "probabilistic annotation inside a clause body")),
                _ => {
                    if let Some(b) = crate::builtins::lookup(name.as_str(), arity) {
                        return Ok(Goal::Builtin {
                            builtin: b,
                            args: t.args().to_vec(),
                            loc,
                        });
                    }
                    if crate::builtins::is_unsupported(name.as_str(), arity) {
                        return Err(err(loc, format!("unsupported: built-in {name}/{arity}")));
                    }
                    call_of(t, name, arity)
                }
            }
        }
    }
}

/// A clause body as ProbLog 2.3.0 stores it (what `clause/2` gives back): `not(G)` is `\+(G)`.
fn stored_body(t: &Term) -> Term {
    stacker::maybe_grow(32 * 1024, 1024 * 1024, || stored_body_rec(t))
}

fn stored_body_rec(t: &Term) -> Term {
    match t.functor() {
        Some((n, 1)) if matches!(n.as_str(), "not" | "\\+") => {
            Term::app(Sym::new("\\+"), vec![stored_body(&t.args()[0])])
        }
        Some((n, 2)) if matches!(n.as_str(), "," | ";") => Term::app(
            n,
            vec![stored_body(&t.args()[0]), stored_body(&t.args()[1])],
        ),
        _ => t.clone(),
    }
}

fn check_atom(t: &Term, loc: Loc, what: &str) -> Result<Term, Error> {
    if is_callable(t) {
        Ok(t.clone())
    } else {
        Err(err(
            loc,
            format!("{what} argument is not an atom: {}", crate::term::Show(t)),
        ))
    }
}

impl Program {
    /// Parses and checks a program given as text (files it consults are found relative to the
    /// working directory).
    pub fn from_source(src: &str) -> Result<Program, Error> {
        Program::build(src, None)
    }

    /// Reads, parses and checks the program in `file` (files it consults are found relative to
    /// its directory).
    pub fn from_file(file: &Path) -> Result<Program, Error> {
        let src = std::fs::read_to_string(file).map_err(|e| Error::InFile {
            file: file.display().to_string(),
            error: Box::new(Error::Grounding(format!("cannot read the program: {e}"))),
        })?;
        Program::build(&src, Some(file))
    }

    fn build(src: &str, file: Option<&Path>) -> Result<Program, Error> {
        let clauses = parse_program(src)?;
        let mut b = Builder {
            prog: Program::default(),
            loaded: Vec::new(),
            refused: HashMap::default(),
            file: file.map(Path::to_path_buf),
            loaded_files: file
                .map(|f| std::fs::canonicalize(f).unwrap_or_else(|_| f.to_path_buf()))
                .into_iter()
                .collect(),
            cuts: Vec::new(),
            root_dir: file
                .and_then(Path::parent)
                .map_or_else(|| PathBuf::from("."), Path::to_path_buf),
            db_loaded: false,
            db_match_defined: false,
            db_aliases: Default::default(),
        };
        for pc in clauses {
            b.add(pc)?;
        }
        b.finish_cuts()?;
        b.prog.mark_instantiation_sensitive();
        Ok(b.prog)
    }

    /// Marks the predicates whose answers are kept per call: those with a meta-logical goal (see
    /// [`Goal::is_instantiation_test`]) in a body, their callers, and everything these call.
    fn mark_instantiation_sensitive(&mut self) {
        let mut calls: Vec<Vec<usize>> = vec![Vec::new(); self.preds.len()];
        let mut direct = vec![false; self.preds.len()];
        // A meta-call (call/N, forall/2, findall/3) reaches predicates only known while
        // grounding: then every predicate keeps its answers per call.
        let mut meta = false;
        for (pid, pred) in self.preds.iter().enumerate() {
            for &(cid, _) in &pred.heads {
                let mut stack = vec![&self.clauses[cid as usize].body];
                while let Some(g) = stack.pop() {
                    direct[pid] |= g.is_instantiation_test();
                    match g {
                        Goal::Builtin { builtin, .. } if builtin.is_meta() => meta = true,
                        Goal::Conj(gs) | Goal::Disj(gs) => stack.extend(gs.iter()),
                        Goal::Not(g) => stack.push(g),
                        Goal::Call { pred, .. } => calls[pid].push(*pred),
                        _ => {}
                    }
                }
            }
        }
        // Callers of sensitive predicates are sensitive, and so are the predicates they call
        // (a sensitive caller can tell apart answers that shared atoms would merge).
        let mut sensitive = if meta {
            vec![true; self.preds.len()]
        } else {
            direct
        };
        let mut changed = true;
        while changed {
            changed = false;
            for pid in 0..self.preds.len() {
                if !sensitive[pid] && calls[pid].iter().any(|&q| sensitive[q]) {
                    sensitive[pid] = true;
                    changed = true;
                }
            }
        }
        let mut stack: Vec<usize> = (0..self.preds.len()).filter(|&p| sensitive[p]).collect();
        while let Some(p) = stack.pop() {
            for &q in &calls[p] {
                if !sensitive[q] {
                    sensitive[q] = true;
                    stack.push(q);
                }
            }
        }
        for (pred, s) in self.preds.iter_mut().zip(sensitive) {
            pred.instantiation_sensitive = s;
        }
    }

    /// The predicate index for a callable term, if any clause or call mentions it.
    pub fn pred_of(&self, t: &Term) -> Option<usize> {
        let (n, a) = t.functor()?;
        self.pred_ids.get(&(n, a)).copied()
    }
}
