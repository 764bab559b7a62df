//! Global path planning on an occupancy grid, as a navigation stack's global planner does it: occupied cells
//! are lethal, every cell closer to an obstacle than the robot's radius is blocked (the inflation), and a
//! path is the shortest 8-connected chain of unblocked cells (A*, no corner cutting past a blocked cell).
//!
//! A robot that starts inside the inflation (it was placed or pushed too close to a wall) may leave it: cells
//! that are inflated but not lethal are then passable at a high extra cost, so the path gets out of the
//! inflation as quickly as it can.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::{Error, OccupancyGrid};

/// Extra cost factor for crossing an inflated (but not lethal) cell when the start lies in the inflation.
const INFLATED_COST: f64 = 20.0;

/// What a cell is to the planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellClass {
    /// Free and at least the robot's radius away from every obstacle.
    Free,
    /// Free but closer to an obstacle than the robot's radius.
    Inflated,
    /// Occupied, or unknown when unknown space is treated as an obstacle.
    Lethal,
}

/// An occupancy grid classified for a robot of a given radius.
#[derive(Clone, Debug)]
pub struct Costmap {
    grid: OccupancyGrid,
    class: Vec<CellClass>,
}

impl Costmap {
    /// Classifies `grid` for a robot of `robot_radius` metres: cells with occupancy ≥ `occupied_threshold`
    /// (percent) are lethal, and so are unknown cells unless `unknown_is_free`.
    pub fn new(
        grid: &OccupancyGrid,
        robot_radius: f64,
        occupied_threshold: i8,
        unknown_is_free: bool,
    ) -> Self {
        let (w, h) = (grid.width, grid.height);
        let lethal: Vec<bool> = grid
            .data
            .iter()
            .map(|&v| {
                if v < 0 {
                    !unknown_is_free
                } else {
                    v >= occupied_threshold
                }
            })
            .collect();
        let mut class: Vec<CellClass> = lethal
            .iter()
            .map(|&l| {
                if l {
                    CellClass::Lethal
                } else {
                    CellClass::Free
                }
            })
            .collect();
        // Every cell within the radius (in whole cells, rounded up) of a lethal cell is inflated.
        let r = (robot_radius.max(0.0) / grid.resolution).ceil() as isize;
        let offsets: Vec<(isize, isize)> = (-r..=r)
            .flat_map(|dy| (-r..=r).map(move |dx| (dx, dy)))
            .filter(|&(dx, dy)| {
                ((dx * dx + dy * dy) as f64).sqrt() * grid.resolution <= robot_radius
            })
            .collect();
        for y in 0..h {
            for x in 0..w {
                if !lethal[y * w + x] {
                    continue;
                }
                for &(dx, dy) in &offsets {
                    let (nx, ny) = (x as isize + dx, y as isize + dy);
                    if nx >= 0 && ny >= 0 && (nx as usize) < w && (ny as usize) < h {
                        let c = &mut class[ny as usize * w + nx as usize];
                        if *c == CellClass::Free {
                            *c = CellClass::Inflated;
                        }
                    }
                }
            }
        }
        Costmap {
            grid: grid.clone(),
            class,
        }
    }

    /// The grid it was built from.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The class of the cell containing world point (`x`, `y`), `None` outside the grid.
    pub fn class_at(&self, x: f64, y: f64) -> Option<CellClass> {
        let (cx, cy) = self.grid.world_to_cell(x, y)?;
        Some(self.class[cy * self.grid.width + cx])
    }

