//! The CLI's exit-code contract: 0 success, 1 a check failed, 2 invalid input, 3 an I/O or
//! internal failure; every error one `error: ` line on stderr.

use gdisph_snapshot::{MetaValue, Snapshot};
use gdisph_tests::{gdisph, scratch_dir, stderr, stdout};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| scratch_dir("contract")).join(name)
}

/// Exit code 2 and one `error:` line containing every one of `words`.
fn bad_input(args: &[&str], words: &[&str]) {
    let o = gdisph(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "gdisph {args:?}: {e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.starts_with("error: "), "{e}");
    for w in words {
        assert!(e.contains(w), "'{w}' not in: {e}");
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn runs_of_invalid_problems_exit_2_naming_the_problem() {
    let out = scratch("run.h5");
    bad_input(&["run", "sod", "--scheme", "gdisph", "--n", "1", "--out", s(&out)], &["n = 1", "at least 2"]);
    bad_input(
        &["run", "pressure-equilibrium", "--dim", "3", "--scheme", "gdisph", "--out", s(&out)],
        &["pressure-equilibrium", "2D", "3D"],
    );
    bad_input(&["converge", "sod", "--scheme", "gdisph", "--n", "1,8"], &["n = 1"]);
    // The limiter's gap means nothing with one step for all, and a gap beyond 8 bins (a factor
    // 256 between neighbours' steps) is no limiter.
    bad_input(
        &["run", "sod", "--scheme", "gdisph", "--global-dt", "--max-bin-gap", "1", "--out", s(&out)],
        &["--global-dt", "--max-bin-gap"],
    );
    bad_input(&["run", "sod", "--scheme", "gdisph", "--max-bin-gap", "9", "--out", s(&out)], &["--max-bin-gap", "9"]);
    // A share of more than the whole.
    bad_input(&["run", "sod", "--scheme", "gdisph", "--share", "1.5", "--out", s(&out)], &["--share", "1.5", "[0, 1]"]);
}

#[test]
fn too_many_particles_exit_2_before_allocating() {
    let out = scratch("huge.h5");
    bad_input(
        &["run", "sedov", "--dim", "3", "--n", "100000", "--scheme", "gdisph", "--out", s(&out)],
        &["too many particles", "2147483648"],
    );
}

#[test]
fn gamma_is_a_number_or_a_fraction_everywhere() {
    let fraction = gdisph(&[
        "riemann",
        "--gamma",
        "5/3",
        "--solver",
        "exact",
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--json",
    ]);
    assert!(fraction.status.success(), "{}", stderr(&fraction));
    let decimal = gdisph(&[
        "riemann",
        "--gamma",
        &(5.0f64 / 3.0).to_string(),
        "--solver",
        "exact",
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--json",
    ]);
    assert_eq!(stdout(&fraction), stdout(&decimal));
    let bench =
        gdisph(&["bench", "riemann", "--solver", "hllc", "--gamma", "5/3", "--cases", "50", "--min-time", "0.01"]);
    assert!(bench.status.success(), "{}", stderr(&bench));
    bad_input(&["riemann", "--gamma", "5/0", "--solver", "exact", "--left", "1,0,1", "--right", "1,0,1"], &["5/0"]);
}

#[test]
fn study_creates_its_output_folder() {
    let dir = scratch("study/a/b");
    let o = gdisph(&["study", "sod", "--n", "64", "--schemes", "gdisph", "--out", s(&dir)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("sod.md").is_file() && dir.join("sod.png").is_file());
    let file = scratch("study-file");
    std::fs::write(&file, "x").unwrap();
    bad_input(&["study", "sod", "--n", "64", "--schemes", "gdisph", "--out", s(&file)], &["not a folder"]);
}

#[test]
fn the_sedov_reference_table_covers_the_shock() {
    let o = gdisph(&["reference", "sedov", "--t", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let header = |key: &str| -> f64 {
        let line = text.lines().find(|l| l.starts_with(&format!("# {key} = "))).unwrap();
        line.rsplit(['=', ',']).next().unwrap().trim().parse().unwrap()
    };
    let rs = header("shock_radius");
    assert!((rs - 1.15).abs() < 0.01, "r_s = {rs}");
    assert!((header("range") - 1.2 * rs).abs() < 1e-9, "{text}");
    // The default end time keeps the old range [0, 0.5] (1.2 r_s < 0.5).
    let o = gdisph(&["reference", "sedov"]);
    assert!(stdout(&o).contains("# range = 0.0,0.5\n"));
}

/// A small 1D Sod-like snapshot in our layout (box [-1, 1), box_lo_x recorded), or in a
/// foreign layout without box_lo when `ours` is false.
fn snapshot(ours: bool) -> Snapshot {
    let tube = gdisph_driver::problems::ShockTube::sod();
    let mut s = Snapshot::new(1, 0.2, [2.0, 1.0, 1.0]);
    s.metadata = gdisph_driver::problems::Problem::ShockTube(tube).to_metadata();
    if ours {
        s.metadata.insert("box_lo_x".into(), MetaValue::F64(-1.0));
    }
    for i in 0..200 {
        let x = -1.0 + (i as f64 + 0.5) / 100.0;
        let rho = if x < 0.0 { 1.0 } else { 0.125 };
        let p = if x < 0.0 { 1.0 } else { 0.1 };
        s.positions.push([x, 0.0, 0.0]);
        s.velocities.push([0.0; 3]);
        s.densities.push(rho);
        s.pressures.get_or_insert_with(Vec::new).push(p);
        s.internal_energies.push(p / (0.4 * rho));
        s.masses.push(rho / 100.0);
        s.smoothing_lengths.push(0.012);
        s.ids.push(i as u64 + 1);
    }
    s
}

/// Runs validate on `snap` written to `name`, returning the output.
fn validate(snap: &Snapshot, name: &str, extra: &[&str]) -> std::process::Output {
    let path = scratch(name);
    snap.write(&path).unwrap();
    let mut args = vec!["validate", s(&path)];
    args.extend(extra);
    gdisph(&args)
}

#[test]
fn validate_refuses_unphysical_values_naming_the_dataset_and_particle() {
    // The base snapshot is fine (a check verdict, 0 or 1, not an input error).
    let base = snapshot(true);
    let o = validate(&base, "base.h5", &[]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    for (field, value, name, words) in [
        ("rho", -1.0, "negative-rho.h5", &["PartType0/Densities", "index 17", "must be positive"][..]),
        ("rho", 0.0, "zero-rho.h5", &["PartType0/Densities", "index 17", "must be positive"]),
        ("rho", f64::NAN, "nan-rho.h5", &["PartType0/Densities", "index 17", "NaN"]),
        ("u", -2.0, "negative-u.h5", &["PartType0/InternalEnergies", "index 17", "must not be negative"]),
        ("p", -2.0, "negative-p.csv", &["PartType0/Pressures", "index 17"]),
    ] {
        let mut bad = base.clone();
        match field {
            "rho" => bad.densities[17] = value,
            "u" => bad.internal_energies[17] = value,
            _ => bad.pressures.as_mut().unwrap()[17] = value,
        }
        let path = scratch(name);
        if name.ends_with(".csv") {
            bad.write_csv(&path).unwrap();
        } else if bad.write(&path).is_err() {
            continue; // The writer refuses a NaN itself.
        }
        let mut w = vec![name];
        w.extend(words);
        bad_input(&["validate", s(&path)], &w);
    }
}

#[test]
fn validate_refuses_coordinates_outside_the_periodic_box_unless_asked_to_wrap() {
    // A PySPH-style domain: [-1, 1) with BoxSize 2, but no box_lo recorded (so [0, 2)).
    let foreign = snapshot(false);
    let path = scratch("outside.h5");
    foreign.write(&path).unwrap();
    bad_input(
        &["validate", s(&path)],
        &["outside.h5", "outside the periodic box [0, 2)", "shift the coordinates by +1 along x", "--wrap"],
    );
    let o = gdisph(&["validate", s(&path), "--wrap"]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    // The same coordinates with our metadata box_lo_x = -1 lie in the box.
    let o = validate(&snapshot(true), "inside.h5", &[]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    // Our own driver's snapshots keep validating, in both precisions.
    for precision in ["f64", "f32"] {
        let out = scratch(&format!("run-{precision}.h5"));
        let r = gdisph(&[
            "run",
            "sod",
            "--scheme",
            "gdisph",
            "--n",
            "50",
            "--precision",
            precision,
            "--out",
            s(&out),
            "--quiet",
        ]);
        assert!(r.status.success(), "{}", stderr(&r));
        let o = gdisph(&["validate", s(&out)]);
        assert!(matches!(o.status.code(), Some(0 | 1)), "{precision}: {}", stderr(&o));
        assert!(!stderr(&o).contains("outside"), "{}", stderr(&o));
    }
}
