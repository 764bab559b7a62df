//! Search cells over an occupancy grid, and line of sight between them.

use crate::error::{check, Error};
use gridmap::{OccupancyGrid, Pose2};

/// How map cells are grouped into search cells.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SearchGridParams {
    /// Side of a search cell (m); rounded to a whole number (at least 1) of map cells.
    pub cell_size: f64,
    /// A map cell with this occupancy percent or more is an obstacle (map_server's trinary maps use 100).
    pub occupied_threshold: i8,
    /// A search cell is an obstacle when more than this fraction of its map cells are obstacles.
    /// Unknown map cells count as free: the target may be there.
    pub obstacle_fraction: f64,
}

impl Default for SearchGridParams {
    fn default() -> Self {
        SearchGridParams {
            cell_size: 1.0,
            occupied_threshold: 65,
            obstacle_fraction: 0.5,
        }
    }
}

/// A grid of search cells: the states (target locations) and actions (cells to analyse) of the VS-POMDP.
///
/// Cells are indexed `y * width + x`, row 0 at the bottom, like `nav_msgs/OccupancyGrid`.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchGrid {
    width: usize,
    height: usize,
    blocked: Vec<bool>,
    free_count: usize,
    /// Map cells per search-cell side.
    factor: usize,
    /// Map cell side (m).
    resolution: f64,
    /// World pose of the map's lower-left corner.
    origin: Pose2,
}

impl SearchGrid {
    /// Groups the cells of `map` (a map_server map or `nav_msgs/OccupancyGrid` data) into search cells.
    /// Search cells on the right and top borders may cover fewer map cells.
    pub fn from_occupancy(map: &OccupancyGrid, params: &SearchGridParams) -> Result<Self, Error> {
        check(
            map.resolution.is_finite() && map.resolution > 0.0,
            "map resolution",
            || format!("must be positive, got {}", map.resolution),
        )?;
        check(map.width > 0 && map.height > 0, "map size", || {
            format!("{}x{} has no cell", map.width, map.height)
        })?;
        check(map.data.len() == map.width * map.height, "map data", || {
            format!(
                "{} values for a {}x{} map",
                map.data.len(),
                map.width,
                map.height
            )
        })?;
        check(
            params.cell_size.is_finite() && params.cell_size > 0.0,
            "cell_size",
            || format!("must be positive, got {}", params.cell_size),
        )?;
        check(
            (0.0..1.0).contains(&params.obstacle_fraction),
            "obstacle_fraction",
            || format!("must be in [0, 1), got {}", params.obstacle_fraction),
        )?;
        let factor = ((params.cell_size / map.resolution).round() as usize).max(1);
        let width = map.width.div_ceil(factor);
        let height = map.height.div_ceil(factor);
        let mut occupied = vec![0usize; width * height];
        let mut total = vec![0usize; width * height];
        for my in 0..map.height {
            for mx in 0..map.width {
                let i = (my / factor) * width + mx / factor;
                total[i] += 1;
                if map.data[my * map.width + mx] >= params.occupied_threshold {
                    occupied[i] += 1;
                }
            }
        }
        let blocked = occupied
            .iter()
            .zip(&total)
            .map(|(&o, &t)| o as f64 > params.obstacle_fraction * t as f64)
            .collect();
        Self::build(width, height, blocked, factor, map.resolution, map.origin)
    }

    /// A grid of unit cells (1 m) with the given obstacle mask, row-major with row 0 at the bottom.
    pub fn from_blocked(width: usize, height: usize, blocked: Vec<bool>) -> Result<Self, Error> {
        if blocked.len() != width * height {
            return Err(Error::SizeMismatch {
                what: "obstacle mask",
                got: blocked.len(),
                width,
                height,
            });
        }
        Self::build(width, height, blocked, 1, 1.0, Pose2::default())
    }

    /// This grid with the cells `cells` made obstacles too (closed doors), same geometry. Fails for a cell
    /// outside the grid or when no free cell would be left.
    pub fn with_cells_blocked(&self, cells: &[usize]) -> Result<Self, Error> {
        let mut blocked = self.blocked.clone();
        for &c in cells {
            self.check_cell(c)?;
            blocked[c] = true;
        }
        Self::build(
            self.width,
            self.height,
            blocked,
            self.factor,
            self.resolution,
            self.origin,
        )
    }

    /// An obstacle-free grid of unit cells.
    pub fn open(width: usize, height: usize) -> Result<Self, Error> {
        Self::from_blocked(width, height, vec![false; width * height])
    }

