//! The `.pomdp` reader: every feature the benchmark files use, errors with file:line, writer round trip.

mod common;
use pomdp::cassandra::{parse, write};

const HEAD3: &str = "discount: 0.9\nvalues: reward\nstates: 3\nactions: a b\nobservations: x y\n";

fn with(body: &str) -> String {
    format!("{HEAD3}{body}")
}

const FULL_T: &str = "T: * identity\nO: * uniform\n";

/// The parse error of a text the reader must reject.
fn parse_error(src: &str, file: &str) -> pomdp::ParseError {
    match parse(src, file) {
        Err(pomdp::Error::Parse(e)) => e,
        Err(e) => panic!("expected a parse error, got {e}"),
        Ok(_) => panic!("expected a parse error, the text was accepted"),
    }
}

#[test]
fn tiger_text_matches_generator() {
    let m = parse(common::TIGER, "tiger.pomdp").unwrap();
    let g = pomdp::generators::tiger();
    assert_eq!(m.state_names(), g.state_names());
    assert_eq!(m.discount(), 0.95);
    for a in 0..3 {
        assert_eq!(m.reward(a), g.reward(a));
        for s in 0..2 {
            for x in 0..2 {
                assert!((m.transition_prob(s, a, x) - g.transition_prob(s, a, x)).abs() < 1e-12);
                assert!((m.observation_prob(a, s, x) - g.observation_prob(a, s, x)).abs() < 1e-12);
            }
        }
    }
    assert_eq!(m.initial(), &pomdp::Belief::uniform(2));
}

#[test]
fn counts_comments_spacing_and_scientific_notation() {
    let src = "# comment line\ndiscount :  9.5e-1 # trailing comment\nvalues:reward\nstates : 2\nactions: 1\nobservations: 1\nT: 0 : 0 : 1 1.0e0\nT: 0 : 1 : 1 1\nO: * : * : 0 1\nR: 0 : 0 : * : * 2.5E1\n";
    let m = parse(src, "t").unwrap();
    assert_eq!(m.n_states(), 2);
    assert_eq!(m.state_names()[1], "1");
    assert!((m.discount() - 0.95).abs() < 1e-12);
    assert_eq!(m.reward(0), &[25.0, 0.0]);
    assert_eq!(m.transition_prob(0, 0, 1), 1.0);
}

#[test]
fn values_cost_negates() {
    // `values:` belongs to the preamble: after the T lines it is an error.
    assert!(parse(&with(&format!("{FULL_T}values: cost\n")), "t").is_err());
    let src = HEAD3.replace("values: reward", "values: cost") + FULL_T + "R: * : * : * : * 2\n";
    let m = parse(&src, "t").unwrap();
    assert_eq!(m.reward(1), &[-2.0, -2.0, -2.0]);
}

#[test]
fn start_forms() {
    let cases = [
        ("start: 0.5 0.25 0.25\n", vec![0.5, 0.25, 0.25]),
        ("start: uniform\n", vec![1.0 / 3.0; 3]),
        ("start: 2\n", vec![0.0, 0.0, 1.0]),
        ("start include: 0 2\n", vec![0.5, 0.0, 0.5]),
        ("start exclude: 1\n", vec![0.5, 0.0, 0.5]),
        ("", vec![1.0 / 3.0; 3]),
        ("start: 2 2 4\n", vec![0.25, 0.25, 0.5]),
    ];
    for (start, want) in cases {
        let m = parse(&with(&format!("{start}{FULL_T}")), "t")
            .unwrap_or_else(|e| panic!("{start}: {e}"));
        let got = m.initial().to_dense(3);
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() < 1e-12, "{start}: {got:?}");
        }
    }
    let named = "discount: 0.9\nstates: p q\nactions: a\nobservations: x\nstart: q\nT: * identity\nO: * uniform\n";
    assert_eq!(
        parse(named, "t").unwrap().initial().to_dense(2),
        vec![0.0, 1.0]
    );
}

