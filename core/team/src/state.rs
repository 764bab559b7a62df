//! One robot's team state (Eq. 11, 12): a belief and a discovery flag per target, the action map; merging a
//! teammate's packet (Eq. 13, 14) and choosing the next target (Eq. 15).

mod choice;

pub use choice::TargetChoice;

use crate::error::{check, Error, PacketError};
use crate::merge::{merge, Heard, Sharing};
use crate::packet::{GridInfo, TeamPacket};
use gridmap::Pose2;
use std::collections::BTreeMap;
use vsearch::{Belief, Observation, ObservationModel, SearchGrid, View};

/// What [`TeamState::receive`] did with a valid packet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Receipt {
    /// The packet was merged: `targets` beliefs and flags were combined with the robot's own.
    Merged {
        /// How many of the receiver's targets the packet covered.
        targets: usize,
    },
    /// The packet's sequence number is not newer than the last merged one from that sender (a duplicate or
    /// a packet overtaken by a newer one): ignored. Sequence numbers are not expected to wrap.
    Stale {
        /// The last sequence number merged from the sender.
        last: u32,
    },
}

/// What the robot last heard from a teammate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Teammate {
    /// The newest sequence number merged.
    pub sequence: u32,
    /// The teammate's current target (an index into the receiver's targets), if any.
    pub current_target: Option<usize>,
    /// The teammate's search cell when it sent the packet, if its pose is on the grid.
    pub cell: Option<usize>,
}

/// One robot's view of the team search (paper B §3.5).
///
/// Holds {B_i, f_i} for every target of the target list (Eq. 11) and the action map M (Eq. 12): m_j counts
/// the analyses whose view held cell j (the robot's visits and what it saw from them), multiplied by `decay`
/// at every [`TeamState::decay_action_map`] (1 for static targets).
///
/// Decisions and discoveries use the merged belief [`TeamState::belief`]; what packets carry and how it is
/// merged depends on the [`Sharing`] mode (see [`TeamState::receive`]).
#[derive(Clone, Debug)]
pub struct TeamState {
    robot_id: String,
    grid: SearchGrid,
    info: GridInfo,
    targets: Vec<String>,
    sharing: Sharing,
    evidence: Vec<Belief>,
    beliefs: Vec<Belief>,
    discovered: Vec<bool>,
    action_map: Vec<f64>,
    decay: f64,
    preference: usize,
    next_sequence: u32,
    current_target: Option<usize>,
    teammates: BTreeMap<String, Teammate>,
    heard: BTreeMap<String, Heard>,
}

impl TeamState {
    /// A robot `robot_id` searching `grid` (geometry `info`) for `targets`, starting from `priors` (one per
    /// target). `decay` ∈ (0, 1] scales the action map at each [`TeamState::decay_action_map`]; `preference`
    /// breaks ties in target choice: tied targets are taken in the order preference, preference + 1, … (mod
    /// the number of targets), so robots with identical beliefs (e.g. a uniform prior) spread over the targets
    /// when each has a different preference (its index in the team).
    pub fn new(
        robot_id: impl Into<String>,
        grid: &SearchGrid,
        info: GridInfo,
        targets: Vec<String>,
        priors: Vec<Belief>,
        decay: f64,
        preference: usize,
    ) -> Result<Self, Error> {
        check(!targets.is_empty(), "targets", || {
            "the list is empty".into()
        })?;
        for (i, t) in targets.iter().enumerate() {
            check(!targets[..i].contains(t), "targets", || {
                format!("{t:?} is listed twice")
            })?;
        }
        check(priors.len() == targets.len(), "priors", || {
            format!("{} priors for {} targets", priors.len(), targets.len())
        })?;
        for p in &priors {
            check(p.probs().len() == grid.len(), "priors", || {
                format!(
                    "a prior has {} cells, the grid {}",
                    p.probs().len(),
                    grid.len()
                )
            })?;
        }
        check(
            info.width as usize == grid.width() && info.height as usize == grid.height(),
            "grid info",
            || {
                format!(
                    "{}x{} does not describe the {}x{} grid",
                    info.width,
                    info.height,
                    grid.width(),
                    grid.height()
                )
            },
        )?;
        check(decay > 0.0 && decay <= 1.0, "decay", || {
            format!("must be in (0, 1], got {decay}")
        })?;
        let k = targets.len();
        Ok(TeamState {
            robot_id: robot_id.into(),
            grid: grid.clone(),
            info,
            targets,
            sharing: Sharing::Current,
            evidence: priors.clone(),
            beliefs: priors,
            discovered: vec![false; k],
            action_map: vec![0.0; grid.len()],
            decay,
            preference: preference % k,
            next_sequence: 0,
            current_target: None,
            teammates: BTreeMap::new(),
            heard: BTreeMap::new(),
        })
    }

