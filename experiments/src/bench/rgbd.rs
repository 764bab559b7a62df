//! `objsearch bench rgbd`: the simulated RGB-D camera's frame rate on one core: 640 × 480 frames of a world
//! (image, depth, noise, labels) from each of its layout's viewpoints in turn, then the same with the organised
//! XYZRGB cloud packed, then laser scans. The target is 10 frames per second (issue #15).
//!
//! Figures are per second of this thread's CPU time (what one core does, also on a machine shared with other
//! work) and per second of wall time. Everything runs on one thread.

use rgbdsim::{cloud, Rig, World};
use std::path::PathBuf;
use std::time::Instant;

/// Flags of `bench rgbd`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The world file.
    #[arg(long, default_value = "maps/kitchen.world.yaml")]
    world: PathBuf,
    /// Frames in each timed run.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..))]
    frames: u64,
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<(), String> {
    let world = World::load(&args.world).map_err(|e| e.to_string())?;
    let scene = world.scene();
    let poses: Vec<(f64, f64, f64)> = world
        .layout()
        .waypoints
        .iter()
        .map(|w| (w.at[0], w.at[1], w.yaw))
        .collect();
    if poses.is_empty() {
        return Err(format!(
            "{}: its layout has no waypoints to render from",
            args.world.display()
        ));
    }
    let rig = Rig::default();
    let k = rig.intrinsics;
    let frames = args.frames;
    println!(
        "bench rgbd: release build, one thread, {} solids, {}x{} pixels, {} viewpoints, {frames} frames a run (target: 10 fps)",
        scene.solids.len(),
        k.width,
        k.height,
        poses.len()
    );
    let pose = |n: u64| poses[n as usize % poses.len()];
    let time = |what: &str, one: &dyn Fn(u64) -> usize| {
        let (start, cpu_start) = (Instant::now(), thread_cpu_seconds());
        let mut checksum = 0usize;
        for n in 0..frames {
            checksum = checksum.wrapping_add(one(n));
        }
        let cpu = thread_cpu_seconds() - cpu_start;
        let wall = start.elapsed().as_secs_f64();
        println!(
            "bench rgbd: {what}: {:.1} fps ({:.1} ms CPU per frame; wall {:.1} fps; checksum {checksum})",
            frames as f64 / cpu,
            1e3 * cpu / frames as f64,
            frames as f64 / wall
        );
    };
    time("rgb + depth", &|n| {
        rig.capture(&scene, pose(n), n).labels.len()
    });
    time("rgb + depth + xyzrgb cloud", &|n| {
        cloud::xyzrgb_bytes(&rig.capture(&scene, pose(n), n)).len()
    });
    time("laser scan", &|n| rig.scan(&scene, pose(n), n).len());
    Ok(())
}

/// CPU time this thread has used (s).
fn thread_cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec into `t`, which lives for the call.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}
