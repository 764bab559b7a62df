//! `rgbd_sim WORLD.yaml`: a simulated RGB-D camera (Kinect-like) and planar laser on the simulated robot. The
//! simulation is `rgbdsim` (pure Rust); this node only reads parameters, converts and publishes.
//!
//! Subscribes `base_pose_ground_truth` (nav_msgs/Odometry, from base_sim: the base's pose in the map) and `map`
//! (nav_msgs/OccupancyGrid: a door whose opening is mostly occupied in a new map is closed, one that is free is
//! opened). Publishes, at `~rate` once a pose has arrived, each only while it has subscribers and all with the
//! stamp of the pose they were rendered from: `camera/rgb/image_raw` (rgb8), `camera/depth/image_raw` (32FC1,
//! metres, NaN = no reading; registered to the colour camera), `camera/rgb/camera_info`,
//! `camera/depth_registered/points` (organised XYZRGB PointCloud2), all in the optical frame, and `scan` (sensor_msgs/LaserScan) in the laser frame. Latched on
//! `/tf_static`: base → camera_link → optical frame, base → laser (REP 103/105). Serves `move_object`
//! (objsearch_msgs/MoveObject) and `set_door` (objsearch_msgs/SetDoor).
//!
//! Private parameters: `~rate` (Hz, 10); `~seed` (0); `~placements` ("cereal:table_2 coke:table_1": objects
//! moved to the centres of these furniture at start); frames `~base_frame` (base_link), `~camera_frame`
//! (camera_link), `~optical_frame` (camera_rgb_optical_frame), `~laser_frame` (base_laser_link); mount
//! `~camera_x`, `~camera_y`, `~camera_z`, `~camera_pitch` (rad, down), `~laser_x`, `~laser_y`, `~laser_z`;
//! camera `~width`, `~height`, `~hfov`, `~vfov` (degrees); laser `~angle_min`, `~angle_max`, `~beams`,
//! `~range_min`, `~range_max`; noise `~depth_sigma_base`, `~depth_sigma_quadratic`, `~min_depth`,
//! `~max_depth`, `~edge_jump_ratio`, `~rgb_sigma`, `~laser_sigma` (defaults in `rgbdsim`).

mod convert;

use std::process::ExitCode;
use std::sync::{Arc, Mutex};

use rgbdsim::camera::camera_link_to_optical;
use rgbdsim::{Intrinsics, LaserConfig, Mount, NoiseModel, Placement, Rig, Scene, World};
use rosrust_msg::{nav_msgs, objsearch_msgs, sensor_msgs, tf2_msgs};

fn main() -> ExitCode {
    node_support::run("rgbd_sim", run)
}

/// The node's frame names and rate.
struct Params {
    rate: f64,
    base_frame: String,
    camera_frame: String,
    optical_frame: String,
    laser_frame: String,
}

/// The world and its scene, rebuilt after every change.
struct Sim {
    world: World,
    scene: Scene,
}

impl Sim {
    fn changed(&mut self) {
        self.scene = self.world.scene();
    }
}

/// The base's pose in the map (x, y, yaw) and the time it is from.
type StampedBase = ((f64, f64, f64), rosrust::Time);

/// The sensor topics.
struct Outputs {
    rgb: rosrust::Publisher<sensor_msgs::Image>,
    depth: rosrust::Publisher<sensor_msgs::Image>,
    info: rosrust::Publisher<sensor_msgs::CameraInfo>,
    points: rosrust::Publisher<sensor_msgs::PointCloud2>,
    scan: rosrust::Publisher<sensor_msgs::LaserScan>,
}

