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
    /// Significance level of the per-point tests (after Holm's correction).
    #[arg(long, default_value_t = 0.05)]
    alpha: f64,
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
        "{:>8} {:>6} {:>9} {:>9} {:>8} {:>7} {:>8} {:>8}",
        "fraction", "calls", "baseline", "CC", "diff", "z", "p", "p_holm"
    );
    let mut rows = Vec::new();
    for (k, &f) in FRACTIONS.iter().enumerate() {
        let (a, c) = (
            hits[0][k] as f64 / trials as f64,
            hits[1][k] as f64 / trials as f64,
        );
        let (z, p) = tests[k];
        println!(
            "{f:>8.1} {:>6} {a:>9.3} {c:>9.3} {:>+8.3} {z:>7.2} {p:>8.3} {:>8.3}",
            checkpoints[k],
            c - a,
            p_holm[k]
        );
        rows.push(vec![
            format!("{f}"),
            checkpoints[k].to_string(),
            format!("{a:.4}"),
            format!("{c:.4}"),
            format!("{z:.4}"),
            format!("{p:.5}"),
            format!("{:.5}", p_holm[k]),
        ]);
    }
    let significant = p_holm.iter().filter(|&&p| p < args.alpha).count();
    println!(
        "two-proportion z-tests with Holm's correction over {} points: {significant} significant at alpha = {} ({})",
        FRACTIONS.len(),
        args.alpha,
        if significant == 0 {
            "no statistically significant difference, as in the paper"
        } else {
            "the curves differ"
        }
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

/// The two-sided two-proportion z-test (pooled) of `a` and `b` successes out of `n` trials each: (z, p).
fn two_proportion_z_test(a: usize, b: usize, n: usize) -> (f64, f64) {
    let (pa, pb) = (a as f64 / n as f64, b as f64 / n as f64);
    let pooled = (a + b) as f64 / (2 * n) as f64;
    let se = (pooled * (1.0 - pooled) * 2.0 / n as f64).sqrt();
    if se == 0.0 {
        return (0.0, 1.0);
    }
    let z = (pb - pa) / se;
    (z, erfc(z.abs() / std::f64::consts::SQRT_2))
}

/// Holm's step-down adjustment of `p` values (same order as given).
fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut adjusted = vec![0.0; m];
    let mut running: f64 = 0.0;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p[i]).min(1.0));
        adjusted[i] = running;
    }
    adjusted
}

/// The complementary error function (Numerical Recipes' Chebyshev fit, relative error < 1.2e-7).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn z_test_and_holm_match_known_values() {
        // 500/1000 vs 550/1000: z = 0.05 / sqrt(0.525 * 0.475 * 0.002) = 2.2396, p = 0.0251.
        let (z, p) = two_proportion_z_test(500, 550, 1000);
        assert!((z - 2.2396).abs() < 1e-3, "{z}");
        assert!((p - 0.02512).abs() < 1e-4, "{p}");
        assert!((erfc(0.0) - 1.0).abs() < 1e-7);
        let adj = holm(&[0.01, 0.04, 0.03]);
        assert!((adj[0] - 0.03).abs() < 1e-12);
        assert!((adj[2] - 0.06).abs() < 1e-12);
        assert!((adj[1] - 0.06).abs() < 1e-12);
    }
}
