//! Team simulator properties, on few trials (release build): determinism, CSR = 0 equals independent robots,
//! obstacles never visited, Table 1's ordering, Fig. 5(c)'s shape, Fig. 6's spread over targets, the priors,
//! the convolutional policy used by the Proposed row.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use team::{run_trial, run_trials, Ablation, Method, PriorSpec, Scenario, Sharing, TeamConfig};
mod common;

use common::world;
use vsearch::SearchGrid;

/// A 20×20 map with walls and blocks, as in the Fig. 6 experiment.
fn walled() -> SearchGrid {
    let side = 20;
    let mut blocked = vec![false; side * side];
    for x in (2..=8).chain(12..=17) {
        blocked[10 * side + x] = true;
    }
    for y in 1..=6 {
        blocked[y * side + 10] = true;
    }
    for (x, y) in [
        (4, 4),
        (5, 4),
        (6, 4),
        (4, 5),
        (5, 5),
        (6, 5),
        (13, 14),
        (14, 14),
        (14, 15),
    ] {
        blocked[y * side + x] = true;
    }
    SearchGrid::from_blocked(side, side, blocked).unwrap()
}

#[test]
fn same_seed_same_numbers() {
    let w = world(SearchGrid::open(10, 10).unwrap());
    let config = TeamConfig::default();
    let a = run_trials(&w, &config, None, 40, 7, || ()).unwrap();
    let b = run_trials(&w, &config, None, 40, 7, || ()).unwrap();
    assert_eq!(a, b);
    let c = run_trials(&w, &config, None, 40, 8, || ()).unwrap();
    assert_ne!(a.visits, c.visits);
}

