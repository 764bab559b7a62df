//! The semantic map as a long-running service (what the `semantic_map` ROS node wraps): a knowledge base on
//! disk that takes perception results as they arrive, answers where the objects are, and saves itself
//! after every change (write-new-then-rename, so the last good file survives any failure).

use std::path::{Path, PathBuf};

use crate::reading::ObjectClasses;
use crate::{Error, KnowledgeBase, Observation, RoomModel};

/// Where one object is, as seen from one room: a probability per place of the room, plus "none" (not in
/// this room).
#[derive(Clone, Debug, PartialEq)]
pub struct Marginal {
    /// The object's name.
    pub object: String,
    /// The room.
    pub room: String,
    /// The room's places, in the map's order.
    pub places: Vec<String>,
    /// P(object at place), same order as `places`.
    pub probabilities: Vec<f64>,
    /// P(object at none of the room's places).
    pub p_none: f64,
    /// The object's volume (for occlusion: a larger object can hide a smaller one at the same place).
    pub volume: f64,
}

/// A knowledge base bound to its file, with the room models read from it.
#[derive(Debug)]
pub struct LiveMap {
    kb: KnowledgeBase,
    rooms: Vec<RoomModel>,
    classes: ObjectClasses,
    path: PathBuf,
}

impl LiveMap {
    /// Continues the knowledge base saved at `kb_path` when the file exists (a corrupt file is an error,
    /// never overwritten), else starts from the map program `map` with no evidence and saves it there.
    pub fn open(map: &Path, kb_path: &Path) -> Result<LiveMap, Error> {
        let kb = match KnowledgeBase::load(kb_path) {
            Ok(kb) => kb,
            Err(Error::KbMissing(_)) => {
                let kb = KnowledgeBase::from_map_file(map)?;
                kb.save(kb_path)?;
                kb
            }
            Err(e) => return Err(e),
        };
        let rooms = RoomModel::all_from_kb(&kb)
            .map_err(|e| Error::Room(format!("{}: {e}", map.display())))?;
        let classes = ObjectClasses::of(&kb)?;
        Ok(LiveMap {
            kb,
            rooms,
            classes,
            path: kb_path.to_path_buf(),
        })
    }

    /// The class of every movable object of the map.
    pub fn classes(&self) -> &ObjectClasses {
        &self.classes
    }

    /// The room whose viewpoint (a waypoint that views a place) `viewpoint` is.
    pub fn room_of_viewpoint(&self, viewpoint: &str) -> Option<&RoomModel> {
        self.rooms.iter().find(|r| {
            r.waypoints
                .iter()
                .any(|w| w.name == viewpoint && w.views.is_some())
        })
    }

    /// The time a reading stamped `time` is recorded at, all in the knowledge base's units, with `present` the
    /// reader's clock: the clock is monotonic and bounded. A reading more than `tolerance` after the present, or
    /// more than `tolerance` before the newest evidence (the knowledge base's clock), is refused with the
    /// reason; one within `tolerance` before the newest evidence is recorded at the newest evidence's time.
    pub fn reading_time(&self, time: i64, present: i64, tolerance: i64) -> Result<i64, Error> {
        let newest = self.kb.now();
        if time > present.saturating_add(tolerance) {
            return Err(Error::Room(format!(
                "its time {time} is in the future: the present is {present} (tolerance {tolerance})"
            )));
        }
        if time < newest.saturating_sub(tolerance) {
            return Err(Error::Room(format!(
                "its time {time} is before the newest evidence, at {newest} (tolerance {tolerance})"
            )));
        }
        Ok(time.max(newest))
    }

    /// The rooms of the map.
    pub fn rooms(&self) -> &[RoomModel] {
        &self.rooms
    }

    /// The knowledge base.
    pub fn kb(&self) -> &KnowledgeBase {
        &self.kb
    }

