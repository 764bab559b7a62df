//! `objsearch experiment …`: the papers' experiments (crate `experiments`), one subcommand each.

use clap::Subcommand;
use experiments::{grid, room, team};

/// The experiments.
#[derive(Subcommand)]
pub enum Experiment {
    /// Paper B Fig. 3: convolutional policy vs the baseline policy on a 7x7 map.
    CcVsBaseline(Box<grid::cc_vs_baseline::Args>),
    /// Paper B Fig. 4: convolutional policy vs greedy and random search on a 15x15 map.
    CcVsHeuristic(Box<grid::cc_vs_heuristic::Args>),
    /// Paper A §IV: the kitchen experiments A–D (semantic map + POMDP-IR, two runs each).
    Kitchen(Box<room::kitchen::Args>),
    /// Beyond paper A: a house, one POMDP-IR per room ranked by the semantic map vs one flat POMDP.
    House(Box<room::house::Args>),
    /// Paper B Table 1: two robots, two targets, 15x15: Random, Heuristic, Proposed.
    TeamTable1(Box<team::table1::Args>),
    /// Paper B Fig. 5: team sizes, prior bias, CSR, map sizes.
    TeamFig5(Box<team::fig5::Args>),
    /// Paper B Fig. 6: visit heat maps of two robots on a 20x20 map with obstacles.
    TeamFig6(Box<team::fig6::Args>),
    /// Paper B Fig. 8: one robot searches a department floor (maps/office_floor) while doors close.
    Office(Box<team::office::Args>),
}

/// Runs an experiment.
pub fn run(experiment: Experiment) -> Result<(), String> {
    match experiment {
        Experiment::CcVsBaseline(args) => grid::cc_vs_baseline::run(*args),
        Experiment::CcVsHeuristic(args) => grid::cc_vs_heuristic::run(*args),
        Experiment::Kitchen(args) => room::kitchen::run(*args),
        Experiment::House(args) => room::house::run(*args),
        Experiment::TeamTable1(args) => team::table1::run(*args),
        Experiment::TeamFig5(args) => team::fig5::run(*args),
        Experiment::TeamFig6(args) => team::fig6::run(*args),
        Experiment::Office(args) => team::office::run(*args),
    }
}
