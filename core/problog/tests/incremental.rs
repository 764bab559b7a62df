//! The incremental evidence API: adding and retracting evidence gives the same posteriors as
//! loading the program with that evidence from scratch, evidence on atoms that were never
//! grounded takes effect, and only the touched component is recompiled.

use problog::workload::SemanticMap;
use problog::Engine;

fn posteriors(e: &mut Engine) -> Vec<(String, f64)> {
    let mut v = e.query_all().expect("posteriors");
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

fn assert_close(a: &[(String, f64)], b: &[(String, f64)]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.0, y.0);
        assert!((x.1 - y.1).abs() < 1e-12, "{}: {} vs {}", x.0, x.1, y.1);
    }
}

#[test]
fn adding_evidence_matches_a_fresh_load() {
    let m = SemanticMap {
        objects: 6,
        places: 4,
        observations: 10,
        coupled: false,
        seed: 7,
    };
    let mut e = Engine::from_source(&m.program()).expect("load");
    let before = posteriors(&mut e);
    let mut extended = m;
    extended.observations = 25;
    for k in 10..25 {
        let o = m.observation(k);
        e.add_evidence_text(&o.atom(), o.seen).expect("add");
    }
    let after = posteriors(&mut e);
    let mut fresh = Engine::from_source(&extended.program()).expect("load extended");
    assert_close(&after, &posteriors(&mut fresh));
    assert!(
        after
            .iter()
            .zip(&before)
            .any(|(a, b)| (a.1 - b.1).abs() > 1e-6),
        "new evidence changed nothing"
    );
    // Retracting the new observations restores the original posteriors.
    for k in 10..25 {
        let (atom, _) = problog::engine::parse_atom(&m.observation(k).atom()).expect("atom");
        assert!(e.retract_evidence(&atom).expect("retract"));
    }
    assert_close(&posteriors(&mut e), &before);
}

#[test]
fn evidence_on_a_never_grounded_atom_takes_effect() {
    let src = "0.5::a. 0.3::b. c :- a, b. d :- a. query(d).";
    let mut e = Engine::from_source(src).expect("load");
    assert!((e.query_all().unwrap()[0].1 - 0.5).abs() < 1e-12);
    // `c` was not needed by any query or evidence when the program was compiled.
    e.add_evidence_text("c", true).expect("evidence on c");
    assert!((e.query_all().unwrap()[0].1 - 1.0).abs() < 1e-12);
    e.add_evidence_text("c", false).expect("replace the value");
    let p = e.query_all().unwrap()[0].1;
    assert!((p - 0.35 / 0.85).abs() < 1e-12, "{p}");
}

#[test]
fn independent_objects_are_separate_components() {
    let m = SemanticMap {
        objects: 30,
        places: 5,
        observations: 60,
        coupled: false,
        seed: 3,
    };
    let e = Engine::from_source(&m.program()).expect("load");
    assert_eq!(e.component_count(), 30);
    let c = SemanticMap {
        coupled: true,
        objects: 5,
        places: 3,
        observations: 10,
        seed: 3,
    };
    let e = Engine::from_source(&c.program()).expect("load coupled");
    assert!(e.component_count() < 5, "occlusion couples the objects");
}

#[test]
fn inconsistent_evidence_is_reported_and_recoverable() {
    let mut e = Engine::from_source("0.5::a. b :- a. query(a).").expect("load");
    e.add_evidence_text("b", true).unwrap();
    e.add_evidence_text("a", false).unwrap();
    let err = e.query_all().expect_err("inconsistent");
    assert!(err.to_string().contains("inconsistent evidence"), "{err}");
    let (a, _) = problog::engine::parse_atom("a").unwrap();
    e.retract_evidence(&a).unwrap();
    assert_eq!(e.query_all().unwrap()[0].1, 1.0);
}

