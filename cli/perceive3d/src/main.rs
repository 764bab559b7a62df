//! `objsearch-perceive3d` (run as `objsearch perceive3d …`; built by `make build`, which has PCL): the
//! papers' perception, 3D keypoint recognition on point clouds through the Point Cloud Library. A separate
//! executable so that `objsearch` itself links no C++ and starts in milliseconds. Finds instances of a model
//! cloud in a scene cloud with `pcl_sys::recognize` (correspondence grouping, ICP, inlier check), prints every
//! instance (pose, correspondences, inlier fraction) and the time of every stage, and shows the stages'
//! progress on stderr. With `--repeat N` it is a benchmark: each stage's median, fastest and slowest time
//! over N runs.

use clap::Parser;
use pcl_sys::{
    recognize_with_progress, Instance, PointCloud, Recognition, RecognitionParams, Stage,
    StageEvent,
};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

/// Finds a model point cloud in a scene point cloud (PCD files) by 3D keypoint recognition (PCL correspondence
/// grouping, then ICP and an inlier check) and prints the instances and the time of every stage.
#[derive(Parser)]
#[command(name = "objsearch perceive3d", version)]
struct Perceive3d {
    /// The model cloud (PCD), in the scene's unit (metres).
    #[arg(long)]
    model: PathBuf,
    /// The scene cloud (PCD); non-finite points are ignored.
    #[arg(long)]
    scene: PathBuf,
    #[command(flatten)]
    params: Params,
    /// Runs the pipeline this many times and reports each stage's median, fastest and slowest time.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    repeat: u32,
    /// Also writes the instances, the cloud sizes and every run's stage times to this JSON file.
    #[arg(long)]
    json: Option<PathBuf>,
}

/// The pipeline's parameters (`pcl_sys::RecognitionParams`); the defaults are PCL's tutorial on its milk scene.
#[derive(clap::Args)]
struct Params {
    /// Neighbours per normal estimate (k-nearest).
    #[arg(long, default_value_t = RecognitionParams::default().normal_neighbours)]
    normal_neighbours: u32,
    /// Uniform-sampling radius of the model's keypoints (m).
    #[arg(long, default_value_t = RecognitionParams::default().model_sampling_radius)]
    model_sampling_radius: f32,
    /// Uniform-sampling radius of the scene's keypoints (m).
    #[arg(long, default_value_t = RecognitionParams::default().scene_sampling_radius)]
    scene_sampling_radius: f32,
    /// Support radius of the SHOT descriptors (m).
    #[arg(long, default_value_t = RecognitionParams::default().descriptor_radius)]
    descriptor_radius: f32,
    /// A scene keypoint matches its nearest model descriptor below this squared SHOT distance.
    #[arg(long, default_value_t = RecognitionParams::default().max_descriptor_distance_squared)]
    max_descriptor_distance_squared: f32,
    /// Support radius of the BOARD reference frames (m).
    #[arg(long, default_value_t = RecognitionParams::default().reference_frame_radius)]
    reference_frame_radius: f32,
    /// Edge of a Hough3D bin (m).
    #[arg(long, default_value_t = RecognitionParams::default().hough_bin_size)]
    hough_bin_size: f32,
    /// Votes a Hough3D bin needs to become a hypothesis.
    #[arg(long, default_value_t = RecognitionParams::default().hough_threshold)]
    hough_threshold: f32,
    /// ICP iterations per hypothesis.
    #[arg(long, default_value_t = RecognitionParams::default().icp_max_iterations)]
    icp_max_iterations: u32,
    /// ICP pairs points up to this distance (m).
    #[arg(long, default_value_t = RecognitionParams::default().icp_max_correspondence_distance)]
    icp_max_correspondence_distance: f32,
    /// A model point is an inlier with a scene point within this distance (m).
    #[arg(long, default_value_t = RecognitionParams::default().inlier_distance)]
    inlier_distance: f32,
    /// A hypothesis is accepted with at least this fraction of inliers.
    #[arg(long, default_value_t = RecognitionParams::default().min_inlier_fraction)]
    min_inlier_fraction: f32,
}

