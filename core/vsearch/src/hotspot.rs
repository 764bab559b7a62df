//! Hot spots and the best path through them (paper B §3.3, Eq. 10).

use crate::error::{check, Error};
use crate::grid::SearchGrid;
use crate::motion::{discount_by_distance, DistanceField, Traversability};
use rand::Rng;

/// How hot spots are found and paths through them valued.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HotSpotParams {
    /// Random seeds M of the hill climbing.
    pub seeds: usize,
    /// At most this many hot spots (the heaviest) enter the path search, which tries all their orders.
    pub max_hot_spots: usize,
    /// Exponent γ of the distance discount f(w, d) = w / (1 + d)^γ (Eq. 9b).
    pub gamma: f64,
}

impl Default for HotSpotParams {
    fn default() -> Self {
        HotSpotParams {
            seeds: 20,
            max_hot_spots: 5,
            gamma: 1.0,
        }
    }
}

impl HotSpotParams {
    /// Checks the parameters, naming the first that is out of range.
    pub fn validate(&self) -> Result<(), Error> {
        check(self.seeds > 0, "seeds", || "must be at least 1".into())?;
        check(
            (1..=8).contains(&self.max_hot_spots),
            "max_hot_spots",
            || {
                format!(
                    "must be in 1..=8 (all orders are tried), got {}",
                    self.max_hot_spots
                )
            },
        )?;
        check(self.gamma.is_finite() && self.gamma >= 0.0, "gamma", || {
            format!("must be non-negative, got {}", self.gamma)
        })
    }
}

/// Hill-climbs from `seeds` random free cells on `weights` (8-neighbour steepest ascent) to local maxima with
/// positive weight; returns them without repeats, heaviest first (lower index among ties).
pub fn hot_spots(
    grid: &SearchGrid,
    weights: &[f64],
    seeds: usize,
    rng: &mut impl Rng,
) -> Vec<usize> {
    let free: Vec<usize> = grid.free_cells().collect();
    let mut found: Vec<usize> = Vec::new();
    for _ in 0..seeds {
        let mut cell = free[rng.gen_range(0..free.len())];
        loop {
            let best = steepest_neighbour(grid, weights, cell);
            if best == cell {
                break;
            }
            cell = best;
        }
        if weights[cell] > 0.0 && !found.contains(&cell) {
            found.push(cell);
        }
    }
    found.sort_by(|&a, &b| weights[b].total_cmp(&weights[a]).then(a.cmp(&b)));
    found
}

/// The free 8-neighbour of `cell` with the largest weight if it is larger than `cell`'s own (the lower index
/// among ties), else `cell`: one step of steepest ascent; `cell` is a local maximum when it is returned.
fn steepest_neighbour(grid: &SearchGrid, weights: &[f64], cell: usize) -> usize {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let (x, y) = grid.coords(cell);
    let mut best = cell;
    for dy in -1..=1i64 {
        for dx in -1..=1i64 {
            let (nx, ny) = (x as i64 + dx, y as i64 + dy);
            if nx < 0 || ny < 0 || nx >= w || ny >= h {
                continue;
            }
            let n = grid.index(nx as usize, ny as usize);
            if !grid.is_blocked(n) && weights[n] > weights[best] {
                best = n;
            }
        }
    }
    best
}

/// Eq. 10: the value of visiting `order` from `start`, Σ_n f(w(h_n), Σ_{j≤n} d(h_{j−1}, h_j)) with
/// f(w, d) = w / (1 + d)^γ and `distance` the travel distance between two cells.
pub fn path_value(
    start: usize,
    order: &[usize],
    weights: &[f64],
    distance: impl Fn(usize, usize) -> f64,
    gamma: f64,
) -> f64 {
    let (mut prev, mut travelled, mut value) = (start, 0.0, 0.0);
    for &h in order {
        travelled += distance(prev, h);
        if !travelled.is_finite() {
            break;
        }
        value += weights[h] / (1.0 + travelled).powf(gamma);
        prev = h;
    }
    value
}

/// A path through hot spots and its Eq. 10 value.
#[derive(Clone, Debug, PartialEq)]
pub struct HotSpotPath {
    /// The hot spots in visiting order; the robot goes to the first and replans after observing there.
    pub order: Vec<usize>,
    /// Its Eq. 10 value.
    pub value: f64,
}

impl HotSpotPath {
    /// The cell to go to and analyse next, if any.
    pub fn next(&self) -> Option<usize> {
        self.order.first().copied()
    }
}

