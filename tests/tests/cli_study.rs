//! `gdisph study` and `gdisph precision` on tiny problems: they run, the tables have every row,
//! the seed's claims are reported, and f32 differs from f64 by more than nothing but much less
//! than the discretisation error.

use gdisph_tests::{gdisph, stderr, stdout};

fn run_ok(args: &[&str]) -> String {
    let out = gdisph(args);
    assert!(out.status.success(), "gdisph {args:?} failed: {}", stderr(&out));
    stdout(&out)
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&run_ok(args)).expect("one JSON object")
}

fn table_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| l.starts_with('|'))
        .map(|l| l.trim_matches('|').split('|').map(|c| c.trim().to_string()).collect())
        .collect()
}

#[test]
fn study_writes_a_row_per_scheme_the_claims_and_a_figure() {
    let dir = gdisph_tests::scratch_dir("study");
    let d = dir.to_str().unwrap();
    let text = run_ok(&["study", "sod", "--n", "200", "--schemes", "ssph,ssph-noav,gdisph", "--out", d]);
    let rows = table_rows(&text);
    // Header, rule, three schemes.
    assert_eq!(rows.len(), 5, "{text}");
    let names: Vec<&str> = rows[2..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(names, ["ssph", "ssph-noav", "gdisph"]);
    for r in &rows[2..] {
        // Every L1 and figure cell is a number.
        for cell in &r[1..r.len() - 1] {
            assert!(cell.parse::<f64>().is_ok_and(f64::is_finite), "cell {cell:?} in {r:?}");
        }
    }
    // GSPH is not in the study: the Sod claim names it, so it is untested.
    assert!(text.contains("no post-shock velocity ringing") && text.contains("**untested**"), "{text}");
    let md = std::fs::read_to_string(dir.join("sod.md")).unwrap();
    assert_eq!(md, text);
    let png = std::fs::read(dir.join("sod.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn study_rejects_an_unknown_scheme_and_an_output_that_is_a_file() {
    let file = gdisph_tests::scratch_dir("study-out-file").join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    for args in [
        &["study", "sod", "--schemes", "ssph,bogus"][..],
        &["study", "sod", "--schemes", "ssph,ssph"],
        &["study", "sod", "--out", file.to_str().unwrap()],
    ] {
        let out = gdisph(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).starts_with("error: "), "{args:?}: {}", stderr(&out));
    }
}

#[test]
fn precision_of_a_problem_differs_by_round_off_not_by_the_scheme() {
    let v = json(&["precision", "sod", "--n", "64", "--dims", "1,2", "--json"]);
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for r in runs {
        assert!(r["l1"]["rho"].as_f64().unwrap() > 0.0);
        // The counting allocator of the binary measured each run.
        assert!(r["peak_heap_bytes"].as_u64().unwrap() > 0, "{r}");
        let drift = r["energy_error"].as_f64().unwrap().abs();
        // The pair terms conserve energy to round-off (docs/equations.md §4); with time bins the
        // inactive particles enter the force pass at predicted states, an error second order in
        // the step: O(1e-5) at n = 64, bounded here by 1e-3 in either precision.
        let bound = 1e-3;
        assert!(drift < bound, "{r}");
    }
    let diffs = v["differences"].as_array().unwrap();
    assert_eq!(diffs.len(), 2);
    for d in diffs {
        for q in ["rho", "v", "p", "u"] {
            let l1 = d["l1"][q].as_f64().unwrap();
            // f32 rounding (ε ≈ 1.2e-7) changes the run, but by far less than the L1 error of
            // the scheme itself at this resolution (≈ 2e-2): below 1e-3.
            assert!(l1 > 0.0 && l1 < 1e-3, "{q}: {d}");
        }
    }
}

#[test]
fn precision_of_kernels_and_riemann_solvers_is_a_few_epsilon_typically() {
    let eps = f32::EPSILON as f64;
    let k = json(&["precision", "kernels", "--samples", "500", "--json"]);
    let rows = k["kernels"].as_array().unwrap();
    assert_eq!(rows.len(), 18, "six kernels in three dimensions");
    for r in rows {
        for f in ["w", "gradient", "dw_dh"] {
            // Typical: a few ε (a handful of roundings); worst: the ill-conditioned points
            // near zeros of the function, still far from O(1).
            assert!(r[f]["median"].as_f64().unwrap() < 8.0 * eps, "{r}");
            assert!(r[f]["max"].as_f64().unwrap() < 1e-2, "{r}");
        }
    }
    let s = json(&["precision", "riemann", "--cases", "2000", "--json"]);
    assert!(s["unrepresentable"].as_u64().unwrap() < 100, "{s}");
    let solvers = s["solvers"].as_array().unwrap();
    assert_eq!(solvers.len(), 7);
    for r in solvers {
        assert!(r["p_star"]["median"].as_f64().unwrap() < 16.0 * eps, "{r}");
        assert!(r["u_star"]["median"].as_f64().unwrap() < 16.0 * eps, "{r}");
    }
    let exact = solvers.iter().find(|r| r["solver"] == "exact").unwrap();
    // u* = (u_L + u_R)/2 + (f_R − f_L)/2 is a sum of terms bounded by the velocity scale
    // |u*| + c_L + c_R, so its error in that unit stays a modest multiple of ε even where p*
    // (near a vacuum: p* → 0) has no relative accuracy at all.
    assert!(exact["u_star"]["p99"].as_f64().unwrap() < 1e-4, "{exact}");
}
