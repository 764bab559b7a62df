//! Brute-force Hamming matching with Lowe's ratio test and a cross-check.

use crate::brief::Descriptor;
use std::collections::HashMap;

/// A described keypoint: where it is and its descriptor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Feature {
    /// Position in pixels (for an object model: in the original object image).
    pub position: [f32; 2],
    /// Its BRIEF descriptor.
    pub descriptor: Descriptor,
}

/// How descriptors are matched.
#[derive(Clone, Debug, PartialEq)]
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

#[inline(always)]
fn match_all(query: &[Feature], train: &[Feature], params: &MatchParams) -> Vec<Match> {
    let forward: Vec<Option<(usize, u32)>> = query
        .iter()
        .map(|q| nearest(&q.descriptor, train))
        .collect();
    // The cross-check only needs the nearest query of train features that are some query's nearest.
    let mut reverse: HashMap<usize, Option<usize>> = HashMap::new();
    if params.cross_check {
        for &(best, _) in forward.iter().flatten() {
            reverse
                .entry(best)
                .or_insert_with(|| nearest(&train[best].descriptor, query).map(|(i, _)| i));
        }
    }
    let radius2 = params.distinct_radius * params.distinct_radius;
    let mut matches = Vec::new();
    for (qi, q) in query.iter().enumerate() {
        let Some((best, distance)) = forward[qi] else {
            continue;
        };
        if distance > params.max_distance {
            continue;
        }
        if params.cross_check && reverse[&best] != Some(qi) {
            continue;
        }
        if params.ratio < 1.0 {
            let [bx, by] = train[best].position;
            let second = train
                .iter()
                .filter(|t| {
                    let [x, y] = t.position;
                    (x - bx) * (x - bx) + (y - by) * (y - by) > radius2
                })
                .map(|t| q.descriptor.hamming(&t.descriptor))
                .min();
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