/// The order of `spots` with the largest Eq. 10 value from `start` (all orders are tried; the first found
/// wins ties). `distance` is called once per pair.
pub fn best_hot_spot_path(
    start: usize,
    spots: &[usize],
    weights: &[f64],
    distance: impl Fn(usize, usize) -> f64,
    gamma: f64,
) -> HotSpotPath {
    let n = spots.len();
    let nodes: Vec<usize> = std::iter::once(start)
        .chain(spots.iter().copied())
        .collect();
    let mut d = vec![0.0; (n + 1) * (n + 1)];
    for i in 0..=n {
        for j in i + 1..=n {
            let v = distance(nodes[i], nodes[j]);
            d[i * (n + 1) + j] = v;
            d[j * (n + 1) + i] = v;
        }
    }
    let index_of = |c: usize| nodes.iter().position(|&x| x == c).expect("a node");
    let dist = |a: usize, b: usize| d[index_of(a) * (n + 1) + index_of(b)];
    let mut perm: Vec<usize> = spots.to_vec();
    let mut best = HotSpotPath {
        order: perm.clone(),
        value: path_value(start, &perm, weights, dist, gamma),
    };
    // Heap's algorithm over the remaining orders.
    let mut c = vec![0usize; n];
    let mut i = 0;
    while i < n {
        if c[i] < i {
            if i % 2 == 0 {
                perm.swap(0, i);
            } else {
                perm.swap(c[i], i);
            }
            let v = path_value(start, &perm, weights, dist, gamma);
            if v > best.value {
                best = HotSpotPath {
                    order: perm.clone(),
                    value: v,
                };
            }
            c[i] += 1;
            i = 0;
        } else {
            c[i] = 0;
            i += 1;
        }
    }
    best
}

/// The motion-aware planner of §3.3: re-weights the policy's action weights by travel distance (Eq. 9b),
/// finds hot spots on the result (the robot's own cell only when it is a local maximum of the weights
/// themselves, not merely of the re-weighted ones), and picks the best path through them (Eq. 10). Call it after every
/// observation (replanning) and with the current [`Traversability`] (so map changes take effect at once).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HotSpotPlanner {
    /// Hot-spot search and discount parameters.
    pub params: HotSpotParams,
}

impl HotSpotPlanner {
    /// A planner with checked parameters.
    pub fn new(params: HotSpotParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(HotSpotPlanner { params })
    }

    /// Plans from the robot's search cell `robot` given the policy's action `weights` (one per cell); the
    /// path is empty when no reachable cell has weight.
    pub fn plan(
        &self,
        grid: &SearchGrid,
        trav: &Traversability,
        weights: &[f64],
        robot: usize,
        rng: &mut impl Rng,
    ) -> Result<HotSpotPath, Error> {
        let field = DistanceField::new(trav, robot)?;
        self.plan_with_field(grid, trav, weights, &field, rng)
    }