    /// Records what one view from `viewpoint` at `time` showed (`(object, seen)` for every object looked
    /// for) and saves the knowledge base. Times before the knowledge base's clock count as its clock (the
    /// clock never goes back). An unknown viewpoint or object is an error and changes nothing.
    pub fn record(
        &mut self,
        viewpoint: &str,
        results: &[(String, bool)],
        time: i64,
    ) -> Result<(), Error> {
        let room = self.room_of_viewpoint(viewpoint).ok_or_else(|| {
            Error::Room(format!("{viewpoint} is not a waypoint that views a place"))
        })?;
        for (object, _) in results {
            if !room.objects.iter().any(|o| &o.name == object) {
                return Err(Error::Room(format!(
                    "{object} is not an object the map looks for"
                )));
            }
        }
        let time = time.max(self.kb.now());
        self.kb.set_now(time)?;
        for (object, seen) in results {
            self.kb.add_observation(Observation {
                object: object.clone(),
                viewpoint: viewpoint.to_string(),
                time,
                seen: *seen,
            });
        }
        self.kb.save(&self.path)
    }

    /// Where each of `objects` (all the room's objects when empty) is, seen from `room` at time `now`.
    pub fn marginals(
        &self,
        room: &str,
        objects: &[String],
        now: i64,
    ) -> Result<Vec<Marginal>, Error> {
        let model = self
            .rooms
            .iter()
            .find(|r| r.name == room)
            .ok_or_else(|| Error::Room(format!("the map has no room {room}")))?;
        let names: Vec<String> = if objects.is_empty() {
            model.objects.iter().map(|o| o.name.clone()).collect()
        } else {
            objects.to_vec()
        };
        let values = model.location_names();
        names
            .iter()
            .map(|name| {
                let object = model
                    .objects
                    .iter()
                    .find(|o| &o.name == name)
                    .ok_or_else(|| {
                        Error::Room(format!("{name} is not an object the map looks for"))
                    })?;
                let p = self.kb.joint_location_posterior(
                    room,
                    std::slice::from_ref(name),
                    &values,
                    now,
                )?;
                Ok(Marginal {
                    object: name.clone(),
                    room: room.to_string(),
                    places: model.places.clone(),
                    probabilities: p[..model.places.len()].to_vec(),
                    p_none: p[model.places.len()],
                    volume: object.volume,
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kitchen() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/kitchen.pl")
    }

    #[test]
    fn evidence_moves_the_marginals_is_saved_and_survives_a_restart() {
        let dir = tempfile::tempdir().unwrap();
        let kb_path = dir.path().join("kb.pl");
        let mut map = LiveMap::open(&kitchen(), &kb_path).unwrap();
        assert!(kb_path.exists(), "a new knowledge base is saved at once");
        let prior = map.marginals("kitchen", &["coke".into()], 0).unwrap();
        assert_eq!(prior[0].places, vec!["table_1", "table_2"]);
        assert!(
            (prior[0].probabilities[0] - 1.0 / 3.0).abs() < 1e-9,
            "{prior:?}"
        );
        map.record(
            "table_1_south",
            &[("coke".into(), true), ("cereal".into(), false)],
            5,
        )
        .unwrap();
        let after = map.marginals("kitchen", &[], 5).unwrap();
        let coke = after.iter().find(|m| m.object == "coke").unwrap();
        let cereal = after.iter().find(|m| m.object == "cereal").unwrap();
        assert!(coke.probabilities[0] > 0.8, "{coke:?}");
        assert!(cereal.probabilities[0] < 0.2, "{cereal:?}");
        let total: f64 = coke.probabilities.iter().sum::<f64>() + coke.p_none;
        assert!((total - 1.0).abs() < 1e-9);
        assert!(cereal.volume > coke.volume);

        let reopened = LiveMap::open(&kitchen(), &kb_path).unwrap();
        assert_eq!(reopened.kb().observations().len(), 2);
        assert_eq!(reopened.marginals("kitchen", &[], 5).unwrap(), after);
    }

    #[test]
    fn a_second_reading_of_a_view_in_the_same_time_unit_replaces_the_first() {
        let dir = tempfile::tempdir().unwrap();
        let mut map = LiveMap::open(&kitchen(), &dir.path().join("kb.pl")).unwrap();
        map.record("table_1_south", &[("coke".into(), false)], 3)
            .unwrap();
        map.record("table_1_south", &[("coke".into(), true)], 3)
            .unwrap();
        let seen_once = map.marginals("kitchen", &["coke".into()], 3).unwrap();
        assert_eq!(map.kb().observations().len(), 1);
        assert!(map.kb().observations()[0].seen);
        let mut fresh = LiveMap::open(&kitchen(), &dir.path().join("other.pl")).unwrap();
        fresh
            .record("table_1_south", &[("coke".into(), true)], 3)
            .unwrap();
        assert_eq!(
            fresh.marginals("kitchen", &["coke".into()], 3).unwrap(),
            seen_once
        );
        // In a later time unit it is a new observation.
        map.record("table_1_south", &[("coke".into(), false)], 4)
            .unwrap();
        assert_eq!(map.kb().observations().len(), 2);
    }

    #[test]
    fn unknown_names_are_errors_and_change_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let kb_path = dir.path().join("kb.pl");
        let mut map = LiveMap::open(&kitchen(), &kb_path).unwrap();
        let saved = std::fs::read_to_string(&kb_path).unwrap();
        let err = map
            .record("entrance", &[("coke".into(), true)], 1)
            .unwrap_err();
        assert!(
            err.to_string()
                .contains("entrance is not a waypoint that views"),
            "{err}"
        );
        let err = map
            .record("table_1_south", &[("spoon".into(), true)], 1)
            .unwrap_err();
        assert!(err.to_string().contains("spoon"), "{err}");
        assert!(map
            .marginals("garage", &[], 1)
            .unwrap_err()
            .to_string()
            .contains("garage"));
        assert!(map.marginals("kitchen", &["spoon".into()], 1).is_err());
        assert_eq!(map.kb().observations().len(), 0);
        assert_eq!(std::fs::read_to_string(&kb_path).unwrap(), saved);
    }

    #[test]
    fn the_clock_refuses_the_far_future_and_the_far_past_and_the_prior_is_defined_at_any_time() {
        let dir = tempfile::tempdir().unwrap();
        let mut map = LiveMap::open(&kitchen(), &dir.path().join("kb.pl")).unwrap();
        // A DetectionArray stamped 4e9 s is 66_666_666 minutes; the present is ~28_000_000 minutes.
        let err = map.reading_time(66_666_666, 28_000_000, 1).unwrap_err();
        assert!(err.to_string().contains("in the future"), "{err}");
        assert_eq!(
            map.reading_time(28_000_001, 28_000_000, 1).unwrap(),
            28_000_001
        );
        map.record("table_1_south", &[("coke".into(), true)], 28_000_000)
            .unwrap();
        let err = map.reading_time(27_999_990, 28_000_000, 1).unwrap_err();
        assert!(
            err.to_string().contains("before the newest evidence"),
            "{err}"
        );
        assert_eq!(
            map.reading_time(27_999_999, 28_000_000, 1).unwrap(),
            28_000_000
        );
        // The prior before the newest evidence: the evidence counts as fresh, never as "negative age".
        let at_evidence = map.marginals("kitchen", &[], 28_000_000).unwrap();
        for t in [0, 27_999_999, i64::MIN / 2] {
            assert_eq!(
                map.marginals("kitchen", &[], t).unwrap(),
                at_evidence,
                "at {t}"
            );
        }
        let much_later = map.marginals("kitchen", &[], i64::MAX / 2).unwrap();
        assert!(
            much_later.iter().all(|m| m.p_none.is_finite()),
            "{much_later:?}"
        );
    }

    #[test]
    fn a_corrupt_knowledge_base_is_reported_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let kb_path = dir.path().join("kb.pl");
        std::fs::write(&kb_path, "is_in(coke, table_1).\n").unwrap();
        let err = LiveMap::open(&kitchen(), &kb_path).unwrap_err();
        assert!(err.to_string().contains("kb.pl"), "{err}");
        assert_eq!(
            std::fs::read_to_string(&kb_path).unwrap(),
            "is_in(coke, table_1).\n"
        );
    }
}
