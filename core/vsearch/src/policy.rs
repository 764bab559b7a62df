//! Stochastic policies p(a | B) ∝ Σ_s B(s) · W[s][a], and the tabular W of a small map.

use crate::belief::Belief;
use crate::error::Error;
use crate::grid::SearchGrid;
use rand::Rng;
use std::path::Path;

/// A policy that scores every action (cell to analyse) at a belief.
pub trait Policy: Sync {
    /// Writes the action weights Σ_s B(s) · W\[s\]\[a\] for every cell `a` into `out` (0 for obstacles).
    /// Normalised, they are the action distribution p(a | B) (**interpretation**, docs/models.md §3).
    fn action_weights(&self, belief: &Belief, out: &mut [f64]);
}

/// How an action is drawn from the action weights.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Selection {
    /// Sample an action with probability proportional to its weight (the stochastic policy).
    Sample,
    /// Take the heaviest action (the lowest index among ties).
    Argmax,
}

/// Draws an action from `weights` (non-negative, one per cell); `None` when every weight is zero.
pub fn select_action(weights: &[f64], selection: Selection, rng: &mut impl Rng) -> Option<usize> {
    match selection {
        Selection::Argmax => {
            let mut best: Option<usize> = None;
            for (i, &w) in weights.iter().enumerate() {
                if w > 0.0 && best.is_none_or(|b| w > weights[b]) {
                    best = Some(i);
                }
            }
            best
        }
        Selection::Sample => {
            let total: f64 = weights.iter().sum();
            if !(total > 0.0 && total.is_finite()) {
                return None;
            }
            let mut u = rng.gen::<f64>() * total;
            let mut last = None;
            for (i, &w) in weights.iter().enumerate() {
                if w > 0.0 {
                    if u < w {
                        return Some(i);
                    }
                    u -= w;
                    last = Some(i);
                }
            }
            last
        }
    }
}

/// The stochastic weight matrix W\[state\]\[action\] of a small map (the baseline policy), stored densely
/// over all cells: rows and columns of obstacle cells are zero, each free row sums to one.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TabularPolicy {
    width: usize,
    height: usize,
    blocked: Vec<bool>,
    /// Row-major N×N: `weights[s * N + a]`.
    weights: Vec<f64>,
}

impl TabularPolicy {
    /// A policy for `grid` from row-major N×N weights (N = cells of the grid), checked: finite, non-negative,
    /// zero on obstacle rows and columns, every free row with positive mass; free rows are normalised.
    pub fn new(grid: &SearchGrid, mut weights: Vec<f64>) -> Result<Self, Error> {
        let n = grid.len();
        if weights.len() != n * n {
            return Err(Error::InvalidParameter {
                name: "policy weights",
                message: format!("{} entries for {n} cells (need {})", weights.len(), n * n),
            });
        }
        for s in 0..n {
            let row = &mut weights[s * n..(s + 1) * n];
            for (a, &w) in row.iter().enumerate() {
                if !(w.is_finite() && w >= 0.0) {
                    return Err(Error::InvalidParameter {
                        name: "policy weights",
                        message: format!("W[{s}][{a}] = {w} is negative or not finite"),
                    });
                }
                if w > 0.0 && (grid.is_blocked(s) || grid.is_blocked(a)) {
                    return Err(Error::InvalidParameter {
                        name: "policy weights",
                        message: format!("W[{s}][{a}] = {w} involves an obstacle cell"),
                    });
                }
            }
            if !grid.is_blocked(s) {
                let sum: f64 = row.iter().sum();
                if sum <= 0.0 {
                    return Err(Error::InvalidParameter {
                        name: "policy weights",
                        message: format!("row {s} (a free state) has no weight"),
                    });
                }
                row.iter_mut().for_each(|w| *w /= sum);
            }
        }
        Ok(TabularPolicy {
            width: grid.width(),
            height: grid.height(),
            blocked: grid.blocked().to_vec(),
            weights,
        })
    }

