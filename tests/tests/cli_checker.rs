//! The checker commands: `gdisph reference`, `validate`, `plot` and `converge`.

use gdisph_driver::problems::{Problem, ShockTube};
use gdisph_kernel::IdealGas;
use gdisph_kernel::riemann::{Exact, RiemannSolver, Side, State};
use gdisph_snapshot::{MetaValue, Snapshot};
use gdisph_tests::{gdisph, stderr, stdout, workspace_root};
use gdisph_validation::checker::ReferenceTable;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| gdisph_tests::scratch_dir("checker")).join(name)
}

fn ok(args: &[&str]) -> String {
    let o = gdisph(args);
    assert!(o.status.success(), "gdisph {args:?}: {}", stderr(&o));
    stdout(&o)
}

fn json(args: &[&str]) -> serde_json::Value {
    let o = gdisph(args);
    serde_json::from_str(&stdout(&o)).unwrap_or_else(|e| panic!("gdisph {args:?}: {e}: {} {}", stdout(&o), stderr(&o)))
}

/// Exit code 2 and one `error:` line containing every one of `words`.
fn bad_input(args: &[&str], words: &[&str]) {
    let o = gdisph(args);
    assert_eq!(o.status.code(), Some(2), "gdisph {args:?}: {}", stderr(&o));
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.starts_with("error: "), "{e}");
    for w in words {
        assert!(e.contains(w), "'{w}' not in: {e}");
    }
}

#[test]
fn the_committed_reference_tables_regenerate() {
    for (name, args) in [
        ("sod", vec!["reference", "sod"]),
        ("strong-shock", vec!["reference", "strong-shock"]),
        ("sedov", vec!["reference", "sedov"]),
    ] {
        let out = scratch(&format!("{name}.csv"));
        let mut a = args.clone();
        a.extend(["--out", out.to_str().unwrap()]);
        ok(&a);
        let fresh = ReferenceTable::parse(&std::fs::read_to_string(&out).unwrap()).unwrap();
        let committed = workspace_root().join(format!("validation/tables/{name}.csv"));
        let committed = ReferenceTable::parse(&std::fs::read_to_string(committed).unwrap()).unwrap();
        fresh.compare(&committed, 1e-12).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(fresh.rows.len(), 500);
        assert!(fresh.get("generator").unwrap().starts_with("gdisph-validation "));
    }
}

#[test]
fn the_riemann_table_holds_the_exact_solvers_star_state() {
    let (l, r) = ([1.0, 0.75, 1.0], [0.125, 0.0, 0.1]); // Toro's test 1
    let text =
        ok(&["reference", "riemann", "--left", "1,0.75,1", "--right", "0.125,0,0.1", "--t", "0.2", "--n", "1000"]);
    let table = ReferenceTable::parse(&text).unwrap();
    let gas = IdealGas::new(1.4).unwrap();
    let ls = State::new(&gas, Side::Left, l[0], l[1], l[2]).unwrap();
    let rs = State::new(&gas, Side::Right, r[0], r[1], r[2]).unwrap();
    let star = Exact::default().solve(&gas, &ls, &rs).unwrap();
    let (tail, shock) = (star.left_speeds.tail * 0.2, star.right_speeds.head * 0.2);
    let contact = star.u * 0.2;
    let mut seen = [0, 0];
    for row in &table.rows {
        let x = row[0];
        if x > tail && x < contact {
            assert_eq!((row[1], row[2], row[3]), (star.rho_left, star.u, star.p), "x = {x}");
            seen[0] += 1;
        } else if x > contact && x < shock {
            assert_eq!((row[1], row[2], row[3]), (star.rho_right, star.u, star.p), "x = {x}");
            seen[1] += 1;
        }
    }
    assert!(seen[0] > 10 && seen[1] > 10, "{seen:?}");
    assert_eq!(table.get("left"), Some("1.0,0.75,1.0"));
}

/// Our-layout CSV snapshot of Sod's exact solution at t = 0.2 with the problem's metadata.
fn exact_sod_snapshot(path: &Path, perturb: Option<f64>) {
    let tube = ShockTube::sod();
    let table = ReferenceTable::shock_tube("sod", &tube, 0.2, 400, Some((-1.0, 1.0))).unwrap();
    let mut s = Snapshot::new(1, 0.2, [2.0, 1.0, 1.0]);
    s.metadata = Problem::ShockTube(tube).to_metadata();
    s.metadata.insert("box_lo_x".into(), MetaValue::F64(-1.0));
    let mut k = 0;
    for (i, row) in table.rows.iter().enumerate() {
        let mut rho = row[1];
        if row[0].abs() <= 0.5 {
            if k % 2 == 0 {
                rho += perturb.unwrap_or(0.0);
            }
            k += 1;
        }
        s.positions.push([row[0], 0.0, 0.0]);
        s.velocities.push([row[2], 0.0, 0.0]);
        s.densities.push(rho);
        s.pressures.get_or_insert_with(Vec::new).push(row[3]);
        s.internal_energies.push(row[4]);
        s.masses.push(1.0 / 400.0);
        s.smoothing_lengths.push(0.006);
        s.ids.push(i as u64 + 1);
    }
    s.write_csv(path).unwrap();
}

