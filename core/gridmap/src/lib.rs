//! Occupancy grids and the ROS `map_server` map format, in pure Rust.
//!
//! A [`OccupancyGrid`] holds cells in the layout of `nav_msgs/OccupancyGrid`: row-major, row 0 at the
//! bottom (lowest y), values 0–100 for occupancy probability in percent and −1 for unknown.
//! [`load_map`] reads a map_server YAML file and its image; [`save_map`] writes one back
//! (the format of `map_saver`). [`layout`] draws maps from declarative floor layouts; [`view`] says what a
//! camera on the robot sees of one.

mod bounds;
mod error;
pub mod layout;
pub mod layout_file;
mod mapfile;
mod pgm;
mod plan;
pub mod view;

pub use bounds::{check_grid_geometry, MAX_CELLS, MAX_RESOLUTION, MIN_RESOLUTION};
pub use error::Error;
pub use mapfile::{load_map, save_map, MapMetadata, Mode};
pub use pgm::{read_pgm, write_pgm, Gray};
pub use plan::{CellClass, Costmap, SmallestFirst, EIGHT_NEIGHBOURS};

/// Value of an unknown cell.
pub const UNKNOWN: i8 = -1;
/// Value of a certainly free cell.
pub const FREE: i8 = 0;
/// Value of a certainly occupied cell.
pub const OCCUPIED: i8 = 100;

/// A 2D pose in the plane: position in metres, heading in radians.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Pose2 {
    /// x coordinate (m).
    pub x: f64,
    /// y coordinate (m).
    pub y: f64,
    /// heading (rad), counter-clockwise from the x axis.
    pub yaw: f64,
}

/// An occupancy grid laid out like `nav_msgs/OccupancyGrid`.
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyGrid {
    /// Number of columns.
    pub width: usize,
    /// Number of rows.
    pub height: usize,
    /// Cell side (m).
    pub resolution: f64,
    /// World pose of the lower-left corner of cell (0, 0).
    pub origin: Pose2,
    /// Row-major cells, row 0 at the bottom: 0–100 occupancy percent, −1 unknown.
    pub data: Vec<i8>,
}

impl OccupancyGrid {
    /// A grid of the given size with every cell set to `value`.
    pub fn filled(width: usize, height: usize, resolution: f64, value: i8) -> Self {
        OccupancyGrid {
            width,
            height,
            resolution,
            origin: Pose2::default(),
            data: vec![value; width * height],
        }
    }

    /// The value at column `x`, row `y` (row 0 at the bottom), or `None` outside the grid.
    pub fn get(&self, x: usize, y: usize) -> Option<i8> {
        (x < self.width && y < self.height).then(|| self.data[y * self.width + x])
    }

    /// Sets the value at column `x`, row `y`. Panics outside the grid.
    pub fn set(&mut self, x: usize, y: usize, value: i8) {
        assert!(
            x < self.width && y < self.height,
            "cell ({x}, {y}) outside the grid"
        );
        self.data[y * self.width + x] = value;
    }

    /// The cell holding the world point (`wx`, `wy`), or `None` outside the grid.
    /// Honours the origin's yaw, as map_server's consumers do.
    pub fn world_to_cell(&self, wx: f64, wy: f64) -> Option<(usize, usize)> {
        let (s, c) = self.origin.yaw.sin_cos();
        let (dx, dy) = (wx - self.origin.x, wy - self.origin.y);
        let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
        let (cx, cy) = (
            (lx / self.resolution).floor(),
            (ly / self.resolution).floor(),
        );
        (cx >= 0.0 && cy >= 0.0 && (cx as usize) < self.width && (cy as usize) < self.height)
            .then_some((cx as usize, cy as usize))
    }

    /// The world coordinates of the centre of cell (`x`, `y`).
    pub fn cell_to_world(&self, x: usize, y: usize) -> (f64, f64) {
        let (lx, ly) = (
            (x as f64 + 0.5) * self.resolution,
            (y as f64 + 0.5) * self.resolution,
        );
        let (s, c) = self.origin.yaw.sin_cos();
        (
            self.origin.x + c * lx - s * ly,
            self.origin.y + s * lx + c * ly,
        )
    }

    /// True when the cell is known and at or above `threshold` percent occupied.
    pub fn is_occupied(&self, x: usize, y: usize, threshold: i8) -> bool {
        self.get(x, y).is_some_and(|v| v >= threshold)
    }

    /// True when the cell is known and below `threshold` percent occupied.
    pub fn is_free(&self, x: usize, y: usize, threshold: i8) -> bool {
        self.get(x, y).is_some_and(|v| v >= 0 && v < threshold)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn world_and_cell_coordinates_round_trip() {
        let mut g = OccupancyGrid::filled(10, 5, 0.5, FREE);
        g.origin = Pose2 {
            x: -1.0,
            y: 2.0,
            yaw: 0.0,
        };
        assert_eq!(g.world_to_cell(-1.0, 2.0), Some((0, 0)));
        assert_eq!(g.world_to_cell(3.9, 4.4), Some((9, 4)));
        assert_eq!(g.world_to_cell(4.0, 2.0), None);
        assert_eq!(g.world_to_cell(-1.01, 2.0), None);
        let (wx, wy) = g.cell_to_world(3, 2);
        assert_eq!(g.world_to_cell(wx, wy), Some((3, 2)));
        assert!((wx - 0.75).abs() < 1e-12 && (wy - 3.25).abs() < 1e-12);
    }

    #[test]
    fn rotated_origin_is_honoured() {
        let mut g = OccupancyGrid::filled(4, 4, 1.0, FREE);
        g.origin = Pose2 {
            x: 0.0,
            y: 0.0,
            yaw: std::f64::consts::FRAC_PI_2,
        };
        // The grid's x axis points along world +y.
        assert_eq!(g.world_to_cell(-0.5, 2.5), Some((2, 0)));
        let (wx, wy) = g.cell_to_world(2, 0);
        assert!((wx + 0.5).abs() < 1e-12 && (wy - 2.5).abs() < 1e-12);
    }

    #[test]
    fn occupancy_predicates_treat_unknown_as_neither() {
        let mut g = OccupancyGrid::filled(2, 1, 1.0, UNKNOWN);
        g.set(1, 0, OCCUPIED);
        assert!(!g.is_free(0, 0, 50) && !g.is_occupied(0, 0, 50));
        assert!(g.is_occupied(1, 0, 50) && !g.is_free(1, 0, 50));
        assert_eq!(g.get(2, 0), None);
    }
}