    /// Number of map columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of map rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The grid this policy was computed for.
    pub fn grid(&self) -> SearchGrid {
        SearchGrid::from_blocked(self.width, self.height, self.blocked.clone())
            .expect("a policy's grid was valid when the policy was made")
    }

    /// W\[s\]\[a\].
    pub fn weight(&self, s: usize, a: usize) -> f64 {
        self.weights[s * self.blocked.len() + a]
    }

    /// The layer of state `s`: its action weights laid out over the map.
    pub fn layer(&self, s: usize) -> &[f64] {
        let n = self.blocked.len();
        &self.weights[s * n..(s + 1) * n]
    }

    /// Writes the policy as JSON.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        let err = |message: String| Error::PolicyFile {
            path: path.into(),
            message,
        };
        let text = serde_json::to_string(self).map_err(|e| err(e.to_string()))?;
        std::fs::write(path, text).map_err(|e| err(e.to_string()))
    }

    /// Reads a policy written by [`TabularPolicy::save`], checking it as [`TabularPolicy::new`] does.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let err = |message: String| Error::PolicyFile {
            path: path.into(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        let raw: TabularPolicy = serde_json::from_str(&text).map_err(|e| err(e.to_string()))?;
        let grid = SearchGrid::from_blocked(raw.width, raw.height, raw.blocked)
            .map_err(|e| err(e.to_string()))?;
        TabularPolicy::new(&grid, raw.weights).map_err(|e| err(e.to_string()))
    }
}

impl Policy for TabularPolicy {
    fn action_weights(&self, belief: &Belief, out: &mut [f64]) {
        out.iter_mut().for_each(|w| *w = 0.0);
        let n = self.blocked.len();
        for (s, &b) in belief.probs().iter().enumerate() {
            if b > 0.0 {
                for (o, w) in out.iter_mut().zip(&self.weights[s * n..(s + 1) * n]) {
                    *o += b * w;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn selection_samples_in_proportion_and_argmax_is_exact() {
        let w = [0.0, 1.0, 3.0, 0.0];
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut counts = [0usize; 4];
        for _ in 0..4000 {
            counts[select_action(&w, Selection::Sample, &mut rng).unwrap()] += 1;
        }
        assert_eq!(counts[0] + counts[3], 0);
        assert!(
            (counts[2] as f64 / 4000.0 - 0.75).abs() < 0.03,
            "{counts:?}"
        );
        assert_eq!(select_action(&w, Selection::Argmax, &mut rng), Some(2));
        assert_eq!(select_action(&[0.0; 3], Selection::Sample, &mut rng), None);
    }

    #[test]
    fn tabular_policy_round_trips_through_json_and_rejects_bad_files() {
        let g = SearchGrid::from_blocked(2, 2, vec![false, false, true, false]).unwrap();
        let w = vec![
            1.0, 1.0, 0.0, 2.0, //
            0.0, 3.0, 0.0, 1.0, //
            0.0, 0.0, 0.0, 0.0, //
            1.0, 0.0, 0.0, 0.0,
        ];
        let p = TabularPolicy::new(&g, w).unwrap();
        assert!((p.weight(0, 3) - 0.5).abs() < 1e-12);
        let dir = std::env::temp_dir().join(format!("vsearch-policy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("p.json");
        p.save(&path).unwrap();
        assert_eq!(TabularPolicy::load(&path).unwrap(), p);
        std::fs::write(&path, "{\"width\": 2}").unwrap();
        let err = TabularPolicy::load(&path).unwrap_err().to_string();
        assert!(err.contains("p.json"), "{err}");
        let mut bad = vec![0.0; 16];
        bad[2] = 1.0; // an obstacle column
        assert!(TabularPolicy::new(&g, bad).is_err());
        let b = Belief::uniform(&g);
        let mut out = vec![0.0; 4];
        p.action_weights(&b, &mut out);
        assert!((out.iter().sum::<f64>() - 1.0).abs() < 1e-12 && out[2] == 0.0);
    }
}
