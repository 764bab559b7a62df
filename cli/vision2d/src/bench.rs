//! `objsearch bench vision2d` (`objsearch-vision2d bench`): our detector (FAST + BRIEF from multi-view models,
//! OpenCV's findHomography, the colour check) beside OpenCV's ORB pipeline on the same images.
//! 1. The opencv-doc photos: box → box_in_scene (inliers) and graf1 → graf3 (corner error against H1to3p).
//! 2. Rendered scenes with known truth ([`crate::scenes`]), both simulator objects' models searched in every
//!    frame: precision and recall (all accepted detections, and the best recall at precision ≥ 0.95 over a
//!    confidence threshold), the cereal face's corner error, the 3D position error from the registered depth,
//!    and frames per second with two models, from wall time and from the thread's CPU time (one core; the
//!    machine may be shared).
//! 3. On the same scenes, paper B's scene processing ([`crate::scene_processing`]): every operator fused by the
//!    belief update, and the POMDP's choice of operators; time per view beside accuracy.
//!
//! A detection is correct when its quadrilateral's centre lies within a quarter of the true quadrilateral's
//! diagonal of the true centre; an object counts as present when at least half of it is visible.

use crate::scene_processing::{self, Method};
use crate::scenes::{self, RenderedScene, OBJECTS};
use clap::Args as ClapArgs;
use std::path::PathBuf;
use std::time::Instant;
use vision2d::{
    corner_error, fraction_within, locate, median_depth, read_opencv_homography, Pinhole,
};
use vision2d_cv::convert::read_bgr;
use vision2d_cv::detect::{centre, DetectParams, Detector, FrameResult, Located, ModelResult};
use vision2d_cv::orb::OrbDetector;
use vision2d_cv::train::load_or_train;

/// Arguments of `bench vision2d`.
#[derive(ClapArgs)]
pub struct Args {
    /// Directory holding box.png, box_in_scene.png, graf1.png, graf3.png and H1to3p.xml (Debian's opencv-doc).
    #[arg(long, default_value = "/usr/share/doc/opencv-doc/examples/data")]
    data: PathBuf,
    /// The models folder (cereal, coke, box).
    #[arg(long, default_value = "models")]
    models: PathBuf,
    /// Rendered scenes (scene i is drawn with seed i).
    #[arg(long, default_value_t = 240)]
    scenes: u64,
    /// First scene's seed (the reported scenes start at 1000; seeds below 1000 are for development).
    #[arg(long, default_value_t = 1000)]
    first_seed: u64,
    /// First development scene on which the scene-processing POMDP's operator costs and outcome rates are
    /// measured (disjoint from the reported scenes).
    #[arg(long, default_value_t = 0)]
    tune_first_seed: u64,
    /// Development scenes for the POMDP's measurements.
    #[arg(long, default_value_t = 120)]
    tune_scenes: u64,
    /// The scene-processing POMDP's reward per millisecond of an operator (tuned on development scenes
    /// 120..220).
    #[arg(long, default_value_t = -0.005, allow_hyphen_values = true)]
    cost_per_ms: f64,
    /// The scene-processing POMDP's reward of a wrong "absent" (tuned on development scenes 120..220).
    #[arg(long, default_value_t = -2.0, allow_hyphen_values = true)]
    penalty_false_absent: f64,
    /// ORB features per image.
    #[arg(long, default_value_t = 1000)]
    orb_features: i32,
    /// Write every rendered scene as DIR/scene_SEED.png (to look at them).
    #[arg(long)]
    dump: Option<PathBuf>,
    /// The detector's parameters (a YAML file of DetectParams fields, as the node's `~config`; default: the
    /// built-in ones).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Skip OpenCV's ORB on the rendered scenes (for tuning on the development seeds).
    #[arg(long)]
    ours_only: bool,
    /// Write per-scene results as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
}

/// CPU seconds this thread has used.
fn thread_cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes into the timespec we own.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// One method's tally over the rendered scenes.
#[derive(Default)]
struct Tally {
    /// (confidence, correct) of every accepted detection.
    detections: Vec<(f64, bool)>,
    positives: usize,
    corner_errors: Vec<f64>,
    position_errors: Vec<f64>,
    wall_s: f64,
    cpu_s: f64,
    frames: usize,
    per_object: [(usize, usize); 2],
    /// Operator runs (the scene-processing rows).
    operator_runs: usize,
}

