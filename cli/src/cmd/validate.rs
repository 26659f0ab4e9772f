//! `gdisph validate`: a snapshot against its problem's exact solution.
//!
//! The problem's parameters come from the snapshot's metadata when it records them (our
//! snapshots), else from the problem flags with the problem's defaults (SWIFT's, GADGET's and
//! other codes' files). A flag given for one of our snapshots must agree with what the snapshot
//! records: a contradicting flag is an error (exit 2) rather than a silent choice, because the
//! answer would be about a different problem than the one that was run.

use crate::CliError;
use crate::problem::{ProblemArgs, ProblemName, RegionArgs};
use clap::Args;
use gdisph_driver::problems::{KelvinHelmholtzVariant, Problem, ShockTube};
use gdisph_snapshot::Snapshot;
use gdisph_validation::checker::{self, Extras, Options, Quantity, Report, Thresholds};
use serde_json::{Map, Value, json};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `gdisph validate`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ValidateArgs {
    /// The snapshot: our HDF5, SWIFT/GADGET-layout HDF5, or CSV.
    pub snapshot: PathBuf,
    /// The problem (default: the one the snapshot records).
    #[arg(long, value_enum)]
    pub problem: Option<ProblemName>,
    /// Problem parameters (for snapshots that do not record them).
    #[command(flatten)]
    pub params: ProblemArgs,
    /// The region compared (`--xmin`, `--xmax`).
    #[command(flatten)]
    pub region: RegionArgs,
    /// Absolute L1 thresholds replacing the defaults: rho=A,v=B,p=C,u=D (any subset).
    #[arg(long, value_name = "FIELD=L1,...", value_parser = parse_thresholds)]
    pub max_l1: Option<Thresholds>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Wrap coordinates that lie outside the periodic box [box_lo, box_lo + BoxSize) into it
    /// (box_lo: 0, or what our snapshots record). Without it such a snapshot is refused (exit 2).
    #[arg(long)]
    pub wrap: bool,
}

fn parse_thresholds(s: &str) -> Result<Thresholds, String> {
    Thresholds::parse(s).map_err(|e| e.to_string())
}

/// Whether problem `name` is of the same kind as `recorded` (and, for `sod` and `strong-shock`,
/// has their states).
fn same_kind(name: ProblemName, recorded: &Problem) -> bool {
    match (name, recorded) {
        (ProblemName::Riemann, Problem::ShockTube(_)) => true,
        (ProblemName::Sod, Problem::ShockTube(t)) => states_of(t, &ShockTube::sod()),
        (ProblemName::StrongShock, Problem::ShockTube(t)) => states_of(t, &ShockTube::strong_shock()),
        (ProblemName::Sedov, Problem::Sedov(_)) => true,
        (ProblemName::PressureEquilibrium, Problem::PressureEquilibrium(_)) => true,
        (ProblemName::KelvinHelmholtz, Problem::KelvinHelmholtz(k)) => k.variant == KelvinHelmholtzVariant::Seed,
        (ProblemName::KelvinHelmholtzMcnally, Problem::KelvinHelmholtz(k)) => {
            k.variant == KelvinHelmholtzVariant::McNally
        }
        _ => false,
    }
}

fn states_of(t: &ShockTube, default: &ShockTube) -> bool {
    t.left == default.left && t.right == default.right
}

fn recorded_name(p: &Problem) -> &'static str {
    match p {
        Problem::KelvinHelmholtz(_) => p.name(),
        _ => checker::problem_label(p),
    }
}

