//! `objsearch experiment …`: the papers' experiments, one module each.

mod cc_vs_baseline;
pub(crate) mod cc_vs_heuristic;
mod house;
mod kitchen;
mod office;
mod plot;
pub(crate) mod team_common;
mod team_fig5;
pub(crate) mod team_fig6;
pub(crate) mod team_table1;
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
    /// Paper B Table 1: two robots, two targets, 15x15: Random, Heuristic, Proposed.
    TeamTable1(Box<team_table1::Args>),
    /// Paper B Fig. 5: team sizes, prior bias, CSR, map sizes.
    TeamFig5(Box<team_fig5::Args>),
    /// Paper B Fig. 6: visit heat maps of two robots on a 20x20 map with obstacles.
    TeamFig6(Box<team_fig6::Args>),
    /// Paper B Fig. 8: one robot searches a department floor (maps/office_floor) while doors close.
    Office(Box<office::Args>),
}

/// Runs an experiment.
pub fn run(experiment: Experiment) -> Result<(), String> {
    match experiment {
        Experiment::CcVsBaseline(args) => cc_vs_baseline::run(*args),
        Experiment::CcVsHeuristic(args) => cc_vs_heuristic::run(*args),
        Experiment::Kitchen(args) => kitchen::run(*args),
        Experiment::House(args) => house::run(*args),
        Experiment::TeamTable1(args) => team_table1::run(*args),
        Experiment::TeamFig5(args) => team_fig5::run(*args),
        Experiment::TeamFig6(args) => team_fig6::run(*args),
        Experiment::Office(args) => office::run(*args),
    }
}
