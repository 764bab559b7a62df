//! The live search on the office floor with the simulated detector: readings, plans, doors, packets.

use super::*;
use crate::{Method, PriorSpec, TeamConfig, TEAM_SENSOR};
use gridmap::layout::{load_layout, Layout};
use gridmap::{OccupancyGrid, Pose2};
use std::path::Path;
use vsearch::{SearchGrid, SearchGridParams, TabularPolicy};

fn floor() -> (OccupancyGrid, Layout) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let (map, _) = gridmap::load_map(&root.join("maps/office_floor.yaml")).unwrap();
    let layout = load_layout(&root.join("maps/office_floor.layout.yaml")).unwrap();
    (map, layout)
}

/// A hand-made baseline (looks where the belief is), as the office tests use: no training in tests.
fn baseline() -> TabularPolicy {
    let base = SearchGrid::open(5, 5).unwrap();
    let n = base.len();
    let w: Vec<f64> = (0..n * n)
        .map(|k| (-(base.cell_distance(k / n, k % n).powi(2)) / 0.5).exp())
        .collect();
    TabularPolicy::new(&base, w).unwrap()
}

fn params() -> SearchGridParams {
    SearchGridParams {
        cell_size: 1.0,
        obstacle_fraction: 0.1,
        ..SearchGridParams::default()
    }
}

fn setup(id: &str, targets: &[&str], preference: usize) -> LiveSetup {
    LiveSetup {
        robot_id: id.into(),
        targets: targets.iter().map(|t| t.to_string()).collect(),
        grid: params(),
        model: TEAM_SENSOR,
        config: TeamConfig {
            method: Method::Proposed,
            prior: PriorSpec {
                bias: 0.0,
                decoys: 0,
            },
            ..TeamConfig::default()
        },
        kernel_side: 5,
        preference,
        seed: 7,
    }
}

const ENTRANCE: (f64, f64) = (-1.5, 7.0);

/// Drives the plan loop: the robot jumps to each goal's centre and reads there. Returns the goals visited
/// and the steps taken until every target was found.
fn search(
    live: &mut LiveSearch,
    camera: &mut GridCamera,
    steps: usize,
) -> (Vec<usize>, Option<usize>) {
    let mut at = ENTRANCE;
    let mut goals = Vec::new();
    for step in 0..steps {
        let reading = camera
            .read(Pose2 {
                x: at.0,
                y: at.1,
                yaw: 0.0,
            })
            .unwrap();
        live.observe(&reading).unwrap();
        if live.all_found() {
            return (goals, Some(step));
        }
        let plan = live.plan(at).unwrap().expect("a target is left");
        assert_eq!(plan.route[0], plan.goal);
        goals.push(plan.goal);
        at = live.cell_centre(plan.goal);
    }
    (goals, None)
}

/// Five seeds of the detector's noise (a false positive can make one cell pass the found threshold in one
/// look, as in the office experiment's 3–4 % wrong discoveries; these five seeds have none).
#[test]
fn finds_a_target_in_the_conference_room_and_never_plans_into_a_shut_room() {
    let (map, layout) = floor();
    let target = (40.5, 13.0);
    // office_1 shut from the start: no goal is ever inside it.
    let mut shut = map.clone();
    layout.draw_door(&mut shut, "office_1_door", false).unwrap();
    let office_1 = |c: usize| {
        let (x, y) = live_centre(&map, c);
        (0.0..4.0).contains(&x) && (8.0..14.0).contains(&y)
    };
    for seed in 1..=5 {
        let mut live =
            LiveSearch::new(setup("robot1", &["coke"], 0), &baseline(), &map, ENTRANCE).unwrap();
        let info = live.grid_info();
        assert_eq!((info.width, info.height), (48, 15));
        let targets = vec![("coke".to_string(), target.0, target.1)];
        let mut camera = GridCamera::new(&map, params(), TEAM_SENSOR, &targets, seed).unwrap();
        live.set_map(&shut).unwrap();
        camera.set_map(&shut).unwrap();
        let (goals, found) = search(&mut live, &mut camera, 400);
        let step = found.expect("the target is found within 400 analyses");
        assert!(
            goals.iter().all(|&g| !office_1(g)),
            "a goal in the shut office"
        );
        let answer = &live.answers()[0];
        assert!(answer.found && answer.confidence > 0.8, "{answer:?}");
        let truth = camera.geometry().cell_at_world(target.0, target.1).unwrap();
        assert!(
            camera.geometry().cell_distance(answer.cell, truth) <= 1.5,
            "seed {seed}: {answer:?}"
        );
        assert_eq!(live.analyses(), step + 1);
        assert!(
            live.plan(ENTRANCE).unwrap().is_none(),
            "nothing left to plan"
        );
    }
}

/// The centre of search cell `c` of the office floor at 1 m cells.
fn live_centre(map: &OccupancyGrid, c: usize) -> (f64, f64) {
    SearchGrid::from_occupancy(map, &params())
        .unwrap()
        .cell_centre_world(c)
}

