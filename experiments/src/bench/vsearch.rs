//! `objsearch bench vsearch`: the speed targets of the grid visual search, each beside its peer.

use crate::grid::trial_seed;
use crate::output::progress;
use indicatif::ParallelProgressIterator;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::time::Instant;
use vsearch::trial::{Method, TrialSetup};
use vsearch::{
    select_action, train_baseline, Belief, ConvPolicy, DistanceField, Kernel, Observation,
    ObservationModel, Policy, SearchGrid, Selection, TabularPolicy, TrainConfig, Traversability,
    View,
};

/// Flags of `bench vsearch`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Side (cells) of the large grid for action selection and belief updates.
    #[arg(long, default_value_t = 500)]
    side: usize,
    /// Side of the small grid where the dense tabular policy (the peer of the convolution) still fits.
    #[arg(long, default_value_t = 40)]
    dense_side: usize,
    /// Repetitions of each timed operation (the median is reported).
    #[arg(long, default_value_t = 30)]
    reps: usize,
    /// Trials of the Fig. 4 point.
    #[arg(long, default_value_t = 1000)]
    trials: usize,
    /// The Fig. 4 point's budget (cells).
    #[arg(long, default_value_t = 80.0)]
    budget: f64,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

/// The median of `reps` timings of `f`, in milliseconds.
fn median_ms(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// A grid with about 10 % of its cells in random 1×3 obstacles.
fn cluttered(side: usize, seed: u64) -> Result<SearchGrid, String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut blocked = vec![false; side * side];
    for _ in 0..side * side / 30 {
        let (x, y) = (
            rng.gen_range(0..side),
            rng.gen_range(0..side.saturating_sub(2).max(1)),
        );
        for k in 0..3.min(side) {
            blocked[(y + k).min(side - 1) * side + x] = true;
        }
    }
    SearchGrid::from_blocked(side, side, blocked).map_err(|e| e.to_string())
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<(), String> {
    let model = ObservationModel::default();
    let threads = rayon::current_num_threads();
    println!("bench vsearch: release build, {threads} worker threads");
    let mut rows: Vec<(String, String, String, String)> = Vec::new();

    // 1. The 7x7 baseline policy.
    let grid7 = SearchGrid::open(7, 7).map_err(|e| e.to_string())?;
    eprintln!("training the 7x7 baseline policy…");
    let start = Instant::now();
    let (baseline, _) =
        train_baseline(&grid7, &model, &TrainConfig::default()).map_err(|e| e.to_string())?;
    let train_s = start.elapsed().as_secs_f64();
    rows.push((
        "7x7 baseline policy (policy gradient)".into(),
        format!("{train_s:.2} s"),
        "paper: a few hours".into(),
        format!("< 60 s (goal < 10 s): {}", pass(train_s < 60.0)),
    ));
    let kernel = Kernel::extract(&baseline, 5, true).map_err(|e| e.to_string())?;

    // 2. Action selection: convolution on the large grid; dense N×N on a small one, beside the convolution.
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let big = cluttered(args.side, args.seed)?;
    let cc_big = ConvPolicy::new(&kernel, &big).map_err(|e| e.to_string())?;
    let centre = big.free_cells().nth(big.free_count() / 2).unwrap_or(0);
    let belief_big =
        Belief::uniform_plus_gaussian(&big, centre, 20.0, 0.3).map_err(|e| e.to_string())?;
    let mut w = vec![0.0; big.len()];
    let argmax_ms = median_ms(args.reps, || {
        cc_big.action_weights(&belief_big, &mut w);
        std::hint::black_box(select_action(&w, Selection::Argmax, &mut rng));
    });
    let sample_ms = median_ms(args.reps, || {
        cc_big.action_weights(&belief_big, &mut w);
        std::hint::black_box(select_action(&w, Selection::Sample, &mut rng));
    });
    let small = cluttered(args.dense_side, args.seed)?;
    let cc_small = ConvPolicy::new(&kernel, &small).map_err(|e| e.to_string())?;
    let n = small.len();
    let mut dense_w = Vec::with_capacity(n * n);
    for s in 0..n {
        if small.is_blocked(s) {
            dense_w.extend(std::iter::repeat_n(0.0, n));
        } else {
            dense_w.extend(cc_small.layer(s));
        }
    }
    let dense = TabularPolicy::new(&small, dense_w).map_err(|e| e.to_string())?;
    let centre_small = small.free_cells().nth(small.free_count() / 2).unwrap_or(0);
    let belief_small =
        Belief::uniform_plus_gaussian(&small, centre_small, 3.0, 0.3).map_err(|e| e.to_string())?;
    let mut ws = vec![0.0; n];
    let dense_ms = median_ms(args.reps, || {
        dense.action_weights(&belief_small, &mut ws);
        std::hint::black_box(select_action(&ws, Selection::Argmax, &mut rng));
    });
    let conv_small_ms = median_ms(args.reps, || {
        cc_small.action_weights(&belief_small, &mut ws);
        std::hint::black_box(select_action(&ws, Selection::Argmax, &mut rng));
    });
    let s = args.side;
    rows.push((
        format!("CC action selection {s}x{s} (argmax)"),
        format!("{argmax_ms:.2} ms"),
        format!(
            "dense N×N on {d}x{d}: {dense_ms:.2} ms (CC there: {conv_small_ms:.3} ms); dense {s}x{s} would hold {:.1e} weights",
            ((s * s) as f64).powi(2),
            d = args.dense_side
        ),
        format!("< 10 ms: {}", pass(argmax_ms < 10.0)),
    ));
    rows.push((
        format!("CC action selection {s}x{s} (sample)"),
        format!("{sample_ms:.2} ms"),
        String::new(),
        format!("< 10 ms: {}", pass(sample_ms < 10.0)),
    ));

    // 3. Belief update on the large grid, beside the cell-by-cell Bayes rule.
    let free: Vec<usize> = big.free_cells().collect();
    let mut b = belief_big.clone();
    let update_ms = median_ms(args.reps, || {
        let cell = free[rng.gen_range(0..free.len())];
        b.update(&big, &model, View::at(cell), Observation::Absent);
    });
    let mut naive = belief_big.probs().to_vec();
    let naive_ms = median_ms(args.reps.min(5), || {
        let view = View::at(free[rng.gen_range(0..free.len())]);
        let mut z = 0.0;
        for (s, p) in naive.iter_mut().enumerate() {
            if *p > 0.0 {
                *p *= model.likelihood(&big, view, s, Observation::Absent);
                z += *p;
            }
        }
        naive.iter_mut().for_each(|p| *p /= z);
    });
    rows.push((
        format!("belief update {s}x{s} (Eq. 4)"),
        format!("{update_ms:.3} ms"),
        format!("cell-by-cell Eq. 3 + Bayes: {naive_ms:.2} ms"),
        format!("< 2 ms: {}", pass(update_ms < 2.0)),
    ));
    let trav = Traversability::from_search_grid(&big);
    let field_ms = median_ms(args.reps.min(5), || {
        std::hint::black_box(DistanceField::new(&trav, centre).ok());
    });
    rows.push((
        format!("distance field {s}x{s} (Dijkstra, 8-connected)"),
        format!("{field_ms:.1} ms"),
        "once per robot move".into(),
        String::new(),
    ));

    // 4. One Fig. 4 point: 1000 CC trials on 15x15.
    let setup = TrialSetup::open(15, &kernel, model).map_err(|e| e.to_string())?;
    let bar = progress(args.trials as u64, "Fig. 4 CC trials");
    let start = Instant::now();
    let results: Result<Vec<_>, String> = (0..args.trials)
        .into_par_iter()
        .progress_with(bar)
        .map(|t| {
            setup
                .run_trial(
                    Method::Cc,
                    &[args.budget],
                    trial_seed(args.seed, 1000, t as u64),
                    trial_seed(args.seed, 0, t as u64),
                )
                .map_err(|e| e.to_string())
        })
        .collect();
    let results = results?;
    let fig4_s = start.elapsed().as_secs_f64();
    let mean_err = results.iter().map(|r| r.error[0]).sum::<f64>() / results.len() as f64;
    rows.push((
        format!(
            "Fig. 4 point: {} CC trials, budget {}",
            args.trials, args.budget
        ),
        format!("{fig4_s:.2} s"),
        format!("mean error {mean_err:.3} cells"),
        format!("< 30 s on 2 cores: {}", pass(fig4_s < 30.0)),
    ));

    let width = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    for (what, ours, peer, target) in &rows {
        println!("{what:<width$}  {ours:>10}  {target:<28} {peer}");
    }
    Ok(())
}

fn pass(ok: bool) -> &'static str {
    if ok {
        "PASS"
    } else {
        "FAIL"
    }
}
