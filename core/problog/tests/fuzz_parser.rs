//! Property-based fuzzing of the parser and the whole pipeline: arbitrary text and random token
//! soups must give an answer or an error, never a panic.

use proptest::prelude::*;

const TOKENS: &[&str] = &[
    "p",
    "q(",
    "X",
    "Y",
    "_",
    "a",
    "0.5",
    "::",
    ":-",
    ",",
    ";",
    "(",
    ")",
    "[",
    "]",
    "|",
    ".",
    " ",
    "\\+",
    "is",
    "+",
    "-",
    "*",
    "/",
    "1",
    "2.5e3",
    "'q a'",
    "\"s\"",
    "query(",
    "evidence(",
    "true",
    "false",
    "% c\n",
    "/* c */",
    "=",
    "<",
    "=<",
    "**",
    "mod",
    "member(",
    "use_module(library(lists))",
    "between(",
    "length(",
    "\n",
    "P",
    "0.3::",
    "f(",
];

fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(TOKENS), 0..60).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_text_never_panics(s in "\\PC{0,200}") {
        let _ = problog::program::Program::from_source(&s);
        let _ = problog::run_source(&s);
    }

    #[test]
    fn token_soup_never_panics(s in soup()) {
        let _ = problog::run_source(&s);
    }

    #[test]
    fn valid_programs_with_noise_never_panic(n in 0usize..6, noise in soup()) {
        let mut src = String::from("0.5::a. 0.3::b(1). b(2). c(X) :- b(X), \\+ a. query(c(X)).\n");
        for _ in 0..n {
            src.push_str(&noise);
        }
        let _ = problog::run_source(&src);
    }
}
