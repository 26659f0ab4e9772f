//! Records the git revision of the build, for the snapshots' metadata and the reference tables.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    Command::new("git")
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
}

fn main() {
    let revision = git(&["rev-parse", "--short=12", "HEAD"]).unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=GDISPH_GIT_REVISION={revision}");
    // Rebuild when HEAD moves. In a linked worktree `../.git` is a file: HEAD lives in the
    // worktree's own git dir and the branches in the common one, so ask git where they are.
    let git_dir = git(&["rev-parse", "--absolute-git-dir"]).unwrap_or_else(|| "../.git".into());
    let common = git(&["rev-parse", "--path-format=absolute", "--git-common-dir"]).unwrap_or_else(|| git_dir.clone());
    println!("cargo:rerun-if-changed={git_dir}/HEAD");
    println!("cargo:rerun-if-changed={common}/refs/heads");
    let packed = format!("{common}/packed-refs");
    if std::path::Path::new(&packed).exists() {
        println!("cargo:rerun-if-changed={packed}");
    }
}
