//! `objsearch detect2d`: find an object image in a scene image by BRIEF keypoint matching (the papers' 2D
//! detector, `vision2d`), print every stage's figures and write the scene annotated with the detection.

use experiments::bench::vision2d::ModelArgs;
use std::path::{Path, PathBuf};
use std::time::Instant;
use vision2d::{
    bhattacharyya, detect_colour_blob, load_gray, load_rgb, BlobParams, Detection, HsHistogram,
    ObjectModel,
};

/// Arguments of `detect2d`.
#[derive(clap::Args)]
pub struct Args {
    /// The object image (PNG or JPEG).
    #[arg(long)]
    model: PathBuf,
    /// The scene image (PNG or JPEG).
    #[arg(long)]
    scene: PathBuf,
    /// Write the scene with the detected quadrilateral, inliers and the colour blob drawn on it (PNG).
    #[arg(long)]
    out: Option<PathBuf>,
    /// How the object model is trained.
    #[command(flatten)]
    train: ModelArgs,
}

/// A trained model and how long training took (ms); a progress line on stderr after each scale.
pub fn train_model(path: &Path, args: &ModelArgs) -> Result<(ObjectModel, f64), String> {
    let object = load_gray(path).map_err(|e| e.to_string())?;
    let start = Instant::now();
    let model = ObjectModel::train_with_progress(&object, &args.train_params(), |done, all| {
        if done % args.rotations.max(1) == 0 {
            eprintln!("detect2d: training {}: {done}/{all} views", path.display());
        }
    })
    .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((model, start.elapsed().as_secs_f64() * 1e3))
}

/// Runs `detect2d`.
pub fn run(args: Args) -> Result<(), String> {
    let scene_rgb = load_rgb(&args.scene).map_err(|e| e.to_string())?;
    let (model, train_ms) = train_model(&args.model, &args.train)?;
    let scene = scene_rgb.to_gray();
    let detection = model
        .detect(&scene, &args.train.detect_params())
        .map_err(|e| format!("{}: {e}", args.scene.display()))?;
    let (w, h) = model.size();
    println!(
        "model       {}: {w}x{h}, {} views ({} rotations x {} scales), {} keypoints, trained in {train_ms:.1} ms",
        args.model.display(),
        model.views(),
        args.train.rotations,
        args.train.scales.len(),
        model.features().len()
    );
    println!(
        "scene       {}: {}x{}, {} keypoints",
        args.scene.display(),
        scene.width(),
        scene.height(),
        detection.scene_keypoints
    );
    println!(
        "matches     {} (ratio 0.8, cross-checked)",
        detection.matches.len()
    );
    println!("inliers     {} (RANSAC, 3 px)", detection.inlier_count());
    print_location(&detection);
    let t = detection.times;
    println!(
        "times       keypoints {:.1} ms, describe {:.1} ms, match {:.1} ms, ransac {:.1} ms (detection {:.1} ms)",
        t.keypoints_ms,
        t.describe_ms,
        t.match_ms,
        t.ransac_ms,
        t.keypoints_ms + t.describe_ms + t.match_ms + t.ransac_ms
    );

    let object_rgb = load_rgb(&args.model).map_err(|e| e.to_string())?;
    let is_gray = object_rgb
        .pixels()
        .iter()
        .all(|p| p[0] == p[1] && p[1] == p[2]);
    let object_colours = HsHistogram::of_image(&object_rgb);
    let blob = if is_gray {
        None
    } else {
        detect_colour_blob(&scene_rgb, &object_colours, &BlobParams::default())
    };
    if is_gray {
        println!("colour      none: the model image is gray");
    } else {
        println!(
            "colour      Bhattacharyya(model, scene) {:.3}; strongest blob of the model's colours: {}",
            bhattacharyya(&object_colours, &HsHistogram::of_image(&scene_rgb)),
            match &blob {
                Some(b) => format!(
                    "x {}..{}, y {}..{}, {} px, centroid ({:.1}, {:.1})",
                    b.bbox[0], b.bbox[2], b.bbox[1], b.bbox[3], b.area, b.centroid[0], b.centroid[1]
                ),
                None => "none".into(),
            }
        );
    }

    if let Some(out) = &args.out {
        let mut canvas = scene.to_rgb();
        if let Some(b) = &blob {
            let [x0, y0, x1, y1] = b.bbox.map(|v| v as f64);
            canvas.draw_polygon(&[[x0, y0], [x1, y0], [x1, y1], [x0, y1]], [60, 140, 255], 1);
        }
        for ((_, s), inlier) in detection.matches.iter().zip(&detection.inliers) {
            canvas.draw_cross(*s, if *inlier { [0, 230, 0] } else { [255, 60, 60] });
        }
        if let Ok(location) = &detection.location {
            canvas.draw_polygon(&location.corners, [0, 255, 0], 3);
        }
        canvas.save_png(out).map_err(|e| e.to_string())?;
        println!("annotated   {} (quadrilateral and inliers green, outlier matches red, colour blob blue)", out.display());
    }
    Ok(())
}

fn print_location(detection: &Detection) {
    match &detection.location {
        Ok(location) => {
            let m = location.homography.to_row_major();
            println!(
                "homography  [{:.6} {:.6} {:.3}; {:.6} {:.6} {:.3}; {:.3e} {:.3e} 1]",
                m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7]
            );
            let corners: Vec<String> = location
                .corners
                .iter()
                .map(|c| format!("({:.1}, {:.1})", c[0], c[1]))
                .collect();
            println!(
                "corners     {} (object's top-left, top-right, bottom-right, bottom-left)",
                corners.join(" ")
            );
        }
        Err(why) => println!("object      not found: {why}"),
    }
}
