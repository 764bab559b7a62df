//! `map_server`: serves a map_server map (YAML + PGM) to ROS, like ROS 1's `map_server` (which Debian lacks).
//!
//! Usage: `map_server MAP.yaml [_frame_id:=map] [_layout:=LAYOUT.yaml]`. Loads the map with `gridmap::load_map`
//! before touching ROS, so a bad file is reported (naming the file and the problem) and the program exits with
//! status 1 even without a master. Then publishes, latched, `nav_msgs/OccupancyGrid` on `map` and
//! `nav_msgs/MapMetaData` on `map_metadata`, answers `nav_msgs/GetMap` on `static_map`, and spins.
//!
//! With `~layout` (the layout the map was drawn from), it also serves `set_door` (objsearch_msgs/SetDoor):
//! the door's opening is drawn occupied (closed) or free (open) and the new map is published on `map`, so
//! every node that takes the map (base_sim's planner, the detectors' line of sight, vs_planner) sees the
//! door as it is: paper B's doors that close mid-run.

use rosrust_msg::{nav_msgs, objsearch_msgs, std_msgs};
use std::process::ExitCode;
use std::sync::{Arc, Mutex};

fn main() -> ExitCode {
    node_support::run("map_server", run)
}

fn run() -> Result<(), String> {
    let yaml = node_support::one_file_argument(
        "map_server MAP.yaml [_frame_id:=map] [_layout:=LAYOUT.yaml]",
    )?;
    let (grid, _meta) = gridmap::load_map(&yaml).map_err(|e| e.to_string())?;

    node_support::init("map_server")?;
    let frame_id = node_support::string("~frame_id", "map");

    let layout_path = node_support::string("~layout", "");
    let layout = if layout_path.is_empty() {
        None
    } else {
        Some(
            gridmap::layout::load_layout(std::path::Path::new(&layout_path))
                .map_err(|e| e.to_string())?,
        )
    };

    let ros_err = |what: &str, e: rosrust::error::Error| format!("cannot {what}: {e}");
    let mut map_pub = rosrust::publish::<nav_msgs::OccupancyGrid>("map", 1)
        .map_err(|e| ros_err("advertise map", e))?;
    map_pub.set_latching(true);
    let mut meta_pub = rosrust::publish::<nav_msgs::MapMetaData>("map_metadata", 1)
        .map_err(|e| ros_err("advertise map_metadata", e))?;
    meta_pub.set_latching(true);
    let map = map_message(&grid, &frame_id);
    map_pub
        .send(map.clone())
        .map_err(|e| ros_err("publish map", e))?;
    meta_pub
        .send(map.info.clone())
        .map_err(|e| ros_err("publish map_metadata", e))?;
    let current = Arc::new(Mutex::new((grid.clone(), map)));

    let _service = {
        let current = current.clone();
        rosrust::service::<nav_msgs::GetMap, _>("static_map", move |_req| {
            let map = current.lock().expect("map lock").1.clone();
            Ok(nav_msgs::GetMapRes { map })
        })
        .map_err(|e| ros_err("advertise static_map", e))?
    };
    let _doors = match layout {
        None => None,
        Some(layout) => {
            let current = current.clone();
            let service = rosrust::service::<objsearch_msgs::SetDoor, _>("set_door", move |req| {
                let mut cur = current.lock().expect("map lock");
                let mut grid = cur.0.clone();
                let drawn = layout.draw_door(&mut grid, &req.door, req.open);
                let sent = drawn.and_then(|()| {
                    let map = map_message(&grid, &frame_id);
                    map_pub
                        .send(map.clone())
                        .map_err(|e| format!("cannot publish the map: {e}"))?;
                    *cur = (grid, map);
                    Ok(())
                });
                let state = if req.open { "open" } else { "closed" };
                match &sent {
                    Ok(()) => {
                        rosrust::ros_info!("map_server: door {} {state}", req.door);
                    }
                    Err(why) => {
                        rosrust::ros_warn!("map_server: set_door refused: {why}");
                    }
                }
                Ok(objsearch_msgs::SetDoorRes {
                    success: sent.is_ok(),
                    message: sent.err().unwrap_or_default(),
                })
            })
            .map_err(|e| ros_err("advertise set_door", e))?;
            Some(service)
        }
    };

    rosrust::ros_info!(
        "map_server: {} ({} x {} cells at {} m/cell)",
        yaml.display(),
        grid.width,
        grid.height,
        grid.resolution
    );
    rosrust::spin();
    Ok(())
}

/// The `nav_msgs/OccupancyGrid` of `grid` in `frame_id`, stamped now.
fn map_message(grid: &gridmap::OccupancyGrid, frame_id: &str) -> nav_msgs::OccupancyGrid {
    let info = map_metadata(grid, rosrust::now());
    nav_msgs::OccupancyGrid {
        header: std_msgs::Header {
            seq: 0,
            stamp: info.map_load_time,
            frame_id: frame_id.to_string(),
        },
        info,
        data: grid.data.clone(),
    }
}

/// The `nav_msgs/MapMetaData` of `grid`, loaded at `load_time`; the origin's yaw becomes a rotation about z.
fn map_metadata(grid: &gridmap::OccupancyGrid, load_time: rosrust::Time) -> nav_msgs::MapMetaData {
    nav_msgs::MapMetaData {
        map_load_time: load_time,
        resolution: grid.resolution as f32,
        width: grid.width as u32,
        height: grid.height as u32,
        origin: node_support::pose_msg(grid.origin),
    }
}
