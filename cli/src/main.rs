//! `objsearch`: the command-line program. Each subcommand lives in its own module.

mod bench;
mod detect2d;
mod experiment;
mod map;
#[cfg(feature = "pcl")]
mod perceive3d;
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
    /// Run one of the papers' experiments: prints a table, writes CSV and PNG.
    #[command(subcommand)]
    Experiment(experiment::Experiment),
    /// Speed benchmarks, each side by side with its peer.
    #[command(subcommand)]
    Bench(bench::Bench),
    /// Exact ProbLog 2 inference: prints what `problog FILE.pl` prints.
    Problog {
        /// The ProbLog program.
        file: std::path::PathBuf,
    },
    /// Solve POMDPs and evaluate policies.
    #[command(subcommand)]
    Pomdp(pomdp::PomdpCommand),
    /// Find a model point cloud in a scene (PCL 3D keypoints, correspondence grouping, ICP): poses and the
    /// time of every stage.
    #[cfg(feature = "pcl")]
    Perceive3d(perceive3d::Perceive3d),
    /// Find an object image in a scene image (BRIEF keypoints, RANSAC homography); optionally draw it.
    Detect2d(detect2d::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Map(cmd) => map::run(cmd),
        Command::Experiment(e) => experiment::run(e),
        Command::Bench(b) => bench::run(b),
        Command::Problog { file } => problog::run(&file),
        Command::Pomdp(cmd) => pomdp::run(cmd),
        #[cfg(feature = "pcl")]
        Command::Perceive3d(args) => perceive3d::run(&args),
        Command::Detect2d(args) => detect2d::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("objsearch: {message}");
            ExitCode::FAILURE
        }
    }
}
