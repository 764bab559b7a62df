//! `objsearch experiment cc-vs-baseline`: paper B Fig. 3. A baseline policy trained on a small map gives a
//! kernel; the convolutional (CC) policy it extends to a 7×7 map is compared with the 7×7 map's own baseline
//! policy: fraction of trials localising the target against policy invocations as a fraction of the states.

use super::{train_open_baseline, trial_seed, GridArgs};
use crate::chart::{self, Legend, LineChart, Scale, Series};
use crate::output::{create_out_dir, progress, write_csv};
use indicatif::ParallelProgressIterator;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::path::PathBuf;
use vsearch::stats::{holm, sign_test, tost_proportions, two_proportion_z_test, Tost};
use vsearch::{
    select_action, Belief, ConvPolicy, Kernel, ObservationModel, Policy, SearchGrid, Selection,
    View,
};

/// Flags of `experiment cc-vs-baseline`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    grid: GridArgs,
    /// Output folder for the CSV, PNG and the trained policies.
    #[arg(long, default_value = "results/cc-vs-baseline")]
    out: PathBuf,
    /// Side of the map the CC policy is evaluated on (and whose baseline it is compared with).
    #[arg(long, default_value_t = 7)]
    side: usize,
    /// Side of the small map the kernel is extracted from.
    #[arg(long, default_value_t = 5)]
    small_side: usize,
    /// Kernel side (odd).
    #[arg(long, default_value_t = 3)]
    kernel: usize,
    /// Do not average the kernel over its four 90° rotations.
    #[arg(long)]
    no_rotations: bool,
    /// Take the heaviest action instead of sampling the stochastic policies.
    #[arg(long)]
    argmax: bool,
    /// Significance level of the per-point tests (Holm-corrected difference tests, and each one-sided test
    /// of the equivalence tests).
    #[arg(long, default_value_t = 0.05)]
    alpha: f64,
    /// Equivalence margin of the two one-sided tests (TOST), in fractions (0.03 = ±3 percentage points).
    #[arg(long, default_value_t = 0.03)]
    margin: f64,
}

/// The fractions of the number of states at which accuracy is measured.
const FRACTIONS: [f64; 10] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];

