//! POMDP-IR: the greedy commit/null backup equals the flattened joint-action model; commits iff b > β.

use pomdp::ir::{flatten_joint_actions, joint_action};
use pomdp::{
    backup, point_based_iteration, solve, Belief, InfoVariable, Pomdp, PomdpSpec, SolverOptions,
};
use std::time::Duration;

/// A small room: the robot stands at one of `nl` locations; each of `prior.len()` objects is at a location
/// or "none". Actions: move(w) (−0.5), perceive (−0.1), doNothing (0). Perceive returns one yes/no per
/// object: P(yes | object here) = 0.8, P(yes | elsewhere) = 0.05.
fn room(nl: usize, prior: &[Vec<f64>], r_c: f64, r_i: f64) -> Pomdp {
    let k = prior.len();
    let nv = nl + 1;
    let nobj = nv.pow(k as u32);
    let ns = nl * nobj;
    let obj_of = |s: usize, i: usize| (s % nobj) / nv.pow((k - 1 - i) as u32) % nv;
    let no = (1 << k) + 1; // joint yes/no per object, plus "nothing" (index 2^k)
    let na = nl + 2;
    let mut spec = PomdpSpec {
        states: (0..ns).map(|s| format!("s{s}")).collect(),
        actions: (0..nl)
            .map(|w| format!("move{w}"))
            .chain(["perceive".to_string(), "doNothing".to_string()])
            .collect(),
        observations: (0..no).map(|o| format!("o{o}")).collect(),
        discount: 0.95,
        ..Default::default()
    };
    for a in 0..na {
        let mut t = Vec::with_capacity(ns);
        let mut o = Vec::with_capacity(ns);
        let mut r = Vec::with_capacity(ns);
        for s in 0..ns {
            let (x, objs) = (s / nobj, s % nobj);
            let x2 = if a < nl { a } else { x };
            t.push(vec![(x2 * nobj + objs, 1.0)]);
            r.push(if a < nl {
                -0.5
            } else if a == nl {
                -0.1
            } else {
                0.0
            });
            // Observation after arriving in s (here s is the next state).
            if a == nl {
                let mut row = Vec::new();
                for joint in 0..(1 << k) {
                    let mut p = 1.0;
                    for i in 0..k {
                        let yes = joint >> (k - 1 - i) & 1 == 1;
                        let py = if obj_of(s, i) == x { 0.8 } else { 0.05 };
                        p *= if yes { py } else { 1.0 - py };
                    }
                    row.push((joint, p));
                }
                o.push(row);
            } else {
                o.push(vec![(no - 1, 1.0)]);
            }
        }
        spec.transitions.push(t);
        spec.observation_probs.push(o);
        spec.rewards.push(r);
    }
    let mut init = vec![0.0; ns];
    for (s, v) in init.iter_mut().enumerate() {
        if s / nobj == 0 {
            *v = (0..k).map(|i| prior[i][obj_of(s, i)]).product();
        }
    }
    spec.initial = Some(init);
    let vars = (0..k)
        .map(|i| InfoVariable {
            name: format!("object{i}"),
            value_names: (0..nl)
                .map(|l| format!("loc{l}"))
                .chain(["none".to_string()])
                .collect(),
            state_value: (0..ns).map(|s| obj_of(s, i) as u32).collect(),
            reward_correct: r_c,
            penalty_incorrect: r_i,
        })
        .collect();
    Pomdp::new(spec).unwrap().with_info_variables(vars).unwrap()
}

/// Beliefs reachable from b0 within `depth` steps (every action and observation).
fn reachable(m: &Pomdp, depth: usize) -> Vec<Belief> {
    let mut all = vec![m.initial().clone()];
    let mut frontier = all.clone();
    for _ in 0..depth {
        let mut next = Vec::new();
        for b in &frontier {
            for a in 0..m.n_actions() {
                for o in 0..m.n_observations() {
                    if let Some((nb, _)) = m.update(b, a, o) {
                        if !all.iter().any(|x: &Belief| {
                            x.idx == nb.idx
                                && x.p.iter().zip(&nb.p).all(|(p, q)| (p - q).abs() < 1e-12)
                        }) {
                            all.push(nb.clone());
                            next.push(nb);
                        }
                    }
                }
            }
        }
        frontier = next;
    }
    all
}

