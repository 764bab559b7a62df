//! `objsearch experiment …`: the papers' experiments, one module each.

mod cc_vs_baseline;
pub(crate) mod cc_vs_heuristic;
mod house;
mod kitchen;
mod plot;
pub(crate) mod vs_common;

use clap::Subcommand;

/// The experiments.
#[derive(Subcommand)]
pub enum Experiment {
    /// Paper B Fig. 3: convolutional policy vs the baseline policy on a 7x7 map.
    CcVsBaseline(Box<cc_vs_baseline::Args>),
    /// Paper B Fig. 4: convolutional policy vs greedy and random search on a 15x15 map.
    CcVsHeuristic(Box<cc_vs_heuristic::Args>),
    /// Paper A §IV: the kitchen experiments A–D (semantic map + POMDP-IR, two runs each).
    Kitchen(Box<kitchen::Args>),
    /// Beyond paper A: a house, one POMDP-IR per room ranked by the semantic map vs one flat POMDP.
    House(Box<house::Args>),
}

/// Runs an experiment.
pub fn run(experiment: Experiment) -> Result<(), String> {
    match experiment {
        Experiment::CcVsBaseline(args) => cc_vs_baseline::run(*args),
        Experiment::CcVsHeuristic(args) => cc_vs_heuristic::run(*args),
        Experiment::Kitchen(args) => kitchen::run(*args),
        Experiment::House(args) => house::run(*args),
    }
}
