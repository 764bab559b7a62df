//! `objsearch`: the command-line program. It only parses arguments and dispatches: the work is done by the
//! crate `experiments` (the papers' experiments and the benchmarks) and the `core/*` crates; each subcommand's
//! parsing lives in its own module. It links no C++: a subcommand over PCL, OpenCV or octomap is a separate
//! executable `objsearch-NAME` that `objsearch NAME` runs ([`external`]).
//!
//! Where code lives: `core/*` models, algorithms and simulators; `experiments/` scenarios, sweeps, tables,
//! plots and benchmarks; `cli/` (this crate) argument parsing and dispatch; `nodes/*` thin ROS wrappers;
//! `ffi/*` the C++ shims.

mod bench;
mod experiment;
mod external;
mod map;
mod pomdp;
mod problog;

use clap::{Parser, Subcommand};
use std::ffi::OsString;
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
    Bench(Box<bench::Bench>),
    /// Exact ProbLog 2 inference: prints what `problog FILE.pl` prints.
    Problog {
        /// The ProbLog program.
        file: std::path::PathBuf,
    },
    /// Solve POMDPs and evaluate policies.
    #[command(subcommand)]
    Pomdp(pomdp::PomdpCommand),
    /// Find a model point cloud in a scene (PCL 3D keypoints, correspondence grouping, ICP): poses and the
    /// time of every stage. Runs the program objsearch-perceive3d (built by `make build`); see its --help.
    #[command(disable_help_flag = true)]
    Perceive3d {
        /// The arguments of objsearch-perceive3d.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<OsString>,
    },
    /// 2D object detection over OpenCV (paper B's vs_vision): train object models from models/, detect them
    /// in images, benchmark beside ORB. Runs the program objsearch-vision2d (built by `make build`); see its
    /// --help.
    #[command(disable_help_flag = true)]
    Vision2d {
        /// The arguments of objsearch-vision2d.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<OsString>,
    },
    /// Any other NAME runs the program objsearch-NAME (beside objsearch, else on PATH) with the arguments.
    #[command(external_subcommand)]
    External(Vec<OsString>),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Map(cmd) => map::run(cmd),
        Command::Experiment(e) => experiment::run(e),
        Command::Bench(b) => bench::run(*b),
        Command::Problog { file } => problog::run(&file),
        Command::Pomdp(cmd) => pomdp::run(cmd),
        Command::Perceive3d { args } => Err(external::exec("perceive3d", &args, true)),
        Command::Vision2d { args } => Err(external::exec("vision2d", &args, true)),
        Command::External(words) => {
            let name = words[0].to_string_lossy().into_owned();
            Err(external::exec(&name, &words[1..], false))
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("objsearch: {message}");
            ExitCode::FAILURE
        }
    }
}
