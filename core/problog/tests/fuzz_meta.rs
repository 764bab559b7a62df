//! Differential fuzzer for the meta built-ins (issue #19, deliverable 3): seeded random programs
//! with `findall/3` over probabilistic facts and annotated disjunctions, `forall/2`, `call/N` and
//! `library(lists)`/`library(apply)` over the lists findall makes (`common::meta`), every answer
//! checked against ProbLog 2.3.0 at 1e-9, refusals included (both sides must refuse).

mod common;

use common::{compare, ours, run_oracle, scratch_dir, Answer};
use std::path::PathBuf;

/// Programs checked by `cargo test`; `OBJSEARCH_FUZZ_PROGRAMS` runs more.
const PROGRAMS: u64 = 300;
const TOL: f64 = 1e-9;

#[test]
fn meta_builtin_programs_match_problog() {
    let test = "fuzz_meta";
    let Some(py) = common::oracle_python(test) else {
        return;
    };
    let n: u64 = std::env::var("OBJSEARCH_FUZZ_PROGRAMS")
        .ok()
        .map(|v| v.parse().expect("OBJSEARCH_FUZZ_PROGRAMS is a number"))
        .unwrap_or(PROGRAMS);
    let dir = scratch_dir(test);
    let programs: Vec<String> = (0..n).map(common::meta::program).collect();
    let files: Vec<PathBuf> = programs
        .iter()
        .enumerate()
        .map(|(s, src)| {
            let f = dir.join(format!("meta{s}.pl"));
            std::fs::write(&f, src).expect("write program");
            f
        })
        .collect();
    let theirs = run_oracle(&py, &files);
    let mut failures = Vec::new();
    let mut answered = 0;
    for ((s, src), t) in programs.iter().enumerate().zip(&theirs) {
        let o = ours(src);
        if matches!((&o, t), (Answer::Ok(..), Answer::Ok(..))) {
            answered += 1;
        }
        if let Err(msg) = compare(&o, t, TOL) {
            failures.push(format!("seed {s}: {msg}\n--- program ---\n{src}"));
        }
    }
    println!(
        "{test}: {n} programs, {answered} answered by both, {} mismatches",
        failures.len()
    );
    assert!(
        answered * 10 >= n as usize * 8,
        "only {answered} of {n} programs are answered by both: the generator mostly makes errors"
    );
    assert!(
        failures.is_empty(),
        "{} of {n} programs differ from ProbLog:\n{}",
        failures.len(),
        failures
            .iter()
            .take(10)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}
