//! `mapper`: the domain map revised from range data through OctoMap (`octomap-sys`), like `octomap_server`.
//!
//! Subscribes `camera/depth_registered/points` (sensor_msgs/PointCloud2 with FLOAT32 x, y, z, e.g. rgbd_sim's
//! organised XYZRGB cloud) and `scan` (sensor_msgs/LaserScan), `/tf` and `/tf_static`. At `~rate` it takes
//! the newest cloud and the newest scan (older ones that arrived meanwhile are dropped: when the mapper falls
//! behind it integrates only the newest data), looks up the sensor's pose in `~frame` at the data's stamp, and
//! integrates them into the octree by octomap's own ray casting (leaves only, then one update of the inner
//! nodes and one prune for both). Data that is stale (older than `~max_age`),
//! in a frame tf does not know, without a transform at its stamp, all NaN or with mismatched fields is skipped
//! with a logged reason. After every change it publishes, latched, `revised_map` (nav_msgs/OccupancyGrid: the
//! static map with the octree's projection of the height band [`~z_min`, `~z_max`] over it; remap it to `map`
//! for the planners) and `projected_map` (the projection alone, -1 where the sensors saw nothing), and, while
//! somebody listens, `occupied_voxels` (visualization_msgs/MarkerArray). Serves `save_octomap`
//! (objsearch_msgs/SaveOctomap) and saves the tree to `~file` on shutdown.
//!
//! The static map comes from the `~static_map_service` (nav_msgs/GetMap, default `static_map`; empty: none, the
//! grid then spans `~grid_origin_x`, `~grid_origin_y`, `~grid_width`, `~grid_height` (m) at `~resolution`).
//! Parameters (config/mapper.yaml holds them all): `~frame` (map), `~resolution` (m), `~rate` (Hz),
//! `~cloud_max_range`, `~scan_max_range` (m: longer rays only clear space), `~z_min`, `~z_max` (m),
//! `~prob_hit`, `~prob_miss`, `~clamping_min`, `~clamping_max`, `~occupancy_threshold`, `~discretize`,
//! `~max_age`, `~tf_tolerance` (s), `~file` (.bt or .ot), `~resume` (load `~file` at start when it exists),
//! `~save_on_shutdown`, `~static_map_wait` (s).

mod cloud;
mod grid;
use node_support::tf;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use octomap_sys::{FileFormat, GridGeometry, HeightBand, Insertion, OcTree, Pose, SensorModel};
use rosrust_msg::{nav_msgs, objsearch_msgs, sensor_msgs, tf2_msgs, visualization_msgs};

fn main() -> ExitCode {
    node_support::run("mapper", run)
}

/// The node's parameters.
struct Params {
    frame: String,
    rate: f64,
    cloud: Insertion,
    scan: Insertion,
    band: HeightBand,
    max_age: f64,
    tf_tolerance: f64,
    file: PathBuf,
    save_on_shutdown: bool,
}

/// The newest message of a topic and how many older ones it replaced since the last take.
struct Slot<T> {
    newest: Option<T>,
    replaced: usize,
}

impl<T> Default for Slot<T> {
    fn default() -> Self {
        Slot {
            newest: None,
            replaced: 0,
        }
    }
}

type Shared<T> = Arc<Mutex<T>>;

fn flag(name: &str, default: bool) -> Result<bool, String> {
    match rosrust::param(name) {
        Some(p) if p.exists().unwrap_or(false) => p
            .get::<bool>()
            .map_err(|e| format!("parameter {name} must be true or false: {e}")),
        _ => Ok(default),
    }
}

