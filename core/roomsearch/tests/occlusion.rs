//! Occlusion is a property of the arrangement and the viewpoint: the simulator keeps it across runs, and the
//! map learns it (the next run's model uses the map's posterior of each view's occlusion).

use roomsearch::World;
use semanticmap::{KnowledgeBase, Observation, RoomModel};

fn kitchen() -> KnowledgeBase {
    let map = semanticmap::read_map(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../maps/kitchen.pl"
    )))
    .unwrap();
    KnowledgeBase::from_program(&map).unwrap()
}

/// The kitchen's room model with a perfect detector: what a view reports of an object is its visibility.
fn kitchen_with_perfect_detector() -> RoomModel {
    let mut room = RoomModel::from_kb(&kitchen(), "kitchen").unwrap();
    for o in &mut room.objects {
        o.true_positive = 1.0;
        o.false_positive = 0.0;
    }
    room
}

#[test]
fn the_simulator_keeps_an_arrangements_occlusions_across_runs() {
    // A perfect detector and a coin-flip occlusion.
    let mut room = kitchen_with_perfect_detector();
    for occ in &mut room.occlusions {
        occ.2 = 0.5;
    }
    let coke = room.objects.iter().position(|o| o.name == "coke").unwrap();
    let truth = [("cereal", Some("table_1")), ("coke", Some("table_1"))];
    let views: Vec<usize> = room.viewpoints()[..2].to_vec();
    let look = |world: &mut World| {
        world.start_run();
        views
            .iter()
            .map(|&w| world.view(&room, w).unwrap()[coke])
            .collect::<Vec<bool>>()
    };
    // One world, several runs (each drawing its views afresh): the same occlusions.
    for seed in 0..20 {
        let mut world = World::new(&truth, seed);
        let first = look(&mut world);
        for _ in 0..3 {
            assert_eq!(look(&mut world), first, "seed {seed}");
        }
    }
    // Other worlds draw other occlusions, separately for the two sides.
    let patterns: std::collections::HashSet<Vec<bool>> =
        (0..20).map(|s| look(&mut World::new(&truth, s))).collect();
    assert!(patterns.len() >= 3, "{patterns:?}");
}

#[test]
fn the_map_learns_which_view_hides_the_coke() {
    let mut kb = kitchen();
    let room = RoomModel::from_kb(&kb, "kitchen").unwrap();
    let prior = 0.2 * (1.0 - 6.6 / 16.6);
    // From table_1_south the cereal box was seen and the coke was not.
    for (object, seen) in [("cereal", true), ("coke", false)] {
        kb.add_observation(Observation {
            object: object.into(),
            viewpoint: "table_1_south".into(),
            time: 0,
            seen,
        });
    }
    let hidden = kb.hidden_posterior(&room, 0).unwrap();
    let k = |name: &str| {
        room.viewpoints()
            .iter()
            .position(|&w| room.waypoints[w].name == name)
            .unwrap()
    };
    let obj = |name: &str| room.objects.iter().position(|o| o.name == name).unwrap();
    let n_loc = room.places.len() + 1;
    // Both on table_1 (location 0): the coke's miss from the south is explained by occlusion there,
    // P = p·(1 − FP) / (p·(1 − FP) + (1 − p)·(1 − TP)); the north view is untouched; the cereal box, the
    // largest object, is never hidden.
    let both_on_table_1 = 0;
    let (tp, fp) = {
        let c = &room.objects[obj("coke")];
        (c.true_positive, c.false_positive)
    };
    let want = prior * (1.0 - fp) / (prior * (1.0 - fp) + (1.0 - prior) * (1.0 - tp));
    let got = hidden.get(k("table_1_south"), obj("coke"), both_on_table_1);
    assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    let north = hidden.get(k("table_1_north"), obj("coke"), both_on_table_1);
    assert!((north - prior).abs() < 1e-9, "{north}");
    for c in 0..n_loc * n_loc {
        assert_eq!(hidden.get(k("table_1_south"), obj("cereal"), c), 0.0);
    }
}

#[test]
fn a_staged_scene_hides_exactly_its_views_and_only_behind_a_larger_object() {
    let room = kitchen_with_perfect_detector();
    let coke = room.objects.iter().position(|o| o.name == "coke").unwrap();
    let cereal = room
        .objects
        .iter()
        .position(|o| o.name == "cereal")
        .unwrap();
    let w = |name: &str| room.waypoints.iter().position(|p| p.name == name).unwrap();
    let seen = |truth: &[(&str, Option<&str>)], view: &str| {
        let mut world = World::new(truth, 1).with_staged_occlusions(&[("table_1_south", "coke")]);
        world.start_run();
        world.view(&room, w(view)).unwrap()
    };
    let together = [("cereal", Some("table_1")), ("coke", Some("table_1"))];
    // Behind the cereal box from the south, in plain sight from the north; the box itself is never hidden.
    assert!(!seen(&together, "table_1_south")[coke]);
    assert!(seen(&together, "table_1_south")[cereal]);
    assert!(seen(&together, "table_1_north")[coke]);
    // Alone on the table the coke hides behind nothing.
    let alone = [("cereal", Some("table_2")), ("coke", Some("table_1"))];
    assert!(seen(&alone, "table_1_south")[coke]);
}
