//! `objsearch bench …`: benchmarks, each run side by side with its peer.

pub mod problog;

use clap::Subcommand;

/// Benchmarks.
#[derive(Subcommand)]
pub enum Bench {
    /// Our ProbLog engine vs ProbLog 2.3.0 on the paper's program and semantic-map programs.
    Problog(problog::Args),
}

/// Runs a benchmark.
pub fn run(cmd: Bench) -> Result<(), String> {
    match cmd {
        Bench::Problog(args) => problog::run(args),
    }
}
