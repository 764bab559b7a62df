//! What every objsearch ROS node shares, so that each node's `main.rs` holds only its topics and conversions.

use std::path::PathBuf;
use std::process::ExitCode;

/// Runs a node's body: on failure prints `<name>: <message>` on stderr and exits with status 1 (roslaunch
/// shows it; `required="true"` nodes then bring the launch down).
pub fn run(name: &str, body: impl FnOnce() -> Result<(), String>) -> ExitCode {
    match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{name}: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The node's single positional argument (a file), ROS remappings (`name:=value`, which roslaunch appends)
/// left out; anything else is an error showing `usage`.
pub fn one_file_argument(usage: &str) -> Result<PathBuf, String> {
    let positional: Vec<String> = rosrust::args().into_iter().skip(1).collect();
    match positional.as_slice() {
        [one] => Ok(PathBuf::from(one)),
        _ => Err(format!(
            "usage: {usage} (got {} positional arguments)",
            positional.len()
        )),
    }
}

/// A numeric parameter (`default` when it is not set); a value that is not a number is an error naming it.
pub fn number(name: &str, default: f64) -> Result<f64, String> {
    match rosrust::param(name) {
        Some(p) if p.exists().unwrap_or(false) => p
            .get::<f64>()
            .map_err(|e| format!("parameter {name} must be a number: {e}")),
        _ => Ok(default),
    }
}

/// A numeric parameter that must be finite and positive.
pub fn positive(name: &str, default: f64) -> Result<f64, String> {
    let v = number(name, default)?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!(
            "parameter {name} must be a positive number, got {v}"
        ))
    }
}

/// A string parameter, `default` when it is not set.
pub fn string(name: &str, default: &str) -> String {
    rosrust::param(name)
        .and_then(|p| p.get::<String>().ok())
        .unwrap_or_else(|| default.to_string())
}
