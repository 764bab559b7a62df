//! Declarative floor layouts: rooms, doors, furniture and waypoints as axis-aligned rectangles and points in
//! world metres, drawn into an [`OccupancyGrid`]. The maps in `maps/` are generated from such files
//! (`objsearch map draw`), and planners read the same file for the named places.
//!
//! Drawing order: everything starts unknown; room interiors become free; room outlines become walls of
//! `wall_thickness`, centred on the rectangle's edges (so rooms sharing an edge share one wall); doors cut free
//! openings; furniture and obstacles become occupied. A cell belongs to a rectangle when its centre does.

use crate::{Error, OccupancyGrid, Pose2, FREE, OCCUPIED, UNKNOWN};
use std::collections::HashSet;
use std::path::Path;

/// An axis-aligned rectangle `[x_min, y_min, x_max, y_max]` in world metres.
pub type Rect = [f64; 4];

/// A floor layout, as read from a layout YAML file.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layout {
    /// Cell side of the drawn map (m).
    pub resolution: f64,
    /// The area the map covers; its lower-left corner becomes the map's origin.
    pub bounds: Rect,
    /// Thickness of room walls (m).
    pub wall_thickness: f64,
    /// Rooms: free inside, walled around.
    pub rooms: Vec<Room>,
    /// Openings cut through walls (free).
    #[serde(default)]
    pub doors: Vec<Door>,
    /// Named furniture (occupied): the places where objects may be, such as tables.
    #[serde(default)]
    pub furniture: Vec<Furniture>,
    /// Unnamed occupied rectangles: pillars, inner walls, clutter.
    #[serde(default)]
    pub obstacles: Vec<Rect>,
    /// Robot poses worth naming: the entrance, viewpoints around furniture. Each must be on a free cell.
    #[serde(default)]
    pub waypoints: Vec<Waypoint>,
}

/// A named room.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Room {
    /// Room name, e.g. `kitchen`, `office_3`.
    pub name: String,
    /// What kind of room, e.g. `kitchen`, `office`, `lab`, `corridor`, `conference`.
    pub kind: String,
    /// The room's extent, measured to the middle of its walls.
    pub rect: Rect,
}

/// A named door: an opening through a wall (simulators may close it).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Door {
    /// Door name, e.g. `entrance`, `office_3_door`.
    pub name: String,
    /// The opening; it should span the wall's thickness.
    pub rect: Rect,
}

/// A named piece of furniture: occupied in the map, a location objects may be on.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Furniture {
    /// Name, e.g. `table_1`.
    pub name: String,
    /// Kind as the semantic map names it, e.g. `table`, `counter`, `desk`.
    pub kind: String,
    /// Its footprint.
    pub rect: Rect,
}

impl Furniture {
    /// The centre of the footprint (m).
    pub fn centre(&self) -> (f64, f64) {
        centre(&self.rect)
    }
}

/// A named robot pose.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// Name, e.g. `entrance`, `table_1_south`.
    pub name: String,
    /// Position `[x, y]` (m).
    pub at: [f64; 2],
    /// Heading (rad), counter-clockwise from +x.
    #[serde(default)]
    pub yaw: f64,
    /// The furniture this waypoint looks at, if any.
    #[serde(default)]
    pub views: Option<String>,
}

impl Waypoint {
    /// The waypoint as a pose.
    pub fn pose(&self) -> Pose2 {
        Pose2 {
            x: self.at[0],
            y: self.at[1],
            yaw: self.yaw,
        }
    }
}

/// The centre of a rectangle.
fn centre(r: &Rect) -> (f64, f64) {
    ((r[0] + r[2]) / 2.0, (r[1] + r[3]) / 2.0)
}

/// True when the point lies in the rectangle (edges included).
fn contains(r: &Rect, x: f64, y: f64) -> bool {
    x >= r[0] && x <= r[2] && y >= r[1] && y <= r[3]
}

/// The rectangle grown by `d` on every side (shrunk when `d` is negative).
fn grow(r: &Rect, d: f64) -> Rect {
    [r[0] - d, r[1] - d, r[2] + d, r[3] + d]
}

