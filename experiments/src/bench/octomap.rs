//! `objsearch bench octomap`: the mapper's OctoMap work on simulated 640 × 480 clouds (rgbdsim). The insertion
//! of one kitchen cloud at 5 cm through octomap-sys (what the mapper node runs) beside octomap's own
//! `insertPointCloud` called directly from C++ on the same points (as called by default, and with its lazy
//! evaluation followed by one update of the inner nodes and a prune), and the cost of projecting the office
//! floor's tree (one cloud from each of its layout's waypoints) onto its static map's grid. Both run in the
//! program `objsearch-octomap` (built by `make build`, beside `objsearch`), which links octomap so that
//! `objsearch` links no C++; this module renders the clouds, writes them as PCD files, runs it and checks the
//! figures against issue #18's targets (< 50 ms, within 1.5× of octomap's own insertion).

use rgbdsim::{Rig, World};
use serde::Deserialize;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Flags of `bench octomap`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The world of the insertion's cloud.
    #[arg(long, default_value = "maps/kitchen.world.yaml")]
    world: PathBuf,
    /// The waypoint of that world the cloud is taken from.
    #[arg(long, default_value = "table_1_south")]
    waypoint: String,
    /// The world whose tree is projected (one cloud from each waypoint of its layout).
    #[arg(long, default_value = "maps/office_floor.world.yaml")]
    floor_world: PathBuf,
    /// The static map (map_server YAML) whose grid the floor's tree is projected onto.
    #[arg(long, default_value = "maps/office_floor.yaml")]
    floor_map: PathBuf,
    /// Voxel edge (m).
    #[arg(long, default_value_t = 0.05)]
    resolution: f64,
    /// Timed runs of each side.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    runs: u32,
    /// The objsearch-octomap program (default: beside this executable).
    #[arg(long)]
    program: Option<PathBuf>,
    /// Where the clouds and the JSON report go (default: a new temporary folder).
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Deserialize)]
struct Times {
    median_ms: f64,
}

#[derive(Deserialize)]
struct Side {
    wall: Times,
    cpu: Times,
}

#[derive(Deserialize)]
struct Insert {
    ours: Side,
    octomap: Side,
    octomap_lazy: Side,
    cpu_ratio: f64,
    wall_ratio: f64,
    cpu_ratio_lazy: f64,
    wall_ratio_lazy: f64,
}

#[derive(Deserialize)]
struct Report {
    insert: Insert,
    project: Option<Project>,
}

#[derive(Deserialize)]
struct Project {
    times: Side,
}

