//! POMDPX reader: factored tables (*, -, identity, uniform, summed rewards), flattening, errors.

mod common;
use pomdp::pomdpx::parse;

/// Tiger with the tiger's position split into two binary variables (the second one is static noise), so that
/// flattening, '*' and '-' positions, identity, uniform, NumValues and summed reward Funcs are all exercised.
const TWO_VARS: &str = r#"<?xml version="1.0"?>
<pomdpx version="0.1">
<Discount>0.9</Discount>
<Variable>
<StateVar vnamePrev="t0" vnameCurr="t1" fullyObs="false"><ValueEnum>left right</ValueEnum></StateVar>
<StateVar vnamePrev="n0" vnameCurr="n1"><NumValues>2</NumValues></StateVar>
<ObsVar vname="o"><ValueEnum>hl hr</ValueEnum></ObsVar>
<ActionVar vname="a"><ValueEnum>listen open</ValueEnum></ActionVar>
<RewardVar vname="r"/>
</Variable>
<InitialStateBelief>
<CondProb><Var>t0</Var><Parent>null</Parent><Parameter type="TBL"><Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>
<CondProb><Var>n0</Var><Parent>null</Parent><Parameter type="TBL"><Entry><Instance>-</Instance><ProbTable>0.25 0.75</ProbTable></Entry></Parameter></CondProb>
</InitialStateBelief>
<StateTransitionFunction>
<CondProb><Var>t1</Var><Parent>a t0</Parent><Parameter type="TBL">
<Entry><Instance>listen - -</Instance><ProbTable>identity</ProbTable></Entry>
<Entry><Instance>open * *</Instance><ProbTable>0.5</ProbTable></Entry>
</Parameter></CondProb>
<CondProb><Var>n1</Var><Parent>n0</Parent><Parameter type="TBL">
<Entry><Instance>- -</Instance><ProbTable>1 0 0 1</ProbTable></Entry>
</Parameter></CondProb>
</StateTransitionFunction>
<ObsFunction>
<CondProb><Var>o</Var><Parent>a t1</Parent><Parameter type="TBL">
<Entry><Instance>* * -</Instance><ProbTable>uniform</ProbTable></Entry>
<Entry><Instance>listen - -</Instance><ProbTable>0.85 0.15 0.15 0.85</ProbTable></Entry>
</Parameter></CondProb>
</ObsFunction>
<RewardFunction>
<Func><Var>r</Var><Parent>a</Parent><Parameter type="TBL"><Entry><Instance>listen</Instance><ValueTable>-1</ValueTable></Entry></Parameter></Func>
<Func><Var>r</Var><Parent>a t0</Parent><Parameter type="TBL"><Entry><Instance>open -</Instance><ValueTable>-100 10</ValueTable></Entry></Parameter></Func>
</RewardFunction>
</pomdpx>"#;

#[test]
fn flattens_factored_tables() {
    let m = parse(TWO_VARS, "t.pomdpx").unwrap();
    assert_eq!(m.n_states(), 4);
    assert_eq!(m.state_names()[1], "left,s1");
    assert!((m.discount() - 0.9).abs() < 1e-12);
    // State index = t * 2 + n.
    assert_eq!(m.initial().to_dense(4), vec![0.125, 0.375, 0.125, 0.375]);
    assert_eq!(m.transition_prob(2, 0, 2), 1.0);
    assert_eq!(m.transition_prob(1, 1, 3), 0.5);
    assert_eq!(m.transition_prob(1, 1, 2), 0.0);
    assert_eq!(m.observation_prob(0, 3, 1), 0.85);
    assert_eq!(m.observation_prob(1, 3, 1), 0.5);
    assert_eq!(m.reward(0), &[-1.0; 4]);
    assert_eq!(m.reward(1), &[-100.0, -100.0, 10.0, 10.0]);
}

