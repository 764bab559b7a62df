//! One analysis as a detector reports it (`objsearch_msgs/DetectionArray` in the plane), and the conversions
//! between where a detection is reported (sensor pose + range + bearing, paper B Eq. 16) and search cells.

use crate::error::{check, Error};
use gridmap::{OccupancyGrid, Pose2};
use vsearch::{SearchGrid, SearchGridParams};

/// Where a detector says it saw an object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Place {
    /// Range (m) and bearing (rad, counter-clockwise from the sensor's heading) from the sensor, as a camera
    /// gives them (`Detection.range`, `Detection.bearing`).
    RangeBearing {
        /// Distance from the sensor (m).
        range: f64,
        /// Angle from the sensor's forward axis (rad).
        bearing: f64,
    },
    /// A point in the map frame (`Detection.pose_map`).
    Map {
        /// x (m).
        x: f64,
        /// y (m).
        y: f64,
    },
    /// No location: the detector only says the object is in view (Eq. 3's "present").
    Unknown,
}

/// One object a detector reports.
#[derive(Clone, Debug, PartialEq)]
pub struct Sighting {
    /// The object's name (a target's name: the detection's instance id, or its class when that is empty).
    pub name: String,
    /// Where it was seen.
    pub place: Place,
}

/// One analysis of the scene: where the sensor stood, what it looked for and what it found. A name in
/// `searched` without a sighting was not seen ("searched, not found": Eq. 4 with o = absent).
#[derive(Clone, Debug, PartialEq)]
pub struct Reading {
    /// The sensor's pose in the map frame (`DetectionArray.sensor_pose_map`); its yaw is the view's heading.
    pub sensor: Pose2,
    /// The names the detector looked for.
    pub searched: Vec<String>,
    /// What it found.
    pub sightings: Vec<Sighting>,
}

/// The free cell of `grid` holding the world point (`x`, `y`), or, when that cell is an obstacle, the free
/// cell nearest to it (the lowest index among ties); `None` outside the grid or for a non-finite point.
pub fn nearest_free_cell(grid: &SearchGrid, x: f64, y: f64) -> Option<usize> {
    if !(x.is_finite() && y.is_finite()) {
        return None;
    }
    let cell = grid.cell_at_world(x, y)?;
    if !grid.is_blocked(cell) {
        return Some(cell);
    }
    grid.free_cells()
        .map(|c| (grid.cell_distance(c, cell), c))
        .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
        .map(|(_, c)| c)
}

