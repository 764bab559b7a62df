//! Target choice (Eq. 15 traded off against travel) and where a robot verifies or spreads out: the
//! [`TargetChoice`] parameters and the [`TeamState`] methods that use them.

use super::TeamState;
use crate::error::{check, Error};
use vsearch::{DistanceField, Traversability};

/// How a robot picks its next target (Eq. 15 with a distance trade-off).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TargetChoice {
    /// Exponent γ_t of the travel discount: target i scores max_j B_i(j) / (1 + d_A*(robot, j))^γ_t (the
    /// Eq. 9b discount applied to Eq. 15), and the same for the cell it verifies ([`TeamState::verify_cell`]).
    /// 0 gives the paper's plain Eq. 15. The default, 5, values a near look highly: with a wide sensor every
    /// analysis informs on most of the map, so analyses per distance travelled count more than standing on
    /// the very peak. Chosen among γ_t ∈ {1, 2, 3, 4, 5, 6, 8} by Proposed's mean accuracy over Table 1's
    /// four distances on seeds 11–13 (0.762, 0.797, 0.804, 0.805, 0.805, 0.804, 0.792; 4 and 5 apart by
    /// 0.0005), not on the seeds the experiments report (1–3).
    pub gamma: f64,
    /// Factor (in \[0, 1\]) on the score of a target that a teammate, per its last packet, pursues and has
    /// precedence on: it is nearer to the target's best cell than this robot, or as near and its robot id
    /// sorts first. 1 ignores teammates; the default 0 ranks such a target below every other open one, so a
    /// robot takes it only when nothing else is left. **Interpretation:** the paper allows overlap on purpose yet
    /// has robots "rarely go to the same target"; the packet's `current_target` and pose make that possible
    /// without negotiation, and the id order settles ties (e.g. a uniform prior) the same way on every robot.
    pub teammate_factor: f64,
    /// Factor (in \[0, 1\]) on the belief of cells nearer (by travel) to a teammate's last known cell than to
    /// this robot, in target choice and in the action weights: robots leave each other's surroundings to each
    /// other and spread over the map. 1 ignores teammates. **Interpretation** of "an additional cost is
    /// included to trade-off distance of travel against expected likelihood of locating the target".
    pub territory_factor: f64,
    /// Belief (in \[0, 1\]) above which a robot goes to verify its target's best peak
    /// ([`TeamState::verify_cell`]) instead of following the action weights. 1 never does. The default,
    /// 0.003, lies just above the uniform belief of Fig. 6's map (1/359), so an uninformed robot explores by
    /// the action weights only until its first looks have lowered the cells it saw, and below Table 1's
    /// prior peaks, so a robot with prior knowledge checks the likely places first. Chosen in the former
    /// calibrated world (range 8, seeds 11–13), not re-tuned in the world of docs/models.md §5: a
    /// look there too sees most of the 7×7 map the baseline policy is trained on, so the trained kernel
    /// carries little, and robots that explore by it for long stay near their start.
    pub verify_level: f64,
}

impl Default for TargetChoice {
    fn default() -> Self {
        TargetChoice {
            gamma: 5.0,
            teammate_factor: 0.0,
            territory_factor: 0.02,
            verify_level: 0.003,
        }
    }
}

impl TargetChoice {
    /// The paper's target choice (Eq. 15 with "an additional cost ... to trade-off distance of travel ...
    /// similar to Equation 9"): every target scored by max_j B_i(j) / (1 + d_A*(robot, j))^γ, γ the Eq. 9b
    /// exponent `gamma`; no teammate factor, no territory, no verification.
    pub fn paper(gamma: f64) -> Self {
        TargetChoice {
            gamma,
            teammate_factor: 1.0,
            territory_factor: 1.0,
            verify_level: 1.0,
        }
    }

    /// Checks the parameters, naming the first out of range.
    pub fn validate(&self) -> Result<(), Error> {
        check(
            self.gamma.is_finite() && self.gamma >= 0.0,
            "target gamma",
            || format!("must be non-negative, got {}", self.gamma),
        )?;
        check(
            (0.0..=1.0).contains(&self.teammate_factor),
            "teammate factor",
            || format!("must be in [0, 1], got {}", self.teammate_factor),
        )?;
        check(
            (0.0..=1.0).contains(&self.territory_factor),
            "territory factor",
            || format!("must be in [0, 1], got {}", self.territory_factor),
        )?;
        check(
            (0.0..=1.0).contains(&self.verify_level),
            "verify level",
            || format!("must be in [0, 1], got {}", self.verify_level),
        )
    }
}

