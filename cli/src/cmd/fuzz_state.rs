//! The mergeable state of a `gdisph fuzz riemann` report: the `"state"` object of its JSON,
//! from which `gdisph fuzz merge` (and the MPI reduction) rebuilds the [`Report`] exactly.
//!
//! The summaries beside it in the JSON (`p99_rel_err_p_star`, …) are derived numbers and cannot
//! be merged; the state holds what they are derived from: every exact count, the error
//! histograms' occupied bins, zeros and exact maxima, and the kept failures, already shrunk.
//! Numbers are written round-trip exact (serde_json's `float_roundtrip`); the non-finite ones
//! JSON cannot hold as the strings `"inf"`, `"-inf"` and `"NaN"`.

use crate::CliError;
use gdisph_kernel::riemann::laws::{Law, Violation};
use gdisph_validation::fuzz::cases::FAMILIES;
use gdisph_validation::fuzz::{Failure, Histogram, Problem, Report, SolverReport, Tally};
use gdisph_validation::shard::Shard;
use serde_json::{Map, Value, json};
use std::time::Duration;

/// The exact counts of a [`Tally`], by field name: the one list that writing and reading the
/// state go through. Adding a count to `Tally` is adding its name here; forgetting to is a
/// compile error (the exhaustive pattern below names every field).
macro_rules! exact_counts {
    ($($field:ident),* $(,)?) => {
        fn counts_json(t: &Tally) -> Map<String, Value> {
            let Tally { $($field,)* not_representable_by_family, by_law: _, err_p: _, err_u: _, kept: _ } = t;
            let mut m = Map::new();
            $(m.insert(stringify!($field).to_owned(), json!($field));)*
            m.insert("not_representable_by_family".to_owned(), json!(not_representable_by_family));
            m
        }

        fn counts_from(t: &mut Tally, m: &Value, at: &str) -> Result<(), String> {
            $(t.$field = uint(&m[stringify!($field)], &format!("{at}.{}", stringify!($field)))?;)*
            let at = format!("{at}.not_representable_by_family");
            let by_family = array(&m["not_representable_by_family"], &at)?;
            if by_family.len() != t.not_representable_by_family.len() {
                return Err(format!("{at}: {} families, expected {}", by_family.len(), t.not_representable_by_family.len()));
            }
            for (k, v) in by_family.iter().enumerate() {
                t.not_representable_by_family[k] = uint(v, &format!("{at}[{k}]"))?;
            }
            Ok(())
        }
    };
}

exact_counts!(cases, failures, non_finite, overflow, unrepresentable, not_representable, ill_conditioned, unresolved);

/// `x` for the state: a number, or a string for the non-finite values.
fn float(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else if x.is_nan() {
        json!("NaN")
    } else if x > 0.0 {
        json!("inf")
    } else {
        json!("-inf")
    }
}

fn float_from(v: &Value, at: &str) -> Result<f64, String> {
    match v {
        Value::Number(n) => n.as_f64().ok_or_else(|| format!("{at}: not a number")),
        Value::String(s) if s == "NaN" => Ok(f64::NAN),
        Value::String(s) if s == "inf" => Ok(f64::INFINITY),
        Value::String(s) if s == "-inf" => Ok(f64::NEG_INFINITY),
        Value::Null => Err(format!("{at}: missing")),
        _ => Err(format!("{at}: not a number")),
    }
}

pub(crate) fn uint(v: &Value, at: &str) -> Result<u64, String> {
    v.as_u64().ok_or_else(|| if v.is_null() { format!("{at}: missing") } else { format!("{at}: not a count") })
}

pub(crate) fn text<'a>(v: &'a Value, at: &str) -> Result<&'a str, String> {
    v.as_str().ok_or_else(|| format!("{at}: missing or not a string"))
}

pub(crate) fn array<'a>(v: &'a Value, at: &str) -> Result<&'a Vec<Value>, String> {
    v.as_array().ok_or_else(|| format!("{at}: missing or not an array"))
}

