//! `detection_replay`: publishes the objsearch_msgs/DetectionArray messages of a script file, in order, on
//! `detections` (latched, so a late subscriber still gets the last one): a stand-in detector for tests and demos.
//!
//! Usage: `detection_replay SCRIPT.yaml [_rate:=1.0] [_loop:=false]`. `~rate` is messages per second; with
//! `~loop` the script repeats, otherwise the node keeps the last message latched until shut down.
//! The script format is described in `script.rs`; a bad script is reported before contacting ROS.

mod script;

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("detection_replay: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let positional: Vec<String> = rosrust::args().into_iter().skip(1).collect();
    let path = match positional.as_slice() {
        [one] => PathBuf::from(one),
        _ => {
            return Err(format!(
                "usage: detection_replay SCRIPT.yaml [_rate:=1.0] [_loop:=false] (got {} positional arguments)",
                positional.len()
            ))
        }
    };
    let messages = script::load(&path)?;

    rosrust::try_init("detection_replay")
        .map_err(|e| format!("cannot reach the ROS master: {e}"))?;
    let rate_hz = rosrust::param("~rate")
        .and_then(|p| p.get::<f64>().ok())
        .unwrap_or(1.0);
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(format!("~rate must be a positive number, got {rate_hz}"));
    }
    let repeat = rosrust::param("~loop")
        .and_then(|p| p.get::<bool>().ok())
        .unwrap_or(false);

    let mut publisher = rosrust::publish("detections", 10)
        .map_err(|e| format!("cannot advertise detections: {e}"))?;
    publisher.set_latching(true);
    let rate = rosrust::rate(rate_hz);
    'replay: loop {
        for message in &messages {
            if !rosrust::is_ok() {
                break 'replay;
            }
            publisher
                .send(message.clone())
                .map_err(|e| format!("cannot publish detections: {e}"))?;
            rate.sleep();
        }
        if !repeat {
            rosrust::ros_info!(
                "detection_replay: {} arrays from {} published",
                messages.len(),
                path.display()
            );
            rosrust::spin();
            break;
        }
    }
    Ok(())
}