impl From<&Params> for RecognitionParams {
    fn from(p: &Params) -> Self {
        RecognitionParams {
            normal_neighbours: p.normal_neighbours,
            model_sampling_radius: p.model_sampling_radius,
            scene_sampling_radius: p.scene_sampling_radius,
            descriptor_radius: p.descriptor_radius,
            max_descriptor_distance_squared: p.max_descriptor_distance_squared,
            reference_frame_radius: p.reference_frame_radius,
            hough_bin_size: p.hough_bin_size,
            hough_threshold: p.hough_threshold,
            icp_max_iterations: p.icp_max_iterations,
            icp_max_correspondence_distance: p.icp_max_correspondence_distance,
            inlier_distance: p.inlier_distance,
            min_inlier_fraction: p.min_inlier_fraction,
        }
    }
}

/// The JSON report (`--json`).
#[derive(Serialize)]
struct Report<'a> {
    model: &'a Path,
    scene: &'a Path,
    model_points: usize,
    scene_points: usize,
    model_keypoints: usize,
    scene_keypoints: usize,
    correspondences: usize,
    instances: Vec<InstanceReport>,
    /// The time of every stage, one list per run.
    runs: Vec<Vec<StageTime>>,
}

#[derive(Serialize)]
struct StageTime {
    stage: &'static str,
    seconds: f64,
}

#[derive(Serialize)]
struct InstanceReport {
    accepted: bool,
    correspondences: u32,
    inlier_fraction: f32,
    /// Row-major 4×4, model to scene.
    pose: [f32; 16],
}

/// The rotation of an instance's pose as an angle (degrees) about a unit axis, computed in f64.
fn axis_angle(instance: &Instance) -> (f64, [f64; 3]) {
    let r = instance.rotation().map(|row| row.map(f64::from));
    let trace = r[0][0] + r[1][1] + r[2][2];
    // The skew part is 2 sin(angle) times the axis; atan2 keeps small angles exact (acos of the trace alone
    // would turn the f32 rounding of the diagonal into a few hundredths of a degree).
    let axis = [r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]];
    let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
    let angle = (norm / 2.0).atan2((trace - 1.0) / 2.0);
    let axis = if norm > 1e-12 {
        axis.map(|a| a / norm)
    } else {
        [0.0, 0.0, 1.0]
    };
    (angle.to_degrees(), axis)
}

fn print_instances(found: &Recognition) {
    let accepted = found.accepted().count();
    let hypotheses = found.instances.len();
    let plural = if hypotheses == 1 {
        "hypothesis"
    } else {
        "hypotheses"
    };
    println!("instances: {hypotheses} {plural}, {accepted} accepted");
    for (n, instance) in found.instances.iter().enumerate() {
        let t = instance.translation();
        let (angle, axis) = axis_angle(instance);
        println!(
            "instance {}: {}, {} correspondences, inlier fraction {:.3}",
            n + 1,
            if instance.accepted {
                "accepted"
            } else {
                "rejected"
            },
            instance.correspondences,
            instance.inlier_fraction
        );
        let length = t.iter().map(|&v| f64::from(v).powi(2)).sum::<f64>().sqrt();
        println!(
            "  translation [{:.6}, {:.6}, {:.6}] m (length {length:.2e} m), rotation {angle:.2e} deg about \
             [{:.3}, {:.3}, {:.3}]",
            t[0], t[1], t[2], axis[0], axis[1], axis[2]
        );
        for row in instance.pose.chunks_exact(4) {
            println!(
                "  | {:>10.6} {:>10.6} {:>10.6} {:>10.6} |",
                row[0], row[1], row[2], row[3]
            );
        }
    }
}

fn seconds(t: Duration) -> f64 {
    t.as_secs_f64()
}