fn read_rig() -> Result<Rig, String> {
    let d = Rig::default();
    let n = |name: &str, default: f64| node_support::number(name, default);
    let count = |name: &str, default: usize| -> Result<usize, String> {
        let v = n(name, default as f64)?;
        if v.fract() == 0.0 && (1.0..=1e6).contains(&v) {
            Ok(v as usize)
        } else {
            Err(format!(
                "parameter {name} must be a whole number from 1 to 10^6, got {v}"
            ))
        }
    };
    let intrinsics = Intrinsics::from_fov(
        count("~width", d.intrinsics.width)?,
        count("~height", d.intrinsics.height)?,
        n("~hfov", 58.0)?,
        n("~vfov", 45.0)?,
    )
    .map_err(|e| format!("camera: {e}"))?;
    let m = d.mount;
    let mount = Mount {
        camera_xyz: [
            n("~camera_x", m.camera_xyz[0])?,
            n("~camera_y", m.camera_xyz[1])?,
            n("~camera_z", m.camera_xyz[2])?,
        ],
        camera_pitch: n("~camera_pitch", m.camera_pitch)?,
        laser_xyz: [
            n("~laser_x", m.laser_xyz[0])?,
            n("~laser_y", m.laser_xyz[1])?,
            n("~laser_z", m.laser_xyz[2])?,
        ],
    };
    let l = d.laser;
    let laser = LaserConfig {
        angle_min: n("~angle_min", l.angle_min)?,
        angle_max: n("~angle_max", l.angle_max)?,
        beams: count("~beams", l.beams)?,
        range_min: n("~range_min", l.range_min)?,
        range_max: n("~range_max", l.range_max)?,
    };
    let z = d.noise;
    let noise = NoiseModel {
        depth_sigma_base: n("~depth_sigma_base", z.depth_sigma_base)?,
        depth_sigma_quadratic: n("~depth_sigma_quadratic", z.depth_sigma_quadratic)?,
        min_depth: n("~min_depth", z.min_depth)?,
        max_depth: n("~max_depth", z.max_depth)?,
        edge_jump_ratio: n("~edge_jump_ratio", z.edge_jump_ratio)?,
        rgb_sigma: n("~rgb_sigma", z.rgb_sigma)?,
        laser_sigma: n("~laser_sigma", z.laser_sigma)?,
    };
    let seed = n("~seed", 0.0)?;
    if !(seed.fract() == 0.0 && (0.0..=9.007e15).contains(&seed)) {
        return Err(format!(
            "parameter ~seed must be a non-negative whole number, got {seed}"
        ));
    }
    let rig = Rig {
        intrinsics,
        mount,
        laser,
        noise,
        seed: seed as u64,
    };
    rig.validate().map_err(|e| e.to_string())?;
    Ok(rig)
}

/// Applies `~placements` ("object:furniture ..."): each object to the centre of that furniture.
fn apply_placements(world: &mut World, spec: &str) -> Result<(), String> {
    for item in spec.split_whitespace() {
        let (object, on) = item
            .split_once(':')
            .ok_or_else(|| format!("~placements: {item:?} is not object:furniture"))?;
        let yaw = world
            .objects()
            .iter()
            .find(|o| o.name == object)
            .map_or(0.0, |o| o.placement.yaw);
        let placement = Placement {
            furniture: on.into(),
            offset: [0.0, 0.0],
            yaw,
        };
        world
            .place(object, placement)
            .map_err(|e| format!("~placements: {e}"))?;
    }
    Ok(())
}

