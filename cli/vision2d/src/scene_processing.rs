//! The benchmark's scene-processing rows (paper B §3.4, `vision2d::scene_pomdp`): the operators' costs and
//! outcome rates are measured on development scenes (seeds disjoint from the reported ones), the POMDP of each
//! model is solved from them, and on every reported scene two methods run on a fresh frame: "every operator"
//! (both operators on every model, their outcomes fused by the same belief update) and the POMDP's policy
//! (operators chosen one at a time until it answers). A model answered "present" (P(present) ≥ 0.5 when it
//! answers) is reported where the operators that ran located it, with their confidence ([`Detector::fuse`], as
//! the detector's), so that the precision–recall curves are comparable.

use crate::scenes::{self, OBJECTS};
use std::time::{Duration, Instant};
use vision2d::scene_pomdp::{
    Episode, Operator, OperatorModel, Outcome, OutcomeCounts, ScenePomdp, SceneTerms, Step,
};
use vision2d_cv::colour::Blob;
use vision2d_cv::detect::{Detector, Frame, FrameResult, ModelResult};

/// A colour outcome is strong above this confidence (the blob's weighted score).
pub const COLOUR_STRONG_ABOVE: f64 = 0.15;
/// A feature outcome is strong above this confidence.
pub const FEATURES_STRONG_ABOVE: f64 = 0.4;
/// The POMDP's terms besides the measured ones and [`Costs`]: a right answer, a wrong "present" (dear: the
/// benchmark asks for precision ≥ 0.95), the discount. Fixed before the reported scenes were run.
const REWARD_CORRECT: f64 = 1.0;
const PENALTY_FALSE_PRESENT: f64 = -4.0;
const DISCOUNT: f64 = 0.95;

/// The POMDP's tuned terms (`bench vision2d --cost-per-ms --penalty-false-absent`, tuned on development
/// scenes).
#[derive(Clone, Copy, Debug)]
pub struct Costs {
    /// Reward per millisecond of an operator (negative).
    pub per_ms: f64,
    /// Reward of answering "absent" when the target is there (negative).
    pub false_absent: f64,
}

/// How a scene is processed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Both operators on every model, fused by the belief update.
    EveryOperator,
    /// The POMDP's policy.
    Pomdp,
}

/// One model's operator run on a frame: its outcome and the milliseconds it took.
fn run_operator(
    detector: &Detector,
    frame: &mut Frame,
    model: usize,
    operator: Operator,
    features: &mut Option<ModelResult>,
    blob: &mut Option<Blob>,
) -> Result<Outcome, String> {
    let e = |e: vision2d_cv::Error| e.to_string();
    Ok(match operator {
        Operator::Colour => {
            *blob = detector.colour_operator(frame, model).map_err(e)?;
            let confidence = blob
                .as_ref()
                .map(|b| detector.params().colour_confidence * b.score);
            Outcome::of(confidence, COLOUR_STRONG_ABOVE)
        }
        Operator::Features => {
            let r = detector.features_operator(frame, model).map_err(e)?;
            let confidence = r.found.as_ref().ok().map(|l| l.confidence);
            *features = Some(r);
            Outcome::of(confidence, FEATURES_STRONG_ABOVE)
        }
    })
}

