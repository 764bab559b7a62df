//! World files (`maps/*.world.yaml`): the third dimension of a floor layout (`gridmap::layout`). The layout
//! gives the walls (each room's outline, cut by the doors), the doors, the furniture and the obstacles in the
//! plane; the world file gives their heights and colours, and the objects: boxes and cylinders with sizes,
//! colours and textures, each standing on a named piece of furniture. A [`World`] keeps which doors are
//! open and where the objects stand, both changeable during a run, and builds the [`Scene`] to render.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use gridmap::layout::{Layout, Rect};
use gridmap::{OccupancyGrid, OCCUPIED};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::scene::{Scene, Shape, Solid};
use crate::texture::Texture;
use crate::RgbdError;

/// A world file as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldFile {
    /// The layout file, relative to the world file.
    pub layout: PathBuf,
    /// Height and colour of every wall.
    pub walls: Style,
    /// A closed door's panel; above `height` an opening keeps a lintel up to the wall's height.
    pub doors: Style,
    /// Colour of the floor (z = 0 over the layout's bounds).
    pub floor_colour: [u8; 3],
    /// Height and colour of each piece of the layout's furniture, by name; every piece needs one.
    pub furniture: Vec<FurnitureStyle>,
    /// Height and colour of each of the layout's obstacles, in the layout's order; every one needs one.
    #[serde(default)]
    pub obstacles: Vec<Style>,
    /// The movable objects.
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
}

/// A height and a colour.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Style {
    /// Height above the floor (m).
    pub height: f64,
    /// RGB colour.
    pub colour: [u8; 3],
}

/// The height and colour of one piece of furniture.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FurnitureStyle {
    /// The layout's name for it, e.g. `table_1`.
    pub name: String,
    /// Height of its top (m).
    pub height: f64,
    /// RGB colour.
    pub colour: [u8; 3],
}

/// An object's shape and size, e.g. `{type: box, size: [0.07, 0.19, 0.27]}` or
/// `{type: cylinder, radius: 0.033, height: 0.122}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObjectShape {
    /// A box of size `[x, y, z]` (m); its front (+x) face carries the texture.
    Box {
        /// Size along the object's x (front normal), y and z (up).
        size: [f64; 3],
    },
    /// An upright cylinder; its side carries the texture.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Height (m).
        height: f64,
    },
}

impl ObjectShape {
    fn height(&self) -> f64 {
        match *self {
            ObjectShape::Box { size } => size[2],
            ObjectShape::Cylinder { height, .. } => height,
        }
    }
}

/// A movable object and where it stands at the start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// Its name, e.g. `cereal` (the knowledge base's instance name).
    pub name: String,
    /// Shape and size.
    pub shape: ObjectShape,
    /// Colour of the surfaces without texture.
    pub colour: [u8; 3],
    /// The printed surface, if any.
    #[serde(default)]
    pub texture: Option<Texture>,
    /// Where it stands.
    #[serde(flatten)]
    pub placement: Placement,
}

/// Where an object stands: on a piece of furniture, its centre offset from the furniture's centre.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Placement {
    /// The furniture's name (the key is not `on`, which YAML 1.1 readers such as PyYAML and rosparam take
    /// for the boolean true).
    pub furniture: String,
    /// Offset of the object's centre from the furniture's centre in the map's x and y (m).
    #[serde(default)]
    pub offset: [f64; 2],
    /// Heading of the object's front (rad, counter-clockwise from the map's +x).
    #[serde(default)]
    pub yaw: f64,
}

/// A loaded world: the layout, the world file, and the state a run may change.
#[derive(Clone, Debug)]
pub struct World {
    layout: Layout,
    file: WorldFile,
    door_open: Vec<bool>,
}

