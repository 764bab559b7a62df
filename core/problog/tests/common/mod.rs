//! Shared helpers for the differential tests: locating and driving the ProbLog 2.3.0 oracle,
//! and comparing its answers with ours.

#![allow(dead_code)]

pub mod meta;
pub mod nonground;
pub mod random;

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Environment variable naming the oracle: the `problog` executable of a venv with problog==2.3.0.
pub const ORACLE_VAR: &str = "OBJSEARCH_PROBLOG";

/// The venv's python next to the `problog` executable named by [`ORACLE_VAR`], or `None` (with a
/// counted SKIP line) when the variable is unset; under `make test` or CI a missing ProbLog fails the test.
pub fn oracle_python(test: &str) -> Option<PathBuf> {
    match test_prerequisites::require_env(
        test,
        ORACLE_VAR,
        "ProbLog 2.3.0: `make venv` creates .venv/bin/problog, `make test` sets it",
    ) {
        None => None,
        Some(p) => {
            let p = PathBuf::from(p);
            let dir = p.parent().expect("oracle path has a directory");
            let py = dir.join("python3");
            assert!(
                py.exists(),
                "{ORACLE_VAR}={} but {} does not exist",
                p.display(),
                py.display()
            );
            Some(py)
        }
    }
}

/// One oracle answer.
#[derive(Debug, Clone)]
pub enum Answer {
    /// Probabilities by atom text, and the exact text `problog FILE` prints.
    Ok(BTreeMap<String, f64>, String),
    /// ProbLog's error message.
    Err(String),
}

/// Runs the oracle on every file, the files split in order between as many Python processes as there are
/// cores (at most two), each running its share in one process; the answers come back in the files' order.
pub fn run_oracle(python: &Path, files: &[PathBuf]) -> Vec<Answer> {
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
    let share = files.len().div_ceil(jobs).max(1);
    std::thread::scope(|s| {
        let runs: Vec<_> = files
            .chunks(share)
            .map(|part| s.spawn(move || run_oracle_process(python, part)))
            .collect();
        runs.into_iter()
            .flat_map(|run| run.join().expect("an oracle process's thread"))
            .collect()
    })
}

/// Runs the oracle on every file in one Python process.
fn run_oracle_process(python: &Path, files: &[PathBuf]) -> Vec<Answer> {
    let driver = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/oracle/problog_batch.py");
    let mut child = Command::new(python)
        .arg(&driver)
        .arg("60")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start the ProbLog oracle");
    {
        let mut stdin = child.stdin.take().expect("stdin");
        for f in files {
            writeln!(stdin, "{}", f.display()).expect("write to oracle");
        }
    }
    let out = child.wait_with_output().expect("oracle output");
    assert!(
        out.status.success(),
        "the ProbLog oracle failed: {:?}",
        out.status
    );
    let text = String::from_utf8(out.stdout).expect("utf-8");
    let answers: Vec<Answer> = text
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("oracle JSON");
            if v["ok"].as_bool() == Some(true) {
                let probs = v["probs"]
                    .as_object()
                    .expect("probs")
                    .iter()
                    .map(|(k, p)| (k.clone(), p.as_f64().expect("probability")))
                    .collect();
                Answer::Ok(probs, v["text"].as_str().expect("text").to_string())
            } else {
                assert!(
                    v.get("timeout").is_none(),
                    "the oracle timed out on {}",
                    v["path"]
                );
                Answer::Err(v["error"].as_str().unwrap_or("").to_string())
            }
        })
        .collect();
    assert_eq!(
        answers.len(),
        files.len(),
        "the oracle answered {} of {} files",
        answers.len(),
        files.len()
    );
    answers
}

/// Our answer for a program text, computed like the oracle's.
pub fn ours(src: &str) -> Answer {
    let run = || -> Result<(Vec<(String, f64)>, String), problog::Error> {
        let mut e = problog::Engine::from_source(src)?;
        let rows = e.query_all()?;
        let text = problog::output::format_results(&rows);
        Ok((rows, text))
    };
    match run() {
        Ok((rows, text)) => Answer::Ok(rows.into_iter().collect(), text),
        Err(e) => Answer::Err(e.to_string()),
    }
}

