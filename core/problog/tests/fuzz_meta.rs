//! Differential fuzzer for the meta built-ins (issue #19, deliverable 3): seeded random programs
//! with `findall/3` over probabilistic facts and annotated disjunctions, `forall/2`, `call/N` and
//! `library(lists)`/`library(apply)` over the lists findall makes (`common::meta`), every answer
//! checked against ProbLog 2.3.0 at 1e-9, refusals included (both sides must refuse).

mod common;

use common::{compare, ours, Answer};

/// Programs checked by `cargo test`; `OBJSEARCH_FUZZ_PROGRAMS` runs more.
const PROGRAMS: u64 = 300;
const TOL: f64 = 1e-9;

#[test]
fn meta_builtin_programs_match_problog() {
    let test = "fuzz_meta";
    let Some(programs) = common::fuzz_programs(test, PROGRAMS, common::meta::program) else {
        return;
    };
    let n = programs.len();
    let mut failures = Vec::new();
    let mut answered = 0;
    for (s, (src, t)) in programs.iter().enumerate() {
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
        answered * 10 >= n * 8,
        "only {answered} of {n} programs are answered by both: the generator mostly makes errors"
    );
    common::assert_no_mismatches(n, &failures);
}
