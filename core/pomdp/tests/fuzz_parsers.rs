//! Fuzzing the parsers with proptest: random and mutated inputs must give Ok or Err, never a panic.

mod common;
use proptest::prelude::*;

const TOKENS: &[&str] = &[
    "T:",
    "O:",
    "R:",
    ":",
    "*",
    "identity",
    "uniform",
    "start:",
    "include",
    "exclude",
    "discount:",
    "values:",
    "states:",
    "0",
    "1",
    "2",
    "-1",
    "1e309",
    "0.5",
    "nan",
    "\n",
    " ",
    "#",
    "tiger-left",
    "listen",
    "999999999",
];

fn mutate(base: &str, edits: &[(usize, usize, usize)]) -> String {
    let mut s: Vec<char> = base.chars().collect();
    for &(kind, pos, tok) in edits {
        if s.is_empty() {
            break;
        }
        let pos = pos % s.len();
        match kind % 3 {
            0 => {
                s.remove(pos);
            }
            1 => {
                for (k, c) in TOKENS[tok % TOKENS.len()].chars().enumerate() {
                    s.insert(pos + k, c);
                }
            }
            _ => {
                let end = (pos + tok % 20).min(s.len());
                s.drain(pos..end);
            }
        }
    }
    s.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn pomdp_parser_never_panics_on_mutations(edits in prop::collection::vec((0usize..3, 0usize..10_000, 0usize..100), 1..8)) {
        let text = mutate(common::TIGER, &edits);
        let _ = pomdp::cassandra::parse(&text, "fuzz.pomdp");
    }

    #[test]
    fn pomdp_parser_never_panics_on_token_soup(toks in prop::collection::vec(0usize..26, 0..60)) {
        let text: String = toks.iter().map(|&t| format!("{} ", TOKENS[t])).collect();
        let _ = pomdp::cassandra::parse(&format!("discount: 0.9\nstates: 2\nactions: 2\nobservations: 2\n{text}"), "fuzz.pomdp");
    }

    #[test]
    fn policy_reader_never_panics(edits in prop::collection::vec((0usize..3, 0usize..10_000, 0usize..100), 1..6)) {
        let xml = pomdp::AlphaPolicy { n_states: 2, vectors: vec![pomdp::AlphaVector { action: 0, values: vec![1.0, 2.0] }] }.to_sarsop_xml("m");
        let _ = pomdp::AlphaPolicy::from_sarsop_xml(&mutate(&xml, &edits), "fuzz.policy");
    }
}