/// The range (m) and bearing (rad, in [−π, π)) of the centre of cell `cell` from `sensor`.
pub fn range_bearing_of_cell(grid: &SearchGrid, sensor: Pose2, cell: usize) -> (f64, f64) {
    let (cx, cy) = grid.cell_centre_world(cell);
    let (dx, dy) = (cx - sensor.x, cy - sensor.y);
    let bearing = dy.atan2(dx) - sensor.yaw;
    let bearing =
        (bearing + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    ((dx * dx + dy * dy).sqrt(), bearing)
}

/// The free cell where a detection at `place`, seen from `sensor`, lies (Eq. 16's look-up: robot pose +
/// range + bearing). A point in an obstacle cell (an object on a desk, a wall hit by a noisy range) moves
/// back along the ray towards the sensor to the first free cell. `Ok(None)` for [`Place::Unknown`]; an
/// error saying why for a non-finite or negative range, or a point outside the grid or with no free cell on
/// its ray.
pub fn cell_of_place(
    grid: &SearchGrid,
    sensor: Pose2,
    place: Place,
) -> Result<Option<usize>, String> {
    let (range, angle) = match place {
        Place::Unknown => return Ok(None),
        Place::RangeBearing { range, bearing } => {
            if !(range.is_finite() && range >= 0.0 && bearing.is_finite()) {
                return Err(format!(
                    "range {range} m, bearing {bearing} rad is not a location (a range must be finite and \
                     non-negative)"
                ));
            }
            (range, sensor.yaw + bearing)
        }
        Place::Map { x, y } => {
            if !(x.is_finite() && y.is_finite()) {
                return Err(format!("map point ({x}, {y}) is not finite"));
            }
            let (dx, dy) = (x - sensor.x, y - sensor.y);
            ((dx * dx + dy * dy).sqrt(), dy.atan2(dx))
        }
    };
    let (c, s) = (angle.cos(), angle.sin());
    let at = |r: f64| (sensor.x + r * c, sensor.y + r * s);
    let (x, y) = at(range);
    if grid.cell_at_world(x, y).is_none() {
        return Err(format!("({x:.2}, {y:.2}) is outside the search grid"));
    }
    let step = grid.cell_size() / 4.0;
    let mut r = range;
    loop {
        let (px, py) = at(r);
        if let Some(cell) = grid.cell_at_world(px, py).filter(|&c| !grid.is_blocked(c)) {
            return Ok(Some(cell));
        }
        if r <= 0.0 {
            return Err(format!(
                "({x:.2}, {y:.2}) is in an obstacle with no free cell between it and the sensor"
            ));
        }
        r = (r - step).max(0.0);
    }
}

/// The cells of `geometry` as unit cells (one move = one cell, as the team simulator counts).
pub fn unit_cells(geometry: &SearchGrid) -> Result<SearchGrid, Error> {
    Ok(SearchGrid::from_blocked(
        geometry.width(),
        geometry.height(),
        geometry.blocked().to_vec(),
    )?)
}

/// The search cells of a new `map` (a door closed or opened) that replaces `current`'s; fails for a map
/// whose search grid has another size.
pub fn replacement_cells(
    map: &OccupancyGrid,
    params: &SearchGridParams,
    current: &SearchGrid,
) -> Result<SearchGrid, Error> {
    let geometry = SearchGrid::from_occupancy(map, params)?;
    check(
        geometry.width() == current.width() && geometry.height() == current.height(),
        "map",
        || {
            format!(
                "{}x{} search cells replace the {}x{} the search runs on",
                geometry.width(),
                geometry.height(),
                current.width(),
                current.height()
            )
        },
    )?;
    Ok(geometry)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gridmap::OccupancyGrid;
    use vsearch::SearchGridParams;

    /// 6 x 4 m of 0.5 m map cells, origin (−1, −1), a wall of map cells at x ∈ [2, 2.5) for y < 2 m; search
    /// cells of 1 m.
    fn grid() -> SearchGrid {
        let mut map = OccupancyGrid::filled(12, 8, 0.5, 0);
        map.origin = Pose2 {
            x: -1.0,
            y: -1.0,
            yaw: 0.0,
        };
        for my in 0..6 {
            map.set(6, my, 100);
            map.set(7, my, 100);
        }
        let params = SearchGridParams {
            cell_size: 1.0,
            ..SearchGridParams::default()
        };
        SearchGrid::from_occupancy(&map, &params).unwrap()
    }

    #[test]
    fn range_and_bearing_round_trip_to_the_same_cell_from_any_pose() {
        let g = grid();
        for (x, y, yaw) in [(-0.5, -0.5, 0.0), (0.2, 1.7, 2.5), (4.4, 2.9, -3.0)] {
            let sensor = Pose2 { x, y, yaw };
            for cell in g.free_cells() {
                let (range, bearing) = range_bearing_of_cell(&g, sensor, cell);
                assert!((-std::f64::consts::PI..std::f64::consts::PI).contains(&bearing));
                let back = cell_of_place(&g, sensor, Place::RangeBearing { range, bearing });
                assert_eq!(back, Ok(Some(cell)), "{sensor:?} cell {cell}");
                let (cx, cy) = g.cell_centre_world(cell);
                let back = cell_of_place(&g, sensor, Place::Map { x: cx, y: cy });
                assert_eq!(back, Ok(Some(cell)));
            }
        }
    }

    #[test]
    fn a_point_in_a_wall_moves_back_towards_the_sensor_and_bad_places_are_named() {
        let g = grid();
        let wall = g.cell_at_world(2.2, 0.5).unwrap();
        assert!(g.is_blocked(wall));
        let sensor = Pose2 {
            x: -0.5,
            y: 0.5,
            yaw: 0.0,
        };
        let at = cell_of_place(
            &g,
            sensor,
            Place::RangeBearing {
                range: 2.7,
                bearing: 0.0,
            },
        )
        .unwrap();
        assert_eq!(at, g.cell_at_world(1.5, 0.5));
        assert_eq!(cell_of_place(&g, sensor, Place::Unknown), Ok(None));
        let err = cell_of_place(
            &g,
            sensor,
            Place::RangeBearing {
                range: f64::NAN,
                bearing: 0.0,
            },
        );
        assert!(err.unwrap_err().contains("range NaN"));
        let err = cell_of_place(
            &g,
            sensor,
            Place::RangeBearing {
                range: 40.0,
                bearing: 0.0,
            },
        );
        assert!(err.unwrap_err().contains("outside the search grid"));
        assert_eq!(
            nearest_free_cell(&g, 2.2, 0.5).map(|c| g.is_blocked(c)),
            Some(false)
        );
        assert_eq!(nearest_free_cell(&g, f64::INFINITY, 0.5), None);
        assert_eq!(nearest_free_cell(&g, -3.0, 0.5), None);
    }
}