impl World {
    /// Reads a world file and the layout it names; errors name the file and the offending entry.
    pub fn load(path: &Path) -> Result<World, RgbdError> {
        let text = std::fs::read_to_string(path).map_err(|e| RgbdError::Io {
            path: path.into(),
            message: e.to_string(),
        })?;
        let file: WorldFile = serde_yaml::from_str(&text).map_err(|e| RgbdError::File {
            path: path.into(),
            message: e.to_string(),
        })?;
        let layout_path = path.parent().unwrap_or(Path::new(".")).join(&file.layout);
        let layout = gridmap::layout::load_layout(&layout_path).map_err(|e| RgbdError::File {
            path: layout_path.clone(),
            message: e.to_string(),
        })?;
        World::new(layout, file).map_err(|e| RgbdError::File {
            path: path.into(),
            message: e.to_string(),
        })
    }

    /// A world from a layout and a world file; every door starts open.
    pub fn new(layout: Layout, file: WorldFile) -> Result<World, RgbdError> {
        let world = World {
            door_open: vec![true; layout.doors.len()],
            layout,
            file,
        };
        world.validate()?;
        Ok(world)
    }

    fn validate(&self) -> Result<(), RgbdError> {
        let bad = |m: String| Err(RgbdError::Invalid(m));
        let positive = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                bad(format!("{what} must be a positive number, got {v}"))
            }
        };
        positive("walls: height", self.file.walls.height)?;
        positive("doors: height", self.file.doors.height)?;
        for f in &self.layout.furniture {
            if !self.file.furniture.iter().any(|s| s.name == f.name) {
                return bad(format!(
                    "furniture {:?} of the layout has no height and colour in the world file",
                    f.name
                ));
            }
        }
        for s in &self.file.furniture {
            if self.layout.furniture_named(&s.name).is_none() {
                return bad(format!("furniture {:?} is not in the layout", s.name));
            }
            positive(&format!("furniture {:?}: height", s.name), s.height)?;
        }
        if self.file.obstacles.len() != self.layout.obstacles.len() {
            return bad(format!(
                "the layout has {} obstacles, the world file styles {}",
                self.layout.obstacles.len(),
                self.file.obstacles.len()
            ));
        }
        for (i, s) in self.file.obstacles.iter().enumerate() {
            positive(&format!("obstacle {}: height", i + 1), s.height)?;
        }
        for (i, o) in self.file.objects.iter().enumerate() {
            if o.name.is_empty() {
                return bad(format!("object {} has an empty name", i + 1));
            }
            if self.file.objects[..i].iter().any(|p| p.name == o.name) {
                return bad(format!("the object name {:?} is used twice", o.name));
            }
            let sizes: Vec<f64> = match o.shape {
                ObjectShape::Box { size } => size.to_vec(),
                ObjectShape::Cylinder { radius, height } => vec![radius, height],
            };
            if sizes.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
                return bad(format!(
                    "object {:?}: every size must be a positive number, got {:?}",
                    o.name, o.shape
                ));
            }
            self.check_placement(&o.name, &o.placement)?;
        }
        Ok(())
    }

    /// The layout the world extrudes.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The objects, each at its current placement.
    pub fn objects(&self) -> &[ObjectSpec] {
        &self.file.objects
    }

    /// Whether the named door is open.
    pub fn door_is_open(&self, door: &str) -> Result<bool, RgbdError> {
        Ok(self.door_open[self.door_index(door)?])
    }

    /// Opens or closes a door.
    pub fn set_door(&mut self, door: &str, open: bool) -> Result<(), RgbdError> {
        let i = self.door_index(door)?;
        self.door_open[i] = open;
        Ok(())
    }

    /// Takes the doors' state from an occupancy grid (e.g. a map in which someone closed a door): a door is
    /// closed when most cells of its opening are occupied. Returns the doors whose state changed.
    pub fn doors_from_grid(&mut self, grid: &OccupancyGrid) -> Vec<(String, bool)> {
        let mut changed = Vec::new();
        for (i, door) in self.layout.doors.iter().enumerate() {
            let (mut cells, mut occupied) = (0usize, 0usize);
            for cy in 0..grid.height {
                for cx in 0..grid.width {
                    let (x, y) = grid.cell_to_world(cx, cy);
                    if inside(&door.rect, x, y) {
                        cells += 1;
                        occupied += usize::from(grid.get(cx, cy) == Some(OCCUPIED));
                    }
                }
            }
            if cells == 0 {
                continue;
            }
            let open = 2 * occupied <= cells;
            if open != self.door_open[i] {
                self.door_open[i] = open;
                changed.push((door.name.clone(), open));
            }
        }
        changed
    }

    /// Moves an object onto a piece of furniture; nothing changes when the object or the furniture is unknown or
    /// the object's centre would not be over the furniture's top.
    pub fn place(&mut self, object: &str, placement: Placement) -> Result<(), RgbdError> {
        let i = self
            .file
            .objects
            .iter()
            .position(|o| o.name == object)
            .ok_or_else(|| RgbdError::Unknown {
                what: "object",
                name: object.into(),
                known: self.file.objects.iter().map(|o| o.name.clone()).collect(),
            })?;
        self.check_placement(object, &placement)?;
        self.file.objects[i].placement = placement;
        Ok(())
    }

    fn check_placement(&self, object: &str, p: &Placement) -> Result<(), RgbdError> {
        let f = self
            .layout
            .furniture_named(&p.furniture)
            .ok_or_else(|| RgbdError::Unknown {
                what: "furniture",
                name: p.furniture.clone(),
                known: self
                    .layout
                    .furniture
                    .iter()
                    .map(|f| f.name.clone())
                    .collect(),
            })?;
        let (cx, cy) = f.centre();
        let (x, y) = (cx + p.offset[0], cy + p.offset[1]);
        if !(p.offset.iter().all(|v| v.is_finite()) && p.yaw.is_finite() && inside(&f.rect, x, y)) {
            return Err(RgbdError::Invalid(format!(
                "object {object:?}: offset {:?} (yaw {}) puts its centre off the top of {:?} {:?}",
                p.offset, p.yaw, p.furniture, f.rect
            )));
        }
        Ok(())
    }

    fn door_index(&self, door: &str) -> Result<usize, RgbdError> {
        self.layout
            .doors
            .iter()
            .position(|d| d.name == door)
            .ok_or_else(|| RgbdError::Unknown {
                what: "door",
                name: door.into(),
                known: self.layout.doors.iter().map(|d| d.name.clone()).collect(),
            })
    }

    /// The world's solids in its current state: floor, walls (cut at the doors, with a lintel over each
    /// opening), closed doors, furniture, obstacles and objects.
    pub fn scene(&self) -> Scene {
        let mut solids = Vec::new();
        let b = self.layout.bounds;
        solids.push(slab("floor", &b, -0.02, 0.0, self.file.floor_colour));
        let walls = &self.file.walls;
        let doors = &self.layout.doors;
        let half = self.layout.wall_thickness / 2.0;
        for room in &self.layout.rooms {
            let [x0, y0, x1, y1] = room.rect;
            let sides = [
                [x0 - half, y0 - half, x1 + half, y0 + half],
                [x0 - half, y1 - half, x1 + half, y1 + half],
                [x0 - half, y0 - half, x0 + half, y1 + half],
                [x1 - half, y0 - half, x1 + half, y1 + half],
            ];
            for side in sides {
                for piece in cut(side, doors.iter().map(|d| &d.rect)) {
                    solids.push(slab("wall", &piece, 0.0, walls.height, walls.colour));
                }
            }
        }
        for (door, open) in doors.iter().zip(&self.door_open) {
            let top = self.file.doors.height.min(walls.height);
            if top < walls.height {
                solids.push(slab("wall", &door.rect, top, walls.height, walls.colour));
            }
            if !open {
                solids.push(slab(
                    &door.name,
                    &door.rect,
                    0.0,
                    top,
                    self.file.doors.colour,
                ));
            }
        }
        for s in &self.file.furniture {
            let f = self.layout.furniture_named(&s.name).expect("validated");
            solids.push(slab(&s.name, &f.rect, 0.0, s.height, s.colour));
        }
        for (i, (rect, s)) in self
            .layout
            .obstacles
            .iter()
            .zip(&self.file.obstacles)
            .enumerate()
        {
            let name = format!("obstacle_{}", i + 1);
            solids.push(slab(&name, rect, 0.0, s.height, s.colour));
        }
        for o in &self.file.objects {
            solids.push(self.object_solid(o));
        }
        Scene { solids }
    }

    fn object_solid(&self, o: &ObjectSpec) -> Solid {
        let p = &o.placement;
        let f = self
            .layout
            .furniture_named(&p.furniture)
            .expect("validated");
        let top = self.furniture_height(&p.furniture);
        let (cx, cy) = f.centre();
        let centre = Translation3::new(
            cx + p.offset[0],
            cy + p.offset[1],
            top + o.shape.height() / 2.0,
        );
        let shape = match o.shape {
            ObjectShape::Box { size } => Shape::Cuboid {
                half: Vector3::new(size[0], size[1], size[2]) / 2.0,
            },
            ObjectShape::Cylinder { radius, height } => Shape::Cylinder {
                radius,
                half_height: height / 2.0,
            },
        };
        Solid {
            name: o.name.clone(),
            shape,
            pose: Isometry3::from_parts(
                centre,
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), p.yaw),
            ),
            colour: o.colour,
            texture: o.texture.map(|t| Arc::new(t.image())),
        }
    }

    /// The height of a piece of furniture's top (m).
    fn furniture_height(&self, name: &str) -> f64 {
        self.file
            .furniture
            .iter()
            .find(|s| s.name == name)
            .map_or(0.0, |s| s.height)
    }
}

