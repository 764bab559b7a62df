//! `library(db)` over CSV: `:- csv_load(File, Name).` defines `Name/N` from a CSV file with a
//! header row (N columns), as ProbLog 2.3.0 does it through SQLite: each column's type is taken
//! from the first data row (integer, else float, else text); text values become quoted atoms
//! (`'alice'`, printed with the quotes) and are trimmed; a float column turns `2` into `2.0`.
//! A call matches a row the way ProbLog's SQL query and its unification of the results do: an
//! unbound argument takes the row's value, an integer or float argument must equal the value with
//! the same type, and an atom matches a text value whether quoted or not (`bob` and `'bob'`
//! both match `bob`). The file is found relative to the main program's directory. SQLite
//! databases (`sqlite_load/1`) are refused as unsupported, and so are values this engine could
//! not read exactly as Python's `int`/`float` and SQLite do (underscores, inf/nan, quotes in text).

use std::path::Path;

use super::{err, Builder};
use crate::parser::{parse_program, Loc, ParsedClause};
use crate::term::{Show, Sym, Term};
use crate::Error;

/// The clauses every CSV table's wrapper calls: an unbound argument takes the value, a bound one
/// must be identical, or be the unquoted atom of a text value (`'$db_alias'`).
const MATCH_CLAUSES: &str = "
'$db_match'(X, V) :- var(X), X = V.
'$db_match'(X, V) :- nonvar(X), X == V.
'$db_match'(X, V) :- nonvar(X), '$db_alias'(X, V).
";

/// The fields of one CSV line, as Python's `csv.reader` (excel dialect) splits them.
fn csv_fields(line: &str) -> Result<Vec<String>, String> {
    let mut fields = Vec::new();
    let mut cur = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    let mut at_start = true;
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted => {
                if chars.peek() == Some(&'"') {
                    chars.next();
                    cur.push('"');
                } else {
                    quoted = false;
                }
            }
            '"' if at_start => quoted = true,
            ',' if !quoted => {
                fields.push(std::mem::take(&mut cur));
                at_start = true;
                continue;
            }
            c => cur.push(c),
        }
        at_start = false;
    }
    if quoted {
        return Err("a quoted field is not closed (unsupported: fields spanning lines)".into());
    }
    fields.push(cur);
    Ok(fields)
}

/// A column's type, from the first data row.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Column {
    Integer,
    Real,
    Text,
}

/// Python's `int(s)` for the plain decimal forms, `None` if it is not one.
fn python_int(s: &str) -> Option<i64> {
    let t = s.trim();
    let digits = t.strip_prefix(['+', '-']).unwrap_or(t);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    t.parse().ok()
}

