//! A simulated house for the search: where the objects really are, a noisy detector, and occlusion that
//! persists per viewpoint (a property of the arrangement: the same in every run while the objects stay, a
//! separate draw for the opposite side; or a staged scene). A view's detector result persists within a run (the same view shows
//! the same thing) and is drawn afresh in the next run. Objects can be moved between runs. Deterministic
//! under its seeds.

use std::collections::HashMap;

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use semanticmap::RoomModel;

use crate::Error;

/// What the room controller drives: the simulated [`World`], or a real robot (the `room_planner` ROS node
/// drives `move_base` and waits for the camera's detections).
pub trait Robot {
    /// A run starts.
    fn start_run(&mut self);
    /// Goes to waypoint `w` of `room`; an error (the way is blocked) ends the run.
    fn move_to(&mut self, room: &RoomModel, w: usize) -> Result<(), Error>;
    /// Looks from waypoint `w`: for each of `room`'s objects, whether the detector reports it (`None` if `w`
    /// views no place).
    fn view(&mut self, room: &RoomModel, w: usize) -> Result<Option<Vec<bool>>, Error>;
}

impl Robot for World {
    fn start_run(&mut self) {
        World::start_run(self);
    }

    /// The simulated robot is where the controller says: moving always succeeds.
    fn move_to(&mut self, _room: &RoomModel, _w: usize) -> Result<(), Error> {
        Ok(())
    }

    fn view(&mut self, room: &RoomModel, w: usize) -> Result<Option<Vec<bool>>, Error> {
        Ok(World::view(self, room, w))
    }
}

/// The ground truth and the simulated detector.
pub struct World {
    objects: Vec<String>,
    at: Vec<Option<String>>,
    rng: ChaCha8Rng,
    occlusion: Occlusion,
    views: HashMap<String, Vec<(String, bool)>>,
}

/// Which views hide a smaller object behind a larger one at the same place.
#[derive(Clone, Debug)]
enum Occlusion {
    /// Drawn from this seed with the room model's occlusion probabilities: one fixed draw per (viewpoint,
    /// objects, place).
    Drawn(u64),
    /// A staged scene: exactly these (viewpoint, hidden object) pairs, whenever an object that can hide it
    /// shares the place that viewpoint views.
    Staged(Vec<(String, String)>),
}

impl World {
    /// A world where object `placement[k].0` is at place `placement[k].1` (`None` = not in the house); the
    /// detector's noise is drawn from `seed`, and so are the occlusions unless a staged scene
    /// ([`World::with_staged_occlusions`]) fixes them.
    pub fn new(placement: &[(&str, Option<&str>)], seed: u64) -> World {
        World {
            objects: placement.iter().map(|p| p.0.to_string()).collect(),
            at: placement.iter().map(|p| p.1.map(str::to_string)).collect(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            occlusion: Occlusion::Drawn(seed),
            views: HashMap::new(),
        }
    }

    /// A staged scene instead of drawn occlusions: from viewpoint `hidden[k].0`, object `hidden[k].1` is
    /// hidden whenever an object that can hide it shares the place that viewpoint views; no other view hides
    /// anything.
    pub fn with_staged_occlusions(mut self, hidden: &[(&str, &str)]) -> World {
        self.occlusion = Occlusion::Staged(
            hidden
                .iter()
                .map(|&(w, o)| (w.to_string(), o.to_string()))
                .collect(),
        );
        self
    }

    /// Whether `large` hides `small` at `place` seen from viewpoint `w` (prior probability `p`): one fixed draw
    /// per (viewpoint, objects, place) and world seed, or what the staged scene says.
    fn hides(&self, w: &str, large: &str, small: &str, place: &str, p: f64) -> bool {
        match &self.occlusion {
            Occlusion::Drawn(seed) => {
                // FNV-1a over the names: a stable key, so the draw does not depend on the order of views.
                let mut h: u64 = 0xcbf2_9ce4_8422_2325;
                for b in [w, large, small, place].join("\u{1f}").bytes() {
                    h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
                }
                ChaCha8Rng::seed_from_u64(seed ^ h).gen::<f64>() < p
            }
            Occlusion::Staged(hidden) => hidden.iter().any(|(v, o)| v == w && o == small),
        }
    }

    /// Moves `object` to `place` (`None` = out of the house); takes effect from the next run.
    pub fn move_object(&mut self, object: &str, place: Option<&str>) -> Result<(), Error> {
        let k = self
            .objects
            .iter()
            .position(|o| o == object)
            .ok_or_else(|| Error::Room(format!("the world has no object {object}")))?;
        self.at[k] = place.map(str::to_string);
        Ok(())
    }

    /// Where `object` really is.
    pub fn location(&self, object: &str) -> Option<&str> {
        let k = self.objects.iter().position(|o| o == object)?;
        self.at[k].as_deref()
    }

    /// A new run starts: every view is drawn afresh from now on.
    pub fn start_run(&mut self) {
        self.views.clear();
    }

    /// What the detector reports, for each of `room`'s objects, when the robot looks from waypoint `w`
    /// (`None` if `w` views no place). Repeating a view within a run repeats its result.
    pub fn view(&mut self, room: &RoomModel, w: usize) -> Option<Vec<bool>> {
        let place = room.places[room.waypoints[w].views?].clone();
        let key = room.waypoints[w].name.clone();
        if !self.views.contains_key(&key) {
            let mut result = Vec::new();
            for (i, o) in room.objects.iter().enumerate() {
                let here = self.location(&o.name) == Some(place.as_str());
                let hidden =
                    here && room.occlusions.iter().filter(|&&(_, x, _)| x == i).any(
                        |&(z, _, p)| {
                            let large = &room.objects[z].name;
                            self.location(large) == Some(place.as_str())
                                && self.hides(&key, large, &o.name, &place, p)
                        },
                    );
                let rate = if here && !hidden {
                    o.true_positive
                } else {
                    o.false_positive
                };
                result.push((o.name.clone(), self.rng.gen::<f64>() < rate));
            }
            self.views.insert(key.clone(), result);
        }
        let cached = &self.views[&key];
        Some(
            room.objects
                .iter()
                .map(|o| cached.iter().any(|(n, s)| n == &o.name && *s))
                .collect(),
        )
    }
}
