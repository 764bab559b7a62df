//! `problog FILE.pl` as a function: the output text of a program file, or its error message in ProbLog's
//! `file:line:col: message` form.

use crate::{output, Engine, Error};
use std::path::Path;

/// Stack size for the inference thread: grounding and BDD operations recurse (with on-demand stack growth as
/// a safety net); a large stack keeps deep programs fast.
const STACK_BYTES: usize = 1 << 30;

/// Reads, grounds and evaluates the program in `file` on a thread with a large stack and returns what
/// `problog FILE.pl` prints, or the error message prefixed with the file (`file:line:col: message` for errors
/// with a position). Meant for a process that ends after printing: the engine's memory is not freed.
pub fn run_file(file: &Path) -> Result<String, String> {
    let name = file.display().to_string();
    let path = file.to_path_buf();
    std::thread::Builder::new()
        .stack_size(STACK_BYTES)
        .spawn(move || -> Result<String, String> {
            let describe = |e: Error| describe(&name, &e);
            let program = crate::program::Program::from_file(&path).map_err(describe)?;
            let mut engine = Engine::new(program).map_err(describe)?;
            let rows = engine.query_all().map_err(describe)?;
            // The process ends right after printing: skip freeing the ground program and tables.
            std::mem::forget(engine);
            Ok(output::format_results(&rows))
        })
        .map_err(|e| format!("cannot start the inference thread: {e}"))?
        .join()
        .map_err(|_| "internal error: the inference thread panicked".to_string())?
}

/// `e` prefixed with the file name: `file:line:col: message` when the message starts with a position.
fn describe(file: &str, e: &Error) -> String {
    match e {
        Error::InFile { .. } => e.to_string(),
        Error::Syntax { .. } | Error::Clause { .. } => format!("{file}:{e}"),
        Error::Grounding(m) | Error::Probability(m) | Error::InconsistentEvidence(m)
            if m.starts_with(|c: char| c.is_ascii_digit()) =>
        {
            format!("{file}:{e}")
        }
        _ => format!("{file}: {e}"),
    }
}
