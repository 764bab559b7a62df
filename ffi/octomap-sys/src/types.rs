//! The values [`crate::OcTree`]'s calls take: sensor model, sensor pose, insertion options, laser scans, boxes,
//! grids, height bands and file formats, each with its conversion to the shim's C struct.

use std::path::Path;

use crate::sys;
use shim_support::ShimError;

/// How one measurement updates a voxel (octomap's sensor model): the probability of occupancy a hit (ray end
/// point) and a miss (voxel crossed by a ray) stand for, the clamping limits that keep the map updatable, and
/// the threshold from which a voxel counts as occupied. Constraints: 0 < `prob_miss` < 0.5 < `prob_hit` < 1 and
/// 0 < `clamping_min` < `occupancy_threshold` < `clamping_max` < 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorModel {
    /// Probability of occupancy of a hit (octomap: 0.7).
    pub prob_hit: f64,
    /// Probability of occupancy of a miss (octomap: 0.4).
    pub prob_miss: f64,
    /// Lower clamping limit of the occupancy probability (octomap: 0.1192).
    pub clamping_min: f64,
    /// Upper clamping limit (octomap: 0.971).
    pub clamping_max: f64,
    /// Occupied at or above this probability (octomap: 0.5).
    pub occupancy_threshold: f64,
}

impl Default for SensorModel {
    /// octomap's defaults.
    fn default() -> Self {
        SensorModel {
            prob_hit: 0.7,
            prob_miss: 0.4,
            clamping_min: 0.1192,
            clamping_max: 0.971,
            occupancy_threshold: 0.5,
        }
    }
}

impl SensorModel {
    pub(crate) fn to_sys(self) -> sys::OctoShimSensorModel {
        sys::OctoShimSensorModel {
            prob_hit: self.prob_hit,
            prob_miss: self.prob_miss,
            clamping_min: self.clamping_min,
            clamping_max: self.clamping_max,
            occupancy_threshold: self.occupancy_threshold,
        }
    }

    pub(crate) fn from_sys(raw: &sys::OctoShimSensorModel) -> Self {
        SensorModel {
            prob_hit: raw.prob_hit,
            prob_miss: raw.prob_miss,
            clamping_min: raw.clamping_min,
            clamping_max: raw.clamping_max,
            occupancy_threshold: raw.occupancy_threshold,
        }
    }
}

/// A sensor's pose in the tree's frame: translation (m) and unit quaternion `[w, x, y, z]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position of the sensor (the rays' origin).
    pub translation: [f64; 3],
    /// Orientation, `[w, x, y, z]`, of unit norm.
    pub rotation: [f64; 4],
}

impl Pose {
    /// A sensor at `translation` with the tree's axes.
    pub fn at(translation: [f64; 3]) -> Self {
        Pose {
            translation,
            rotation: [1.0, 0.0, 0.0, 0.0],
        }
    }

    pub(crate) fn to_sys(self) -> sys::OctoShimPose {
        sys::OctoShimPose {
            translation: self.translation,
            rotation: self.rotation,
        }
    }
}

/// Options of one insertion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Insertion {
    /// Rays are cut at this length (m) and then mark no end point; `None`: unlimited.
    pub max_range: Option<f64>,
    /// Cast one ray per end voxel rather than one per point (octomap's `discretize`): much faster for dense
    /// clouds, the same end voxels.
    pub discretize: bool,
    /// Update only the leaves (octomap's `lazy_eval`): the inner nodes stay stale and the tree unpruned until
    /// [`crate::OcTree::prune`] (for several insertions in a row); otherwise the insertion ends with one update
    /// of the inner nodes and a prune.
    pub lazy: bool,
}

/// A planar laser scan (sensor_msgs/LaserScan's geometry): beam `i` points at `angle_min + i *
/// angle_increment` from the scanner's x axis in its xy plane; readings outside `[range_min, range_max]` or
/// not finite are no returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaserScan<'a> {
    /// Angle of the first beam (rad).
    pub angle_min: f64,
    /// Angle between beams (rad).
    pub angle_increment: f64,
    /// Shortest valid reading (m).
    pub range_min: f64,
    /// Longest valid reading (m).
    pub range_max: f64,
    /// One reading per beam (m).
    pub ranges: &'a [f32],
}