/// `a` and `b` agree to rounding (the metadata stores f64s; flags are parsed from decimals).
fn agree(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

/// The problem to check `snapshot` (read from `path`) against, and its label.
pub fn resolve_problem(
    name: Option<ProblemName>,
    params: &ProblemArgs,
    snapshot: &Snapshot,
    path: &Path,
) -> Result<(Problem, &'static str), CliError> {
    let Some(recorded) = Problem::from_metadata(&snapshot.metadata) else {
        let name = name.ok_or_else(|| {
            CliError::input(format!("{}: the snapshot records no problem: give --problem", path.display()))
        })?;
        return Ok((params.problem(name)?, name.name()));
    };
    if let Some(name) = name
        && !same_kind(name, &recorded)
    {
        return Err(CliError::input(format!(
            "{}: the snapshot records the {} problem, not {name} (omit --problem to use the recorded one)",
            path.display(),
            recorded_name(&recorded)
        )));
    }
    let label = name.map(ProblemName::name).unwrap_or_else(|| recorded_name(&recorded));
    let contradiction = |flag: &str, given: String, recorded: String| {
        CliError::input(format!(
            "{}: {flag} {given} contradicts the snapshot's recorded {recorded} (omit the flag to use the recorded value)",
            path.display()
        ))
    };
    let not_applicable =
        |flag: &str| CliError::input(format!("{flag} does not apply to the {} problem", recorded_name(&recorded)));
    let triple = |v: [f64; 3]| format!("{},{},{}", v[0], v[1], v[2]);
    let check3 = |flag: &str, given: Option<[f64; 3]>, rec: Option<[f64; 3]>| -> Result<(), CliError> {
        match (given, rec) {
            (None, _) => Ok(()),
            (Some(_), None) => Err(not_applicable(flag)),
            (Some(g), Some(r)) if g.iter().zip(&r).all(|(a, b)| agree(*a, *b)) => Ok(()),
            (Some(g), Some(r)) => Err(contradiction(flag, triple(g), triple(r))),
        }
    };
    let check1 = |flag: &str, given: Option<f64>, rec: Option<f64>| -> Result<(), CliError> {
        match (given, rec) {
            (None, _) => Ok(()),
            (Some(_), None) => Err(not_applicable(flag)),
            (Some(g), Some(r)) if agree(g, r) => Ok(()),
            (Some(g), Some(r)) => Err(contradiction(flag, g.to_string(), r.to_string())),
        }
    };
    let (tube, sedov, p0) = match &recorded {
        Problem::ShockTube(t) => (Some(t), None, None),
        Problem::Sedov(s) => (None, Some(s), None),
        Problem::PressureEquilibrium(p) => (None, None, Some(p.p0)),
        Problem::KelvinHelmholtz(k) => (None, None, Some(k.p0)),
    };
    check3("--left", params.left, tube.map(|t| t.left))?;
    check3("--right", params.right, tube.map(|t| t.right))?;
    check1("--x0", params.x0, tube.map(|t| t.x0))?;
    check1("--energy", params.energy, sedov.map(|s| s.energy))?;
    check1("--rho0", params.rho0, sedov.map(|s| s.rho0))?;
    check3("--center", params.center, sedov.map(|s| s.center))?;
    check1("--p0", params.p0, p0)?;
    check1("--gamma", params.gamma, Some(recorded.gamma()))?;
    Ok((recorded, label))
}

/// Reads a snapshot, the error naming the file.
pub fn read_snapshot(path: &Path) -> Result<Snapshot, CliError> {
    Snapshot::read(path).map_err(CliError::input)
}

/// Checks that `snapshot` (read from `path`) is physical (positive densities and masses,
/// non-negative u and p) and that its coordinates lie in its periodic box, or wraps them into the
/// box when `wrap` is set; the errors name the file, the dataset and the particle index.
pub fn check_snapshot(snapshot: &mut Snapshot, path: &Path, wrap: bool) -> Result<(), CliError> {
    snapshot.check_physical(path).map_err(CliError::input)?;
    let lo = [checker::box_lo(snapshot, 0), checker::box_lo(snapshot, 1), checker::box_lo(snapshot, 2)];
    if wrap {
        snapshot.wrap_into_box(lo);
        return Ok(());
    }
    snapshot
        .check_in_box(path, lo)
        .map_err(|e| CliError::input(format!("{e}, or pass --wrap to wrap them into the box")))
}

/// Runs `gdisph validate`.
pub fn run(a: &ValidateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let mut snapshot = read_snapshot(&a.snapshot)?;
    check_snapshot(&mut snapshot, &a.snapshot, a.wrap)?;
    let (problem, label) = resolve_problem(a.problem, &a.params, &snapshot, &a.snapshot)?;
    let options = Options { region: a.region.region(&problem)?, max_l1: a.max_l1.unwrap_or_default() };
    let report = checker::validate(&snapshot, &problem, &options)
        .map_err(|e| CliError::input(format!("{}: {e}", a.snapshot.display())))?;
    if a.json {
        writeln!(out, "{}", report_json(&report, label, &a.snapshot))?;
    } else {
        write_table(out, &report, label, &a.snapshot)?;
    }
    check_passed(&report, &a.snapshot)
}

/// `Ok` when the report passed, else a failed check naming the fields over their thresholds.
pub fn check_passed(report: &Report, path: &Path) -> Result<(), CliError> {
    if report.pass {
        return Ok(());
    }
    let failed: Vec<String> = report
        .fields
        .iter()
        .filter(|f| !f.pass)
        .map(|f| format!("L1({}) = {:.3e} > {:.3e}", f.quantity.name(), f.norms.l1, f.threshold.unwrap_or(0.0)))
        .collect();
    Err(CliError::CheckFailed(format!("{}: {}", path.display(), failed.join(", "))))
}

fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map(Value::Number).unwrap_or(Value::Null)
}

