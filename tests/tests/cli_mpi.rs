//! `mpirun -n 2 gdisph …` (the CLI built with `--features mpi`) gives the one-process result:
//! the fuzz report of the acceptance command field for field apart from timings, the
//! `precision riemann` report, and a study's table apart from wall times.
//!
//! The MPI binary is named by `GDISPH_MPI_BIN` (CI builds it with
//! `cargo build -p gdisph --features mpi` into the one target directory and copies it aside,
//! since the default build of the other tests overwrites `target/*/gdisph`); without it the
//! test says so and passes, so that `cargo test --workspace` needs no MPI.

use gdisph_tests::{gdisph, stderr, stdout, untimed, without_wall_times};
use std::process::Command;

/// `mpirun -n 2` of the MPI binary with `args` (as root on CI: `--allow-run-as-root`; two
/// ranks on a machine of two cores shared with other work: `--oversubscribe`).
fn mpirun(bin: &str, args: &[&str]) -> String {
    let out = Command::new("mpirun")
        .args(["-n", "2", "--oversubscribe", "--allow-run-as-root", bin])
        .args(args)
        .output()
        .expect("running mpirun");
    assert!(out.status.success(), "mpirun {args:?}: {:?} {}{}", out.status, stdout(&out), stderr(&out));
    stdout(&out)
}

fn one_process(args: &[&str]) -> String {
    let out = gdisph(args);
    assert!(out.status.success(), "gdisph {args:?}: {}", stderr(&out));
    stdout(&out)
}

#[test]
fn two_ranks_give_the_one_process_results() {
    let Some(bin) = std::env::var_os("GDISPH_MPI_BIN") else {
        eprintln!("GDISPH_MPI_BIN is not set: the MPI equality test is skipped (see .ci/run)");
        return;
    };
    let bin = bin.to_string_lossy().into_owned();
    let fuzz = ["fuzz", "riemann", "--solver", "all", "--cases", "200000", "--seed", "11", "--json"];
    let ranks = mpirun(&bin, &fuzz);
    assert_eq!(ranks.lines().count(), 1, "rank 0 alone prints: {ranks}");
    assert_eq!(untimed(&ranks), untimed(&one_process(&fuzz)));

    let precision = ["precision", "riemann", "--cases", "20000", "--seed", "4", "--json"];
    assert_eq!(untimed(&mpirun(&bin, &precision)), untimed(&one_process(&precision)));

    let study = ["study", "sod", "--schemes", "gdisph,disph,ssph", "--n", "50"];
    assert_eq!(without_wall_times(&mpirun(&bin, &study)), without_wall_times(&one_process(&study)));
}
