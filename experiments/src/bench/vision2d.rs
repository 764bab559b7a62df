//! `objsearch bench vision2d`: our BRIEF detector (multi-view model, and plain single-view BRIEF) beside OpenCV
//! 4.6's ORB (the `orb-peer` binary of the `opencv-peer` crate, run as a subprocess so that `objsearch` stays free
//! of C++) on the opencv-doc image pairs: keypoints, matches, inliers, matches within 3 px of the ground-truth
//! homography (graf1 → graf3, `H1to3p.xml`), corner errors and per-stage times (image decoding excluded).

use crate::chart::{self, BarMetric};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;
use vision2d::{
    fraction_within, load_gray, read_opencv_homography, DetectParams, Homography, ObjectModel,
    TrainParams,
};

/// Arguments of `bench vision2d`.
#[derive(clap::Args)]
pub struct Args {
    /// Directory holding box.png, box_in_scene.png, graf1.png, graf3.png and H1to3p.xml (Debian's opencv-doc).
    #[arg(long, default_value = "/usr/share/doc/opencv-doc/examples/data")]
    data: PathBuf,
    /// The ORB peer binary (default: `orb-peer` beside this executable; build it with
    /// `cargo build --release -p opencv-peer`).
    #[arg(long)]
    orb_peer: Option<PathBuf>,
    /// Timed repetitions of each detection (the median is reported).
    #[arg(long, default_value_t = 5)]
    reps: usize,
    /// Write the figures as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Draw inliers, correct matches and times as bar charts (PNG).
    #[arg(long)]
    png: Option<PathBuf>,
    /// Our model's options.
    #[command(flatten)]
    train: ModelArgs,
}

/// The object-model and detection options of our BRIEF detector, shared by `bench vision2d` and
/// `objsearch detect2d`.
#[derive(clap::Args, Clone, Debug)]
pub struct ModelArgs {
    /// In-plane rotations of the object image per scale (1 = upright only).
    #[arg(long, default_value_t = 16)]
    pub rotations: usize,
    /// Scales of the object image's training copies, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,0.75,0.56,0.42")]
    pub scales: Vec<f64>,
    /// Strongest FAST corners kept per training view.
    #[arg(long, default_value_t = 300)]
    pub keypoints_per_view: usize,
    /// Strongest FAST corners kept in the scene.
    #[arg(long, default_value_t = 1500)]
    pub scene_keypoints: usize,
    /// Seed of the RANSAC sampler.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl ModelArgs {
    /// The training parameters these options select.
    pub fn train_params(&self) -> TrainParams {
        TrainParams {
            rotations: self.rotations,
            scales: self.scales.clone(),
            keypoints_per_view: self.keypoints_per_view,
            ..TrainParams::default()
        }
    }

    /// The detection parameters these options select.
    pub fn detect_params(&self) -> DetectParams {
        let mut params = DetectParams {
            scene_keypoints: self.scene_keypoints,
            ..DetectParams::default()
        };
        params.ransac.seed = self.seed;
        params
    }
}

