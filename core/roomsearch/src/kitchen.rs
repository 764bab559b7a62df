//! Paper A's kitchen experiments A–D (§IV, Fig. 7): two consecutive runs each, the knowledge base saved to
//! disk after each run and loaded again for the next one, and the acceptance checks of each experiment.

use std::path::Path;

use semanticmap::KnowledgeBase;
use serde::Serialize;

use crate::model::PlannerConfig;
use crate::search::{run_room, PlanCache, RunRecord};
use crate::world::World;
use crate::Error;

/// The room of the kitchen map.
pub const KITCHEN: &str = "kitchen";

/// One of the paper's four kitchen experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum KitchenExperiment {
    /// Cereal and coke on Table 1.
    A,
    /// Both on Table 2.
    B,
    /// Cereal on Table 1, coke absent.
    C,
    /// Cereal on Table 1; coke on Table 2 in run 1, moved to Table 1 for run 2.
    D,
}

impl KitchenExperiment {
    /// All four, in order.
    pub const ALL: [KitchenExperiment; 4] = [Self::A, Self::B, Self::C, Self::D];

    /// The experiment's letter.
    pub fn name(self) -> &'static str {
        match self {
            Self::A => "A",
            Self::B => "B",
            Self::C => "C",
            Self::D => "D",
        }
    }

    /// Ground truth of run `run` (0-based): (object, place or `None`).
    pub fn truth(self, run: usize) -> Vec<(&'static str, Option<&'static str>)> {
        match (self, run) {
            (Self::A, _) => vec![("cereal", Some("table_1")), ("coke", Some("table_1"))],
            (Self::B, _) => vec![("cereal", Some("table_2")), ("coke", Some("table_2"))],
            (Self::C, _) => vec![("cereal", Some("table_1")), ("coke", None)],
            (Self::D, 0) => vec![("cereal", Some("table_1")), ("coke", Some("table_2"))],
            (Self::D, _) => vec![("cereal", Some("table_1")), ("coke", Some("table_1"))],
        }
    }

    /// The experiment's staged occlusions, (viewpoint, hidden object), the same in both runs: the scenes the
    /// paper reports. In Exp. A the coke stands behind the cereal box seen from the entrance side ("at
    /// Table 1 it first detects only the cereal box and then moves to the opposite side of the table,
    /// predicting a possible occlusion that indeed is happening"); the paper reports no occlusion in the
    /// others. The robot does not know the scene: its model has the map's occlusion prior only.
    pub fn occlusions(self) -> &'static [(&'static str, &'static str)] {
        match self {
            Self::A => &[("table_1_south", "coke")],
            Self::B | Self::C | Self::D => &[],
        }
    }
}

/// Settings of an experiment.
#[derive(Clone, Debug)]
pub struct ExperimentConfig {
    /// The planner's constants.
    pub planner: PlannerConfig,
    /// Time between the two runs on the knowledge base's clock (ages run 1's evidence).
    pub run_interval: i64,
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        ExperimentConfig {
            planner: PlannerConfig::default(),
            run_interval: 10,
        }
    }
}

/// What an experiment did.
#[derive(Clone, Debug, Serialize)]
pub struct ExperimentRecord {
    /// The experiment.
    pub experiment: KitchenExperiment,
    /// The world's seed.
    pub seed: u64,
    /// The two runs.
    pub runs: Vec<RunRecord>,
    /// Per run: the largest difference between the map's posterior after the run (joint over the object
    /// locations) and the controller's final belief. Zero up to rounding: the map and the POMDP agree.
    pub map_vs_controller: Vec<f64>,
    /// The acceptance checks: (what, passed).
    pub checks: Vec<(String, bool)>,
}

/// One run of experiment `exp` (`run` = 0 or 1): run 0 starts a fresh knowledge base from `map_program`,
/// run 1 loads the one run 0 saved at `kb_path` (so it can be a second process). The run searches the
/// kitchen of its ground truth and saves the knowledge base again. Returns the run and the largest
/// difference between the map's posterior after the run and the controller's final belief.
pub fn run_once(
    exp: KitchenExperiment,
    map_program: &str,
    seed: u64,
    run: usize,
    kb_path: &Path,
    cfg: &ExperimentConfig,
    cache: &PlanCache,
) -> Result<(RunRecord, f64), Error> {
    let mut kb = if run == 0 {
        KnowledgeBase::from_program(map_program)?
    } else {
        KnowledgeBase::load(kb_path)?
    };
    kb.set_now(run as i64 * cfg.run_interval)?;
    // The detector noise of each run has its own seed, so a run does not depend on the process that ran
    // the others; the occlusions are the experiment's staged scene.
    let mut world = World::new(
        &exp.truth(run),
        seed.wrapping_mul(2).wrapping_add(run as u64),
    )
    .with_staged_occlusions(exp.occlusions());
    let (record, joint) = run_room(&mut kb, KITCHEN, &mut world, &cfg.planner, cache)?;
    let map = kb.joint_location_posterior(KITCHEN, &record.objects, &record.locations, kb.now())?;
    let gap = map
        .iter()
        .zip(&joint)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    kb.save(kb_path)?;
    Ok((record, gap))
}

/// Runs experiment `exp`: both runs, the knowledge base saved to `kb_path` after each and loaded from there
/// by the next. Policies are shared through `cache`.
pub fn run_experiment(
    exp: KitchenExperiment,
    map_program: &str,
    seed: u64,
    kb_path: &Path,
    cfg: &ExperimentConfig,
    cache: &PlanCache,
) -> Result<ExperimentRecord, Error> {
    let mut runs = Vec::new();
    let mut agreement = Vec::new();
    for run in 0..2 {
        let (record, gap) = run_once(exp, map_program, seed, run, kb_path, cfg, cache)?;
        runs.push(record);
        agreement.push(gap);
    }
    let checks = acceptance(exp, &runs);
    Ok(ExperimentRecord {
        experiment: exp,
        seed,
        runs,
        map_vs_controller: agreement,
        checks,
    })
}

/// The acceptance checks for one experiment's two runs.
pub fn acceptance(exp: KitchenExperiment, runs: &[RunRecord]) -> Vec<(String, bool)> {
    let (r1, r2) = (&runs[0], &runs[1]);
    let fewer = (
        "run 2 takes fewer steps than run 1".to_string(),
        r2.steps.len() < r1.steps.len(),
    );
    match exp {
        KitchenExperiment::A => vec![
            (
                "run 1 visits both sides of table_1".into(),
                r1.path.iter().any(|w| w == "table_1_south")
                    && r1.path.iter().any(|w| w == "table_1_north"),
            ),
            fewer,
        ],
        KitchenExperiment::B => vec![
            (
                "run 2 goes to table_2 first".into(),
                r2.path
                    .iter()
                    .find(|w| w.starts_with("table_"))
                    .is_some_and(|w| w.starts_with("table_2")),
            ),
            fewer,
        ],
        KitchenExperiment::C => vec![
            (
                "run 1 ends with P(coke = none) > 0.9".into(),
                r1.final_probability("coke", "none") > 0.9,
            ),
            (
                "run 1 ends with P(cereal = table_1) > 0.9".into(),
                r1.final_probability("cereal", "table_1") > 0.9,
            ),
            fewer,
        ],
        KitchenExperiment::D => vec![
            (
                "run 1 ends with P(coke = table_2) > 0.9".into(),
                r1.final_probability("coke", "table_2") > 0.9,
            ),
            (
                "run 2 ends with P(coke = table_1) > 0.9".into(),
                r2.final_probability("coke", "table_1") > 0.9,
            ),
        ],
    }
}