fn precision_from(s: &str, at: &str) -> Result<&'static str, String> {
    match s {
        "f32" => Ok("f32"),
        "f64" => Ok("f64"),
        _ => Err(format!("{at}: '{s}' is not f32 or f64")),
    }
}

/// A histogram's state: zeros, exact maximum and occupied bins.
pub(crate) fn histogram_json(h: &Histogram) -> Value {
    let bins: Vec<[u64; 2]> = h.occupied().map(|(b, n)| [b as u64, n]).collect();
    json!({ "zeros": h.zeros(), "max": float(h.max()), "bins": bins })
}

/// The histogram of a state written by [`histogram_json`]; errors name the field `at`.
pub(crate) fn histogram_from(v: &Value, at: &str) -> Result<Histogram, String> {
    let mut bins = Vec::new();
    for (i, b) in array(&v["bins"], &format!("{at}.bins"))?.iter().enumerate() {
        let at = format!("{at}.bins[{i}]");
        let pair = array(b, &at)?;
        let (Some(bin), Some(n)) = (pair.first().and_then(Value::as_u64), pair.get(1).and_then(Value::as_u64)) else {
            return Err(format!("{at}: not a [bin, count] pair"));
        };
        bins.push((bin as usize, n));
    }
    let zeros = uint(&v["zeros"], &format!("{at}.zeros"))?;
    let max = float_from(&v["max"], &format!("{at}.max"))?;
    Histogram::from_parts(zeros, &bins, max).ok_or_else(|| format!("{at}: a bin out of range or a NaN maximum"))
}

fn problem_json(p: &Problem) -> Value {
    json!({ "gamma": float(p.gamma), "left": p.left.map(float), "right": p.right.map(float) })
}

fn problem_from(v: &Value, at: &str) -> Result<Problem, String> {
    let triple = |side: &str| -> Result<[f64; 3], String> {
        let at = format!("{at}.{side}");
        let a = array(&v[side], &at)?;
        if a.len() != 3 {
            return Err(format!("{at}: not three numbers"));
        }
        Ok([float_from(&a[0], &at)?, float_from(&a[1], &at)?, float_from(&a[2], &at)?])
    };
    Ok(Problem {
        gamma: float_from(&v["gamma"], &format!("{at}.gamma"))?,
        left: triple("left")?,
        right: triple("right")?,
    })
}

fn failure_json(f: &Failure) -> Value {
    json!({
        "case": f.case,
        "family": f.family.name(),
        "precision": f.precision,
        "law": f.violation.law.name(),
        "quantity": f.violation.quantity,
        "got": float(f.violation.got),
        "expected": float(f.violation.expected),
        "tolerance": float(f.violation.tolerance),
        "problem": problem_json(&f.problem),
        "partner": f.partner.as_ref().map(problem_json),
        "partner_precision": f.partner_precision,
        "message": f.message,
        "shrunk": f.shrunk,
    })
}

fn failure_from(v: &Value, at: &str) -> Result<Failure, String> {
    let field = |k: &str| format!("{at}.{k}");
    let family = text(&v["family"], &field("family"))?;
    let family = FAMILIES
        .iter()
        .map(|f| f.0)
        .find(|f| f.name() == family)
        .ok_or_else(|| format!("{}: unknown family '{family}'", field("family")))?;
    let law = text(&v["law"], &field("law"))?;
    let law = Law::ALL
        .into_iter()
        .find(|l| l.name() == law)
        .ok_or_else(|| format!("{}: unknown law '{law}'", field("law")))?;
    // `Violation::quantity` is a `&'static str` naming what the check compared; a merge reads
    // a handful of them (at most KEEP_PER_LAW per law and tally) once per process, so leaking
    // them is cheaper and clearer than widening the engine's type for this reader.
    let quantity: &'static str = Box::leak(text(&v["quantity"], &field("quantity"))?.to_owned().into_boxed_str());
    let partner = match &v["partner"] {
        Value::Null => None,
        p => Some(problem_from(p, &field("partner"))?),
    };
    let partner_precision = match &v["partner_precision"] {
        Value::Null => None,
        p => Some(precision_from(text(p, &field("partner_precision"))?, &field("partner_precision"))?),
    };
    let message = match &v["message"] {
        Value::Null => None,
        m => Some(text(m, &field("message"))?.to_owned()),
    };
    Ok(Failure {
        case: uint(&v["case"], &field("case"))?,
        family,
        precision: precision_from(text(&v["precision"], &field("precision"))?, &field("precision"))?,
        violation: Violation {
            law,
            quantity,
            got: float_from(&v["got"], &field("got"))?,
            expected: float_from(&v["expected"], &field("expected"))?,
            tolerance: float_from(&v["tolerance"], &field("tolerance"))?,
        },
        problem: problem_from(&v["problem"], &field("problem"))?,
        partner,
        partner_precision,
        message,
        shrunk: v["shrunk"].as_bool().ok_or_else(|| format!("{}: missing or not a boolean", field("shrunk")))?,
    })
}

