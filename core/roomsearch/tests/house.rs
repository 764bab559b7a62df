//! The house: rooms ranked by the semantic map, one POMDP-IR per room, and the flat model's limit.

use roomsearch::house::{flat_prior, search_flat, search_rooms, House};
use roomsearch::{Error, PlanCache, PlannerConfig, RoomPomdp, World};
use semanticmap::KnowledgeBase;

fn house_kb() -> KnowledgeBase {
    let map = semanticmap::read_map(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../maps/house.pl"
    )))
    .unwrap();
    KnowledgeBase::from_program(&map).unwrap()
}

#[test]
fn the_house_map_has_four_rooms_and_a_consistent_flat_prior() {
    let kb = house_kb();
    let house = House::from_kb(&kb).unwrap();
    let names: Vec<&str> = house.rooms.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, vec!["kitchen", "living_room", "office", "bedroom"]);
    for r in &house.rooms {
        assert_eq!(r.places.len(), 2);
        assert_eq!(r.viewpoints().len(), 4);
    }
    assert_eq!(house.distance(Some(0), Some(1)), 10.0);
    let flat = house.flat_room(2);
    let prior = flat_prior(&kb, &flat).unwrap();
    assert!((prior.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    // P(cereal on a kitchen table) = 0.6 in the map's prior.
    let n = flat.places.len() + 1;
    let cereal_kitchen: f64 = (0..n * n).filter(|c| c / n < 2).map(|c| prior[c]).sum();
    assert!((cereal_kitchen - 0.6).abs() < 1e-9, "{cereal_kitchen}");
}

#[test]
fn rooms_are_searched_in_the_maps_order_of_promise_and_the_flat_model_hits_its_limit() {
    let mut kb = house_kb();
    let house = House::from_kb(&kb).unwrap();
    let cfg = PlannerConfig::default();
    let truth = [("cereal", Some("table_2")), ("coke", Some("coffee_table"))];
    let mut world = World::new(&truth, 3);
    let s = search_rooms(&mut kb, &house, 4, &mut world, &cfg, 0.1, &PlanCache::new()).unwrap();
    // The kitchen (most likely for both objects, and closest) first; the search stops once both are found.
    assert_eq!(s.rooms[0], "kitchen");
    assert!(s.rooms.len() < 4, "searched {:?}", s.rooms);
    assert_eq!(
        s.answer,
        vec![
            Some("table_2".to_string()),
            Some("coffee_table".to_string())
        ]
    );
    assert_eq!(s.largest_model, 1440);
    // Three rooms in one flat model are far beyond the builder's limit.
    assert!(RoomPomdp::state_count(&house.flat_room(3)) > 1e6);
    let mut world = World::new(&truth, 3);
    match search_flat(&house_kb(), &house, 3, &mut world, &cfg) {
        Err(Error::Pomdp(msg)) => assert!(msg.contains("exceed"), "{msg}"),
        other => panic!(
            "expected the flat model to be refused, got {:?}",
            other.map(|s| s.steps)
        ),
    }
}
