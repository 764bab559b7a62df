//! `objsearch map …`: tools for map_server maps.

use clap::Subcommand;
use std::path::PathBuf;

/// Map tools.
#[derive(Subcommand)]
pub enum MapCommand {
    /// Print a map's size, resolution, origin and cell counts (the checks map_server would do).
    Info {
        /// The map's YAML file.
        yaml: PathBuf,
    },
    /// Draw a map from a declarative layout (rooms, doors, furniture, waypoints) and save it as YAML + PGM.
    Draw {
        /// The layout file, e.g. maps/kitchen.layout.yaml.
        layout: PathBuf,
        /// The map's YAML file to write; the PGM goes beside it with the same stem.
        #[arg(short, long)]
        out: PathBuf,
    },
}

/// Runs a map subcommand.
pub fn run(cmd: MapCommand) -> Result<(), String> {
    match cmd {
        MapCommand::Info { yaml } => {
            let (grid, meta) = gridmap::load_map(&yaml).map_err(|e| e.to_string())?;
            let count = |pred: fn(i8) -> bool| grid.data.iter().filter(|&&v| pred(v)).count();
            println!("image:      {}", meta.image.display());
            println!("size:       {} x {} cells", grid.width, grid.height);
            println!("resolution: {} m", grid.resolution);
            println!(
                "origin:     [{}, {}, {}]",
                grid.origin.x, grid.origin.y, grid.origin.yaw
            );
            println!("mode:       {:?}", meta.mode);
            println!(
                "cells:      {} free, {} occupied, {} unknown",
                count(|v| v == gridmap::FREE),
                count(|v| v >= 65),
                count(|v| v < 0)
            );
            Ok(())
        }
        MapCommand::Draw { layout, out } => {
            let (plan, grid) =
                gridmap::layout_file::draw_and_save(&layout, &out).map_err(|e| e.to_string())?;
            println!(
                "{}: {} x {} cells, {} rooms, {} doors, {} furniture, {} waypoints",
                out.display(),
                grid.width,
                grid.height,
                plan.rooms.len(),
                plan.doors.len(),
                plan.furniture.len(),
                plan.waypoints.len()
            );
            Ok(())
        }
    }
}
