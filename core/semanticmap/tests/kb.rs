//! The knowledge base on disk: round trip, missing and corrupted files, write-new-then-rename.

use std::path::PathBuf;

use semanticmap::{Error, KnowledgeBase, Observation, RoomModel};

fn kitchen_map() -> String {
    semanticmap::read_map(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../maps/kitchen.pl"
    )))
    .unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("semanticmap-test-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn kb_with_evidence() -> KnowledgeBase {
    let mut kb = KnowledgeBase::from_program(&kitchen_map()).unwrap();
    for (object, viewpoint, seen) in [
        ("coke", "table_1_north", true),
        ("cereal", "table_1_north", true),
        ("coke", "table_2_west", false),
    ] {
        kb.add_observation(Observation {
            object: object.into(),
            viewpoint: viewpoint.into(),
            time: 0,
            seen,
        });
    }
    kb.set_now(3).unwrap();
    kb
}

fn names() -> (Vec<String>, Vec<String>) {
    (
        vec!["cereal".into(), "coke".into()],
        vec!["table_1".into(), "table_2".into(), "none".into()],
    )
}

#[test]
fn saved_knowledge_base_reloads_with_the_same_posterior() {
    let dir = temp_dir("roundtrip");
    let path = dir.join("kb.pl");
    let kb = kb_with_evidence();
    kb.save(&path).unwrap();
    let back = KnowledgeBase::load(&path).unwrap();
    assert_eq!(back.observations(), kb.observations());
    assert_eq!(back.now(), 3);
    let (objects, values) = names();
    let a = kb
        .joint_location_posterior("kitchen", &objects, &values, 3)
        .unwrap();
    let b = back
        .joint_location_posterior("kitchen", &objects, &values, 3)
        .unwrap();
    assert_eq!(a, b);
    // The evidence moved the belief: coke is now most likely on table_1.
    let coke_t1: f64 = (0..3).map(|c| a[c * 3]).sum();
    assert!(coke_t1 > 0.6, "P(coke at table_1) = {coke_t1}");
    // The saved file is itself a ProbLog program with the evidence.
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("evidence(seen(coke,table_1_north,3,0),true)."));
}

#[test]
fn old_evidence_is_weaker() {
    let kb = kb_with_evidence();
    let (objects, values) = names();
    let fresh = kb
        .joint_location_posterior("kitchen", &objects, &values, 0)
        .unwrap();
    let old = kb
        .joint_location_posterior("kitchen", &objects, &values, 100)
        .unwrap();
    let p = |j: &[f64]| (0..3).map(|c| j[c * 3]).sum::<f64>();
    assert!(
        p(&old) < p(&fresh) && p(&old) > 1.0 / 3.0,
        "fresh {} old {}",
        p(&fresh),
        p(&old)
    );
}

#[test]
fn a_missing_file_is_a_clear_error() {
    let path = temp_dir("missing").join("nope.pl");
    match KnowledgeBase::load(&path) {
        Err(Error::KbMissing(p)) => assert!(p.ends_with("nope.pl")),
        other => panic!("expected KbMissing, got {other:?}"),
    }
}

#[test]
fn a_corrupted_file_names_its_line_and_is_left_alone() {
    let dir = temp_dir("corrupt");
    let path = dir.join("kb.pl");
    kb_with_evidence().save(&path).unwrap();
    let good = std::fs::read_to_string(&path).unwrap();
    let n_lines = good.lines().count();
    // A damaged evidence line.
    let bad = format!("{good}evidence(seen(coke,table_1_north,3,0),maybe).\n");
    std::fs::write(&path, &bad).unwrap();
    match KnowledgeBase::load(&path) {
        Err(Error::KbCorrupt { line, msg, .. }) => {
            assert_eq!(line, n_lines + 1, "{msg}");
        }
        other => panic!("expected KbCorrupt, got {other:?}"),
    }
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        bad,
        "loading must not touch the file"
    );
    // A truncated file (the evidence section cut off).
    std::fs::write(&path, &good[..good.len() / 3]).unwrap();
    assert!(matches!(
        KnowledgeBase::load(&path),
        Err(Error::KbCorrupt { .. })
    ));
    // Broken ProbLog in the program part.
    std::fs::write(&path, good.replacen("room(kitchen).", "room(kitchen", 1)).unwrap();
    let err = KnowledgeBase::load(&path).unwrap_err().to_string();
    assert!(err.contains("kb.pl"), "{err}");
}