fn tally_json(precision: &str, t: &Tally) -> Value {
    let by_law: Map<String, Value> = Law::ALL
        .iter()
        .filter(|l| t.by_law[l.index()] > 0)
        .map(|l| (l.name().to_owned(), json!(t.by_law[l.index()])))
        .collect();
    json!({
        "precision": precision,
        "counts": counts_json(t),
        "by_law": by_law,
        "err_p": histogram_json(&t.err_p),
        "err_u": histogram_json(&t.err_u),
        "kept": t.kept.iter().map(failure_json).collect::<Vec<_>>(),
    })
}

fn tally_from(v: &Value, at: &str) -> Result<(&'static str, Tally), String> {
    let precision = precision_from(text(&v["precision"], &format!("{at}.precision"))?, &format!("{at}.precision"))?;
    let mut t = Tally::default();
    counts_from(&mut t, &v["counts"], &format!("{at}.counts"))?;
    let by_law = v["by_law"].as_object().ok_or_else(|| format!("{at}.by_law: missing or not an object"))?;
    for (name, n) in by_law {
        let law = Law::ALL
            .into_iter()
            .find(|l| l.name() == name)
            .ok_or_else(|| format!("{at}.by_law: unknown law '{name}'"))?;
        t.by_law[law.index()] = uint(n, &format!("{at}.by_law.{name}"))?;
    }
    t.err_p = histogram_from(&v["err_p"], &format!("{at}.err_p"))?;
    t.err_u = histogram_from(&v["err_u"], &format!("{at}.err_u"))?;
    for (i, f) in array(&v["kept"], &format!("{at}.kept"))?.iter().enumerate() {
        t.kept.push(failure_from(f, &format!("{at}.kept[{i}]"))?);
    }
    Ok((precision, t))
}