#[test]
fn greedy_backup_equals_flattened_joint_actions() {
    for (nl, prior) in [
        (3, vec![vec![0.4, 0.3, 0.2, 0.1]]),
        (2, vec![vec![0.5, 0.3, 0.2], vec![0.2, 0.6, 0.2]]),
    ] {
        let m = room(nl, &prior, 10.0, 90.0);
        let flat = flatten_joint_actions(&m).unwrap();
        assert_eq!(
            flat.n_actions(),
            m.n_actions() * (nl + 2).pow(prior.len() as u32)
        );
        let beliefs = reachable(&m, 3);
        // Any α-set over the shared state space: take one from a few greedy sweeps.
        let alphas = point_based_iteration(&m, &beliefs, 5);
        for b in &beliefs {
            let (vg, _) = backup(&m, &alphas, b);
            let (vf, _) = backup(&flat, &alphas, b);
            assert!(
                (vg - vf).abs() < 1e-9 * (1.0 + vf.abs()),
                "greedy {vg} vs flat {vf}"
            );
        }
        // And the solved values agree: the bound intervals overlap.
        let opts = SolverOptions {
            timeout: Duration::from_secs(1),
            target_gap: 1e-2,
            ..Default::default()
        };
        let g = solve(&m, &opts, &mut |_| {}).progress;
        let f = solve(&flat, &opts, &mut |_| {}).progress;
        assert!(
            g.lower <= f.upper + 1e-6 && f.lower <= g.upper + 1e-6,
            "{g:?} vs {f:?}"
        );
    }
}

#[test]
fn commits_iff_belief_exceeds_beta() {
    let v = InfoVariable {
        name: "cup".into(),
        value_names: vec!["table".into(), "none".into()],
        state_value: vec![0, 1],
        reward_correct: 10.0,
        penalty_incorrect: 90.0,
    };
    assert!((v.threshold() - 0.9).abs() < 1e-12);
    for (p, want) in [
        (0.95, Some(0)),
        (0.91, Some(0)),
        (0.89, None),
        (0.5, None),
        (0.05, Some(1)),
    ] {
        let b = Belief::from_dense(&[p, 1.0 - p]).unwrap();
        assert_eq!(v.best_choice(&b).0, want, "b(table) = {p}");
    }
    // Through a solved room policy: at a confident belief the joint action commits, at an unsure one it does not.
    let m = room(2, &[vec![0.45, 0.45, 0.1]], 10.0, 90.0);
    let sol = solve(
        &m,
        &SolverOptions {
            timeout: Duration::from_secs(1),
            ..Default::default()
        },
        &mut |_| {},
    );
    let nobj = 3;
    let sure = Belief::from_dense(
        &(0..2 * nobj)
            .map(|s| {
                if s == 1 {
                    0.93
                } else if s == 0 {
                    0.07
                } else {
                    0.0
                }
            })
            .collect::<Vec<_>>(),
    )
    .unwrap();
    let a = sol.policy.action(&sure).unwrap();
    assert_eq!(joint_action(&m, a, &sure).commits, vec![Some(1)]);
    let unsure = m.initial().clone();
    let a = sol.policy.action(&unsure).unwrap();
    assert_eq!(joint_action(&m, a, &unsure).commits, vec![None]);
    // The information reward pays off: the value at b0 is above the best no-commit value (0: doNothing forever).
    assert!(sol.progress.lower > 0.0, "{:?}", sol.progress);
}