/// The report as the JSON object `validate --json` prints.
pub fn report_json(report: &Report, label: &str, path: &Path) -> Value {
    let per_field = |f: &dyn Fn(Quantity) -> Value| -> Value {
        Value::Object(Quantity::ALL.iter().map(|&q| (q.name().to_string(), f(q))).collect::<Map<_, _>>())
    };
    let get = |q: Quantity| report.field(q);
    let mut v = json!({
        "file": path.display().to_string(),
        "problem": label,
        "time": num(report.time),
        "n_particles": report.n_particles,
        "n_compared": report.n_compared,
        "velocity": report.velocity,
        "gamma": num(report.problem.gamma()),
        "support_radius": report.support_radius.map_or(Value::Null, num),
        "l1": per_field(&|q| get(q).map_or(Value::Null, |f| num(f.norms.l1))),
        "l1_normalised": per_field(&|q| get(q).and_then(|f| f.norms.l1_normalised).map_or(Value::Null, num)),
        "linf": per_field(&|q| get(q).map_or(Value::Null, |f| num(f.norms.linf))),
        "thresholds": per_field(&|q| get(q).and_then(|f| f.threshold).map_or(Value::Null, num)),
        "pass": report.pass,
    });
    let extras = match report.extras {
        Extras::ShockTube { region } => json!({ "region": [num(region.0), num(region.1)], "x0": match report.problem {
            Problem::ShockTube(t) => num(t.x0),
            _ => Value::Null,
        }}),
        Extras::Sedov { region, shock_radius_exact, estimate, shock_radius_error, u_min_radius } => json!({
            "region": [num(region.0), if region.1.is_finite() { num(region.1) } else { Value::Null }],
            "shock_radius_exact": num(shock_radius_exact),
            "shock_radius": estimate.map_or(Value::Null, |e| num(e.radius)),
            "shock_radius_error": shock_radius_error.map_or(Value::Null, num),
            "shock_density_misfit": estimate.map_or(Value::Null, |e| num(e.density_misfit)),
            "u_min_radius": num(u_min_radius),
        }),
        Extras::PressureEquilibrium {
            max_pressure_deviation,
            l1_pressure_deviation,
            rms_pressure_deviation,
            max_speed,
        } => json!({
            "max_pressure_deviation": num(max_pressure_deviation),
            "l1_pressure_deviation": num(l1_pressure_deviation),
            "rms_pressure_deviation": num(rms_pressure_deviation),
            "max_speed": num(max_speed),
        }),
        Extras::KelvinHelmholtz { mode_amplitude, wavelength, initial_amplitude, growth_time } => json!({
            "mode_amplitude": num(mode_amplitude),
            "wavelength": num(wavelength),
            "initial_amplitude": num(initial_amplitude),
            "growth_time": num(growth_time),
        }),
    };
    if let (Value::Object(m), Value::Object(e)) = (&mut v, extras) {
        m.extend(e);
    }
    v
}

fn sci(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), |x| format!("{x:.3e}"))
}

/// The table `validate` prints.
pub fn write_table(out: &mut dyn Write, report: &Report, label: &str, path: &Path) -> Result<(), CliError> {
    let compared = match report.extras {
        Extras::ShockTube { region } => format!(", {} in {} <= x <= {}", report.n_compared, region.0, region.1),
        Extras::Sedov { region, .. } if region != (0.0, f64::INFINITY) => {
            format!(", {} in {} <= r <= {}", report.n_compared, region.0, region.1)
        }
        _ => String::new(),
    };
    let support = report.support_radius.map_or_else(String::new, |h| format!("; median kernel support H = {h:.4}"));
    writeln!(
        out,
        "{}: {label} at t = {}, {} particles{compared}{support}",
        path.display(),
        report.time,
        report.n_particles
    )?;
    if !report.fields.is_empty() {
        writeln!(
            out,
            "{:<6} {:>11} {:>14} {:>11} {:>11}  result",
            "field", "L1", "L1/max|exact|", "Linf", "threshold"
        )?;
        for f in &report.fields {
            let name = if f.quantity == Quantity::V { report.velocity } else { f.quantity.name() };
            writeln!(
                out,
                "{:<6} {:>11} {:>14} {:>11} {:>11}  {}",
                name,
                sci(Some(f.norms.l1)),
                sci(f.norms.l1_normalised),
                sci(Some(f.norms.linf)),
                sci(f.threshold),
                match (f.threshold, f.pass) {
                    (None, _) => "-",
                    (_, true) => "pass",
                    (_, false) => "FAIL",
                }
            )?;
        }
    }
    match report.extras {
        Extras::ShockTube { .. } => {}
        Extras::Sedov { shock_radius_exact, estimate, shock_radius_error, u_min_radius, .. } => {
            writeln!(
                out,
                "shock radius {} (exact {shock_radius_exact:.5}), error {}; u compared for r >= {u_min_radius:.4}",
                estimate.map_or_else(|| "not found".into(), |e| format!("{:.5}", e.radius)),
                shock_radius_error.map_or_else(|| "-".into(), |e| format!("{:+.2}%", 100.0 * e)),
            )?;
        }
        Extras::PressureEquilibrium {
            max_pressure_deviation,
            l1_pressure_deviation,
            rms_pressure_deviation,
            max_speed,
        } => {
            writeln!(
                out,
                "max |p - p0|/p0 = {max_pressure_deviation:.3e}, mean {l1_pressure_deviation:.3e}, rms {rms_pressure_deviation:.3e}; max |v| = {max_speed:.3e}"
            )?;
        }
        Extras::KelvinHelmholtz { mode_amplitude, wavelength, initial_amplitude, growth_time } => {
            writeln!(
                out,
                "mode amplitude M = {mode_amplitude:.4e} (McNally et al. 2012, wavelength {wavelength:.4}; initial {initial_amplitude}, tau_KH = {growth_time:.4}); no L1: no pointwise exact solution"
            )?;
        }
    }
    writeln!(out, "{}", if report.pass { "pass" } else { "FAIL" })?;
    Ok(())
}
