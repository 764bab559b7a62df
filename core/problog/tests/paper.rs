//! Acceptance: the paper's program (Fig. 3) with `evidence(seen(coke,table,10,5), true)` gives
//! ProbLog 2.3.0's numbers, printed exactly as `problog` prints them.

#[test]
fn paper_program_gives_problogs_posteriors() {
    let src = problog::workload::PAPER_PROGRAM;
    let out = problog::run_source(src).expect("paper program");
    assert!(out.contains("  is_in(coke,table):\t0.57618449\n"), "{out}");
    assert!(out.contains("is_in(coke,counter):\t0.20874495\n"), "{out}");
    assert!(out.contains("  is_in(coke,bench):\t0.20874495\n"), "{out}");
    // The exact values ProbLog computes (its JSON output), to 1e-12.
    let mut e = problog::Engine::from_source(src).expect("paper program");
    let rows = e.query_all().expect("answers");
    let get = |k: &str| rows.iter().find(|r| r.0 == k).expect(k).1;
    assert!((get("is_in(coke,table)") - 0.5761844933324798).abs() < 1e-12);
    assert!((get("is_in(coke,bench)") - 0.20874495104519653).abs() < 1e-12);
    assert!((get("is_in(cereal,table)") - 0.33).abs() < 1e-12);
    assert_eq!(get("occlusion(cereal,coke)"), 1.0);
}
