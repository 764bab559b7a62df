//! A house of several rooms (beyond paper A; its §V): the semantic map ranks the rooms by the probability
//! that they hold an object not found yet and by the walk to them, and each room is searched with its own
//! small POMDP-IR. For comparison, one flat POMDP-IR over several rooms (all their waypoints and places):
//! its state space is the product of every room's, so it stops being buildable or solvable after a few rooms.

use std::time::Instant;

use semanticmap::kb::{atom_name, number};
use semanticmap::{KnowledgeBase, RoomModel, Waypoint};
use serde::Serialize;

use crate::model::{PlannerConfig, RoomPomdp};
use crate::search::{run_room, solve_and_run, PlanCache, RunRecord};
use crate::world::World;
use crate::Error;

/// The start waypoint of a house search, outside every room.
pub const HALL: &str = "hall";

/// The rooms of a house map and the walk from the hall to each.
#[derive(Clone, Debug)]
pub struct House {
    /// The rooms, in map order.
    pub rooms: Vec<RoomModel>,
    /// `hall_distance(Room, D)`: metres from the hall to each room's entrance.
    pub hall_distance: Vec<f64>,
}

impl House {
    /// Reads every `room(R)` of the map with its `hall_distance(R, D)`.
    pub fn from_kb(kb: &KnowledgeBase) -> Result<House, Error> {
        let mut rooms = Vec::new();
        let mut hall_distance = Vec::new();
        for a in kb.facts("room(R)")? {
            let name = a
                .first()
                .and_then(atom_name)
                .ok_or_else(|| Error::Room("room/1 needs an atom".into()))?;
            let d = match kb.facts(&format!("hall_distance({name},D)"))?.as_slice() {
                [x] => x.get(1).and_then(number).ok_or_else(|| {
                    Error::Room(format!("hall_distance({name},D): D is not a number"))
                })?,
                _ => {
                    return Err(Error::Room(format!(
                        "room {name} needs exactly one hall_distance({name},D)"
                    )))
                }
            };
            rooms.push(RoomModel::from_kb(kb, name)?);
            hall_distance.push(d);
        }
        if rooms.is_empty() {
            return Err(Error::Room("the map has no room(R)".into()));
        }
        Ok(House {
            rooms,
            hall_distance,
        })
    }

    /// Metres walked between two rooms (`None` = the hall), through the hall.
    pub fn distance(&self, from: Option<usize>, to: Option<usize>) -> f64 {
        if from == to {
            return 0.0;
        }
        from.map_or(0.0, |r| self.hall_distance[r]) + to.map_or(0.0, |r| self.hall_distance[r])
    }

    /// Metres walked along a path of waypoint names (rooms are looked up by waypoint; the hall is no room).
    pub fn path_length(&self, path: &[String]) -> f64 {
        let room_of = |w: &str| {
            self.rooms
                .iter()
                .position(|r| r.waypoints.iter().any(|x| x.name == w))
        };
        let mut total = 0.0;
        let mut here = path.first().and_then(|w| room_of(w));
        for w in path.iter().skip(1) {
            let next = room_of(w);
            total += self.distance(here, next);
            here = next;
        }
        total
    }

    /// One model over the first `k` rooms: a hall waypoint, then every room's waypoints and places.
    pub fn flat_room(&self, k: usize) -> RoomModel {
        let mut places = Vec::new();
        let mut waypoints = vec![Waypoint {
            name: HALL.into(),
            views: None,
        }];
        for r in &self.rooms[..k] {
            let offset = places.len();
            places.extend(r.places.iter().cloned());
            waypoints.extend(r.waypoints.iter().map(|w| Waypoint {
                name: w.name.clone(),
                views: w.views.map(|p| p + offset),
            }));
        }
        RoomModel {
            name: format!("{k}_rooms"),
            places,
            waypoints,
            entrance: 0,
            objects: self.rooms[0].objects.clone(),
            occlusions: self.rooms[0].occlusions.clone(),
        }
    }
}

/// The joint prior of a flat model over `flat`'s places (places outside it count as `none`), from the map's
/// posterior over the whole house (scope `house`).
pub fn flat_prior(kb: &KnowledgeBase, flat: &RoomModel) -> Result<Vec<f64>, Error> {
    let names: Vec<String> = flat.objects.iter().map(|o| o.name.clone()).collect();
    let all: Vec<String> = kb
        .facts("place(P)")?
        .iter()
        .filter_map(|a| a.first().and_then(atom_name).map(str::to_string))
        .chain(std::iter::once("none".to_string()))
        .collect();
    let joint = kb.joint_location_posterior("house", &names, &all, kb.now())?;
    let n_all = all.len();
    let n_flat = flat.places.len() + 1;
    let map: Vec<usize> = all
        .iter()
        .map(|p| {
            flat.places
                .iter()
                .position(|x| x == p)
                .unwrap_or(n_flat - 1)
        })
        .collect();
    let m = names.len();
    let mut out = vec![0.0; n_flat.pow(m as u32)];
    for (c, &p) in joint.iter().enumerate() {
        // Both layouts are mixed radix with the first object slowest.
        let mut digits = Vec::with_capacity(m);
        let mut r = c;
        for _ in 0..m {
            digits.push(r % n_all);
            r /= n_all;
        }
        let idx = digits.iter().rev().fold(0, |acc, d| acc * n_flat + map[*d]);
        out[idx] += p;
    }
    Ok(out)
}