    /// The state with packets carrying `sharing` (the default: [`Sharing::Current`]); set before any packet.
    pub fn with_sharing(mut self, sharing: Sharing) -> Self {
        self.sharing = sharing;
        self
    }

    /// Replaces the map the robot senses on (line of sight, views) by `grid`, the same size: a door that
    /// closed or opened. Beliefs and the action map are kept. Fails for a grid of another size.
    pub fn set_grid(&mut self, grid: &SearchGrid) -> Result<(), Error> {
        check(
            grid.width() == self.grid.width() && grid.height() == self.grid.height(),
            "grid",
            || {
                format!(
                    "{}x{} replaces a {}x{} grid",
                    grid.width(),
                    grid.height(),
                    self.grid.width(),
                    self.grid.height()
                )
            },
        )?;
        self.grid = grid.clone();
        Ok(())
    }

    /// This robot's id.
    pub fn robot_id(&self) -> &str {
        &self.robot_id
    }

    /// The target names.
    pub fn targets(&self) -> &[String] {
        &self.targets
    }

    /// The belief B_i of target `i`, teammates' packets merged in.
    pub fn belief(&self, i: usize) -> &Belief {
        &self.beliefs[i]
    }

    /// With [`Sharing::OwnEvidence`], the robot's own evidence about target `i` (its prior updated by its
    /// own observations only); with [`Sharing::Current`], [`TeamState::belief`].
    pub fn own_evidence(&self, i: usize) -> &Belief {
        match self.sharing {
            Sharing::Current | Sharing::FlagsOnly => &self.beliefs[i],
            Sharing::OwnEvidence => &self.evidence[i],
        }
    }

    /// The discovery flags f_i.
    pub fn discovered(&self) -> &[bool] {
        &self.discovered
    }

    /// True when every target is discovered (by this robot or a teammate).
    pub fn all_discovered(&self) -> bool {
        self.discovered.iter().all(|&f| f)
    }

    /// The action map M (visit counts m_j).
    pub fn action_map(&self) -> &[f64] {
        &self.action_map
    }

    /// The target this robot pursues, if any.
    pub fn current_target(&self) -> Option<usize> {
        self.current_target
    }

    /// Sets the target this robot pursues (broadcast in its packets).
    pub fn set_current_target(&mut self, target: Option<usize>) {
        self.current_target = target.filter(|&t| t < self.targets.len());
    }

    /// What the robot last heard from each teammate, by robot id.
    pub fn teammates(&self) -> &BTreeMap<String, Teammate> {
        &self.teammates
    }

    /// Eq. 4: updates B_`target` with observation `obs` of `view` (with [`Sharing::OwnEvidence`], the own
    /// evidence, then the merged belief). Returns P(obs) under the belief updated.
    pub fn observe(
        &mut self,
        model: &ObservationModel,
        view: View,
        target: usize,
        obs: Observation,
    ) -> f64 {
        match self.sharing {
            Sharing::Current | Sharing::FlagsOnly => {
                self.beliefs[target].update(&self.grid, model, view, obs)
            }
            Sharing::OwnEvidence => {
                let p = self.evidence[target].update(&self.grid, model, view, obs);
                self.remerge(target);
                p
            }
        }
    }