fn read_params() -> Result<(Params, f64, SensorModel), String> {
    let n = node_support::number;
    let p = node_support::positive;
    let discretize = flag("~discretize", true)?;
    let band = HeightBand {
        z_min: n("~z_min", 0.1)?,
        z_max: n("~z_max", 2.0)?,
    };
    if !(band.z_min.is_finite() && band.z_max.is_finite() && band.z_min < band.z_max) {
        return Err(format!(
            "parameters ~z_min {} and ~z_max {} must be finite with ~z_min below ~z_max",
            band.z_min, band.z_max
        ));
    }
    let model = SensorModel {
        prob_hit: n("~prob_hit", 0.7)?,
        prob_miss: n("~prob_miss", 0.4)?,
        clamping_min: n("~clamping_min", 0.12)?,
        clamping_max: n("~clamping_max", 0.97)?,
        occupancy_threshold: n("~occupancy_threshold", 0.5)?,
    };
    let params = Params {
        frame: node_support::string("~frame", "map"),
        rate: p("~rate", 2.0)?,
        cloud: Insertion {
            max_range: Some(p("~cloud_max_range", 4.0)?),
            discretize,
            lazy: true,
        },
        scan: Insertion {
            max_range: Some(p("~scan_max_range", 8.0)?),
            discretize,
            lazy: true,
        },
        band,
        max_age: p("~max_age", 2.0)?,
        tf_tolerance: p("~tf_tolerance", 0.2)?,
        file: PathBuf::from(node_support::string("~file", "mapper.ot")),
        save_on_shutdown: flag("~save_on_shutdown", true)?,
    };
    FileFormat::of_path(&params.file).map_err(|e| format!("parameter ~file: {e}"))?;
    Ok((params, p("~resolution", 0.05)?, model))
}

/// The static map from `~static_map_service`, if one is configured and answers within `~static_map_wait`.
fn static_map() -> Result<Option<gridmap::OccupancyGrid>, String> {
    let service = node_support::string("~static_map_service", "static_map");
    if service.is_empty() {
        return Ok(None);
    }
    let wait = node_support::positive("~static_map_wait", 10.0)?;
    if rosrust::wait_for_service(&service, Some(Duration::from_secs_f64(wait))).is_err() {
        rosrust::ros_warn!(
            "mapper: no static map: service {service} did not appear within {wait} s; the grid starts unknown"
        );
        return Ok(None);
    }
    let client = rosrust::client::<nav_msgs::GetMap>(&service)
        .map_err(|e| format!("cannot call {service}: {e}"))?;
    let res = client
        .req(&nav_msgs::GetMapReq {})
        .map_err(|e| format!("{service}: {e}"))?
        .map_err(|e| format!("{service} failed: {e}"))?;
    node_support::occupancy_grid(&res.map)
        .map(Some)
        .map_err(|e| format!("the static map from {service}: {e}"))
}

/// The grid without a static map: `~grid_*` (m) at `resolution`.
fn parameter_grid(resolution: f64) -> Result<GridGeometry, String> {
    let n = node_support::number;
    let cells = |name: &str, default: f64| -> Result<u32, String> {
        let metres = node_support::positive(name, default)?;
        let count = (metres / resolution).ceil();
        if count > 20_000.0 {
            return Err(format!(
                "parameter {name}: {metres} m is more than 20000 cells"
            ));
        }
        Ok(count as u32)
    };
    Ok(GridGeometry {
        origin: [n("~grid_origin_x", -10.0)?, n("~grid_origin_y", -10.0)?],
        resolution,
        width: cells("~grid_width", 20.0)?,
        height: cells("~grid_height", 20.0)?,
    })
}

/// Writes the tree to `path` atomically: a new file in the same folder, flushed, renamed over `path`.
fn save(tree: &OcTree, path: &Path) -> Result<String, String> {
    let format = FileFormat::of_path(path).map_err(|e| e.to_string())?;
    let name = path
        .file_name()
        .ok_or_else(|| format!("{} is no file path", path.display()))?
        .to_string_lossy();
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp = dir.join(format!(".{name}.new-{}", std::process::id()));
    let written = tree
        .write(&tmp, format)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
        .and_then(|()| {
            std::fs::File::open(&tmp)
                .and_then(|f| f.sync_all())
                .and_then(|()| std::fs::rename(&tmp, path))
                .map_err(|e| format!("cannot write {}: {e}", path.display()))
        });
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written?;
    let stats = tree.stats().map_err(|e| e.to_string())?;
    Ok(format!(
        "saved {} ({} nodes, {} leaves, {} bytes in memory)",
        path.display(),
        stats.num_nodes,
        stats.num_leaf_nodes,
        stats.memory_usage
    ))
}

