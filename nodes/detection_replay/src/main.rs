//! `detection_replay`: publishes the objsearch_msgs/DetectionArray messages of a script file, in order, on
//! `detections` (latched, so a late subscriber still gets the last one): a stand-in detector for tests and demos.
//!
//! Usage: `detection_replay SCRIPT.yaml [_rate:=1.0] [_loop:=false]`. `~rate` is messages per second; with
//! `~loop` the script repeats, otherwise the node keeps the last message latched until shut down.
//! The script format is described in `script.rs`; a bad script is reported before contacting ROS.

mod script;

use std::process::ExitCode;

fn main() -> ExitCode {
    node_support::run("detection_replay", run)
}

fn run() -> Result<(), String> {
    let path = node_support::one_file_argument(
        "detection_replay SCRIPT.yaml [_rate:=1.0] [_loop:=false]",
    )?;
    let messages = script::load(&path)?;

    node_support::init("detection_replay")?;
    let rate_hz = node_support::positive("~rate", 1.0)?;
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
