//! Differential tests of the directives and libraries beyond the core language (issue #19):
//! `consult/1` (files in tests/library_programs/CASE/, each case's `main.pl` run by ProbLog
//! 2.3.0 and by us from the same file), `library(cut)` and `subquery/2,3` (fixtures plus seeded
//! random programs), `library(db)`'s `csv_load/2` (fixtures with their CSV files), compared at
//! 1e-9 and on the printed text.

mod common;

use common::{compare, run_oracle, Answer};
use std::path::{Path, PathBuf};

const TOL: f64 = 1e-9;

/// Our answer for a program file, computed like the oracle's.
fn ours_file(path: &Path) -> Answer {
    let run = || -> Result<(Vec<(String, f64)>, String), problog::Error> {
        let mut e = problog::Engine::new(problog::program::Program::from_file(path)?)?;
        let rows = e.query_all()?;
        let text = problog::output::format_results(&rows);
        Ok((rows, text))
    };
    match run() {
        Ok((rows, text)) => Answer::Ok(rows.into_iter().collect(), text),
        Err(e) => Answer::Err(e.to_string()),
    }
}

/// Runs both engines on every file and asserts that we agree (where ProbLog refuses a program,
/// e.g. for inconsistent evidence, we must refuse it too) and that ProbLog answered at least
/// `min_answered` of them.
fn check_files(test: &str, files: &[PathBuf], min_answered: usize) {
    let Some(py) = common::oracle_python(test) else {
        return;
    };
    let theirs = run_oracle(&py, files);
    let mut failures = Vec::new();
    let answered = theirs
        .iter()
        .filter(|t| matches!(t, Answer::Ok(..)))
        .count();
    for (f, t) in files.iter().zip(&theirs) {
        if let Err(msg) = compare(&ours_file(f), t, TOL) {
            let src = std::fs::read_to_string(f).unwrap_or_default();
            failures.push(format!("{}: {msg}\n--- program ---\n{src}", f.display()));
        }
    }
    println!(
        "{test}: {} programs, {answered} answered by ProbLog, {} differences",
        files.len(),
        failures.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        answered >= min_answered,
        "ProbLog answered only {answered} of {} programs",
        files.len()
    );
}

fn fixtures(prefix: &str) -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/library_programs");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/library_programs")
        .map(|e| e.expect("entry").path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with(prefix))
        })
        .map(|p| p.join("main.pl"))
        .collect();
    files.sort();
    assert!(
        !files.is_empty(),
        "no {prefix}* fixtures in {}",
        dir.display()
    );
    files
}

#[test]
fn consulted_files_match_problog() {
    let files = fixtures("consult_");
    check_files("consult", &files, files.len());
}

#[test]
fn cut_fixtures_match_problog() {
    let files = fixtures("cut_");
    check_files("cut", &files, files.len());
}

/// Seeded random programs over `library(cut)`: indexed probabilistic facts and rules (integer,
/// atom and compound indices in random file order), cut/1 and cut/2 calls with some arguments
/// bound, negation of cut goals and evidence.
#[test]
fn random_cut_programs_match_problog() {
    use rand::{Rng, SeedableRng};
    let dir = common::scratch_dir("random_cut");
    let mut files = Vec::new();
    for seed in 0..150u64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let consts = ["a", "b", "c"];
        let indices = ["1", "2", "10", "9", "x", "y", "f(1)", "3.5"];
        let mut src = String::from(":- use_module(library(cut)).\n");
        for f in ["p", "q"] {
            src.push_str(&format!("{:.2}::{f}.\n", rng.gen_range(0.1..0.9)));
        }
        let n = rng.gen_range(2..7);
        for _ in 0..n {
            let i = indices[rng.gen_range(0..indices.len())];
            let (x, y) = (consts[rng.gen_range(0..3)], consts[rng.gen_range(0..3)]);
            let body = match rng.gen_range(0..4) {
                0 => String::new(),
                1 => " :- p".into(),
                2 => " :- q, \\+ p".into(),
                _ => format!(" :- s({x})"),
            };
            let prob = if rng.gen_bool(0.6) {
                format!("{:.2}::", rng.gen_range(0.1..0.95))
            } else {
                String::new()
            };
            src.push_str(&format!("{prob}r({i}, {x}, {y}){body}.\n"));
        }
        for c in consts {
            if rng.gen_bool(0.5) {
                src.push_str(&format!("{:.2}::s({c}).\n", rng.gen_range(0.1..0.9)));
            }
        }
        src.push_str("s(z).\n");
        let a = consts[rng.gen_range(0..3)];
        src.push_str(&format!(
            "t1(X, Y) :- cut(r(X, Y)).\nt2(Y) :- cut(r({a}, Y)).\nt3(X, I) :- cut(r(X, {a}), I).\n\
             t4(X) :- cut(r(X, _), {}).\nt5 :- \\+ cut(r({a}, _)).\n",
            indices[rng.gen_range(0..indices.len())]
        ));
        src.push_str("query(t1(X, Y)). query(t2(Y)). query(t3(X, I)). query(t4(X)). query(t5).\n");
        if rng.gen_bool(0.3) {
            src.push_str(&format!(
                "evidence(t2({}), false).\n",
                consts[rng.gen_range(0..3)]
            ));
        }
        let f = dir.join(format!("cut{seed}.pl"));
        std::fs::write(&f, src).expect("write program");
        files.push(f);
    }
    check_files("random_cut", &files, 140);
}