/// Runs the experiment.
pub fn run(args: Args) -> Result<(), String> {
    let GridArgs {
        trials,
        seed,
        sensor,
        train,
    } = &args.grid;
    let (trials, seed) = (*trials, *seed);
    if trials < 2 {
        return Err("--trials must be at least 2".into());
    }
    let model = sensor.model()?;
    create_out_dir(&args.out)?;
    let config = train.config(seed);
    let (small, small_secs) = train_open_baseline(args.small_side, &model, &config, &args.out)?;
    let kernel =
        Kernel::extract(&small, args.kernel, !args.no_rotations).map_err(|e| e.to_string())?;
    let grid = SearchGrid::open(args.side, args.side).map_err(|e| e.to_string())?;
    let cc = ConvPolicy::new(&kernel, &grid).map_err(|e| e.to_string())?;
    let (baseline, big_secs) = train_open_baseline(args.side, &model, &config, &args.out)?;
    let n = grid.free_count();
    let checkpoints: Vec<usize> = FRACTIONS
        .iter()
        .map(|f| ((f * n as f64).round() as usize).max(1))
        .collect();
    let selection = if args.argmax {
        Selection::Argmax
    } else {
        Selection::Sample
    };
    let policies: [(&str, &dyn Policy); 2] = [("baseline", &baseline), ("CC", &cc)];
    let mut hits = Vec::new();
    for (stream, (name, policy)) in policies.iter().enumerate() {
        let bar = progress(trials as u64, &format!("{name} trials"));
        let per_trial: Vec<Vec<bool>> = (0..trials)
            .into_par_iter()
            .progress_with(bar)
            .map(|t| {
                let seed = trial_seed(seed, stream as u64, t as u64);
                run_trial(&grid, &model, *policy, selection, &checkpoints, seed)
            })
            .collect();
        let counts: Vec<usize> = (0..checkpoints.len())
            .map(|k| per_trial.iter().filter(|r| r[k]).count())
            .collect();
        hits.push(counts);
    }
    let tests: Vec<(f64, f64)> = (0..checkpoints.len())
        .map(|k| two_proportion_z_test(hits[0][k], hits[1][k], trials))
        .collect();
    let p_holm = holm(&tests.iter().map(|t| t.1).collect::<Vec<_>>());
    // Equivalence, CC − baseline within ±margin, by two one-sided tests at every point (independent trials:
    // the two policies draw from different streams).
    let equivalence: Vec<Tost> = (0..checkpoints.len())
        .map(|k| tost_proportions(hits[1][k], trials, hits[0][k], trials, args.margin))
        .collect();
    println!(
        "Fig. 3: CC policy (kernel {k}x{k} from the {s}x{s} baseline) vs the {b}x{b} baseline, {trials} trials per policy",
        k = args.kernel,
        s = args.small_side,
        b = args.side
    );
    println!(
        "baseline training: {small_secs:.1} s ({s}x{s}), {big_secs:.1} s ({b}x{b}); paper: a few hours for 7x7",
        s = args.small_side,
        b = args.side
    );
    println!(
        "{:>8} {:>6} {:>9} {:>9} {:>8} {:>7} {:>8} {:>8} {:>8} {:>6}",
        "fraction", "calls", "baseline", "CC", "diff", "z", "p", "p_holm", "p_tost", "equiv"
    );
    let mut rows = Vec::new();
    for (k, &f) in FRACTIONS.iter().enumerate() {
        let (a, c) = (
            hits[0][k] as f64 / trials as f64,
            hits[1][k] as f64 / trials as f64,
        );
        let (z, p) = tests[k];
        let t = &equivalence[k];
        println!(
            "{f:>8.1} {:>6} {a:>9.3} {c:>9.3} {:>+8.3} {z:>7.2} {p:>8.3} {:>8.3} {:>8.3} {:>6}",
            checkpoints[k],
            c - a,
            p_holm[k],
            t.p(),
            if t.equivalent(args.alpha) {
                "yes"
            } else {
                "no"
            }
        );
        rows.push(vec![
            format!("{f}"),
            checkpoints[k].to_string(),
            format!("{a:.4}"),
            format!("{c:.4}"),
            format!("{z:.4}"),
            format!("{p:.5}"),
            format!("{:.5}", p_holm[k]),
            format!("{:.5}", t.p()),
        ]);
    }
    let significant = p_holm.iter().filter(|&&p| p < args.alpha).count();
    println!(
        "difference tests (two-proportion z, Holm-corrected) over {} points: {significant} significant at alpha = {} \
         (not rejecting a difference does not show equivalence)",
        FRACTIONS.len(),
        args.alpha
    );
    let shown = equivalence
        .iter()
        .filter(|t| t.equivalent(args.alpha))
        .count();
    println!(
        "equivalence (TOST, margin ±{:.1} percentage points, each one-sided test at alpha = {}): shown at {shown} of {} points; {}",
        100.0 * args.margin,
        args.alpha,
        FRACTIONS.len(),
        if shown == FRACTIONS.len() {
            "equivalence IS shown at every point".to_string()
        } else {
            format!("equivalence is NOT shown at {} point(s)", FRACTIONS.len() - shown)
        }
    );
    let above = (0..checkpoints.len())
        .filter(|&k| hits[1][k] > hits[0][k])
        .count();
    let below = (0..checkpoints.len())
        .filter(|&k| hits[1][k] < hits[0][k])
        .count();
    println!(
        "sign test across points: CC above the baseline at {above}, below at {below} (ties left out), two-sided p = {:.3}",
        sign_test(above, below)
    );
    write_csv(
        &args.out.join("fig3.csv"),
        &[
            "fraction",
            "invocations",
            "baseline_accuracy",
            "cc_accuracy",
            "z",
            "p",
            "p_holm",
            "p_tost",
        ],
        &rows,
    )?;
    let series = |i: usize, label: &str| Series {
        label: label.to_string(),
        points: FRACTIONS
            .iter()
            .enumerate()
            .map(|(k, &f)| (f, hits[i][k] as f64 / trials as f64))
            .collect(),
    };
    let png = args.out.join("fig3.png");
    let title = format!(
        "Fig. 3: CC ({k}x{k} kernel) vs baseline, {b}x{b} map, {trials} trials",
        k = args.kernel,
        b = args.side
    );
    chart::line_chart(
        &png,
        &LineChart {
            title: &title,
            x_label: "policy invocations / number of states",
            y_label: "fraction of trials localising the target",
            scale: Scale::Linear,
            legend: Legend::LowerRight,
        },
        &[
            series(0, &format!("baseline {b}x{b}", b = args.side)),
            series(1, &format!("CC from {s}x{s}", s = args.small_side)),
        ],
    )?;
    println!(
        "wrote {} and {}",
        args.out.join("fig3.csv").display(),
        png.display()
    );
    Ok(())
}

/// One trial: uniform prior, target in a random free cell; after each checkpoint's number of invocations,
/// whether the most probable cell is the target's.
fn run_trial(
    grid: &SearchGrid,
    model: &ObservationModel,
    policy: &dyn Policy,
    selection: Selection,
    checkpoints: &[usize],
    seed: u64,
) -> Vec<bool> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let free: Vec<usize> = grid.free_cells().collect();
    let target = free[rng.gen_range(0..free.len())];
    let mut belief = Belief::uniform(grid);
    let mut weights = vec![0.0; grid.len()];
    let mut out = Vec::with_capacity(checkpoints.len());
    let last = checkpoints.iter().copied().max().unwrap_or(0);
    for step in 1..=last {
        policy.action_weights(&belief, &mut weights);
        let cell = select_action(&weights, selection, &mut rng).unwrap_or(free[0]);
        let view = View::at(cell);
        let obs = model.sample(grid, view, target, &mut rng);
        belief.update(grid, model, view, obs);
        for &c in checkpoints {
            if c == step {
                out.push(belief.argmax() == target);
            }
        }
    }
    out
}
