//! Differential tests against real ProbLog 2.3.0 (see `common::ORACLE_VAR`): the paper's
//! program, one hand-written program per feature (tests/programs/*.pl), and seeded random
//! programs. Without the oracle they fail under `make test` or CI and elsewhere print a counted SKIP line.

mod common;

use common::{compare, ours, run_oracle, scratch_dir, Answer};
use std::path::PathBuf;

const TOL: f64 = 1e-9;

fn check_all(test: &str, programs: Vec<(String, String)>) {
    let Some(py) = common::oracle_python(test) else {
        return;
    };
    let dir = scratch_dir(test);
    let mut files: Vec<PathBuf> = Vec::new();
    for (name, src) in &programs {
        let f = dir.join(name);
        std::fs::write(&f, src).expect("write program");
        files.push(f);
    }
    let theirs = run_oracle(&py, &files);
    let mut failures = Vec::new();
    let mut answered = 0;
    for ((name, src), t) in programs.iter().zip(&theirs) {
        if matches!(t, Answer::Ok(..)) {
            answered += 1;
        }
        if let Err(msg) = compare(&ours(src), t, TOL) {
            failures.push(format!("{name}: {msg}\n--- program ---\n{src}"));
        }
    }
    println!(
        "{test}: {} programs, {answered} answered by ProbLog, {} differences",
        programs.len(),
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {} programs differ:\n{}",
        failures.len(),
        programs.len(),
        failures.join("\n")
    );
}

#[test]
fn paper_program_matches_problog() {
    let src = problog::workload::PAPER_PROGRAM.to_string();
    check_all("paper", vec![("paper.pl".into(), src)]);
}

#[test]
fn feature_programs_match_problog() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/programs");
    let mut programs = Vec::new();
    for entry in std::fs::read_dir(&dir).expect("tests/programs") {
        let p = entry.expect("entry").path();
        if p.extension().is_some_and(|e| e == "pl") {
            let name = p.file_name().expect("name").to_string_lossy().to_string();
            programs.push((name, std::fs::read_to_string(&p).expect("read")));
        }
    }
    programs.sort();
    assert!(
        programs.len() >= 15,
        "expected the feature programs in {}",
        dir.display()
    );
    check_all("features", programs);
}

#[test]
fn random_programs_match_problog() {
    let programs = (0..380u64)
        .map(|s| (format!("random{s}.pl"), common::random::program(s)))
        .collect();
    check_all("random", programs);
}

/// ProbLog 2.3.0 prints a failed non-ground query with its n variables named `X<n+1>`, … (checked
/// against `problog` on this program).
#[test]
fn failed_nonground_queries_are_printed_as_problog_names_them() {
    let src = "edge(n1,n2). path(X,Y) :- edge(X,Y). edge(A,B,C) :- fail.
        query(path(n0,X)). query(edge(A,B,C)). query(path(X,Y,X)). path(_,_,_) :- fail.";
    let out = problog::run_source(src).expect("program");
    assert_eq!(
        out,
        "edge(X4,X5,X6):\t0         \npath(X3,X4,X3):\t0         \n   path(n0,X2):\t0         \n"
    );
}
