//! Sharded runs merge into exactly the unsharded run: `gdisph fuzz riemann --shard K/N --json`
//! for K = 1 … N, merged by `gdisph fuzz merge`, equals the unsharded JSON field for field with
//! the timing fields removed (the acceptance command, and a run in both precisions
//! whose f32 findings exercise the merge of kept, shrunk failures); the same for
//! `gdisph precision riemann` and `precision kernels`; a study and a convergence study merged
//! with `--merge` from two shards' `--out` folders give the one-process table, claims, figure
//! and JSON (wall times aside). Parts of other runs, a missing shard and an overlapping one are
//! refused with exit code 2 and the file named.

use gdisph_tests::{gdisph, stderr, stdout, untimed, without_wall_times};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// A fresh folder under the target directory for this test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = gdisph_tests::workspace_root().join("target").join("test-scratch").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// Runs gdisph (exit 0, or 1 for broken laws, which a merge must reproduce too) and returns
/// its stdout.
fn run(args: &[&str]) -> String {
    let out = gdisph(args);
    assert!(matches!(out.status.code(), Some(0 | 1)), "gdisph {args:?}: {:?} {}", out.status, stderr(&out));
    stdout(&out)
}

/// Writes each shard's output to DIR/part-K.json and returns the paths.
fn shards(dir: &Path, args: &[&str], n: usize) -> Vec<String> {
    (1..=n)
        .map(|k| {
            let shard = format!("{k}/{n}");
            let text = run(&[args, &["--shard", &shard]].concat());
            let path = dir.join(format!("part-{k}.json"));
            std::fs::write(&path, text).expect("write part");
            path.display().to_string()
        })
        .collect()
}

fn fuzz_shards_merge_to_the_whole(name: &str, args: &[&str], n: usize) {
    let dir = scratch(name);
    let whole = untimed(&run(args));
    let parts = shards(&dir, args, n);
    let part: Value = serde_json::from_str(&std::fs::read_to_string(&parts[1]).unwrap()).unwrap();
    assert_eq!(part["shard"], format!("2/{n}"));
    let mut merge = vec!["fuzz", "merge", "--json"];
    // In another order than the shards': the merge does not depend on it.
    merge.extend(parts.iter().rev().map(String::as_str));
    let merged = untimed(&run(&merge));
    assert_eq!(merged, whole, "merged shards differ from the unsharded run");
    // The table prints from the same report.
    let table = run(&[&["fuzz", "merge"], &parts.iter().map(String::as_str).collect::<Vec<_>>()[..]].concat());
    assert!(table.starts_with("gdisph fuzz riemann: "), "{table}");
}

#[test]
fn fuzz_shards_merge_to_the_unsharded_report() {
    // The acceptance command, in two shards and in three.
    let args = ["fuzz", "riemann", "--solver", "all", "--cases", "200000", "--seed", "11", "--json"];
    fuzz_shards_merge_to_the_whole("fuzz-f64-2", &args, 2);
    fuzz_shards_merge_to_the_whole("fuzz-f64-3", &args, 3);
}

#[test]
fn fuzz_shards_in_both_precisions_merge_failures_too() {
    fuzz_shards_merge_to_the_whole(
        "fuzz-both",
        &["fuzz", "riemann", "--cases", "20000", "--seed", "9", "--precision", "both", "--json", "--threads", "1"],
        3,
    );
}

#[test]
fn precision_shards_merge_to_the_unsharded_report() {
    for (name, args) in [
        ("precision-riemann", &["precision", "riemann", "--cases", "20000", "--seed", "4", "--json"][..]),
        ("precision-kernels", &["precision", "kernels", "--samples", "3001", "--json"][..]),
    ] {
        let dir = scratch(name);
        let whole = untimed(&run(args));
        let parts = shards(&dir, args, 3);
        let mut merge = vec!["precision", "merge", "--json"];
        merge.extend(parts.iter().map(String::as_str));
        assert_eq!(untimed(&run(&merge)), whole, "{name}");
    }
}

/// Exit code 2 and the one error line.
fn refused(args: &[&str]) -> String {
    let out = gdisph(args);
    assert_eq!(out.status.code(), Some(2), "gdisph {args:?}: {}{}", stdout(&out), stderr(&out));
    let err = stderr(&out);
    assert!(err.starts_with("error: ") && err.lines().count() == 1, "{err}");
    err
}

