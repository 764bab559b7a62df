//! Brute-force Hamming matching with Lowe's ratio test and a cross-check.

use crate::brief::Descriptor;
use std::collections::HashMap;

/// A described keypoint: where it is and its descriptor.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Feature {
    /// Position in pixels (for an object model: in the original object image).
    pub position: [f32; 2],
    /// Its BRIEF descriptor.
    pub descriptor: Descriptor,
}

/// How descriptors are matched.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MatchParams {
    /// Lowe's ratio: keep a match when best < ratio × second best (1.0 disables the test).
    pub ratio: f32,
    /// Keep a match only when its Hamming distance is at most this.
    pub max_distance: u32,
    /// Keep a match only when the query is also the train descriptor's nearest query.
    pub cross_check: bool,
    /// The ratio test's second best is the nearest train descriptor farther than this (pixels) from the best
    /// one's position, so that copies of one object point (seen in several training views) do not reject each
    /// other.
    pub distinct_radius: f32,
}

impl Default for MatchParams {
    fn default() -> Self {
        Self {
            ratio: 0.8,
            max_distance: 80,
            cross_check: true,
            distinct_radius: 6.0,
        }
    }
}

/// One match: indices into the query and train descriptor lists and their Hamming distance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Match {
    /// Index of the query descriptor.
    pub query: usize,
    /// Index of the train descriptor.
    pub train: usize,
    /// Hamming distance between them.
    pub distance: u32,
}

/// The index and distance of the nearest descriptor in `among` (the first on ties); `None` when it is empty.
#[inline(always)]
fn nearest(d: &Descriptor, among: &[Feature]) -> Option<(usize, u32)> {
    let mut best: Option<(usize, u32)> = None;
    let mut best_distance = u32::MAX;
    for (i, o) in among.iter().enumerate() {
        let distance = d.hamming(&o.descriptor);
        if distance < best_distance {
            best_distance = distance;
            best = Some((i, distance));
        }
    }
    best
}

/// Matches every query feature to the train feature with the nearest descriptor and keeps the matches passing
/// `params`' tests, ordered by query index.
pub fn match_descriptors(query: &[Feature], train: &[Feature], params: &MatchParams) -> Vec<Match> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("popcnt") {
        // SAFETY: the CPU has the popcnt instruction (checked just above).
        return unsafe { match_with_popcnt(query, train, params) };
    }
    match_all(query, train, params)
}

/// [`match_all`] compiled with the popcnt instruction (the baseline x86-64 target counts bits without it, about
/// four times slower); only called after checking that the CPU has it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "popcnt")]
unsafe fn match_with_popcnt(
    query: &[Feature],
    train: &[Feature],
    params: &MatchParams,
) -> Vec<Match> {
    match_all(query, train, params)
}

/// How many nearest train descriptors one pass keeps per query: the ratio test's second best is the nearest of
/// them far enough from the best (a full second pass only when all are copies of the best's point).
const CANDIDATES: usize = 4;

/// The `CANDIDATES` nearest train features of `d`, nearest first (ties: the first), as (index, distance).
#[inline(always)]
fn nearest_few(d: &Descriptor, among: &[Feature]) -> ([(usize, u32); CANDIDATES], usize) {
    let mut top = [(usize::MAX, u32::MAX); CANDIDATES];
    let mut n = 0;
    for (i, o) in among.iter().enumerate() {
        let distance = d.hamming(&o.descriptor);
        if distance >= top[CANDIDATES - 1].1 {
            continue;
        }
        let mut j = CANDIDATES - 1;
        while j > 0 && top[j - 1].1 > distance {
            top[j] = top[j - 1];
            j -= 1;
        }
        top[j] = (i, distance);
        n = (n + 1).min(CANDIDATES);
    }
    (top, n)
}

