//! The kitchen experiments: the map and the controller agree exactly, and the acceptance checks hold on
//! most seeds (the full 50-seed figures come from `objsearch experiment kitchen --seeds 50`).

use roomsearch::kitchen::{run_experiment, ExperimentConfig, KitchenExperiment};
use roomsearch::PlanCache;

#[test]
fn experiments_pass_their_checks_and_the_map_matches_the_controller() {
    let map = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../maps/kitchen.pl"
    ))
    .unwrap();
    let dir = std::env::temp_dir().join(format!("roomsearch-kitchen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = ExperimentConfig::default();
    let cache = PlanCache::new();
    let seeds = 6u64;
    for exp in KitchenExperiment::ALL {
        let mut passed = [0; 3];
        for seed in 0..seeds {
            let kb = dir.join(format!("kb_{}_{seed}.pl", exp.name()));
            let rec = run_experiment(exp, &map, seed, &kb, &cfg, &cache).unwrap();
            for gap in &rec.map_vs_controller {
                assert!(
                    *gap < 1e-9,
                    "exp {} seed {seed}: map and controller differ by {gap}",
                    exp.name()
                );
            }
            // Run 2 starts from the map's posterior after run 1, aged by the time between the runs.
            assert_eq!(rec.runs[1].time, cfg.run_interval);
            for (k, (_, ok)) in rec.checks.iter().enumerate() {
                passed[k] += *ok as u64;
            }
        }
        for (k, (what, _)) in run_experiment(exp, &map, 0, &dir.join("x.pl"), &cfg, &cache)
            .unwrap()
            .checks
            .iter()
            .enumerate()
        {
            assert!(
                passed[k] * 3 >= seeds * 2,
                "exp {}: '{what}' held in {}/{seeds} seeds",
                exp.name(),
                passed[k]
            );
        }
    }
}
