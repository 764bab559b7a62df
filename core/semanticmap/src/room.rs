//! The room model, read from the semantic map: places, waypoints, the objects sought and the perception
//! model's numbers (detector rates of a fresh observation, occlusion probabilities).
//!
//! The map must define, for room `R`: `room(R)`, `in_room(P, R)` with `place(P)` for each object location,
//! `waypoint(W, R)` for each robot waypoint, `entrance(W, R)` for one of them, `views(W, P)` for each
//! waypoint that looks at a place (at least two per place: opposite sides), `object(X)` with `volume(X, V)`,
//! `detection(X, Age, TP, FP)` and `occlusion_probability(Large, Small, P)`.

use crate::kb::{atom_name, number, KnowledgeBase};
use crate::Error;

/// A robot waypoint of a room.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoint {
    /// Its name in the map.
    pub name: String,
    /// The place (index into [`RoomModel::places`]) seen from here; `None` for the entrance.
    pub views: Option<usize>,
}

/// An object sought, with the numbers its observation model needs.
#[derive(Clone, Debug, PartialEq)]
pub struct SoughtObject {
    /// Its name in the map.
    pub name: String,
    /// Its volume (larger objects can hide smaller ones).
    pub volume: f64,
    /// P(detected | in view and not hidden) for a fresh observation.
    pub true_positive: f64,
    /// P(detected | not in view, or hidden) for a fresh observation.
    pub false_positive: f64,
}

/// One room as the POMDP-IR sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct RoomModel {
    /// The room's name.
    pub name: String,
    /// The object locations (tables, counters…) of the room.
    pub places: Vec<String>,
    /// The waypoints; [`RoomModel::entrance`] indexes the entrance.
    pub waypoints: Vec<Waypoint>,
    /// Index of the entrance waypoint.
    pub entrance: usize,
    /// The objects sought.
    pub objects: Vec<SoughtObject>,
    /// `(large, small, p)`: object `large` hides object `small` at the same place from a viewpoint with
    /// prior probability `p` (the same in every run; another draw from the opposite viewpoint).
    pub occlusions: Vec<(usize, usize, f64)>,
}

fn name_of(args: &[problog::Term], i: usize, what: &str) -> Result<String, Error> {
    args.get(i)
        .and_then(atom_name)
        .map(str::to_string)
        .ok_or_else(|| Error::Room(format!("{what}: argument {} is not an atom", i + 1)))
}

fn number_of(args: &[problog::Term], i: usize, what: &str) -> Result<f64, Error> {
    args.get(i)
        .and_then(number)
        .ok_or_else(|| Error::Room(format!("{what}: argument {} is not a number", i + 1)))
}

impl RoomModel {
    /// Reads every room (`room(R)`) of the map; a map without rooms is an error.
    pub fn all_from_kb(kb: &KnowledgeBase) -> Result<Vec<RoomModel>, Error> {
        let mut rooms = Vec::new();
        for fact in kb.facts("room(R)")? {
            let name = fact
                .first()
                .and_then(crate::kb::atom_name)
                .ok_or_else(|| Error::Room("room/1 with a non-atom argument".into()))?;
            rooms.push(RoomModel::from_kb(kb, name)?);
        }
        if rooms.is_empty() {
            return Err(Error::Room("the map declares no room(R)".into()));
        }
        Ok(rooms)
    }

