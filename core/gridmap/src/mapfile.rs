//! The map_server map format: a YAML file of metadata naming a greyscale image.
//!
//! Semantics follow ROS 1 `map_server` (noetic `image_loader.cpp`): a pixel's occupancy is
//! `p = (255 − v) / 255` (or `v / 255` with `negate: 1`); `p > occupied_thresh` → 100,
//! `p < free_thresh` → 0, otherwise −1 in `trinary` mode or `1 + 98·(p − free)/(occ − free)` in `scale`
//! mode; `raw` mode copies the pixel value. Image row 0 is the top of the map.

use crate::{pgm, Error, Gray, OccupancyGrid, Pose2, FREE, OCCUPIED, UNKNOWN};
use std::path::{Path, PathBuf};

/// How pixel values become cell values (map_server's `mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Occupied, free or unknown only (the default).
    Trinary,
    /// Values between the thresholds are scaled to 1–99.
    Scale,
    /// Pixel values are copied as they are.
    Raw,
}

/// The metadata of a map_server YAML file.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapMetadata {
    /// Image file, relative to the YAML file's folder unless absolute.
    pub image: PathBuf,
    /// Cell side (m).
    pub resolution: f64,
    /// World pose of the lower-left pixel: `[x, y, yaw]`.
    pub origin: [f64; 3],
    /// 1 when white means occupied.
    #[serde(default)]
    pub negate: u8,
    /// Occupancy probability above which a cell is occupied.
    pub occupied_thresh: f64,
    /// Occupancy probability below which a cell is free.
    pub free_thresh: f64,
    /// How pixel values become cell values.
    #[serde(default = "default_mode")]
    pub mode: Mode,
}

fn default_mode() -> Mode {
    Mode::Trinary
}

impl MapMetadata {
    /// Checks the ranges map_server checks, naming the offending field.
    fn validate(&self) -> Result<(), String> {
        if !(self.resolution.is_finite() && self.resolution > 0.0) {
            return Err(format!(
                "resolution must be a positive number, got {}",
                self.resolution
            ));
        }
        if self.origin.iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "origin must be three finite numbers, got {:?}",
                self.origin
            ));
        }
        if self.negate > 1 {
            return Err(format!("negate must be 0 or 1, got {}", self.negate));
        }
        for (name, v) in [
            ("occupied_thresh", self.occupied_thresh),
            ("free_thresh", self.free_thresh),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(format!("{name} must be in [0, 1], got {v}"));
            }
        }
        if self.free_thresh >= self.occupied_thresh {
            return Err(format!(
                "free_thresh ({}) must be below occupied_thresh ({})",
                self.free_thresh, self.occupied_thresh
            ));
        }
        Ok(())
    }
}

/// Loads a map_server map: the YAML file at `yaml_path` and the image it names.
pub fn load_map(yaml_path: &Path) -> Result<(OccupancyGrid, MapMetadata), Error> {
    let text = std::fs::read_to_string(yaml_path).map_err(|source| Error::Io {
        path: yaml_path.into(),
        source,
    })?;
    let yaml_error = |message: String| Error::Yaml {
        path: yaml_path.into(),
        message,
    };
    let meta: MapMetadata = serde_yaml::from_str(&text).map_err(|e| yaml_error(e.to_string()))?;
    meta.validate().map_err(yaml_error)?;
    let image_path = yaml_path
        .parent()
        .unwrap_or(Path::new("."))
        .join(&meta.image);
    let image = pgm::read_pgm(&image_path)?;
    crate::bounds::check_grid_geometry(image.width, image.height, meta.resolution)
        .map_err(yaml_error)?;
    Ok((grid_from_image(&image, &meta), meta))
}

/// Writes `grid` as `<stem>.yaml` + `<stem>.pgm` in trinary mode, the way `map_saver` does
/// (free 254, occupied 0, unknown 205; thresholds 0.65 / 0.196). Each file is written to a
/// temporary name and renamed, so a crash never leaves half a map.
pub fn save_map(grid: &OccupancyGrid, yaml_path: &Path) -> Result<(), Error> {
    let image_path = yaml_path.with_extension("pgm");
    let mut pixels = Vec::with_capacity(grid.data.len());
    for row in (0..grid.height).rev() {
        pixels.extend(
            grid.data[row * grid.width..(row + 1) * grid.width]
                .iter()
                .map(|&v| match v {
                    v if v < 0 => 205,
                    v if v > 65 => 0,
                    v if v <= 25 => 254,
                    _ => 205,
                }),
        );
    }
    let image = Gray {
        width: grid.width,
        height: grid.height,
        maxval: 255,
        pixels,
    };
    pgm::write_pgm(&image_path, &image)?;
    let meta = MapMetadata {
        image: PathBuf::from(image_path.file_name().expect("a file name")),
        resolution: grid.resolution,
        origin: [grid.origin.x, grid.origin.y, grid.origin.yaw],
        negate: 0,
        occupied_thresh: 0.65,
        free_thresh: 0.196,
        mode: Mode::Trinary,
    };
    let text = serde_yaml::to_string(&meta).map_err(|e| Error::Yaml {
        path: yaml_path.into(),
        message: e.to_string(),
    })?;
    atomicfile::write_atomically(yaml_path, text.as_bytes()).map_err(|source| Error::Io {
        path: yaml_path.into(),
        source,
    })
}