#[test]
fn merges_of_other_runs_missing_or_overlapping_shards_are_refused() {
    let dir = scratch("fuzz-refused");
    let args = ["fuzz", "riemann", "--solver", "hllc", "--cases", "3000", "--json"];
    let parts = shards(&dir, &args, 2);
    let other = dir.join("other-seed.json");
    std::fs::write(&other, run(&[&args[..], &["--seed", "2", "--shard", "2/2"]].concat())).unwrap();
    let other = other.display().to_string();
    let e = refused(&["fuzz", "merge", &parts[0], &other]);
    assert!(e.contains(&other) && e.contains("seed 2") && e.contains(&parts[0]), "{e}");
    let e = refused(&["fuzz", "merge", &parts[0]]);
    assert!(e.contains("shard 2/2 is missing"), "{e}");
    let e = refused(&["fuzz", "merge", &parts[0], &parts[1], &parts[0]]);
    assert!(e.contains("overlapping") && e.contains(&parts[0]), "{e}");
    let garbage = dir.join("garbage.json");
    std::fs::write(&garbage, "{\"cases\": 3}").unwrap();
    let e = refused(&["fuzz", "merge", &parts[0], &garbage.display().to_string()]);
    assert!(e.contains("garbage.json") && e.contains("state"), "{e}");
    for bad in ["0/3", "4/3", "1/0", "x"] {
        let e = refused(&["fuzz", "riemann", "--cases", "10", "--shard", bad]);
        assert!(e.contains("--shard"), "{e}");
    }
}

#[test]
fn study_and_converge_shards_merge_to_the_one_process_study() {
    let dir = scratch("study");
    let d = |name: &str| dir.join(name).display().to_string();
    let study = ["study", "sod", "--schemes", "gdisph,disph,ssph", "--n", "50"];
    let whole = run(&[&study[..], &["--out", &d("whole")]].concat());
    for k in 1..=2 {
        let shard = format!("{k}/2");
        let said = run(&[&study[..], &["--shard", &shard, "--out", &d(&format!("s{k}"))]].concat());
        assert!(said.starts_with(&format!("shard {shard}: runs written to ")), "{said}");
    }
    let merged = run(&[&study[..], &["--merge", &format!("{},{}", d("s1"), d("s2")), "--out", &d("merged")]].concat());
    assert_eq!(without_wall_times(&merged), without_wall_times(&whole));
    let md = |sub: &str| std::fs::read_to_string(dir.join(sub).join("sod.md")).expect("sod.md");
    assert_eq!(without_wall_times(&md("merged")), without_wall_times(&md("whole")));
    let png = |sub: &str| std::fs::read(dir.join(sub).join("sod.png")).expect("sod.png");
    assert!(png("merged") == png("whole"), "the merged figure differs");
    // Each shard saved its runs as machine-readable records (disph is run 2: shard 2/2); the
    // one-process study has nothing to merge and writes none.
    let record = std::fs::read_to_string(dir.join("s2/runs/study-sod/disph.json")).expect("a record");
    let record: Value = serde_json::from_str(&record).unwrap();
    assert_eq!(record["label"], "disph");
    assert!(!dir.join("whole/runs").exists());
    // A merge missing a shard, or of another list of schemes, is refused.
    let e = refused(&[&study[..], &["--merge", &d("s1")]].concat());
    assert!(e.contains("shard 2/2 is missing"), "{e}");
    let e = refused(&[
        "study",
        "sod",
        "--schemes",
        "gdisph,disph",
        "--n",
        "50",
        "--merge",
        &format!("{},{}", d("s1"), d("s2")),
    ]);
    assert!(e.contains(&d("s1")) && e.contains("other flags"), "{e}");
    let e = refused(&[
        "study",
        "sod",
        "--schemes",
        "gdisph,disph,ssph",
        "--n",
        "60",
        "--merge",
        &format!("{},{}", d("s1"), d("s2")),
    ]);
    assert!(e.contains("runs/study-sod/gdisph.json") && e.contains("`n: 50` in the run, `n: 60` asked for"), "{e}");

    let converge = ["converge", "sod", "--scheme", "gdisph", "--n", "40,80,160", "--json"];
    let whole = untimed(&run(&converge));
    for k in 1..=2 {
        run(&[&converge[..], &["--shard", &format!("{k}/2"), "--out", &d(&format!("c{k}"))]].concat());
    }
    let merged = untimed(&run(&[&converge[..], &["--merge", &format!("{},{}", d("c1"), d("c2"))]].concat()));
    assert_eq!(merged, whole);
}
