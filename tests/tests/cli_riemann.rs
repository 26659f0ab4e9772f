//! `gdisph riemann` and `gdisph bench riemann`: the JSON agrees bit for bit with the library in
//! both precisions, the sampled CSV has its header, its rows and the library's values, and
//! bad input exits 2 with one `error:` line.

use gdisph_kernel::IdealGas;
use gdisph_kernel::riemann::reference::TORO_TESTS;
use gdisph_kernel::riemann::{RiemannSolver, Side, SolverKind, StarState, State, sample};
use gdisph_tests::{gdisph, stderr, stdout};

fn run_ok(args: &[&str]) -> String {
    let out = gdisph(args);
    assert!(out.status.success(), "gdisph {args:?} failed: {}", stderr(&out));
    assert!(stderr(&out).is_empty(), "gdisph {args:?} wrote to stderr: {}", stderr(&out));
    stdout(&out)
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&run_ok(args)).expect("one JSON object")
}

fn triple(v: [f64; 3]) -> String {
    format!("{:?},{:?},{:?}", v[0], v[1], v[2])
}

/// The problems checked: Toro's Tests 1–4, a vacuum state, vacuum generation, two cold
/// states colliding, and a weak wave pair.
fn problems() -> Vec<([f64; 3], [f64; 3])> {
    let mut v: Vec<_> = TORO_TESTS
        .iter()
        .take(4)
        .map(|t| ([t.left.rho, t.left.u, t.left.p], [t.right.rho, t.right.u, t.right.p]))
        .collect();
    v.extend([
        ([0.0, 0.0, 0.0], [1.0, 0.5, 1.0]),
        ([1.0, -4.0, 0.4], [1.0, 4.0, 0.4]),
        ([1.0, 1.0, 0.0], [2.0, -1.0, 0.0]),
        ([1.0, 0.01, 1.0], [0.97, -0.02, 0.99]),
    ]);
    v
}

fn library<T: gdisph_kernel::Real>(kind: SolverKind, l: [f64; 3], r: [f64; 3]) -> StarState<T> {
    let gas = IdealGas::new(T::lit(1.4)).unwrap();
    let ls = State::new(&gas, Side::Left, T::lit(l[0]), T::lit(l[1]), T::lit(l[2])).unwrap();
    let rs = State::new(&gas, Side::Right, T::lit(r[0]), T::lit(r[1]), T::lit(r[2])).unwrap();
    kind.solver::<T>().solve(&gas, &ls, &rs).unwrap()
}

#[test]
fn json_matches_library_exactly_for_every_solver_in_both_precisions() {
    for kind in SolverKind::ALL {
        for (l, r) in problems() {
            let (lt, rt) = (triple(l), triple(r));
            let base = ["riemann", "--solver", kind.name(), "--gamma", "1.4", "--left", &lt, "--right", &rt, "--json"];
            let v = json(&base);
            let s = library::<f64>(kind, l, r);
            let f = |key: &str| v[key].as_f64().unwrap_or_else(|| panic!("{kind}: key {key} missing in {v}"));
            assert_eq!(f("p_star").to_bits(), s.p.to_bits(), "{kind} {l:?} {r:?} p*");
            assert_eq!(f("u_star"), s.u, "{kind} u*"); // (== so that −0 and 0 agree)
            assert_eq!(f("rho_star_left").to_bits(), s.rho_left.to_bits(), "{kind} rho*_L");
            assert_eq!(f("rho_star_right").to_bits(), s.rho_right.to_bits(), "{kind} rho*_R");
            assert_eq!(v["left_wave"], s.left_wave.name(), "{kind}");
            assert_eq!(v["right_wave"], s.right_wave.name(), "{kind}");
            assert_eq!(v["iterations"].as_u64(), Some(u64::from(s.iterations)), "{kind}");
            assert_eq!(v["solver"], kind.name());
            assert_eq!(v["precision"], "f64");
            assert_eq!(f("gamma"), 1.4);
            assert_eq!(v["left_speeds"]["head"].as_f64(), Some(s.left_speeds.head));
            assert_eq!(v["right_speeds"]["tail"].as_f64(), Some(s.right_speeds.tail));

            let mut args = base.to_vec();
            args.extend(["--precision", "f32"]);
            let v = json(&args);
            let s = library::<f32>(kind, l, r);
            // Printed as the shortest f32 decimal: parsing it back as f32 is exact.
            let back = |key: &str| v[key].to_string().parse::<f32>().unwrap();
            assert_eq!(back("p_star").to_bits(), s.p.to_bits(), "{kind} f32 p*");
            assert_eq!(back("u_star"), s.u, "{kind} f32 u*");
            assert_eq!(back("rho_star_left").to_bits(), s.rho_left.to_bits(), "{kind} f32 rho*_L");
            assert_eq!(back("rho_star_right").to_bits(), s.rho_right.to_bits(), "{kind} f32 rho*_R");
            assert_eq!(v["precision"], "f32");
        }
    }
}