/// Converts image pixels to cell values per `meta`, flipping rows so that row 0 is the bottom.
fn grid_from_image(image: &Gray, meta: &MapMetadata) -> OccupancyGrid {
    let scale = 255.0 / image.maxval as f64;
    let mut data = Vec::with_capacity(image.pixels.len());
    for row in (0..image.height).rev() {
        for &px in &image.pixels[row * image.width..(row + 1) * image.width] {
            data.push(cell_value(px as f64 * scale, meta));
        }
    }
    OccupancyGrid {
        width: image.width,
        height: image.height,
        resolution: meta.resolution,
        origin: Pose2 {
            x: meta.origin[0],
            y: meta.origin[1],
            yaw: meta.origin[2],
        },
        data,
    }
}

/// One pixel (on a 0–255 scale) to a cell value, as map_server computes it.
fn cell_value(v: f64, meta: &MapMetadata) -> i8 {
    if meta.mode == Mode::Raw {
        return v.round().clamp(-128.0, 127.0) as i8;
    }
    let v = if meta.negate == 1 { 255.0 - v } else { v };
    let p = (255.0 - v) / 255.0;
    if p > meta.occupied_thresh {
        OCCUPIED
    } else if p < meta.free_thresh {
        FREE
    } else if meta.mode == Mode::Trinary {
        UNKNOWN
    } else {
        let ratio = (p - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
        (1.0 + 98.0 * ratio) as i8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("gridmap-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn meta(mode: Mode, negate: u8) -> MapMetadata {
        MapMetadata {
            image: "x.pgm".into(),
            resolution: 0.05,
            origin: [0.0; 3],
            negate,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode,
        }
    }

    #[test]
    fn pixels_map_to_cells_like_map_server() {
        let m = meta(Mode::Trinary, 0);
        assert_eq!(cell_value(0.0, &m), OCCUPIED);
        assert_eq!(cell_value(254.0, &m), FREE);
        assert_eq!(cell_value(205.0, &m), UNKNOWN);
        let n = meta(Mode::Trinary, 1);
        assert_eq!(cell_value(0.0, &n), FREE);
        assert_eq!(cell_value(255.0, &n), OCCUPIED);
        let s = meta(Mode::Scale, 0);
        // p = 0.5 → 1 + 98 · (0.5 − 0.196) / (0.65 − 0.196) = 66.6 → 66
        assert_eq!(cell_value(127.5, &s), 66);
        assert_eq!(cell_value(42.0, &meta(Mode::Raw, 0)), 42);
    }

    #[test]
    fn save_then_load_round_trips_and_flips_rows() {
        let dir = temp_dir("roundtrip");
        let mut g = OccupancyGrid::filled(4, 3, 0.1, FREE);
        g.origin = Pose2 {
            x: -2.0,
            y: 1.5,
            yaw: 0.0,
        };
        g.set(0, 0, OCCUPIED);
        g.set(3, 2, UNKNOWN);
        let yaml = dir.join("m.yaml");
        save_map(&g, &yaml).unwrap();
        // Bottom-left cell (0, 0) is the first pixel of the image's last row.
        let img = pgm::read_pgm(&dir.join("m.pgm")).unwrap();
        assert_eq!(img.pixels[2 * 4], 0);
        assert_eq!(img.pixels[3], 205);
        let (back, m) = load_map(&yaml).unwrap();
        assert_eq!(back, g);
        assert_eq!(m.mode, Mode::Trinary);
    }

    #[test]
    fn bad_metadata_names_file_and_field() {
        let dir = temp_dir("bad");
        let cases = [
            ("resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "image"),
            ("image: m.pgm\nresolution: -1\norigin: [0,0,0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "resolution"),
            ("image: m.pgm\nresolution: 1\norigin: [0,0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "origin"),
            ("image: m.pgm\nresolution: 1\norigin: [0,0,0]\noccupied_thresh: 0.1\nfree_thresh: 0.2\n", "free_thresh"),
            ("image: m.pgm\nresolution: 1\norigin: [0,0,0]\noccupied_thresh: 0.6\nfree_thresh: 0.2\nmode: fancy\n", "mode"),
            ("image: [unclosed\n", "image"),
        ];
        for (i, (text, needle)) in cases.iter().enumerate() {
            let yaml = dir.join(format!("bad{i}.yaml"));
            std::fs::write(&yaml, text).unwrap();
            let e = load_map(&yaml).unwrap_err().to_string();
            assert!(e.starts_with(&yaml.display().to_string()), "{e}");
            assert!(e.contains(needle), "case {i}: {e}");
        }
    }

    #[test]
    fn missing_image_names_the_image() {
        let dir = temp_dir("noimg");
        let yaml = dir.join("m.yaml");
        std::fs::write(
            &yaml,
            "image: gone.pgm\nresolution: 1\norigin: [0,0,0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
        )
        .unwrap();
        let e = load_map(&yaml).unwrap_err().to_string();
        assert!(e.contains("gone.pgm"), "{e}");
    }
}
