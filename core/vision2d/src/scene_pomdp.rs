//! Paper B's scene processing as a POMDP (§3.4; spec/models.md §3.3): for one target in one analysed view,
//! which operator to apply next (the colour blob, the BRIEF features) until the target's presence or absence is
//! settled, then one answer. In cluttered scenes with learned feature models the paper makes it a single POMDP
//! over the image, which this is.
//!
//! States: the target absent or present in the image, times which operators have already run (an operator is
//! deterministic on one image, so it runs at most once; running it again costs [`REPEAT_PENALTY`]). Actions: run
//! the colour operator, run the feature operator, answer "present", answer "absent" (the answers are final:
//! `Pomdp::with_final_actions`). Observations: an operator's outcome, nothing / weak / strong (its confidence
//! against [`OperatorModel::strong_above`]), with the probabilities measured on development images
//! ([`OutcomeCounts`]). Rewards: each operator's measured time times `cost_per_ms`, `reward_correct` for a right
//! answer, `penalty_false_present` / `penalty_false_absent` for a wrong one. Solved with `core/pomdp`'s
//! point-based solver; [`Episode`] runs its policy with the belief update, and the belief in "present" when it
//! answers is the detection's confidence.

use crate::Error;
use pomdp::{AlphaPolicy, Belief, Pomdp, PomdpSpec, SolverOptions};
use std::time::Duration;

/// Reward of running an operator a second time on the same image (it would give the same outcome).
pub const REPEAT_PENALTY: f64 = -10.0;

/// The operators, in action order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Operator {
    /// The colour blob ([`crate`]'s colour histogram, back-projected).
    Colour,
    /// BRIEF features, matched and verified by a homography.
    Features,
}

/// The operators.
pub const OPERATORS: [Operator; 2] = [Operator::Colour, Operator::Features];

/// What an operator gave.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Found nothing.
    Nothing,
    /// Found the target with a confidence at or below its `strong_above`.
    Weak,
    /// Found it with a higher confidence.
    Strong,
}

impl Outcome {
    /// The outcome of a detection with `confidence` (`None`: nothing found).
    pub fn of(confidence: Option<f64>, strong_above: f64) -> Outcome {
        match confidence {
            None => Outcome::Nothing,
            Some(c) if c > strong_above => Outcome::Strong,
            Some(_) => Outcome::Weak,
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Counts of an operator's outcomes on development images, by whether the target was there.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OutcomeCounts {
    /// Nothing / weak / strong, target absent.
    pub absent: [usize; 3],
    /// Nothing / weak / strong, target present.
    pub present: [usize; 3],
    /// Milliseconds the operator took, summed.
    pub total_ms: f64,
    /// Runs.
    pub runs: usize,
}

impl OutcomeCounts {
    /// Records one run.
    pub fn add(&mut self, present: bool, outcome: Outcome, ms: f64) {
        let row = if present {
            &mut self.present
        } else {
            &mut self.absent
        };
        row[outcome.index()] += 1;
        self.total_ms += ms;
        self.runs += 1;
    }
}

/// One operator's measured behaviour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperatorModel {
    /// Mean time of one run (ms).
    pub cost_ms: f64,
    /// P(nothing, weak, strong | absent).
    pub given_absent: [f64; 3],
    /// P(nothing, weak, strong | present).
    pub given_present: [f64; 3],
    /// Confidence above which an outcome is strong.
    pub strong_above: f64,
}

impl OperatorModel {
    /// From counts, with add-one (Laplace) smoothing so that no outcome is impossible.
    pub fn from_counts(counts: &OutcomeCounts, strong_above: f64) -> Result<OperatorModel, Error> {
        if counts.runs == 0 {
            return Err(Error::NotEnough {
                what: "operator runs to measure",
                found: 0,
                needed: 1,
            });
        }
        let rate = |row: [usize; 3]| {
            let n = row.iter().sum::<usize>() as f64 + 3.0;
            row.map(|c| (c as f64 + 1.0) / n)
        };
        Ok(OperatorModel {
            cost_ms: counts.total_ms / counts.runs as f64,
            given_absent: rate(counts.absent),
            given_present: rate(counts.present),
            strong_above,
        })
    }
}

/// The scene-processing POMDP's terms.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneTerms {
    /// P(target in the image) before any operator runs.
    pub prior_present: f64,
    /// The colour operator, then the feature operator.
    pub operators: [OperatorModel; 2],
    /// Reward per millisecond an operator takes (negative).
    pub cost_per_ms: f64,
    /// Reward of a right answer.
    pub reward_correct: f64,
    /// Reward of answering "present" when it is absent (negative).
    pub penalty_false_present: f64,
    /// Reward of answering "absent" when it is present (negative).
    pub penalty_false_absent: f64,
    /// Discount per step.
    pub discount: f64,
}

