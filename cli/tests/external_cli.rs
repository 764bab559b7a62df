//! `objsearch NAME ARGS` for a NAME that is not built in: runs `objsearch-NAME ARGS` from PATH (git-style),
//! passing its exit status through, or says which program is missing, where it looked and how to build it.

use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::{Command, Output};

fn objsearch(args: &[&str], path: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_objsearch"))
        .args(args)
        .env("PATH", path)
        .output()
        .unwrap()
}

#[test]
fn runs_objsearch_name_from_path_with_the_arguments_and_its_exit_status() {
    let dir = tempfile::tempdir().unwrap();
    let helper = dir.path().join("objsearch-echo-args");
    std::fs::write(&helper, "#!/bin/sh\necho \"args: $*\"\nexit 7\n").unwrap();
    std::fs::set_permissions(&helper, std::fs::Permissions::from_mode(0o755)).unwrap();
    let out = objsearch(&["echo-args", "--model", "a b", "-x"], dir.path());
    assert_eq!(out.status.code(), Some(7));
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        "args: --model a b -x\n"
    );
}

#[test]
fn a_missing_program_is_named_with_where_it_was_looked_for_and_how_to_build_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = objsearch(&["no-such-tool", "--flag"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let beside =
        Path::new(env!("CARGO_BIN_EXE_objsearch")).with_file_name("objsearch-no-such-tool");
    assert!(
        stderr.contains("'no-such-tool' is not an objsearch command")
            && stderr.contains("no program objsearch-no-such-tool"),
        "{stderr}"
    );
    assert!(stderr.contains(&beside.display().to_string()), "{stderr}");
    assert!(
        stderr.contains("on PATH") && stderr.contains("make build"),
        "{stderr}"
    );
}

#[test]
fn perceive3d_is_listed_and_its_arguments_go_to_the_helper() {
    let dir = tempfile::tempdir().unwrap();
    let help = objsearch(&["--help"], dir.path());
    assert!(String::from_utf8_lossy(&help.stdout).contains("perceive3d"));
    // Without objsearch-perceive3d beside objsearch (a plain `cargo test -p objsearch`), from PATH.
    let beside = Path::new(env!("CARGO_BIN_EXE_objsearch")).with_file_name("objsearch-perceive3d");
    if !beside.exists() {
        let helper = dir.path().join("objsearch-perceive3d");
        std::fs::write(&helper, "#!/bin/sh\necho \"perceive3d: $*\"\n").unwrap();
        std::fs::set_permissions(&helper, std::fs::Permissions::from_mode(0o755)).unwrap();
        let out = objsearch(&["perceive3d", "--help", "--repeat", "2"], dir.path());
        assert!(out.status.success());
        assert_eq!(
            String::from_utf8_lossy(&out.stdout),
            "perceive3d: --help --repeat 2\n"
        );
        std::fs::remove_file(&helper).unwrap();
        let out = objsearch(&["perceive3d", "--model", "m.pcd"], dir.path());
        assert_eq!(out.status.code(), Some(1));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains("runs the program objsearch-perceive3d, which is not built")
                && stderr.contains(&beside.display().to_string())
                && stderr.contains("make build"),
            "{stderr}"
        );
    } else {
        let out = objsearch(&["perceive3d", "--help"], dir.path());
        assert!(out.status.success());
        assert!(String::from_utf8_lossy(&out.stdout).contains("--model"));
    }
}