    /// The shortest path from `from` to `to` (world coordinates, metres): the centres of the cells it crosses,
    /// with the exact start first and the exact goal last.
    pub fn plan(&self, from: (f64, f64), to: (f64, f64)) -> Result<Vec<(f64, f64)>, Error> {
        let g = &self.grid;
        let (sx, sy) = g
            .world_to_cell(from.0, from.1)
            .ok_or(Error::StartOutside(from.0, from.1))?;
        let (gx, gy) = g
            .world_to_cell(to.0, to.1)
            .ok_or(Error::GoalOutside(to.0, to.1))?;
        let w = g.width;
        let start = sy * w + sx;
        let goal = gy * w + gx;
        if self.class[start] == CellClass::Lethal {
            return Err(Error::StartInObstacle(from.0, from.1));
        }
        if self.class[goal] != CellClass::Free {
            return Err(Error::GoalBlocked(to.0, to.1));
        }
        let escaping = self.class[start] == CellClass::Inflated;
        let step_cost = |c: usize| match self.class[c] {
            CellClass::Free => Some(1.0),
            CellClass::Inflated if escaping => Some(INFLATED_COST),
            _ => None,
        };
        let heuristic = |c: usize| {
            let (dx, dy) = ((c % w).abs_diff(gx) as f64, (c / w).abs_diff(gy) as f64);
            dx.max(dy) + (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy)
        };
        let n = self.class.len();
        let mut cost = vec![f64::INFINITY; n];
        let mut parent = vec![usize::MAX; n];
        let mut open = BinaryHeap::new();
        cost[start] = 0.0;
        open.push(SmallestFirst {
            key: heuristic(start),
            cell: start,
        });
        while let Some(SmallestFirst { cell, key: f }) = open.pop() {
            if cell == goal {
                break;
            }
            if f > cost[cell] + heuristic(cell) + 1e-9 {
                continue; // a stale entry
            }
            let (x, y) = ((cell % w) as isize, (cell / w) as isize);
            for (dx, dy) in EIGHT_NEIGHBOURS {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx as usize >= w || ny as usize >= g.height {
                    continue;
                }
                let next = ny as usize * w + nx as usize;
                let Some(unit) = step_cost(next) else {
                    continue;
                };
                let diagonal = dx != 0 && dy != 0;
                if diagonal
                    && (step_cost(y as usize * w + nx as usize).is_none()
                        || step_cost(ny as usize * w + x as usize).is_none())
                {
                    continue; // no corner cutting
                }
                let c = cost[cell]
                    + unit
                        * if diagonal {
                            std::f64::consts::SQRT_2
                        } else {
                            1.0
                        };
                if c < cost[next] {
                    cost[next] = c;
                    parent[next] = cell;
                    open.push(SmallestFirst {
                        key: c + heuristic(next),
                        cell: next,
                    });
                }
            }
        }
        if !cost[goal].is_finite() {
            return Err(Error::NoPath(from.0, from.1, to.0, to.1));
        }
        let mut cells = vec![goal];
        while let Some(&c) = cells.last() {
            if c == start {
                break;
            }
            cells.push(parent[c]);
        }
        cells.reverse();
        let mut path = vec![from];
        // The cells between the start's and the goal's (none when both are one cell).
        if let [_, between @ .., _] = cells.as_slice() {
            path.extend(between.iter().map(|&c| g.cell_to_world(c % w, c / w)));
        }
        path.push(to);
        Ok(path)
    }
}

/// The 8-connected neighbourhood of a grid cell as (dx, dy) offsets: the four sides, then the diagonals.
pub const EIGHT_NEIGHBOURS: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

/// An entry of a grid search's priority queue (Dijkstra, A*): a `BinaryHeap` of them pops the smallest
/// `key` first, ties broken by the smaller cell index, so searches are deterministic.
#[derive(Clone, Copy, Debug)]
pub struct SmallestFirst {
    /// The priority (a path cost, or cost plus heuristic).
    pub key: f64,
    /// The cell index.
    pub cell: usize,
}

impl PartialEq for SmallestFirst {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for SmallestFirst {}

impl PartialOrd for SmallestFirst {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for SmallestFirst {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .key
            .total_cmp(&self.key)
            .then_with(|| other.cell.cmp(&self.cell))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FREE, OCCUPIED, UNKNOWN};

    /// A 10 × 10 grid of 0.1 m cells with a wall at column 5 from row 0 to row 7 (a gap at rows 8–9).
    fn walled() -> OccupancyGrid {
        let mut g = OccupancyGrid::filled(10, 10, 0.1, FREE);
        for y in 0..8 {
            g.set(5, y, OCCUPIED);
        }
        g
    }

