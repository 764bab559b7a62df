//! What a camera on the robot can see of a floor layout: whether a named place (a piece of furniture) is in
//! its view from a sensor pose, and which place a point seen in the map lies on.
//!
//! A place is in view when the centre of its footprint lies inside the camera's horizontal field of view,
//! at a horizontal distance within the camera's depth range, and the straight line from the sensor to it
//! crosses no occupied cell of the drawn layout (walls, obstacles, other furniture) outside the place
//! itself. The check is planar: the camera's pitch and height are not modelled (the layout has no heights).

use std::fmt;

use crate::layout::{Furniture, Layout};
use crate::{OccupancyGrid, Pose2};

/// A camera's view in the floor plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Horizontal field of view (rad).
    pub fov: f64,
    /// Nearest horizontal distance at which a place counts as seen (m).
    pub min_range: f64,
    /// Farthest horizontal distance at which a place counts as seen (m).
    pub max_range: f64,
}

impl Camera {
    /// Checks the numbers: a field of view in (0, 2π], a range 0 ≤ min < max, all finite.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.fov.is_finite() && self.fov > 0.0 && self.fov <= std::f64::consts::TAU) {
            return Err(format!("field of view {} rad must be in (0, 2π]", self.fov));
        }
        if !(self.min_range.is_finite()
            && self.max_range.is_finite()
            && self.min_range >= 0.0
            && self.max_range > self.min_range)
        {
            return Err(format!(
                "range [{}, {}] m must be finite with 0 ≤ min < max",
                self.min_range, self.max_range
            ));
        }
        Ok(())
    }
}

/// Why a place is not in view.
#[derive(Clone, Debug, PartialEq)]
pub enum OutOfView {
    /// The layout has no furniture of that name.
    Unknown(String),
    /// Its centre is outside the field of view: at `bearing` rad from the viewing axis.
    OutsideFov {
        /// Bearing of the place's centre from the viewing axis (rad, counter-clockwise positive).
        bearing: f64,
        /// Half the field of view (rad).
        half_fov: f64,
    },
    /// Its centre is nearer than the camera's range.
    TooNear {
        /// Horizontal distance (m).
        distance: f64,
        /// The camera's nearest range (m).
        min_range: f64,
    },
    /// Its centre is beyond the camera's range.
    TooFar {
        /// Horizontal distance (m).
        distance: f64,
        /// The camera's farthest range (m).
        max_range: f64,
    },
    /// The line of sight crosses an occupied cell at (x, y).
    Blocked {
        /// Centre of the first occupied cell on the line (m).
        x: f64,
        /// Centre of the first occupied cell on the line (m).
        y: f64,
    },
}

impl fmt::Display for OutOfView {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutOfView::Unknown(name) => write!(f, "the layout has no furniture {name}"),
            OutOfView::OutsideFov { bearing, half_fov } => write!(
                f,
                "its centre is {:.0}° from the camera's axis, outside the field of view (±{:.0}°)",
                bearing.to_degrees(),
                half_fov.to_degrees()
            ),
            OutOfView::TooNear {
                distance,
                min_range,
            } => write!(
                f,
                "its centre is {distance:.2} m away, nearer than the camera's range ({min_range} m)"
            ),
            OutOfView::TooFar {
                distance,
                max_range,
            } => write!(
                f,
                "its centre is {distance:.2} m away, beyond the camera's range ({max_range} m)"
            ),
            OutOfView::Blocked { x, y } => {
                write!(f, "the line of sight to it is blocked at ({x:.2}, {y:.2})")
            }
        }
    }
}

/// A layout drawn once, with the camera that looks at it.
#[derive(Clone, Debug)]
pub struct Visibility {
    furniture: Vec<Furniture>,
    grid: OccupancyGrid,
    camera: Camera,
}

impl Visibility {
    /// The layout's furniture and drawn map, seen by `camera` (both checked).
    pub fn new(layout: &Layout, camera: Camera) -> Result<Visibility, String> {
        camera.validate()?;
        Ok(Visibility {
            furniture: layout.furniture.clone(),
            grid: layout.draw()?,
            camera,
        })
    }

    /// The camera.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// Whether place `name` is in view of a sensor at `sensor` (its heading the viewing axis), or why not.
    pub fn place_in_view(&self, sensor: Pose2, name: &str) -> Result<(), OutOfView> {
        let place = self
            .furniture
            .iter()
            .find(|f| f.name == name)
            .ok_or_else(|| OutOfView::Unknown(name.to_string()))?;
        let (cx, cy) = place.centre();
        let (dx, dy) = (cx - sensor.x, cy - sensor.y);
        let distance = dx.hypot(dy);
        let bearing = wrap(dy.atan2(dx) - sensor.yaw);
        let half_fov = self.camera.fov / 2.0;
        if bearing.abs() > half_fov {
            return Err(OutOfView::OutsideFov { bearing, half_fov });
        }
        if distance < self.camera.min_range {
            return Err(OutOfView::TooNear {
                distance,
                min_range: self.camera.min_range,
            });
        }
        if distance > self.camera.max_range {
            return Err(OutOfView::TooFar {
                distance,
                max_range: self.camera.max_range,
            });
        }
        // Walk the line in steps of half a cell; cells of the place itself (grown by a cell for the
        // drawing's rounding) do not block.
        let r = self.grid.resolution;
        let own = [
            place.rect[0] - r,
            place.rect[1] - r,
            place.rect[2] + r,
            place.rect[3] + r,
        ];
        let steps = (distance / (r / 2.0)).ceil() as usize;
        for i in 1..steps {
            let t = i as f64 / steps as f64;
            let (x, y) = (sensor.x + t * dx, sensor.y + t * dy);
            if x >= own[0] && x <= own[2] && y >= own[1] && y <= own[3] {
                continue;
            }
            if let Some((col, row)) = self.grid.world_to_cell(x, y) {
                if self.grid.is_occupied(col, row, 50) {
                    let (x, y) = self.grid.cell_to_world(col, row);
                    return Err(OutOfView::Blocked { x, y });
                }
            }
        }
        Ok(())
    }

