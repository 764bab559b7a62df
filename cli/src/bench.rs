//! `objsearch bench …`: benchmarks, each side by side with its reference.

use clap::Subcommand;

/// Benchmarks.
#[derive(Subcommand)]
pub enum BenchCommand {
    /// Time for our POMDP solver to reach SARSOP's 60-second lower bound on the standard models.
    Pomdp(crate::bench_pomdp::Args),
}

/// Runs a benchmark.
pub fn run(cmd: BenchCommand) -> Result<(), String> {
    match cmd {
        BenchCommand::Pomdp(args) => crate::bench_pomdp::run(args),
    }
}
