//! Every feature we do not support is refused with its position (`line:col`), its name and the
//! word "unsupported", never answered with a wrong number (issue #19).

fn refusal(src: &str) -> String {
    match problog::run_source(src) {
        Ok(out) => panic!("expected a refusal for {src:?}, got {out:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn unsupported_features_are_refused_with_position_and_name() {
    let cases = [
        (
            "a.\n:- use_module('ext.py').\nquery(a).",
            "2:1",
            "Python externs",
        ),
        (
            "a.\n:- use_module(library(db)).\n:- sqlite_load('x.sqlite').\nquery(a).",
            "3:1",
            "library(db) sqlite_load/1",
        ),
        ("b.\na :- b, !.\nquery(a).", "2:1", "cut (!)"),
        (
            ":- use_module(library(cut)).\nr(1, a).\np :- call(\\+ cut(r(a))).\nquery(p).",
            "3:1",
            "library(cut) cut/N under a negated call/N",
        ),
        (
            ":- use_module(library(cut)).\nr(1, a).\np :- call(cut, r(a)).\nquery(p).",
            "3:1",
            "library(cut) cut(r(a)) built while grounding",
        ),
        (
            ":- use_module(library(cut)).\nr(1, a).\np :- forall(r(1, X), cut(r(X))).\nquery(p).",
            "3:1",
            "library(cut) cut/N inside forall/2",
        ),
        (
            "b(1).\nr(X) :- b(X).\nr(X) :- r(X).\na :- findall(X, r(X), L).\nquery(a).",
            "4:1",
            "findall/3 over the recursive call r(",
        ),
        (
            "0.3::x.\n0.5::w :- x.\na :- findall(1, w, L).\nquery(a).",
            "3:1",
            "findall/3 over the probabilistic rule at 2:1",
        ),
        (
            "0.5::b(1).\n0.4::b(1).\na :- findall(X, b(X), L).\nquery(a).",
            "3:1",
            "findall/3 over a predicate with two clauses for b(1)",
        ),
        (
            "b.\na :- findall(1, call(b), L).\nquery(a).",
            "2:1",
            "findall/3 over a nested call/N",
        ),
        (
            ":- use_module(library(lists)).\na :- max_member(X, [1]).\nquery(a).",
            "2:1",
            "max_member/2",
        ),
        (
            "b.\na :- sort([X], L).\nquery(a).",
            "2:1",
            "sort/2 of a list with variables",
        ),
        ("b.\na :- (b -> b ; b).\nquery(a).", "2:1", "if-then-else"),
        (
            "0.3::x.\n0.5::w :- x.\ny(B) :- clause(w, B).\nquery(y(B)).",
            "3:1",
            "clause/2 of the probabilistic clause at 2:1",
        ),
        (
            "p(X) :- X > 1.\ny(B) :- clause(p(X), B).\nquery(y(B)).",
            "2:1",
            "clause/2 of the clause at 1:1 with variables left unbound",
        ),
    ];
    for (src, pos, feature) in cases {
        let msg = refusal(src);
        assert!(msg.contains("unsupported"), "{src:?}: {msg}");
        assert!(msg.contains(pos), "{src:?}: no position {pos} in {msg}");
        assert!(msg.contains(feature), "{src:?}: no {feature:?} in {msg}");
    }
}