fn run() -> Result<(), String> {
    rosrust::try_init("rgbd_sim").map_err(|e| format!("cannot reach the ROS master: {e}"))?;
    let path = node_support::one_file_argument("rgbd_sim WORLD.yaml")?;
    let mut world = World::load(&path).map_err(|e| e.to_string())?;
    apply_placements(&mut world, &node_support::string("~placements", ""))?;
    let rig = Arc::new(read_rig()?);
    let params = Params {
        rate: node_support::positive("~rate", 10.0)?,
        base_frame: node_support::string("~base_frame", "base_link"),
        camera_frame: node_support::string("~camera_frame", "camera_link"),
        optical_frame: node_support::string("~optical_frame", "camera_rgb_optical_frame"),
        laser_frame: node_support::string("~laser_frame", "base_laser_link"),
    };
    let scene = world.scene();
    let sim = Arc::new(Mutex::new(Sim { world, scene }));
    let adv = |what: &str, e: rosrust::error::Error| format!("cannot advertise {what}: {e}");
    let out = Outputs {
        rgb: rosrust::publish("camera/rgb/image_raw", 2).map_err(|e| adv("rgb image", e))?,
        depth: rosrust::publish("camera/depth/image_raw", 2).map_err(|e| adv("depth", e))?,
        info: rosrust::publish("camera/rgb/camera_info", 2).map_err(|e| adv("camera_info", e))?,
        points: rosrust::publish("camera/depth_registered/points", 2)
            .map_err(|e| adv("points", e))?,
        scan: rosrust::publish("scan", 5).map_err(|e| adv("scan", e))?,
    };
    let mut tf_static = rosrust::publish::<tf2_msgs::TFMessage>("/tf_static", 1)
        .map_err(|e| adv("/tf_static", e))?;
    tf_static.set_latching(true);
    tf_static
        .send(tf2_msgs::TFMessage {
            transforms: vec![
                convert::transform(
                    &params.base_frame,
                    &params.camera_frame,
                    &rig.mount.base_to_camera_link(),
                ),
                convert::transform(
                    &params.camera_frame,
                    &params.optical_frame,
                    &camera_link_to_optical(),
                ),
                convert::transform(
                    &params.base_frame,
                    &params.laser_frame,
                    &rig.mount.base_to_laser(),
                ),
            ],
        })
        .map_err(|e| format!("cannot publish /tf_static: {e}"))?;

    // The base's pose and its stamp: every frame carries the stamp of the pose it was rendered from (else tf
    // users such as the mapper would place it where the base was at render time, not where it was seen from).
    let pose: Arc<Mutex<Option<StampedBase>>> = Arc::new(Mutex::new(None));
    let sub = |what: &str, e: rosrust::error::Error| format!("cannot subscribe to {what}: {e}");
    let _pose_sub = {
        let pose = pose.clone();
        rosrust::subscribe(
            "base_pose_ground_truth",
            1,
            move |msg: nav_msgs::Odometry| match node_support::pose2(&msg.pose.pose) {
                Ok(p) => {
                    let stamp = match msg.header.stamp {
                        t if t.sec == 0 && t.nsec == 0 => rosrust::now(),
                        t => t,
                    };
                    *pose.lock().expect("pose lock") = Some(((p.x, p.y, p.yaw), stamp));
                }
                Err(why) => {
                    rosrust::ros_err!("rgbd_sim: ignoring base_pose_ground_truth: {why}");
                }
            },
        )
        .map_err(|e| sub("base_pose_ground_truth", e))?
    };
    let _map_sub = {
        let sim = sim.clone();
        rosrust::subscribe("map", 1, move |msg: nav_msgs::OccupancyGrid| {
            let grid = match node_support::occupancy_grid(&msg) {
                Ok(g) => g,
                Err(why) => {
                    rosrust::ros_err!("rgbd_sim: ignoring the map: {why}");
                    return;
                }
            };
            let mut s = sim.lock().expect("simulation lock");
            let changed = s.world.doors_from_grid(&grid);
            for (door, open) in &changed {
                let state = if *open { "open" } else { "closed" };
                rosrust::ros_info!("rgbd_sim: the map shows door {door} {state}");
            }
            if !changed.is_empty() {
                s.changed();
            }
        })
        .map_err(|e| sub("map", e))?
    };
    let _move_object = {
        let sim = sim.clone();
        rosrust::service::<objsearch_msgs::MoveObject, _>("move_object", move |req| {
            let mut s = sim.lock().expect("simulation lock");
            let placement = Placement {
                furniture: req.furniture.clone(),
                offset: [req.dx, req.dy],
                yaw: req.yaw,
            };
            let done = s.world.place(&req.object, placement);
            if done.is_ok() {
                s.changed();
                rosrust::ros_info!("rgbd_sim: moved {} onto {}", req.object, req.furniture);
            }
            let message = done.err().map(|e| e.to_string()).unwrap_or_default();
            if !message.is_empty() {
                rosrust::ros_warn!("rgbd_sim: move_object refused: {message}");
            }
            Ok(objsearch_msgs::MoveObjectRes {
                success: message.is_empty(),
                message,
            })
        })
        .map_err(|e| adv("move_object", e))?
    };
    let _set_door = {
        let sim = sim.clone();
        rosrust::service::<objsearch_msgs::SetDoor, _>("set_door", move |req| {
            let mut s = sim.lock().expect("simulation lock");
            let done = s.world.set_door(&req.door, req.open);
            if done.is_ok() {
                s.changed();
                let state = if req.open { "opened" } else { "closed" };
                rosrust::ros_info!("rgbd_sim: door {} {state}", req.door);
            }
            let message = done.err().map(|e| e.to_string()).unwrap_or_default();
            if !message.is_empty() {
                rosrust::ros_warn!("rgbd_sim: set_door refused: {message}");
            }
            Ok(objsearch_msgs::SetDoorRes {
                success: message.is_empty(),
                message,
            })
        })
        .map_err(|e| adv("set_door", e))?
    };

    rosrust::ros_info!(
        "rgbd_sim: {} ({} solids), {}x{} camera in {}, {} Hz, seed {}",
        path.display(),
        sim.lock().expect("simulation lock").scene.solids.len(),
        rig.intrinsics.width,
        rig.intrinsics.height,
        params.optical_frame,
        params.rate,
        rig.seed
    );
    let rate = rosrust::rate(params.rate);
    let mut n: u64 = 0;
    while rosrust::is_ok() {
        let base = *pose.lock().expect("pose lock");
        if let Some((base, stamp)) = base {
            let scene = sim.lock().expect("simulation lock").scene.clone();
            publish(&out, &rig, &params, &scene, (base, stamp), n);
            n += 1;
        }
        rate.sleep();
    }
    Ok(())
}

