//! Beliefs over the target's cell: Eq. 4 and Eq. 16 updates, entropy.

use crate::error::{check, Error};
use crate::grid::SearchGrid;
use crate::sensing::{Observation, ObservationModel, Sensed, View};

/// How far from one a prior's sum may be.
const PRIOR_TOLERANCE: f64 = 1e-6;

/// A belief B over the cells of a [`SearchGrid`]: B(i) = P(target in cell i). Obstacle cells hold 0.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Belief {
    probs: Vec<f64>,
}

impl Belief {
    /// The uniform belief over the free cells.
    pub fn uniform(grid: &SearchGrid) -> Self {
        let p = 1.0 / grid.free_count() as f64;
        Belief {
            probs: grid
                .blocked()
                .iter()
                .map(|&b| if b { 0.0 } else { p })
                .collect(),
        }
    }

    /// A belief from given values, checked: one finite non-negative value per cell, zero on obstacles, summing
    /// to one within 1e-6 (then renormalised exactly).
    pub fn from_prior(grid: &SearchGrid, mut values: Vec<f64>) -> Result<Self, Error> {
        if values.len() != grid.len() {
            return Err(Error::SizeMismatch {
                what: "prior",
                got: values.len(),
                width: grid.width(),
                height: grid.height(),
            });
        }
        for (cell, &value) in values.iter().enumerate() {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::PriorInvalidValue { cell, value });
            }
            if value > 0.0 && grid.is_blocked(cell) {
                return Err(Error::PriorOnObstacle { cell, value });
            }
        }
        let sum: f64 = values.iter().sum();
        if (sum - 1.0).abs() > PRIOR_TOLERANCE {
            return Err(Error::PriorNotNormalised {
                sum,
                tolerance: PRIOR_TOLERANCE,
            });
        }
        values.iter_mut().for_each(|v| *v /= sum);
        Ok(Belief { probs: values })
    }

    /// The prior of the paper's Fig. 4: a share `1 − gaussian_share` uniform over the free cells and
    /// `gaussian_share` in an isotropic Gaussian of spread `sigma` (cells) centred on cell `centre`.
    pub fn uniform_plus_gaussian(
        grid: &SearchGrid,
        centre: usize,
        sigma: f64,
        gaussian_share: f64,
    ) -> Result<Self, Error> {
        grid.check_cell(centre)?;
        check(sigma.is_finite() && sigma > 0.0, "prior sigma", || {
            format!("must be positive, got {sigma}")
        })?;
        check(
            (0.0..=1.0).contains(&gaussian_share),
            "gaussian share",
            || format!("must be in [0, 1], got {gaussian_share}"),
        )?;
        let bump: Vec<f64> = (0..grid.len())
            .map(|i| {
                if grid.is_blocked(i) {
                    0.0
                } else {
                    let d = grid.cell_distance(i, centre);
                    (-d * d / (2.0 * sigma * sigma)).exp()
                }
            })
            .collect();
        let bump_sum: f64 = bump.iter().sum();
        let u = 1.0 / grid.free_count() as f64;
        let probs = (0..grid.len())
            .map(|i| {
                if grid.is_blocked(i) {
                    0.0
                } else {
                    (1.0 - gaussian_share) * u + gaussian_share * bump[i] / bump_sum
                }
            })
            .collect();
        Ok(Belief { probs })
    }

    /// The probabilities, one per cell.
    pub fn probs(&self) -> &[f64] {
        &self.probs
    }

    /// P(target in cell `i`).
    pub fn get(&self, i: usize) -> f64 {
        self.probs[i]
    }

    /// Eq. 4 with T = I: B'(s) = O(s, a, o) · B(s) / P(o | a, B). Returns P(o | a, B); when that is zero (the
    /// observation is impossible under the belief) the belief is left as it is.
    ///
    /// Only the cells in view get their own likelihood; all others share the false-positive one, so the cost
    /// is one pass over the grid plus the view window.
    pub fn update(
        &mut self,
        grid: &SearchGrid,
        model: &ObservationModel,
        view: View,
        obs: Observation,
    ) -> f64 {
        let like = |p: f64| match obs {
            Observation::Present => p,
            Observation::Absent => 1.0 - p,
        };
        let mut window: Vec<(usize, f64)> = Vec::with_capacity(64);
        model.for_each_in_view(grid, view, |j, p| window.push((j, like(p))));
        self.apply_likelihoods(like(model.false_positive), &window)
    }

    /// Bayes' rule with likelihood `l` for each `(cell, l)` of `window` and `outside` for every other cell.
    /// Returns the observation's probability under the belief; when that is zero the belief is left as
    /// it is.
    fn apply_likelihoods(&mut self, outside: f64, window: &[(usize, f64)]) -> f64 {
        let (mass_in, like_in) = window.iter().fold((0.0, 0.0), |(m, l), &(j, x)| {
            (m + self.probs[j], l + x * self.probs[j])
        });
        let total: f64 = self.probs.iter().sum();
        let evidence = outside * (total - mass_in) + like_in;
        if !(evidence > 0.0 && evidence.is_finite()) {
            return 0.0;
        }
        if outside > 0.0 {
            // The window's own likelihood, then every cell scaled by the outside one: one pass over the grid.
            let scale_out = outside / evidence;
            for &(j, l) in window {
                self.probs[j] *= l / evidence / scale_out;
            }
            self.probs.iter_mut().for_each(|p| *p *= scale_out);
        } else {
            let mut probs = vec![0.0; self.probs.len()];
            for &(j, l) in window {
                probs[j] = self.probs[j] * l / evidence;
            }
            self.probs = probs;
        }
        evidence / total
    }

    /// Eq. 16 made exact for [`ObservationModel::sample_located`]: a detection reported in cell `at` while
    /// analysing `view`. A target in cell s produces that report with likelihood
    /// - p(s) · q(at | s) when s is in view with a clear line of sight (p the Eq. 3 detection rate,
    ///   q [`ObservationModel::location_probability`]);
    /// - β_block / |V| when s is in view behind an obstacle, and the false-positive rate / |V| out of view,
    ///   when `at` is one of the |V| cells in view (such detections land anywhere in view), else 0.
    ///
    /// The paper's Eq. 16 updates "as if cell `at` had been analysed and the target seen", which leaves out
    /// p(s): looks from a distance then push a target's belief outwards, away from the robot, because misses
    /// (Eq. 4) lower the near cells more than detections raise them. Returns P(report | view, B), and leaves
    /// the belief as it is when that is zero. Fails for a cell outside the grid or an obstacle.
    pub fn update_located(
        &mut self,
        grid: &SearchGrid,
        model: &ObservationModel,
        view: View,
        at: usize,
    ) -> Result<f64, Error> {
        grid.check_cell(at)?;
        if grid.is_blocked(at) {
            return Err(Error::CellBlocked(at));
        }
        let mut window: Vec<(usize, f64)> = Vec::with_capacity(64);
        model.for_each_in_view(grid, view, |j, p| window.push((j, p)));
        let in_view = if window.is_empty() {
            at == view.cell
        } else {
            window.iter().any(|&(j, _)| j == at)
        };
        let spread = if in_view {
            1.0 / window.len().max(1) as f64
        } else {
            0.0
        };
        let outside = model.false_positive * spread;
        let likes: Vec<(usize, f64)> = window
            .iter()
            .map(|&(j, p)| {
                let l = if grid.line_of_sight(view.cell, j) {
                    p * model.location_probability(grid, view.cell, j, at)
                } else {
                    model.beta_block * spread
                };
                (j, l)
            })
            .collect();
        Ok(self.apply_likelihoods(outside, &likes))
    }

    /// The update for a located report ([`ObservationModel::sample_located`]): a miss by Eq. 4 at `view`, a
    /// detection by [`Belief::update_located`]. Returns the probability of the update's observation as
    /// [`Belief::update`] does.
    pub fn update_sensed(
        &mut self,
        grid: &SearchGrid,
        model: &ObservationModel,
        view: View,
        sensed: Sensed,
    ) -> Result<f64, Error> {
        match sensed {
            Sensed::Absent => Ok(self.update(grid, model, view, Observation::Absent)),
            Sensed::DetectedAt(cell) => self.update_located(grid, model, view, cell),
        }
    }

    /// Shannon entropy H(B) = −Σ b log b (nats).
    pub fn entropy(&self) -> f64 {
        entropy_of(&self.probs)
    }

    /// The most probable cell (the lowest index among ties).
    pub fn argmax(&self) -> usize {
        let mut best = 0;
        for (i, &p) in self.probs.iter().enumerate() {
            if p > self.probs[best] {
                best = i;
            }
        }
        best
    }

    /// The belief-weighted distance (cells) from every cell to `cell`: Σ_j B(j) · d(j, cell).
    pub fn weighted_distance(&self, grid: &SearchGrid, cell: usize) -> f64 {
        self.probs
            .iter()
            .enumerate()
            .filter(|(_, &p)| p > 0.0)
            .map(|(j, &p)| p * grid.cell_distance(j, cell))
            .sum()
    }
}

