//! What several roomsearch tests start from: the kitchen's map, room model and prior.

use semanticmap::{KnowledgeBase, RoomModel};

/// The kitchen's knowledge base (no evidence), its room model and the joint prior over the object locations.
pub fn kitchen() -> (KnowledgeBase, RoomModel, Vec<f64>) {
    let program = semanticmap::read_map(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../maps/kitchen.pl"
    )))
    .unwrap();
    let kb = KnowledgeBase::from_program(&program).unwrap();
    let room = RoomModel::from_kb(&kb, "kitchen").unwrap();
    let names: Vec<String> = room.objects.iter().map(|o| o.name.clone()).collect();
    let prior = kb
        .joint_location_posterior("kitchen", &names, &room.location_names(), kb.now())
        .unwrap();
    (kb, room, prior)
}
