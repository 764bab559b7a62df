//! `:- consult(File).` and `:- [File, …].`: the clauses of another program file, read where the
//! directive stands. As in ProbLog 2.3.0 a relative name is resolved against the directory of the
//! file that consults it (the working directory for a program given as text), `NAME`, then
//! `NAME.pl` is tried, and a file already loaded (the top file included) is not loaded again, so
//! consult cycles end there. A Python file (`NAME.py`) is refused as unsupported.

use std::path::{Path, PathBuf};

use super::{err, Builder};
use crate::parser::{parse_program, Loc};
use crate::term::{Show, Term};
use crate::Error;

/// The files a consult directive names: `consult(F)` or the list notation `[F, …]`.
pub(super) fn consulted_files(d: &Term) -> Option<Vec<Term>> {
    match d.functor() {
        Some((n, 1)) if n.as_str() == "consult" => Some(vec![d.args()[0].clone()]),
        Some((n, 2)) if n.as_str() == "." => {
            let mut files = Vec::new();
            let mut cur = d;
            while let Some((n, 2)) = cur.functor() {
                if n.as_str() != "." {
                    break;
                }
                files.push(cur.args()[0].clone());
                cur = &cur.args()[1];
            }
            cur.is_atom("[]").then_some(files)
        }
        _ => None,
    }
}

/// The text of an atom naming a file, without the quotes ProbLog keeps on quoted atoms.
fn file_name(t: &Term) -> Option<String> {
    match t {
        Term::Atom(s) | Term::Str(s) => {
            let s = s.as_str();
            let unquoted = ['\'', '"']
                .iter()
                .find_map(|&q| s.strip_prefix(q)?.strip_suffix(q));
            Some(unquoted.unwrap_or(s).to_string())
        }
        _ => None,
    }
}

/// `name` resolved against `dir` as ProbLog resolves it: the path itself, else with `.pl`.
fn resolve(dir: &Path, name: &str) -> Result<PathBuf, String> {
    let path = dir.join(name);
    if path.extension().is_some_and(|e| e == "py") {
        return Err(format!(
            "unsupported: Python externs (consult of {})",
            path.display()
        ));
    }
    if path.is_file() {
        return Ok(path);
    }
    let pl = dir.join(format!("{name}.pl"));
    if pl.is_file() {
        return Ok(pl);
    }
    if dir.join(format!("{name}.py")).is_file() {
        return Err(format!(
            "unsupported: Python externs (consult of {name}.py)"
        ));
    }
    Err(format!(
        "consult/1: file not found: {} (nor {})",
        path.display(),
        pl.display()
    ))
}

impl Builder {
    /// Loads each named file's clauses (once per file), at `loc` in the current file.
    pub(super) fn consult(&mut self, files: &[Term], loc: Loc) -> Result<(), Error> {
        for f in files {
            let name = file_name(f)
                .ok_or_else(|| err(loc, format!("consult/1: not a file name: {}", Show(f))))?;
            let dir = match &self.file {
                Some(cur) => cur.parent().map(Path::to_path_buf).unwrap_or_default(),
                None => PathBuf::from("."),
            };
            let path = resolve(&dir, &name).map_err(|m| err(loc, m))?;
            let key = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
            if self.loaded_files.contains(&key) {
                continue;
            }
            self.loaded_files.push(key);
            let src = std::fs::read_to_string(&path)
                .map_err(|e| err(loc, format!("consult/1: {}: {e}", path.display())))?;
            let outer = self.file.replace(path.clone());
            let result = parse_program(&src)
                .and_then(|clauses| clauses.into_iter().try_for_each(|pc| self.add(pc)));
            self.file = outer;
            result.map_err(|e| in_file(&path, e))?;
        }
        Ok(())
    }
}

/// An error from a consulted file, named by that file (errors from files it consults in turn
/// already are).
fn in_file(path: &Path, e: Error) -> Error {
    match e {
        Error::InFile { .. } => e,
        e => Error::InFile {
            file: path.display().to_string(),
            error: Box::new(e),
        },
    }
}