/// Records every transform of a tf message; bad ones are skipped with a logged reason.
fn take_tf(buffer: &Mutex<tf::TfBuffer>, msg: &tf2_msgs::TFMessage, is_static: bool) {
    for why in buffer
        .lock()
        .expect("tf lock")
        .insert_message(msg, is_static)
    {
        rosrust::ros_warn!("mapper: ignoring transform {why}");
    }
}

/// Keeps the newest message of a topic in `slot`.
fn keep_newest<T: rosrust::Message>(
    topic: &str,
    slot: Shared<Slot<T>>,
) -> Result<rosrust::Subscriber, String> {
    rosrust::subscribe(topic, 1, move |msg: T| {
        let mut s = slot.lock().expect("slot lock");
        s.replaced += usize::from(s.newest.is_some());
        s.newest = Some(msg);
    })
    .map_err(|e| format!("cannot subscribe to {topic}: {e}"))
}

/// The sensor's pose in the map frame at the data's stamp, after the staleness check.
fn sensor_pose(
    params: &Params,
    buffer: &Mutex<tf::TfBuffer>,
    header: &rosrust_msg::std_msgs::Header,
) -> Result<Pose, String> {
    let stamp = header.stamp.seconds();
    let age = rosrust::now().seconds() - stamp;
    if stamp > 0.0 && age > params.max_age {
        return Err(format!(
            "stale: stamped {age:.2} s ago (~max_age {} s)",
            params.max_age
        ));
    }
    if header.frame_id.is_empty() {
        return Err("its header names no frame".into());
    }
    let iso = buffer.lock().expect("tf lock").lookup(
        &params.frame,
        &header.frame_id,
        stamp,
        params.tf_tolerance,
    )?;
    let (t, q) = (iso.translation.vector, iso.rotation.into_inner());
    Ok(Pose {
        translation: [t.x, t.y, t.z],
        rotation: [q.w, q.i, q.j, q.k],
    })
}

/// Integrates one cloud; the number of points, or why it was skipped.
fn integrate_cloud(
    params: &Params,
    buffer: &Mutex<tf::TfBuffer>,
    tree: &Mutex<OcTree>,
    msg: &sensor_msgs::PointCloud2,
) -> Result<usize, String> {
    let pose = sensor_pose(params, buffer, &msg.header)?;
    let xyz = cloud::xyz(msg)?;
    let mut tree = tree.lock().expect("tree lock");
    tree.insert_point_cloud(&xyz, &pose, params.cloud)
        .map_err(|e| e.to_string())
}

/// Integrates one laser scan; the number of returns, or why it was skipped.
fn integrate_scan(
    params: &Params,
    buffer: &Mutex<tf::TfBuffer>,
    tree: &Mutex<OcTree>,
    msg: &sensor_msgs::LaserScan,
) -> Result<usize, String> {
    let pose = sensor_pose(params, buffer, &msg.header)?;
    let (min, max, inc) = (
        f64::from(msg.angle_min),
        f64::from(msg.angle_max),
        f64::from(msg.angle_increment),
    );
    let beams = ((max - min) / inc).round() + 1.0;
    if !(beams.is_finite() && (beams - msg.ranges.len() as f64).abs() <= 1.0) {
        return Err(format!(
            "{} ranges for angles {min} to {max} every {inc} rad",
            msg.ranges.len()
        ));
    }
    let scan = octomap_sys::LaserScan {
        angle_min: min,
        angle_increment: inc,
        range_min: f64::from(msg.range_min),
        range_max: f64::from(msg.range_max),
        ranges: &msg.ranges,
    };
    let mut tree = tree.lock().expect("tree lock");
    tree.insert_scan(&scan, &pose, params.scan)
        .map_err(|e| e.to_string())
}