impl TeamState {
    /// The per-cell factors of [`TargetChoice::territory_factor`]: `territory_factor` on cells strictly nearer
    /// (by travel) to some teammate's last known cell than to the robot (`field` is the robot's), 1 elsewhere.
    pub fn territory(
        &self,
        trav: &Traversability,
        field: &DistanceField,
        choice: &TargetChoice,
    ) -> Result<Vec<f64>, Error> {
        let mut factors = vec![1.0; self.grid.len()];
        if choice.territory_factor >= 1.0 {
            return Ok(factors);
        }
        for cell in self.teammates.values().filter_map(|m| m.cell) {
            if !trav.is_traversable(cell) {
                continue;
            }
            let mate = DistanceField::new(trav, cell)?;
            for (j, f) in factors.iter_mut().enumerate() {
                if mate.get(j) < field.get(j) {
                    *f = choice.territory_factor;
                }
            }
        }
        Ok(factors)
    }

    /// The score of target `i` under Eq. 15 traded off against travel, from the robot's distance `field`:
    /// max_j B_i(j) · t_j / (1 + d_A*(robot, j))^γ_t (the Eq. 9b discount, t the [`TeamState::territory`]
    /// factors; γ_t = 0 and t = 1 give the paper's plain Eq. 15), times `teammate_factor` when a teammate
    /// with precedence pursues target i (see [`TargetChoice::teammate_factor`]). Returns the score and the best cell; `None` for a
    /// discovered target or one with no reachable cell.
    pub fn target_score(
        &self,
        i: usize,
        trav: &Traversability,
        field: &DistanceField,
        territory: &[f64],
        choice: &TargetChoice,
    ) -> Option<(f64, usize)> {
        if self.discovered[i] {
            return None;
        }
        let (score, peak) =
            best_discounted(self.beliefs[i].probs(), territory, field, choice.gamma)?;
        let factor =
            if choice.teammate_factor < 1.0 && self.contested(i, trav, peak, field.get(peak)) {
                choice.teammate_factor
            } else {
                1.0
            };
        Some((score * factor, peak))
    }

    /// Eq. 15: among undiscovered targets, the one with the best [`TeamState::target_score`]; ties (within a
    /// relative 1e-9) go by the robot's preference order. `None` when every target is discovered or out of reach.
    pub fn choose_target(
        &self,
        trav: &Traversability,
        field: &DistanceField,
        territory: &[f64],
        choice: &TargetChoice,
    ) -> Option<usize> {
        let k = self.targets.len();
        let mut best: Option<(usize, f64)> = None;
        for r in 0..k {
            let i = (self.preference + r) % k;
            if let Some((s, _)) = self.target_score(i, trav, field, territory, choice) {
                if best.is_none_or(|(_, b)| s > b * (1.0 + 1e-9)) {
                    best = Some((i, s));
                }
            }
        }
        best.map(|(i, _)| i)
    }

    /// The cell where the robot verifies target `i` when its belief peak reaches
    /// [`TargetChoice::verify_level`]: the reachable cell of the best belief × [`TeamState::territory`]
    /// factor / (1 + d_A*)^γ_t, the cell [`TeamState::target_score`] scores the target by. `None` below the
    /// level or when no cell with belief is reachable.
    pub fn verify_cell(
        &self,
        i: usize,
        field: &DistanceField,
        territory: &[f64],
        choice: &TargetChoice,
    ) -> Option<usize> {
        let b = &self.beliefs[i];
        if b.get(b.argmax()) < choice.verify_level {
            return None;
        }
        best_discounted(b.probs(), territory, field, choice.gamma).map(|(_, cell)| cell)
    }

    /// True when some teammate pursues target `i` and has precedence: it is nearer than this robot's `d` to
    /// the target's `peak` cell, or as near and its id sorts first. The order is total, so of two robots
    /// that agree on the distances exactly one yields.
    fn contested(&self, i: usize, trav: &Traversability, peak: usize, d: f64) -> bool {
        self.teammates.iter().any(|(id, m)| {
            m.current_target == Some(i)
                && m.cell.and_then(|c| trav.astar(c, peak)).is_some_and(|dm| {
                    dm < d - 1e-9 || (dm <= d + 1e-9 && id.as_str() < self.robot_id.as_str())
                })
        })
    }
}