/// Python's `float(s)` for the finite decimal forms, `None` if it is not one.
fn python_float(s: &str) -> Option<f64> {
    let t = s.trim();
    let body = t.strip_prefix(['+', '-']).unwrap_or(t);
    let plain = body
        .bytes()
        .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-'));
    if !plain || !body.bytes().any(|b| b.is_ascii_digit()) {
        return None;
    }
    t.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// Whether Python could read `s` as a number in a form this engine does not (`1_000`, `inf`…).
fn exotic_number(s: &str) -> bool {
    let t = s.trim().to_ascii_lowercase();
    let body = t.strip_prefix(['+', '-']).unwrap_or(&t);
    t.contains('_') || matches!(body, "inf" | "infinity" | "nan")
}

impl Builder {
    /// Handles `csv_load/2` and `sqlite_load/1` directives; `None` for any other directive.
    pub(super) fn db_directive(&mut self, d: &Term, loc: Loc) -> Option<Result<(), Error>> {
        let (name, arity) = d.functor()?;
        match (name.as_str(), arity) {
            ("sqlite_load", 1) => Some(Err(err(
                loc,
                "unsupported: library(db) sqlite_load/1 (SQLite databases)",
            ))),
            ("csv_load", 2) if !self.db_loaded => Some(Err(err(
                loc,
                "csv_load/2 needs :- use_module(library(db)) first",
            ))),
            ("csv_load", 2) => Some(self.csv_load(&d.args()[0], &d.args()[1], loc)),
            _ => None,
        }
    }

    fn csv_load(&mut self, file: &Term, table: &Term, loc: Loc) -> Result<(), Error> {
        let fail = |m: String| err(loc, format!("csv_load/2: {m}"));
        let name = match file {
            Term::Atom(s) | Term::Str(s) => s.as_str().trim_matches(['\'', '"']).to_string(),
            _ => return Err(fail(format!("not a file name: {}", Show(file)))),
        };
        let Term::Atom(table) = table else {
            return Err(fail(format!("not a predicate name: {}", Show(table))));
        };
        let path = self.root_dir.join(&name);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| fail(format!("cannot read the CSV file {}: {e}", path.display())))?;
        let rows = csv_rows(&text, &path).map_err(fail)?;
        self.define_table(*table, &rows, loc)
    }

    /// Adds the rows as `'$db_row(T)'` facts and `T/N` as the wrapper that matches calls.
    fn define_table(&mut self, table: Sym, rows: &[Vec<Term>], loc: Loc) -> Result<(), Error> {
        if !self.db_match_defined {
            self.db_match_defined = true;
            for pc in parse_program(MATCH_CLAUSES).expect("db match clauses parse") {
                self.add(pc)?;
            }
            let alias = self.pred_id(Sym::new("'$db_alias'"), 2);
            self.prog.preds[alias].defined = true;
        }
        let n = rows.first().map_or(0, Vec::len);
        let row_pred = Sym::new(&format!("'$db_row({table})'"));
        let clause = |term: Term, nvars: u32| ParsedClause {
            term,
            nvars,
            var_names: Vec::new(),
            loc,
        };
        for row in rows {
            self.add(clause(Term::app(row_pred, row.clone()), 0))?;
            for v in row {
                if let Term::Atom(s) = v {
                    let plain = Term::Atom(Sym::new(&s.as_str()[1..s.as_str().len() - 1]));
                    if self.db_aliases.insert((plain.clone(), v.clone())) {
                        self.add(clause(
                            Term::app(Sym::new("'$db_alias'"), vec![plain, v.clone()]),
                            0,
                        ))?;
                    }
                }
            }
        }
        let args: Vec<Term> = (0..n as u32).map(Term::Var).collect();
        let values: Vec<Term> = (n as u32..2 * n as u32).map(Term::Var).collect();
        let mut body = Term::app(row_pred, values.clone());
        for (a, v) in args.iter().zip(&values) {
            let m = Term::app(Sym::new("'$db_match'"), vec![a.clone(), v.clone()]);
            body = Term::app(Sym::new(","), vec![body, m]);
        }
        let row_id = self.pred_id(row_pred, n);
        self.prog.preds[row_id].defined = true;
        self.add(clause(
            Term::app(Sym::new(":-"), vec![Term::app(table, args), body]),
            2 * n as u32,
        ))
    }
}

/// The data rows of a CSV text as terms, typed by the first data row as ProbLog's `csv_load` types
/// them.
fn csv_rows(text: &str, path: &Path) -> Result<Vec<Vec<Term>>, String> {
    let mut lines = text.lines().enumerate();
    let Some((_, header)) = lines.next() else {
        return Err(format!("{}: the file is empty", path.display()));
    };
    let columns = csv_fields(header)?.len();
    let mut types: Option<Vec<Column>> = None;
    let mut rows = Vec::new();
    for (i, line) in lines {
        let at = format!("{}:{}", path.display(), i + 1);
        if line.is_empty() {
            if types.is_some() {
                continue;
            }
            return Err(format!("{at}: unsupported: an empty first data row"));
        }
        let fields = csv_fields(line).map_err(|m| format!("{at}: {m}"))?;
        if fields.len() != columns {
            return Err(format!(
                "{at}: {} fields, the header has {columns} (unsupported)",
                fields.len()
            ));
        }
        if fields.iter().any(|f| exotic_number(f)) {
            return Err(format!(
                "{at}: unsupported: a number written as Python reads it but this engine does not"
            ));
        }
        let types = types.get_or_insert_with(|| {
            fields
                .iter()
                .map(|f| {
                    if python_int(f).is_some() {
                        Column::Integer
                    } else if python_float(f).is_some() {
                        Column::Real
                    } else {
                        Column::Text
                    }
                })
                .collect()
        });
        let mut row = Vec::with_capacity(columns);
        for (f, ty) in fields.iter().zip(types.iter()) {
            let value = match ty {
                Column::Integer => python_int(f).map(Term::Int),
                Column::Real => python_float(f).map(Term::float),
                Column::Text if f.contains('\'') => {
                    return Err(format!("{at}: unsupported: a quote in a text value: {f}"))
                }
                Column::Text => Some(Term::Atom(Sym::new(&format!("'{}'", f.trim())))),
            };
            row.push(
                value.ok_or_else(|| format!("{at}: expected a value of type {ty:?}, found {f}"))?,
            );
        }
        rows.push(row);
    }
    Ok(rows)
}
