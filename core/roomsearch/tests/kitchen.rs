//! The kitchen experiments: the map and the controller agree exactly, and the acceptance checks hold on
//! most seeds (the 50-seed figures come from `objsearch experiment kitchen --seeds 50`).

use rayon::prelude::*;
use roomsearch::kitchen::{run_experiment, ExperimentConfig, ExperimentRecord, KitchenExperiment};
use roomsearch::PlanCache;

/// Over 50 seeds (0–49, 50–99 and 100–149) every check holds in at least 90 % of the seeds; here, over 8
/// seeds, every check must hold in 6 (7 or 8 with the default planner). Solves are a fixed amount of work
/// (`max_trials`), so the outcome under a seed is reproducible; the margin covers other machines' floats.
fn required(seeds: usize) -> usize {
    seeds * 3 / 4
}

#[test]
fn experiments_pass_their_checks_and_the_map_matches_the_controller() {
    let map = semanticmap::read_map(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../maps/kitchen.pl"
    )))
    .unwrap();
    let dir = std::env::temp_dir().join(format!("roomsearch-kitchen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = ExperimentConfig::default();
    let cache = PlanCache::new();
    let seeds = 8usize;
    for exp in KitchenExperiment::ALL {
        let recs: Vec<ExperimentRecord> = (0..seeds as u64)
            .into_par_iter()
            .map(|seed| {
                run_experiment(
                    exp,
                    &map,
                    seed,
                    &dir.join(format!("kb_{}_{seed}.pl", exp.name())),
                    &cfg,
                    &cache,
                )
                .unwrap()
            })
            .collect();
        for rec in &recs {
            for gap in &rec.map_vs_controller {
                assert!(
                    *gap < 1e-9,
                    "exp {} seed {}: map and controller differ by {gap}",
                    exp.name(),
                    rec.seed
                );
            }
            // Run 2 starts from the map's posterior after run 1, aged by the time between the runs.
            assert_eq!(rec.runs[1].time, cfg.run_interval);
            assert!(rec.runs[0]
                .initial_beliefs
                .iter()
                .all(|b| b.iter().all(|p| (p - 1.0 / 3.0).abs() < 1e-9)));
        }
        for (k, (what, _)) in recs[0].checks.iter().enumerate() {
            let passed = recs.iter().filter(|r| r.checks[k].1).count();
            assert!(
                passed >= required(seeds),
                "exp {}: '{what}' held in {passed}/{seeds} seeds",
                exp.name()
            );
        }
    }
}

#[test]
fn an_experiment_is_reproducible_under_its_seed() {
    let map = semanticmap::read_map(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../maps/kitchen.pl"
    )))
    .unwrap();
    let dir = std::env::temp_dir().join(format!("roomsearch-repro-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = ExperimentConfig::default();
    // Two independent solves (separate caches) of the same experiment and seed.
    let trace = |k: usize| {
        let rec = run_experiment(
            KitchenExperiment::D,
            &map,
            3,
            &dir.join(format!("kb_{k}.pl")),
            &cfg,
            &PlanCache::new(),
        )
        .unwrap();
        rec.runs
            .iter()
            .map(|r| (r.path.clone(), r.final_beliefs().to_vec(), r.bounds))
            .collect::<Vec<_>>()
    };
    assert_eq!(trace(0), trace(1));
}
