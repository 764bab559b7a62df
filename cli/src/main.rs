//! `objsearch`: the command-line program. Each subcommand lives in its own module.

mod bench;
mod bench_pomdp;
mod experiment;
mod map;
mod pomdp;
mod problog;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// objsearch: object search for mobile robots, offline tools.
#[derive(Parser)]
#[command(name = "objsearch", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Inspect map_server maps (YAML + PGM).
    #[command(subcommand)]
    Map(map::MapCommand),
    /// Exact ProbLog 2 inference: prints what `problog FILE.pl` prints.
    Problog {
        /// The ProbLog program.
        file: std::path::PathBuf,
    },
    /// Solve POMDPs and evaluate policies.
    #[command(subcommand)]
    Pomdp(pomdp::PomdpCommand),
    /// Run one of the papers' experiments: prints a table, writes JSON and PNG.
    #[command(subcommand)]
    Experiment(experiment::Experiment),
    /// Benchmarks, side by side with their references.
    #[command(subcommand)]
    Bench(bench::BenchCommand),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Map(cmd) => map::run(cmd),
        Command::Problog { file } => problog::run(&file),
        Command::Pomdp(cmd) => pomdp::run(cmd),
        Command::Bench(cmd) => bench::run(cmd),
        Command::Experiment(e) => experiment::run(e),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("objsearch: {message}");
            ExitCode::FAILURE
        }
    }
}
