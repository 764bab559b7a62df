//! The renderer's frame rate on one core: 640 × 480 RGB-D frames of the kitchen from each of its viewpoints in
//! turn (image, depth, noise, labels), then the same with the organised XYZRGB cloud packed, then laser scans.
//!
//! `cargo run --release -p rgbdsim --example rgbd_bench [WORLD.yaml] [FRAMES]` (default
//! `maps/kitchen.world.yaml`, 100 frames); prints `rgbd_bench: <what>: N fps` per second of this thread's CPU
//! time (what one core does, also on a machine shared with other work) and per second of wall time. Everything
//! runs on one thread.

use std::path::PathBuf;
use std::time::Instant;

use rgbdsim::{cloud, Rig, World};

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let path = args.next().map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../maps/kitchen.world.yaml"),
        PathBuf::from,
    );
    let frames: u64 = match args.next() {
        Some(n) => n.parse().map_err(|e| format!("FRAMES {n:?}: {e}"))?,
        None => 100,
    };
    if frames == 0 {
        return Err("FRAMES must be at least 1".into());
    }
    let world = World::load(&path).map_err(|e| e.to_string())?;
    let scene = world.scene();
    let poses: Vec<(f64, f64, f64)> = world
        .layout()
        .waypoints
        .iter()
        .map(|w| (w.at[0], w.at[1], w.yaw))
        .collect();
    let rig = Rig::default();
    let k = rig.intrinsics;
    println!(
        "rgbd_bench: {} solids, {}x{} pixels, {} viewpoints, {frames} frames each run",
        scene.solids.len(),
        k.width,
        k.height,
        poses.len()
    );
    let time = |what: &str, mut one: Box<dyn FnMut(u64) -> usize + '_>| {
        let (start, cpu_start) = (Instant::now(), thread_cpu_seconds());
        let mut sink = 0usize;
        for n in 0..frames {
            sink = sink.wrapping_add(one(n));
        }
        let cpu = thread_cpu_seconds() - cpu_start;
        let wall = start.elapsed().as_secs_f64();
        println!(
            "rgbd_bench: {what}: {:.1} fps ({:.1} ms CPU per frame; wall {:.1} fps; checksum {sink})",
            frames as f64 / cpu,
            1e3 * cpu / frames as f64,
            frames as f64 / wall
        );
    };
    let pose = |n: u64| poses[n as usize % poses.len()];
    time(
        "rgb + depth",
        Box::new(|n| rig.capture(&scene, pose(n), n).labels.len()),
    );
    time(
        "rgb + depth + xyzrgb cloud",
        Box::new(|n| cloud::xyzrgb_bytes(&rig.capture(&scene, pose(n), n)).len()),
    );
    time(
        "laser scan",
        Box::new(|n| rig.scan(&scene, pose(n), n).len()),
    );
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