#[test]
fn toro_test_values_and_wave_names() {
    let v = json(&[
        "riemann",
        "--solver",
        "exact",
        "--gamma",
        "1.4",
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--json",
    ]);
    assert!((v["p_star"].as_f64().unwrap() - 0.30313).abs() < 5e-6);
    assert_eq!((v["left_wave"].as_str(), v["right_wave"].as_str()), (Some("rarefaction"), Some("shock")));
    assert!(v["iterations"].as_u64().unwrap() >= 1);
    // Negative numbers parse; vacuum is reported as such.
    let v =
        json(&["riemann", "--solver", "exact", "--gamma", "1.4", "--left", "0,0,0", "--right", "1,-2,0.4", "--json"]);
    assert_eq!((v["left_wave"].as_str(), v["right_wave"].as_str()), (Some("vacuum"), Some("rarefaction")));
    assert_eq!(v["p_star"].as_f64(), Some(0.0));
    // The table output names every quantity.
    let text = run_ok(&["riemann", "--solver", "hllc", "--gamma", "1.4", "--left", "1,0,1", "--right", "0.125,0,0.1"]);
    for word in ["p*", "u*", "rho*_L", "rho*_R", "left wave", "right wave", "iterations", "hllc"] {
        assert!(text.contains(word), "{word} missing from:\n{text}");
    }
}

#[test]
fn sampled_csv_has_header_rows_and_library_values() {
    for precision in ["f64", "f32"] {
        let text = run_ok(&[
            "riemann",
            "--solver",
            "exact",
            "--gamma",
            "1.4",
            "--left",
            "1,0,1",
            "--right",
            "0.125,0,0.1",
            "--sample",
            "--t",
            "0.2",
            "--x0",
            "0.5",
            "--xmin",
            "0",
            "--xmax",
            "1",
            "--n",
            "100",
            "--precision",
            precision,
        ]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "x,rho,u,p,e");
        assert_eq!(lines.len(), 101);
        let gas = IdealGas::new(1.4).unwrap();
        let (l, r) = (
            State::new(&gas, Side::Left, 1.0, 0.0, 1.0).unwrap(),
            State::new(&gas, Side::Right, 0.125, 0.0, 0.1).unwrap(),
        );
        let star = SolverKind::Exact.solver::<f64>().solve(&gas, &l, &r).unwrap();
        for (i, line) in lines[1..].iter().enumerate() {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            assert_eq!(v.len(), 5);
            let x = (i as f64 + 0.5) / 100.0;
            assert!((v[0] - x).abs() < 1e-6, "cell centre {x} vs {}", v[0]);
            if precision == "f64" {
                let w = sample(&gas, &l, &r, &star, (v[0] - 0.5) / 0.2);
                assert_eq!((v[1], v[2], v[3]), (w.rho, w.u, w.p), "row {i}");
                assert_eq!(v[4], gas.internal_energy(w.rho, w.p));
            } else {
                assert!(v[1] > 0.1 && v[1] <= 1.0 && v[3] >= 0.1 && v[3] <= 1.0, "row {i}: {line}");
            }
        }
        // Outer states at the ends, the star plateau in between.
        assert!(lines[1].starts_with("0.005,1.0,0.0,1.0,"));
        assert!(lines[100].starts_with("0.995,0.125,0.0,0.1,"));
    }
}

