//! `objsearch-vision2d` (run as `objsearch vision2d …`; `objsearch bench vision2d` runs its `bench`): paper B's
//! 2D detector over OpenCV. A separate executable so that `objsearch` itself links no C++.
//! - `train DIR…`: trains each object folder's model (`DIR/object.yaml` + image) and saves `DIR/model.json`.
//! - `object-images DIR`: writes the simulator's object images (cereal front, soda can front view) into
//!   `DIR/cereal/front.png` and `DIR/coke/front.png` (how models/cereal and models/coke were made).
//! - `detect --model DIR… --image FILE [--out PNG]`: detects the models in an image, prints every model's
//!   result and the stage times, optionally writes the annotated image.
//! - `bench`: the benchmark beside OpenCV's ORB (see [`bench`]).

mod bench;
mod scene_processing;
mod scenes;

use clap::{Parser, Subcommand};
use opencv::core::Vector;
use opencv::imgcodecs;
use std::path::PathBuf;
use std::process::ExitCode;
use vision2d_cv::convert::read_bgr;
use vision2d_cv::detect::{DetectParams, Detector};
use vision2d_cv::train::load_or_train;

#[derive(Parser)]
#[command(
    name = "objsearch vision2d",
    version,
    about = "2D object detection over OpenCV (paper B's vs_vision)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Train object models: each DIR holds object.yaml and its image; the model is saved as DIR/model.json.
    Train {
        /// Object folders (e.g. models/cereal).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
    },
    /// Write the simulator's object images (rgbdsim's textures) as DIR/cereal/front.png and DIR/coke/front.png.
    ObjectImages {
        /// The models folder.
        dir: PathBuf,
    },
    /// Detect object models in an image.
    Detect {
        /// Object folders (trained on the fly when DIR/model.json is missing or stale).
        #[arg(long = "model", required = true)]
        models: Vec<PathBuf>,
        /// The image.
        #[arg(long)]
        image: PathBuf,
        /// Write the annotated image here (PNG).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The benchmark beside OpenCV's ORB: opencv-doc photos and rendered scenes.
    Bench(bench::Args),
}

fn write_png(path: &std::path::Path, image: &opencv::core::Mat) -> Result<(), String> {
    let ok = imgcodecs::imwrite(path.display().to_string(), image, &Vector::new())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    if !ok {
        return Err(format!("{}: OpenCV could not write it", path.display()));
    }
    Ok(())
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Train { dirs } => {
            for dir in dirs {
                let start = std::time::Instant::now();
                let model =
                    load_or_train(&dir, true).map_err(|e| format!("{}: {e}", dir.display()))?;
                println!(
                    "{}: {} ({}), {} views, {} features, {:.0} ms",
                    dir.display(),
                    model.description.name,
                    model.description.class,
                    model.views,
                    model.features.len(),
                    start.elapsed().as_secs_f64() * 1e3
                );
            }
            Ok(())
        }
        Command::ObjectImages { dir } => {
            let images = scenes::object_images(1500.0).map_err(|e| e.to_string())?;
            for (name, image) in scenes::OBJECTS.iter().zip(&images) {
                let folder = dir.join(name);
                std::fs::create_dir_all(&folder)
                    .map_err(|e| format!("{}: {e}", folder.display()))?;
                let path = folder.join("front.png");
                write_png(&path, image)?;
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Detect { models, image, out } => {
            let models = models
                .iter()
                .map(|d| load_or_train(d, false).map_err(|e| format!("{}: {e}", d.display())))
                .collect::<Result<Vec<_>, _>>()?;
            let detector =
                Detector::new(models, DetectParams::default()).map_err(|e| e.to_string())?;
            let frame = read_bgr(&image).map_err(|e| e.to_string())?;
            let result = detector
                .detect(&frame)
                .map_err(|e| format!("{}: {e}", image.display()))?;
            println!("{}: {} keypoints", image.display(), result.keypoints);
            for (model, r) in detector.models().iter().zip(&result.models) {
                let inliers = r.inliers.iter().filter(|&&f| f).count();
                match &r.found {
                    Ok(l) => println!(
                        "  {}: found, {} matches, {} inliers, colour distance {:.2}, confidence {:.2}, corners {:?}",
                        model.description.name,
                        r.matches.len(),
                        l.inliers,
                        l.colour_distance,
                        l.confidence,
                        l.corners.map(|c| [c[0].round(), c[1].round()])
                    ),
                    Err(why) => println!(
                        "  {}: not found ({why}; {} matches, {inliers} inliers)",
                        model.description.name,
                        r.matches.len()
                    ),
                }
            }
            let t = result.times;
            println!(
                "  times: features {:.1} ms, matching {:.1} ms, verification {:.1} ms",
                t.features_ms, t.match_ms, t.verify_ms
            );
            if let Some(path) = out {
                let annotated = vision2d_cv::annotate::annotate(&frame, detector.models(), &result)
                    .map_err(|e| e.to_string())?;
                write_png(&path, &annotated)?;
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Bench(args) => bench::run(args),
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("objsearch vision2d: {message}");
            ExitCode::FAILURE
        }
    }
}
