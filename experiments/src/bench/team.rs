//! `objsearch bench team`: 1000 trials of one Table 1 column (2 robots, 2 targets, 15×15, to a normalised
//! covered distance), for each method side by side.

use crate::output::create_out_dir;
use crate::team::table1;
use crate::team::{run_point, Baseline, TeamArgs};
use std::path::PathBuf;
use team::Method;

/// Flags of `bench team`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The Table 1 column: normalised covered distance.
    #[arg(long, default_value_t = 2.0)]
    distance: f64,
    /// Folder for the trained baseline.
    #[arg(long, default_value = "results/bench-team")]
    out: PathBuf,
    #[command(flatten)]
    team: TeamArgs,
}

/// Runs the benchmark.
pub fn run(mut args: Args) -> Result<(), String> {
    create_out_dir(&args.out)?;
    args.team.decoys.get_or_insert(team::TABLE1_DECOYS);
    let trials = args.team.trials_or(1000);
    let baseline = Baseline::train(&args.team, &args.out)?;
    let world = baseline.open_world(15)?;
    let threads = rayon::current_num_threads();
    println!(
        "bench team: release build, {threads} worker threads, {trials} trials of the Table 1 column {} (target: < 60 s)",
        args.distance
    );
    println!(
        "{:<10} {:>9} {:>10} {:>9}",
        "method", "seconds", "ms/trial", "accuracy"
    );
    for (m, method) in Method::ALL.into_iter().enumerate() {
        let config = args.team.config(method, 2, 2, vec![args.distance])?;
        let (summary, secs) =
            run_point(&world, &config, None, trials, args.team.seed, method.name())?;
        let paper = table1::DISTANCES
            .iter()
            .position(|&d| d == args.distance)
            .map_or(String::new(), |k| {
                format!(" (paper {:.3})", table1::PAPER[m][k])
            });
        println!(
            "{:<10} {secs:>9.2} {:>10.2} {:>9.3}{paper}",
            method.name(),
            secs * 1e3 / trials as f64,
            summary.accuracy[0]
        );
    }
    Ok(())
}