    /// Reads room `room` from the map.
    pub fn from_kb(kb: &KnowledgeBase, room: &str) -> Result<RoomModel, Error> {
        if kb.facts(&format!("room({room})"))?.is_empty() {
            return Err(Error::Room(format!("the map has no room({room})")));
        }
        let all_places: Vec<String> = kb
            .facts("place(P)")?
            .iter()
            .map(|a| name_of(a, 0, "place/1"))
            .collect::<Result<_, _>>()?;
        let places: Vec<String> = kb
            .facts(&format!("in_room(P,{room})"))?
            .iter()
            .map(|a| name_of(a, 0, "in_room/2"))
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .filter(|p| all_places.contains(p))
            .collect();
        if places.is_empty() {
            return Err(Error::Room(format!(
                "room {room} has no place (in_room(P,{room}), place(P))"
            )));
        }
        let views: Vec<(String, String)> = kb
            .facts("views(W,P)")?
            .iter()
            .map(|a| Ok((name_of(a, 0, "views/2")?, name_of(a, 1, "views/2")?)))
            .collect::<Result<_, Error>>()?;
        let mut waypoints = Vec::new();
        for a in kb.facts(&format!("waypoint(W,{room})"))? {
            let name = name_of(&a, 0, "waypoint/2")?;
            let seen: Vec<&String> = views.iter().filter(|v| v.0 == name).map(|v| &v.1).collect();
            let view = match seen.as_slice() {
                [] => None,
                [p] => Some(places.iter().position(|x| x == *p).ok_or_else(|| {
                    Error::Room(format!(
                        "waypoint {name} views {p}, which is not a place of room {room}"
                    ))
                })?),
                _ => {
                    return Err(Error::Room(format!(
                        "waypoint {name} views more than one place"
                    )))
                }
            };
            waypoints.push(Waypoint { name, views: view });
        }
        for (p, place) in places.iter().enumerate() {
            let n = waypoints.iter().filter(|w| w.views == Some(p)).count();
            if n < 2 {
                return Err(Error::Room(format!(
                    "place {place} of room {room} has {n} viewing waypoint(s): at least two opposite ones are needed"
                )));
            }
        }
        let entrances = kb.facts(&format!("entrance(W,{room})"))?;
        let entrance_name = match entrances.as_slice() {
            [a] => name_of(a, 0, "entrance/2")?,
            _ => {
                return Err(Error::Room(format!(
                    "room {room} needs exactly one entrance(W,{room}), found {}",
                    entrances.len()
                )))
            }
        };
        let entrance = waypoints
            .iter()
            .position(|w| w.name == entrance_name)
            .ok_or_else(|| {
                Error::Room(format!(
                    "entrance {entrance_name} is not a waypoint of room {room}"
                ))
            })?;
        let mut objects = Vec::new();
        for a in kb.facts("object(X)")? {
            let name = name_of(&a, 0, "object/1")?;
            let volume = match kb.facts(&format!("volume({name},V)"))?.as_slice() {
                [v] => number_of(v, 1, "volume/2")?,
                _ => {
                    return Err(Error::Room(format!(
                        "object {name} needs exactly one volume({name},V)"
                    )))
                }
            };
            let (true_positive, false_positive) =
                match kb.facts(&format!("detection({name},0,TP,FP)"))?.as_slice() {
                    [r] => (
                        number_of(r, 2, "detection/4")?,
                        number_of(r, 3, "detection/4")?,
                    ),
                    _ => {
                        return Err(Error::Room(format!(
                            "object {name} needs exactly one detection({name},0,TP,FP)"
                        )))
                    }
                };
            if !(0.0..=1.0).contains(&true_positive)
                || !(0.0..=1.0).contains(&false_positive)
                || false_positive >= true_positive
            {
                return Err(Error::Room(format!(
                    "object {name}: detector rates TP {true_positive}, FP {false_positive} must be probabilities with FP < TP"
                )));
            }
            objects.push(SoughtObject {
                name,
                volume,
                true_positive,
                false_positive,
            });
        }
        if objects.is_empty() {
            return Err(Error::Room("the map has no object(X) to search for".into()));
        }
        let mut occlusions = Vec::new();
        for a in kb.facts("occlusion_probability(Z,X,P)")? {
            let (z, x) = (
                name_of(&a, 0, "occlusion_probability/3")?,
                name_of(&a, 1, "occlusion_probability/3")?,
            );
            let p = number_of(&a, 2, "occlusion_probability/3")?;
            let find = |n: &str| objects.iter().position(|o| o.name == n);
            if let (Some(zi), Some(xi)) = (find(&z), find(&x)) {
                if !(0.0..=1.0).contains(&p) {
                    return Err(Error::Room(format!(
                        "occlusion_probability({z},{x}) = {p} is not a probability"
                    )));
                }
                occlusions.push((zi, xi, p));
            }
        }
        Ok(RoomModel {
            name: room.to_string(),
            places,
            waypoints,
            entrance,
            objects,
            occlusions,
        })
    }

    /// The values of each object's location variable: the places, then `none`.
    pub fn location_names(&self) -> Vec<String> {
        let mut v = self.places.clone();
        v.push("none".into());
        v
    }

    /// Indices of the waypoints that view a place.
    pub fn viewpoints(&self) -> Vec<usize> {
        (0..self.waypoints.len())
            .filter(|&w| self.waypoints[w].views.is_some())
            .collect()
    }

    /// P(object `i` is reported | the view looks at `place`, objects at `locations` (location indices)), when
    /// the object, if there, is hidden with probability `hidden`. Hidden or absent objects are reported at
    /// the false-positive rate.
    pub fn detection_probability(
        &self,
        i: usize,
        place: usize,
        locations: &[usize],
        hidden: f64,
    ) -> f64 {
        let o = &self.objects[i];
        if locations[i] != place {
            return o.false_positive;
        }
        (1.0 - hidden) * o.true_positive + hidden * o.false_positive
    }

    /// The prior probability that object `i` at `place` is hidden from a viewpoint by a larger object at the
    /// same place (objects at `locations`): 1 − Π (1 − p) over those larger objects.
    pub fn prior_hidden(&self, i: usize, place: usize, locations: &[usize]) -> f64 {
        let visible: f64 = self
            .occlusions
            .iter()
            .filter(|&&(z, x, _)| x == i && locations[z] == place)
            .map(|&(_, _, p)| 1.0 - p)
            .product();
        1.0 - visible
    }
}