impl LaserScan<'_> {
    /// The returns as flat x, y, z triples in the scanner's frame; fails on a non-finite geometry.
    pub fn points(&self) -> Result<Vec<f32>, ShimError> {
        let geometry = [
            self.angle_min,
            self.angle_increment,
            self.range_min,
            self.range_max,
        ];
        if geometry.iter().any(|v| !v.is_finite()) || self.range_min > self.range_max {
            return Err(ShimError::invalid_argument(format!(
                "laser scan: angle_min {}, angle_increment {}, range [{}, {}] is no valid geometry",
                self.angle_min, self.angle_increment, self.range_min, self.range_max
            )));
        }
        let mut xyz = Vec::with_capacity(3 * self.ranges.len());
        for (i, &r) in self.ranges.iter().enumerate() {
            let r = f64::from(r);
            if !(r.is_finite() && r >= self.range_min && r <= self.range_max) {
                continue;
            }
            let angle = self.angle_min + i as f64 * self.angle_increment;
            xyz.extend([(r * angle.cos()) as f32, (r * angle.sin()) as f32, 0.0]);
        }
        Ok(xyz)
    }
}

/// An axis-aligned box in the tree's frame (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundingBox {
    /// Smallest x, y, z.
    pub min: [f64; 3],
    /// Largest x, y, z.
    pub max: [f64; 3],
}

impl BoundingBox {
    pub(crate) fn to_sys(self) -> sys::OctoShimBox {
        sys::OctoShimBox {
            min: self.min,
            max: self.max,
        }
    }
}

/// The geometry of a 2D grid in the tree's xy plane (nav_msgs/OccupancyGrid's, without rotation): `width` ×
/// `height` cells of edge `resolution`, cell (0, 0)'s lower corner at `origin`, row-major.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridGeometry {
    /// x, y of cell (0, 0)'s lower corner (m).
    pub origin: [f64; 2],
    /// Edge of a cell (m).
    pub resolution: f64,
    /// Cells along x.
    pub width: u32,
    /// Cells along y.
    pub height: u32,
}

impl GridGeometry {
    pub(crate) fn to_sys(self) -> Result<sys::OctoShimGrid, ShimError> {
        if self.width as u64 * self.height as u64 > 1 << 30 {
            return Err(ShimError::invalid_argument(format!(
                "grid of {} x {} cells is too large",
                self.width, self.height
            )));
        }
        Ok(sys::OctoShimGrid {
            origin_x: self.origin[0],
            origin_y: self.origin[1],
            resolution: self.resolution,
            width: self.width,
            height: self.height,
        })
    }
}

/// The heights (m, the tree's z) whose voxels a 2D projection takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeightBand {
    /// Lowest height.
    pub z_min: f64,
    /// Highest height.
    pub z_max: f64,
}

/// OctoMap's file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileFormat {
    /// `.bt`: the maximum-likelihood map, two bits a node (each leaf free or occupied).
    Binary,
    /// `.ot`: every node's occupancy log-odds.
    Full,
}

impl FileFormat {
    /// The format a file's extension names (`.bt` or `.ot`); an error naming the path otherwise.
    pub fn of_path(path: &Path) -> Result<FileFormat, ShimError> {
        match path.extension().and_then(|e| e.to_str()) {
            Some("bt") => Ok(FileFormat::Binary),
            Some("ot") => Ok(FileFormat::Full),
            _ => Err(ShimError::invalid_argument(format!(
                "{}: an OctoMap file ends in .bt (binary) or .ot (full)",
                path.display()
            ))),
        }
    }

    pub(crate) fn to_sys(self) -> i32 {
        match self {
            FileFormat::Binary => sys::OctoShimFormat_OCTO_SHIM_BINARY as i32,
            FileFormat::Full => sys::OctoShimFormat_OCTO_SHIM_FULL as i32,
        }
    }
}