/// Action indices.
const RUN: [usize; 2] = [0, 1];
const ANSWER_PRESENT: usize = 2;
const ANSWER_ABSENT: usize = 3;
/// The observation of an answer (uninformative).
const ANSWERED: usize = 3;

fn state(present: bool, ran: [bool; 2]) -> usize {
    usize::from(present) * 4 + usize::from(ran[0]) * 2 + usize::from(ran[1])
}

fn unpack(s: usize) -> (bool, [bool; 2]) {
    (s >= 4, [s & 2 != 0, s & 1 != 0])
}

/// The model built from [`SceneTerms`] and its solved policy.
pub struct ScenePomdp {
    model: Pomdp,
    policy: AlphaPolicy,
    terms: SceneTerms,
}

impl ScenePomdp {
    /// Builds the POMDP and solves it (at most `budget` of CPU time); fails naming a term out of range.
    pub fn solve(terms: SceneTerms, budget: Duration) -> Result<ScenePomdp, Error> {
        let probability = |p: f64| (0.0..=1.0).contains(&p);
        let open_unit = |x: f64| x > 0.0 && x < 1.0;
        if !open_unit(terms.prior_present)
            || !open_unit(terms.discount)
            || terms.operators.iter().any(|o| {
                o.cost_ms.is_nan()
                    || o.cost_ms < 0.0
                    || !o
                        .given_absent
                        .iter()
                        .chain(&o.given_present)
                        .all(|&p| probability(p))
                    || (o.given_absent.iter().sum::<f64>() - 1.0).abs() > 1e-6
                    || (o.given_present.iter().sum::<f64>() - 1.0).abs() > 1e-6
            })
        {
            return Err(Error::InvalidParameter(format!(
                "scene processing needs a prior in (0, 1), a discount in (0, 1), operator costs ≥ 0 and outcome \
                 distributions, got {terms:?}"
            )));
        }
        let n = 8;
        let names = |f: &dyn Fn(usize) -> String| (0..n).map(f).collect::<Vec<_>>();
        let states = names(&|s| {
            let (present, ran) = unpack(s);
            format!(
                "{}_colour{}_features{}",
                if present { "present" } else { "absent" },
                u8::from(ran[0]),
                u8::from(ran[1])
            )
        });
        let mut transitions = Vec::new();
        let mut observation_probs = Vec::new();
        let mut rewards = Vec::new();
        for (k, op) in terms.operators.iter().enumerate() {
            transitions.push(
                (0..n)
                    .map(|s| {
                        let (present, mut ran) = unpack(s);
                        ran[k] = true;
                        vec![(state(present, ran), 1.0)]
                    })
                    .collect(),
            );
            observation_probs.push(
                (0..n)
                    .map(|s| {
                        let (present, _) = unpack(s);
                        let p = if present {
                            op.given_present
                        } else {
                            op.given_absent
                        };
                        (0..3).map(|o| (o, p[o])).collect()
                    })
                    .collect(),
            );
            rewards.push(
                (0..n)
                    .map(|s| {
                        let (_, ran) = unpack(s);
                        if ran[k] {
                            REPEAT_PENALTY
                        } else {
                            terms.cost_per_ms * op.cost_ms
                        }
                    })
                    .collect(),
            );
        }
        for answer_present in [true, false] {
            transitions.push((0..n).map(|s| vec![(s, 1.0)]).collect());
            observation_probs.push((0..n).map(|_| vec![(ANSWERED, 1.0)]).collect());
            rewards.push(
                (0..n)
                    .map(|s| match (unpack(s).0, answer_present) {
                        (true, true) | (false, false) => terms.reward_correct,
                        (false, true) => terms.penalty_false_present,
                        (true, false) => terms.penalty_false_absent,
                    })
                    .collect(),
            );
        }
        let mut initial = vec![0.0; n];
        initial[state(false, [false; 2])] = 1.0 - terms.prior_present;
        initial[state(true, [false; 2])] = terms.prior_present;
        let model = Pomdp::new(PomdpSpec {
            states,
            actions: [
                "run_colour",
                "run_features",
                "answer_present",
                "answer_absent",
            ]
            .map(String::from)
            .to_vec(),
            observations: ["nothing", "weak", "strong", "answered"]
                .map(String::from)
                .to_vec(),
            discount: terms.discount,
            transitions,
            observation_probs,
            rewards,
            initial: Some(initial),
        })
        .and_then(|m| m.with_final_actions(vec![false, false, true, true]))
        .map_err(|e| Error::InvalidParameter(format!("scene-processing POMDP: {e}")))?;
        let solution = pomdp::solve(
            &model,
            &SolverOptions {
                timeout: budget,
                target_gap: 1e-6,
                ..SolverOptions::default()
            },
            &mut |_| {},
        );
        Ok(ScenePomdp {
            model,
            policy: solution.policy,
            terms,
        })
    }