    /// [`HotSpotPlanner::plan`] with the robot's distance field already computed (its source is the robot).
    pub fn plan_with_field(
        &self,
        grid: &SearchGrid,
        trav: &Traversability,
        weights: &[f64],
        field: &DistanceField,
        rng: &mut impl Rng,
    ) -> Result<HotSpotPath, Error> {
        if weights.len() != grid.len() {
            return Err(Error::SizeMismatch {
                what: "action weights",
                got: weights.len(),
                width: grid.width(),
                height: grid.height(),
            });
        }
        let discounted = discount_by_distance(weights, field, self.params.gamma);
        let mut spots = hot_spots(grid, &discounted, self.params.seeds, rng);
        let robot = field.source();
        // Eq. 9b divides the robot's own cell by 1 and its neighbours by 2, so that cell is a local maximum
        // of w' wherever the robot stands. It is a hot spot only if it is one of w itself ("grid cells with
        // sufficiently large beliefs", paper B §3.3); otherwise a look where the robot happens to be would
        // always come first, however little the belief there.
        if spots.len() > 1 && steepest_neighbour(grid, weights, robot) != robot {
            spots.retain(|&c| c != robot);
        }
        spots.truncate(self.params.max_hot_spots);
        let distance = |a: usize, b: usize| {
            if a == robot {
                field.get(b)
            } else if b == robot {
                field.get(a)
            } else {
                trav.astar(a, b).unwrap_or(f64::INFINITY)
            }
        };
        Ok(best_hot_spot_path(
            robot,
            &spots,
            weights,
            distance,
            self.params.gamma,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// Fig. 2 in a corridor: the robot at x = 6; two equal peaks (0.3) at x = 0 (distance 6) and x = 13
    /// (distance 7); a third peak (0.2) at x = 15, just past the farther one. Going to the nearer peak first
    /// (the best single cell by Eq. 9b) is worse than the path past the third peak.
    /// On a gentle slope the robot's own cell is a local maximum of w' (Eq. 9b divides it by 1, its
    /// neighbours by 2) but not of w, and going there first would have the larger Eq. 10 value (1.2 + 10/7
    /// against 10/7 + 1.2/13): the planner heads for the real peak instead of looking where it stands;
    /// standing on the peak, it looks there.
    #[test]
    fn robot_cell_is_a_hot_spot_only_on_a_peak_of_the_weights() {
        let grid = SearchGrid::open(9, 1).unwrap();
        let trav = Traversability::from_search_grid(&grid);
        let mut w: Vec<f64> = (0..9).map(|x| 1.0 + 0.1 * x as f64).collect();
        w[8] = 10.0;
        let planner = HotSpotPlanner::new(HotSpotParams {
            seeds: 30,
            ..Default::default()
        })
        .unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let field = DistanceField::new(&trav, 2).unwrap();
        let discounted = discount_by_distance(&w, &field, 1.0);
        assert!(hot_spots(&grid, &discounted, 30, &mut rng).contains(&2));
        let path = planner.plan(&grid, &trav, &w, 2, &mut rng).unwrap();
        assert_eq!(path.next(), Some(8), "{path:?}");
        let path = planner.plan(&grid, &trav, &w, 8, &mut rng).unwrap();
        assert_eq!(path.next(), Some(8), "{path:?}");
    }

    #[test]
    fn nearer_of_two_equal_peaks_first_is_worse_than_the_path_past_a_third() {
        let grid = SearchGrid::open(17, 1).unwrap();
        let trav = Traversability::from_search_grid(&grid);
        let mut w = vec![0.0; 17];
        let (robot, near, far, third) = (6, 0, 13, 15);
        for (c, v) in [(near, 0.3), (far, 0.3), (third, 0.2)] {
            w[c] = v;
        }
        for c in [1, 12, 14, 16] {
            w[c] = 0.05;
        }
        let field = DistanceField::new(&trav, robot).unwrap();
        let discounted = discount_by_distance(&w, &field, 1.0);
        assert!(
            discounted[near] > discounted[far],
            "Eq. 9b alone prefers the nearer peak"
        );
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let spots = hot_spots(&grid, &discounted, 60, &mut rng);
        let mut sorted = spots.clone();
        sorted.sort();
        assert_eq!(sorted, vec![near, far, third]);
        let dist = |a: usize, b: usize| trav.astar(a, b).unwrap();
        let near_first = path_value(robot, &[near, far, third], &w, dist, 1.0);
        let past_third = path_value(robot, &[far, third, near], &w, dist, 1.0);
        // 0.3/7 + 0.3/20 + 0.2/22 vs 0.3/8 + 0.2/10 + 0.3/25.
        assert!((near_first - (0.3 / 7.0 + 0.3 / 20.0 + 0.2 / 22.0)).abs() < 1e-12);
        assert!((past_third - (0.3 / 8.0 + 0.2 / 10.0 + 0.3 / 25.0)).abs() < 1e-12);
        assert!(past_third > near_first);
        let planner = HotSpotPlanner::new(HotSpotParams {
            seeds: 60,
            ..Default::default()
        })
        .unwrap();
        let path = planner.plan(&grid, &trav, &w, robot, &mut rng).unwrap();
        assert_eq!(path.order, vec![far, third, near]);
        assert_eq!(path.next(), Some(far));
        assert!((path.value - past_third).abs() < 1e-12);
    }

    #[test]
    fn best_path_tries_every_order() {
        // Points on a line; distance = |a − b|. Brute force over the 24 orders of 4 spots.
        let w = [0.0, 0.4, 0.1, 0.3, 0.25, 0.0, 0.0, 0.0, 0.0, 0.2];
        let spots = [1, 3, 4, 9];
        let dist = |a: usize, b: usize| (a as f64 - b as f64).abs();
        let best = best_hot_spot_path(5, &spots, &w, dist, 1.0);
        let mut brute = f64::MIN;
        for a in 0..4 {
            for b in 0..4 {
                for c in 0..4 {
                    for d in 0..4 {
                        let idx = [a, b, c, d];
                        let mut s = idx.to_vec();
                        s.sort();
                        s.dedup();
                        if s.len() == 4 {
                            let order: Vec<usize> = idx.iter().map(|&i| spots[i]).collect();
                            brute = brute.max(path_value(5, &order, &w, dist, 1.0));
                        }
                    }
                }
            }
        }
        assert!((best.value - brute).abs() < 1e-12);
        assert!(HotSpotPlanner::new(HotSpotParams {
            max_hot_spots: 9,
            ..Default::default()
        })
        .is_err());
    }
}
