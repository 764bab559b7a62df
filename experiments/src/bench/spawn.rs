//! The cost of starting a program: wall time from spawn to exit and the child's peak memory (max RSS, from
//! `wait4`'s resource usage), median of several runs. `bench problog` measures `objsearch --version` beside
//! ProbLog's `problog --version` with it.
//!
//! Linux counts in a process's max RSS the memory it had before `exec`. A child started by `posix_spawn`
//! (vfork, what `std::process::Command` uses by default) runs in its parent's memory until `exec`, so its max
//! RSS would be at least the parent's peak; the child is therefore forked (`pre_exec` makes `Command` fork),
//! which copies only the parent's anonymous pages, and [`measure`] should run before the caller has allocated
//! much (its own anonymous memory is a floor under every figure).

use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

/// The median start-up cost of a program over some runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Startup {
    /// Median wall-clock milliseconds from spawning the process to its exit.
    pub wall_ms: f64,
    /// Median peak resident set size of the process, MB (10^6 bytes).
    pub max_rss_mb: f64,
    /// How many runs the medians are over.
    pub runs: usize,
}

/// Runs `program args` `runs` times (stdin, stdout and stderr to /dev/null) and returns the medians of its
/// wall time and max RSS; fails naming the program if it cannot be started or exits unsuccessfully.
pub fn measure(program: &Path, args: &[&str], runs: usize) -> Result<Startup, String> {
    let name = || format!("{} {}", program.display(), args.join(" "));
    let mut walls = Vec::with_capacity(runs);
    let mut rss = Vec::with_capacity(runs);
    for _ in 0..runs.max(1) {
        let mut command = Command::new(program);
        command
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        // SAFETY: the hook does nothing (async-signal-safe); it only makes `Command` fork rather than vfork.
        unsafe { command.pre_exec(|| Ok(())) };
        let start = Instant::now();
        let child = command
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", name()))?;
        let (status, max_rss_kb) = wait4(child.id())?;
        walls.push(start.elapsed().as_secs_f64() * 1e3);
        if !libc::WIFEXITED(status) || libc::WEXITSTATUS(status) != 0 {
            return Err(format!("{} failed (wait status {status})", name()));
        }
        rss.push(max_rss_kb as f64 * 1024.0 / 1e6);
    }
    Ok(Startup {
        wall_ms: median(walls),
        max_rss_mb: median(rss),
        runs: runs.max(1),
    })
}

/// Waits for the child `pid` and returns its wait status and max RSS (KiB, Linux's unit of `ru_maxrss`).
fn wait4(pid: u32) -> Result<(i32, i64), String> {
    let mut status = 0;
    // SAFETY: an all-zero rusage is a valid value of the plain C struct; wait4 only writes into the two
    // out-pointers, which point at live locals.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = pid as libc::pid_t;
    let got = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    if got != pid {
        return Err(format!(
            "wait4 on process {pid} failed: {}",
            std::io::Error::last_os_error()
        ));
    }
    Ok((status, usage.ru_maxrss))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measures_a_program_and_names_one_that_fails() {
        let ok = measure(Path::new("/bin/true"), &[], 3).unwrap();
        assert_eq!(ok.runs, 3);
        assert!(ok.wall_ms > 0.0 && ok.max_rss_mb > 0.0, "{ok:?}");
        // A process that fills 60 MB has a max RSS of at least that, /bin/true far less.
        let big = measure(
            Path::new("/usr/bin/python3"),
            &["-c", "b = b'x' * 60_000_000"],
            1,
        )
        .unwrap();
        assert!(big.max_rss_mb >= 60.0, "{big:?}");
        assert!(ok.max_rss_mb < 0.1 * big.max_rss_mb, "{ok:?} {big:?}");
        let err = measure(Path::new("/bin/false"), &[], 1).unwrap_err();
        assert!(
            err.contains("/bin/false") && err.contains("failed"),
            "{err}"
        );
        let err = measure(Path::new("/nonexistent/program"), &["--version"], 1).unwrap_err();
        assert!(
            err.contains("cannot start /nonexistent/program --version"),
            "{err}"
        );
    }
}