    /// The terms it was built from.
    pub fn terms(&self) -> &SceneTerms {
        &self.terms
    }

    /// A new view: the prior belief, no operator run yet.
    pub fn episode(&self) -> Episode<'_> {
        Episode {
            pomdp: self,
            belief: self.model.initial().clone(),
        }
    }

    /// The belief update of observing `outcome` of `operator`.
    fn update(&self, belief: &Belief, operator: Operator, outcome: Outcome) -> Belief {
        self.model
            .update(belief, RUN[operator as usize], outcome.index())
            .map_or_else(|| belief.clone(), |(b, _)| b)
    }
}

/// What to do next in a view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// Run this operator and [`Episode::observe`] its outcome.
    Run(Operator),
    /// Presence or absence is settled: answer, with the belief in "present".
    Answer {
        /// The answer.
        present: bool,
        /// P(present) now.
        p_present: f64,
    },
}

/// One view's scene processing: the belief, the policy's next step.
pub struct Episode<'a> {
    pomdp: &'a ScenePomdp,
    belief: Belief,
}

impl Episode<'_> {
    /// P(target present) now.
    pub fn p_present(&self) -> f64 {
        (4..8).map(|s| self.belief.get(s)).sum()
    }

    /// The policy's choice at the current belief (an operator that already ran is never chosen: the answer
    /// with the larger belief instead).
    pub fn next(&self) -> Step {
        let p = self.p_present();
        let answer = Step::Answer {
            present: p >= 0.5,
            p_present: p,
        };
        let ran = |k: usize| (0..8).any(|s| self.belief.get(s) > 0.0 && unpack(s).1[k]);
        match self.pomdp.policy.action(&self.belief) {
            Some(a) if a < 2 && !ran(a) => Step::Run(OPERATORS[a]),
            Some(ANSWER_PRESENT) => Step::Answer {
                present: true,
                p_present: p,
            },
            Some(ANSWER_ABSENT) => Step::Answer {
                present: false,
                p_present: p,
            },
            _ => answer,
        }
    }

    /// The belief update after `operator` gave `outcome` (also without asking [`Episode::next`]: the "every
    /// operator" baseline fuses its outcomes the same way).
    pub fn observe(&mut self, operator: Operator, outcome: Outcome) {
        self.belief = self.pomdp.update(&self.belief, operator, outcome);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn terms(colour_ms: f64, features_ms: f64) -> SceneTerms {
        SceneTerms {
            prior_present: 0.5,
            operators: [
                OperatorModel {
                    cost_ms: colour_ms,
                    given_absent: [0.8, 0.15, 0.05],
                    given_present: [0.2, 0.4, 0.4],
                    strong_above: 0.2,
                },
                OperatorModel {
                    cost_ms: features_ms,
                    given_absent: [0.97, 0.02, 0.01],
                    given_present: [0.45, 0.15, 0.4],
                    strong_above: 0.4,
                },
            ],
            cost_per_ms: -0.01,
            reward_correct: 1.0,
            penalty_false_present: -3.0,
            penalty_false_absent: -1.0,
            discount: 0.95,
        }
    }

    fn run(p: &ScenePomdp, outcomes: [Outcome; 2]) -> (Vec<Operator>, Step) {
        let mut e = p.episode();
        let mut ran = Vec::new();
        loop {
            match e.next() {
                Step::Run(op) => {
                    assert!(!ran.contains(&op), "{op:?} ran twice");
                    ran.push(op);
                    e.observe(op, outcomes[op as usize]);
                }
                answer => return (ran, answer),
            }
        }
    }

    #[test]
    fn a_strong_cheap_outcome_settles_presence_without_the_dear_operator() {
        let p = ScenePomdp::solve(terms(2.0, 30.0), Duration::from_secs(5)).unwrap();
        let (ran, answer) = run(&p, [Outcome::Strong, Outcome::Strong]);
        assert_eq!(ran, [Operator::Colour], "the cheap operator alone");
        let Step::Answer { present, p_present } = answer else {
            unreachable!()
        };
        // By Bayes: 0.4 / (0.4 + 0.05).
        assert!(
            present && (p_present - 0.4 / 0.45).abs() < 1e-9,
            "{answer:?}"
        );
        let (_, answer_nothing) = run(&p, [Outcome::Nothing, Outcome::Nothing]);
        assert!(
            matches!(answer_nothing, Step::Answer { present: false, .. }),
            "{answer_nothing:?}"
        );
    }

    #[test]
    fn free_operators_are_all_run_and_a_contradiction_is_weighed() {
        let p = ScenePomdp::solve(terms(0.0, 0.0), Duration::from_secs(5)).unwrap();
        let (ran, answer) = run(&p, [Outcome::Weak, Outcome::Nothing]);
        assert_eq!(ran.len(), 2, "{ran:?}");
        let Step::Answer { p_present, .. } = answer else {
            unreachable!()
        };
        // By Bayes: 0.4·0.45 / (0.4·0.45 + 0.15·0.97).
        let bayes = 0.4 * 0.45 / (0.4 * 0.45 + 0.15 * 0.97);
        assert!((p_present - bayes).abs() < 1e-9, "{p_present} vs {bayes}");
    }

    #[test]
    fn measured_counts_become_smoothed_rates_and_bad_terms_are_refused() {
        let mut c = OutcomeCounts::default();
        c.add(true, Outcome::Strong, 4.0);
        c.add(false, Outcome::Nothing, 2.0);
        let m = OperatorModel::from_counts(&c, 0.3).unwrap();
        assert_eq!(m.cost_ms, 3.0);
        assert_eq!(m.given_present, [0.25, 0.25, 0.5]);
        assert!(OperatorModel::from_counts(&OutcomeCounts::default(), 0.3).is_err());
        let mut bad = terms(1.0, 1.0);
        bad.prior_present = 1.0;
        assert!(ScenePomdp::solve(bad, Duration::from_secs(1)).is_err());
    }
}