/// The cup of the `ir` module's example (on the table or absent; `perceive` −0.1 says yes with 0.8 if it is
/// there, 0.05 if not, drawn afresh every time), with `doNothing` as the final action: the answer (commit
/// r_c = 1, r_i = 9) is given once, when the episode ends.
fn episodic_cup(prior: f64) -> Pomdp {
    let spec = PomdpSpec {
        states: vec!["table".into(), "none".into()],
        actions: vec!["perceive".into(), "doNothing".into()],
        observations: vec!["yes".into(), "no".into(), "nothing".into()],
        discount: 0.95,
        transitions: vec![vec![vec![(0, 1.0)], vec![(1, 1.0)]]; 2],
        observation_probs: vec![
            vec![vec![(0, 0.8), (1, 0.2)], vec![(0, 0.05), (1, 0.95)]],
            vec![vec![(2, 1.0)], vec![(2, 1.0)]],
        ],
        rewards: vec![vec![-0.1, -0.1], vec![0.0, 0.0]],
        initial: Some(vec![prior, 1.0 - prior]),
    };
    let cup = InfoVariable {
        name: "cup".into(),
        value_names: vec!["table".into(), "none".into()],
        state_value: vec![0, 1],
        reward_correct: 1.0,
        penalty_incorrect: 9.0,
    };
    Pomdp::new(spec)
        .unwrap()
        .with_info_variables(vec![cup])
        .unwrap()
        .with_final_actions(vec![false, true])
        .unwrap()
}

/// Value of the best episodic-cup policy that perceives at most `depth` times, by exhaustive recursion over
/// the observation history: a lower bound of the optimum, and close to it (a perceive costs 0.1 of an answer
/// worth at most 1).
fn episodic_cup_value(b: f64, depth: usize) -> f64 {
    let answer = (b - 9.0 * (1.0 - b)).max((1.0 - b) - 9.0 * b).max(0.0);
    if depth == 0 {
        return answer;
    }
    let yes = b * 0.8 + (1.0 - b) * 0.05;
    let look = -0.1
        + 0.95
            * (yes * episodic_cup_value(b * 0.8 / yes, depth - 1)
                + (1.0 - yes) * episodic_cup_value(b * 0.2 / (1.0 - yes), depth - 1));
    answer.max(look)
}

#[test]
fn final_action_earns_the_answer_once() {
    let m = episodic_cup(0.5);
    assert!(m.is_final(1) && !m.is_final(0));
    assert!(m.earns_info_rewards(1) && !m.earns_info_rewards(0));
    let sol = solve(
        &m,
        &SolverOptions {
            timeout: Duration::from_secs(5),
            target_gap: 1e-3,
            ..Default::default()
        },
        &mut |_| {},
    );
    let want = episodic_cup_value(0.5, 16);
    // The answer is worth at most r_c = 1, once: with the reward earned every step (and doNothing a
    // self-loop) the value would be near r_c/(1−γ) = 20 times that.
    assert!(want > 0.0 && want < 1.0, "{want}");
    let (lo, hi) = (sol.progress.lower, sol.progress.upper);
    assert!(
        lo >= want - 1e-3 && hi >= want - 1e-9 && hi - lo <= 1e-3,
        "bounds [{lo}, {hi}], optimum {want}"
    );
    // Sure enough: the policy stops and answers; unsure: it looks.
    let sure = Belief::from_dense(&[0.99, 0.01]).unwrap();
    assert_eq!(sol.policy.action(&sure), Some(1));
    assert_eq!(sol.policy.action(m.initial()), Some(0));
    // A final action's backed-up vector is its reward plus the answer, nothing after it.
    let (v, alpha) = backup(&m, &sol.policy, &sure);
    assert_eq!(alpha.action, 1);
    assert!((v - (0.99 - 9.0 * 0.01)).abs() < 1e-12, "{v}");
    // Wrong-sized or empty declarations are refused.
    assert!(episodic_cup(0.5).with_final_actions(vec![true]).is_err());
    assert!(episodic_cup(0.5)
        .with_final_actions(vec![false, false])
        .is_err());
}
