//! Helpers shared by the workspace-level integration tests in `tests/tests/`.

#![deny(missing_docs)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The `gdisph` binary of this build profile, next to the test executable in the target
/// directory. Cargo only hands `CARGO_BIN_EXE_*` to tests of the binary's own package, so the
/// first call per test process runs `cargo build` for it (a no-op when it is up to date), which
/// also guarantees the tests never run a stale binary.
pub fn gdisph_binary() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT.get_or_init(build_gdisph).clone()
}

fn build_gdisph() -> PathBuf {
    let mut dir = std::env::current_exe().expect("test executable path");
    dir.pop();
    if dir.ends_with("deps") {
        dir.pop();
    }
    let profile = dir.file_name().and_then(|p| p.to_str()).unwrap_or("debug").to_owned();
    let mut cmd = Command::new(env!("CARGO"));
    cmd.args(["build", "--quiet", "-p", "gdisph", "--bin", "gdisph"]).current_dir(workspace_root());
    if profile != "debug" {
        cmd.args(["--profile", &profile]);
    }
    let status = cmd.status().expect("cargo build of gdisph");
    assert!(status.success(), "building gdisph failed");
    dir.join(format!("gdisph{}", std::env::consts::EXE_SUFFIX))
}

/// Runs `gdisph` with `args` and returns its output.
pub fn gdisph(args: &[&str]) -> Output {
    Command::new(gdisph_binary()).args(args).output().expect("running gdisph")
}

/// The workspace root (parent of this package).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf()
}

/// Standard output as UTF-8.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as UTF-8.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh scratch folder for one test, `<temp>/gdisph-<tag>-<pid>` (emptied first).
pub fn scratch_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gdisph-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("creating a scratch folder");
    dir
}

/// A report's JSON with the timing fields removed (`threads`, `elapsed_s`, `cases_per_second`,
/// `solves_per_second`, and `state.elapsed_s`): what a sharded, merged or MPI run must
/// reproduce of the one-process run.
pub fn untimed(text: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(text).expect("one JSON object");
    let o = v.as_object_mut().expect("an object");
    for k in ["threads", "elapsed_s", "cases_per_second", "solves_per_second"] {
        o.remove(k);
    }
    if let Some(s) = o.get_mut("state").and_then(serde_json::Value::as_object_mut) {
        s.remove("elapsed_s");
    }
    v
}

/// A study's Markdown without the last column of its tables (the wall time).
pub fn without_wall_times(md: &str) -> String {
    md.lines()
        .map(|l| {
            if l.starts_with('|') {
                let mut cells: Vec<&str> = l.split('|').collect();
                cells.remove(cells.len() - 2);
                cells.join("|")
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}