#[test]
fn a_reading_updates_what_it_names_and_reports_what_it_cannot_use() {
    let (map, _) = floor();
    let mut live = LiveSearch::new(
        setup("robot1", &["coke", "cereal"], 0),
        &baseline(),
        &map,
        ENTRANCE,
    )
    .unwrap();
    let here = live.plan(ENTRANCE).unwrap().unwrap().from;
    let before: Vec<f64> = (0..2).map(|i| live.state().belief(i).get(here)).collect();
    let sensor = Pose2 {
        x: ENTRANCE.0,
        y: ENTRANCE.1,
        yaw: 0.0,
    };
    let reading = Reading {
        sensor,
        searched: vec!["coke".into()],
        sightings: vec![
            Sighting {
                name: "teapot".into(),
                place: Place::Unknown,
            },
            Sighting {
                name: "cereal".into(),
                place: Place::RangeBearing {
                    range: f64::NAN,
                    bearing: 0.0,
                },
            },
        ],
    };
    let observed = live.observe(&reading).unwrap();
    assert_eq!(observed.view, here);
    assert_eq!(observed.ignored.len(), 2, "{observed:?}");
    assert!(observed.ignored[0].contains("teapot"));
    assert!(observed.ignored[1].contains("cereal") && observed.ignored[1].contains("NaN"));
    assert!(
        live.state().belief(0).get(here) < before[0] / 2.0,
        "coke searched, not seen"
    );
    assert_eq!(
        live.state().belief(1).get(here),
        before[1],
        "cereal: nothing usable"
    );
    // A located detection two cells east makes that cell the most probable.
    let seen = Reading {
        sensor,
        searched: vec!["cereal".into()],
        sightings: vec![Sighting {
            name: "cereal".into(),
            place: Place::RangeBearing {
                range: 2.0,
                bearing: 0.0,
            },
        }],
    };
    live.observe(&seen).unwrap();
    let cell = live.state().belief(1).argmax();
    let (x, y) = live.cell_centre(cell);
    assert!(
        (x - 1.0).abs() < 1e-9 && (y - 7.0).abs() < 1e-9,
        "({x}, {y})"
    );
    let heat = live.heat_map(1);
    assert_eq!(heat[cell], 100);
    assert!(heat.iter().all(|&h| (-1..=100).contains(&h)));
    assert_eq!(heat.iter().filter(|&&h| h == -1).count(), 48 * 15 - 352);
    // A sensor off the map changes nothing.
    let off = Reading {
        sensor: Pose2 {
            x: 100.0,
            y: 0.0,
            yaw: 0.0,
        },
        ..seen
    };
    assert!(live.observe(&off).is_err());
    assert_eq!(live.analyses(), 2);
}

#[test]
fn a_map_of_another_size_is_refused_and_a_failed_goal_is_not_chosen_again() {
    let (map, _) = floor();
    let mut live =
        LiveSearch::new(setup("robot1", &["coke"], 0), &baseline(), &map, ENTRANCE).unwrap();
    let small = OccupancyGrid::filled(20, 20, 0.1, 0);
    let err = live.set_map(&small).unwrap_err();
    assert!(err.to_string().contains("replace the 48x15"), "{err}");
    let first = live.plan(ENTRANCE).unwrap().unwrap();
    live.goal_failed(first.goal);
    for _ in 0..5 {
        assert_ne!(live.plan(ENTRANCE).unwrap().unwrap().goal, first.goal);
    }
    live.set_map(&map).unwrap();
    let mut again = false;
    for _ in 0..20 {
        again |= live.plan(ENTRANCE).unwrap().unwrap().goal == first.goal;
    }
    assert!(again, "a new map forgets the failed goal");
}

#[test]
fn teammates_merge_packets_and_a_bad_packet_changes_nothing() {
    let (map, _) = floor();
    let mut a =
        LiveSearch::new(setup("robot1", &["coke"], 0), &baseline(), &map, ENTRANCE).unwrap();
    let mut b =
        LiveSearch::new(setup("robot2", &["coke"], 1), &baseline(), &map, ENTRANCE).unwrap();
    let targets = vec![("coke".to_string(), 0.5, 7.5)];
    let mut camera = GridCamera::new(&map, params(), TEAM_SENSOR, &targets, 1).unwrap();
    let sensor = Pose2 {
        x: 0.5,
        y: 7.5,
        yaw: 0.0,
    };
    for _ in 0..3 {
        a.observe(&camera.read(sensor).unwrap()).unwrap();
    }
    assert!(a.all_found());
    let mut bad = a.packet(1.0, sensor);
    bad.beliefs[5] = f32::NAN;
    let before = b.state().belief(0).clone();
    let err = b.receive(&bad).unwrap_err();
    assert!(err.to_string().contains("robot1"), "{err}");
    assert_eq!(b.state().belief(0), &before);
    let good = a.packet(2.0, sensor);
    assert!(matches!(
        b.receive(&good),
        Ok(crate::Receipt::Merged { targets: 1 })
    ));
    assert!(b.all_found(), "the discovery flag travels");
    assert_ne!(b.state().belief(0), &before);
    assert!(matches!(b.receive(&good), Ok(crate::Receipt::Stale { .. })));
}
