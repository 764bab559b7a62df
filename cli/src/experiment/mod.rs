//! `objsearch experiment …`: the papers' experiments, one module each.

mod house;
mod kitchen;
mod plot;

use clap::Subcommand;

/// The experiments.
#[derive(Subcommand)]
pub enum Experiment {
    /// Paper A §IV: the kitchen experiments A–D (semantic map + POMDP-IR, two runs each).
    Kitchen(Box<kitchen::Args>),
    /// Beyond paper A: a house, one POMDP-IR per room ranked by the semantic map vs one flat POMDP.
    House(Box<house::Args>),
}

/// Runs an experiment.
pub fn run(experiment: Experiment) -> Result<(), String> {
    match experiment {
        Experiment::Kitchen(args) => kitchen::run(*args),
        Experiment::House(args) => house::run(*args),
    }
}
