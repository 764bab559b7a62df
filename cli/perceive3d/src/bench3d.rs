//! `objsearch-bench3d` (run as `objsearch bench3d …`, and by `make bench`): paper A's 3D pipeline
//! (`pcl_sys::recognize_scene`: NaN removal, region, plane, clusters, then correspondence grouping, ICP and
//! verification per cluster) measured beside PCL's correspondence-grouping tutorial pipeline with its default
//! parameters (`pcl_sys::recognize`, on the whole scene).
//!
//! `milk`: PCL's milk-carton scene; each pipeline's per-stage median wall-clock and CPU time over `--repeat`
//! runs and the pose's distance from the truth (the identity: the model is a crop of the scene): PCL's
//! tutorial, paper A on every point, and paper A on the perception notes' 5 mm voxel grid (the defaults).
//! `rendered`: recall and precision over seeded rendered table-top scenes (`train3d::scenes`) with the models
//! of a model file, with and without objsearch's plane-aligned hypotheses; every false positive and every
//! missed target is described on stderr; `--voxel-leaf`, `--min-inlier-fraction`, `--min-explained-fraction`
//! and `--inlier-distance` replace the model file's values (tune them on seeds disjoint from the reported
//! ones, 1001.. against the reported 1..).

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand};
use nalgebra::{Matrix3, Rotation3, Vector3};
use pcl_sys::{
    recognize, recognize_scene, Model, ModelFile, ModelParams, PointCloud, RecognitionParams,
    SegmentationParams, Stage,
};
use rgbdsim::{Rig, World};

#[derive(Parser)]
#[command(name = "objsearch bench3d", version)]
struct Bench3d {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// PCL's milk scene: both pipelines' stage times and pose errors.
    Milk {
        /// The model (PCL's milk.pcd).
        #[arg(long)]
        model: PathBuf,
        /// The scene (PCL's milk_cartoon_all_small_clorox.pcd).
        #[arg(long)]
        scene: PathBuf,
        /// Runs of each pipeline; medians are reported.
        #[arg(long, default_value_t = 5)]
        repeat: usize,
        /// Leaves PCL's tutorial pipeline out (about 10 s a run): only the segmented pipelines run.
        #[arg(long)]
        no_tutorial: bool,
    },
    /// Recall and precision on rendered table-top scenes with clutter and occlusion.
    Rendered {
        /// The world file whose objects are the targets (their shapes).
        #[arg(long)]
        world: PathBuf,
        /// The model file (objsearch train3d) with a model of each target.
        #[arg(long)]
        models: PathBuf,
        /// Number of scenes.
        #[arg(long, default_value_t = 60)]
        scenes: u64,
        /// Seed of the first scene (the reported seeds are 1..; parameters are tuned on 1001..).
        #[arg(long, default_value_t = 1)]
        first_seed: u64,
        /// A target must show at least this fraction of itself to count in recall.
        #[arg(long, default_value_t = 0.5)]
        min_visible: f64,
        #[command(flatten)]
        overrides: Overrides,
    },
}

/// Values that replace the model file's and the segmentation's for one run of the rendered benchmark (for
/// tuning on seeds disjoint from the reported ones).
#[derive(clap::Args, Clone, Copy)]
struct Overrides {
    /// Voxel edge (m) of the scene's and every model's voxel grid (0: full resolution).
    #[arg(long)]
    voxel_leaf: Option<f32>,
    /// Every model's minimum fraction of its points near the cluster.
    #[arg(long)]
    min_inlier_fraction: Option<f32>,
    /// Every model's minimum fraction of the cluster's points near the model.
    #[arg(long)]
    min_explained_fraction: Option<f32>,
    /// Every model's inlier distance (m).
    #[arg(long)]
    inlier_distance: Option<f32>,
    /// Runs only this row (1: correspondence grouping alone, 2: with plane-aligned hypotheses).
    #[arg(long)]
    row: Option<usize>,
}

