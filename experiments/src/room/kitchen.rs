//! `objsearch experiment kitchen`: paper A's experiments A–D (§IV, Fig. 7).

use std::path::PathBuf;
use std::time::Instant;

use rayon::prelude::*;
use roomsearch::kitchen::{
    run_experiment, run_once, ExperimentConfig, ExperimentRecord, KitchenExperiment,
};
use roomsearch::PlanCache;

use super::RoomArgs;
use crate::chart;
use crate::output::{create_out_dir, write_json};

/// Which experiment.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Which {
    /// Cereal and coke on Table 1.
    A,
    /// Both on Table 2.
    B,
    /// Cereal on Table 1, coke absent.
    C,
    /// Coke moves from Table 2 to Table 1 between the runs.
    D,
    /// All four.
    All,
}

/// Arguments of `objsearch experiment kitchen`.
#[derive(clap::Args)]
pub struct Args {
    /// The experiment.
    #[arg(long, value_enum, ignore_case = true, default_value = "all")]
    exp: Which,
    /// Run only this run (1 or 2) of one experiment: run 1 starts from the map, run 2 continues from the
    /// knowledge base run 1 saved in --out (e.g. in a second process).
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=2), conflicts_with = "seeds")]
    run: Option<u8>,
    /// Run this many seeds from --seed on and print the acceptance summary instead of the per-step trace.
    #[arg(long)]
    seeds: Option<u64>,
    /// Output directory (knowledge bases, PNG, JSON).
    #[arg(long, default_value = "out/kitchen")]
    out: PathBuf,
    /// The kitchen's semantic map.
    #[arg(long, default_value = "maps/kitchen.pl")]
    map: PathBuf,
    /// POMDP-IR belief threshold β.
    #[arg(long, default_value_t = 0.9)]
    beta: f64,
    /// Time between the two runs on the knowledge base's clock.
    #[arg(long, default_value_t = ExperimentConfig::default().run_interval)]
    interval: i64,
    /// POMDP discount factor γ.
    #[arg(long, default_value_t = roomsearch::PlannerConfig::default().discount)]
    discount: f64,
    /// Safety cap on one room solve, CPU seconds (solves normally stop at the target gap).
    #[arg(long, default_value_t = roomsearch::PlannerConfig::default().solve_timeout)]
    solve_timeout: f64,
    /// A room solve stops after this many sampling trials.
    #[arg(long, default_value_t = roomsearch::PlannerConfig::default().max_trials)]
    max_trials: usize,
    #[command(flatten)]
    room: RoomArgs,
}

/// Runs the experiment(s).
pub fn run(args: Args) -> Result<(), String> {
    let map = semanticmap::read_map(&args.map).map_err(|e| e.to_string())?;
    create_out_dir(&args.out)?;
    let mut cfg = ExperimentConfig {
        run_interval: args.interval,
        ..Default::default()
    };
    cfg.planner.beta = args.beta;
    cfg.planner.solve_timeout = args.solve_timeout;
    cfg.planner.max_trials = args.max_trials;
    cfg.planner.discount = args.discount;
    cfg.planner.commit_reward = args.room.commit_reward;
    let exps: Vec<KitchenExperiment> = match args.exp {
        Which::A => vec![KitchenExperiment::A],
        Which::B => vec![KitchenExperiment::B],
        Which::C => vec![KitchenExperiment::C],
        Which::D => vec![KitchenExperiment::D],
        Which::All => KitchenExperiment::ALL.to_vec(),
    };
    let cache = PlanCache::new();
    let started = Instant::now();
    if let Some(run) = args.run {
        let [exp] = exps.as_slice() else {
            return Err("--run needs one experiment (--exp a|b|c|d)".into());
        };
        let kb = args.out.join(format!("kb_{}.pl", exp.name()));
        let k = run as usize - 1;
        let (rec, gap) = run_once(*exp, &map, args.room.seed, k, &kb, &cfg, &cache)
            .map_err(|e| e.to_string())?;
        println!("=== Exp. {} (seed {}) ===", exp.name(), args.room.seed);
        print_run(*exp, k, &rec, gap);
        println!("saved {}", kb.display());
        return Ok(());
    }
    match args.seeds {
        None => {
            // The experiments are independent: run them in parallel, then print them in order.
            let recs: Vec<ExperimentRecord> = exps
                .par_iter()
                .map(|&exp| {
                    let kb = args.out.join(format!("kb_{}.pl", exp.name()));
                    run_experiment(exp, &map, args.room.seed, &kb, &cfg, &cache)
                        .map_err(|e| e.to_string())
                })
                .collect::<Result<_, _>>()?;
            for rec in &recs {
                let exp = rec.experiment;
                let kb = args.out.join(format!("kb_{}.pl", exp.name()));
                print_trace(rec);
                let png = args.out.join(format!("belief_{}.png", exp.name()));
                chart::belief_evolution(
                    &png,
                    &format!(
                        "Exp. {}: belief evolution (seed {})",
                        exp.name(),
                        args.room.seed
                    ),
                    &rec.runs,
                )?;
                let json = args.out.join(format!("exp_{}.json", exp.name()));
                write_json(&json, rec)?;
                println!(
                    "wrote {}, {}, {}\n",
                    png.display(),
                    json.display(),
                    kb.display()
                );
            }
            println!("total {:.2} s", started.elapsed().as_secs_f64());
        }
        Some(n) => {
            let mut summary = Vec::new();
            for &exp in &exps {
                let done = std::sync::atomic::AtomicU64::new(0);
                let recs: Vec<ExperimentRecord> = (args.room.seed..args.room.seed + n)
                    .into_par_iter()
                    .map(|seed| {
                        let kb = args.out.join(format!("kb_{}_{seed}.pl", exp.name()));
                        let r = run_experiment(exp, &map, seed, &kb, &cfg, &cache)
                            .map_err(|e| e.to_string());
                        let _ = std::fs::remove_file(&kb);
                        let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                        if k.is_multiple_of(10) || k == n {
                            eprintln!("exp {}: {k}/{n} seeds", exp.name());
                        }
                        r
                    })
                    .collect::<Result<_, _>>()?;
                let checks: Vec<String> = recs[0].checks.iter().map(|c| c.0.clone()).collect();
                println!("Exp. {} over {n} seeds:", exp.name());
                let mut rates = Vec::new();
                for (k, what) in checks.iter().enumerate() {
                    let pass = recs.iter().filter(|r| r.checks[k].1).count();
                    println!(
                        "  {:<48} {pass:>3}/{n} ({:.0} %)",
                        what,
                        100.0 * pass as f64 / n as f64
                    );
                    rates.push(serde_json::json!({"check": what, "passed": pass, "seeds": n}));
                }
                let mean = |run: usize| {
                    recs.iter()
                        .map(|r| r.runs[run].steps.len() as f64)
                        .sum::<f64>()
                        / n as f64
                };
                let max_solve = recs
                    .iter()
                    .flat_map(|r| r.runs.iter().map(|x| x.solve_seconds))
                    .fold(0.0, f64::max);
                let max_gap = recs
                    .iter()
                    .flat_map(|r| r.map_vs_controller.iter().copied())
                    .fold(0.0, f64::max);
                let capped = recs
                    .iter()
                    .flat_map(|r| &r.runs)
                    .filter(|x| !x.within_work_limit)
                    .count();
                println!("  mean steps: run 1 {:.2}, run 2 {:.2}; slowest run's planning (all its solves) {:.3} s CPU; {capped} solves stopped by the time cap; max |map − controller| {:.1e}", mean(0), mean(1), max_solve, max_gap);
                summary.push(serde_json::json!({
                    "experiment": exp.name(), "checks": rates, "mean_steps": [mean(0), mean(1)],
                    "max_solve_seconds": max_solve, "solves_stopped_by_cap": capped, "max_map_vs_controller": max_gap,
                }));
            }
            let json = args.out.join("summary.json");
            write_json(&json, &summary)?;
            println!(
                "total {:.2} s; wrote {}",
                started.elapsed().as_secs_f64(),
                json.display()
            );
        }
    }
    Ok(())
}