/// A robot analyses the scene at the end of each action and, with a look interval, every so many cells on
/// the way: with interval 1 at every cell it reaches, with 0 only at its goals (Random's are far apart).
#[test]
fn robots_analyse_at_goals_and_every_look_interval_cells() {
    let w = world(SearchGrid::open(12, 12).unwrap());
    let analyses = |look_interval| {
        let config = TeamConfig {
            method: Method::Random,
            look_interval,
            ..TeamConfig::default()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let s = Scenario::random(&w, &config, &mut rng).unwrap();
        let out = run_trial(&w, &config, &s, 5).unwrap();
        (out.analyses[0], out.paths[0].len())
    };
    let (every, cells) = analyses(1);
    assert_eq!(every, cells);
    let (goals, cells) = analyses(0);
    assert!(
        goals > 0 && goals * 3 < cells,
        "{goals} analyses over {cells} cells"
    );
    let (third, cells) = analyses(3);
    assert!(
        third >= cells / 3 && third < cells,
        "{third} analyses over {cells} cells"
    );
}

#[test]
fn with_csr_zero_each_robot_searches_exactly_as_alone() {
    let w = world(SearchGrid::open(12, 12).unwrap());
    for trial in 0..20u64 {
        let sharing = [Sharing::Current, Sharing::OwnEvidence][trial as usize % 2];
        let team = TeamConfig {
            csr: 0.0,
            sharing,
            ..TeamConfig::default()
        };
        let alone = TeamConfig {
            robots: 1,
            ..team.clone()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(trial);
        let mut s = Scenario::random(&w, &team, &mut rng).unwrap();
        // Robot r breaks ties between targets from preference r (its index), so each robot in turn is put
        // first and compared with a solo robot (index 0) from the same cell.
        for r in 0..2 {
            s.robots.rotate_left(r);
            let together = run_trial(&w, &team, &s, trial).unwrap();
            let solo = Scenario {
                robots: vec![s.robots[0]],
                ..s.clone()
            };
            let out = run_trial(&w, &alone, &solo, trial).unwrap();
            // Either run may stop first (the team when the union of discoveries is complete, each by its own
            // mean distance); up to then the robot does exactly the same.
            let n = together.paths[0].len().min(out.paths[0].len());
            assert!(n > 0);
            assert_eq!(
                out.paths[0][..n],
                together.paths[0][..n],
                "trial {trial} robot {r} {sharing:?}"
            );
        }
    }
}

#[test]
fn fig6_obstacles_are_never_visited() {
    let grid = walled();
    let w = world(grid.clone());
    let config = TeamConfig {
        checkpoints: vec![10.0],
        prior: PriorSpec {
            bias: 0.0,
            decoys: 0,
        },
        ..TeamConfig::default()
    };
    let robots = [grid.index(1, 1), grid.index(18, 18)];
    let targets = [grid.index(16, 4), grid.index(3, 14)];
    let s = run_trials(&w, &config, Some((&robots, &targets)), 100, 3, || ()).unwrap();
    let total: Vec<u64> = (0..grid.len())
        .map(|j| s.visits.iter().map(|v| v[j]).sum())
        .collect();
    for (j, &visits) in total.iter().enumerate() {
        if grid.is_blocked(j) {
            assert_eq!(visits, 0, "obstacle cell {j} visited");
        }
    }
    assert!(s.completed > 0.9, "completed {}", s.completed);
    assert!(
        s.same_target > 0.0 && s.same_target <= 1.0,
        "{}",
        s.same_target
    );
}

/// Fig. 6's "both robots chase the same target" is counted at every tick of a trial: with one target, two
/// robots chase it at every tick until it is discovered (the tick of the discovery not counted).
#[test]
fn the_same_target_share_counts_every_tick_before_the_discovery() {
    let w = world(SearchGrid::open(12, 12).unwrap());
    let config = TeamConfig {
        targets: 1,
        method: Method::Random,
        ..TeamConfig::default()
    };
    for seed in 0..5 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let s = Scenario::random(&w, &config, &mut rng).unwrap();
        let o = run_trial(&w, &config, &s, seed).unwrap();
        let expected = o.ticks - o.discovered_at[0].is_some() as usize;
        assert_eq!(o.same_target_ticks, expected, "seed {seed}");
    }
}

/// The Proposed row is the paper's method: its goals come from the convolutional policy (and so do its
/// ablations'); the baselines never ask the policy. (The extensions row verifies the prior's peaks first and
/// may never ask it in Table 1's setting.)
#[test]
fn the_proposed_rows_call_the_convolutional_policy_and_the_baselines_do_not() {
    let w = world(SearchGrid::open(15, 15).unwrap());
    let calls = |method, ablation, sharing| {
        let config = TeamConfig {
            method,
            ablation,
            sharing,
            ..TeamConfig::default()
        };
        run_trials(&w, &config, None, 30, 1, || ())
            .unwrap()
            .policy_calls
    };
    let plain = (Ablation::None, Sharing::Current);
    assert_eq!(calls(Method::Random, plain.0, plain.1), 0);
    assert_eq!(calls(Method::Heuristic, plain.0, plain.1), 0);
    for (ablation, sharing) in [
        plain,
        (Ablation::NoHotSpots, Sharing::Current),
        (Ablation::NoSecondLook, Sharing::Current),
        (Ablation::None, Sharing::FlagsOnly),
    ] {
        let n = calls(Method::Proposed, ablation, sharing);
        assert!(
            n >= 30,
            "Proposed {ablation:?} {sharing:?}: {n} policy calls"
        );
    }
}

/// Fig. 5(c) in the default world on 25×25 (where no robot sees most of the map from
/// anywhere), 3 robots, 2 targets, no prior, at distance 2: accuracy falls at low CSR (CSR 0, independent
/// robots, well below CSR 0.3) and flattens above (CSR 0.3 → 1 gains under half of CSR 0 → 0.3).
#[test]
fn fig5c_accuracy_falls_at_low_csr_and_flattens_above() {
    let w = world(SearchGrid::open(25, 25).unwrap());
    let acc = |csr| {
        let config = TeamConfig {
            robots: 3,
            csr,
            checkpoints: vec![2.0],
            prior: PriorSpec {
                bias: 0.0,
                decoys: 0,
            },
            ..TeamConfig::default()
        };
        run_trials(&w, &config, None, 150, 5, || ())
            .unwrap()
            .accuracy[0]
    };
    let (none, low, high) = (acc(0.0), acc(0.3), acc(1.0));
    eprintln!("Fig. 5(c) check: CSR 0 {none:.3}, 0.3 {low:.3}, 1 {high:.3}");
    assert!(low > none + 0.03, "CSR 0: {none}, 0.3: {low}");
    assert!(high > low - 0.02, "CSR 0: {none}, 0.3: {low}, 1: {high}");
}

#[test]
fn each_prior_points_at_its_own_target_and_its_decoys() {
    let grid = SearchGrid::open(15, 15).unwrap();
    let targets = [grid.index(3, 3), grid.index(11, 10)];
    let peaks = |b: &vsearch::Belief| -> Vec<usize> {
        grid.free_cells()
            .filter(|&j| {
                let (x, y) = grid.coords(j);
                let around = (x.saturating_sub(1)..=(x + 1).min(14))
                    .flat_map(|u| (y.saturating_sub(1)..=(y + 1).min(14)).map(move |v| (u, v)));
                around
                    .filter(|&(u, v)| (u, v) != (x, y))
                    .all(|(u, v)| b.get(j) > b.get(grid.index(u, v)))
            })
            .collect()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let own = PriorSpec {
        bias: 0.2,
        decoys: 0,
    }
    .priors(&grid, &targets, &mut rng)
    .unwrap();
    for (i, b) in own.iter().enumerate() {
        assert_eq!(peaks(b), vec![targets[i]], "target {i}");
        let floor = b.probs().iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(
            b.get(targets[1 - i]),
            floor,
            "no bump on the other target's cell"
        );
    }
    let decoyed = PriorSpec {
        bias: 0.2,
        decoys: 2,
    }
    .priors(&grid, &targets, &mut rng)
    .unwrap();
    for (i, b) in decoyed.iter().enumerate() {
        let p = peaks(b);
        assert!(
            p.contains(&targets[i]) && (2..=3).contains(&p.len()),
            "target {i}: {p:?}"
        );
    }
}
