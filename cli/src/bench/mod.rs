//! `objsearch bench …`: speed benchmarks, one module each, every figure printed beside its peer.

mod team;
mod vsearch;

use clap::Subcommand;

/// The benchmarks.
#[derive(Subcommand)]
pub enum Bench {
    /// Grid visual search: baseline training, CC action selection, belief update, Fig. 4 trials.
    Vsearch(vsearch::Args),
    /// Multirobot search: 1000 trials of one Table 1 column per method.
    Team(team::Args),
}

/// Runs a benchmark.
pub fn run(bench: Bench) -> Result<(), String> {
    match bench {
        Bench::Vsearch(args) => vsearch::run(args),
        Bench::Team(args) => team::run(args),
    }
}
