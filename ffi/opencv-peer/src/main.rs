//! `orb-peer MODEL SCENE [FEATURES]`: OpenCV's ORB (FAST + steered BRIEF over an 8-level pyramid), brute-force
//! Hamming matching with cross-check and `findHomography` with RANSAC (3 px), the pipeline OpenCV's tutorials and
//! find_object_2d use. Prints one JSON object on stdout (keypoints, matches as point pairs, inlier flags, the
//! homography, per-stage milliseconds, image decoding excluded) that `objsearch bench vision2d` reads and scores exactly like its own
//! pipeline. Lives outside the default workspace members so that `objsearch` stays free of C++.

use opencv::core::{no_array, DMatch, KeyPoint, Mat, Point2f, Vector, NORM_HAMMING};
use opencv::prelude::*;
use opencv::{calib3d, features2d, imgcodecs};
use std::process::ExitCode;
use std::time::Instant;
use vision2d::PeerReport;

fn read_gray(path: &str) -> Result<Mat, String> {
    let image =
        imgcodecs::imread(path, imgcodecs::IMREAD_GRAYSCALE).map_err(|e| format!("{path}: {e}"))?;
    if image.empty() {
        return Err(format!("{path}: OpenCV cannot read this image"));
    }
    Ok(image)
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

fn run(model_path: &str, scene_path: &str, features: i32) -> Result<PeerReport, String> {
    let cv = |e: opencv::Error| e.to_string();
    let model = read_gray(model_path)?;
    let scene = read_gray(scene_path)?;

    let mut orb = features2d::ORB::create(
        features,
        1.2,
        8,
        31,
        0,
        2,
        features2d::ORB_ScoreType::HARRIS_SCORE,
        31,
        20,
    )
    .map_err(cv)?;
    let (mut model_kp, mut scene_kp) = (Vector::<KeyPoint>::new(), Vector::<KeyPoint>::new());
    let (mut model_desc, mut scene_desc) = (Mat::default(), Mat::default());
    let start = Instant::now();
    orb.detect_and_compute(&model, &no_array(), &mut model_kp, &mut model_desc, false)
        .map_err(cv)?;
    let model_ms = ms(start);
    let start = Instant::now();
    orb.detect_and_compute(&scene, &no_array(), &mut scene_kp, &mut scene_desc, false)
        .map_err(cv)?;
    let scene_ms = ms(start);

    let start = Instant::now();
    let matcher = features2d::BFMatcher::new(NORM_HAMMING, true).map_err(cv)?;
    let mut dmatches = Vector::<DMatch>::new();
    matcher
        .train_match(&model_desc, &scene_desc, &mut dmatches, &no_array())
        .map_err(cv)?;
    let match_ms = ms(start);

    let mut matches = Vec::with_capacity(dmatches.len());
    let (mut src, mut dst) = (Vector::<Point2f>::new(), Vector::<Point2f>::new());
    for m in dmatches.iter() {
        let a = model_kp.get(m.query_idx as usize).map_err(cv)?.pt();
        let b = scene_kp.get(m.train_idx as usize).map_err(cv)?.pt();
        matches.push([a.x as f64, a.y as f64, b.x as f64, b.y as f64]);
        src.push(a);
        dst.push(b);
    }

    let start = Instant::now();
    let mut inliers = vec![false; matches.len()];
    let mut homography = None;
    if matches.len() >= 4 {
        let mut mask = Mat::default();
        let h =
            calib3d::find_homography_ext(&src, &dst, calib3d::RANSAC, 3.0, &mut mask, 2000, 0.995)
                .map_err(cv)?;
        if !h.empty() {
            let mut flat = [0.0; 9];
            for (i, v) in flat.iter_mut().enumerate() {
                *v = *h.at_2d::<f64>((i / 3) as i32, (i % 3) as i32).map_err(cv)?;
            }
            homography = Some(flat);
            for (i, flag) in inliers.iter_mut().enumerate() {
                *flag = *mask.at::<u8>(i as i32).map_err(cv)? != 0;
            }
        }
    }
    let ransac_ms = ms(start);

    Ok(PeerReport {
        model_keypoints: model_kp.len(),
        scene_keypoints: scene_kp.len(),
        matches,
        inliers,
        homography,
        model_ms,
        scene_ms,
        match_ms,
        ransac_ms,
    })
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 || args.len() > 3 {
        eprintln!("usage: orb-peer MODEL SCENE [FEATURES (default 1000)]");
        return ExitCode::FAILURE;
    }
    let features = match args.get(2).map(|s| s.parse::<i32>()) {
        None => 1000,
        Some(Ok(n)) if n > 0 => n,
        Some(_) => {
            eprintln!(
                "orb-peer: FEATURES must be a positive integer, got {}",
                args[2]
            );
            return ExitCode::FAILURE;
        }
    };
    match run(&args[0], &args[1], features) {
        Ok(report) => {
            println!(
                "{}",
                serde_json::to_string(&report).expect("the report serialises")
            );
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("orb-peer: {message}");
            ExitCode::FAILURE
        }
    }
}