#[test]
fn validate_gives_zero_on_the_exact_solution_and_the_known_l1_of_a_perturbation() {
    let exact = scratch("exact-sod.csv");
    exact_sod_snapshot(&exact, None);
    let v = json(&["validate", exact.to_str().unwrap(), "--json"]);
    assert_eq!(v["problem"], "sod");
    assert_eq!(v["time"], 0.2);
    assert_eq!(v["n_particles"], 400);
    assert_eq!(v["n_compared"], 200);
    assert_eq!(v["pass"], true);
    for q in ["rho", "v", "p", "u"] {
        assert_eq!(v["l1"][q], 0.0, "{q}");
        assert_eq!(v["l1_normalised"][q], 0.0, "{q}");
        assert!(v["thresholds"][q].as_f64().unwrap() > 0.0, "{q}");
    }
    let table = ok(&["validate", exact.to_str().unwrap(), "--problem", "sod"]);
    assert!(table.contains("rho") && table.lines().last() == Some("pass"), "{table}");

    // +0.01 on every second density in the region: L1(rho) = 0.005.
    let perturbed = scratch("perturbed-sod.csv");
    exact_sod_snapshot(&perturbed, Some(0.01));
    let p = perturbed.to_str().unwrap();
    let v = json(&["validate", p, "--json"]);
    assert!((v["l1"]["rho"].as_f64().unwrap() - 0.005).abs() < 1e-15, "{v}");
    assert_eq!(v["l1"]["p"], 0.0);
    // A threshold below it: exit 1, still the report on stdout.
    let o = gdisph(&["validate", p, "--max-l1", "rho=0.004", "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!((v["pass"].as_bool(), v["thresholds"]["rho"].as_f64()), (Some(false), Some(0.004)));
    assert!(stderr(&o).contains("L1(rho)"), "{}", stderr(&o));
    assert_eq!(gdisph(&["validate", p, "--max-l1", "rho=0.006"]).status.code(), Some(0));
    // Flags that contradict the recorded problem, or do not apply.
    bad_input(&["validate", p, "--gamma", "5/3"], &["perturbed-sod.csv", "--gamma", "contradicts"]);
    bad_input(&["validate", p, "--problem", "sedov"], &["records the sod problem"]);
    bad_input(&["validate", p, "--energy", "2"], &["--energy does not apply"]);
    assert_eq!(gdisph(&["validate", p, "--gamma", "1.4", "--x0", "0"]).status.code(), Some(0));
}

fn scratch_exact() -> PathBuf {
    let p = scratch("bad-base.csv");
    exact_sod_snapshot(&p, None);
    p
}

#[test]
fn bad_files_exit_2_naming_the_file_and_dataset() {
    let missing = scratch("does-not-exist.h5");
    bad_input(&["validate", missing.to_str().unwrap(), "--problem", "sod"], &["does-not-exist.h5"]);
    let no_rho = scratch("no-rho.csv");
    std::fs::write(&no_rho, "# time = 0.2\nx,vx,u,p\n0.1,0.0,2.5,1.0\n0.2,0.0,2.5,1.0\n").unwrap();
    bad_input(&["validate", no_rho.to_str().unwrap(), "--problem", "sod"], &["no-rho.csv", "PartType0/Densities"]);
    let nan = scratch("nan.csv");
    std::fs::write(&nan, "# time = 0.2\nx,vx,rho,u,p\n0.1,0.0,NaN,2.5,1.0\n").unwrap();
    bad_input(&["validate", nan.to_str().unwrap(), "--problem", "sod"], &["nan.csv", "rho"]);
    let shape = scratch("shape.csv");
    std::fs::write(&shape, "# time = 0.2\nx,vx,rho,u,p\n0.1,0.0,1.0\n").unwrap();
    bad_input(&["validate", shape.to_str().unwrap(), "--problem", "sod"], &["shape.csv:3"]);
    // An HDF5 snapshot without PartType0/Densities (written with the field marked absent).
    let mut s = Snapshot::read_csv(scratch_exact()).unwrap();
    s.absent.insert(gdisph_snapshot::Field::Densities);
    let h5 = scratch("no-densities.h5");
    s.write(&h5).unwrap();
    bad_input(&["validate", h5.to_str().unwrap()], &["no-densities.h5", "PartType0/Densities"]);
    let no_problem = scratch("no-problem.csv");
    std::fs::write(&no_problem, "# time = 0.2\nx,vx,rho,u,p\n0.1,0.0,1.0,2.5,1.0\n").unwrap();
    bad_input(&["validate", no_problem.to_str().unwrap()], &["no-problem.csv", "--problem"]);
    bad_input(&["validate", no_problem.to_str().unwrap(), "--problem", "vortex"], &["vortex"]);
    bad_input(&["validate", no_problem.to_str().unwrap(), "--problem", "pressure-equilibrium"], &["2D"]);
    bad_input(&["validate", no_problem.to_str().unwrap(), "--problem", "sod", "--max-l1", "w=1"], &["w"]);
}

#[test]
fn the_swift_sod_snapshot_is_read_and_validated() {
    let fixture = workspace_root().join("kernel/snapshot/tests/data/sod1d_sphenix_cubic-spline.hdf5");
    let f = fixture.to_str().unwrap();
    let v = json(&["validate", f, "--problem", "sod", "--x0", "1", "--gamma", "5/3", "--json"]);
    assert_eq!(v["n_particles"], 900);
    assert_eq!(v["time"], 0.2);
    assert_eq!(v["region"], serde_json::json!([0.5, 1.5]));
    assert_eq!(v["pass"], true, "{v}");
    assert!((v["gamma"].as_f64().unwrap() - 5.0 / 3.0).abs() < 1e-15);
    for q in ["rho", "v", "p", "u"] {
        assert!(v["l1_normalised"][q].as_f64().unwrap() < 0.01, "{q}: {v}");
    }
    // A narrower region; the default γ = 1.4 does not describe SWIFT's run.
    let narrow = json(&[
        "validate",
        f,
        "--problem",
        "sod",
        "--x0",
        "1",
        "--gamma",
        "5/3",
        "--xmin",
        "0.8",
        "--xmax",
        "1.2",
        "--json",
    ]);
    assert!(narrow["n_compared"].as_u64().unwrap() < v["n_compared"].as_u64().unwrap());
    assert_eq!(gdisph(&["validate", f, "--problem", "sod", "--x0", "1"]).status.code(), Some(1));
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn plot_writes_png_figures() {
    let exact = scratch("plot-exact.csv");
    exact_sod_snapshot(&exact, None);
    let perturbed = scratch("plot-perturbed.csv");
    exact_sod_snapshot(&perturbed, Some(0.05));
    let out = scratch("sod.png");
    ok(&["plot", exact.to_str().unwrap(), perturbed.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(png_size(&out), (1400, 1000));
    let small = scratch("small.png");
    ok(&["plot", exact.to_str().unwrap(), "--width", "640", "--height", "480", "--out", small.to_str().unwrap()]);
    assert_eq!(png_size(&small), (640, 480));
    bad_input(&["plot", exact.to_str().unwrap(), "--out", "/nonexistent-folder/x.png"], &["nonexistent-folder"]);
}

#[test]
fn converge_on_a_small_sod_run_gives_a_sensible_order() {
    let plot = scratch("converge.png");
    let v =
        json(&["converge", "sod", "--scheme", "gdisph", "--n", "50,100", "--json", "--plot", plot.to_str().unwrap()]);
    assert_eq!(v["runs"].as_array().unwrap().len(), 2);
    for q in ["rho", "p"] {
        let p = v["order"][q].as_f64().unwrap();
        assert!((0.3..1.5).contains(&p), "{q}: order {p}");
    }
    assert!(v["runs"][1]["l1"]["rho"].as_f64() < v["runs"][0]["l1"]["rho"].as_f64());
    assert!(png_size(&plot).0 > 0);
    bad_input(&["converge", "sod", "--scheme", "gdisph", "--n", "50"], &["two"]);
}

#[test]
fn a_default_gdisph_sod_run_passes_validation() {
    let out = scratch("run-sod.h5");
    ok(&["run", "sod", "--scheme", "gdisph", "--quiet", "--out", out.to_str().unwrap()]);
    let v = json(&["validate", out.to_str().unwrap(), "--json"]);
    assert_eq!(v["pass"], true, "{v}");
    assert_eq!(v["problem"], "sod");
}
