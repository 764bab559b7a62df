//! map_server refuses bad maps before contacting ROS: a message naming the file, exit status 1, no panic.
//! (No master is needed: these runs never reach `rosrust::init`.)

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("map_server-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs map_server with `args` and returns (exit code, stderr).
fn run(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_map_server"))
        .args(args)
        // Point at a port nobody listens on, so a run that wrongly got past loading could not find a master.
        .env("ROS_MASTER_URI", "http://127.0.0.1:9")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !stderr.contains("panicked"),
        "map_server panicked: {stderr}"
    );
    (out.status.code(), stderr)
}

const GOOD_META: &str = "resolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn malformed_yaml_names_the_file_and_line() {
    let d = scratch("malformed");
    let yaml = write(&d, "bad.yaml", "image: map.pgm\nresolution: [0.05\n");
    let (code, err) = run(&[&yaml, "__name:=map_server"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("bad.yaml") && err.contains("line"), "{err}");
}

#[test]
fn out_of_range_threshold_is_named() {
    let d = scratch("thresh");
    let yaml = write(
        &d,
        "thresh.yaml",
        &format!("image: map.pgm\n{}", GOOD_META.replace("0.65", "1.5")),
    );
    let (code, err) = run(&[&yaml]);
    assert_eq!(code, Some(1));
    assert!(
        err.contains("thresh.yaml") && err.contains("occupied_thresh"),
        "{err}"
    );
}

#[test]
fn missing_pgm_names_the_image() {
    let d = scratch("nopgm");
    let yaml = write(&d, "m.yaml", &format!("image: absent.pgm\n{GOOD_META}"));
    let (code, err) = run(&[&yaml]);
    assert_eq!(code, Some(1));
    assert!(
        err.contains("absent.pgm") && err.contains("No such file"),
        "{err}"
    );
}

#[test]
fn truncated_pgm_names_the_image() {
    let d = scratch("truncated");
    std::fs::write(d.join("short.pgm"), b"P5\n10 10\n255\n\x00\x00\x00").unwrap();
    let yaml = write(&d, "m.yaml", &format!("image: short.pgm\n{GOOD_META}"));
    let (code, err) = run(&[&yaml]);
    assert_eq!(code, Some(1));
    assert!(err.contains("short.pgm"), "{err}");
}

#[test]
fn missing_yaml_and_missing_argument_are_reported() {
    let (code, err) = run(&["/nonexistent/map.yaml"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("/nonexistent/map.yaml"), "{err}");
    let (code, err) = run(&["_frame_id:=odom"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("usage: map_server MAP.yaml"), "{err}");
}

#[test]
fn a_map_with_tiny_cells_is_refused_with_the_bound() {
    let d = scratch("tiny");
    std::fs::write(d.join("m.pgm"), b"P5\n2 2\n255\n\xfe\xfe\xfe\x00").unwrap();
    let yaml = write(
        &d,
        "tiny.yaml",
        &format!("image: m.pgm\n{}", GOOD_META.replace("0.05", "1e-9")),
    );
    let (code, err) = run(&[&yaml]);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("tiny.yaml") && err.contains("resolution 0.000000001"),
        "{err}"
    );
}
