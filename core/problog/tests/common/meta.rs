//! Seeded random programs over the meta built-ins (issue #19, deliverable 3): `findall/3` over
//! probabilistic facts, annotated disjunctions and rules, disjunctions and negation (with
//! built-ins in the goal), `all/3` and `all_or_none/3`, `library(aggregate)`'s `aggregate/5`,
//! `library(scope)`, `forall/2`, `call/N`, and `library(lists)`/`library(apply)` predicates
//! applied to the lists `findall` makes, with non-ground queries and evidence.

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Probabilities the generator draws from.
const PROBS: [&str; 6] = ["0.1", "0.25", "0.4", "0.5", "0.7", "0.9"];

fn facts(rng: &mut ChaCha8Rng, name: &str, out: &mut String) {
    let n = rng.gen_range(1..=3);
    let mut values: Vec<i64> = (1..=5).collect();
    values.shuffle(rng);
    for v in values.into_iter().take(n) {
        if rng.gen_bool(0.25) {
            out.push_str(&format!("{name}({v}).\n"));
        } else {
            let p = PROBS.choose(rng).expect("probability");
            out.push_str(&format!("{p}::{name}({v}).\n"));
        }
    }
}

/// The rules of `p/1` (over the facts, the AD and the deterministic facts `d/1`) and `g/2`
/// (groups for `aggregate/5`).
fn rules(rng: &mut ChaCha8Rng, out: &mut String) {
    const P: [&str; 6] = [
        "p(X) :- a(X), b(X).",
        "p(X) :- c(X), \\+ a(X).",
        "p(X) :- b(X).",
        "p(X) :- d(X), X > 1.",
        "p(X) :- a(X) ; c(X).",
        "p(X) :- d(X), \\+ b(X).",
    ];
    let mut ps: Vec<&str> = P.to_vec();
    ps.shuffle(rng);
    for r in ps.into_iter().take(rng.gen_range(1..=3)) {
        out.push_str(r);
        out.push('\n');
    }
    out.push_str("d(2). d(4).\n");
    out.push_str("g(odd, X) :- a(X), X mod 2 =:= 1.\ng(even, X) :- a(X), X mod 2 =:= 0.\n");
    if rng.gen_bool(0.5) {
        out.push_str("g(b, X) :- b(X).\n");
    }
}

/// A `findall/3` goal over the facts `a/1`, `b/1`, `d/1`, the annotated disjunction `c/1` and
/// the rules of `p/1`.
fn findall_goal(rng: &mut ChaCha8Rng) -> (&'static str, String) {
    let t = rng.gen_range(0..5);
    match rng.gen_range(0..12) {
        7 => ("X", "p(X)".into()),
        8 => ("X", "(a(X) ; b(X))".into()),
        9 => ("X", "(a(X), \\+ b(X))".into()),
        10 => ("X-Y", "(p(X), (Y = 1 ; Y = 2))".into()),
        11 => ("X", "(p(X) ; c(X))".into()),
        0 => ("X", "a(X)".into()),
        1 => ("X-Y", "(a(X), b(Y))".into()),
        2 => ("X", format!("(a(X), X > {t})")),
        3 => ("Y", "(b(X), Y is X * 2)".into()),
        4 => ("X", "c(X)".into()),
        5 => ("X", format!("(between(1, {t}, X), a(X))")),
        _ => ("X-Y", "(c(X), b(Y), X =< Y)".into()),
    }
}

/// One rule defining `r<i>`, and a query of it.
fn rule(rng: &mut ChaCha8Rng, i: usize, out: &mut String, queries: &mut Vec<String>) {
    let (pattern, goal) = findall_goal(rng);
    let k = rng.gen_range(0..4);
    const AGG: [&str; 4] = ["sum", "max", "min", "avg"];
    match rng.gen_range(0..15) {
        10 => out.push_str(&format!("r{i}(L) :- all({pattern}, {goal}, L).\n")),
        11 => out.push_str(&format!(
            "r{i}(N) :- all_or_none({pattern}, {goal}, L), length(L, N).\n"
        )),
        12 => {
            let f = AGG.choose(rng).expect("aggregate");
            out.push_str(&format!(
                "r{i}(G-R) :- aggregate({f}, X, G, g(G, X), (G, R)).\n"
            ))
        }
        13 => out.push_str(&format!("r{i}(X) :- s1:a(X), s{k}:p(X).\n")),
        14 => out.push_str(&format!("r{i}(X) :- [s1, s2]:c(X), X =< {k}.\n")),
        0 => out.push_str(&format!("r{i}(L) :- findall({pattern}, {goal}, L).\n")),
        1 => out.push_str(&format!(
            "r{i}(N) :- findall({pattern}, {goal}, L), length(L, N).\n"
        )),
        2 => out.push_str(&format!(
            "r{i}(S) :- findall(X, a(X), L), sum_list(L, S).\n"
        )),
        3 => out.push_str(&format!(
            "r{i}(M) :- findall(X, b(X), L), max_list(L, M).\n"
        )),
        4 => out.push_str(&format!("r{i}(X) :- forall(a(X), b(X)), X = {k}.\n")),
        5 => out.push_str(&format!("r{i}(ok) :- forall(c(X), a(X)).\n")),
        6 => out.push_str(&format!("r{i}(X) :- call(a, X), \\+ call(b, X).\n")),
        7 => out.push_str(&format!(
            "r{i}(L) :- findall(X, a(X), L0), include(b, L0, L).\n"
        )),
        8 => out.push_str(&format!(
            "r{i}(L) :- findall(X, b(X), L0), maplist(succ, L0, L).\n"
        )),
        _ => out.push_str(&format!(
            "r{i}(X) :- findall(Y, c(Y), L), member(X, L), G = a(X), call(G).\n"
        )),
    }
    if rng.gen_bool(0.8) {
        queries.push(format!("query(r{i}(_)).\n"));
    }
}

/// The program for `seed`.
pub fn program(seed: u64) -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6d65_7461);
    let mut out = String::from(
        ":- use_module(library(lists)).\n:- use_module(library(apply)).\n\
         :- use_module(library(aggregate)).\n:- use_module(library(scope)).\n",
    );
    facts(&mut rng, "a", &mut out);
    facts(&mut rng, "b", &mut out);
    rules(&mut rng, &mut out);
    out.push_str("0.6::s1:a(1). s1:a(2). 0.3::s2:p(3). s2:c(2).\n");
    let heads = rng.gen_range(2..=3);
    let probs: Vec<&str> = match heads {
        2 => vec!["0.3", "0.6"],
        _ => vec!["0.2", "0.3", "0.5"],
    };
    let ad: Vec<String> = probs
        .iter()
        .enumerate()
        .map(|(v, p)| format!("{p}::c({})", v + 1))
        .collect();
    out.push_str(&ad.join("; "));
    out.push_str(".\n");
    let mut queries = Vec::new();
    for i in 0..rng.gen_range(2..=4) {
        rule(&mut rng, i, &mut out, &mut queries);
    }
    if queries.is_empty() {
        queries.push("query(r0(_)).\n".into());
    }
    if rng.gen_bool(0.3) {
        let v = rng.gen_range(1..=5);
        let value = if rng.gen_bool(0.5) { "true" } else { "false" };
        out.push_str(&format!("evidence(a({v}), {value}).\n"));
    }
    for q in queries {
        out.push_str(&q);
    }
    out
}
