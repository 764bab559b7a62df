//! Subcommands that are separate executables, git-style: `objsearch NAME ARGS` runs `objsearch-NAME ARGS`,
//! found beside the running `objsearch` or else on PATH, in place of this process (its exit status is the
//! command's). This is how subcommands over C++ libraries (PCL, OpenCV, octomap) run without `objsearch`
//! itself linking any C++.

use std::ffi::OsString;
use std::os::unix::process::CommandExt;
use std::path::PathBuf;
use std::process::Command;

/// Replaces this process by `objsearch-NAME` with `args`; returns only the error message when the program
/// is missing (naming it, where it was looked for and how to build it) or cannot be started. `listed`: NAME is
/// one of the subcommands `objsearch --help` lists (else an unknown NAME may simply be a typo).
pub fn exec(name: &str, args: &[OsString], listed: bool) -> String {
    let program = format!("objsearch-{name}");
    let beside = std::env::current_exe()
        .ok()
        .and_then(|me| Some(me.parent()?.join(&program)));
    let on_path: Vec<PathBuf> = std::env::var_os("PATH")
        .map(|path| {
            std::env::split_paths(&path)
                .map(|dir| dir.join(&program))
                .collect()
        })
        .unwrap_or_default();
    let Some(found) = beside.iter().chain(&on_path).find(|p| p.is_file()) else {
        let looked = match &beside {
            Some(p) => format!("looked for {} and on PATH", p.display()),
            None => "looked on PATH".to_string(),
        };
        return if listed {
            format!(
                "`objsearch {name}` runs the program {program}, which is not built ({looked}); \
                 build it with `make build` (or cargo build --release -p {program})"
            )
        } else {
            format!(
                "'{name}' is not an objsearch command (see objsearch --help), and there is no program \
                 {program} ({looked}); `make build` builds every objsearch-* program of the workspace"
            )
        };
    };
    let error = Command::new(found).args(args).exec();
    format!("cannot run {}: {error}", found.display())
}