#[inline(always)]
fn match_all(query: &[Feature], train: &[Feature], params: &MatchParams) -> Vec<Match> {
    let forward: Vec<([(usize, u32); CANDIDATES], usize)> = query
        .iter()
        .map(|q| nearest_few(&q.descriptor, train))
        .collect();
    // The cross-check only needs the nearest query of train features that are some query's nearest.
    let mut reverse: HashMap<usize, Option<usize>> = HashMap::new();
    if params.cross_check {
        for (top, n) in &forward {
            if *n > 0 {
                let best = top[0].0;
                reverse
                    .entry(best)
                    .or_insert_with(|| nearest(&train[best].descriptor, query).map(|(i, _)| i));
            }
        }
    }
    let radius2 = params.distinct_radius * params.distinct_radius;
    let mut matches = Vec::new();
    for (qi, q) in query.iter().enumerate() {
        let (top, n) = &forward[qi];
        if *n == 0 {
            continue;
        }
        let (best, distance) = top[0];
        if distance > params.max_distance {
            continue;
        }
        if params.cross_check && reverse[&best] != Some(qi) {
            continue;
        }
        if params.ratio < 1.0 {
            let [bx, by] = train[best].position;
            let distinct = |t: &Feature| {
                let [x, y] = t.position;
                (x - bx) * (x - bx) + (y - by) * (y - by) > radius2
            };
            let second = match top[1..*n].iter().find(|(i, _)| distinct(&train[*i])) {
                Some(&(_, d)) => Some(d),
                None if *n < CANDIDATES => None,
                None => train
                    .iter()
                    .filter(|t| distinct(t))
                    .map(|t| q.descriptor.hamming(&t.descriptor))
                    .min(),
            };
            if let Some(second) = second {
                if distance as f32 >= params.ratio * second as f32 {
                    continue;
                }
            }
        }
        matches.push(Match {
            query: qi,
            train: best,
            distance,
        });
    }
    matches
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feature(x: f32, bits: [u64; 4]) -> Feature {
        Feature {
            position: [x, 0.0],
            descriptor: Descriptor(bits),
        }
    }

    #[test]
    fn the_ratio_test_ignores_copies_of_the_best_point() {
        // Train: the same object point seen in two views (x = 0 and 1), another point far away (x = 50).
        let train = [
            feature(0.0, [0b1111, 0, 0, 0]),
            feature(1.0, [0b1111, 0, 0, 0]),
            feature(50.0, [0xFFFF, 0, 0, 0]),
        ];
        let query = [feature(0.0, [0b11111, 0, 0, 0])];
        let params = MatchParams::default();
        let found = match_descriptors(&query, &train, &params);
        assert_eq!(
            found,
            vec![Match {
                query: 0,
                train: 0,
                distance: 1
            }]
        );
        // Without the distinct radius the copy (as near as the best) fails the ratio test.
        let strict = MatchParams {
            distinct_radius: 0.0,
            ..params.clone()
        };
        assert!(match_descriptors(&query, &train, &strict).is_empty());
    }

    #[test]
    fn ambiguous_and_distant_matches_are_dropped() {
        let train = [feature(0.0, [0, 0, 0, 0]), feature(40.0, [1, 0, 0, 0])];
        // Distances 10 and 11: ambiguous (10 ≥ 0.8 × 11).
        let query = [feature(0.0, [0x3FF, 0, 0, 0])];
        assert!(match_descriptors(&query, &train, &MatchParams::default()).is_empty());
        let far = [feature(0.0, [u64::MAX, u64::MAX, 0, 0])];
        let loose = MatchParams {
            ratio: 1.0,
            ..MatchParams::default()
        };
        assert!(
            match_descriptors(&far, &train, &loose).is_empty(),
            "beyond max_distance"
        );
        // Cross-check: two queries want train 0, only its nearest query keeps it.
        let queries = [
            feature(0.0, [0, 0, 0, 0]),
            feature(5.0, [0b1000_0000, 0, 0, 0]),
        ];
        let found = match_descriptors(&queries, &train[..1], &loose);
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].query, 0);
    }
}
