//! What the semantic map has learnt about occlusions (paper A §III-B; the map's timeless `hides/3`): for each
//! viewpoint of a room, object and arrangement of the objects, the probability that a view from there hides
//! the object. The room's POMDP uses it as the per-view occlusion probability of its first view from each
//! viewpoint, which keeps the controller's belief equal to the map's posterior.

use crate::kb::{located_goals, KnowledgeBase, LocationCombos};
use crate::room::RoomModel;
use crate::Error;

/// What is known about the occlusions of a room's views: for viewpoint k (index into
/// [`RoomModel::viewpoints`]), object i and location combination c (mixed radix as the joint prior), the
/// probability that a view from k hides object i, given that the objects are at c. Only entries where
/// object i is at k's place matter.
#[derive(Clone, Debug, PartialEq)]
pub struct HiddenBelief {
    n_objects: usize,
    n_combos: usize,
    p: Vec<f64>,
}

impl HiddenBelief {
    /// From the table `p[(k · n_objects + i) · n_combos + c]`.
    pub fn from_table(n_objects: usize, n_combos: usize, p: Vec<f64>) -> HiddenBelief {
        HiddenBelief {
            n_objects,
            n_combos,
            p,
        }
    }

    /// Nothing learnt yet: every view hides at the prior occlusion probabilities.
    pub fn prior(room: &RoomModel) -> HiddenBelief {
        let viewpoints = room.viewpoints();
        let m = room.objects.len();
        let n_loc = room.places.len() + 1;
        let n_combos = n_loc.pow(m as u32);
        let mut p = Vec::with_capacity(viewpoints.len() * m * n_combos);
        for &w in &viewpoints {
            let place = room.waypoints[w].views.expect("a viewpoint views a place");
            for i in 0..m {
                for c in 0..n_combos {
                    let mut locations = vec![0; m];
                    let mut rest = c;
                    for l in locations.iter_mut().rev() {
                        *l = rest % n_loc;
                        rest /= n_loc;
                    }
                    p.push(room.prior_hidden(i, place, &locations));
                }
            }
        }
        HiddenBelief {
            n_objects: m,
            n_combos,
            p,
        }
    }

    /// P(a view from viewpoint `k` hides object `i` | the objects at combination `c`).
    pub fn get(&self, k: usize, i: usize, c: usize) -> f64 {
        self.p[(k * self.n_objects + i) * self.n_combos + c]
    }

    /// The table (for cache keys and comparisons).
    pub fn table(&self) -> &[f64] {
        &self.p
    }
}

// The occlusion posterior is asked of the knowledge base, but needs the room model, which is read from the
// knowledge base: it lives here, after both, so that `kb` does not import `room`.
impl KnowledgeBase {
    /// What the map has learnt about the occlusions of `room`'s views by `now`: for every viewpoint k, object
    /// i and location combination c, P(hidden(i, place of k, k) | the objects at c, the evidence), from the
    /// map's timeless `hides/3` (an occlusion is a property of the arrangement and the viewpoint). With it as
    /// the POMDP's per-view occlusion probability the controller's belief stays the map's posterior exactly:
    /// a run views each viewpoint once, and given the locations the occlusions of different viewpoints are
    /// independent.
    pub fn hidden_posterior(&self, room: &RoomModel, now: i64) -> Result<HiddenBelief, Error> {
        let objects: Vec<String> = room.objects.iter().map(|o| o.name.clone()).collect();
        let values = room.location_names();
        let joint = self.joint_location_posterior(&room.name, &objects, &values, now)?;
        let m = objects.len();
        let (vars, located) = located_goals(&objects, &room.name);
        let viewpoints = room.viewpoints();
        let combos = LocationCombos::new(&values);
        let n_combos = joint.len();
        let mut table = vec![0.0; viewpoints.len() * m * n_combos];
        for (k, &w) in viewpoints.iter().enumerate() {
            let w = &room.waypoints[w].name;
            for (i, o) in objects.iter().enumerate() {
                let rule = format!(
                    "s({}) :- views({w},Y), hidden({o},Y,{w}), {}",
                    vars.join(","),
                    located.join(", ")
                );
                let hidden = self.with_goal(now, &rule, |answers| {
                    answers
                        .iter()
                        .map(|(q, p)| {
                            let c = combos.index(q.term.args()).map_err(|_| {
                                Error::Room(format!("unexpected answer {}", q.text))
                            })?;
                            Ok((c, *p))
                        })
                        .collect::<Result<Vec<_>, Error>>()
                })?;
                for (c, p) in hidden {
                    if joint[c] > 0.0 {
                        table[(k * m + i) * n_combos + c] = (p / joint[c]).min(1.0);
                    }
                }
            }
        }
        Ok(HiddenBelief::from_table(m, n_combos, table))
    }
}