    /// The furniture whose footprint, grown by `margin` metres, contains (x, y) (the nearest centre first
    /// when several do).
    pub fn place_at(&self, x: f64, y: f64, margin: f64) -> Option<&str> {
        self.furniture
            .iter()
            .filter(|f| {
                let r = f.rect;
                x >= r[0] - margin && x <= r[2] + margin && y >= r[1] - margin && y <= r[3] + margin
            })
            .min_by(|a, b| {
                let d = |f: &Furniture| {
                    let (cx, cy) = f.centre();
                    (cx - x).hypot(cy - y)
                };
                d(a).total_cmp(&d(b))
            })
            .map(|f| f.name.as_str())
    }
}

/// An angle wrapped into (−π, π].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn kitchen() -> Visibility {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/kitchen.layout.yaml");
        let layout = crate::layout::load_layout(&path).unwrap();
        let camera = Camera {
            fov: 58f64.to_radians(),
            min_range: 0.3,
            max_range: 4.0,
        };
        Visibility::new(&layout, camera).unwrap()
    }

    fn at(x: f64, y: f64, yaw_deg: f64) -> Pose2 {
        Pose2 {
            x,
            y,
            yaw: yaw_deg.to_radians(),
        }
    }

    #[test]
    fn a_viewpoint_facing_its_table_sees_it() {
        let v = kitchen();
        assert_eq!(v.place_in_view(at(2.0, 1.6, 90.0), "table_1"), Ok(()));
        assert_eq!(v.place_in_view(at(2.0, 3.4, -90.0), "table_1"), Ok(()));
        assert_eq!(v.place_in_view(at(3.5, 1.8, 0.0), "table_2"), Ok(()));
        assert_eq!(v.place_in_view(at(5.5, 1.8, 180.0), "table_2"), Ok(()));
        // 25° off the axis is still inside ±29°.
        assert_eq!(v.place_in_view(at(2.0, 1.6, 115.0), "table_1"), Ok(()));
    }

    #[test]
    fn a_camera_turned_away_does_not_see_the_table() {
        let v = kitchen();
        // At table_1_south, turned east towards table_2 (as the robot leaves for table_2_west).
        match v.place_in_view(at(2.0, 1.6, 0.0), "table_1") {
            Err(OutOfView::OutsideFov { bearing, .. }) => {
                assert!((bearing.to_degrees() - 90.0).abs() < 1e-6, "{bearing}")
            }
            other => panic!("{other:?}"),
        }
        let why = v.place_in_view(at(3.5, 1.8, 180.0), "table_2").unwrap_err();
        assert!(why.to_string().contains("180°"), "{why}");
        assert!(why.to_string().contains("±29°"), "{why}");
    }

    #[test]
    fn range_and_walls_limit_the_view() {
        let v = kitchen();
        // From the far side of the kitchen table_2 is beyond 4 m.
        assert!(matches!(
            v.place_in_view(at(0.3, 4.0, -40.0), "table_2"),
            Err(OutOfView::TooFar { .. })
        ));
        // Standing at the table's edge, its centre is nearer than the camera's range.
        assert!(matches!(
            v.place_in_view(at(4.5, 1.55, 90.0), "table_2"),
            Err(OutOfView::TooNear { .. })
        ));
        // From the hall, through the wall east of the entrance door.
        match v.place_in_view(at(2.2, -0.6, 94.0), "table_1") {
            Err(OutOfView::Blocked { y, .. }) => assert!(y.abs() < 0.1, "{y}"),
            other => panic!("{other:?}"),
        }
        // Table 1 stands on the line from (1.0, 2.3) to table_2's centre.
        assert!(matches!(
            v.place_in_view(at(1.0, 2.3, -6.0), "table_2"),
            Err(OutOfView::Blocked { .. })
        ));
        assert_eq!(
            v.place_in_view(at(2.0, 1.6, 90.0), "sofa"),
            Err(OutOfView::Unknown("sofa".into()))
        );
    }

    #[test]
    fn a_point_on_a_table_names_the_table() {
        let v = kitchen();
        assert_eq!(v.place_at(2.0, 2.5, 0.1), Some("table_1"));
        assert_eq!(v.place_at(4.55, 1.75, 0.1), Some("table_2"));
        assert_eq!(v.place_at(5.05, 1.8, 0.1), Some("table_2"));
        assert_eq!(v.place_at(3.3, 1.8, 0.1), None);
    }

    #[test]
    fn a_bad_camera_is_refused() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/kitchen.layout.yaml");
        let layout = crate::layout::load_layout(&path).unwrap();
        let bad = Camera {
            fov: 0.0,
            min_range: 0.3,
            max_range: 4.0,
        };
        assert!(Visibility::new(&layout, bad)
            .unwrap_err()
            .contains("field of view"));
        let bad = Camera {
            fov: 1.0,
            min_range: 4.0,
            max_range: 4.0,
        };
        assert!(Visibility::new(&layout, bad).unwrap_err().contains("range"));
    }
}
