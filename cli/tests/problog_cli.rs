//! `objsearch problog FILE.pl`: ProbLog's output format, exit codes and error messages.

use std::path::PathBuf;
use std::process::Command;

fn write(name: &str, src: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("problog_cli");
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join(name);
    std::fs::write(&f, src).unwrap();
    f
}

fn run(file: &PathBuf) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_objsearch"))
        .arg("problog")
        .arg(file)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn prints_problogs_table() {
    let f = write(
        "paper.pl",
        include_str!("../../core/problog/tests/programs/paper.pl")
            .replace("query(is_in(cereal,X)).\nquery(occlusion(X,Y)).\n", "")
            .as_str(),
    );
    let (ok, out, _) = run(&f);
    assert!(ok);
    assert_eq!(
        out,
        "  is_in(coke,bench):\t0.20874495\nis_in(coke,counter):\t0.20874495\n  is_in(coke,table):\t0.57618449\n"
    );
}

#[test]
fn syntax_errors_name_file_line_and_column() {
    let f = write("bad.pl", "a.\nb :- c(.\n");
    let (ok, _, err) = run(&f);
    assert!(!ok);
    assert!(err.contains("bad.pl:2:8:"), "{err}");
}

#[test]
fn inconsistent_evidence_and_bad_probabilities_are_clear_errors() {
    let f = write(
        "inc.pl",
        "0.5::a.\nevidence(a, true).\nevidence(a, false).\nquery(a).\n",
    );
    let (ok, _, err) = run(&f);
    assert!(!ok);
    assert!(err.contains("inconsistent evidence"), "{err}");
    let f = write(
        "zero.pl",
        "0.5::a.\nb :- a, \\+ a.\nevidence(b).\nquery(a).\n",
    );
    let (ok, _, err) = run(&f);
    assert!(!ok);
    assert!(err.contains("inconsistent evidence"), "{err}");
    let f = write("prob.pl", "1.5::a.\nquery(a).\n");
    let (ok, _, err) = run(&f);
    assert!(!ok);
    assert!(
        err.contains("outside [0, 1]") && err.contains("1:1"),
        "{err}"
    );
    let f = write(
        "flex.pl",
        "n(3).\nP::a(X) :- n(X), P is X / 2.\nquery(a(X)).\n",
    );
    let (ok, _, err) = run(&f);
    assert!(!ok);
    assert!(
        err.contains("flex.pl:2:1: invalid probability: 1.5 of a(3) is outside [0, 1]"),
        "{err}"
    );
}

#[test]
fn unsupported_features_say_so() {
    let f = write("cut.pl", "a :- b, !.\nb.\nquery(a).\n");
    let (ok, _, err) = run(&f);
    assert!(!ok);
    assert!(err.contains("unsupported: cut"), "{err}");
    let f = write("unknown.pl", "a :- zzz.\nquery(a).\n");
    let (ok, _, err) = run(&f);
    assert!(!ok);
    assert!(err.contains("unknown predicate zzz/0"), "{err}");
}