/// One method's figures on one pair.
struct Row {
    pair: &'static str,
    method: String,
    model_keypoints: usize,
    scene_keypoints: usize,
    matches: usize,
    inliers: usize,
    /// Matches and inliers within 3 px of the ground truth (pairs with one).
    correct: Option<(f64, f64)>,
    /// Largest distance of the object's corners under the estimated homography from the true ones (px).
    corner_error: Option<f64>,
    /// Median milliseconds: model preparation (training / ORB on the model), scene detection (features,
    /// matching, RANSAC).
    model_ms: f64,
    scene_ms: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

fn corner_error(h: &Homography, truth: &Homography, size: (usize, usize)) -> Option<f64> {
    let (w, h_) = (size.0 as f64, size.1 as f64);
    [[0.0, 0.0], [w, 0.0], [w, h_], [0.0, h_]]
        .iter()
        .map(|&c| {
            let (a, b) = (h.project(c)?, truth.project(c)?);
            Some((a[0] - b[0]).hypot(a[1] - b[1]))
        })
        .try_fold(0.0f64, |m, e| e.map(|e| m.max(e)))
}

fn score(
    matches: &[([f64; 2], [f64; 2])],
    inliers: &[bool],
    truth: Option<&Homography>,
) -> Option<(f64, f64)> {
    let truth = truth?;
    let kept: Vec<_> = matches
        .iter()
        .zip(inliers)
        .filter(|(_, &f)| f)
        .map(|(m, _)| *m)
        .collect();
    Some((
        fraction_within(matches, truth, 3.0),
        fraction_within(&kept, truth, 3.0),
    ))
}

fn ours(
    pair: &'static str,
    method: &str,
    model_path: &Path,
    scene_path: &Path,
    params: &TrainParams,
    args: &Args,
    truth: Option<&Homography>,
) -> Result<Row, String> {
    let object = load_gray(model_path).map_err(|e| e.to_string())?;
    let scene = load_gray(scene_path).map_err(|e| e.to_string())?;
    let detect_params = args.train.detect_params();
    let (mut train_ms, mut scene_ms, mut last) = (Vec::new(), Vec::new(), None);
    for _ in 0..args.reps.max(1) {
        let start = Instant::now();
        let model = ObjectModel::train(&object, params)
            .map_err(|e| format!("{}: {e}", model_path.display()))?;
        train_ms.push(ms(start));
        let detection = model
            .detect(&scene, &detect_params)
            .map_err(|e| format!("{}: {e}", scene_path.display()))?;
        let t = detection.times;
        scene_ms.push(t.keypoints_ms + t.describe_ms + t.match_ms + t.ransac_ms);
        last = Some((model, detection));
    }
    let (model, detection) = last.expect("at least one repetition");
    let corner = match (&detection.location, truth) {
        (Ok(location), Some(truth)) => corner_error(&location.homography, truth, model.size()),
        _ => None,
    };
    Ok(Row {
        pair,
        method: match model.views() {
            1 => format!("{method} (1 view)"),
            n => format!("{method} ({n} views)"),
        },
        model_keypoints: model.features().len(),
        scene_keypoints: detection.scene_keypoints,
        matches: detection.matches.len(),
        inliers: detection.inlier_count(),
        correct: score(&detection.matches, &detection.inliers, truth),
        corner_error: corner,
        model_ms: median(train_ms),
        scene_ms: median(scene_ms),
    })
}

fn orb(
    pair: &'static str,
    peer: &Path,
    model_path: &Path,
    scene_path: &Path,
    reps: usize,
    truth: Option<&Homography>,
    model_size: (usize, usize),
) -> Result<Row, String> {
    let (mut model_ms, mut scene_ms, mut last) = (Vec::new(), Vec::new(), None);
    for _ in 0..reps.max(1) {
        let out = Command::new(peer)
            .arg(model_path)
            .arg(scene_path)
            .output()
            .map_err(|e| format!("{}: cannot run the ORB peer: {e}", peer.display()))?;
        if !out.status.success() {
            return Err(format!(
                "{}: {}",
                peer.display(),
                String::from_utf8_lossy(&out.stderr).trim()
            ));
        }
        let report: vision2d::PeerReport = serde_json::from_slice(&out.stdout)
            .map_err(|e| format!("{}: unexpected output: {e}", peer.display()))?;
        model_ms.push(report.model_ms);
        scene_ms.push(report.scene_ms + report.match_ms + report.ransac_ms);
        last = Some(report);
    }
    let report = last.expect("at least one repetition");
    let matches: Vec<([f64; 2], [f64; 2])> = report
        .matches
        .iter()
        .map(|m| ([m[0], m[1]], [m[2], m[3]]))
        .collect();
    let corner = match (report.homography, truth) {
        (Some(h), Some(truth)) => corner_error(&Homography::from_row_major(h), truth, model_size),
        _ => None,
    };
    Ok(Row {
        pair,
        method: "OpenCV 4.6 ORB 1000, cross-check".into(),
        model_keypoints: report.model_keypoints,
        scene_keypoints: report.scene_keypoints,
        matches: matches.len(),
        inliers: report.inliers.iter().filter(|&&f| f).count(),
        correct: score(&matches, &report.inliers, truth),
        corner_error: corner,
        model_ms: median(model_ms),
        scene_ms: median(scene_ms),
    })
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<(), String> {
    let file = |name: &str| args.data.join(name);
    for name in [
        "box.png",
        "box_in_scene.png",
        "graf1.png",
        "graf3.png",
        "H1to3p.xml",
    ] {
        if !file(name).exists() {
            return Err(format!(
                "{}: missing (Debian package opencv-doc)",
                file(name).display()
            ));
        }
    }
    let truth = read_opencv_homography(file("H1to3p.xml")).map_err(|e| e.to_string())?;
    let peer = match &args.orb_peer {
        Some(p) => p.clone(),
        None => std::env::current_exe()
            .map_err(|e| e.to_string())?
            .with_file_name("orb-peer"),
    };
    let peer_missing = !peer.exists();
    let pairs: [(&'static str, &str, &str, Option<&Homography>); 2] = [
        ("box", "box.png", "box_in_scene.png", None),
        ("graf1-3", "graf1.png", "graf3.png", Some(&truth)),
    ];
    let mut rows = Vec::new();
    for (pair, model, scene, truth) in pairs {
        let (model, scene) = (file(model), file(scene));
        eprintln!("bench vision2d: {pair}: ours, {} repetitions", args.reps);
        rows.push(ours(
            pair,
            "BRIEF multi-view",
            &model,
            &scene,
            &args.train.train_params(),
            &args,
            truth,
        )?);
        rows.push(ours(
            pair,
            "BRIEF single-view",
            &model,
            &scene,
            &TrainParams::single_view(),
            &args,
            truth,
        )?);
        if !peer_missing {
            eprintln!(
                "bench vision2d: {pair}: ORB peer, {} repetitions",
                args.reps
            );
            let size = load_gray(&model)
                .map(|m| (m.width(), m.height()))
                .map_err(|e| e.to_string())?;
            rows.push(orb(pair, &peer, &model, &scene, args.reps, truth, size)?);
        }
    }

    println!(
        "{:<8} {:<38} {:>7} {:>7} {:>7} {:>7} {:>9} {:>9} {:>8} {:>9} {:>9}",
        "pair",
        "method",
        "model",
        "scene",
        "matches",
        "inliers",
        "ok<3px",
        "inl<3px",
        "corner",
        "model ms",
        "scene ms"
    );
    let mut csv = String::from(
        "pair,method,model_keypoints,scene_keypoints,matches,inliers,matches_within_3px,inliers_within_3px,max_corner_error_px,model_ms,scene_ms\n",
    );
    let pct = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.1} %", 100.0 * v));
    let px = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1}"));
    for r in &rows {
        println!(
            "{:<8} {:<38} {:>7} {:>7} {:>7} {:>7} {:>9} {:>9} {:>8} {:>9.1} {:>9.1}",
            r.pair,
            r.method,
            r.model_keypoints,
            r.scene_keypoints,
            r.matches,
            r.inliers,
            pct(r.correct.map(|c| c.0)),
            pct(r.correct.map(|c| c.1)),
            px(r.corner_error),
            r.model_ms,
            r.scene_ms
        );
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.4}"));
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{:.3},{:.3}\n",
            r.pair,
            r.method,
            r.model_keypoints,
            r.scene_keypoints,
            r.matches,
            r.inliers,
            opt(r.correct.map(|c| c.0)),
            opt(r.correct.map(|c| c.1)),
            opt(r.corner_error),
            r.model_ms,
            r.scene_ms
        ));
    }
    println!(
        "model ms: our training / ORB on the model image; scene ms: features + matching + RANSAC (median of {}); \
         ok<3px / inl<3px: matches / RANSAC inliers within 3 px of H1to3p; corner: largest corner error (px)",
        args.reps
    );
    if let Some(path) = &args.csv {
        std::fs::write(path, csv).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &args.png {
        plot(path, &rows)?;
        println!("wrote {}", path.display());
    }
    if peer_missing {
        return Err(format!(
            "{}: the ORB peer is not built (cargo build --release -p opencv-peer; needs libopencv-dev and libclang)",
            peer.display()
        ));
    }
    Ok(())
}

/// Three bar charts (RANSAC inliers, matches within 3 px of the truth, scene milliseconds), a group of bars per
/// image pair and a colour per method.
fn plot(path: &Path, rows: &[Row]) -> Result<(), String> {
    chart::grouped_bars(
        path,
        rows,
        |r| r.pair,
        |r| r.method.as_str(),
        &[
            BarMetric {
                title: "RANSAC inliers",
                unit: "inliers",
                value: |r| Some(r.inliers as f64),
            },
            BarMetric {
                title: "matches within 3 px of H1to3p",
                unit: "% of matches",
                value: |r| r.correct.map(|c| 100.0 * c.0),
            },
            BarMetric {
                title: "scene detection (median)",
                unit: "ms",
                value: |r| Some(r.scene_ms),
            },
        ],
    )
}
