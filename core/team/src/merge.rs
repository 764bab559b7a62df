//! Eq. 13: merging teammates' beliefs into a robot's own, with the action maps' visit counts as trust
//! weights; and what a robot's packets carry ([`Sharing`]).

use vsearch::{Belief, SearchGrid};

/// What a robot's packets carry as its beliefs, and so what Eq. 13 merges.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Sharing {
    /// The robot's current beliefs, teammates' earlier packets merged in (the paper: "broadcasting a package
    /// that includes its current belief vectors"). Each packet is merged into the receiver's current belief
    /// once, on arrival.
    #[default]
    Current,
    /// Only the robot's own evidence (prior and own observations). The receiver keeps every teammate's newest
    /// packet and recomputes its merged belief from its own evidence and those; its own observations update
    /// its own evidence only. An ablation: evidence of two robots about one cell is then always averaged by
    /// Eq. 13, never compounded, so the CSR only sets how fresh the merge is (see `experiment team-fig5`).
    OwnEvidence,
    /// An ablation ("no merge"): packets are sent and received as usual, but a receiver takes only the
    /// discovery flags (Eq. 14) and the sender's target and pose; its beliefs stay its own (no Eq. 13).
    FlagsOnly,
}

/// One teammate's packet as Eq. 13 uses it: its beliefs per target (by the receiver's target index; `None`
/// for targets the packet did not cover), each normalised on the receiver's free cells, and its visit counts.
#[derive(Clone, Debug)]
pub(crate) struct Heard {
    /// Per receiver target: the belief, normalised on the receiver's free cells.
    pub(crate) beliefs: Vec<Option<Vec<f64>>>,
    /// The sender's visit counts m_j.
    pub(crate) action_map: Vec<f64>,
}

/// Eq. 13 for target `target` (see [`TeamState::receive`]): the robot's belief `own` with visit counts
/// `own_map` merged with the teammates' packets `heard` (those covering the target); `None` when no mass is
/// left.
pub(crate) fn merge<'h>(
    grid: &SearchGrid,
    own: &Belief,
    own_map: &[f64],
    heard: impl Iterator<Item = &'h Heard>,
    target: usize,
) -> Option<Belief> {
    let own = own.probs();
    let mates: Vec<(&[f64], &[f64])> = heard
        .filter_map(|h| Some((h.beliefs[target].as_deref()?, h.action_map.as_slice())))
        .collect();
    let n = own.len();
    let unseen: Vec<usize> = (0..n)
        .filter(|&j| {
            !grid.is_blocked(j) && own_map[j] == 0.0 && mates.iter().all(|(_, m)| m[j] == 0.0)
        })
        .collect();
    let own_unseen: f64 = unseen.iter().map(|&j| own[j]).sum();
    let scales: Vec<f64> = mates
        .iter()
        .map(|(b, _)| {
            let comm_unseen: f64 = unseen.iter().map(|&j| b[j]).sum();
            if own_unseen > 0.0 && comm_unseen > 0.0 {
                own_unseen / comm_unseen
            } else {
                1.0
            }
        })
        .collect();
    let mut values: Vec<f64> = (0..n)
        .map(|j| {
            if grid.is_blocked(j) {
                return 0.0;
            }
            let (mut num, mut den) = (own[j] * own_map[j], own_map[j]);
            for ((b, m), s) in mates.iter().zip(&scales) {
                num += b[j] * s * m[j];
                den += m[j];
            }
            if den > 0.0 {
                num / den
            } else {
                own[j]
            }
        })
        .collect();
    let sum: f64 = values.iter().sum();
    if !(sum > 0.0 && sum.is_finite()) {
        return None;
    }
    values.iter_mut().for_each(|v| *v /= sum);
    Belief::from_prior(grid, values).ok()
}
