//! `objsearch bench …`: the speed benchmarks (crate `experiments`, module `bench`), one subcommand each.

use clap::Subcommand;
use experiments::bench::{octomap, pomdp, problog, rgbd, team, vsearch};
use std::ffi::OsString;

/// The benchmarks.
#[derive(Subcommand)]
pub enum Bench {
    /// Grid visual search: baseline training, CC action selection, belief update, Fig. 4 trials.
    Vsearch(vsearch::Args),
    /// Our ProbLog engine vs ProbLog 2.3.0 on the paper's program and semantic-map programs.
    Problog(problog::Args),
    /// Time for our POMDP solver to reach SARSOP's 60-second lower bound on the standard models.
    Pomdp(pomdp::Args),
    /// Multirobot search: 1000 trials of one Table 1 column per method.
    Team(Box<team::Args>),
    /// The simulated RGB-D camera and laser: frames per second of 640×480 RGB-D on one core.
    Rgbd(rgbd::Args),
    /// 2D detection over OpenCV: our BRIEF detector beside OpenCV's ORB on the opencv-doc photos and rendered
    /// scenes. Runs `objsearch-vision2d bench` (built by `make build`); see `objsearch vision2d bench --help`.
    #[command(disable_help_flag = true)]
    Vision2d {
        /// The arguments of `objsearch-vision2d bench`.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<OsString>,
    },
    /// The mapper's OctoMap insertion of a 640×480 cloud beside octomap's own, and the office floor's projection.
    Octomap(octomap::Args),
}

/// Runs a benchmark.
pub fn run(bench: Bench) -> Result<(), String> {
    match bench {
        Bench::Vsearch(args) => vsearch::run(args),
        Bench::Problog(args) => problog::run(args),
        Bench::Pomdp(args) => pomdp::run(args),
        Bench::Team(args) => team::run(*args),
        Bench::Rgbd(args) => rgbd::run(args),
        Bench::Vision2d { args } => {
            let mut all = vec![OsString::from("bench")];
            all.extend(args);
            Err(crate::external::exec("vision2d", &all, true))
        }
        Bench::Octomap(args) => octomap::run(args),
    }
}