fn main() -> ExitCode {
    let result = match Bench3d::parse().command {
        Command::Milk {
            model,
            scene,
            repeat,
            no_tutorial,
        } => milk(&model, &scene, repeat.max(1), !no_tutorial),
        Command::Rendered {
            world,
            models,
            scenes,
            first_seed,
            min_visible,
            overrides,
        } => rendered(&world, &models, scenes, first_seed, min_visible, overrides),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("objsearch-bench3d: {message}");
            ExitCode::FAILURE
        }
    }
}

/// CPU seconds (user + system, all threads) this process has used, from /proc/self/stat (10 ms ticks): on an
/// idle machine a call's wall-clock time is at most its CPU time, whatever else the machine is running now.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the parenthesised command name: state is field 3, utime 14, stime 15.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| {
        fields
            .get(i - 3)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    (ticks(14) + ticks(15)) / 100.0
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

/// Translation (m) and rotation (degrees) between a row-major 4×4 pose and the truth (rotation, translation).
fn pose_error(pose: &[f32; 16], r_true: &Matrix3<f64>, t_true: &Vector3<f64>) -> (f64, f64) {
    let p = pose.map(f64::from);
    let r = Matrix3::new(p[0], p[1], p[2], p[4], p[5], p[6], p[8], p[9], p[10]);
    let t = Vector3::new(p[3], p[7], p[11]);
    let delta = Rotation3::from_matrix(&(r * r_true.transpose()));
    ((t - t_true).norm(), delta.angle().to_degrees())
}