/// The grid and marker topics.
struct Outputs {
    revised: rosrust::Publisher<nav_msgs::OccupancyGrid>,
    projected: rosrust::Publisher<nav_msgs::OccupancyGrid>,
    voxels: rosrust::Publisher<visualization_msgs::MarkerArray>,
}

/// Projects the tree and publishes the grids (and the markers while somebody listens).
fn publish(
    params: &Params,
    out: &Outputs,
    tree: &Mutex<OcTree>,
    geometry: &GridGeometry,
    static_map: Option<&gridmap::OccupancyGrid>,
) -> Result<(), String> {
    let tree = tree.lock().expect("tree lock");
    let projected = tree
        .project(geometry, params.band)
        .map_err(|e| e.to_string())?;
    let header = node_support::header(&params.frame);
    let revised = grid::revise(static_map.map(|m| m.data.as_slice()), &projected);
    let sent = out
        .revised
        .send(grid::grid_msg(geometry, revised, header.clone()))
        .and_then(|()| {
            out.projected
                .send(grid::grid_msg(geometry, projected, header.clone()))
        });
    if out.voxels.subscriber_count() > 0 {
        let leaves = tree.occupied_leaves(None).map_err(|e| e.to_string())?;
        let markers = grid::markers(&leaves, &header, params.band.z_min, params.band.z_max);
        out.voxels
            .send(markers)
            .map_err(|e| format!("cannot publish occupied_voxels: {e}"))?;
    }
    sent.map_err(|e| format!("cannot publish the grids: {e}"))
}