/// What one search of the house did.
#[derive(Clone, Debug, Serialize)]
pub struct HouseSearch {
    /// The rooms searched, in order.
    pub rooms: Vec<String>,
    /// The room runs (hierarchy) or the single flat run.
    pub runs: Vec<RunRecord>,
    /// Domain actions (moves and perceives) over all runs.
    pub steps: usize,
    /// Metres walked between rooms.
    pub travel: f64,
    /// Seconds spent building and solving POMDPs.
    pub planning_seconds: f64,
    /// Largest model solved (states).
    pub largest_model: usize,
    /// The final answer per object: a place, or `None` (not found in the rooms searched).
    pub answer: Vec<Option<String>>,
}

/// Searches the first `k` rooms room by room: at each step the map ranks the rooms not searched yet by
/// P(an object not found yet is there) / (1 + `travel_weight`·metres) and the best one is searched with its
/// POMDP-IR; the run's views go into `kb`. Stops when every object has an answer or every room was searched.
pub fn search_rooms(
    kb: &mut KnowledgeBase,
    house: &House,
    k: usize,
    world: &mut World,
    cfg: &PlannerConfig,
    travel_weight: f64,
    cache: &PlanCache,
) -> Result<HouseSearch, Error> {
    let objects: Vec<String> = house.rooms[0]
        .objects
        .iter()
        .map(|o| o.name.clone())
        .collect();
    let mut answer: Vec<Option<String>> = vec![None; objects.len()];
    let mut left: Vec<usize> = (0..k).collect();
    let mut here = None;
    let mut out = HouseSearch {
        rooms: Vec::new(),
        runs: Vec::new(),
        steps: 0,
        travel: 0.0,
        planning_seconds: 0.0,
        largest_model: 0,
        answer: Vec::new(),
    };
    while !left.is_empty() && answer.iter().any(Option::is_none) {
        let mut best: Option<(f64, usize)> = None;
        for &r in &left {
            let room = &house.rooms[r];
            let mut p = 0.0;
            for (o, a) in objects.iter().zip(&answer) {
                if a.is_none() {
                    let m = kb.joint_location_posterior(
                        &room.name,
                        std::slice::from_ref(o),
                        &room.location_names(),
                        kb.now(),
                    )?;
                    p += 1.0 - m[m.len() - 1];
                }
            }
            let score = p / (1.0 + travel_weight * house.distance(here, Some(r)));
            if best.is_none_or(|(s, _)| score > s) {
                best = Some((score, r));
            }
        }
        let (_, r) = best.expect("at least one room left");
        left.retain(|&x| x != r);
        out.travel += house.distance(here, Some(r));
        here = Some(r);
        let started = Instant::now();
        let (run, _) = run_room(kb, &house.rooms[r].name, world, cfg, cache)?;
        out.planning_seconds += run.solve_seconds.min(started.elapsed().as_secs_f64());
        out.largest_model = out.largest_model.max(run.n_states);
        for (a, found) in answer.iter_mut().zip(&run.answer) {
            if a.is_none() {
                *a = found.clone().filter(|p| p != "none");
            }
        }
        out.steps += run.steps.len();
        out.rooms.push(house.rooms[r].name.clone());
        out.runs.push(run);
    }
    out.answer = answer;
    Ok(out)
}

/// Searches the first `k` rooms with one flat POMDP-IR from the map's posterior. Fails with
/// [`Error::Pomdp`] when the model exceeds `cfg.max_states`.
pub fn search_flat(
    kb: &KnowledgeBase,
    house: &House,
    k: usize,
    world: &mut World,
    cfg: &PlannerConfig,
) -> Result<HouseSearch, Error> {
    let flat = house.flat_room(k);
    let started = Instant::now();
    let prior = flat_prior(kb, &flat)?;
    let rp = RoomPomdp::build(&flat, cfg, &prior)?;
    let build_seconds = started.elapsed().as_secs_f64();
    let (run, _) = solve_and_run(&rp, world, cfg)?;
    Ok(HouseSearch {
        rooms: house.rooms[..k].iter().map(|r| r.name.clone()).collect(),
        steps: run.steps.len(),
        travel: house.path_length(&run.path),
        planning_seconds: build_seconds + run.solve_seconds,
        largest_model: run.n_states,
        answer: run
            .answer
            .iter()
            .map(|a| a.clone().filter(|p| p != "none"))
            .collect(),
        runs: vec![run],
    })
}