/// One frame and one scan from the base's pose at `stamp`, each topic only when somebody listens.
fn publish(
    out: &Outputs,
    rig: &Rig,
    params: &Params,
    scene: &Scene,
    (base, stamp): StampedBase,
    n: u64,
) {
    let camera_header = rosrust_msg::std_msgs::Header {
        stamp,
        ..node_support::header(&params.optical_frame)
    };
    let mut sent = Ok(());
    let camera_wanted =
        out.rgb.subscriber_count() + out.depth.subscriber_count() + out.points.subscriber_count()
            > 0;
    if camera_wanted {
        let frame = rig.capture(scene, base, n);
        if out.rgb.subscriber_count() > 0 {
            sent = sent.and(out.rgb.send(convert::rgb_image(&frame, &camera_header)));
        }
        if out.depth.subscriber_count() > 0 {
            sent = sent.and(out.depth.send(convert::depth_image(&frame, &camera_header)));
        }
        if out.points.subscriber_count() > 0 {
            sent = sent.and(out.points.send(convert::cloud(&frame, &camera_header)));
        }
    }
    if out.info.subscriber_count() > 0 {
        sent = sent.and(
            out.info
                .send(convert::camera_info(&rig.intrinsics, &camera_header)),
        );
    }
    if out.scan.subscriber_count() > 0 {
        let ranges = rig.scan(scene, base, n);
        let header = rosrust_msg::std_msgs::Header {
            stamp: camera_header.stamp,
            ..node_support::header(&params.laser_frame)
        };
        sent = sent.and(out.scan.send(convert::scan(
            &rig.laser,
            ranges,
            1.0 / params.rate,
            &header,
        )));
    }
    if let Err(e) = sent {
        rosrust::ros_err!("rgbd_sim: cannot publish frame {n}: {e}");
    }
}
