//! `objsearch problog FILE.pl`: prints what ProbLog 2.3.0's `problog FILE.pl` prints.

use std::path::Path;

/// Stack size for the inference thread: grounding and BDD operations recurse (with on-demand
/// stack growth as a safety net); a large stack keeps deep programs fast.
const STACK_BYTES: usize = 1 << 30;

/// Runs the engine on `file` and prints the query results, or returns the error message
/// (`file:line:col: message` for errors with a position).
pub fn run(file: &Path) -> Result<(), String> {
    let src = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let name = file.display().to_string();
    let out = std::thread::Builder::new()
        .stack_size(STACK_BYTES)
        .spawn(move || -> Result<String, String> {
            let describe = |e: problog::Error| describe(&name, &e);
            let mut engine = problog::Engine::from_source(&src).map_err(describe)?;
            let rows = engine.query_all().map_err(describe)?;
            // The process ends right after printing: skip freeing the ground program and tables.
            std::mem::forget(engine);
            Ok(problog::output::format_results(&rows))
        })
        .map_err(|e| format!("cannot start the inference thread: {e}"))?
        .join()
        .map_err(|_| "internal error: the inference thread panicked".to_string())??;
    print!("{out}");
    Ok(())
}

fn describe(file: &str, e: &problog::Error) -> String {
    match e {
        problog::Error::Syntax { .. } | problog::Error::Clause { .. } => format!("{file}:{e}"),
        problog::Error::Grounding(m)
        | problog::Error::Probability(m)
        | problog::Error::InconsistentEvidence(m)
            if m.starts_with(|c: char| c.is_ascii_digit()) =>
        {
            format!("{file}:{e}")
        }
        _ => format!("{file}: {e}"),
    }
}