impl Tally {
    fn precision_recall(&self, threshold: f64) -> (f64, f64) {
        let kept: Vec<_> = self
            .detections
            .iter()
            .filter(|d| d.0 >= threshold)
            .collect();
        let tp = kept.iter().filter(|d| d.1).count();
        let precision = if kept.is_empty() {
            1.0
        } else {
            tp as f64 / kept.len() as f64
        };
        (precision, tp as f64 / self.positives.max(1) as f64)
    }

    /// The best recall with precision ≥ `min_precision` over all confidence thresholds, and its threshold.
    fn recall_at_precision(&self, min_precision: f64) -> (f64, f64) {
        let mut best = (0.0, f64::INFINITY);
        for &(t, _) in &self.detections {
            let (p, r) = self.precision_recall(t);
            if p >= min_precision && r > best.0 {
                best = (r, t);
            }
        }
        best
    }
}

fn median(v: &[f64]) -> Option<f64> {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

fn score(
    tally: &mut Tally,
    scene: &RenderedScene,
    result: &FrameResult,
    camera: &Pinhole,
    sizes: &[[f64; 3]],
) {
    for (m, r) in result.models.iter().enumerate() {
        let truth = scene
            .truth
            .iter()
            .find(|t| t.object == m && t.visible >= 0.5);
        if truth.is_some() {
            tally.positives += 1;
            tally.per_object[m].1 += 1;
        }
        let Ok(located) = &r.found else { continue };
        let correct = truth.is_some_and(|t| at_truth(t, located));
        tally.detections.push((located.confidence, correct));
        if let (true, Some(t)) = (correct, truth) {
            tally.per_object[m].0 += 1;
            if m == 0 {
                let e = located
                    .corners
                    .iter()
                    .zip(&t.corners)
                    .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
                    .fold(0.0, f64::max);
                tally.corner_errors.push(e);
            }
            let depth = face_depth(scene, &located.corners);
            if let Some(p) = locate(camera, &located.corners, sizes[m][0], sizes[m][2], depth) {
                let e: f64 = (0..3).map(|i| (p.xyz[i] - t.centre[i]).powi(2)).sum();
                tally.position_errors.push(e.sqrt());
            }
        }
    }
}

/// Whether a detection is at the true object: its centre within a quarter of the true quadrilateral's diagonal
/// of the true centre.
fn at_truth(t: &scenes::Truth, located: &Located) -> bool {
    let (a, b) = (centre(&located.corners), centre(&t.corners));
    let diagonal = (t.corners[0][0] - t.corners[2][0]).hypot(t.corners[0][1] - t.corners[2][1]);
    (a[0] - b[0]).hypot(a[1] - b[1]) < 0.25 * diagonal
}

/// The median depth over the central half of the located quadrilateral's bounding box.
pub fn face_depth(scene: &RenderedScene, corners: &[[f64; 2]; 4]) -> Option<f64> {
    let k = rgbdsim::Intrinsics::kinect();
    let c = centre(corners);
    let half_w = corners
        .iter()
        .map(|p| (p[0] - c[0]).abs())
        .fold(0.0, f64::max)
        / 2.0;
    let half_h = corners
        .iter()
        .map(|p| (p[1] - c[1]).abs())
        .fold(0.0, f64::max)
        / 2.0;
    let (u0, u1) = (
        (c[0] - half_w).max(0.0) as usize,
        ((c[0] + half_w) as usize).min(k.width - 1),
    );
    let (v0, v1) = (
        (c[1] - half_h).max(0.0) as usize,
        ((c[1] + half_h) as usize).min(k.height - 1),
    );
    median_depth((v0..=v1).flat_map(|v| (u0..=u1).map(move |u| scene.depth[v * k.width + u])))
}

fn photo_row(
    name: &str,
    method: &str,
    r: &ModelResult,
    truth: Option<&vision2d::Homography>,
    size: [usize; 2],
    ms: f64,
) {
    let inliers = r.inliers.iter().filter(|&&f| f).count();
    let (corner, correct) = match truth {
        Some(t) => (
            r.found
                .as_ref()
                .ok()
                .and_then(|l| corner_error(&l.homography, t, size[0] as f64, size[1] as f64))
                .map_or("-".into(), |e| format!("{e:.2}")),
            format!("{:.1} %", 100.0 * fraction_within(&r.matches, t, 3.0)),
        ),
        None => ("-".into(), "-".into()),
    };
    println!(
        "{name:<8} {method:<34} {:>7} {:>7} {:>6} {:>9} {:>9} {ms:>8.1}",
        r.matches.len(),
        inliers,
        if r.found.is_ok() { "yes" } else { "no" },
        correct,
        corner
    );
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<(), String> {
    let e = |e: vision2d_cv::Error| e.to_string();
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
    let params: DetectParams = match &args.config {
        None => DetectParams::default(),
        Some(path) => {
            let text =
                std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            serde_yaml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?
        }
    };

    println!("== opencv-doc photos ==");
    println!(
        "{:<8} {:<34} {:>7} {:>7} {:>6} {:>9} {:>9} {:>8}",
        "pair", "method", "matches", "inliers", "found", "ok<3px", "corner", "scene ms"
    );
    let box_model = load_or_train(&args.models.join("box"), false).map_err(e)?;
    let mut graf_description = box_model.description.clone();
    graf_description.name = "graf1".into();
    graf_description.class = "graffiti".into();
    let graf_model =
        vision2d_cv::train::train(graf_description, &read_bgr(&file("graf1.png")).map_err(e)?)
            .map_err(e)?;
    for (name, model, model_image, scene, truth) in [
        ("box", box_model, "box.png", "box_in_scene.png", None),
        (
            "graf1-3",
            graf_model,
            "graf1.png",
            "graf3.png",
            Some(&truth),
        ),
    ] {
        let size = model.image_size;
        let scene = read_bgr(&file(scene)).map_err(e)?;
        let detector = Detector::new(vec![model], params.clone()).map_err(e)?;
        let start = Instant::now();
        let ours = detector.detect(&scene).map_err(e)?;
        photo_row(
            name,
            "ours: BRIEF multi-view + OpenCV",
            &ours.models[0],
            truth,
            size,
            start.elapsed().as_secs_f64() * 1e3,
        );
        let mut orb = OrbDetector::new(
            &[read_bgr(&file(model_image)).map_err(e)?],
            args.orb_features,
            params.clone(),
        )
        .map_err(e)?;
        let start = Instant::now();
        let peer = orb.detect(&scene).map_err(e)?;
        photo_row(
            name,
            &format!("OpenCV ORB {}", args.orb_features),
            &peer.models[0],
            truth,
            size,
            start.elapsed().as_secs_f64() * 1e3,
        );
    }

    println!(
        "== rendered scenes ({} from seed {}, two models: {:?}) ==",
        args.scenes, args.first_seed, OBJECTS
    );
    let models = OBJECTS
        .iter()
        .map(|name| load_or_train(&args.models.join(name), false))
        .collect::<Result<Vec<_>, _>>()
        .map_err(e)?;
    let sizes: Vec<[f64; 3]> = models.iter().map(|m| m.description.size_m).collect();
    let images = OBJECTS
        .iter()
        .map(|name| {
            let (_, image) = vision2d::ObjectDescription::load(&args.models.join(name))
                .map_err(|e| e.to_string())?;
            read_bgr(&image).map_err(|e| e.to_string())
        })
        .collect::<Result<Vec<_>, String>>()?;
    let ours = Detector::new(models, params.clone()).map_err(e)?;
    let mut orb = OrbDetector::new(&images, args.orb_features, params.clone()).map_err(e)?;
    let k = rgbdsim::Intrinsics::kinect();
    let camera = Pinhole {
        fx: k.fx,
        fy: k.fy,
        cx: k.cx,
        cy: k.cy,
    };
    let tuned = args.tune_first_seed..args.tune_first_seed + args.tune_scenes;
    if tuned.contains(&args.first_seed) || tuned.contains(&(args.first_seed + args.scenes - 1)) {
        return Err(format!(
            "the POMDP's development scenes {tuned:?} overlap the reported scenes from {}",
            args.first_seed
        ));
    }
    let pomdps = scene_processing::calibrate(
        &ours,
        args.tune_first_seed,
        args.tune_scenes,
        scene_processing::Costs {
            per_ms: args.cost_per_ms,
            false_absent: args.penalty_false_absent,
        },
    )?;
    println!(
        "scene-processing POMDP, measured on scenes {tuned:?}:\n{}",
        scene_processing::describe(&pomdps)
    );
    let (mut mine, mut peer) = (Tally::default(), Tally::default());
    let (mut every, mut planned) = (Tally::default(), Tally::default());
    let mut csv =
        String::from(
        "seed,objects,blur,occluded,method,object,found,present,correct,confidence,inliers,evidence,colour_distance,centre_x,centre_y\n",
    );
    for seed in args.first_seed..args.first_seed + args.scenes {
        let scene = scenes::render(seed).map_err(e)?;
        if let Some(dir) = &args.dump {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            crate::write_png(&dir.join(format!("scene_{seed}.png")), &scene.image)?;
        }
        for (tally, name) in [
            (&mut mine, "ours"),
            (&mut peer, "orb"),
            (&mut every, "every_operator"),
            (&mut planned, "pomdp"),
        ] {
            if args.ours_only && name == "orb" {
                continue;
            }
            let (wall, cpu) = (Instant::now(), thread_cpu_seconds());
            let result = match name {
                "ours" => ours.detect(&scene.image).map_err(e)?,
                "orb" => orb.detect(&scene.image).map_err(e)?,
                _ => {
                    let method = if name == "pomdp" {
                        Method::Pomdp
                    } else {
                        Method::EveryOperator
                    };
                    let (result, runs) =
                        scene_processing::process(&ours, &pomdps, &scene.image, method)?;
                    tally.operator_runs += runs;
                    result
                }
            };
            tally.cpu_s += thread_cpu_seconds() - cpu;
            tally.wall_s += wall.elapsed().as_secs_f64();
            tally.frames += 1;
            score(tally, &scene, &result, &camera, &sizes);
            for (m, r) in result.models.iter().enumerate() {
                let present = scene
                    .truth
                    .iter()
                    .any(|t| t.object == m && t.visible >= 0.5);
                let correct = r.found.as_ref().is_ok_and(|l| {
                    scene
                        .truth
                        .iter()
                        .any(|t| t.object == m && t.visible >= 0.5 && at_truth(t, l))
                });
                let (found, conf, inl, evidence, distance, at) = match &r.found {
                    Ok(l) => (
                        true,
                        l.confidence,
                        l.inliers,
                        format!("{:?}", l.evidence),
                        l.colour_distance,
                        centre(&l.corners),
                    ),
                    Err(_) => (false, 0.0, 0, "-".into(), 0.0, [0.0; 2]),
                };
                csv.push_str(&format!(
                    "{seed},{},{:.2},{},{name},{},{found},{present},{correct},{conf:.3},{inl},{evidence},{distance:.3},{:.0},{:.0}\n",
                    scene.truth.len(),
                    scene.blur,
                    scene.occluded,
                    OBJECTS[m],
                    at[0],
                    at[1]
                ));
            }
        }
        if (seed + 1 - args.first_seed).is_multiple_of(40) {
            eprintln!(
                "bench vision2d: {} / {} scenes",
                seed + 1 - args.first_seed,
                args.scenes
            );
        }
    }
    println!(
        "{:<34} {:>9} {:>7} {:>7} {:>14} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9}",
        "method",
        "positives",
        "prec.",
        "recall",
        "recall@p≥0.95",
        "cereal",
        "coke",
        "corner px",
        "pos. cm",
        "fps wall",
        "fps cpu"
    );
    for (name, t) in [
        ("ours: BRIEF + colour, noisy-or", &mine),
        (&*format!("OpenCV ORB {}", args.orb_features), &peer),
        ("ours: every operator, Bayes", &every),
        ("ours: scene-processing POMDP", &planned),
    ] {
        if t.frames == 0 {
            continue;
        }
        let (p, r) = t.precision_recall(0.0);
        let (r95, _) = t.recall_at_precision(0.95);
        println!(
            "{name:<34} {:>9} {p:>7.3} {r:>7.3} {r95:>14.3} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9}",
            t.positives,
            format!("{}/{}", t.per_object[0].0, t.per_object[0].1),
            format!("{}/{}", t.per_object[1].0, t.per_object[1].1),
            median(&t.corner_errors).map_or("-".into(), |v| format!("{v:.2}")),
            median(&t.position_errors).map_or("-".into(), |v| format!("{:.1}", 100.0 * v)),
            format!("{:.1} fps", t.frames as f64 / t.wall_s),
            format!("{:.1} fps", t.frames as f64 / t.cpu_s),
        );
    }
    println!(
        "prec./recall: every accepted detection; recall@p≥0.95: best recall at precision ≥ 0.95 over a confidence \
         threshold; cereal/coke: correct / present; corner px: median largest corner error of correct cereal \
         detections; pos. cm: median 3D position error from the depth; fps: two models per 640×480 frame"
    );
    for (name, t) in [("every operator", &every), ("POMDP", &planned)] {
        println!(
            "{name}: {:.2} ms per view (wall), {:.2} operator runs per model and view",
            1e3 * t.wall_s / t.frames.max(1) as f64,
            t.operator_runs as f64 / (t.frames.max(1) * OBJECTS.len()) as f64
        );
    }
    if let Some(path) = &args.csv {
        std::fs::write(path, csv).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
