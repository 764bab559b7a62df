//! Standard benchmark models built in code (no data files needed): Tiger and RockSample(n, k).

use crate::{Pomdp, PomdpSpec};
use rand::Rng;
use rand::SeedableRng;

/// The Tiger problem (Kaelbling, Littman, Cassandra 1998): listen −1 with accuracy 0.85, open +10 / −100,
/// γ = 0.95, uniform start. States `tiger-left tiger-right`, actions `listen open-left open-right`,
/// observations `obs-left obs-right`.
pub fn tiger() -> Pomdp {
    let listen_t = vec![vec![(0, 1.0)], vec![(1, 1.0)]];
    let reset_t = vec![vec![(0, 0.5), (1, 0.5)]; 2];
    let listen_o = vec![vec![(0, 0.85), (1, 0.15)], vec![(0, 0.15), (1, 0.85)]];
    let blank_o = vec![vec![(0, 0.5), (1, 0.5)]; 2];
    Pomdp::new(PomdpSpec {
        states: vec!["tiger-left".into(), "tiger-right".into()],
        actions: vec!["listen".into(), "open-left".into(), "open-right".into()],
        observations: vec!["obs-left".into(), "obs-right".into()],
        discount: 0.95,
        transitions: vec![listen_t, reset_t.clone(), reset_t],
        observation_probs: vec![listen_o, blank_o.clone(), blank_o],
        rewards: vec![vec![-1.0, -1.0], vec![-100.0, 10.0], vec![10.0, -100.0]],
        initial: None,
    })
    .expect("the Tiger model is valid")
}

/// RockSample(n, k) (Smith & Simmons 2004) with the conventions of SARSOP's `.pomdpx` examples:
/// an n×n grid, robot at `start` = (x, y), rocks at `rocks` (good/bad, uniform prior). Actions:
/// `amn ame ams amw` (moves; y+1, x+1, y−1, x−1), `ac0..` (check rock i: observation `ogood`/`obad`, correct
/// with probability (1 + 2^(−d/20))/2, d = Euclidean distance), `as` (sample: +10 if the rock here is good,
/// which then turns bad, −10 if bad; sampling where there is no rock ends the episode with −100). Leaving the grid eastwards ends the episode
/// with +10 (absorbing state `st`); leaving it any other way ends it with −100. γ = 0.95.
/// State index = position · 2^k + rock bits (rock 0 most significant, 1 = good), position = x·n + y, `st` last.
pub fn rock_sample(n: usize, start: (usize, usize), rocks: &[(usize, usize)]) -> Pomdp {
    let k = rocks.len();
    let nb = 1usize << k;
    let npos = n * n + 1;
    let ns = npos * nb;
    let term = n * n;
    let pos_of = |x: usize, y: usize| x * n + y;
    let mut actions: Vec<String> = ["amn", "ame", "ams", "amw"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    actions.extend((0..k).map(|i| format!("ac{i}")));
    actions.push("as".into());
    let na = actions.len();
    let mut states = Vec::with_capacity(ns);
    for p in 0..npos {
        for bits in 0..nb {
            let pos = if p == term {
                "st".to_string()
            } else {
                format!("s{}{}", p / n, p % n)
            };
            let r: String = (0..k)
                .map(|i| {
                    if bits >> (k - 1 - i) & 1 == 1 {
                        'G'
                    } else {
                        'B'
                    }
                })
                .collect();
            states.push(format!("{pos}_{r}"));
        }
    }
    let good = |bits: usize, i: usize| bits >> (k - 1 - i) & 1 == 1;
    let mut trans = vec![vec![Vec::new(); ns]; na];
    let mut obs = vec![vec![Vec::new(); ns]; na];
    let mut rew = vec![vec![0.0; ns]; na];
    for p in 0..npos {
        for bits in 0..nb {
            let s = p * nb + bits;
            for a in 0..na {
                // Observation model depends on the next state s; the robot does not move when checking.
                let o_row = if (4..4 + k).contains(&a) && p != term {
                    let i = a - 4;
                    let (x, y) = (p / n, p % n);
                    let (rx, ry) = rocks[i];
                    let d =
                        ((x as f64 - rx as f64).powi(2) + (y as f64 - ry as f64).powi(2)).sqrt();
                    let acc = 0.5 * (1.0 + 2f64.powf(-d / 20.0));
                    if good(bits, i) {
                        vec![(0, acc), (1, 1.0 - acc)]
                    } else {
                        vec![(0, 1.0 - acc), (1, acc)]
                    }
                } else {
                    vec![(0, 1.0)]
                };
                obs[a][s] = o_row;
                if p == term {
                    trans[a][s] = vec![(s, 1.0)];
                    continue;
                }
                let (x, y) = (p / n, p % n);
                let (next, r) = match a {
                    0 if y + 1 < n => (pos_of(x, y + 1) * nb + bits, 0.0),
                    1 if x + 1 < n => (pos_of(x + 1, y) * nb + bits, 0.0),
                    1 => (term * nb + bits, 10.0),
                    2 if y > 0 => (pos_of(x, y - 1) * nb + bits, 0.0),
                    3 if x > 0 => (pos_of(x - 1, y) * nb + bits, 0.0),
                    0..=3 => (term * nb + bits, -100.0),
                    a if a == na - 1 => match rocks.iter().position(|&r| r == (x, y)) {
                        Some(i) if good(bits, i) => (p * nb + (bits & !(1 << (k - 1 - i))), 10.0),
                        Some(_) => (s, -10.0),
                        None => (term * nb + bits, -100.0),
                    },
                    _ => (s, 0.0),
                };
                trans[a][s] = vec![(next, 1.0)];
                rew[a][s] = r;
            }
        }
    }
    let mut initial = vec![0.0; ns];
    let p0 = pos_of(start.0, start.1);
    for bits in 0..nb {
        initial[p0 * nb + bits] = 1.0;
    }
    Pomdp::new(PomdpSpec {
        states,
        actions,
        observations: vec!["ogood".into(), "obad".into()],
        discount: 0.95,
        transitions: trans,
        observation_probs: obs,
        rewards: rew,
        initial: Some(initial),
    })
    .expect("the RockSample model is valid")
}

/// RockSample(n, k) with distinct rock positions drawn from a seeded RNG and the robot starting at (0, n/2).
pub fn rock_sample_random(n: usize, k: usize, seed: u64) -> Pomdp {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut rocks: Vec<(usize, usize)> = Vec::with_capacity(k);
    while rocks.len() < k.min(n * n) {
        let r = (rng.gen_range(0..n), rng.gen_range(0..n));
        if !rocks.contains(&r) {
            rocks.push(r);
        }
    }
    rock_sample(n, (0, n / 2), &rocks)
}

/// The rock layout of SARSOP's RockSample(7,8) example (robot at (0,3)).
pub const ROCKSAMPLE_7_8_ROCKS: [(usize, usize); 8] = [
    (2, 0),
    (0, 1),
    (3, 1),
    (6, 3),
    (2, 4),
    (3, 4),
    (5, 5),
    (1, 6),
];