/// A box over a rectangle from height `z0` to `z1`.
fn slab(name: &str, r: &Rect, z0: f64, z1: f64, colour: [u8; 3]) -> Solid {
    Solid {
        name: name.to_string(),
        shape: Shape::Cuboid {
            half: Vector3::new((r[2] - r[0]) / 2.0, (r[3] - r[1]) / 2.0, (z1 - z0) / 2.0),
        },
        pose: Isometry3::translation((r[0] + r[2]) / 2.0, (r[1] + r[3]) / 2.0, (z0 + z1) / 2.0),
        colour,
        texture: None,
    }
}

fn inside(r: &Rect, x: f64, y: f64) -> bool {
    x >= r[0] && x <= r[2] && y >= r[1] && y <= r[3]
}

/// A wall rectangle with the openings removed along its long axis (an opening that overlaps the wall cuts
/// it across its whole thickness).
fn cut<'r>(wall: Rect, openings: impl Iterator<Item = &'r Rect>) -> Vec<Rect> {
    let along_x = wall[2] - wall[0] >= wall[3] - wall[1];
    let (lo, hi) = if along_x { (0, 2) } else { (1, 3) };
    let (across_lo, across_hi) = if along_x { (1, 3) } else { (0, 2) };
    let mut pieces = vec![wall];
    for o in openings {
        let overlaps_across = o[across_lo] < wall[across_hi] && o[across_hi] > wall[across_lo];
        if !overlaps_across {
            continue;
        }
        pieces = pieces
            .into_iter()
            .flat_map(|p| {
                if o[hi] <= p[lo] || o[lo] >= p[hi] {
                    return vec![p];
                }
                let mut out = Vec::new();
                if o[lo] > p[lo] {
                    let mut a = p;
                    a[hi] = o[lo];
                    out.push(a);
                }
                if o[hi] < p[hi] {
                    let mut b = p;
                    b[lo] = o[hi];
                    out.push(b);
                }
                out
            })
            .collect();
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_door_cuts_its_wall_into_two_pieces() {
        let wall = [0.0, -0.05, 6.0, 0.05];
        let door = [0.6, -0.1, 1.5, 0.1];
        assert_eq!(
            cut(wall, [door].iter()),
            vec![[0.0, -0.05, 0.6, 0.05], [1.5, -0.05, 6.0, 0.05]]
        );
        let elsewhere = [3.0, 2.0, 4.0, 2.2];
        assert_eq!(cut(wall, [elsewhere].iter()), vec![wall]);
    }
}
