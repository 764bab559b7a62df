//! The observation model of Eq. 3.

use crate::error::{check, Error};
use crate::grid::SearchGrid;
use rand::Rng;

/// What analysing a cell reports about the target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Observation {
    /// The target was seen.
    Present,
    /// The target was not seen.
    Absent,
}

/// What one analysis reports when detections carry a global location (paper B Eq. 16).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Sensed {
    /// The target was not seen.
    Absent,
    /// The target was seen, located in this cell.
    DetectedAt(usize),
}

/// One sensing action: the robot stands in `cell` facing `heading` (rad, counter-clockwise from +x) and
/// analyses the scene. With the default 360° field of view the heading does not matter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The analysed cell (the action a_k).
    pub cell: usize,
    /// The sensor's heading (rad).
    pub heading: f64,
}

impl View {
    /// A view of `cell` with heading 0 (for omnidirectional sensing).
    pub fn at(cell: usize) -> Self {
        View { cell, heading: 0.0 }
    }
}

/// Eq. 3: P(present | target in s_j, analysing a_k).
///
/// - outside the sensor's range or field of view: `false_positive` (the only source of false positives);
/// - inside, when an obstacle blocks the line of sight from k to j: `beta_block`;
/// - inside and visible: `eta · exp(−d² / 2σ²)`, d the distance between the cell centres in cells.
///
/// **Interpretation** (docs/models.md §3): d is measured in search cells, σ encodes how detection degrades with
/// distance, η ≤ 1 is the detection rate at zero distance; the field of view is a cone of `fov` radians
/// around the view's heading (the analysed cell itself is always in view).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ObservationModel {
    /// Detection rate at distance zero (η).
    pub eta: f64,
    /// Spread of the detection rate with distance (σ, cells).
    pub sigma: f64,
    /// Sensor range (cells): farther cells are out of view.
    pub range: f64,
    /// Full opening angle of the field of view (rad); 2π sees all around.
    pub fov: f64,
    /// P(present) when the line of sight is blocked (β_block).
    pub beta_block: f64,
    /// P(present) for a target out of view: the false-positive rate.
    pub false_positive: f64,
    /// Spread of a true detection's reported location around the target's cell (σ_loc, cells; 0: the
    /// target's own cell). Range and bearing are noisy, so a located detection lands in a cell near the
    /// target with weight exp(−d² / 2σ_loc²) over the free cells within 3σ_loc. The spread at range r (the
    /// distance from the analysed cell to the target) is `locate_sigma + locate_growth · r`.
    pub locate_sigma: f64,
    /// Growth of the location spread with range (cells of σ_loc per cell of range; 0: the same at every
    /// range): a camera's range and bearing errors put far detections farther off.
    pub locate_growth: f64,
}

impl Default for ObservationModel {
    fn default() -> Self {
        ObservationModel {
            eta: 0.9,
            sigma: 1.0,
            range: 2.0,
            fov: std::f64::consts::TAU,
            beta_block: 0.05,
            false_positive: 0.01,
            locate_sigma: 0.0,
            locate_growth: 0.0,
        }
    }
}

impl ObservationModel {
    /// Checks every constant, naming the first that is out of range.
    pub fn validate(&self) -> Result<(), Error> {
        let prob = |v: f64| (0.0..=1.0).contains(&v);
        check(prob(self.eta), "eta", || {
            format!("must be in [0, 1], got {}", self.eta)
        })?;
        check(self.sigma.is_finite() && self.sigma > 0.0, "sigma", || {
            format!("must be positive, got {}", self.sigma)
        })?;
        check(self.range.is_finite() && self.range >= 0.0, "range", || {
            format!("must be a non-negative number of cells, got {}", self.range)
        })?;
        check(
            self.fov > 0.0 && self.fov <= std::f64::consts::TAU,
            "fov",
            || format!("must be in (0, 2π], got {}", self.fov),
        )?;
        check(prob(self.beta_block), "beta_block", || {
            format!("must be in [0, 1], got {}", self.beta_block)
        })?;
        check(
            self.false_positive > 0.0 && self.false_positive < 1.0,
            "false_positive",
            || format!("must be in (0, 1), got {}", self.false_positive),
        )?;
        check(
            self.locate_sigma.is_finite() && self.locate_sigma >= 0.0,
            "locate_sigma",
            || {
                format!(
                    "must be a non-negative number of cells, got {}",
                    self.locate_sigma
                )
            },
        )?;
        check(
            self.locate_growth.is_finite() && self.locate_growth >= 0.0,
            "locate_growth",
            || format!("must be non-negative, got {}", self.locate_growth),
        )
    }

