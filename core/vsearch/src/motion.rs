//! Motion costs (paper B §3.3): shortest 8-connected paths on the occupancy grid with obstacles inflated by
//! the robot radius, and the Eq. 9b re-weighting of actions by travel distance.

use crate::error::{check, Error};
use crate::grid::SearchGrid;
use gridmap::{OccupancyGrid, SmallestFirst, EIGHT_NEIGHBOURS};
use std::collections::BinaryHeap;

/// Where the robot can drive, at map resolution, and which map cell stands for each search cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Traversability {
    width: usize,
    height: usize,
    /// Map cells the robot's centre may occupy.
    free: Vec<bool>,
    /// Map cells per search-cell side.
    factor: usize,
    /// Per search cell: the traversable map cell nearest its centre, if any.
    representative: Vec<Option<usize>>,
}

impl Traversability {
    /// Inflates the obstacles of `map` (cells at or above `occupied_threshold` percent, and unknown cells) by
    /// `robot_radius` metres, and ties each search cell of `grid` (built from the same map) to a map cell.
    pub fn new(
        map: &OccupancyGrid,
        grid: &SearchGrid,
        robot_radius: f64,
        occupied_threshold: i8,
    ) -> Result<Self, Error> {
        check(
            robot_radius.is_finite() && robot_radius >= 0.0,
            "robot_radius",
            || format!("must be a non-negative number of metres, got {robot_radius}"),
        )?;
        check(
            map.width.div_ceil(grid.factor()) == grid.width()
                && map.height.div_ceil(grid.factor()) == grid.height(),
            "search grid",
            || {
                format!(
                    "{}x{} search cells do not cover the {}x{} map",
                    grid.width(),
                    grid.height(),
                    map.width,
                    map.height
                )
            },
        )?;
        let (w, h) = (map.width, map.height);
        let r = robot_radius / map.resolution;
        let ri = r.floor() as i64;
        let offsets: Vec<(i64, i64)> = (-ri..=ri)
            .flat_map(|dy| (-ri..=ri).map(move |dx| (dx, dy)))
            .filter(|&(dx, dy)| ((dx * dx + dy * dy) as f64) <= r * r)
            .collect();
        let mut free: Vec<bool> = map.data.iter().map(|&v| v >= 0).collect();
        for y in 0..h {
            for x in 0..w {
                let v = map.data[y * w + x];
                if v < 0 {
                    continue;
                }
                if v >= occupied_threshold {
                    for &(dx, dy) in &offsets {
                        let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                        if nx >= 0 && ny >= 0 && nx < w as i64 && ny < h as i64 {
                            free[ny as usize * w + nx as usize] = false;
                        }
                    }
                }
            }
        }
        Ok(Self::with_free(w, h, free, grid))
    }

    /// Traversability of a grid of unit search cells (one map cell each): every free search cell is drivable.
    pub fn from_search_grid(grid: &SearchGrid) -> Self {
        let free = grid.blocked().iter().map(|&b| !b).collect();
        Self::with_free(grid.width(), grid.height(), free, grid)
    }

    fn with_free(width: usize, height: usize, free: Vec<bool>, grid: &SearchGrid) -> Self {
        let f = grid.factor();
        let representative = (0..grid.len())
            .map(|i| {
                let (sx, sy) = grid.coords(i);
                let centre = (sx as f64 + 0.5) * f as f64;
                let centre_y = (sy as f64 + 0.5) * f as f64;
                let mut best: Option<(f64, usize)> = None;
                for my in sy * f..((sy + 1) * f).min(height) {
                    for mx in sx * f..((sx + 1) * f).min(width) {
                        if free[my * width + mx] {
                            let d = (mx as f64 + 0.5 - centre).powi(2)
                                + (my as f64 + 0.5 - centre_y).powi(2);
                            if best.is_none_or(|(bd, _)| d < bd) {
                                best = Some((d, my * width + mx));
                            }
                        }
                    }
                }
                best.map(|(_, m)| m)
            })
            .collect();
        Traversability {
            width,
            height,
            free,
            factor: f,
            representative,
        }
    }

    /// True when the robot can stand in search cell `i`.
    pub fn is_traversable(&self, i: usize) -> bool {
        self.representative[i].is_some()
    }

