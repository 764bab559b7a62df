//! Generated semantic-map programs (paper A's model at house scale) for benchmarks and tests:
//! `objects × places` with one annotated disjunction per object over the places, and
//! `observations` seen/4 evidence atoms drawn from a hidden ground truth under a seed.
//! The coupled variant adds occlusion: a larger object at the same place may hide a smaller
//! one (probability `0.5 · (1 − V_small / V_large)`, the interpretation in the project's
//! docs/models.md), which ties every object's observations to the larger objects' locations.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Paper A's Fig. 3 program (typos fixed, docs/models.md §1) with its evidence
/// `seen(coke,table,10,5)` and queries over `is_in/2` and `occlusion/2`: the reference
/// program of the paper tests, the differential tests and the benchmark.
pub const PAPER_PROGRAM: &str = include_str!("../tests/programs/paper.pl");

/// A semantic-map workload.
#[derive(Clone, Copy, Debug)]
pub struct SemanticMap {
    /// Number of objects.
    pub objects: usize,
    /// Number of places.
    pub places: usize,
    /// Number of observations (evidence atoms).
    pub observations: usize,
    /// Whether larger objects occlude smaller ones at the same place.
    pub coupled: bool,
    /// Seed of the hidden ground truth and the observations.
    pub seed: u64,
}

/// One observation: `seen(Object, Place, T1, T2)` with its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    /// Object index.
    pub object: usize,
    /// Place index.
    pub place: usize,
    /// Time of the observation.
    pub t1: i64,
    /// Time of the previous observation.
    pub t2: i64,
    /// Whether the object was detected.
    pub seen: bool,
}

impl Observation {
    /// The evidence atom as ProbLog text, e.g. `seen(o3,p7,120,95)`.
    pub fn atom(&self) -> String {
        format!(
            "seen(o{},p{},{},{})",
            self.object + 1,
            self.place + 1,
            self.t1,
            self.t2
        )
    }
}

impl SemanticMap {
    /// The hidden true place of each object.
    fn truth(&self) -> Vec<usize> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        (0..self.objects)
            .map(|_| rng.gen_range(0..self.places))
            .collect()
    }

    /// The `k`-th observation (`k` may exceed `observations`: the stream goes on).
    pub fn observation(&self, k: usize) -> Observation {
        let truth = self.truth();
        let mut rng =
            ChaCha8Rng::seed_from_u64(self.seed ^ 0x5eed_0b5e_u64.wrapping_mul(k as u64 + 1));
        let object = rng.gen_range(0..self.objects);
        // Half of the looks are at the true place, so the evidence is informative.
        let place = if rng.gen_bool(0.5) {
            truth[object]
        } else {
            rng.gen_range(0..self.places)
        };
        let t1 = 10 + 3 * k as i64;
        let t2 = t1 - rng.gen_range(1..60);
        let p_seen = if place == truth[object] { 0.7 } else { 0.2 };
        Observation {
            object,
            place,
            t1,
            t2,
            seen: rng.gen_bool(p_seen),
        }
    }

    /// Volume of object `i` (objects are numbered from largest to smallest).
    pub fn volume(&self, i: usize) -> f64 {
        let v = 20.0 - 15.0 * i as f64 / self.objects.max(1) as f64;
        (v * 100.0).round() / 100.0
    }

    /// The program text, with all observations as evidence and `query(is_in(X,Y))`.
    pub fn program(&self) -> String {
        let mut s = format!(
            "% semantic map: {} objects x {} places x {} observations{}, seed {}\n",
            self.objects,
            self.places,
            self.observations,
            if self.coupled {
                ", occlusion-coupled"
            } else {
                ""
            },
            self.seed
        );
        for i in 1..=self.objects {
            s.push_str(&format!(
                "object(o{i}). volume(o{i}, {}). mobility(o{i}, {}).\n",
                crate::term::python_float(self.volume(i - 1)),
                1 + (i % 3)
            ));
        }
        for j in 1..=self.places {
            s.push_str(&format!("place(p{j}).\n"));
        }
        let p = crate::term::python_float(((0.95 / self.places as f64) * 1e6).floor() / 1e6);
        let heads: Vec<String> = (1..=self.places)
            .map(|j| format!("{p}::is_in(X,p{j})"))
            .collect();
        s.push_str(&format!("{} :- object(X).\n", heads.join("; ")));
        if self.coupled {
            s.push_str("larger(Z,X) :- volume(Z,VZ), volume(X,VX), VZ > VX.\n");
            s.push_str("P::hides(Z,X,Y) :- larger(Z,X), place(Y), volume(Z,VZ), volume(X,VX), P is 0.5*(1-VX/VZ).\n");
            s.push_str("occluded(X,Y) :- larger(Z,X), is_in(Z,Y), hides(Z,X,Y).\n");
            s.push_str("P::seen(X,Y,T1,T2) :- is_in(X,Y), \\+occluded(X,Y), mobility(X,M), P is 0.6+0.1*exp(-(T1-T2)/(10*M)).\n");
        } else {
            s.push_str("P::seen(X,Y,T1,T2) :- is_in(X,Y), mobility(X,M), P is 0.6+0.1*exp(-(T1-T2)/(10*M)).\n");
        }
        s.push_str("P::seen(X,Y,T1,T2) :- \\+is_in(X,Y), mobility(X,M), P is 0.3-0.1*exp(-(T1-T2)/(10*M)).\n");
        for k in 0..self.observations {
            let o = self.observation(k);
            s.push_str(&format!("evidence({}, {}).\n", o.atom(), o.seen));
        }
        s.push_str("query(is_in(X,Y)).\n");
        s
    }
}
