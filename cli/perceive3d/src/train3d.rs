//! `objsearch-train3d` (run as `objsearch train3d …`): writes the model file of 3D recognition
//! (`pcl_sys::ModelFile`). Every object of a world file becomes a model merged from noise-free views rendered
//! around it (`train3d::views`: the shapes rgbd_sim draws), recognised with `ModelParams::rendered()`; every
//! `--scan NAME=FILE.pcd` (a real scan such as PCL's milk carton) becomes a model with PCL's tutorial
//! parameters. A separate executable because reading PCD files links PCL.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use pcl_sys::{ModelFile, ModelParams, ObjectModel, PointCloud};
use rgbdsim::World;
use train3d::views::{object_model, ViewRing};

/// Trains the 3D recogniser's models: one per object of the world file, one per scan.
#[derive(Parser)]
#[command(name = "objsearch train3d", version)]
struct Train3d {
    /// The world file (maps/*.world.yaml) whose objects are rendered.
    #[arg(long)]
    world: Option<PathBuf>,
    /// A real scan as a model, NAME=FILE.pcd (in metres); repeatable.
    #[arg(long = "scan", value_name = "NAME=FILE")]
    scans: Vec<String>,
    /// The class of an instance, INSTANCE=CLASS (as the knowledge base has it); repeatable.
    #[arg(long = "class", value_name = "INSTANCE=CLASS")]
    classes: Vec<String>,
    /// Views per elevation around each rendered object.
    #[arg(long, default_value_t = ViewRing::default().azimuths)]
    azimuths: usize,
    /// The model file to write (JSON).
    #[arg(long)]
    out: PathBuf,
}

fn pair<'a>(flag: &str, text: &'a str) -> Result<(&'a str, &'a str), String> {
    text.split_once('=')
        .filter(|(a, b)| !a.is_empty() && !b.is_empty())
        .ok_or_else(|| format!("--{flag} {text:?} is not NAME=VALUE"))
}

fn run(cli: &Train3d) -> Result<(), String> {
    let mut classes = Vec::new();
    for c in &cli.classes {
        classes.push(pair("class", c)?);
    }
    let class_of = |name: &str| {
        classes
            .iter()
            .find(|(i, _)| *i == name)
            .map_or_else(String::new, |(_, c)| c.to_string())
    };
    let mut file = ModelFile::default();
    if let Some(world_path) = &cli.world {
        let world = World::load(world_path).map_err(|e| e.to_string())?;
        let scene = world.scene();
        let ring = ViewRing {
            azimuths: cli.azimuths,
            ..ViewRing::default()
        };
        for o in world.objects() {
            let solid = scene
                .solids
                .iter()
                .find(|s| s.name == o.name)
                .ok_or_else(|| format!("the world's scene has no solid {}", o.name))?;
            let points = object_model(solid, &ring);
            eprintln!("objsearch-train3d: {}: {} points", o.name, points.len());
            file.models.push(ObjectModel {
                instance: o.name.clone(),
                class: class_of(&o.name),
                source: format!(
                    "rendered from {}, {} views, {} mm voxels",
                    world_path.display(),
                    ring.azimuths * ring.elevations_deg.len(),
                    ring.voxel * 1000.0
                ),
                params: ModelParams::rendered(),
                points,
            });
        }
    }
    for scan in &cli.scans {
        let (name, path) = pair("scan", scan)?;
        let cloud = PointCloud::read_pcd(path).map_err(|e| format!("--scan {name}: {e}"))?;
        let points: Vec<[f32; 3]> = cloud
            .points()
            .filter(|p| p.iter().all(|c| c.is_finite()))
            .collect();
        eprintln!(
            "objsearch-train3d: {name}: {} points (scan {path})",
            points.len()
        );
        file.models.push(ObjectModel {
            instance: name.to_string(),
            class: class_of(name),
            source: format!("scan {path}"),
            params: ModelParams::default(),
            points,
        });
    }
    if file.models.is_empty() {
        return Err("nothing to train: give --world and/or --scan".into());
    }
    for m in &file.models {
        m.prepare()?;
    }
    file.save(&cli.out)?;
    eprintln!(
        "objsearch-train3d: wrote {} models to {}",
        file.models.len(),
        cli.out.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    match run(&Train3d::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("objsearch-train3d: {message}");
            ExitCode::FAILURE
        }
    }
}
