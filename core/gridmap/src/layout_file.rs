//! A layout file drawn and saved as a map_server map (`objsearch map draw`).

use crate::layout::{load_layout, Layout};
use crate::{save_map, Error, OccupancyGrid};
use std::path::Path;

/// Reads the layout file `layout`, draws it ([`Layout::draw`]) and saves the map as `yaml`, the PGM beside it
/// with the same stem; returns the layout and the map. An invalid layout is an error naming its file.
pub fn draw_and_save(layout: &Path, yaml: &Path) -> Result<(Layout, OccupancyGrid), Error> {
    let plan = load_layout(layout)?;
    let grid = plan.draw().map_err(|message| Error::Yaml {
        path: layout.into(),
        message,
    })?;
    save_map(&grid, yaml)?;
    Ok((plan, grid))
}