    /// Eq. 16: a detection of `target` reported in cell `at` while analysing `view` updates B_`target` by
    /// [`Belief::update_located`]. Fails for a cell outside the grid or an obstacle.
    pub fn observe_located(
        &mut self,
        model: &ObservationModel,
        view: View,
        target: usize,
        at: usize,
    ) -> Result<f64, Error> {
        match self.sharing {
            Sharing::Current | Sharing::FlagsOnly => {
                Ok(self.beliefs[target].update_located(&self.grid, model, view, at)?)
            }
            Sharing::OwnEvidence => {
                let p = self.evidence[target].update_located(&self.grid, model, view, at)?;
                self.remerge(target);
                Ok(p)
            }
        }
    }

    /// Counts one analysis from `view` in the action map: +1 for every cell in the sensor's view (with
    /// [`Sharing::OwnEvidence`] then re-merges, the counts being Eq. 13's weights).
    pub fn record_view(&mut self, model: &ObservationModel, view: View) {
        let map = &mut self.action_map;
        model.for_each_in_view(&self.grid, view, |j, _| map[j] += 1.0);
        self.remerge_all();
    }

    /// Multiplies the action map by the decay factor (call once per time step for moving targets).
    pub fn decay_action_map(&mut self) {
        if self.decay < 1.0 {
            self.action_map.iter_mut().for_each(|m| *m *= self.decay);
            self.remerge_all();
        }
    }

    /// With [`Sharing::OwnEvidence`], recomputes the merged belief of `target` from the own evidence and
    /// every teammate's newest packet.
    fn remerge(&mut self, target: usize) {
        if self.sharing != Sharing::OwnEvidence {
            return;
        }
        if self.heard.is_empty() {
            self.beliefs[target] = self.evidence[target].clone();
            return;
        }
        let merged = merge(
            &self.grid,
            &self.evidence[target],
            &self.action_map,
            self.heard.values(),
            target,
        );
        // A merge that lost all mass (possible only when the own evidence and every heard belief have no
        // cell in common) keeps the own evidence.
        self.beliefs[target] = merged.unwrap_or_else(|| self.evidence[target].clone());
    }

    /// [`TeamState::remerge`] for every target.
    fn remerge_all(&mut self) {
        for i in 0..self.targets.len() {
            self.remerge(i);
        }
    }

    /// Flags every undiscovered target whose belief exceeds `threshold` in some cell; returns the newly
    /// discovered (target, most probable cell) pairs.
    pub fn update_discoveries(&mut self, threshold: f64) -> Vec<(usize, usize)> {
        let mut found = Vec::new();
        for (i, b) in self.beliefs.iter().enumerate() {
            if !self.discovered[i] {
                let cell = b.argmax();
                if b.get(cell) > threshold {
                    self.discovered[i] = true;
                    found.push((i, cell));
                }
            }
        }
        found
    }

    /// The packet to broadcast now (the beliefs as the [`Sharing`] mode says, flags, action map, current
    /// target), stamped `stamp` seconds with the robot at `pose`; each call takes the next sequence number.
    pub fn packet(&mut self, stamp: f64, pose: Pose2) -> TeamPacket {
        let sequence = self.next_sequence;
        self.next_sequence = self.next_sequence.wrapping_add(1);
        TeamPacket {
            stamp,
            frame_id: "map".into(),
            robot_id: self.robot_id.clone(),
            sequence,
            grid: self.info,
            robot_pose: pose,
            targets: self.targets.clone(),
            beliefs: (0..self.targets.len())
                .map(|i| self.own_evidence(i))
                .flat_map(|b| b.probs().iter().map(|&p| p as f32))
                .collect(),
            discovered: self.discovered.clone(),
            action_map: self.action_map.iter().map(|&m| m as f32).collect(),
            current_target: self.current_target.map_or(-1, |t| t as i32),
        }
    }