#[test]
fn db_csv_fixtures_match_problog() {
    let files = fixtures("db_");
    check_files("db", &files, files.len());
}

#[test]
fn subquery_fixtures_match_problog() {
    let files = fixtures("subquery_");
    check_files("subquery", &files, files.len());
}

/// Seeded random programs with `subquery/2,3`: probabilistic facts, an annotated disjunction,
/// rules with negation, subqueries of ground and non-ground goals with random evidence lists,
/// their results used as numbers, as flexible probabilities and inside other subqueries.
#[test]
fn random_subquery_programs_match_problog() {
    use rand::{Rng, SeedableRng};
    let dir = common::scratch_dir("random_subquery");
    let mut files = Vec::new();
    for seed in 0..120u64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1000 + seed);
        let mut p = || format!("{:.2}", rng.gen_range(0.05..0.95));
        let mut src = format!(
            "{}::a. {}::b. {}::c(1). {}::c(2).\n{}::k(x); {}::k(y).\n",
            p(),
            p(),
            p(),
            p(),
            "0.3",
            "0.5"
        );
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2000 + seed);
        let atoms = [
            "a", "b", "c(1)", "c(2)", "k(x)", "k(y)", "d", "e(1)", "e(2)",
        ];
        let lit = |rng: &mut rand_chacha::ChaCha8Rng| {
            let a = atoms[rng.gen_range(0..6)];
            if rng.gen_bool(0.3) {
                format!("\\+ {a}")
            } else {
                a.to_string()
            }
        };
        let (l1, l2, l3) = (lit(&mut rng), lit(&mut rng), lit(&mut rng));
        src.push_str(&format!(
            "d :- {l1}, {l2}.\nd :- {l3}.\ne(X) :- c(X), {}.\n",
            lit(&mut rng)
        ));
        let goal = |rng: &mut rand_chacha::ChaCha8Rng| atoms[rng.gen_range(0..atoms.len())];
        let evidence = |rng: &mut rand_chacha::ChaCha8Rng| {
            let n = rng.gen_range(0..3);
            let items: Vec<String> = (0..n)
                .map(|_| {
                    let a = atoms[rng.gen_range(0..4)];
                    if rng.gen_bool(0.3) {
                        format!("\\+ {a}")
                    } else {
                        a.to_string()
                    }
                })
                .collect();
            format!("[{}]", items.join(", "))
        };
        let (g1, g2, e2) = (goal(&mut rng), goal(&mut rng), evidence(&mut rng));
        src.push_str(&format!(
            "s1(P) :- subquery({g1}, P).\ns2(P) :- subquery({g2}, P, {e2}).\n\
             s3(X, P) :- subquery(e(X), P, {}).\ns4(P) :- subquery(k(Y), P).\n\
             P::f :- subquery({}, P, {}).\nh :- subquery({}, P), P > 0.4, {}.\n\
             n(P) :- subquery(f, P).\n",
            evidence(&mut rng),
            goal(&mut rng),
            evidence(&mut rng),
            goal(&mut rng),
            lit(&mut rng)
        ));
        src.push_str("query(s1(P)). query(s2(P)). query(s3(X, P)). query(s4(P)). query(f). query(h). query(n(P)).\n");
        if rng.gen_bool(0.3) {
            src.push_str(&format!(
                "evidence({}, true).\n",
                atoms[rng.gen_range(0..4)]
            ));
        }
        let f = dir.join(format!("subquery{seed}.pl"));
        std::fs::write(&f, src).expect("write program");
        files.push(f);
    }
    check_files("random_subquery", &files, 100);
}

/// consult/1 of a missing file names the consulting file, line and column; a cycle is not an
/// error (each file is read once, as in ProbLog).
#[test]
fn consult_errors_name_the_file_and_position() {
    let dir = common::scratch_dir("consult_errors");
    std::fs::create_dir_all(dir.join("sub")).expect("dir");
    std::fs::write(dir.join("main.pl"), "a.\n:- consult('sub/b').\nquery(a).\n").expect("write");
    std::fs::write(dir.join("sub/b.pl"), "b.\n\n  :- consult(nothere).\n").expect("write");
    let e = problog::file::run_file(&dir.join("main.pl")).expect_err("missing file");
    let b = dir.join("sub/b.pl").display().to_string();
    assert!(
        e.starts_with(&format!("{b}:3:3: consult/1: file not found")),
        "{e}"
    );
    std::fs::write(dir.join("sub/b.pl"), "b.\nc :- .\n").expect("write");
    let e = problog::file::run_file(&dir.join("main.pl")).expect_err("syntax error");
    assert!(e.starts_with(&format!("{b}:2:")), "{e}");
    std::fs::write(dir.join("sub/b.pl"), ":- consult(ext).\n").expect("write");
    std::fs::write(dir.join("sub/ext.py"), "").expect("write");
    let e = problog::file::run_file(&dir.join("main.pl")).expect_err("python");
    assert!(
        e.starts_with(&format!("{b}:1:1: unsupported: Python externs")),
        "{e}"
    );
}