fn run() -> Result<(), String> {
    node_support::init("mapper")?;
    let (params, resolution, model) = read_params()?;
    let tree = if flag("~resume", false)? && params.file.is_file() {
        let format = FileFormat::of_path(&params.file).map_err(|e| e.to_string())?;
        let mut tree = OcTree::read(&params.file, format).map_err(|e| format!("~file: {e}"))?;
        tree.set_sensor_model(&model).map_err(|e| e.to_string())?;
        rosrust::ros_info!("mapper: resumed the tree of {}", params.file.display());
        tree
    } else {
        OcTree::with_sensor_model(resolution, &model).map_err(|e| e.to_string())?
    };
    let tree = Arc::new(Mutex::new(tree));
    let static_map = static_map()?;
    let geometry = match &static_map {
        Some(map) => grid::geometry_of(map)?,
        None => parameter_grid(resolution)?,
    };

    let adv = |what: &str, e: rosrust::error::Error| format!("cannot advertise {what}: {e}");
    let mut out = Outputs {
        revised: rosrust::publish("revised_map", 1).map_err(|e| adv("revised_map", e))?,
        projected: rosrust::publish("projected_map", 1).map_err(|e| adv("projected_map", e))?,
        voxels: rosrust::publish("occupied_voxels", 1).map_err(|e| adv("occupied_voxels", e))?,
    };
    out.revised.set_latching(true);
    out.projected.set_latching(true);

    let buffer: Shared<tf::TfBuffer> = Arc::default();
    let sub = |what: &str, e: rosrust::error::Error| format!("cannot subscribe to {what}: {e}");
    let _tf = {
        let buffer = buffer.clone();
        rosrust::subscribe("/tf", 100, move |m: tf2_msgs::TFMessage| {
            take_tf(&buffer, &m, false)
        })
        .map_err(|e| sub("/tf", e))?
    };
    let _tf_static = {
        let buffer = buffer.clone();
        rosrust::subscribe("/tf_static", 10, move |m: tf2_msgs::TFMessage| {
            take_tf(&buffer, &m, true)
        })
        .map_err(|e| sub("/tf_static", e))?
    };
    let clouds: Shared<Slot<sensor_msgs::PointCloud2>> = Arc::default();
    let scans: Shared<Slot<sensor_msgs::LaserScan>> = Arc::default();
    let _clouds = keep_newest("camera/depth_registered/points", clouds.clone())?;
    let _scans = keep_newest("scan", scans.clone())?;
    let _save = {
        let (tree, default_file) = (tree.clone(), params.file.clone());
        rosrust::service::<objsearch_msgs::SaveOctomap, _>("save_octomap", move |req| {
            let path = if req.path.is_empty() {
                default_file.clone()
            } else {
                PathBuf::from(&req.path)
            };
            let done = save(&tree.lock().expect("tree lock"), &path);
            match &done {
                Ok(m) => {
                    rosrust::ros_info!("mapper: {m}");
                }
                Err(e) => {
                    rosrust::ros_warn!("mapper: save_octomap refused: {e}");
                }
            }
            Ok(objsearch_msgs::SaveOctomapRes {
                success: done.is_ok(),
                message: done.unwrap_or_else(|e| e),
                path: path.display().to_string(),
            })
        })
        .map_err(|e| adv("save_octomap", e))?
    };

    rosrust::ros_info!(
        "mapper: {} m voxels, {} x {} grid at {} m{}, band {}-{} m, {} Hz",
        resolution,
        geometry.width,
        geometry.height,
        geometry.resolution,
        if static_map.is_some() {
            " over the static map"
        } else {
            ""
        },
        params.band.z_min,
        params.band.z_max,
        params.rate
    );
    if let Err(e) = publish(&params, &out, &tree, &geometry, static_map.as_ref()) {
        rosrust::ros_err!("mapper: {e}");
    }
    let rate = rosrust::rate(params.rate);
    let (mut clouds_done, mut scans_done, mut dropped) = (0usize, 0usize, 0usize);
    while rosrust::is_ok() {
        let mut changed = false;
        let cloud = {
            let mut s = clouds.lock().expect("slot lock");
            dropped += std::mem::take(&mut s.replaced);
            s.newest.take()
        };
        if let Some(msg) = cloud {
            match integrate_cloud(&params, &buffer, &tree, &msg) {
                Ok(_) => {
                    clouds_done += 1;
                    changed = true;
                }
                Err(why) => {
                    rosrust::ros_warn!("mapper: skipping a cloud: {why}");
                }
            }
        }
        let scan = {
            let mut s = scans.lock().expect("slot lock");
            dropped += std::mem::take(&mut s.replaced);
            s.newest.take()
        };
        if let Some(msg) = scan {
            match integrate_scan(&params, &buffer, &tree, &msg) {
                Ok(_) => {
                    scans_done += 1;
                    changed = true;
                }
                Err(why) => {
                    rosrust::ros_warn!("mapper: skipping a scan: {why}");
                }
            }
        }
        if changed {
            // The cloud and the scan went in lazily (leaves only): one update of the inner nodes and one prune
            // for both, before the projection reads the inner nodes.
            let pruned = tree.lock().expect("tree lock").prune();
            if let Err(e) = pruned
                .map_err(|e| e.to_string())
                .and_then(|()| publish(&params, &out, &tree, &geometry, static_map.as_ref()))
            {
                rosrust::ros_err!("mapper: {e}");
            }
            if (clouds_done + scans_done) % 100 == 0 {
                rosrust::ros_info!(
                    "mapper: {clouds_done} clouds and {scans_done} scans integrated, {dropped} older ones dropped while behind"
                );
            }
        }
        rate.sleep();
    }
    if params.save_on_shutdown {
        let saved = save(&tree.lock().expect("tree lock"), &params.file)?;
        eprintln!("mapper: {saved}");
    }
    Ok(())
}