#[test]
fn tiny_evidence_probabilities_keep_exact_posteriors() {
    // One object, three places, 1500 observations: the evidence has probability far below
    // 1e-308 (f64's range). Compare with Bayes' rule computed in log space.
    let places = ["p1", "p2", "p3"];
    let prior = [0.3, 0.3, 0.3];
    let mut src = String::from(
        "object(o). mobility(o, 1).\n0.3::is_in(X,p1); 0.3::is_in(X,p2); 0.3::is_in(X,p3) :- object(X).\n\
         P::seen(X,Y,T1,T2) :- is_in(X,Y), mobility(X,M), P is 0.6+0.1*exp(-(T1-T2)/(10*M)).\n\
         P::seen(X,Y,T1,T2) :- \\+is_in(X,Y), mobility(X,M), P is 0.3-0.1*exp(-(T1-T2)/(10*M)).\n",
    );
    let mut log_like = [0.0f64; 4]; // p1, p2, p3, none
    for k in 0..1500 {
        let place = k % 3;
        let seen = k % 5 != 0 && place == 1 || k % 7 == 0;
        let (t1, t2) = (10 + 2 * k as i64, 5 + 2 * k as i64 - (k as i64 % 4));
        src.push_str(&format!(
            "evidence(seen(o,{},{t1},{t2}), {seen}).\n",
            places[place]
        ));
        let decay = (-((t1 - t2) as f64) / 10.0).exp();
        let p_there = problog::term::round15(0.6 + 0.1 * decay);
        let p_not = problog::term::round15(0.3 - 0.1 * decay);
        for (h, ll) in log_like.iter_mut().enumerate() {
            let p = if h == place { p_there } else { p_not };
            *ll += if seen { p.ln() } else { (1.0 - p).ln() };
        }
    }
    src.push_str("query(is_in(o,X)).\n");
    let mut e = Engine::from_source(&src).expect("load");
    let rows = posteriors(&mut e);
    let log_post: Vec<f64> = (0..4)
        .map(|h| log_like[h] + if h < 3 { prior[h] } else { 0.1f64 }.ln())
        .collect();
    let max = log_post.iter().cloned().fold(f64::MIN, f64::max);
    let z: f64 = log_post.iter().map(|l| (l - max).exp()).sum();
    assert!(
        e.evidence_log_probability().unwrap() < -708.0,
        "evidence must underflow f64"
    );
    for (h, place) in places.iter().enumerate() {
        let expected = (log_post[h] - max).exp() / z;
        let got = rows
            .iter()
            .find(|r| r.0 == format!("is_in(o,{place})"))
            .unwrap()
            .1;
        assert!(
            (got - expected).abs() < 1e-9,
            "{place}: {got} vs {expected}"
        );
    }
}

#[test]
fn a_goal_query_answers_as_the_same_query_rule_does_also_after_new_evidence() {
    // Occlusion-coupled: the two objects' locations are dependent given the evidence.
    let m = SemanticMap {
        objects: 3,
        places: 3,
        observations: 6,
        coupled: true,
        seed: 3,
    };
    let goal = "is_in(o1,L0), is_in(o2,L1), \\+ is_in(o3,L1)";
    let pattern = problog::engine::parse_atom("s(L0,L1)").expect("pattern").0;
    // The clause `s(L0,L1) :- goal` parsed as one term: its arguments are the pattern and the goal,
    // numbered alike.
    let clause = problog::engine::parse_atom(&format!("':-'(s(L0,L1), ({goal}))")).expect("goal");
    let (goal_term, nvars) = (clause.0.args()[1].clone(), clause.1);
    let with_rule = |observations: usize| {
        let mut src = SemanticMap { observations, ..m }.program();
        src.push_str(&format!("s(L0,L1) :- {goal}.\nquery(s(_,_)).\n"));
        let mut e = Engine::from_source(&src).expect("load with the rule");
        posteriors(&mut e)
            .into_iter()
            .filter(|(t, _)| t.starts_with("s("))
            .collect::<Vec<_>>()
    };
    let mut e = Engine::from_source(&m.program()).expect("load");
    let ids = e
        .add_goal_query(&clause.0.args()[0], &goal_term, nvars)
        .expect("goal query");
    assert_eq!(pattern.functor(), e.queries()[ids[0]].term.functor());
    let answers = |e: &mut Engine| {
        let p = e.probabilities().expect("probabilities").to_vec();
        let mut v: Vec<(String, f64)> = ids
            .iter()
            .map(|&q| (e.queries()[q].text.clone(), p[q]))
            .collect();
        v.sort_by(|a, b| a.0.cmp(&b.0));
        v
    };
    assert_eq!(ids.len(), 9, "3 x 3 location pairs");
    assert_close(&answers(&mut e), &with_rule(6));
    for k in 6..12 {
        let o = m.observation(k);
        e.add_evidence_text(&o.atom(), o.seen).expect("add");
    }
    assert_close(&answers(&mut e), &with_rule(12));
    let again = e
        .add_goal_query(&clause.0.args()[0], &goal_term, nvars)
        .expect("the same goal query");
    assert_eq!(again, ids, "asking again gives the same queries");
}