/// Measures both operators on `scenes` development scenes from `first_seed` and solves each model's POMDP with
/// `costs`.
pub fn calibrate(
    detector: &Detector,
    first_seed: u64,
    scenes: u64,
    costs: Costs,
) -> Result<Vec<ScenePomdp>, String> {
    let e = |e: vision2d_cv::Error| e.to_string();
    let n = detector.models().len();
    let mut counts = vec![[OutcomeCounts::default(); 2]; n];
    let mut present = vec![0usize; n];
    for seed in first_seed..first_seed + scenes {
        let scene = scenes::render(seed).map_err(e)?;
        for (m, count) in counts.iter_mut().enumerate() {
            let is_present = scene
                .truth
                .iter()
                .any(|t| t.object == m && t.visible >= 0.5);
            present[m] += usize::from(is_present);
            for (k, operator) in [Operator::Colour, Operator::Features]
                .into_iter()
                .enumerate()
            {
                // A fresh frame per operator and model: each pays for its frame-wide work, as in a view that
                // runs only it.
                let mut frame = detector.frame(&scene.image).map_err(e)?;
                let outcome =
                    run_operator(detector, &mut frame, m, operator, &mut None, &mut None)?;
                count[k].add(is_present, outcome, frame.times.total_ms());
            }
        }
    }
    counts
        .iter()
        .zip(&present)
        .map(|(c, &p)| {
            let terms = SceneTerms {
                prior_present: (p as f64 + 1.0) / (scenes as f64 + 2.0),
                operators: [
                    OperatorModel::from_counts(&c[0], COLOUR_STRONG_ABOVE),
                    OperatorModel::from_counts(&c[1], FEATURES_STRONG_ABOVE),
                ]
                .map(|m| m.expect("every operator ran on every scene")),
                cost_per_ms: costs.per_ms,
                reward_correct: REWARD_CORRECT,
                penalty_false_present: PENALTY_FALSE_PRESENT,
                penalty_false_absent: costs.false_absent,
                discount: DISCOUNT,
            };
            ScenePomdp::solve(terms, Duration::from_secs(5)).map_err(|e| e.to_string())
        })
        .collect()
}

/// One line per model describing its measured terms.
pub fn describe(pomdps: &[ScenePomdp]) -> String {
    pomdps
        .iter()
        .zip(OBJECTS)
        .map(|(p, name)| {
            let t = p.terms();
            let op = |o: &OperatorModel| {
                format!(
                    "{:.1} ms, P(nothing/weak/strong | absent) {:.2}/{:.2}/{:.2}, | present {:.2}/{:.2}/{:.2}",
                    o.cost_ms,
                    o.given_absent[0],
                    o.given_absent[1],
                    o.given_absent[2],
                    o.given_present[0],
                    o.given_present[1],
                    o.given_present[2]
                )
            };
            format!(
                "  {name}: prior {:.2}; colour {}; features {}",
                t.prior_present,
                op(&t.operators[0]),
                op(&t.operators[1])
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Processes one frame with `method`; also returns how many operator runs it made.
pub fn process(
    detector: &Detector,
    pomdps: &[ScenePomdp],
    image: &opencv::core::Mat,
    method: Method,
) -> Result<(FrameResult, usize), String> {
    let e = |e: vision2d_cv::Error| e.to_string();
    let start = Instant::now();
    let mut frame = detector.frame(image).map_err(e)?;
    let mut models = Vec::with_capacity(pomdps.len());
    let mut runs = 0;
    for (m, pomdp) in pomdps.iter().enumerate() {
        let (mut features, mut blob) = (None, None);
        let mut ran = [false; 2];
        let mut episode: Episode = pomdp.episode();
        let p_present = loop {
            let operator = match method {
                Method::Pomdp => match episode.next() {
                    Step::Run(op) => op,
                    Step::Answer { p_present, .. } => break p_present,
                },
                Method::EveryOperator => match ran.iter().position(|r| !r) {
                    Some(k) => [Operator::Colour, Operator::Features][k],
                    None => break episode.p_present(),
                },
            };
            let outcome =
                run_operator(detector, &mut frame, m, operator, &mut features, &mut blob)?;
            ran[operator as usize] = true;
            episode.observe(operator, outcome);
            runs += 1;
        };
        let mut result = detector.fuse(m, features, blob).map_err(e)?;
        result.found = match result.found {
            Ok(located) if p_present >= 0.5 => Ok(located),
            Ok(_) => Err(format!("P(present) {p_present:.2}: answered absent")),
            Err(why) => Err(why),
        };
        models.push(result);
    }
    let mut times = frame.times;
    // Fusion and the policy's bookkeeping count as the verification stage.
    times.verify_ms += (start.elapsed().as_secs_f64() * 1e3 - times.total_ms()).max(0.0);
    Ok((
        FrameResult {
            keypoints: frame.keypoints(),
            models,
            times,
        },
        runs,
    ))
}