/// Reads and validates a layout file; errors name the file and the offending entry.
pub fn load_layout(path: &Path) -> Result<Layout, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.into(),
        source,
    })?;
    let yaml_error = |message: String| Error::Yaml {
        path: path.into(),
        message,
    };
    let layout: Layout = serde_yaml::from_str(&text).map_err(|e| yaml_error(e.to_string()))?;
    layout.validate().map_err(yaml_error)?;
    Ok(layout)
}

impl Layout {
    /// Checks sizes, unique names, rectangles inside the bounds, references, and that waypoints are free.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.resolution.is_finite() && self.resolution > 0.0) {
            return Err(format!(
                "resolution must be a positive number, got {}",
                self.resolution
            ));
        }
        if !(self.wall_thickness.is_finite() && self.wall_thickness > 0.0) {
            return Err(format!(
                "wall_thickness must be a positive number, got {}",
                self.wall_thickness
            ));
        }
        check_rect("bounds", &self.bounds)?;
        let cells = ((self.bounds[2] - self.bounds[0]) / self.resolution).round()
            * ((self.bounds[3] - self.bounds[1]) / self.resolution).round();
        if cells > 1e8 {
            return Err(format!(
                "bounds and resolution give {cells} cells: more than 10^8"
            ));
        }
        let mut names = HashSet::new();
        let mut named_rects: Vec<(&str, &str, &Rect)> = Vec::new();
        named_rects.extend(
            self.rooms
                .iter()
                .map(|r| ("room", r.name.as_str(), &r.rect)),
        );
        named_rects.extend(
            self.doors
                .iter()
                .map(|d| ("door", d.name.as_str(), &d.rect)),
        );
        named_rects.extend(
            self.furniture
                .iter()
                .map(|f| ("furniture", f.name.as_str(), &f.rect)),
        );
        for (what, name, rect) in &named_rects {
            if name.is_empty() {
                return Err(format!("a {what} has an empty name"));
            }
            if !names.insert(*name) {
                return Err(format!("the name {name:?} is used twice"));
            }
            check_rect(&format!("{what} {name:?}"), rect)?;
            self.check_inside(&format!("{what} {name:?}"), rect)?;
        }
        for (i, rect) in self.obstacles.iter().enumerate() {
            check_rect(&format!("obstacle {}", i + 1), rect)?;
            self.check_inside(&format!("obstacle {}", i + 1), rect)?;
        }
        for f in &self.furniture {
            let (x, y) = f.centre();
            if self.room_at(x, y).is_none() {
                return Err(format!(
                    "furniture {:?}: its centre ({x}, {y}) is in no room",
                    f.name
                ));
            }
        }
        let grid = self.draw_unchecked();
        for w in &self.waypoints {
            if !names.insert(w.name.as_str()) {
                return Err(format!("the name {:?} is used twice", w.name));
            }
            if let Some(v) = &w.views {
                if !self.furniture.iter().any(|f| &f.name == v) {
                    return Err(format!(
                        "waypoint {:?} views {v:?}, which is no furniture",
                        w.name
                    ));
                }
            }
            let free = grid
                .world_to_cell(w.at[0], w.at[1])
                .is_some_and(|(cx, cy)| grid.get(cx, cy) == Some(FREE));
            if !free {
                return Err(format!(
                    "waypoint {:?} at ({}, {}) is not on a free cell",
                    w.name, w.at[0], w.at[1]
                ));
            }
        }
        Ok(())
    }

    fn check_inside(&self, what: &str, r: &Rect) -> Result<(), String> {
        let b = &self.bounds;
        if r[0] < b[0] || r[1] < b[1] || r[2] > b[2] || r[3] > b[3] {
            return Err(format!("{what} {r:?} reaches outside the bounds {b:?}"));
        }
        Ok(())
    }

    /// Draws the layout into an occupancy grid (validate first: [`load_layout`] does).
    pub fn draw(&self) -> Result<OccupancyGrid, String> {
        self.validate()?;
        Ok(self.draw_unchecked())
    }

    fn draw_unchecked(&self) -> OccupancyGrid {
        let width = ((self.bounds[2] - self.bounds[0]) / self.resolution).round() as usize;
        let height = ((self.bounds[3] - self.bounds[1]) / self.resolution).round() as usize;
        let mut grid = OccupancyGrid::filled(width, height, self.resolution, UNKNOWN);
        grid.origin = Pose2 {
            x: self.bounds[0],
            y: self.bounds[1],
            yaw: 0.0,
        };
        let half = self.wall_thickness / 2.0;
        for room in &self.rooms {
            fill(&mut grid, &grow(&room.rect, -half), FREE);
        }
        for room in &self.rooms {
            let (outer, inner) = (grow(&room.rect, half), grow(&room.rect, -half));
            fill_where(&mut grid, &outer, OCCUPIED, |x, y| !contains(&inner, x, y));
        }
        for door in &self.doors {
            fill(&mut grid, &door.rect, FREE);
        }
        for f in &self.furniture {
            fill(&mut grid, &f.rect, OCCUPIED);
        }
        for r in &self.obstacles {
            fill(&mut grid, r, OCCUPIED);
        }
        grid
    }

    /// Draws door `name` into `grid` (a map of this layout) closed (its opening occupied) or open (free), as a
    /// simulator closes a door mid-run; fails, changing nothing, for a door the layout lacks.
    pub fn draw_door(
        &self,
        grid: &mut OccupancyGrid,
        name: &str,
        open: bool,
    ) -> Result<(), String> {
        let door = self.doors.iter().find(|d| d.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.doors.iter().map(|d| d.name.as_str()).collect();
            format!(
                "no door {name:?} in the layout (doors: {})",
                names.join(", ")
            )
        })?;
        fill(grid, &door.rect, if open { FREE } else { OCCUPIED });
        Ok(())
    }

    /// The room containing the point, if any (the first listed, when rooms overlap).
    pub fn room_at(&self, x: f64, y: f64) -> Option<&Room> {
        self.rooms.iter().find(|r| contains(&r.rect, x, y))
    }

    /// The furniture of that name.
    pub fn furniture_named(&self, name: &str) -> Option<&Furniture> {
        self.furniture.iter().find(|f| f.name == name)
    }

    /// The waypoint of that name.
    pub fn waypoint_named(&self, name: &str) -> Option<&Waypoint> {
        self.waypoints.iter().find(|w| w.name == name)
    }

    /// Of the waypoints named in `among`, the one nearest to (x, y) if it is within `max_distance` metres
    /// (names the layout lacks are skipped).
    pub fn nearest_waypoint<'n>(
        &self,
        x: f64,
        y: f64,
        max_distance: f64,
        among: impl IntoIterator<Item = &'n str>,
    ) -> Option<&'n str> {
        among
            .into_iter()
            .filter_map(|name| {
                let p = self.waypoint_named(name)?.pose();
                Some(((p.x - x).hypot(p.y - y), name))
            })
            .filter(|(d, _)| *d <= max_distance)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, name)| name)
    }
}