    /// The A* path length (search cells) from search cell `from` to `to` over 8-connected map cells (no corner
    /// cutting), with the octile distance as heuristic; `None` when `to` cannot be reached.
    pub fn astar(&self, from: usize, to: usize) -> Option<f64> {
        let (start, goal) = (self.representative[from]?, self.representative[to]?);
        let (gx, gy) = ((goal % self.width) as f64, (goal / self.width) as f64);
        let heuristic = |m: usize| {
            let (dx, dy) = (
                ((m % self.width) as f64 - gx).abs(),
                ((m / self.width) as f64 - gy).abs(),
            );
            dx.max(dy) + (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy)
        };
        let mut g = vec![f64::INFINITY; self.free.len()];
        let mut heap = BinaryHeap::new();
        g[start] = 0.0;
        heap.push(SmallestFirst {
            key: heuristic(start),
            cell: start,
        });
        while let Some(SmallestFirst { key, cell }) = heap.pop() {
            if cell == goal {
                return Some(g[goal] / self.factor as f64);
            }
            if key > g[cell] + heuristic(cell) + 1e-9 {
                continue;
            }
            self.for_each_neighbour(cell, |next, step| {
                let cand = g[cell] + step;
                if cand < g[next] {
                    g[next] = cand;
                    heap.push(SmallestFirst {
                        key: cand + heuristic(next),
                        cell: next,
                    });
                }
            });
        }
        None
    }

    fn for_each_neighbour(&self, cell: usize, mut f: impl FnMut(usize, f64)) {
        let (x, y) = ((cell % self.width) as i64, (cell / self.width) as i64);
        let free = |x: i64, y: i64| {
            x >= 0
                && y >= 0
                && x < self.width as i64
                && y < self.height as i64
                && self.free[y as usize * self.width + x as usize]
        };
        for (dx, dy) in EIGHT_NEIGHBOURS {
            let (dx, dy) = (dx as i64, dy as i64);
            let (nx, ny) = (x + dx, y + dy);
            if !free(nx, ny) {
                continue;
            }
            if dx != 0 && dy != 0 {
                if !free(x + dx, y) || !free(x, y + dy) {
                    continue;
                }
                f(
                    ny as usize * self.width + nx as usize,
                    std::f64::consts::SQRT_2,
                );
            } else {
                f(ny as usize * self.width + nx as usize, 1.0);
            }
        }
    }
}

/// Shortest travel distances (search cells) from one search cell to every search cell: one Dijkstra over the
/// map cells, the same lengths A* finds pair by pair. Recompute it when the robot moves or the map changes.
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceField {
    source: usize,
    distances: Vec<f64>,
}

impl DistanceField {
    /// Distances from search cell `source`; fails when the robot cannot stand there.
    pub fn new(trav: &Traversability, source: usize) -> Result<Self, Error> {
        let start = trav
            .representative
            .get(source)
            .ok_or(Error::CellOutside {
                cell: source,
                width: trav.representative.len(),
                height: 1,
            })?
            .ok_or(Error::CellBlocked(source))?;
        let mut d = vec![f64::INFINITY; trav.free.len()];
        let mut heap = BinaryHeap::new();
        d[start] = 0.0;
        heap.push(SmallestFirst {
            key: 0.0,
            cell: start,
        });
        while let Some(SmallestFirst { key, cell }) = heap.pop() {
            if key > d[cell] {
                continue;
            }
            trav.for_each_neighbour(cell, |next, step| {
                let cand = key + step;
                if cand < d[next] {
                    d[next] = cand;
                    heap.push(SmallestFirst {
                        key: cand,
                        cell: next,
                    });
                }
            });
        }
        let f = trav.factor as f64;
        let distances = trav
            .representative
            .iter()
            .map(|r| r.map_or(f64::INFINITY, |m| d[m] / f))
            .collect();
        Ok(DistanceField { source, distances })
    }

    /// The search cell the distances are measured from.
    pub fn source(&self) -> usize {
        self.source
    }

    /// The distance to search cell `i` (infinite when unreachable).
    pub fn get(&self, i: usize) -> f64 {
        self.distances[i]
    }