    /// The spread σ_loc of a true detection's location, the target in `target` seen from `view_cell`:
    /// `locate_sigma + locate_growth · d(view_cell, target)`.
    pub fn locate_spread(&self, grid: &SearchGrid, view_cell: usize, target: usize) -> f64 {
        if self.locate_growth == 0.0 {
            return self.locate_sigma;
        }
        self.locate_sigma + self.locate_growth * grid.cell_distance(view_cell, target)
    }

    /// Calls `f(cell, weight)` for every free cell where a true detection of a target in `target`, seen from
    /// `view_cell`, may be located, with its unnormalised weight exp(−d² / 2σ_loc²), σ_loc the
    /// [`ObservationModel::locate_spread`] (only `target` itself, weight 1, when σ_loc is 0).
    pub fn for_each_location(
        &self,
        grid: &SearchGrid,
        view_cell: usize,
        target: usize,
        mut f: impl FnMut(usize, f64),
    ) {
        let sigma = self.locate_spread(grid, view_cell, target);
        if sigma == 0.0 {
            f(target, 1.0);
            return;
        }
        let r = (3.0 * sigma).floor() as i64;
        let (cx, cy) = grid.coords(target);
        let (cx, cy) = (cx as i64, cy as i64);
        for y in (cy - r).max(0)..=(cy + r).min(grid.height() as i64 - 1) {
            for x in (cx - r).max(0)..=(cx + r).min(grid.width() as i64 - 1) {
                let j = grid.index(x as usize, y as usize);
                let d2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) as f64;
                if !grid.is_blocked(j) && d2 <= (r * r) as f64 {
                    f(j, (-d2 / (2.0 * sigma * sigma)).exp());
                }
            }
        }
    }

    /// P(a true detection of a target in `target`, seen from `view_cell`, is located in `at`):
    /// [`ObservationModel::for_each_location`]'s weights normalised.
    pub fn location_probability(
        &self,
        grid: &SearchGrid,
        view_cell: usize,
        target: usize,
        at: usize,
    ) -> f64 {
        let (mut total, mut hit) = (0.0, 0.0);
        self.for_each_location(grid, view_cell, target, |j, w| {
            total += w;
            if j == at {
                hit = w;
            }
        });
        if total > 0.0 {
            hit / total
        } else {
            0.0
        }
    }

    /// Half the side of the square window around the analysed cell holding every cell in range.
    pub fn window_radius(&self) -> usize {
        self.range.floor() as usize
    }

    /// P(present | target in `target`, `view`).
    pub fn p_present(&self, grid: &SearchGrid, view: View, target: usize) -> f64 {
        let d = grid.cell_distance(view.cell, target);
        if d > self.range || !self.in_fov(grid, view, target) {
            self.false_positive
        } else if !grid.line_of_sight(view.cell, target) {
            self.beta_block
        } else {
            self.eta * (-d * d / (2.0 * self.sigma * self.sigma)).exp()
        }
    }

    /// P(`obs` | target in `target`, `view`).
    pub fn likelihood(
        &self,
        grid: &SearchGrid,
        view: View,
        target: usize,
        obs: Observation,
    ) -> f64 {
        let p = self.p_present(grid, view, target);
        match obs {
            Observation::Present => p,
            Observation::Absent => 1.0 - p,
        }
    }

    /// Calls `f(cell, P(present))` for every free cell in range and field of view of `view`; every other
    /// free cell has P(present) = `false_positive`.
    pub fn for_each_in_view(&self, grid: &SearchGrid, view: View, mut f: impl FnMut(usize, f64)) {
        let r = self.window_radius() as i64;
        let (cx, cy) = grid.coords(view.cell);
        let (cx, cy) = (cx as i64, cy as i64);
        for y in (cy - r).max(0)..=(cy + r).min(grid.height() as i64 - 1) {
            for x in (cx - r).max(0)..=(cx + r).min(grid.width() as i64 - 1) {
                let j = grid.index(x as usize, y as usize);
                if grid.is_blocked(j) {
                    continue;
                }
                let d2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) as f64;
                if d2 > self.range * self.range || !self.in_fov(grid, view, j) {
                    continue;
                }
                let p = if grid.line_of_sight(view.cell, j) {
                    self.eta * (-d2 / (2.0 * self.sigma * self.sigma)).exp()
                } else {
                    self.beta_block
                };
                f(j, p);
            }
        }
    }

    /// Draws what `view` reports when the target is in cell `target`.
    pub fn sample(
        &self,
        grid: &SearchGrid,
        view: View,
        target: usize,
        rng: &mut impl Rng,
    ) -> Observation {
        if rng.gen::<f64>() < self.p_present(grid, view, target) {
            Observation::Present
        } else {
            Observation::Absent
        }
    }

    /// Draws what `view` reports when the target is in cell `target`, with the detection's global location
    /// as a camera with range and bearing gives it (paper B Eq. 16): a true detection (the target in range,
    /// field of view and line of sight; P(present) as in Eq. 3) is located at a cell drawn from
    /// [`ObservationModel::for_each_location`]'s weights around the target's (its own when σ_loc = 0); any
    /// other detection (a false positive, P = `false_positive` out of view or `beta_block` behind an obstacle) at
    /// a free cell in view drawn uniformly (the view cell if none).
    pub fn sample_located(
        &self,
        grid: &SearchGrid,
        view: View,
        target: usize,
        rng: &mut impl Rng,
    ) -> Sensed {
        if rng.gen::<f64>() >= self.p_present(grid, view, target) {
            return Sensed::Absent;
        }
        let d = grid.cell_distance(view.cell, target);
        if d <= self.range
            && self.in_fov(grid, view, target)
            && grid.line_of_sight(view.cell, target)
        {
            let mut cells = Vec::new();
            self.for_each_location(grid, view.cell, target, |j, w| cells.push((j, w)));
            let total: f64 = cells.iter().map(|c| c.1).sum();
            let mut u = rng.gen::<f64>() * total;
            for &(j, w) in &cells {
                if u < w {
                    return Sensed::DetectedAt(j);
                }
                u -= w;
            }
            return Sensed::DetectedAt(target);
        }
        let mut in_view = Vec::new();
        self.for_each_in_view(grid, view, |j, _| in_view.push(j));
        if in_view.is_empty() {
            Sensed::DetectedAt(view.cell)
        } else {
            Sensed::DetectedAt(in_view[rng.gen_range(0..in_view.len())])
        }
    }

    fn in_fov(&self, grid: &SearchGrid, view: View, target: usize) -> bool {
        if self.fov >= std::f64::consts::TAU || target == view.cell {
            return true;
        }
        let (vx, vy) = grid.coords(view.cell);
        let (tx, ty) = grid.coords(target);
        let bearing = (ty as f64 - vy as f64).atan2(tx as f64 - vx as f64);
        let off = (bearing - view.heading + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        off.abs() <= self.fov / 2.0 + 1e-12
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq3_values_in_view_blocked_and_out_of_range() {
        let mut blocked = vec![false; 25];
        blocked[2 * 5 + 3] = true; // (3, 2)
        let g = SearchGrid::from_blocked(5, 5, blocked).unwrap();
        let m = ObservationModel {
            eta: 0.8,
            sigma: 1.5,
            range: 2.0,
            beta_block: 0.07,
            false_positive: 0.02,
            ..Default::default()
        };
        let v = View::at(g.index(2, 2));
        assert!((m.p_present(&g, v, v.cell) - 0.8).abs() < 1e-12);
        let expect = 0.8 * (-2.0f64 / (2.0 * 2.25)).exp();
        assert!((m.p_present(&g, v, g.index(3, 3)) - expect).abs() < 1e-12);
        // (4, 2) is behind the obstacle at (3, 2).
        assert_eq!(m.p_present(&g, v, g.index(4, 2)), 0.07);
        // (4, 4) is at distance 2.83 > range.
        assert_eq!(m.p_present(&g, v, g.index(4, 4)), 0.02);
        assert!((m.likelihood(&g, v, g.index(4, 4), Observation::Absent) - 0.98).abs() < 1e-12);
        let mut seen = Vec::new();
        m.for_each_in_view(&g, v, |j, p| {
            assert!((p - m.p_present(&g, v, j)).abs() < 1e-12);
            seen.push(j);
        });
        // 13 cells within distance 2 of the centre, minus the obstacle.
        assert_eq!(seen.len(), 12);
    }

    #[test]
    fn field_of_view_limits_the_cells_seen() {
        let g = SearchGrid::open(5, 5).unwrap();
        let m = ObservationModel {
            fov: std::f64::consts::FRAC_PI_2,
            ..Default::default()
        };
        let v = View {
            cell: g.index(2, 2),
            heading: 0.0,
        };
        assert!(m.p_present(&g, v, g.index(3, 2)) > 0.5);
        assert_eq!(m.p_present(&g, v, g.index(1, 2)), m.false_positive);
        assert!(m.p_present(&g, v, g.index(3, 3)) > m.false_positive); // 45° off: on the edge
        assert_eq!(m.p_present(&g, v, g.index(2, 3)), m.false_positive);
    }

    #[test]
    fn bad_constants_are_named() {
        let m = ObservationModel {
            eta: 1.5,
            ..Default::default()
        };
        assert!(m.validate().unwrap_err().to_string().contains("eta"));
        let m = ObservationModel {
            false_positive: 0.0,
            ..Default::default()
        };
        assert!(m
            .validate()
            .unwrap_err()
            .to_string()
            .contains("false_positive"));
        assert!(ObservationModel::default().validate().is_ok());
    }
}