    fn length(path: &[(f64, f64)]) -> f64 {
        path.windows(2)
            .map(|p| (p[1].0 - p[0].0).hypot(p[1].1 - p[0].1))
            .sum()
    }

    #[test]
    fn the_path_goes_round_the_wall_through_free_cells() {
        let map = Costmap::new(&walled(), 0.0, 65, false);
        let path = map.plan((0.15, 0.15), (0.85, 0.15)).unwrap();
        assert_eq!(path.first(), Some(&(0.15, 0.15)));
        assert_eq!(path.last(), Some(&(0.85, 0.15)));
        for &(x, y) in &path {
            assert_eq!(map.class_at(x, y), Some(CellClass::Free), "({x}, {y})");
        }
        // It must pass above the wall's top corner (0.55, 0.8): no shorter than the two straight legs through
        // the gap's lowest cell centre (0.55, 0.85), 1.568 m; an 8-connected path is at most 8.3 % longer,
        // plus two straight cells where it may not cut the wall's corner.
        assert!(path.iter().any(|&(_, y)| y > 0.8), "{path:?}");
        assert!(
            length(&path) > 1.56 && length(&path) < 1.9,
            "{}",
            length(&path)
        );
    }

    #[test]
    fn a_goal_in_the_start_cell_is_a_straight_step() {
        // Found by the fault-injection suite: base_sim panicked on a goal in the robot's own cell.
        let map = Costmap::new(&walled(), 0.0, 65, false);
        let path = map.plan((0.15, 0.15), (0.16, 0.17)).unwrap();
        assert_eq!(path, vec![(0.15, 0.15), (0.16, 0.17)]);
    }

    #[test]
    fn inflation_closes_a_gap_narrower_than_the_robot() {
        // The 0.2 m gap above the wall is too narrow for a robot of radius 0.25 m.
        let map = Costmap::new(&walled(), 0.25, 65, false);
        assert_eq!(map.class_at(0.55, 0.95), Some(CellClass::Inflated));
        let err = map.plan((0.15, 0.15), (0.85, 0.15)).unwrap_err();
        assert!(matches!(err, Error::NoPath(..)), "{err}");
    }

    #[test]
    fn goals_in_or_near_obstacles_and_outside_the_map_are_refused() {
        let map = Costmap::new(&walled(), 0.1, 65, false);
        assert!(matches!(
            map.plan((0.15, 0.15), (0.55, 0.35)),
            Err(Error::GoalBlocked(..))
        ));
        assert!(matches!(
            map.plan((0.15, 0.15), (0.45, 0.35)),
            Err(Error::GoalBlocked(..))
        ));
        assert!(matches!(
            map.plan((0.15, 0.15), (3.0, 0.35)),
            Err(Error::GoalOutside(..))
        ));
        assert!(matches!(
            map.plan((-1.0, 0.15), (0.15, 0.35)),
            Err(Error::StartOutside(..))
        ));
        assert!(matches!(
            map.plan((0.55, 0.15), (0.15, 0.35)),
            Err(Error::StartInObstacle(..))
        ));
    }

    #[test]
    fn a_start_inside_the_inflation_may_leave_it() {
        let map = Costmap::new(&walled(), 0.1, 65, false);
        assert_eq!(map.class_at(0.45, 0.15), Some(CellClass::Inflated));
        let path = map.plan((0.45, 0.15), (0.15, 0.15)).unwrap();
        assert_eq!(path.last(), Some(&(0.15, 0.15)));
    }

    #[test]
    fn unknown_space_is_an_obstacle_unless_told_otherwise() {
        let mut g = OccupancyGrid::filled(10, 3, 0.1, FREE);
        for y in 0..3 {
            g.set(5, y, UNKNOWN);
        }
        assert!(Costmap::new(&g, 0.0, 65, false)
            .plan((0.05, 0.15), (0.95, 0.15))
            .is_err());
        let path = Costmap::new(&g, 0.0, 65, true)
            .plan((0.05, 0.15), (0.95, 0.15))
            .unwrap();
        assert!((length(&path) - 0.9).abs() < 1e-9, "{path:?}");
    }
}
