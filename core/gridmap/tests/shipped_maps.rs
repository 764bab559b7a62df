//! The maps shipped in `maps/` are exactly what their layout files draw, and hold what the rostests assert.

use gridmap::layout::load_layout;
use gridmap::{load_map, FREE, OCCUPIED};
use std::path::PathBuf;

fn maps_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../maps")
}

#[test]
fn shipped_maps_are_drawn_from_their_layouts() {
    for name in ["kitchen", "office_floor"] {
        let layout = load_layout(&maps_dir().join(format!("{name}.layout.yaml"))).unwrap();
        let drawn = layout.draw().unwrap();
        let (shipped, _) = load_map(&maps_dir().join(format!("{name}.yaml"))).unwrap();
        assert_eq!(
            drawn, shipped,
            "maps/{name}.yaml is stale: run objsearch map draw maps/{name}.layout.yaml --out maps/{name}.yaml"
        );
    }
}

#[test]
fn kitchen_has_the_papers_places() {
    let layout = load_layout(&maps_dir().join("kitchen.layout.yaml")).unwrap();
    let (grid, _) = load_map(&maps_dir().join("kitchen.yaml")).unwrap();
    assert_eq!((grid.width, grid.height, grid.resolution), (140, 140, 0.05));
    for table in ["table_1", "table_2"] {
        let (x, y) = layout.furniture_named(table).unwrap().centre();
        let (cx, cy) = grid.world_to_cell(x, y).unwrap();
        assert_eq!(grid.get(cx, cy), Some(OCCUPIED), "{table} is an obstacle");
        let views = layout
            .waypoints
            .iter()
            .filter(|w| w.views.as_deref() == Some(table))
            .count();
        assert_eq!(views, 2, "two opposite waypoints around {table}");
    }
    // The cells the rostest (tests/map_server.test) checks.
    assert_eq!(grid.get(50, 80), Some(OCCUPIED), "table_1 centre");
    assert_eq!(grid.get(30, 50), Some(FREE), "open floor at (1.0, 1.0)");
    assert!(layout.waypoint_named("entrance").is_some());
    assert_eq!(layout.room_at(2.0, 2.5).unwrap().name, "kitchen");
    // table_1_south is at (2.0, 1.6), table_2_west at (3.5, 1.8).
    let views = ["table_1_south", "table_2_west", "no_such_waypoint"];
    assert_eq!(
        layout.nearest_waypoint(2.1, 1.6, 0.5, views),
        Some("table_1_south")
    );
    assert_eq!(
        layout.nearest_waypoint(3.0, 1.7, 0.6, views),
        Some("table_2_west")
    );
    assert_eq!(
        layout.nearest_waypoint(2.1, 1.6, 0.05, views),
        None,
        "too far from any"
    );
    assert_eq!(
        layout.nearest_waypoint(1.05, 0.5, 0.1, views),
        None,
        "the entrance is not among them"
    );
}

#[test]
fn office_floor_has_three_labs_thirteen_offices_and_a_conference_room() {
    let layout = load_layout(&maps_dir().join("office_floor.layout.yaml")).unwrap();
    let count = |kind: &str| layout.rooms.iter().filter(|r| r.kind == kind).count();
    assert_eq!(
        (
            count("lab"),
            count("office"),
            count("conference"),
            count("corridor")
        ),
        (3, 13, 1, 1)
    );
    // Every room other than the corridor has a door onto it.
    for room in layout.rooms.iter().filter(|r| r.kind != "corridor") {
        assert!(
            layout.doors.iter().any(|d| d.name.starts_with(&room.name)),
            "{} has a door",
            room.name
        );
    }
}
