//! Deep recursion, deep terms and big programs fail cleanly (an error naming the limit) or
//! work; nothing overflows the stack.

use problog::{run_source, Engine, Error};

#[test]
fn unbounded_recursion_is_a_clean_error() {
    let src = "count(0). count(N) :- N > 0, M is N - 1, count(M). query(count(1000000)).";
    match run_source(src) {
        Err(Error::Limit(m)) => assert!(m.contains("nested calls"), "{m}"),
        other => panic!("expected a limit error, got {other:?}"),
    }
    let src = "loop(X) :- loop(f(X)). query(loop(a)).";
    assert!(matches!(run_source(src), Err(Error::Limit(_))));
}

#[test]
fn moderately_deep_recursion_works() {
    let src = "count(0). count(N) :- N > 0, M is N - 1, count(M). 0.5::p. query(count(3000)). r :- count(3000), p. query(r).";
    let out = run_source(src).expect("3000 nested calls are fine");
    assert!(out.contains("count(3000):\t1"), "{out}");
    assert!(out.contains("r:\t0.5"), "{out}");
}

#[test]
fn deep_terms_built_at_runtime_fail_cleanly() {
    let src = "build(0, []). build(N, [x|T]) :- N > 0, M is N - 1, build(M, T). \
               len(N) :- build(8000, L), length(L, N). query(len(N)).";
    assert!(
        matches!(run_source(src), Err(Error::Limit(_))),
        "expected a limit error"
    );
}

#[test]
fn long_lists_in_the_source_are_refused_with_a_message() {
    let items = vec!["a"; 6_000].join(",");
    let src = format!("p([{items}]). query(p(_)).");
    let err = run_source(&src).expect_err("list too long");
    assert!(err.to_string().contains("list literal longer"), "{err}");
}

#[test]
fn big_programs_work() {
    let mut src = String::new();
    for i in 0..100_000 {
        src.push_str(&format!("0.5::f({i}).\n"));
    }
    src.push_str("q :- f(99999), f(0).\nquery(q).\n");
    let mut e = Engine::from_source(&src).expect("100k facts");
    let p = e.query_all().expect("answer");
    assert_eq!(p.len(), 1);
    assert!((p[0].1 - 0.25).abs() < 1e-12);
}

#[test]
fn deeply_nested_source_terms_fail_cleanly() {
    let src = format!(
        "p({}a{}). query(p(_)).",
        "[".repeat(50_000),
        "]".repeat(50_000)
    );
    assert!(matches!(run_source(&src), Err(Error::Syntax { .. })));
    let src = format!(
        "p :- {}true{}. query(p).",
        "(".repeat(50_000),
        ")".repeat(50_000)
    );
    assert!(matches!(run_source(&src), Err(Error::Syntax { .. })));
    let src = format!("p(X) :- X is {}1. query(p(_)).", "- ".repeat(50_000));
    assert!(matches!(run_source(&src), Err(Error::Syntax { .. })));
}