    /// All distances, one per search cell.
    pub fn distances(&self) -> &[f64] {
        &self.distances
    }
}

/// Eq. 9b: w'(i) = w(i) / (1 + d(c, i))^γ, with d the travel distance from the robot's cell; unreachable cells
/// get 0. **Interpretation** (docs/models.md §3.2): the paper divides by a function of the distance; γ = 1 default.
pub fn discount_by_distance(weights: &[f64], field: &DistanceField, gamma: f64) -> Vec<f64> {
    weights
        .iter()
        .zip(field.distances())
        .map(|(&w, &d)| {
            if d.is_finite() {
                w / (1.0 + d).powf(gamma)
            } else {
                0.0
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::SearchGridParams;

    #[test]
    fn distances_go_around_walls_and_follow_map_changes() {
        // 7x5 unit cells, a wall at x = 3 for y = 0..=3: from (1, 1) to (5, 1) the path climbs over y = 4.
        let mut map = OccupancyGrid::filled(7, 5, 1.0, gridmap::FREE);
        for y in 0..4 {
            map.set(3, y, gridmap::OCCUPIED);
        }
        let grid = SearchGrid::from_occupancy(&map, &SearchGridParams::default()).unwrap();
        let trav = Traversability::new(&map, &grid, 0.0, 65).unwrap();
        let (a, b) = (grid.index(1, 1), grid.index(5, 1));
        let field = DistanceField::new(&trav, a).unwrap();
        // No corner cutting past (3, 3), so the path is (1,1) (2,2) (2,3) (2,4) (3,4) (4,4) (4,3) (4,2) (5,1).
        let s2 = std::f64::consts::SQRT_2;
        let expect = s2 + 1.0 + 1.0 + 1.0 + 1.0 + 1.0 + 1.0 + s2;
        assert!((field.get(b) - expect).abs() < 1e-9, "{}", field.get(b));
        assert!((trav.astar(a, b).unwrap() - expect).abs() < 1e-9);
        assert_eq!(field.get(grid.index(3, 0)), f64::INFINITY);
        // The door at the top closes: b becomes unreachable.
        map.set(3, 4, gridmap::OCCUPIED);
        let grid2 = SearchGrid::from_occupancy(&map, &SearchGridParams::default()).unwrap();
        let trav2 = Traversability::new(&map, &grid2, 0.0, 65).unwrap();
        assert_eq!(DistanceField::new(&trav2, a).unwrap().get(b), f64::INFINITY);
        assert_eq!(trav2.astar(a, b), None);
        let w = discount_by_distance(&[1.0; 35], &DistanceField::new(&trav2, a).unwrap(), 1.0);
        assert_eq!(w[b], 0.0);
        assert_eq!(w[a], 1.0);
        assert!((w[grid.index(2, 1)] - 0.5).abs() < 1e-12);
    }

    #[test]
    fn the_robot_radius_closes_narrow_gaps() {
        // 0.1 m cells, 30x10; a wall at x = 15 with a 3-cell gap at y = 4..=6.
        let mut map = OccupancyGrid::filled(30, 10, 0.1, gridmap::FREE);
        for y in 0..10 {
            if !(4..=6).contains(&y) {
                map.set(15, y, gridmap::OCCUPIED);
            }
        }
        let params = SearchGridParams {
            cell_size: 0.5,
            obstacle_fraction: 0.9,
            ..Default::default()
        };
        let grid = SearchGrid::from_occupancy(&map, &params).unwrap();
        let (a, b) = (grid.index(0, 1), grid.index(5, 1));
        let thin = Traversability::new(&map, &grid, 0.1, 65).unwrap();
        let d = DistanceField::new(&thin, a).unwrap().get(b);
        assert!(d.is_finite() && d > 4.0, "{d}");
        assert!((thin.astar(a, b).unwrap() - d).abs() < 1e-9);
        let fat = Traversability::new(&map, &grid, 0.2, 65).unwrap();
        assert_eq!(DistanceField::new(&fat, a).unwrap().get(b), f64::INFINITY);
        assert!(Traversability::new(&map, &grid, -1.0, 65).is_err());
    }
}