/// Each stage's time: the only run's, or the median, fastest and slowest of several.
fn print_times(runs: &[Recognition]) {
    let mut totals: Vec<f64> = runs.iter().map(|r| seconds(r.total_time())).collect();
    if runs.len() == 1 {
        println!("stage times (s):");
        for (stage, t) in &runs[0].stage_times {
            println!("  {:<17} {:>8.3}", stage.name(), seconds(*t));
        }
        println!("  {:<17} {:>8.3}", "total", totals[0]);
        return;
    }
    println!(
        "stage times over {} runs (s):   median   fastest   slowest",
        runs.len()
    );
    let row = |name: &str, mut times: Vec<f64>| {
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        println!(
            "  {:<26} {:>8.3} {:>9.3} {:>9.3}",
            name,
            median,
            times[0],
            times[times.len() - 1]
        );
    };
    for (k, stage) in Stage::ALL.iter().enumerate() {
        row(
            stage.name(),
            runs.iter().map(|r| seconds(r.stage_times[k].1)).collect(),
        );
    }
    totals.sort_by(f64::total_cmp);
    row("total", totals);
}

fn main() -> ExitCode {
    match run(&Perceive3d::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("objsearch-perceive3d: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Runs the recognition `cli` asks for.
fn run(cli: &Perceive3d) -> Result<(), String> {
    let read = |what: &str, path: &Path| {
        eprintln!(
            "objsearch-perceive3d: reading the {what} {}",
            path.display()
        );
        PointCloud::read_pcd(path).map_err(|e| format!("cannot read the {what}: {e}"))
    };
    let model = read("model", &cli.model)?;
    let scene = read("scene", &cli.scene)?;
    let params = RecognitionParams::from(&cli.params);

    let mut runs: Vec<Recognition> = Vec::new();
    for run in 1..=cli.repeat {
        let prefix = if cli.repeat > 1 {
            format!("run {run}/{}: ", cli.repeat)
        } else {
            String::new()
        };
        let found = recognize_with_progress(&model, &scene, &params, &mut |event| match event {
            StageEvent::Started(stage) => {
                let index = Stage::ALL.iter().position(|&s| s == stage).unwrap_or(0) + 1;
                eprint!("objsearch-perceive3d: {prefix}[{index}/7] {stage}… ");
            }
            StageEvent::Finished(_, time) => eprintln!("{:.3} s", seconds(time)),
        })
        .map_err(|e| {
            format!(
                "cannot find the model {} in the scene {}: {e}",
                cli.model.display(),
                cli.scene.display()
            )
        })?;
        runs.push(found);
    }
    let found = &runs[0];
    println!(
        "model {}: {} points, {} finite, {} keypoints",
        cli.model.display(),
        model.len(),
        found.model_points,
        found.model_keypoints
    );
    println!(
        "scene {}: {} points, {} finite, {} keypoints",
        cli.scene.display(),
        scene.len(),
        found.scene_points,
        found.scene_keypoints
    );
    println!(
        "correspondences: {} scene keypoints matched a model descriptor",
        found.correspondences
    );
    print_instances(found);
    print_times(&runs);

    if let Some(path) = &cli.json {
        let report = Report {
            model: &cli.model,
            scene: &cli.scene,
            model_points: found.model_points,
            scene_points: found.scene_points,
            model_keypoints: found.model_keypoints,
            scene_keypoints: found.scene_keypoints,
            correspondences: found.correspondences,
            instances: found
                .instances
                .iter()
                .map(|i| InstanceReport {
                    accepted: i.accepted,
                    correspondences: i.correspondences,
                    inlier_fraction: i.inlier_fraction,
                    pose: i.pose,
                })
                .collect(),
            runs: runs
                .iter()
                .map(|r| {
                    r.stage_times
                        .iter()
                        .map(|(s, t)| StageTime {
                            stage: s.name(),
                            seconds: seconds(*t),
                        })
                        .collect()
                })
                .collect(),
        };
        let text = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
        std::fs::write(path, text + "\n")
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        eprintln!("objsearch-perceive3d: wrote {}", path.display());
    }
    Ok(())
}
