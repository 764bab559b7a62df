//! Doors that close during a trial (`run_trial_with_changes`): robots never enter a closed door, a target
//! behind it is not localised, a change waits while a robot is in the doorway, a change after the trial's
//! end changes nothing.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use team::{run_trial, run_trial_with_changes, MapChange, Method, Scenario, TeamConfig, World};
mod common;

use common::world;
use vsearch::SearchGrid;

const SIDE: usize = 12;
const DOOR: (usize, usize) = (6, 6);

/// 12×12 split by a wall at y = 6 with one door cell at x = 6; `closed` blocks the door too.
fn two_rooms(closed: bool) -> SearchGrid {
    let mut blocked = vec![false; SIDE * SIDE];
    for x in 0..SIDE {
        blocked[DOOR.1 * SIDE + x] = x != DOOR.0 || closed;
    }
    SearchGrid::from_blocked(SIDE, SIDE, blocked).unwrap()
}

fn one_robot(method: Method) -> TeamConfig {
    TeamConfig {
        robots: 1,
        targets: 1,
        method,
        checkpoints: vec![2.0, 8.0],
        ..TeamConfig::default()
    }
}

fn scenario(open: &World, config: &TeamConfig, robot: usize, target: usize) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    Scenario::fixed(open, config, vec![robot], vec![target], &mut rng).unwrap()
}

#[test]
fn a_closed_door_is_never_entered_and_hides_the_target_behind_it() {
    let open = world(two_rooms(false));
    let closed = world(two_rooms(true));
    let g = &open.grid;
    let door = g.index(DOOR.0, DOOR.1);
    for method in [Method::Random, Method::Proposed] {
        let config = one_robot(method);
        let s = scenario(&open, &config, g.index(1, 1), g.index(9, 10));
        for seed in 0..4 {
            let free = run_trial(&open, &config, &s, seed).unwrap();
            // With the door open the robot reaches the far room or sees the target through the doorway.
            assert!(
                free.paths[0].iter().any(|&c| g.coords(c).1 > DOOR.1) || free.localised[1] == 1,
                "{method:?} seed {seed}: with the door open the robot neither reaches the far room nor \
                 localises the target"
            );
            let changes = [MapChange {
                tick: 1,
                world: closed.clone(),
            }];
            let out = run_trial_with_changes(&open, &config, &s, seed, &changes).unwrap();
            assert!(
                out.paths[0]
                    .iter()
                    .all(|&c| c != door && g.coords(c).1 < DOOR.1),
                "{method:?} seed {seed}: the robot went through the closed door"
            );
            assert_eq!(out.localised, vec![0, 0], "{method:?} seed {seed}");
        }
    }
}

#[test]
fn a_door_closes_only_once_the_doorway_is_clear() {
    let open = world(two_rooms(false));
    let closed = world(two_rooms(true));
    let g = &open.grid;
    let door = g.index(DOOR.0, DOOR.1);
    let config = one_robot(Method::Random);
    let s = scenario(&open, &config, door, g.index(1, 1));
    let changes = [MapChange {
        tick: 1,
        world: closed,
    }];
    let out = run_trial_with_changes(&open, &config, &s, 5, &changes).unwrap();
    let path = &out.paths[0];
    let left = path.iter().position(|&c| c != door).unwrap();
    assert!(path[left..].iter().all(|&c| c != door));
    let side = g.coords(path[left]).1 > DOOR.1;
    assert!(
        path[left..]
            .iter()
            .all(|&c| (g.coords(c).1 > DOOR.1) == side),
        "after the door closed the robot changed rooms"
    );
}

#[test]
fn a_change_after_the_end_changes_nothing() {
    let open = world(two_rooms(false));
    let closed = world(two_rooms(true));
    let g = &open.grid;
    let config = one_robot(Method::Proposed);
    let s = scenario(&open, &config, g.index(1, 1), g.index(9, 10));
    let plain = run_trial(&open, &config, &s, 9).unwrap();
    let changes = [MapChange {
        tick: plain.ticks + 1,
        world: closed,
    }];
    let late = run_trial_with_changes(&open, &config, &s, 9, &changes).unwrap();
    assert_eq!(plain, late);
}

#[test]
fn changes_on_another_grid_size_are_refused() {
    let open = world(two_rooms(false));
    let other = world(SearchGrid::open(5, 5).unwrap());
    let config = one_robot(Method::Random);
    let s = scenario(
        &open,
        &config,
        open.grid.index(1, 1),
        open.grid.index(9, 10),
    );
    let changes = [MapChange {
        tick: 1,
        world: other,
    }];
    let err = run_trial_with_changes(&open, &config, &s, 1, &changes).unwrap_err();
    assert!(err.to_string().contains("map changes"), "{err}");
}
