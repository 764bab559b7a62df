//! `objsearch detect2d`: the printed figures, the annotated PNG and errors naming the file. Uses Debian's
//! opencv-doc samples from /usr/share (without them: a failure under `make test` or CI, a counted SKIP elsewhere).

use std::path::{Path, PathBuf};
use std::process::Command;

const DATA: &str = "/usr/share/doc/opencv-doc/examples/data";

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_objsearch"))
        .arg("detect2d")
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn finds_the_box_and_draws_it() {
    let (model, scene) = (
        Path::new(DATA).join("box.png"),
        Path::new(DATA).join("box_in_scene.png"),
    );
    let how = "Debian package opencv-doc";
    let test = "finds_the_box_and_draws_it";
    if test_prerequisites::require_path(test, &model, how).is_none()
        || test_prerequisites::require_path(test, &scene, how).is_none()
    {
        return;
    }
    let out_png = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("detect2d_box.png");
    let _ = std::fs::remove_file(&out_png);
    let (ok, out, err) = run(&[
        "--model",
        model.to_str().unwrap(),
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        out_png.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let inliers: usize = out
        .lines()
        .find_map(|l| l.strip_prefix("inliers"))
        .and_then(|l| l.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no inlier count in:\n{out}"));
    assert!(inliers >= 40, "{out}");
    for line in [
        "homography  [",
        "corners     (",
        "times       keypoints",
        "colour      none: the model image is gray",
    ] {
        assert!(out.contains(line), "no {line:?} in:\n{out}");
    }
    assert!(
        err.contains("64/64 views"),
        "training progress on stderr: {err}"
    );
    let bytes = std::fs::read(&out_png).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG"),
        "{} is not a PNG",
        out_png.display()
    );
}

#[test]
fn unreadable_images_are_named() {
    let (ok, _, err) = run(&[
        "--model",
        "/nonexistent/object.png",
        "--scene",
        "/nonexistent/scene.png",
    ]);
    assert!(!ok);
    assert!(
        err.contains("/nonexistent/scene.png") && err.contains("cannot read image"),
        "{err}"
    );
    let not_an_image = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
    let (ok, _, err) = run(&[
        "--model",
        not_an_image.to_str().unwrap(),
        "--scene",
        not_an_image.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(err.contains("Cargo.toml: cannot read image"), "{err}");
}