/// −Σ p log p over the positive entries of `probs`.
pub(crate) fn entropy_of(probs: &[f64]) -> f64 {
    -probs
        .iter()
        .filter(|&&p| p > 0.0)
        .map(|&p| p * p.ln())
        .sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_force_update(
        b: &[f64],
        g: &SearchGrid,
        m: &ObservationModel,
        v: View,
        o: Observation,
    ) -> Vec<f64> {
        let post: Vec<f64> = (0..b.len())
            .map(|s| b[s] * m.likelihood(g, v, s, o))
            .collect();
        let z: f64 = post.iter().sum();
        post.iter().map(|p| p / z).collect()
    }

    #[test]
    fn update_matches_bayes_rule_cell_by_cell() {
        let mut blocked = vec![false; 36];
        blocked[14] = true;
        blocked[15] = true;
        let g = SearchGrid::from_blocked(6, 6, blocked).unwrap();
        let m = ObservationModel::default();
        let mut b = Belief::uniform_plus_gaussian(&g, 20, 1.0, 0.3).unwrap();
        for (cell, obs) in [
            (13, Observation::Absent),
            (20, Observation::Present),
            (2, Observation::Absent),
        ] {
            let v = View::at(cell);
            let expect = brute_force_update(b.probs(), &g, &m, v, obs);
            let p_obs = b.update(&g, &m, v, obs);
            assert!(p_obs > 0.0 && p_obs < 1.0);
            for (a, e) in b.probs().iter().zip(&expect) {
                assert!((a - e).abs() < 1e-12, "{a} vs {e}");
            }
        }
        assert!((b.probs().iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(b.get(14), 0.0);
    }

    #[test]
    fn detection_at_a_location_raises_it_and_absence_lowers_entropy_little() {
        let g = SearchGrid::open(7, 7).unwrap();
        let m = ObservationModel::default();
        let mut b = Belief::uniform(&g);
        let h0 = b.entropy();
        assert!((h0 - 49f64.ln()).abs() < 1e-12);
        b.update_located(&g, &m, View::at(30), 30).unwrap();
        assert_eq!(b.argmax(), 30);
        assert!(b.entropy() < h0);
        assert!(b.update_located(&g, &m, View::at(30), 49).is_err());
    }

    /// The located update is Bayes' rule for the reports `sample_located` draws: from a uniform prior, the
    /// posterior after "detected at c" matches the frequency with which targets in each cell produce that
    /// report, with noisy locations, an obstacle blocking the view and false positives.
    #[test]
    fn located_update_is_bayes_for_the_sampled_reports() {
        use rand::SeedableRng;
        let mut blocked = vec![false; 49];
        blocked[3 * 7 + 4] = true;
        let g = SearchGrid::from_blocked(7, 7, blocked).unwrap();
        // A constant location spread, and one that grows with range (σ_loc = 0.2 + 0.4·d).
        for (locate_sigma, locate_growth) in [(0.8, 0.0), (0.2, 0.4)] {
            let m = ObservationModel {
                eta: 0.8,
                sigma: 2.0,
                range: 2.5,
                false_positive: 0.2,
                beta_block: 0.1,
                locate_sigma,
                locate_growth,
                ..Default::default()
            };
            let view = View::at(g.index(2, 3));
            let at = g.index(3, 3);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
            let n = 40_000;
            let freq: Vec<f64> = (0..g.len())
                .map(|s| {
                    if g.is_blocked(s) {
                        return 0.0;
                    }
                    let hits = (0..n)
                        .filter(|_| {
                            m.sample_located(&g, view, s, &mut rng) == Sensed::DetectedAt(at)
                        })
                        .count();
                    hits as f64 / n as f64
                })
                .collect();
            let total: f64 = freq.iter().sum();
            let mut b = Belief::uniform(&g);
            let evidence = b.update_located(&g, &m, view, at).unwrap();
            assert!((evidence - total / g.free_count() as f64).abs() < 0.002);
            for s in g.free_cells() {
                let expect = freq[s] / total;
                assert!(
                    (b.get(s) - expect).abs() < 0.01,
                    "cell {:?}: posterior {} vs sampled {expect}",
                    g.coords(s),
                    b.get(s)
                );
            }
            // Behind the obstacle, (6, 3) is in range only of false positives: its posterior is the
            // out-of-view one.
            assert!(b.get(g.index(5, 3)) > 0.0 && b.get(g.index(5, 3)) < b.get(at) / 10.0);
        }
    }

    #[test]
    fn located_detection_puts_the_answer_on_the_target_and_misses_use_eq4() {
        use rand::SeedableRng;
        let g = SearchGrid::open(9, 9).unwrap();
        let m = ObservationModel::default();
        let (view, target) = (View::at(g.index(4, 4)), g.index(5, 4));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (mut hits, n) = (0, 4000);
        for _ in 0..n {
            match m.sample_located(&g, view, target, &mut rng) {
                Sensed::DetectedAt(c) => {
                    assert_eq!(c, target, "a target in view is located at its cell");
                    hits += 1;
                }
                Sensed::Absent => {}
            }
        }
        let p = m.p_present(&g, view, target);
        assert!(
            (hits as f64 / n as f64 - p).abs() < 0.03,
            "{hits}/{n} vs {p}"
        );
        // A target out of view: detections are false positives somewhere in view.
        let far = g.index(0, 0);
        for _ in 0..2000 {
            if let Sensed::DetectedAt(c) = m.sample_located(&g, view, far, &mut rng) {
                assert!(g.cell_distance(c, view.cell) <= m.range);
            }
        }
        let mut b = Belief::uniform(&g);
        b.update_sensed(&g, &m, view, Sensed::DetectedAt(target))
            .unwrap();
        assert_eq!(b.argmax(), target);
        let mut miss = Belief::uniform(&g);
        miss.update_sensed(&g, &m, view, Sensed::Absent).unwrap();
        let mut eq4 = Belief::uniform(&g);
        eq4.update(&g, &m, view, Observation::Absent);
        assert_eq!(miss, eq4);
        assert!(b
            .update_sensed(&g, &m, view, Sensed::DetectedAt(81))
            .is_err());
    }

    #[test]
    fn bad_priors_are_rejected_with_the_reason() {
        let mut blocked = vec![false; 4];
        blocked[3] = true;
        let g = SearchGrid::from_blocked(2, 2, blocked).unwrap();
        let err = Belief::from_prior(&g, vec![0.5, 0.5, 0.5, 0.0]).unwrap_err();
        assert!(matches!(err, Error::PriorNotNormalised { .. }), "{err}");
        assert!(err.to_string().contains("not normalised"));
        let err = Belief::from_prior(&g, vec![0.5, 0.25, 0.0, 0.25]).unwrap_err();
        assert!(
            matches!(err, Error::PriorOnObstacle { cell: 3, .. }),
            "{err}"
        );
        let err = Belief::from_prior(&g, vec![1.5, -0.5, 0.0, 0.0]).unwrap_err();
        assert!(
            matches!(err, Error::PriorInvalidValue { cell: 1, .. }),
            "{err}"
        );
        assert!(Belief::from_prior(&g, vec![0.5]).is_err());
        let b = Belief::from_prior(&g, vec![0.5, 0.25, 0.25, 0.0]).unwrap();
        assert_eq!(b.argmax(), 0);
    }

    #[test]
    fn fig4_prior_has_its_shares() {
        let g = SearchGrid::open(15, 15).unwrap();
        let b = Belief::uniform_plus_gaussian(&g, 100, 1.5, 0.3).unwrap();
        assert!((b.probs().iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(b.argmax(), 100);
        let min = b.probs().iter().cloned().fold(1.0, f64::min);
        assert!((min - 0.7 / 225.0).abs() < 1e-4);
    }
}