#[test]
fn a_failed_save_keeps_the_last_good_file() {
    let dir = temp_dir("save");
    let path = dir.join("kb.pl");
    let kb = kb_with_evidence();
    kb.save(&path).unwrap();
    let good = std::fs::read_to_string(&path).unwrap();
    // Saving where the new file cannot be renamed into place (the target is a non-empty directory).
    let blocked = dir.join("blocked");
    std::fs::create_dir_all(blocked.join("inside")).unwrap();
    assert!(matches!(kb.save(&blocked), Err(Error::KbIo { .. })));
    assert!(blocked.join("inside").is_dir());
    // No temporary file is left behind, and the good file is intact.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".new-"))
        .collect();
    assert!(leftovers.is_empty());
    assert_eq!(std::fs::read_to_string(&path).unwrap(), good);
    // A save to a directory that does not exist fails cleanly.
    assert!(KnowledgeBase::load(&path).is_ok());
    assert!(matches!(
        kb.save(&dir.join("no/such/dir/kb.pl")),
        Err(Error::KbIo { .. })
    ));
}

#[test]
fn the_room_model_comes_from_the_map() {
    let kb = KnowledgeBase::from_program(&kitchen_map()).unwrap();
    let room = RoomModel::from_kb(&kb, "kitchen").unwrap();
    assert_eq!(room.places, vec!["table_1", "table_2"]);
    assert_eq!(room.waypoints.len(), 5);
    assert_eq!(room.waypoints[room.entrance].name, "entrance");
    assert_eq!(room.viewpoints().len(), 4);
    let names: Vec<&str> = room.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, vec!["cereal", "coke"]);
    // Only the larger cereal box hides the coke: p = 0.2 (1 − 6.6/16.6).
    assert_eq!(room.occlusions.len(), 1);
    let (z, x, p) = room.occlusions[0];
    assert_eq!(
        (room.objects[z].name.as_str(), room.objects[x].name.as_str()),
        ("cereal", "coke")
    );
    assert!((p - 0.2 * (1.0 - 6.6 / 16.6)).abs() < 1e-12);
    assert!((room.objects[1].true_positive - 0.98).abs() < 1e-12);
    assert!((room.objects[1].false_positive - 0.01).abs() < 1e-12);
}

#[test]
fn a_place_seen_from_one_side_only_is_rejected() {
    let map = kitchen_map().replace("views(table_2_east, table_2).", "");
    let kb = KnowledgeBase::from_program(&map).unwrap();
    let err = RoomModel::from_kb(&kb, "kitchen").unwrap_err().to_string();
    assert!(
        err.contains("table_2") && err.contains("at least two"),
        "{err}"
    );
    let err = RoomModel::from_kb(&kb, "garage").unwrap_err().to_string();
    assert!(err.contains("garage"), "{err}");
}

#[test]
fn maps_share_their_rules_through_consult() {
    // Both maps consult maps/objects.pl: the expanded programs hold its rules once, no directive is left,
    // and the kitchen's room model reads the shared objects and perception model.
    let kitchen = kitchen_map();
    let house = semanticmap::read_map(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../maps/house.pl"
    )))
    .unwrap();
    for map in [&kitchen, &house] {
        assert!(!map.contains(":- consult("));
        assert_eq!(map.matches("detector(0.6, 0.38, 0.3, 0.29).").count(), 1);
    }
    let kb = KnowledgeBase::from_program(&kitchen).unwrap();
    let room = RoomModel::from_kb(&kb, "kitchen").unwrap();
    assert_eq!(room.objects.len(), 2);
    // A consulted file that is missing, or a file consulting itself, is an error naming file and line.
    let dir = temp_dir("consult");
    let top = dir.join("top.pl");
    std::fs::write(&top, "room(r).\n:- consult('absent.pl').\n").unwrap();
    let err = semanticmap::read_map(&top).unwrap_err().to_string();
    assert!(
        err.contains("top.pl:2") && err.contains("absent.pl"),
        "{err}"
    );
    std::fs::write(&top, "room(r).\n\n:- consult(top.pl).\n").unwrap();
    let err = semanticmap::read_map(&top).unwrap_err().to_string();
    assert!(err.contains("top.pl:3") && err.contains("itself"), "{err}");
}