/// The best belief weighted by `factors` and discounted by travel, max_j b_j t_j / (1 + d_j)^γ, and its cell
/// (the lowest index among ties); `None` when no cell with belief is reachable.
fn best_discounted(
    probs: &[f64],
    factors: &[f64],
    field: &DistanceField,
    gamma: f64,
) -> Option<(f64, usize)> {
    let mut best: Option<(f64, usize)> = None;
    for (j, (&b, &d)) in probs.iter().zip(field.distances()).enumerate() {
        if b > 0.0 && d.is_finite() {
            let s = b * factors[j] / (1.0 + d).powf(gamma);
            if best.is_none_or(|(bs, _)| s > bs) {
                best = Some((s, j));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::packet::GridInfo;
    use gridmap::Pose2;
    use vsearch::{Belief, ObservationModel, SearchGrid, View};

    #[test]
    fn eq15_prefers_the_certain_near_target_and_leaves_a_teammates_target() {
        let g = SearchGrid::open(9, 1).unwrap();
        let trav = Traversability::from_search_grid(&g);
        let model = ObservationModel::default();
        let names = vec!["coke".to_string(), "cereal".to_string()];
        let make = |id: &str, pref: usize| {
            TeamState::new(
                id,
                &g,
                GridInfo::of(&g),
                names.clone(),
                vec![Belief::uniform(&g), Belief::uniform(&g)],
                1.0,
                pref,
            )
            .unwrap()
        };
        let mut a = make("robot_0", 0);
        let field = DistanceField::new(&trav, 0).unwrap();
        let ones = vec![1.0; 9];
        let choice = TargetChoice::default();
        // Uniform beliefs: a tie, settled by the preference.
        assert_eq!(a.choose_target(&trav, &field, &ones, &choice), Some(0));
        assert_eq!(
            make("robot_1", 1).choose_target(&trav, &field, &ones, &choice),
            Some(1)
        );
        // Cereal seen at cell 1 (near), coke at cell 8 (far): cereal wins.
        a.observe_located(&model, View::at(1), 1, 1).unwrap();
        a.observe_located(&model, View::at(8), 0, 8).unwrap();
        assert_eq!(a.choose_target(&trav, &field, &ones, &choice), Some(1));
        // Once cereal is discovered, coke is the only choice; with both discovered, none.
        a.discovered[1] = true;
        assert_eq!(a.choose_target(&trav, &field, &ones, &choice), Some(0));
        a.discovered[0] = true;
        assert_eq!(a.choose_target(&trav, &field, &ones, &choice), None);
        // A teammate with precedence (sorts first) pursuing target 0: robot_1 takes target 1 instead.
        let mut b = make("robot_1", 0);
        let mut c = make("robot_0", 0);
        c.set_current_target(Some(0));
        b.receive(&c.packet(0.0, Pose2::default())).unwrap();
        assert_eq!(b.choose_target(&trav, &field, &ones, &choice), Some(1));
        // The order is total: robot_0, as near as robot_1 pursuing target 0, keeps target 0 (exactly one
        // of the two yields).
        b.set_current_target(Some(0));
        c.receive(&b.packet(0.0, Pose2::default())).unwrap();
        assert_eq!(c.choose_target(&trav, &field, &ones, &choice), Some(0));
        // Verifying: nothing below the level; above it the peak.
        let strict = TargetChoice {
            verify_level: 0.5,
            ..choice
        };
        let mut d = make("robot_2", 0);
        assert_eq!(d.verify_cell(0, &field, &ones, &strict), None);
        for _ in 0..8 {
            d.observe_located(&model, View::at(6), 0, 6).unwrap();
        }
        assert!(d.belief(0).get(6) > 0.5);
        assert_eq!(d.verify_cell(0, &field, &ones, &strict), Some(6));
        // Territory: the cells nearer robot_0 (at x = 0) get the factor, robot_1 standing at x = 8.
        let far = DistanceField::new(&trav, 8).unwrap();
        let t = b.territory(&trav, &far, &choice).unwrap();
        assert_eq!(t[0], choice.territory_factor);
        assert_eq!(t[8], 1.0);
    }
}
