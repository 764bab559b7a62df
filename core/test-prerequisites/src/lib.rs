//! Test prerequisites from outside the repository: `../shared` data, the ProbLog 2.3.0 venv, opencv-doc's photos.
//!
//! Under `make test` (which sets `OBJSEARCH_REQUIRE_PREREQUISITES=1`) and whenever `CI` is set, a missing
//! prerequisite is a test failure whose message names what is missing and how to get it. Elsewhere (a bare
//! `cargo test -p <crate>` on a machine without the data) the test prints a `SKIP` line on stderr and passes, and
//! the test binary ends with one line counting its skips, so a skip is never silent.

use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Once;

/// The variable `make test` sets to turn every missing prerequisite into a failure.
pub const STRICT_VAR: &str = "OBJSEARCH_REQUIRE_PREREQUISITES";

static SKIPS: AtomicUsize = AtomicUsize::new(0);
static SUMMARY: Once = Once::new();

/// Whether a missing prerequisite fails the test: `CI` set (to anything but `false` or `0`), or [`STRICT_VAR`] set.
pub fn strict() -> bool {
    let set = |var: &str| {
        std::env::var_os(var)
            .map(|v| !(v.is_empty() || v == "0" || v == "false"))
            .unwrap_or(false)
    };
    set("CI") || set(STRICT_VAR)
}

/// Checks one prerequisite of `test`: `true` when `present`. When it is absent, panics (strict mode) or prints a
/// `SKIP` line and returns `false`. `what` names the missing thing, `how` says how to get it.
pub fn require(test: &str, present: bool, what: &str, how: &str) -> bool {
    if present {
        return true;
    }
    if strict() {
        panic!("{test}: missing prerequisite: {what} ({how})");
    }
    SKIPS.fetch_add(1, Ordering::SeqCst);
    SUMMARY.call_once(|| {
        // SAFETY: `print_summary` is an `extern "C" fn()` that only writes to stderr.
        unsafe { libc::atexit(print_summary) };
    });
    // Straight to the stream, so the line shows even though the harness captures output.
    let _ = writeln!(std::io::stderr(), "SKIP {test}: missing {what} ({how})");
    false
}

/// The file or folder at `path`, or `None` when it is absent and the test may skip (see [`require`]).
pub fn require_path(test: &str, path: &Path, how: &str) -> Option<PathBuf> {
    let present = path.exists();
    require(test, present, &path.display().to_string(), how).then(|| path.to_path_buf())
}

/// The value of the environment variable `var`, or `None` when it is unset (or empty) and the test may skip.
pub fn require_env(test: &str, var: &str, how: &str) -> Option<OsString> {
    let value = std::env::var_os(var).filter(|v| !v.is_empty());
    require(
        test,
        value.is_some(),
        &format!("environment variable {var}"),
        how,
    )
    .then(|| value.unwrap())
}

/// How many tests of this binary skipped so far.
pub fn skipped() -> usize {
    SKIPS.load(Ordering::SeqCst)
}

extern "C" fn print_summary() {
    let n = skipped();
    let _ = writeln!(
        std::io::stderr(),
        "test-prerequisites: {n} test(s) SKIPPED for missing prerequisites (`make test`, or CI=1, makes them failures)"
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_present_prerequisite_passes_and_counts_nothing() {
        let before = skipped();
        assert!(require("t", true, "x", "y"));
        assert_eq!(skipped(), before);
    }

    #[test]
    fn a_missing_prerequisite_fails_in_strict_mode_and_is_counted_otherwise() {
        let missing = Path::new("/nonexistent/objsearch-prerequisite");
        if strict() {
            let r = std::panic::catch_unwind(|| require_path("t", missing, "how"));
            let msg = r.unwrap_err();
            let msg = msg.downcast_ref::<String>().unwrap();
            assert!(msg.contains("/nonexistent/objsearch-prerequisite"), "{msg}");
            assert!(msg.contains("missing prerequisite"), "{msg}");
        } else {
            let before = skipped();
            assert!(require_path("t", missing, "how").is_none());
            assert!(skipped() > before);
        }
    }
}