/// The joint posterior of cereal and coke in the kitchen at `now` from the knowledge base's saved program,
/// loaded from scratch with the joint as a query rule.
fn joint_from_scratch(kb: &KnowledgeBase, now: i64) -> Vec<f64> {
    let (_, values) = names();
    let src = format!(
        "{}s(L0,L1) :- located(cereal,kitchen,L0), located(coke,kitchen,L1).\nquery(s(_,_)).\n",
        kb.source(now)
    );
    let mut engine = problog::Engine::from_source(&src).unwrap();
    let mut joint = vec![0.0; 9];
    for (text, p) in engine.query_all().unwrap() {
        let Some(args) = text.strip_prefix("s(").and_then(|t| t.strip_suffix(')')) else {
            continue;
        };
        let (a, b) = args.split_once(',').unwrap();
        let at = |v: &str| values.iter().position(|x| x == v).unwrap();
        joint[at(a) * 3 + at(b)] += p;
    }
    joint
}

#[test]
fn answers_after_any_history_equal_a_fresh_load_of_the_saved_program() {
    // One knowledge base answers a question after every change (its engine is kept and updated); each
    // answer must equal loading the saved program from scratch. The clock moves every third step (every
    // aged observation is retracted and re-added; every second move builds a new engine), and every step
    // also asks about an earlier time.
    let mut kb = KnowledgeBase::from_program(&kitchen_map()).unwrap();
    let room = RoomModel::from_kb(&kb, "kitchen").unwrap();
    let (objects, values) = names();
    let views = [
        "table_1_north",
        "table_2_west",
        "table_1_south",
        "table_2_east",
    ];
    let mut moved = false;
    for step in 0..14 {
        if step % 3 == 2 {
            let later = kb.now() + 4;
            kb.set_now(later).unwrap();
        }
        kb.add_observation(Observation {
            object: objects[step % 2].clone(),
            viewpoint: views[step % 4].into(),
            time: kb.now(),
            seen: step % 5 != 1,
        });
        for now in [kb.now(), kb.now() - 5] {
            let kept = kb
                .joint_location_posterior("kitchen", &objects, &values, now)
                .unwrap();
            let scratch = joint_from_scratch(&kb, now);
            for (a, b) in kept.iter().zip(&scratch) {
                assert!(
                    (a - b).abs() < 1e-12,
                    "step {step}, now {now}: {kept:?} vs {scratch:?}"
                );
            }
            moved |= kept
                != joint_from_scratch(&KnowledgeBase::from_program(&kitchen_map()).unwrap(), now);
        }
    }
    assert!(moved, "the evidence never moved the belief");
    // The occlusion posterior of the updated engine equals that of a clone's new one.
    let kept = kb.hidden_posterior(&room, kb.now()).unwrap();
    let fresh = kb.clone().hidden_posterior(&room, kb.now()).unwrap();
    for (a, b) in kept.table().iter().zip(fresh.table()) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
    assert!(kept.table().iter().any(|&p| p > 0.0 && p < 1.0));
}

#[test]
fn a_map_using_the_clock_predicate_is_refused() {
    for extra in ["now(7).", "fresh(X) :- now(T), T < 10, object(X)."] {
        let map = format!("{}\n{extra}\n", kitchen_map());
        let err = KnowledgeBase::from_program(&map).unwrap_err().to_string();
        assert!(err.contains("now/1"), "{extra}: {err}");
    }
}
