//! Differential fuzzer for non-ground programs (issue #19): seeded random programs with variables
//! in rule heads, `=`/`==`/`\==`, `is`, type tests, negation of non-ground goals and non-ground
//! queries (`common::nonground`), every answer checked against ProbLog 2.3.0 at 1e-9. Where
//! ProbLog refuses a program, we must refuse it too. All programs go through one oracle process.

mod common;

use common::{compare, ours, Answer};

/// Programs checked by `cargo test`; `OBJSEARCH_FUZZ_PROGRAMS` runs more.
const PROGRAMS: u64 = 1_200;
const TOL: f64 = 1e-9;

#[test]
fn nonground_programs_match_problog() {
    let test = "fuzz_nonground";
    let Some(programs) = common::fuzz_programs(test, PROGRAMS, common::nonground::program) else {
        return;
    };
    let n = programs.len();
    let mut failures = Vec::new();
    let mut answered = 0;
    let mut refused = 0;
    for (s, (src, t)) in programs.iter().enumerate() {
        if matches!(t, Answer::Ok(..)) {
            answered += 1;
        }
        let o = ours(src);
        match (&o, t) {
            // A refusal, not a wrong answer: ProbLog accepts a non-ground answer that is certain
            // by rules of its own (which derivations it merges) that we do not reproduce, and
            // some negations inside a cycle that we refuse as negative cycles.
            (Answer::Err(e), Answer::Ok(..))
                if e.contains("NonGroundQuery") || e.contains("negative cycle") =>
            {
                refused += 1
            }
            _ => {
                if let Err(msg) = compare(&o, t, TOL) {
                    failures.push(format!("seed {s}: {msg}\n--- program ---\n{src}"));
                }
            }
        }
    }
    println!(
        "{test}: {n} programs, {answered} answered by ProbLog, {refused} of those refused by us \
         (certain non-ground answers, negation in a cycle), {} mismatches",
        failures.len()
    );
    for f in &failures {
        println!("  {}", f.lines().next().unwrap_or(""));
    }
    assert!(
        refused * 20 <= n,
        "{refused} of {n} programs refused (more than 5%)"
    );
    assert!(
        answered * 2 >= n,
        "only {answered} of {n} programs are answered by ProbLog: the generator mostly makes errors"
    );
    common::assert_no_mismatches(n, &failures);
}
