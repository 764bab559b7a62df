//! `map_server`: serves a map_server map (YAML + PGM) to ROS, like ROS 1's `map_server` (which Debian lacks).
//!
//! Usage: `map_server MAP.yaml [_frame_id:=map]`. Loads the map with `gridmap::load_map` before touching ROS,
//! so a bad file is reported (naming the file and the problem) and the program exits with status 1 even
//! without a master. Then publishes, latched, `nav_msgs/OccupancyGrid` on `map` and `nav_msgs/MapMetaData`
//! on `map_metadata`, answers `nav_msgs/GetMap` on `static_map`, and spins.

use rosrust_msg::{nav_msgs, std_msgs};
use std::process::ExitCode;

fn main() -> ExitCode {
    node_support::run("map_server", run)
}

fn run() -> Result<(), String> {
    let yaml = node_support::one_file_argument("map_server MAP.yaml [_frame_id:=map]")?;
    let (grid, _meta) = gridmap::load_map(&yaml).map_err(|e| e.to_string())?;

    node_support::init("map_server")?;
    let frame_id = node_support::string("~frame_id", "map");

    let info = map_metadata(&grid, rosrust::now());
    let map = nav_msgs::OccupancyGrid {
        header: std_msgs::Header {
            seq: 0,
            stamp: info.map_load_time,
            frame_id,
        },
        info: info.clone(),
        data: grid.data.clone(),
    };

    let ros_err = |what: &str, e: rosrust::error::Error| format!("cannot {what}: {e}");
    let mut map_pub = rosrust::publish::<nav_msgs::OccupancyGrid>("map", 1)
        .map_err(|e| ros_err("advertise map", e))?;
    map_pub.set_latching(true);
    let mut meta_pub = rosrust::publish::<nav_msgs::MapMetaData>("map_metadata", 1)
        .map_err(|e| ros_err("advertise map_metadata", e))?;
    meta_pub.set_latching(true);
    map_pub
        .send(map.clone())
        .map_err(|e| ros_err("publish map", e))?;
    meta_pub
        .send(info)
        .map_err(|e| ros_err("publish map_metadata", e))?;

    let _service = rosrust::service::<nav_msgs::GetMap, _>("static_map", move |_req| {
        Ok(nav_msgs::GetMapRes { map: map.clone() })
    })
    .map_err(|e| ros_err("advertise static_map", e))?;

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