fn beliefs_line(rec: &roomsearch::RunRecord, beliefs: &[Vec<f64>]) -> String {
    rec.objects
        .iter()
        .zip(beliefs)
        .map(|(o, b)| {
            let cells: Vec<String> = rec
                .locations
                .iter()
                .zip(b)
                .map(|(l, p)| format!("{l} {p:.3}"))
                .collect();
            format!("{o}: {}", cells.join(", "))
        })
        .collect::<Vec<_>>()
        .join(" | ")
}

fn print_trace(rec: &ExperimentRecord) {
    println!("=== Exp. {} (seed {}) ===", rec.experiment.name(), rec.seed);
    for (k, run) in rec.runs.iter().enumerate() {
        print_run(rec.experiment, k, run, rec.map_vs_controller[k]);
    }
    for (what, ok) in &rec.checks {
        println!("  [{}] {what}", if *ok { "pass" } else { "FAIL" });
    }
}

fn print_run(exp: KitchenExperiment, k: usize, run: &roomsearch::RunRecord, gap: f64) {
    let truth: Vec<String> = exp
        .truth(k)
        .iter()
        .map(|(o, p)| format!("{o}@{}", p.unwrap_or("none")))
        .collect();
    println!(
        "run {} (time {}, truth {}): {} steps, path {}",
        k + 1,
        run.time,
        truth.join(" "),
        run.steps.len(),
        run.path.join(" -> ")
    );
    println!(
        "  planning {:.3} s CPU ({:.3} s wall) in {} solve(s), {} states, bounds at the prior [{:.3}, {:.3}]{}",
        run.solve_seconds,
        run.solve_wall_seconds,
        run.n_solves,
        run.n_states,
        run.bounds.0,
        run.bounds.1,
        if run.within_work_limit {
            ""
        } else {
            " (stopped by the time cap before its work limit)"
        }
    );
    println!(
        "  step  0 {:<22} {}",
        "(map posterior)",
        beliefs_line(run, &run.initial_beliefs)
    );
    for (t, s) in run.steps.iter().enumerate() {
        let what = match &s.detections {
            Some(d) => {
                let seen: Vec<&str> = run
                    .objects
                    .iter()
                    .zip(d)
                    .filter(|(_, &x)| x)
                    .map(|(o, _)| o.as_str())
                    .collect();
                format!("{} sees [{}]", s.action, seen.join(","))
            }
            None => format!("{} ", s.action),
        };
        println!(
            "  step {:>2} {:<22} {}",
            t + 1,
            what,
            beliefs_line(run, &s.beliefs)
        );
    }
    let answer: Vec<String> = run
        .objects
        .iter()
        .zip(&run.answer)
        .map(|(o, a)| format!("{o} = {}", a.as_deref().unwrap_or("(not sure)")))
        .collect();
    println!(
        "  answer: {}; |map − controller| = {gap:.1e}",
        answer.join(", ")
    );
}