/// One stage's name and the wall-clock and (when measured) CPU seconds of every run.
type StageRuns = (&'static str, Vec<f64>, Option<Vec<f64>>);

/// One pipeline's runs on the milk scene: per stage (segmentation stages first) the wall-clock and CPU time
/// of every run (CPU `None` where the pipeline does not measure it), the whole call's, and the best pose.
struct MilkRow {
    name: &'static str,
    stages: Vec<StageRuns>,
    walls: Vec<f64>,
    cpus: Vec<f64>,
    pose: Option<[f32; 16]>,
    summary: String,
}

impl MilkRow {
    fn new(name: &'static str) -> MilkRow {
        let mut stages: Vec<StageRuns> = Vec::new();
        for s in pcl_sys::SceneStage::ALL {
            stages.push((s.name(), Vec::new(), Some(Vec::new())));
        }
        for s in Stage::ALL {
            stages.push((s.name(), Vec::new(), Some(Vec::new())));
        }
        MilkRow {
            name,
            stages,
            walls: Vec::new(),
            cpus: Vec::new(),
            pose: None,
            summary: String::new(),
        }
    }
}

/// Paper A's pipeline on the milk scene with `model` prepared by `model_params`, `repeat` times.
fn milk_paper_a(
    name: &'static str,
    model: &PointCloud,
    scene: &PointCloud,
    model_params: &ModelParams,
    segmentation: &SegmentationParams,
    repeat: usize,
) -> Result<MilkRow, String> {
    let start = Instant::now();
    let prepared = Model::new(model, model_params).map_err(|e| e.to_string())?;
    let preparation = start.elapsed().as_secs_f64();
    let mut row = MilkRow::new(name);
    let secs = |d: Duration| d.as_secs_f64();
    for run in 0..repeat {
        let start = Instant::now();
        let cpu = cpu_seconds();
        let found =
            recognize_scene(&[&prepared], scene, segmentation).map_err(|e| e.to_string())?;
        row.walls.push(start.elapsed().as_secs_f64());
        row.cpus.push(cpu_seconds() - cpu);
        let times = found
            .segmentation_times
            .iter()
            .zip(&found.segmentation_cpu_times)
            .map(|(w, c)| (secs(w.1), secs(c.1)))
            .chain(
                found
                    .recognition_times
                    .iter()
                    .zip(&found.recognition_cpu_times)
                    .map(|(w, c)| (secs(w.1), secs(c.1))),
            );
        for ((_, walls, cpus), (w, c)) in row.stages.iter_mut().zip(times) {
            walls.push(w);
            cpus.as_mut().expect("measured").push(c);
        }
        if run == 0 {
            row.pose = found.accepted().next().map(|i| i.instance.pose);
            row.summary = format!(
                "{} finite points, {} in the region, {} after the voxel grid, {} on the plane, clusters of {:?} \
                 points, {} accepted; model prepared once in {preparation:.3} s",
                found.finite_points,
                found.region_points,
                found.downsampled_points,
                found.plane_points,
                found.cluster_points,
                found.accepted().count()
            );
        }
    }
    Ok(row)
}

/// PCL's correspondence-grouping tutorial on the whole milk scene, `repeat` times.
fn milk_tutorial(model: &PointCloud, scene: &PointCloud, repeat: usize) -> Result<MilkRow, String> {
    let mut row = MilkRow::new("PCL tutorial");
    for stage in &mut row.stages {
        stage.2 = None;
    }
    let segmentation_stages = pcl_sys::SceneStage::ALL.len();
    for run in 0..repeat {
        let start = Instant::now();
        let cpu = cpu_seconds();
        let found =
            recognize(model, scene, &RecognitionParams::default()).map_err(|e| e.to_string())?;
        row.walls.push(start.elapsed().as_secs_f64());
        row.cpus.push(cpu_seconds() - cpu);
        for (stage, (_, t)) in row.stages[segmentation_stages..]
            .iter_mut()
            .zip(&found.stage_times)
        {
            stage.1.push(t.as_secs_f64());
        }
        if run == 0 {
            row.pose = found.accepted().next().map(|i| i.pose);
            row.summary = format!("the whole scene, {} accepted", found.accepted().count());
        }
    }
    Ok(row)
}

fn milk(
    model_path: &Path,
    scene_path: &Path,
    repeat: usize,
    with_tutorial: bool,
) -> Result<(), String> {
    let read =
        |p: &Path| PointCloud::read_pcd(p).map_err(|e| format!("cannot read {}: {e}", p.display()));
    let (model, scene) = (read(model_path)?, read(scene_path)?);
    println!(
        "bench3d milk: model {} ({} points), scene {} ({} points), {repeat} runs each, {} threads",
        model_path.display(),
        model.len(),
        scene_path.display(),
        scene.len(),
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    let mut rows = Vec::new();
    if with_tutorial {
        rows.push(milk_tutorial(&model, &scene, repeat)?);
    }
    // Paper A's pipeline as first measured (every point of the clusters), then with the perception notes' 5 mm
    // voxel grid of the scene and the model (the defaults; same method, fewer points).
    let full_model = ModelParams {
        voxel_leaf: 0.0,
        ..ModelParams::default()
    };
    let full_scene = SegmentationParams {
        voxel_leaf: 0.0,
        min_cluster_points: 200,
        ..SegmentationParams::default()
    };
    rows.push(milk_paper_a(
        "paper A, every point",
        &model,
        &scene,
        &full_model,
        &full_scene,
        repeat,
    )?);
    rows.push(milk_paper_a(
        "paper A, 5 mm voxels",
        &model,
        &scene,
        &ModelParams::default(),
        &SegmentationParams::default(),
        repeat,
    )?);

    println!("stage medians, wall-clock / CPU seconds (CPU: every thread of the process)");
    print!("  {:<24}", "");
    for row in &rows {
        print!(" {:>22}", row.name);
    }
    println!();
    let cell = |wall: f64, cpu: Option<f64>| match cpu {
        Some(c) => format!("{wall:.3} / {c:.3}"),
        None if wall.is_nan() => "-".to_string(),
        None => format!("{wall:.3} / -"),
    };
    for k in 0..rows[0].stages.len() {
        print!("  {:<24}", rows[0].stages[k].0);
        for row in &rows {
            let (_, walls, cpus) = &row.stages[k];
            print!(
                " {:>22}",
                cell(median(walls.clone()), cpus.clone().map(median))
            );
        }
        println!();
    }
    print!("  {:<24}", "whole call");
    for row in &rows {
        print!(
            " {:>22}",
            cell(median(row.walls.clone()), Some(median(row.cpus.clone())))
        );
    }
    println!();
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "  (load average while measuring: {})",
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    let (r0, t0) = (Matrix3::identity(), Vector3::zeros());
    for row in &rows {
        println!("{}: {}", row.name, row.summary);
        match &row.pose {
            Some(pose) => {
                let (dt, da) = pose_error(pose, &r0, &t0);
                println!(
                    "{}: pose {:.2} mm, {:.3}° from the truth",
                    row.name,
                    dt * 1e3,
                    da
                );
            }
            None => println!("{}: no instance accepted", row.name),
        }
    }
    Ok(())
}

/// Counts of one row of the rendered benchmark.
#[derive(Default)]
struct Score {
    required: usize,
    found_required: usize,
    true_positives: usize,
    false_positives: usize,
    errors_m: Vec<f64>,
    seconds: Vec<f64>,
}

fn rendered(
    world_path: &Path,
    models_path: &Path,
    scenes: u64,
    first_seed: u64,
    min_visible: f64,
    overrides: Overrides,
) -> Result<(), String> {
    let world = World::load(world_path).map_err(|e| e.to_string())?;
    let all = world.scene();
    let file = ModelFile::load(models_path)?;
    let targets: Vec<_> = world
        .objects()
        .iter()
        .filter_map(|o| all.solids.iter().find(|s| s.name == o.name).cloned())
        .collect();
    let rows: Vec<(&str, bool)> = [
        ("paper A (correspondence grouping)", false),
        ("+ plane-aligned hypotheses (objsearch)", true),
    ]
    .into_iter()
    .enumerate()
    .filter(|(k, _)| overrides.row.is_none_or(|r| r == k + 1))
    .map(|(_, row)| row)
    .collect();
    let mut prepared: Vec<Vec<Model>> = Vec::new();
    for &(_, aligned) in &rows {
        let mut models = Vec::new();
        for m in &file.models {
            let mut m = m.clone();
            if !aligned {
                m.params.plane_aligned_hypotheses = 0;
            }
            let p = &mut m.params;
            p.voxel_leaf = overrides.voxel_leaf.unwrap_or(p.voxel_leaf);
            let r = &mut p.recognition;
            r.min_inlier_fraction = overrides
                .min_inlier_fraction
                .unwrap_or(r.min_inlier_fraction);
            r.inlier_distance = overrides.inlier_distance.unwrap_or(r.inlier_distance);
            p.min_explained_fraction = overrides
                .min_explained_fraction
                .unwrap_or(p.min_explained_fraction);
            models.push(m.prepare()?);
        }
        prepared.push(models);
    }
    let names: Vec<&str> = file.models.iter().map(|m| m.instance.as_str()).collect();
    let mut segmentation = SegmentationParams::tabletop_in_base();
    segmentation.voxel_leaf = overrides.voxel_leaf.unwrap_or(segmentation.voxel_leaf);
    let rig = Rig::default();
    let mut scores: Vec<Score> = rows.iter().map(|_| Score::default()).collect();
    for seed in first_seed..first_seed + scenes {
        let scene = train3d::scenes::table_scene(&targets, &rig, seed);
        let cloud = PointCloud::new(
            scene.xyz_base.clone(),
            None,
            scene.width as u32,
            scene.height as u32,
        )
        .map_err(|e| e.to_string())?;
        for (row, models) in prepared.iter().enumerate() {
            let refs: Vec<&Model> = models.iter().collect();
            let start = Instant::now();
            let found = recognize_scene(&refs, &cloud, &segmentation).map_err(|e| e.to_string())?;
            let score = &mut scores[row];
            score.seconds.push(start.elapsed().as_secs_f64());
            eprintln!(
                "objsearch-bench3d: scene {seed}, {}: clusters of {:?} points, {} accepted, {:.2} s",
                rows[row].0,
                found.cluster_points,
                found.accepted().count(),
                start.elapsed().as_secs_f64()
            );
            let mut matched = vec![false; scene.targets.len()];
            for i in found.accepted() {
                let t = Vector3::new(
                    f64::from(i.instance.pose[3]),
                    f64::from(i.instance.pose[7]),
                    f64::from(i.instance.pose[11]),
                );
                let hit = scene.targets.iter().enumerate().find(|(k, truth)| {
                    !matched[*k]
                        && truth.name == names[i.model]
                        && (truth.pose_in_base.translation.vector - t).norm() < 0.05
                });
                match hit {
                    Some((k, truth)) => {
                        matched[k] = true;
                        score.true_positives += 1;
                        score
                            .errors_m
                            .push((truth.pose_in_base.translation.vector - t).norm());
                    }
                    None => {
                        score.false_positives += 1;
                        let nearest = scene
                            .targets
                            .iter()
                            .map(|truth| {
                                (
                                    (truth.pose_in_base.translation.vector - t).norm(),
                                    truth.name.as_str(),
                                )
                            })
                            .min_by(|a, b| a.0.total_cmp(&b.0));
                        eprintln!(
                            "objsearch-bench3d: scene {seed}, {}: false {} in cluster {} ({} points): inliers \
                             {:.2}, explained {:.2}, {} correspondences; nearest target {:?}",
                            rows[row].0,
                            names[i.model],
                            i.cluster,
                            found.cluster_points[i.cluster],
                            i.instance.inlier_fraction,
                            i.explained_fraction,
                            i.instance.correspondences,
                            nearest
                        );
                    }
                }
            }
            for (k, truth) in scene.targets.iter().enumerate() {
                if truth.visible_fraction >= min_visible {
                    score.required += 1;
                    score.found_required += usize::from(matched[k]);
                }
                if !matched[k] {
                    let position = truth.pose_in_base.translation.vector;
                    let best = found
                        .instances
                        .iter()
                        .filter(|i| names[i.model] == truth.name)
                        .map(|i| {
                            let t = Vector3::new(
                                f64::from(i.instance.pose[3]),
                                f64::from(i.instance.pose[7]),
                                f64::from(i.instance.pose[11]),
                            );
                            ((t - position).norm(), i)
                        })
                        .min_by(|a, b| a.0.total_cmp(&b.0));
                    eprintln!(
                        "objsearch-bench3d: scene {seed}, {}: missed {} ({:.0} % visible, at {:.2} m); nearest \
                         hypothesis: {}",
                        rows[row].0,
                        truth.name,
                        truth.visible_fraction * 100.0,
                        position.norm(),
                        best.map_or("none".to_string(), |(d, i)| format!(
                            "{:.3} m off in cluster {} ({} points), inliers {:.2}, explained {:.2}, accepted {}",
                            d,
                            i.cluster,
                            found.cluster_points[i.cluster],
                            i.instance.inlier_fraction,
                            i.explained_fraction,
                            i.instance.accepted
                        ))
                    );
                }
            }
        }
    }
    println!(
        "bench3d rendered: {scenes} scenes (seeds {first_seed}..{}), targets {}, counted in recall when at least \
         {:.0} % visible, correct within 5 cm",
        first_seed + scenes - 1,
        names.join(", "),
        min_visible * 100.0
    );
    println!(
        "  {:<40} {:>7} {:>9} {:>5} {:>5} {:>9} {:>9}",
        "pipeline", "recall", "precision", "TP", "FP", "err (mm)", "time (s)"
    );
    for ((name, _), s) in rows.iter().zip(&scores) {
        let recall = s.found_required as f64 / s.required.max(1) as f64;
        let precision =
            s.true_positives as f64 / (s.true_positives + s.false_positives).max(1) as f64;
        println!(
            "  {:<40} {:>7.3} {:>9.3} {:>5} {:>5} {:>9.1} {:>9.3}",
            name,
            recall,
            precision,
            s.true_positives,
            s.false_positives,
            median(s.errors_m.clone()) * 1e3,
            median(s.seconds.clone())
        );
        println!(
            "    ({} of {} sufficiently visible targets found; error and time are medians)",
            s.found_required, s.required
        );
    }
    Ok(())
}