    fn build(
        width: usize,
        height: usize,
        blocked: Vec<bool>,
        factor: usize,
        resolution: f64,
        origin: Pose2,
    ) -> Result<Self, Error> {
        let free_count = blocked.iter().filter(|&&b| !b).count();
        if free_count == 0 {
            return Err(Error::NoFreeCell { width, height });
        }
        Ok(SearchGrid {
            width,
            height,
            blocked,
            free_count,
            factor,
            resolution,
            origin,
        })
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Number of cells, free or not.
    pub fn len(&self) -> usize {
        self.blocked.len()
    }

    /// Always false: a search grid has at least one (free) cell.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of free cells: the states of the VS-POMDP.
    pub fn free_count(&self) -> usize {
        self.free_count
    }

    /// True when cell `i` is an obstacle (cannot hold the target, cannot be analysed, blocks sight).
    pub fn is_blocked(&self, i: usize) -> bool {
        self.blocked[i]
    }

    /// The obstacle mask, one flag per cell.
    pub fn blocked(&self) -> &[bool] {
        &self.blocked
    }

    /// Indices of the free cells, in order.
    pub fn free_cells(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&i| !self.blocked[i])
    }

    /// The index of column `x`, row `y`.
    pub fn index(&self, x: usize, y: usize) -> usize {
        y * self.width + x
    }

    /// The column and row of cell `i`.
    pub fn coords(&self, i: usize) -> (usize, usize) {
        (i % self.width, i / self.width)
    }

    /// Euclidean distance between the centres of two cells, in cells.
    pub fn cell_distance(&self, a: usize, b: usize) -> f64 {
        let (ax, ay) = self.coords(a);
        let (bx, by) = self.coords(b);
        let (dx, dy) = (ax as f64 - bx as f64, ay as f64 - by as f64);
        (dx * dx + dy * dy).sqrt()
    }

    /// Fails with [`Error::CellOutside`] unless `i` is a cell of this grid.
    pub fn check_cell(&self, i: usize) -> Result<(), Error> {
        if i < self.len() {
            Ok(())
        } else {
            Err(Error::CellOutside {
                cell: i,
                width: self.width,
                height: self.height,
            })
        }
    }

    /// Map cells per search-cell side.
    pub fn factor(&self) -> usize {
        self.factor
    }

    /// Side of a search cell (m).
    pub fn cell_size(&self) -> f64 {
        self.resolution * self.factor as f64
    }

    /// The search cell holding map cell (`mx`, `my`), or `None` outside.
    pub fn cell_of_map_cell(&self, mx: usize, my: usize) -> Option<usize> {
        let (x, y) = (mx / self.factor, my / self.factor);
        (x < self.width && y < self.height).then(|| self.index(x, y))
    }

    /// The search cell holding the world point (`wx`, `wy`) (the Eq. 16 look-up of a detection's global
    /// position), or `None` outside the grid.
    pub fn cell_at_world(&self, wx: f64, wy: f64) -> Option<usize> {
        let (s, c) = self.origin.yaw.sin_cos();
        let (dx, dy) = (wx - self.origin.x, wy - self.origin.y);
        let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
        let side = self.cell_size();
        let (x, y) = ((lx / side).floor(), (ly / side).floor());
        (x >= 0.0 && y >= 0.0 && (x as usize) < self.width && (y as usize) < self.height)
            .then(|| self.index(x as usize, y as usize))
    }

    /// The world coordinates of the centre of search cell `i`.
    pub fn cell_centre_world(&self, i: usize) -> (f64, f64) {
        let (x, y) = self.coords(i);
        let side = self.cell_size();
        let (lx, ly) = ((x as f64 + 0.5) * side, (y as f64 + 0.5) * side);
        let (s, c) = self.origin.yaw.sin_cos();
        (
            self.origin.x + c * lx - s * ly,
            self.origin.y + s * lx + c * ly,
        )
    }

