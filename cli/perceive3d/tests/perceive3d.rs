//! `objsearch-perceive3d` end to end on the milk carton bundled with pcl-sys (the model used as its own scene,
//! where it is found at the identity), and `objsearch perceive3d` running it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn milk() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../ffi/pcl-sys/tests/data/milk.pcd")
}

fn perceive3d(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_objsearch-perceive3d"))
        .args(args)
        .output()
        .expect("the binary runs")
}

#[test]
fn finds_the_milk_in_itself_and_reports_every_stage() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("found.json");
    let milk = milk();
    let milk = milk.to_str().unwrap();
    let out = perceive3d(&[
        "--model",
        milk,
        "--scene",
        milk,
        "--repeat",
        "2",
        "--json",
        json.to_str().unwrap(),
    ]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    println!("{stdout}\n{stderr}");
    assert!(out.status.success());
    assert!(
        stdout.contains("instances: 1 hypothesis, 1 accepted"),
        "{stdout}"
    );
    assert!(stdout.contains("instance 1: accepted"), "{stdout}");
    assert!(stdout.contains("stage times over 2 runs (s):"), "{stdout}");
    for stage in [
        "normals",
        "matching",
        "reference frames",
        "verification",
        "total",
    ] {
        assert!(
            stdout.contains(&format!("  {stage} ")),
            "{stage} in {stdout}"
        );
    }
    assert!(stderr.contains("run 2/2: [7/7] verification… "), "{stderr}");

    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["model_points"], 13_704);
    assert_eq!(report["runs"].as_array().unwrap().len(), 2);
    assert_eq!(report["runs"][0][6]["stage"], "verification");
    let instance = &report["instances"][0];
    assert_eq!(instance["accepted"], true);
    let pose: Vec<f64> = instance["pose"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let identity = [
        1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ];
    for (got, want) in pose.iter().zip(identity) {
        assert!((got - want).abs() < 1e-4, "pose {pose:?}");
    }
}

#[test]
fn errors_name_the_file_or_the_parameter() {
    let milk = milk();
    let milk = milk.to_str().unwrap();
    let out = perceive3d(&["--model", "/nonexistent/model.pcd", "--scene", milk]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr.contains(
            "objsearch-perceive3d: cannot read the model: cannot open '/nonexistent/model.pcd': No such file"
        ),
        "{stderr}"
    );

    let out = perceive3d(&["--model", milk, "--scene", milk, "--hough-bin-size", "0"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr.contains(&format!(
            "cannot find the model {milk} in the scene {milk}: recognition parameter hough_bin_size must be \
             finite and positive, got 0"
        )),
        "{stderr}"
    );

    let out = perceive3d(&["--model", milk, "--scene", milk, "--repeat", "0"]);
    assert_eq!(out.status.code(), Some(2), "clap rejects --repeat 0");
}

/// `objsearch perceive3d ARGS` finds `objsearch-perceive3d` beside itself and runs it with ARGS, the exit status
/// passed through (needs `objsearch` built beside it, as `make build` does).
#[test]
fn objsearch_runs_it_as_its_perceive3d_subcommand() {
    let helper = Path::new(env!("CARGO_BIN_EXE_objsearch-perceive3d"));
    let objsearch = helper.with_file_name("objsearch");
    let test = "objsearch_runs_it_as_its_perceive3d_subcommand";
    if test_prerequisites::require_path(
        test,
        &objsearch,
        "make build (cargo build --release -p objsearch)",
    )
    .is_none()
    {
        return;
    }
    let milk = milk();
    let milk = milk.to_str().unwrap();
    let out = Command::new(&objsearch)
        .args(["perceive3d", "--model", milk, "--scene", milk])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("instances: 1 hypothesis, 1 accepted"),
        "{stdout}"
    );
    let out = Command::new(&objsearch)
        .args([
            "perceive3d",
            "--model",
            milk,
            "--scene",
            milk,
            "--repeat",
            "0",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "the helper's exit status");
}
