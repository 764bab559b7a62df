//! Differential fuzzer for non-ground programs (issue #19): seeded random programs with variables
//! in rule heads, `=`/`==`/`\==`, `is`, type tests, negation of non-ground goals and non-ground
//! queries (`common::nonground`), every answer checked against ProbLog 2.3.0 at 1e-9. Where
//! ProbLog refuses a program, we must refuse it too. All programs go through one oracle process.

mod common;

use common::{compare, ours, run_oracle, scratch_dir, Answer};
use std::path::PathBuf;

/// Programs checked by `cargo test`; `OBJSEARCH_FUZZ_PROGRAMS` runs more.
const PROGRAMS: u64 = 1_200;
const TOL: f64 = 1e-9;

#[test]
fn nonground_programs_match_problog() {
    let test = "fuzz_nonground";
    let Some(py) = common::oracle_python(test) else {
        return;
    };
    let n: u64 = std::env::var("OBJSEARCH_FUZZ_PROGRAMS")
        .ok()
        .map(|v| v.parse().expect("OBJSEARCH_FUZZ_PROGRAMS is a number"))
        .unwrap_or(PROGRAMS);
    let dir = scratch_dir(test);
    let programs: Vec<String> = (0..n).map(common::nonground::program).collect();
    let files: Vec<PathBuf> = programs
        .iter()
        .enumerate()
        .map(|(s, src)| {
            let f = dir.join(format!("nonground{s}.pl"));
            std::fs::write(&f, src).expect("write program");
            f
        })
        .collect();
    let theirs = run_oracle(&py, &files);
    let mut failures = Vec::new();
    let mut answered = 0;
    let mut refused = 0;
    for ((s, src), t) in programs.iter().enumerate().zip(&theirs) {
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
        refused * 20 <= n as usize,
        "{refused} of {n} programs refused (more than 5%)"
    );
    assert!(
        answered * 2 >= n as usize,
        "only {answered} of {n} programs are answered by ProbLog: the generator mostly makes errors"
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