    /// True when no obstacle cell lies strictly between cells `a` and `b` on the Bresenham line joining
    /// their centres. The line is always traced from the lower index, so sight is symmetric.
    pub fn line_of_sight(&self, a: usize, b: usize) -> bool {
        if a == b {
            return true;
        }
        let (from, to) = if a < b { (a, b) } else { (b, a) };
        let (x0, y0) = self.coords(from);
        let (x1, y1) = self.coords(to);
        let (mut x, mut y) = (x0 as i64, y0 as i64);
        let (x1, y1) = (x1 as i64, y1 as i64);
        let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
        let (sx, sy) = (if x < x1 { 1 } else { -1 }, if y < y1 { 1 } else { -1 });
        let mut err = dx + dy;
        loop {
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
            if x == x1 && y == y1 {
                return true;
            }
            if self.blocked[y as usize * self.width + x as usize] {
                return false;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_with_no_free_cell_is_an_error() {
        let map = OccupancyGrid::filled(6, 4, 0.05, gridmap::OCCUPIED);
        let params = SearchGridParams {
            cell_size: 0.1,
            ..Default::default()
        };
        let err = SearchGrid::from_occupancy(&map, &params).unwrap_err();
        assert!(
            matches!(
                err,
                Error::NoFreeCell {
                    width: 3,
                    height: 2
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("no free cell"));
        assert!(SearchGrid::from_blocked(2, 1, vec![true, true]).is_err());
    }

    #[test]
    fn search_cells_group_map_cells_and_world_points() {
        // 5x3 map cells of 0.5 m, search cells of 1 m: 3x2 search cells, the last column and row partial.
        let mut map = OccupancyGrid::filled(5, 3, 0.5, gridmap::FREE);
        map.origin = Pose2 {
            x: 10.0,
            y: 20.0,
            yaw: 0.0,
        };
        map.set(0, 0, 100);
        map.set(1, 0, 100);
        map.set(0, 1, 100);
        map.set(4, 2, 100);
        let params = SearchGridParams {
            cell_size: 1.0,
            ..Default::default()
        };
        let g = SearchGrid::from_occupancy(&map, &params).unwrap();
        assert_eq!((g.width(), g.height(), g.factor()), (3, 2, 2));
        // Cell (0,0): 3 of 4 occupied -> obstacle; cell (2,1) holds one map cell, occupied -> obstacle.
        assert_eq!(g.blocked(), &[true, false, false, false, false, true]);
        assert_eq!(g.free_count(), 4);
        assert_eq!(g.cell_at_world(11.2, 20.1), Some(1));
        assert_eq!(g.cell_at_world(9.9, 20.1), None);
        let (wx, wy) = g.cell_centre_world(4);
        assert!((wx - 11.5).abs() < 1e-12 && (wy - 21.5).abs() < 1e-12);
        assert_eq!(g.cell_of_map_cell(4, 2), Some(5));
    }

    #[test]
    fn a_wall_blocks_sight_and_sight_is_symmetric() {
        // 5x5 with a wall at x = 2, y = 0..=3.
        let mut blocked = vec![false; 25];
        for y in 0..4 {
            blocked[y * 5 + 2] = true;
        }
        let g = SearchGrid::from_blocked(5, 5, blocked).unwrap();
        let (a, b) = (g.index(0, 1), g.index(4, 1));
        assert!(!g.line_of_sight(a, b) && !g.line_of_sight(b, a));
        assert!(g.line_of_sight(g.index(0, 4), g.index(4, 4)));
        assert!(g.line_of_sight(a, g.index(1, 3)));
        // Adjacent cells always see each other; the endpoints themselves never block.
        assert!(g.line_of_sight(g.index(1, 0), g.index(2, 0)));
        for a in 0..25 {
            for b in 0..25 {
                assert_eq!(g.line_of_sight(a, b), g.line_of_sight(b, a));
            }
        }
    }

    #[test]
    fn blocking_cells_keeps_the_geometry_and_the_other_cells() {
        let map = OccupancyGrid {
            origin: Pose2 {
                x: -2.0,
                y: 1.0,
                yaw: 0.0,
            },
            ..OccupancyGrid::filled(8, 6, 0.5, 0)
        };
        let params = SearchGridParams {
            cell_size: 1.0,
            ..SearchGridParams::default()
        };
        let g = SearchGrid::from_occupancy(&map, &params).unwrap();
        let closed = g.with_cells_blocked(&[1, 5]).unwrap();
        assert_eq!(closed.free_count(), g.free_count() - 2);
        assert!(closed.is_blocked(1) && closed.is_blocked(5) && !closed.is_blocked(0));
        assert_eq!(closed.cell_centre_world(7), g.cell_centre_world(7));
        assert_eq!(closed.cell_size(), g.cell_size());
        assert!(g.with_cells_blocked(&[g.len()]).is_err());
        let all: Vec<usize> = (0..g.len()).collect();
        assert!(g.with_cells_blocked(&all).is_err());
    }
}
