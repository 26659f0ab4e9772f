//! `gdisph fuzz riemann`: a small seeded run of every solver breaks no law and reports the
//! documented JSON keys; the report does not depend on the thread count; `--invalid` finds
//! every invalid input rejected with its typed error; bad arguments exit 2 with one `error:`
//! line.

use gdisph_tests::{gdisph, stderr, stdout};
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let out = gdisph(args);
    assert!(out.status.success(), "gdisph {args:?} failed ({:?}): {}{}", out.status, stdout(&out), stderr(&out));
    serde_json::from_str(&stdout(&out)).expect("one JSON object")
}

#[test]
fn a_seeded_run_of_every_solver_breaks_no_law_and_has_the_keys() {
    let v = json(&["fuzz", "riemann", "--cases", "3000", "--seed", "5", "--threads", "2", "--json"]);
    assert_eq!(v["cases"], 3000);
    assert_eq!(v["failures"], 0, "{v}");
    assert_eq!(v["seed"], 5);
    let solvers = v["solvers"].as_object().expect("solvers");
    for name in ["exact", "hll", "hllc", "pvrs", "trrs", "tsrs", "anrs"] {
        let s = &solvers[name];
        for key in ["cases", "failures", "max_rel_err_p_star", "p99_rel_err_p_star", "max_rel_err_u_star", "non_finite"]
        {
            assert!(s.get(key).is_some(), "{name} lacks {key}: {s}");
        }
        assert_eq!(s["cases"], 3000, "{name}");
        assert_eq!(s["non_finite"], 0, "{name}");
    }
}

#[test]
fn an_f32_run_breaks_no_law_and_counts_the_not_representable_problems_per_family() {
    // Issue 16's run: 294 broken laws before the solvers solved in the problem's own units.
    let v = json(&["fuzz", "riemann", "--cases", "20000", "--seed", "3", "--precision", "f32", "--json"]);
    assert_eq!(v["failures"], 0, "{v}");
    for (name, s) in v["solvers"].as_object().expect("solvers") {
        let n = s["not_representable"].as_u64().expect("not_representable");
        let by = s["not_representable_by_family"].as_object().expect("not_representable_by_family");
        // Only the 60-decade family leaves f32's domain (about half of its 5 % of the cases).
        assert!(n > 100 && n < 1000, "{name}: {n}");
        assert_eq!(by.values().map(|x| x.as_u64().expect("a count")).sum::<u64>(), n, "{name}: {s}");
        assert!(by.contains_key("extreme"), "{name}: {s}");
        assert_eq!(s["precisions"]["f32"]["not_representable"], n, "{name}");
    }
}

#[test]
fn the_report_does_not_depend_on_the_thread_count() {
    // (In both precisions, f32 findings and their shrinking included: the exit code is that
    // of the findings; the report must not depend on the threads either way.)
    let run = |threads: &str| {
        let args = ["fuzz", "riemann", "--cases", "4000", "--seed", "9", "--precision", "both", "--json"];
        let out = gdisph(&[&args[..], &["--threads", threads]].concat());
        assert!(matches!(out.status.code(), Some(0 | 1)), "{}", stderr(&out));
        // Without the timing fields, the state's elapsed time included.
        gdisph_tests::untimed(&stdout(&out))
    };
    assert_eq!(run("1"), run("2"));
}

#[test]
fn table_output_names_every_solver() {
    let out = gdisph(&["fuzz", "riemann", "--solver", "hllc", "--cases", "500", "--precision", "f64"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("hllc") && text.contains("no law broken"), "{text}");
    assert!(!text.contains("anrs"), "{text}");
}

#[test]
fn invalid_input_gets_typed_errors() {
    let v = json(&["fuzz", "riemann", "--invalid", "--cases", "500", "--precision", "both", "--json"]);
    assert_eq!(v["failures"], 0, "{v}");
    assert!(v["checks"].as_u64().expect("checks") > 10_000);
}

#[test]
fn bad_arguments_exit_2_with_one_error_line() {
    for args in [
        &["fuzz", "riemann", "--solver", "roe"][..],
        &["fuzz", "riemann", "--cases", "0"],
        &["fuzz", "riemann", "--cases", "-3"],
        &["fuzz", "riemann", "--threads", "0"],
        &["fuzz", "riemann", "--precision", "f16"],
        &["fuzz", "riemann", "--time-limit", "-1"],
        &["fuzz", "riemann", "--seed", "x"],
        &["fuzz", "kernels"],
    ] {
        let out = gdisph(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: "), "{args:?}: {err}");
    }
}