#[test]
fn csv_to_file_is_written_atomically_and_stdout_has_the_report() {
    let dir = std::env::temp_dir().join(format!("gdisph-cli-riemann-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sod.csv");
    let file_s = file.to_str().unwrap();
    let v = json(&[
        "riemann",
        "--solver",
        "hll",
        "--gamma",
        "1.4",
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--sample",
        "--t",
        "0.25",
        "--xmin",
        "-1",
        "--xmax",
        "1",
        "--n",
        "7",
        "--out",
        file_s,
        "--json",
    ]);
    assert_eq!(v["solver"], "hll");
    let csv = std::fs::read_to_string(&file).unwrap();
    assert_eq!(csv.lines().count(), 8);
    assert_eq!(csv.lines().next(), Some("x,rho,u,p,e"));
    // Vacuum rows have e = 0, never NaN.
    let file2 = dir.join("vac.csv");
    run_ok(&[
        "riemann",
        "--solver",
        "exact",
        "--gamma",
        "1.4",
        "--left",
        "1,-7,1",
        "--right",
        "1,7,1",
        "--sample",
        "--t",
        "1",
        "--xmin",
        "-10",
        "--xmax",
        "10",
        "--n",
        "41",
        "--out",
        file2.to_str().unwrap(),
    ]);
    let csv = std::fs::read_to_string(&file2).unwrap();
    let rows: Vec<Vec<f64>> = csv.lines().skip(1).map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    // Vacuum rows: ρ = p = e = 0 and u = ξ = x/t.
    let vacuum: Vec<_> = rows.iter().filter(|r| r[1] == 0.0).collect();
    assert!(!vacuum.is_empty());
    assert!(vacuum.iter().all(|r| r[3] == 0.0 && r[4] == 0.0 && r[2] == r[0]));
    assert!(rows.iter().flatten().all(|x| x.is_finite()));
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok()).map(|e| e.file_name()).collect();
    assert_eq!(leftovers.len(), 2, "temporary files left: {leftovers:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_arguments_exit_2_with_one_error_line() {
    let base = |extra: &[&'static str]| {
        let mut v = vec!["riemann", "--solver", "exact", "--gamma", "1.4", "--left", "1,0,1", "--right", "0.125,0,0.1"];
        v.extend_from_slice(extra);
        v
    };
    let with = |key: &'static str, value: &'static str| {
        let mut v = base(&[]);
        let i = v.iter().position(|a| *a == key).unwrap();
        v[i + 1] = value;
        v
    };
    let sample = |t: &'static str, xmin: &'static str, xmax: &'static str, n: &'static str| {
        base(&["--sample", "--t", t, "--xmin", xmin, "--xmax", xmax, "--n", n])
    };
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (with("--left", "1,0"), "'1,0' is not three comma-separated numbers"),
        (with("--left", "1,0,1,2"), "RHO,U,P"),
        (with("--left", "1,x,1"), "'x' is not a number"),
        (with("--left", "nan,0,1"), "'nan' is not finite"),
        (with("--right", "1,0,inf"), "'inf' is not finite"),
        (with("--left", "-1,0,1"), "density '-1' must not be negative"),
        (with("--right", "1,0,-0.1"), "pressure '-0.1' must not be negative"),
        (with("--right", "0,0,1"), "right pressure"),
        (with("--left", "1e300,0,1e300"), "f32"),
        (with("--gamma", "1"), "gamma 1.0"),
        (with("--gamma", "0.5"), "gamma 0.5"),
        (with("--gamma", "nan"), "'nan' is not finite"),
        (with("--solver", "roe"), "roe"),
        (sample("0", "0", "1", "10"), "'0' must be positive"),
        (sample("-1", "0", "1", "10"), "'-1' must be positive"),
        (sample("1", "0", "1", "0"), "'0' must be a positive integer"),
        (sample("1", "1", "1", "10"), "--xmax 1.0 must be greater than --xmin 1.0"),
        (sample("1", "2", "1", "10"), "--xmax 1.0 must be greater than --xmin 2.0"),
        (base(&["--sample", "--t", "1"]), "--xmin"),
        (base(&["--t", "1"]), "--sample"),
    ];
    for (mut args, needle) in cases {
        if needle == "f32" {
            args.extend(["--precision", "f32"]);
        }
        let out = gdisph(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: ") && err.contains(needle), "{args:?}: {err}");
        assert!(stdout(&out).is_empty(), "{args:?}");
    }
}

#[test]
fn bench_reports_json_keys_for_the_ensemble_and_for_a_file() {
    for kind in SolverKind::ALL {
        for precision in ["f64", "f32"] {
            let v = json(&[
                "bench",
                "riemann",
                "--solver",
                kind.name(),
                "--cases",
                "2000",
                "--seed",
                "3",
                "--precision",
                precision,
                "--min-time",
                "0.01",
                "--json",
            ]);
            assert_eq!(v["solver"], kind.name());
            assert_eq!(v["cases"].as_u64(), Some(2000));
            assert_eq!(v["precision"], precision);
            assert_eq!(v["failures"].as_u64(), Some(0));
            let ns = v["ns_per_solve"].as_f64().unwrap();
            assert!(ns > 0.0 && ns < 1e6, "{kind}: {ns} ns");
            let rate = v["solves_per_second"].as_f64().unwrap();
            assert!((rate * ns / 1e9 - 1.0).abs() < 1e-9);
            // The checksum of the answers: the same for `solve` and `pressure_velocity`
            // (both give the same p*, u*), and 16 hex digits.
            let pv = json(&[
                "bench",
                "riemann",
                "--solver",
                kind.name(),
                "--cases",
                "2000",
                "--seed",
                "3",
                "--precision",
                precision,
                "--min-time",
                "0.01",
                "--json",
                "--pressure-velocity",
            ]);
            assert_eq!(v["timed"], "solve");
            assert_eq!(pv["timed"], "pressure_velocity");
            assert_eq!(v["checksum"].as_str().map(str::len), Some(16), "{v}");
            assert_eq!(pv["checksum"], v["checksum"], "{kind} {precision}");
            assert_eq!(pv["sum_p_star"], v["sum_p_star"], "{kind} {precision}");
        }
    }
    let text =
        run_ok(&["bench", "riemann", "--solver", "exact", "--cases", "100", "--seed", "1", "--min-time", "0.01"]);
    assert!(text.contains("ns per solve") && text.contains("solves per second"), "{text}");
    assert!(text.contains("checksum"), "{text}");

    let dir = std::env::temp_dir().join(format!("gdisph-cli-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("problems.csv");
    std::fs::write(&file, "rho_l,u_l,p_l,rho_r,u_r,p_r\n1,0,1,0.125,0,0.1\n\n1,-2,0.4,1,2,0.4\n1,0,1000,1,0,0.01\n")
        .unwrap();
    let f = file.to_str().unwrap();
    let v = json(&[
        "bench",
        "riemann",
        "--solver",
        "exact",
        "--input",
        f,
        "--gamma",
        "1.4",
        "--min-time",
        "0.01",
        "--json",
    ]);
    assert_eq!(v["cases"].as_u64(), Some(3));
    assert!(v["mean_iterations"].as_f64().unwrap() >= 1.0);

    let bad = dir.join("bad.csv");
    let cases: Vec<(String, Vec<&str>, &str)> = vec![
        ("rho,u,p\n1,0,1\n".into(), vec![], "header"),
        ("rho_l,u_l,p_l,rho_r,u_r,p_r\n1,0,1,0.125,0\n".into(), vec![], ":2: '1,0,1,0.125,0' has 5 fields"),
        ("rho_l,u_l,p_l,rho_r,u_r,p_r\n1,0,1,0.125,0,x\n".into(), vec![], "'x' is not a number"),
        ("rho_l,u_l,p_l,rho_r,u_r,p_r\n1,0,1,-1,0,1\n".into(), vec![], ":2: right state"),
        ("rho_l,u_l,p_l,rho_r,u_r,p_r\n".into(), vec![], "no problems"),
        ("".into(), vec![], "empty"),
    ];
    for (content, _, needle) in cases {
        std::fs::write(&bad, content).unwrap();
        let out = gdisph(&["bench", "riemann", "--solver", "hllc", "--input", bad.to_str().unwrap(), "--gamma", "1.4"]);
        assert_eq!(out.status.code(), Some(2), "{needle}: {}", stderr(&out));
        let err = stderr(&out);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with("error: ") && err.contains(needle), "{needle}: {err}");
    }
    for (args, needle) in [
        (vec!["bench", "riemann", "--solver", "exact", "--input", f], "--gamma"),
        (vec!["bench", "riemann", "--solver", "exact"], "--cases"),
        (vec!["bench", "riemann", "--solver", "exact", "--cases", "0"], "'0' must be a positive integer"),
        (vec!["bench", "riemann", "--solver", "exact", "--cases", "10", "--input", f, "--gamma", "1.4"], "--input"),
        (vec!["bench", "riemann", "--solver", "nope", "--cases", "10"], "nope"),
        (vec!["bench", "riemann", "--solver", "exact", "--cases", "10", "--gamma", "0.9"], "gamma"),
        (
            vec!["bench", "riemann", "--solver", "exact", "--input", "/nonexistent/x.csv", "--gamma", "1.4"],
            "cannot read",
        ),
    ] {
        let out = gdisph(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: ") && err.contains(needle), "{args:?}: {err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn readme_riemann_example_is_current() {
    let readme = std::fs::read_to_string(gdisph_tests::workspace_root().join("README.md")).expect("README.md");
    let mut lines = readme.lines();
    let cmd = lines.find(|l| l.starts_with("$ gdisph riemann --solver exact")).expect("the README's riemann example");
    let expected = lines.next().expect("its output");
    let args: Vec<&str> = cmd.trim_start_matches("$ gdisph ").split_whitespace().collect();
    assert_eq!(run_ok(&args).trim_end(), expected);
}