#[test]
fn transition_forms_and_wildcard_overrides() {
    let body = "T: * : * : * 0.0\nT: * : * : 0 1.0\nT: a : 1 : 0 0.0\nT: a : 1 : 2 1.0\nT: b : 2\n0.2 0.3 0.5\nT: b : 0\nuniform\nO: * uniform\n";
    let m = parse(&with(body), "t").unwrap();
    assert_eq!(m.transition_prob(0, 0, 0), 1.0);
    assert_eq!(m.transition_prob(1, 0, 0), 0.0);
    assert_eq!(m.transition_prob(1, 0, 2), 1.0);
    assert_eq!(m.transition_prob(2, 1, 2), 0.5);
    assert!((m.transition_prob(0, 1, 1) - 1.0 / 3.0).abs() < 1e-12);
    let matrix = "T: a\n0 1 0\n0 0 1\n1 0 0\nT: b uniform\nO: a identity\n";
    // O identity needs |O| = |S|: an error naming the line.
    let e = parse_error(&with(matrix), "m.pomdp");
    assert_eq!(e.line, 11, "{e}");
    assert!(e.message.contains("identity"), "{e}");
    let ok = "T: a\n0 1 0\n0 0 1\n1 0 0\nT: b uniform\nO: a : * : x 1\nO: b\n1 0\n0 1\n0.5 0.5\n";
    let m = parse(&with(ok), "t").unwrap();
    assert_eq!(m.transition_prob(2, 0, 0), 1.0);
    assert_eq!(m.observation_prob(1, 2, 1), 0.5);
    assert_eq!(m.observation_prob(0, 1, 0), 1.0);
}

#[test]
fn observation_row_form() {
    let m = parse(
        &with("T: * identity\nO: * : 1\n0.25 0.75\nO: * : 0 uniform\nO: * : 2\n1 0\n"),
        "t",
    )
    .unwrap();
    assert_eq!(m.observation_prob(0, 1, 1), 0.75);
    assert_eq!(m.observation_prob(1, 0, 0), 0.5);
    assert_eq!(m.observation_prob(1, 2, 0), 1.0);
}

#[test]
fn rewards_collapse_by_expectation() {
    // From state 0 action a: T uniform over 3 states, reward 3 when landing in state 2, obs-dependent part.
    let body = "T: a uniform\nT: b identity\nO: * uniform\nR: * : * : * : * 1\nR: a : 0 : 2 : * 4\nR: b : 1 : 1\n10 20\nR: b : 2\n0 0\n0 0\n6 8\n";
    let m = parse(&with(body), "t").unwrap();
    assert!((m.reward(0)[0] - (1.0 + 1.0 + 4.0) / 3.0).abs() < 1e-12);
    assert_eq!(m.reward(0)[1], 1.0);
    assert!((m.reward(1)[1] - 15.0).abs() < 1e-12);
    assert!((m.reward(1)[2] - 7.0).abs() < 1e-12);
}

#[test]
fn errors_name_file_line_and_expectation() {
    let cases: [(&str, usize, &str); 6] = [
        ("T: a : 0 : 1 0.5x\n", 6, "number"),
        ("T: c : 0 : 1 0.5\n", 6, "action"),
        ("T: a : 0\n0.5 0.5\n", 7, "probabilit"),
        ("T: * identity\nO: * uniform\nZ: foo\n", 8, "expected 'T:'"),
        ("T: a : 0 : 7 1\n", 6, "state"),
        ("T: * identity\nO: * : 0\n0.5 0.4\nO: a uniform\n", 0, "sum"),
    ];
    for (body, line, word) in cases {
        let e = parse_error(&with(body), "bad.pomdp");
        assert_eq!(e.file, "bad.pomdp");
        assert_eq!(e.line, line, "{body:?}: {e}");
        assert!(e.message.contains(word), "{body:?}: {e}");
        assert!(e.to_string().starts_with(&format!("bad.pomdp:{line}:")));
    }
    let e = parse_error("states: 2\n", "x");
    assert!(e.message.contains("discount"), "{e}");
}

#[test]
fn writer_round_trip() {
    let g = pomdp::generators::rock_sample(3, (0, 1), &[(1, 1), (2, 0)]);
    let text = write(&g);
    let m = parse(&text, "rt").unwrap();
    assert_eq!(m.n_states(), g.n_states());
    for a in 0..g.n_actions() {
        assert_eq!(m.reward(a), g.reward(a));
        for s in 0..g.n_states() {
            assert_eq!(m.transitions(a).row(s), g.transitions(a).row(s));
            assert_eq!(m.observation_rows(a).row(s), g.observation_rows(a).row(s));
        }
    }
    assert_eq!(m.initial(), g.initial());
}

#[test]
fn benchmark_files_parse() {
    let Some(d) = common::data_dir("benchmark_files_parse") else {
        return;
    };
    for (f, ns, na, no) in [
        ("Hallway.pomdp", 60, 5, 21),
        ("Hallway2.pomdp", 92, 5, 17),
        ("TagAvoid.pomdp", 870, 5, 30),
    ] {
        let m = pomdp::cassandra::read(&d.join(f)).unwrap();
        assert_eq!(
            (m.n_states(), m.n_actions(), m.n_observations()),
            (ns, na, no),
            "{f}"
        );
    }
}