fn check_rect(what: &str, r: &Rect) -> Result<(), String> {
    if r.iter().any(|v| !v.is_finite()) || r[0] >= r[2] || r[1] >= r[3] {
        return Err(format!(
            "{what}: {r:?} is not a rectangle [x_min, y_min, x_max, y_max] with min < max"
        ));
    }
    Ok(())
}

fn fill(grid: &mut OccupancyGrid, r: &Rect, value: i8) {
    fill_where(grid, r, value, |_, _| true);
}

/// Sets every cell whose centre lies in `r` and satisfies `keep` to `value`.
fn fill_where(grid: &mut OccupancyGrid, r: &Rect, value: i8, keep: impl Fn(f64, f64) -> bool) {
    for cy in 0..grid.height {
        for cx in 0..grid.width {
            let (x, y) = grid.cell_to_world(cx, cy);
            if contains(r, x, y) && keep(x, y) {
                grid.set(cx, cy, value);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_rooms() -> Layout {
        serde_yaml::from_str(
            "resolution: 0.1
bounds: [0, 0, 4, 2]
wall_thickness: 0.2
rooms:
  - {name: a, kind: office, rect: [0.5, 0.5, 2, 1.5]}
  - {name: b, kind: office, rect: [2, 0.5, 3.5, 1.5]}
doors:
  - {name: a_b, rect: [1.9, 0.8, 2.1, 1.2]}
furniture:
  - {name: desk, kind: desk, rect: [2.8, 0.7, 3.2, 0.9]}
waypoints:
  - {name: start, at: [1.0, 1.0], yaw: 0.5}
  - {name: at_desk, at: [3.0, 1.2], views: desk}
",
        )
        .unwrap()
    }

    #[test]
    fn a_door_closes_and_opens_again_and_an_unknown_door_is_named() {
        let layout = two_rooms();
        let open = layout.draw().unwrap();
        let mut grid = open.clone();
        let name = layout.doors[0].name.clone();
        let [x0, y0, x1, y1] = layout.doors[0].rect;
        let (cx, cy) = grid
            .world_to_cell((x0 + x1) / 2.0, (y0 + y1) / 2.0)
            .unwrap();
        layout.draw_door(&mut grid, &name, false).unwrap();
        assert_eq!(grid.get(cx, cy), Some(OCCUPIED));
        layout.draw_door(&mut grid, &name, true).unwrap();
        assert_eq!(grid, open);
        let err = layout.draw_door(&mut grid, "trapdoor", false).unwrap_err();
        assert!(err.contains("trapdoor") && err.contains(&name), "{err}");
        assert_eq!(grid, open);
    }

    #[test]
    fn draws_rooms_shared_walls_doors_and_furniture() {
        let layout = two_rooms();
        let g = layout.draw().unwrap();
        assert_eq!((g.width, g.height), (40, 20));
        let at = |x: f64, y: f64| {
            let (cx, cy) = g.world_to_cell(x, y).unwrap();
            g.get(cx, cy).unwrap()
        };
        assert_eq!(at(0.2, 0.2), UNKNOWN, "outside every room");
        assert_eq!(at(1.0, 1.0), FREE, "inside room a");
        assert_eq!(at(2.05, 0.65), OCCUPIED, "the shared wall");
        assert_eq!(at(2.05, 1.0), FREE, "the door in the shared wall");
        assert_eq!(at(0.45, 1.0), OCCUPIED, "room a's west wall");
        assert_eq!(at(3.0, 0.8), OCCUPIED, "the desk");
        assert_eq!(layout.room_at(3.0, 0.8).unwrap().name, "b");
        assert_eq!(layout.furniture_named("desk").unwrap().centre(), (3.0, 0.8));
        assert_eq!(layout.waypoint_named("start").unwrap().pose().yaw, 0.5);
    }

    #[test]
    fn rejects_waypoint_on_a_wall_naming_it() {
        let mut layout = two_rooms();
        layout.waypoints[0].at = [2.0, 0.6];
        let err = layout.validate().unwrap_err();
        assert!(
            err.contains("waypoint \"start\"") && err.contains("not on a free cell"),
            "{err}"
        );
    }

    #[test]
    fn rejects_duplicate_names_bad_rects_and_dangling_views() {
        let mut layout = two_rooms();
        layout.doors[0].name = "a".into();
        assert!(layout
            .validate()
            .unwrap_err()
            .contains("\"a\" is used twice"));

        let mut layout = two_rooms();
        layout.furniture[0].rect = [3.2, 0.7, 2.8, 0.9];
        assert!(layout
            .validate()
            .unwrap_err()
            .contains("furniture \"desk\""));

        let mut layout = two_rooms();
        layout.rooms[1].rect[2] = 9.0;
        assert!(layout
            .validate()
            .unwrap_err()
            .contains("outside the bounds"));

        let mut layout = two_rooms();
        layout.waypoints[1].views = Some("sofa".into());
        assert!(layout.validate().unwrap_err().contains("\"sofa\""));
    }

    #[test]
    fn load_layout_reports_file_and_line() {
        let dir = std::env::temp_dir().join(format!("gridmap-layout-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.yaml");
        std::fs::write(
            &path,
            "resolution: 0.1\nbounds: [0, 0, 4, 2]\nwall_thickness: x\n",
        )
        .unwrap();
        let err = load_layout(&path).unwrap_err().to_string();
        assert!(err.contains("bad.yaml") && err.contains("line 3"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
