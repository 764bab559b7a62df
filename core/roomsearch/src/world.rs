//! A simulated house for the search: where the objects really are, a noisy detector, and occlusion that
//! persists per viewpoint within a run (the same view shows the same thing; the opposite side is drawn
//! afresh). Objects can be moved between runs. Deterministic under its seed.

use std::collections::HashMap;

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::room::RoomModel;
use crate::Error;

/// The ground truth and the simulated detector.
pub struct World {
    objects: Vec<String>,
    at: Vec<Option<String>>,
    rng: ChaCha8Rng,
    views: HashMap<String, Vec<(String, bool)>>,
}

impl World {
    /// A world where object `placement[k].0` is at place `placement[k].1` (`None` = not in the house).
    pub fn new(placement: &[(&str, Option<&str>)], seed: u64) -> World {
        World {
            objects: placement.iter().map(|p| p.0.to_string()).collect(),
            at: placement.iter().map(|p| p.1.map(str::to_string)).collect(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            views: HashMap::new(),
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
                            // Draw for every occluder so the random stream does not depend on the placement.
                            let draw = self.rng.gen::<f64>() < p;
                            draw && self.location(&room.objects[z].name) == Some(place.as_str())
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
