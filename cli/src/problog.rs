//! `objsearch problog FILE.pl`: prints what ProbLog 2.3.0's `problog FILE.pl` prints
//! ([`problog::file::run_file`]).

use std::path::Path;

/// Runs the engine on `file` and prints the query results, or returns the error message.
pub fn run(file: &Path) -> Result<(), String> {
    print!("{}", problog::file::run_file(file)?);
    Ok(())
}