    /// Merges a teammate's packet.
    ///
    /// - Eq. 13, for every target i of the packet and cell j:
    ///   b_j ← Σ_r b_j^r · m_j^r / Σ_r m_j^r, the action-map counts as trust weights. With
    ///   [`Sharing::Current`] the sum runs over the robot's current belief and the packet's, i.e. exactly
    ///   (b^own m^own + b^comm m^comm) / (m^own + m^comm); with [`Sharing::OwnEvidence`] over the robot's own
    ///   evidence and the newest packet of every teammate (the order-free form of merging them in turn).
    ///   Before that, each teammate's belief is brought to the robot's scale: multiplied so that both hold the
    ///   same mass on the cells nobody has seen (where nobody has evidence they differ only by how each
    ///   robot's own evidence renormalised them; without this a robot that has just seen the target is
    ///   diluted by a teammate's diffuse belief). A cell **nobody has seen** keeps the robot's own value (the
    ///   mean of the beliefs would pull a robot that has just seen the target back towards its teammates'
    ///   diffuse beliefs over the unexplored map). Cells that are obstacles on this robot's grid get 0; then
    ///   B_i is renormalised. The robot's own action map is kept: m^own counts its own analyses only.
    /// - **No double counting** with [`Sharing::Current`]: the merge is a per-cell convex combination, so a
    ///   merged value lies between the two inputs, and an observation, multiplied in once by the robot that
    ///   made it, is only ever mixed afterwards, never multiplied in again. Where both robots have looked,
    ///   each one's evidence is averaged rather than multiplied: the merge under-counts there (tested against
    ///   the exact team posterior), and the more often packets arrive, the more of each robot's updates act on
    ///   a belief that already holds its teammates' evidence, which is why accuracy still grows with the CSR.
    /// - With [`Sharing::FlagsOnly`] (an ablation) the beliefs are left as they are.
    /// - Eq. 14: f_i ← f_i ∨ f_i^comm.
    /// - The sender's current target and cell are remembered for target choice.
    ///
    /// Packets are matched to targets by name and may cover a subset of this robot's targets. A packet from
    /// this robot's own id, for an unknown target, with another grid size, arrays of the wrong length,
    /// negative or non-finite values, or a belief with no mass on this robot's free cells (or none left after
    /// the merge) is rejected with the reason, and nothing of the state changes. A packet whose sequence
    /// number is not newer than the last merged one from the same sender is ignored ([`Receipt::Stale`]).
    pub fn receive(&mut self, p: &TeamPacket) -> Result<Receipt, PacketError> {
        let robot = || p.robot_id.clone();
        if let Some(mate) = self.teammates.get(&p.robot_id) {
            if p.sequence <= mate.sequence {
                return Ok(Receipt::Stale {
                    last: mate.sequence,
                });
            }
        }
        let (index, heard) = p.check(&self.robot_id, &self.grid, &self.targets)?;
        let mut merged = Vec::with_capacity(index.len());
        for (k, &i) in index.iter().enumerate() {
            let b = match self.sharing {
                Sharing::FlagsOnly => Some(self.beliefs[i].clone()),
                Sharing::Current => merge(
                    &self.grid,
                    &self.beliefs[i],
                    &self.action_map,
                    std::iter::once(&heard),
                    i,
                ),
                Sharing::OwnEvidence => merge(
                    &self.grid,
                    &self.evidence[i],
                    &self.action_map,
                    self.heard
                        .iter()
                        .filter(|(id, _)| **id != p.robot_id)
                        .map(|(_, h)| h)
                        .chain(std::iter::once(&heard)),
                    i,
                ),
            };
            merged.push(b.ok_or_else(|| PacketError::NoMass {
                robot: robot(),
                target: p.targets[k].clone(),
            })?);
        }
        for ((k, &i), belief) in index.iter().enumerate().zip(merged) {
            self.beliefs[i] = belief;
            self.discovered[i] |= p.discovered[k];
        }
        if self.sharing == Sharing::OwnEvidence {
            self.heard.insert(p.robot_id.clone(), heard);
            for i in (0..self.targets.len()).filter(|i| !index.contains(i)) {
                self.remerge(i);
            }
        }
        let cell = self.grid.cell_at_world(p.robot_pose.x, p.robot_pose.y);
        self.teammates.insert(
            p.robot_id.clone(),
            Teammate {
                sequence: p.sequence,
                current_target: usize::try_from(p.current_target).ok().map(|k| index[k]),
                cell,
            },
        );
        Ok(Receipt::Merged {
            targets: index.len(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vsearch::SearchGrid;

    fn grid() -> SearchGrid {
        let mut blocked = vec![false; 16];
        blocked[5] = true;
        SearchGrid::from_blocked(4, 4, blocked).unwrap()
    }

    fn robot(id: &str, preference: usize) -> TeamState {
        let g = grid();
        let priors = vec![Belief::uniform(&g), Belief::uniform(&g)];
        TeamState::new(
            id,
            &g,
            GridInfo::of(&g),
            vec!["coke".into(), "cereal".into()],
            priors,
            1.0,
            preference,
        )
        .unwrap()
    }

    fn beliefs(s: &TeamState) -> Vec<Vec<f64>> {
        (0..s.targets().len())
            .map(|i| s.belief(i).probs().to_vec())
            .collect()
    }

    #[test]
    fn packet_round_trips_and_maps_onto_the_message() {
        let mut a = robot("robot_0", 0);
        a.set_current_target(Some(1));
        let p = a.packet(3.0, Pose2::default());
        assert_eq!(p.sequence, 0);
        assert_eq!(a.packet(3.5, Pose2::default()).sequence, 1);
        assert_eq!(p.beliefs.len(), 2 * 16);
        assert_eq!(p.action_map.len(), 16);
        assert_eq!(p.current_target, 1);
        assert_eq!((p.grid.width, p.grid.height), (4, 4));
        assert_eq!(TeamPacket::from_bytes(&p.to_bytes()).unwrap(), p);
    }

    #[test]
    fn eq13_trusts_the_robot_that_looked_and_eq14_ors_the_flags() {
        let model = ObservationModel::default();
        let mut a = robot("robot_0", 0);
        let mut b = robot("robot_1", 1);
        // b looks at cell 15 and sees nothing; a has seen nothing there. After the merge, a's belief in cell
        // 15 is b's (low), and its belief in cell 0 (seen by neither) keeps a's relative weight.
        for _ in 0..3 {
            b.observe(&model, View::at(15), 0, Observation::Absent);
            b.record_view(&model, View::at(15));
        }
        b.update_discoveries(0.8);
        let mut p = b.packet(1.0, Pose2::default());
        p.discovered[1] = true;
        let before = a.belief(0).probs().to_vec();
        assert_eq!(a.receive(&p), Ok(Receipt::Merged { targets: 2 }));
        let after = a.belief(0).probs();
        assert!(
            after[15] < 0.5 * before[15],
            "{} vs {}",
            after[15],
            before[15]
        );
        assert!((after.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(after[5], 0.0, "obstacle cells stay empty");
        assert!(after[0] > before[0]);
        assert_eq!(a.discovered(), &[false, true]);
        // Exactly Eq. 13 on a cell only b saw: b's value (on a's scale) since a's count there is 0.
        assert!(b.belief(0).get(15) < b.belief(0).get(0));
    }

    /// The exact team posterior of a uniform prior after the observations `looks` (view cell, observation).
    fn exact(g: &SearchGrid, model: &ObservationModel, looks: &[(usize, Observation)]) -> Vec<f64> {
        let mut b = Belief::uniform(g);
        for &(cell, obs) in looks {
            b.update(g, model, View::at(cell), obs);
        }
        b.probs().to_vec()
    }

    /// A robot `id` searching for one target ("coke") on `g` from a uniform belief.
    fn one_target_robot(id: &str, g: &SearchGrid) -> TeamState {
        let beliefs = vec![Belief::uniform(g)];
        TeamState::new(id, g, GridInfo::of(g), vec!["coke".into()], beliefs, 1.0, 0).unwrap()
    }

    #[test]
    fn merging_current_beliefs_every_step_never_counts_evidence_twice() {
        let g = SearchGrid::open(12, 1).unwrap();
        let model = ObservationModel::default();
        let make = |id: &str| one_target_robot(id, &g);
        let rounds = 4;
        // (robot a's cell, robot b's cell, what both see): disjoint views, then one shared view with misses
        // and one with detections.
        for (ca, cb, obs) in [
            (1, 10, Observation::Absent),
            (5, 5, Observation::Absent),
            (5, 5, Observation::Present),
        ] {
            let (mut a, mut b) = (make("robot_0"), make("robot_1"));
            let mut looks = Vec::new();
            for t in 0..rounds {
                for (r, c) in [(&mut a, ca), (&mut b, cb)] {
                    r.observe(&model, View::at(c), 0, obs);
                    r.record_view(&model, View::at(c));
                    looks.push((c, obs));
                }
                let pa = a.packet(t as f64, Pose2::default());
                let pb = b.packet(t as f64, Pose2::default());
                a.receive(&pb).unwrap();
                b.receive(&pa).unwrap();
            }
            let team = exact(&g, &model, &looks);
            let alone = exact(
                &g,
                &model,
                &looks.iter().step_by(2).copied().collect::<Vec<_>>(),
            );
            let got = a.belief(0).probs();
            let (far, seen) = (if ca == 5 { 0 } else { 6 }, ca);
            let odds = |p: &[f64]| p[seen] / p[far];
            if ca != cb {
                // Disjoint views: Eq. 13 with scale matching is the exact team posterior.
                for j in 0..12 {
                    assert!(
                        (got[j] - team[j]).abs() < 1e-5,
                        "cell {j}: {got:?} vs {team:?}"
                    );
                }
            } else if obs == Observation::Absent {
                // A shared view: both robots' misses count at most once each (odds no lower than the exact
                // posterior's) and a robot's own misses are not lost (no higher than one robot's alone).
                assert!(
                    odds(got) >= odds(&team) * (1.0 - 1e-6),
                    "{got:?} vs {team:?}"
                );
                assert!(
                    odds(got) <= odds(&alone) * (1.0 + 1e-6),
                    "{got:?} vs {alone:?}"
                );
            } else {
                assert!(
                    odds(got) <= odds(&team) * (1.0 + 1e-6),
                    "{got:?} vs {team:?}"
                );
                assert!(
                    odds(got) >= odds(&alone) * (1.0 - 1e-6),
                    "{got:?} vs {alone:?}"
                );
            }
        }
    }

    #[test]
    fn own_evidence_sharing_sends_own_evidence_and_merges_every_teammates_newest() {
        let g = SearchGrid::open(12, 1).unwrap();
        let model = ObservationModel::default();
        let make = |id: &str| one_target_robot(id, &g).with_sharing(Sharing::OwnEvidence);
        let (mut a, mut b) = (make("robot_0"), make("robot_1"));
        let mut looks = Vec::new();
        for t in 0..3 {
            for (r, c) in [(&mut a, 1), (&mut b, 10)] {
                r.observe(&model, View::at(c), 0, Observation::Absent);
                r.record_view(&model, View::at(c));
                looks.push((c, Observation::Absent));
            }
            let pb = b.packet(t as f64, Pose2::default());
            a.receive(&pb).unwrap();
        }
        let own = exact(
            &g,
            &model,
            &looks.iter().step_by(2).copied().collect::<Vec<_>>(),
        );
        let sent = a.packet(9.0, Pose2::default()).beliefs;
        for j in 0..12 {
            assert!(
                (sent[j] as f64 - own[j]).abs() < 1e-6,
                "the packet holds a's own evidence"
            );
            assert!((a.own_evidence(0).get(j) - own[j]).abs() < 1e-12);
        }
        let team = exact(&g, &model, &looks);
        for (j, t) in team.iter().enumerate() {
            assert!((a.belief(0).get(j) - t).abs() < 1e-5, "cell {j}");
        }
    }

    #[test]
    fn flags_only_sharing_takes_the_flags_and_keeps_the_beliefs() {
        let model = ObservationModel::default();
        let mut a = robot("robot_0", 0).with_sharing(Sharing::FlagsOnly);
        let mut b = robot("robot_1", 1);
        b.observe(&model, View::at(15), 0, Observation::Absent);
        b.record_view(&model, View::at(15));
        let mut p = b.packet(1.0, Pose2::default());
        p.discovered[1] = true;
        let before = beliefs(&a);
        assert_eq!(a.receive(&p), Ok(Receipt::Merged { targets: 2 }));
        assert_eq!(beliefs(&a), before);
        assert_eq!(a.discovered(), &[false, true]);
    }

    #[test]
    fn duplicate_and_out_of_order_packets_are_ignored() {
        let mut a = robot("robot_0", 0);
        let mut b = robot("robot_1", 1);
        let p0 = b.packet(1.0, Pose2::default());
        let mut p1 = b.packet(2.0, Pose2::default());
        p1.discovered[0] = true;
        assert!(matches!(a.receive(&p1), Ok(Receipt::Merged { .. })));
        let snapshot = beliefs(&a);
        assert_eq!(a.receive(&p1), Ok(Receipt::Stale { last: 1 }));
        assert_eq!(a.receive(&p0), Ok(Receipt::Stale { last: 1 }));
        assert_eq!(beliefs(&a), snapshot);
        assert_eq!(a.teammates()["robot_1"].sequence, 1);
    }

    #[test]
    fn bad_packets_are_rejected_with_the_reason_and_change_nothing() {
        let model = ObservationModel::default();
        let mut a = robot("robot_0", 0);
        a.observe(&model, View::at(0), 0, Observation::Absent);
        a.record_view(&model, View::at(0));
        let good = robot("robot_1", 1).packet(1.0, Pose2::default());
        let snapshot = (
            beliefs(&a),
            a.discovered().to_vec(),
            a.action_map().to_vec(),
        );
        let mut cases: Vec<(TeamPacket, &str)> = Vec::new();
        let mut p = good.clone();
        p.targets[1] = "teapot".into();
        cases.push((p, "unknown target \"teapot\""));
        let mut p = good.clone();
        p.grid.width = 5;
        cases.push((p, "grid is 5x4"));
        let mut p = good.clone();
        p.beliefs[3] = f32::NAN;
        cases.push((p, "beliefs of coke entry 3 is NaN"));
        let mut p = good.clone();
        p.beliefs[16 + 2] = f32::INFINITY;
        cases.push((p, "beliefs of cereal entry 2 is inf"));
        let mut p = good.clone();
        p.beliefs[1] = -0.5;
        cases.push((p, "entry 1 is -0.5"));
        let mut p = good.clone();
        p.action_map[7] = f32::NAN;
        cases.push((p, "action_map entry 7"));
        let mut p = good.clone();
        p.beliefs.pop();
        cases.push((p, "beliefs has 31 entries, expected 32"));
        let mut p = good.clone();
        p.beliefs[16..].iter_mut().for_each(|b| *b = 0.0);
        cases.push((p, "no mass"));
        let mut p = good.clone();
        p.current_target = 2;
        cases.push((p, "current_target 2"));
        let mut p = good.clone();
        p.targets[1] = "coke".into();
        cases.push((p, "listed twice"));
        let mut p = good.clone();
        p.robot_id = "robot_0".into();
        cases.push((p, "own id"));
        for (p, reason) in cases {
            let err = a.receive(&p).unwrap_err();
            assert!(err.to_string().contains(reason), "{err} lacks {reason:?}");
            assert!(err.to_string().contains(&p.robot_id), "{err}");
            assert_eq!(
                (
                    beliefs(&a),
                    a.discovered().to_vec(),
                    a.action_map().to_vec()
                ),
                snapshot
            );
        }
        // Nothing was recorded from the rejected packets: the good one is still new.
        assert!(matches!(a.receive(&good), Ok(Receipt::Merged { .. })));
    }
}