/// Compares answers: same atoms, probabilities within `tol`, identical printed text when the
/// printed values agree; errors must be errors on both sides. Returns a description of the first
/// difference.
pub fn compare(ours: &Answer, theirs: &Answer, tol: f64) -> Result<(), String> {
    match (ours, theirs) {
        (Answer::Ok(a, at), Answer::Ok(b, bt)) => {
            // The variables of certainly-true non-ground answers (`p(X5)`) are numbered by
            // ProbLog's internal variable allocation; compare them up to renaming.
            let rename = |m: &BTreeMap<String, f64>| -> BTreeMap<String, f64> {
                m.iter().map(|(k, p)| (number_variables(k), *p)).collect()
            };
            // Lines are compared as a sorted set when the text has variables: their names decide
            // the sort order and the padding, and ProbLog may list one answer once per clause.
            let rename_text = |t: &str| -> String {
                if !has_variables(t) {
                    return t.to_string();
                }
                let lines: std::collections::BTreeSet<String> = t
                    .lines()
                    .map(|l| number_variables(l).trim_start().to_string())
                    .collect();
                lines.into_iter().map(|l| l + "\n").collect()
            };
            let (a, b) = (&rename(a), &rename(b));
            let (at, bt) = (&rename_text(at), &rename_text(bt));
            // ProbLog 2.3.0 reports a spurious non-ground answer such as `r(X2)` with probability 0
            // for recursive predicates without a base case; we report no answer.
            // Which zero-probability answers of a non-ground query ProbLog lists also depends on its
            // evidence propagation over its internal node graph (which misses some cyclic cases
            // and catches others); answers with probability 0 on one side only are not compared.
            let zero_only =
                |k: &str, p: f64, other: &BTreeMap<String, f64>| p == 0.0 && !other.contains_key(k);
            let a_kept: BTreeMap<String, f64> = a
                .iter()
                .filter(|(k, p)| !zero_only(k, **p, b))
                .map(|(k, p)| (k.clone(), *p))
                .collect();
            let b_kept: BTreeMap<String, f64> = b
                .iter()
                .filter(|(k, p)| !zero_only(k, **p, a))
                .map(|(k, p)| (k.clone(), *p))
                .collect();
            let filtered = a_kept.len() != a.len() || b_kept.len() != b.len();
            let (a, b) = (&a_kept, &b_kept);
            let ka: Vec<&String> = a.keys().collect();
            let kb: Vec<&String> = b.keys().collect();
            if ka != kb {
                return Err(format!("different answers: ours {ka:?}, ProbLog {kb:?}"));
            }
            for (k, p) in a {
                let q = b[k];
                if (p - q).abs() > tol {
                    return Err(format!("{k}: ours {p}, ProbLog {q}"));
                }
            }
            if at != bt && !filtered {
                // Values within tolerance can still print differently at the 8th digit (rounding
                // boundary); accept only that.
                let same_lines = at.lines().count() == bt.lines().count()
                    && at
                        .lines()
                        .zip(bt.lines())
                        .all(|(x, y)| x.split('\t').next() == y.split('\t').next());
                if !same_lines {
                    return Err(format!(
                        "printed text differs:\nours:\n{at}\nProbLog:\n{bt}"
                    ));
                }
            }
            Ok(())
        }
        (Answer::Err(a), Answer::Err(b)) => {
            if b.starts_with("InconsistentEvidence") && !a.contains("inconsistent evidence") {
                Err(format!("ProbLog: {b}; we fail differently: {a}"))
            } else {
                Ok(())
            }
        }
        // ProbLog 2.3.0 also reports "NegativeCycle" for negation of an unrelated goal evaluated
        // while a positive cycle is in progress; we answer those programs.
        (Answer::Ok(..), Answer::Err(e)) if e.starts_with("NegativeCycle") => Ok(()),
        (Answer::Ok(a, _), Answer::Err(e)) => {
            Err(format!("ProbLog fails ({e}) but we answer {a:?}"))
        }
        (Answer::Err(e), Answer::Ok(b, _)) => {
            Err(format!("we fail ({e}) but ProbLog answers {b:?}"))
        }
    }
}

/// `text` with the variables `X<digits>` of each line renumbered `X1`, `X2`, … by first occurrence.
pub fn number_variables(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut seen: Vec<String> = Vec::new();
    let mut out = String::new();
    let mut i = 0;
    while i < chars.len() {
        let starts_word = i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_');
        if starts_word && chars[i] == 'X' && i + 1 < chars.len() && chars[i + 1].is_ascii_digit() {
            let mut j = i + 1;
            while j < chars.len() && chars[j].is_ascii_digit() {
                j += 1;
            }
            if j == chars.len() || !(chars[j].is_alphanumeric() || chars[j] == '_') {
                let name: String = chars[i..j].iter().collect();
                let k = match seen.iter().position(|s| *s == name) {
                    Some(k) => k,
                    None => {
                        seen.push(name);
                        seen.len() - 1
                    }
                };
                out.push_str(&format!("X{}", k + 1));
                i = j;
                continue;
            }
        }
        out.push(chars[i]);
        i += 1;
    }
    out
}

/// Whether `text` names a variable `X<digits>`.
pub fn has_variables(text: &str) -> bool {
    text.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .any(|w| w.len() > 1 && w.starts_with('X') && w[1..].chars().all(|c| c.is_ascii_digit()))
}

/// A fresh scratch directory under the target directory.
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// The programs of a seeded fuzzer with ProbLog's answers, or `None` (a counted SKIP) without the
/// oracle: `default` programs (`OBJSEARCH_FUZZ_PROGRAMS` runs more), program `s` made by
/// `generate(s)`, all written under a scratch directory named `test` and run in one oracle process.
pub fn fuzz_programs(
    test: &str,
    default: u64,
    generate: impl Fn(u64) -> String,
) -> Option<Vec<(String, Answer)>> {
    let py = oracle_python(test)?;
    let n: u64 = std::env::var("OBJSEARCH_FUZZ_PROGRAMS")
        .ok()
        .map(|v| v.parse().expect("OBJSEARCH_FUZZ_PROGRAMS is a number"))
        .unwrap_or(default);
    let dir = scratch_dir(test);
    let programs: Vec<String> = (0..n).map(generate).collect();
    let files: Vec<PathBuf> = programs
        .iter()
        .enumerate()
        .map(|(s, src)| {
            let f = dir.join(format!("{test}{s}.pl"));
            std::fs::write(&f, src).expect("write program");
            f
        })
        .collect();
    let theirs = run_oracle(&py, &files);
    Some(programs.into_iter().zip(theirs).collect())
}

/// Fails naming the first ten of `failures` (out of `n` programs) unless there are none.
pub fn assert_no_mismatches(n: usize, failures: &[String]) {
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