/// Writes `xyz` (the sensor's frame) as a binary PCD file with the sensor's pose as its VIEWPOINT
/// (`[tx, ty, tz, qw, qx, qy, qz]`), the format objsearch-octomap reads.
fn write_pcd(path: &Path, xyz: &[[f32; 3]], viewpoint: [f64; 7]) -> Result<(), String> {
    let v = viewpoint;
    let mut bytes = format!(
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n\
         COUNT 1 1 1\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT {} {} {} {} {} {} {}\nPOINTS {n}\nDATA binary\n",
        v[0],
        v[1],
        v[2],
        v[3],
        v[4],
        v[5],
        v[6],
        n = xyz.len()
    )
    .into_bytes();
    for p in xyz {
        for c in p {
            bytes.extend(c.to_le_bytes());
        }
    }
    std::fs::File::create(path)
        .and_then(|mut f| f.write_all(&bytes))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The rig's cloud of `world` from the waypoint at `(x, y, yaw)`, written to `path`.
fn render(world: &World, rig: &Rig, at: (f64, f64, f64), path: &Path) -> Result<usize, String> {
    let frame = rig.capture(&world.scene(), at, 0);
    let k = frame.intrinsics;
    let xyz: Vec<[f32; 3]> = (0..k.height)
        .flat_map(|v| (0..k.width).map(move |u| (u, v)))
        .map(|(u, v)| frame.point(u, v).unwrap_or([f32::NAN; 3]))
        .collect();
    let pose = rig.mount.optical_in_map(at.0, at.1, at.2);
    let (t, q) = (pose.translation.vector, pose.rotation.into_inner());
    write_pcd(path, &xyz, [t.x, t.y, t.z, q.w, q.i, q.j, q.k])?;
    Ok(xyz.iter().filter(|p| p[2].is_finite()).count())
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<(), String> {
    let program = match &args.program {
        Some(p) => p.clone(),
        None => std::env::current_exe()
            .map_err(|e| e.to_string())?
            .with_file_name("objsearch-octomap"),
    };
    if !program.is_file() {
        return Err(format!(
            "{} is not built: `make build` (or cargo build --release -p objsearch-octomap) builds it",
            program.display()
        ));
    }
    let tmp;
    let out = match &args.out {
        Some(o) => o.clone(),
        None => {
            tmp = std::env::temp_dir()
                .join(format!("objsearch-bench-octomap-{}", std::process::id()));
            tmp
        }
    };
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let rig = Rig::default();

    let world = World::load(&args.world).map_err(|e| e.to_string())?;
    let waypoint = world
        .layout()
        .waypoints
        .iter()
        .find(|w| w.name == args.waypoint)
        .ok_or_else(|| format!("{}: no waypoint {}", args.world.display(), args.waypoint))?;
    let cloud = out.join("insert.pcd");
    let finite = render(
        &world,
        &rig,
        (waypoint.at[0], waypoint.at[1], waypoint.yaw),
        &cloud,
    )?;
    println!(
        "bench octomap: {}x{} cloud of {} from {} ({finite} returns), {} m voxels, {} runs a side",
        rig.intrinsics.width,
        rig.intrinsics.height,
        args.world.display(),
        args.waypoint,
        args.resolution,
        args.runs
    );

    let floor = World::load(&args.floor_world).map_err(|e| e.to_string())?;
    let mut floor_clouds = Vec::new();
    for (i, w) in floor.layout().waypoints.iter().enumerate() {
        let path = out.join(format!("floor_{i:02}.pcd"));
        render(&floor, &rig, (w.at[0], w.at[1], w.yaw), &path)?;
        floor_clouds.push(path);
    }
    let (grid, _) = gridmap::load_map(&args.floor_map).map_err(|e| e.to_string())?;
    let figures = "CPU: this thread's CPU time, what one core does also on a shared machine; wall: elapsed time";
    println!("bench octomap: {figures}");

    let json = out.join("octomap.json");
    let mut command = Command::new(&program);
    command
        .arg("--cloud")
        .arg(&cloud)
        .args(
            floor_clouds
                .iter()
                .flat_map(|p| [PathBuf::from("--tree-cloud"), p.clone()]),
        )
        .args(["--resolution", &args.resolution.to_string()])
        .args(["--runs", &args.runs.to_string()])
        .arg("--grid")
        .args([
            grid.origin.x.to_string(),
            grid.origin.y.to_string(),
            grid.width.to_string(),
            grid.height.to_string(),
            grid.resolution.to_string(),
        ])
        .arg("--json")
        .arg(&json);
    let status = command
        .status()
        .map_err(|e| format!("cannot run {}: {e}", program.display()))?;
    if !status.success() {
        return Err(format!("{} failed ({status})", program.display()));
    }
    let text = std::fs::read_to_string(&json).map_err(|e| format!("{}: {e}", json.display()))?;
    let report: Report =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", json.display()))?;
    let i = &report.insert;
    let verdict = |ok: bool| if ok { "holds" } else { "FAILS" };
    for (what, o, q, ratio, lazy, lazy_ratio) in [
        (
            "CPU",
            &i.ours.cpu,
            &i.octomap.cpu,
            i.cpu_ratio,
            &i.octomap_lazy.cpu,
            i.cpu_ratio_lazy,
        ),
        (
            "wall",
            &i.ours.wall,
            &i.octomap.wall,
            i.wall_ratio,
            &i.octomap_lazy.wall,
            i.wall_ratio_lazy,
        ),
    ] {
        println!(
            "bench octomap: insertion {:.1} ms {what} beside octomap's own {:.1} ms (lazy + one inner update and \
             prune: {:.1} ms): < 50 ms {}, ratio {ratio:.2} <= 1.5 {}, ratio to the lazy call {lazy_ratio:.2} <= 1.5 {}",
            o.median_ms,
            q.median_ms,
            lazy.median_ms,
            verdict(o.median_ms < 50.0),
            verdict(ratio <= 1.5),
            verdict(lazy_ratio <= 1.5)
        );
    }
    if let Some(p) = &report.project {
        println!(
            "bench octomap: projection of the office floor ({} clouds) onto {} x {} cells: {:.2} ms CPU ({:.2} wall)",
            floor_clouds.len(),
            grid.width,
            grid.height,
            p.times.cpu.median_ms,
            p.times.wall.median_ms
        );
    }
    println!(
        "bench octomap: clouds and {} in {}",
        json.display(),
        out.display()
    );
    Ok(())
}