#[test]
fn errors_name_line_and_expectation() {
    let line_of = |marker: &str| {
        TWO_VARS[..TWO_VARS.find(marker).unwrap()]
            .matches('\n')
            .count()
            + 1
    };
    let cases = [
        (
            TWO_VARS.replace(
                "listen - -</Instance><ProbTable>identity",
                "listen - </Instance><ProbTable>identity",
            ),
            "expected 3 items",
            line_of("<Entry><Instance>listen - -</Instance><ProbTable>identity"),
        ),
        (
            TWO_VARS.replace("open * *", "shout * *"),
            "not a value",
            line_of("<Entry><Instance>open * *"),
        ),
        (
            TWO_VARS.replace("0.85 0.15 0.15 0.85", "0.85 0.15 0.15"),
            "expected 4 numbers",
            line_of("<Entry><Instance>listen - -</Instance><ProbTable>0.85"),
        ),
        (
            TWO_VARS.replace("<Parent>n0</Parent>", "<Parent>n1</Parent>"),
            "not supported",
            line_of("<Parent>n0"),
        ),
        (
            TWO_VARS.replace("<Discount>0.9</Discount>", ""),
            "Discount",
            2,
        ),
        (TWO_VARS.replace("</pomdpx>", ""), "malformed XML", 0),
        (
            TWO_VARS.replace(
                "<ProbTable>1 0 0 1</ProbTable>",
                "<ProbTable>1 0 0 0.5</ProbTable>",
            ),
            "invalid model",
            0,
        ),
    ];
    for (text, word, line) in cases {
        match parse(&text, "bad.pomdpx") {
            Ok(_) => panic!("expected an error containing {word}"),
            Err(pomdp::Error::Parse(e)) => {
                assert!(e.message.contains(word), "{e}");
                if line > 0 {
                    assert_eq!(e.line, line, "{e}");
                }
                assert!(e.to_string().starts_with("bad.pomdpx:"));
            }
            Err(e) => panic!("expected a parse error containing {word}, got {e}"),
        }
    }
}

#[test]
fn rocksample_7_8_file_matches_generator() {
    let Some(d) = common::data_dir("rocksample_7_8_file_matches_generator") else {
        return;
    };
    let m = pomdp::pomdpx::read(&d.join("RockSample_7_8.pomdpx")).unwrap();
    let g = pomdp::generators::rock_sample(7, (0, 3), &pomdp::generators::ROCKSAMPLE_7_8_ROCKS);
    assert_eq!(m.n_states(), g.n_states());
    assert_eq!(m.n_actions(), g.n_actions());
    assert!(m.observed_classes().is_some());
    for a in 0..g.n_actions() {
        for s in 0..g.n_states() {
            assert_eq!(
                m.reward(a)[s],
                g.reward(a)[s],
                "R a={a} s={}",
                g.state_names()[s]
            );
            assert_eq!(
                m.transitions(a).row(s),
                g.transitions(a).row(s),
                "T a={a} s={}",
                g.state_names()[s]
            );
            let (mi, mv) = m.observation_rows(a).row(s);
            let (gi, gv) = g.observation_rows(a).row(s);
            assert_eq!(mi, gi, "O a={a} s={}", g.state_names()[s]);
            for (x, y) in mv.iter().zip(gv) {
                assert!(
                    (x - y).abs() < 1e-5,
                    "O a={a} s={}: {x} vs {y}",
                    g.state_names()[s]
                );
            }
        }
    }
    assert_eq!(m.initial(), g.initial());
}

#[test]
fn benchmark_pomdpx_files_load() {
    let Some(d) = common::data_dir("benchmark_pomdpx_files_load") else {
        return;
    };
    let m = pomdp::pomdpx::read(&d.join("TagAvoid.pomdpx")).unwrap();
    assert_eq!(m.n_states(), 870);
    let m = pomdp::pomdpx::read(&d.join("RockSample_11_11.pomdpx")).unwrap();
    assert_eq!(m.n_states(), 122 * 2048);
}