/// The state of `report`, whose kept failures are the shrunk ones the report prints.
pub fn state_json(report: &Report) -> Value {
    json!({
        "seed": report.seed,
        "requested_cases": report.requested,
        "shard": report.shard.to_string(),
        "cases": report.cases,
        "time_limit_reached": report.time_limit_reached,
        "elapsed_s": report.elapsed.as_secs_f64(),
        "solvers": report.solvers.iter().map(|s| json!({
            "name": s.name,
            "tallies": s.tallies.iter().map(|(p, t)| tally_json(p, t)).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

/// The report whose state `v` is (the `"state"` object of a report's JSON); errors name the
/// field, for the caller to prefix with the file.
pub fn report_from(v: &Value) -> Result<Report, String> {
    if !v.is_object() {
        return Err("no \"state\" object (written by `gdisph fuzz riemann --json`?)".into());
    }
    let shard = text(&v["shard"], "state.shard")?;
    let shard = Shard::parse(shard).map_err(|e| format!("state.shard: {e}"))?;
    let elapsed = float_from(&v["elapsed_s"], "state.elapsed_s")?;
    let mut solvers = Vec::new();
    for (i, s) in array(&v["solvers"], "state.solvers")?.iter().enumerate() {
        let at = format!("state.solvers[{i}]");
        let mut tallies = Vec::new();
        for (j, t) in array(&s["tallies"], &format!("{at}.tallies"))?.iter().enumerate() {
            tallies.push(tally_from(t, &format!("{at}.tallies[{j}]"))?);
        }
        solvers.push(SolverReport { name: text(&s["name"], &format!("{at}.name"))?.to_owned(), tallies });
    }
    Ok(Report {
        seed: uint(&v["seed"], "state.seed")?,
        cases: uint(&v["cases"], "state.cases")?,
        requested: uint(&v["requested_cases"], "state.requested_cases")?,
        shard,
        time_limit_reached: v["time_limit_reached"].as_bool().ok_or("state.time_limit_reached: missing")?,
        elapsed: Duration::try_from_secs_f64(elapsed).map_err(|_| "state.elapsed_s: not a duration".to_string())?,
        solvers,
    })
}

/// The report of one part from its JSON bytes; `name` (a file, an MPI rank) prefixes errors.
pub fn parse_part(bytes: &[u8], name: &str) -> Result<Report, CliError> {
    let v: Value =
        serde_json::from_slice(bytes).map_err(|e| CliError::input(format!("{name}: not a fuzz report: {e}")))?;
    report_from(&v["state"]).map_err(|e| CliError::input(format!("{name}: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use gdisph_validation::fuzz::cases::Family;

    #[test]
    fn the_state_reads_back_to_the_same_report() {
        let mut t = Tally { cases: 10, failures: 2, non_finite: 1, unresolved: 3, ..Tally::default() };
        t.by_law[Law::Mirror.index()] = 2;
        for x in [0.0, 1e-300, 3e-17, 0.5, 1e30, f64::INFINITY] {
            t.err_p.add(x);
            t.err_u.add(x * 0.1);
        }
        let problem = Problem { gamma: 1.4, left: [1.0, -0.0, 1e-10], right: [f64::MIN_POSITIVE, 0.1, 0.0] };
        t.kept.push(Failure {
            case: 7,
            family: Family::NearVacuum,
            precision: "f32",
            violation: Violation { law: Law::Mirror, quantity: "u*", got: f64::NAN, expected: -0.0, tolerance: 0.0 },
            problem,
            partner: Some(problem),
            partner_precision: Some("f64"),
            message: Some("a \"quoted\" message".into()),
            shrunk: true,
        });
        let report = Report {
            seed: 3,
            cases: 10,
            requested: 30,
            shard: Shard::new(1, 3).unwrap(),
            time_limit_reached: false,
            elapsed: Duration::from_millis(1500),
            solvers: vec![SolverReport { name: "exact".into(), tallies: vec![("f32", t)] }],
        };
        let text = serde_json::to_string(&json!({ "state": state_json(&report) })).unwrap();
        let back = parse_part(text.as_bytes(), "part.json").expect("reads back");
        // NaN ≠ NaN: compare the violation's bits, then the rest with it replaced.
        let (a, b) = (&report.solvers[0].tallies[0].1.kept[0], &back.solvers[0].tallies[0].1.kept[0]);
        assert!(b.violation.got.is_nan() && b.violation.expected.to_bits() == (-0.0f64).to_bits());
        assert_eq!(b.problem.left[1].to_bits(), (-0.0f64).to_bits());
        let strip = |mut r: Report| {
            r.solvers[0].tallies[0].1.kept[0].violation.got = 0.0;
            r
        };
        assert_eq!(a.problem, b.problem);
        assert_eq!(strip(back), strip(report));
    }

    #[test]
    fn a_damaged_state_names_the_field() {
        let e =
            parse_part(br#"{"state": {"shard": "1/2", "elapsed_s": 1.0, "solvers": [{"name": "exact"}]}}"#, "p.json")
                .unwrap_err()
                .to_string();
        assert_eq!(e, "p.json: state.solvers[0].tallies: missing or not an array");
        let e = parse_part(b"{}", "p.json").unwrap_err().to_string();
        assert!(e.starts_with("p.json: no \"state\" object"), "{e}");
    }
}
