//! `gdisph precision`: f32 against f64.
//!
//! - `gdisph precision <problem>`: the problem in f32 and in f64 in each dimension: the L1 error
//!   of each run against the exact solution, the L1 difference between the two runs particle by
//!   particle, the energy and momentum drift, the wall time and peak heap of each, and a figure
//!   of the two final states overlaid per dimension;
//! - `gdisph precision kernels`: every kernel's W, ∇W and ∂W/∂h in f32 against f64 over
//!   q ∈ [0, 1] in D = 1, 2, 3;
//! - `gdisph precision riemann`: every Riemann solver's p* and u* in f32 against f64 over the
//!   seeded ensemble.
//!
//! See [`gdisph_validation::study::precision`] for the definitions.

use crate::CliError;
use crate::cmd::precision_state;
use crate::cmd::run::SchemeArgs;
use crate::cmd::runs::{self, Failed, Job};
use crate::figure::map_grid;
use crate::figure::snapshots::{Canvas, draw};
use crate::markdown::{Table, num};
use crate::problem::{ProblemArgs, ProblemName, RegionArgs};
use crate::{args, cmd};
use clap::{Args, ValueEnum};
use gdisph_driver::problems::Problem;
use gdisph_validation::checker::{Options, Quantity};
use gdisph_validation::shard::Shard;
use gdisph_validation::study::precision::{
    Difference, ErrorStats, KERNEL_MAGNITUDE_FLOOR, KernelPrecision, SolverPrecision, kernel_precision,
    riemann_precision, run_difference,
};
use gdisph_validation::study::{Outcome, run_validated};
use serde_json::{Value, json};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What `gdisph precision` compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// Every smoothing kernel.
    Kernels,
    /// Every Riemann solver.
    Riemann,
    /// A test problem run in both precisions.
    Problem(ProblemName),
    /// Merge the `--json` outputs of the shards of `precision kernels` or `precision riemann`.
    Merge,
}

fn parse_target(s: &str) -> Result<Target, String> {
    match s {
        "kernels" => Ok(Target::Kernels),
        "riemann" => Ok(Target::Riemann),
        "merge" => Ok(Target::Merge),
        _ => ProblemName::from_str(s, false)
            .map(Target::Problem)
            .map_err(|_| format!("'{s}': expected kernels, riemann or a problem (sod, strong-shock, sedov, ...)")),
    }
}

/// Arguments of `gdisph precision`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
#[command(mut_arg("scheme", |a| a.required(false).default_value("gdisph")))]
#[command(mut_arg("dim", |a| a.long("single-dim").hide(true)))]
#[command(mut_arg("precision", |a| a.long("single-precision").hide(true)))]
pub struct PrecisionArgs {
    /// `kernels`, `riemann`, or a problem: sod, strong-shock, riemann-problem flags, sedov,
    /// pressure-equilibrium, kelvin-helmholtz; or `merge PART.json…`.
    #[arg(value_parser = parse_target)]
    pub target: Target,
    /// `merge`: the `--json` outputs of every shard of one `precision kernels` or
    /// `precision riemann` run.
    #[arg(value_name = "PART.json")]
    pub parts: Vec<PathBuf>,
    /// Kernels and Riemann: only shard K of N (numbered from 1) of the sample points or cases
    /// (a contiguous block); the shards' `--json` outputs merge with `precision merge`.
    /// A problem: only shard K of N of its runs (run i, counted from 0 in the order 1D f32,
    /// 1D f64, 2D f32, …, belongs to shard i mod N + 1), written under `--out`; merge the
    /// folders with `--merge`.
    #[arg(long, value_parser = args::shard, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// A problem: run nothing, assemble the tables and figures from the `--out` folders of
    /// every shard of this precision study (the same flags), comma-separated.
    #[arg(long, value_delimiter = ',', value_name = "DIR,...")]
    pub merge: Vec<PathBuf>,
    /// Problem parameters.
    #[command(flatten)]
    pub params: ProblemArgs,
    /// Scheme and run parameters (the precision is both).
    #[command(flatten)]
    pub run: SchemeArgs,
    /// The dimensions (default: 1,2,3 for shock tubes and Sedov, 2 for the 2D problems).
    #[arg(long, value_delimiter = ',', value_parser = args::dimension)]
    pub dims: Option<Vec<usize>>,
    /// Kernels: sample points over q ∈ [0, 1].
    #[arg(long, value_parser = crate::cmd::riemann::count, default_value_t = 10000)]
    pub samples: usize,
    /// Riemann: problems drawn from the fuzzer's mix of distributions.
    #[arg(long, default_value_t = 100000)]
    pub cases: u64,
    /// Riemann: the fuzzer's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print one JSON object instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// Also write precision-TARGET.md (and, for a problem, one figure per dimension) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `gdisph precision`.
pub fn run(a: &PrecisionArgs, out: &mut dyn Write) -> Result<(), CliError> {
    // A shard's --out receives its runs and is created; otherwise it must exist.
    if let Some(dir) = &a.out
        && !dir.is_dir()
        && a.shard.is_none()
    {
        return Err(CliError::input(format!("--out {}: not a folder", dir.display())));
    }
    if (a.shard.is_some() || !a.merge.is_empty()) && matches!(a.target, Target::Merge) {
        return Err(CliError::input("precision merge: --shard and --merge are for the other targets"));
    }
    if !a.parts.is_empty() && a.target != Target::Merge {
        return Err(CliError::input(format!("unexpected argument '{}'", a.parts[0].display())));
    }
    // Under MPI the ranks are the shards of the samples or cases; a problem's runs are split
    // by `runs::outcomes`.
    let ranks = crate::ranks::Ranks::current();
    let shard = match a.target {
        Target::Kernels | Target::Riemann => ranks.shard_of(a.shard)?,
        _ => a.shard.unwrap_or(Shard::WHOLE),
    };
    let (name, text, json) = match a.target {
        Target::Kernels => {
            kernels_report(&KernelRows { samples: a.samples, shard, rows: kernel_precision(a.samples, shard) })
        }
        Target::Riemann => riemann_report(&RiemannRows {
            cases: a.cases,
            seed: a.seed,
            shard,
            rows: riemann_precision(a.cases, a.seed, shard),
        }),
        Target::Problem(p) => match problem(a, p, out)? {
            Some(r) => r,
            None => return Ok(()),
        },
        Target::Merge => merge(&a.parts)?,
    };
    let (name, text, json) = if ranks.is_parallel() && matches!(a.target, Target::Kernels | Target::Riemann) {
        // Each rank's JSON, with its state, gathered and merged on rank 0 as `precision merge`
        // merges files.
        let Some(parts) = ranks.gather(json.to_string().into_bytes())? else { return Ok(()) };
        let named = parts.into_iter().enumerate().map(|(rank, b)| (format!("rank {rank}"), b)).collect();
        report_of(precision_state::merge_parts(named)?)
    } else {
        (name, text, json)
    };
    if a.json {
        writeln!(out, "{json}")?;
    } else {
        write!(out, "{text}")?;
    }
    if let Some(dir) = &a.out {
        let path = dir.join(format!("precision-{name}.md"));
        cmd::riemann::write_atomically(&path, |f| Ok(f.write_all(text.as_bytes())?))?;
    }
    Ok(())
}

fn stats_json(s: &ErrorStats) -> Value {
    json!({ "max": s.max(), "p99": s.p99(), "median": s.median(), "samples": s.samples() })
}

/// The rows of `precision kernels` (of one shard, or merged).
struct KernelRows {
    samples: usize,
    shard: Shard,
    rows: Vec<KernelPrecision>,
}

/// The rows of `precision riemann` (of one shard, or merged).
struct RiemannRows {
    cases: u64,
    seed: u64,
    shard: Shard,
    rows: Vec<SolverPrecision>,
}

fn kernels_report(k: &KernelRows) -> (String, String, Value) {
    let (rows, samples) = (&k.rows, k.samples);
    let mut t = Table::new(["kernel", "D", "W max", "W median", "∇W max", "∇W median", "∂W/∂h max", "∂W/∂h median"]);
    for r in rows {
        t.row([
            r.kernel.name().to_string(),
            r.dim.to_string(),
            num(Some(r.w.max())),
            num(Some(r.w.median())),
            num(Some(r.gradient.max())),
            num(Some(r.gradient.median())),
            num(Some(r.dw_dh.max())),
            num(Some(r.dw_dh.median())),
        ]);
    }
    let text = format!(
        "### Kernels: f32 against f64\n\n{}\nRelative error |f32 − f64|/|f64| over {} + 1 points q = r/H ∈ [0, 1] (h = 1, \
         r along the diagonal){}, leaving out values below {KERNEL_MAGNITUDE_FLOOR:e} of the function's largest; \
         medians to 12 % (the upper edge of their log bin), maxima exact; f32's ε = {:.3e}.\n",
        t.render(),
        samples,
        shard_note(k.shard),
        f32::EPSILON
    );
    let json = json!({
        "samples": samples,
        "shard": k.shard.to_string(),
        "kernels": rows.iter().map(|r| json!({
            "kernel": r.kernel.name(), "dim": r.dim,
            "w": stats_json(&r.w), "gradient": stats_json(&r.gradient), "dw_dh": stats_json(&r.dw_dh),
        })).collect::<Vec<_>>(),
        "state": precision_state::kernels_json(k.samples, k.shard, rows),
    });
    ("kernels".into(), text, json)
}

/// ", shard K/N only" for a shard's report, nothing for the whole.
fn shard_note(shard: Shard) -> String {
    if shard.is_whole() { String::new() } else { format!(", shard {shard} only") }
}

fn riemann_report(r: &RiemannRows) -> (String, String, Value) {
    let (rows, cases, seed) = (&r.rows, r.cases, r.seed);
    let mut t = Table::new([
        "solver",
        "p* cases",
        "p* median",
        "p* p99",
        "p* max",
        "u* median",
        "u* p99",
        "u* max",
        "f32 not representable",
        "disagreements",
    ]);
    for r in rows {
        t.row([
            r.solver.name().to_string(),
            r.p_star.samples().to_string(),
            num(Some(r.p_star.median())),
            num(Some(r.p_star.p99())),
            num(Some(r.p_star.max())),
            num(Some(r.u_star.median())),
            num(Some(r.u_star.p99())),
            num(Some(r.u_star.max())),
            r.not_representable.to_string(),
            r.disagreements.to_string(),
        ]);
    }
    let unrepresentable = rows.first().map_or(0, |r| r.unrepresentable);
    let text = format!(
        "### Riemann solvers: f32 against f64\n\n{}\n{cases} cases of the fuzzer's mix of distributions (seed \
         {seed}{}; `gdisph_validation::fuzz`), drawn in f64 and rounded to f32 ({unrepresentable} do not survive the \
         rounding and are left out); p*: |Δp*|/p* where p* is a normal f32 number, u*: |Δu*|/(|u*| + c_L + c_R); \
         medians and 99th percentiles to 12 % (the upper edge of their log bin), maxima exact; \
         f32 not representable: f32 answered `NotRepresentable` (outside the domain its arithmetic can solve, \
         even in the problem's own units) where f64 solved; disagreements: one precision solved and the other \
         did not otherwise. f32's ε = {:.3e}.\n",
        t.render(),
        shard_note(r.shard),
        f32::EPSILON
    );
    let json = json!({
        "cases": cases, "seed": seed, "shard": r.shard.to_string(), "unrepresentable": unrepresentable,
        "solvers": rows.iter().map(|r| json!({
            "solver": r.solver.name(), "p_star": stats_json(&r.p_star), "u_star": stats_json(&r.u_star),
            "disagreements": r.disagreements, "not_representable": r.not_representable,
        })).collect::<Vec<_>>(),
        "state": precision_state::riemann_json(cases, seed, r.shard, rows),
    });
    ("riemann".into(), text, json)
}

/// `gdisph precision merge`: the shards' `--json` outputs of one `precision kernels` or
/// `precision riemann` run, every shard once, merged into the report of the whole run.
fn merge(parts: &[PathBuf]) -> Result<(String, String, Value), CliError> {
    if parts.is_empty() {
        return Err(CliError::input("merge: give the shards' JSON files (PART.json…)"));
    }
    Ok(report_of(precision_state::read_parts(parts)?))
}

/// The report of merged rows, as the unsharded run prints it.
fn report_of(merged: precision_state::Merged) -> (String, String, Value) {
    match merged {
        precision_state::Merged::Kernels { samples, rows } => {
            kernels_report(&KernelRows { samples, shard: Shard::WHOLE, rows })
        }
        precision_state::Merged::Riemann { cases, seed, rows } => {
            riemann_report(&RiemannRows { cases, seed, shard: Shard::WHOLE, rows })
        }
    }
}

/// One dimension: the f32 and f64 runs and their difference.
struct Pair {
    dim: usize,
    runs: [Outcome; 2],
    difference: Vec<Difference>,
}

/// A problem in both precisions; `None` on a process that prints nothing (a `--shard` run, an
/// MPI rank other than 0).
fn problem(
    a: &PrecisionArgs,
    name: ProblemName,
    out: &mut dyn Write,
) -> Result<Option<(String, String, Value)>, CliError> {
    let problem = a.params.problem(name)?;
    let dims = a.dims.clone().unwrap_or(match problem {
        Problem::PressureEquilibrium(_) | Problem::KelvinHelmholtz(_) => vec![2],
        _ => vec![1, 2, 3],
    });
    let mut jobs = Vec::new();
    for &dim in &dims {
        for precision in [args::Precision::F32, args::Precision::F64] {
            let mut r = a.run.clone();
            r.dim = Some(dim);
            r.precision = precision;
            let spec = r.spec(name, &a.params, 1)?;
            jobs.push(Job { label: format!("{dim}d-{}", precision.name()), spec });
        }
    }
    let run_job = |job: &Job| {
        let bar = cmd::run::ProgressBar::new(false);
        let o = run_validated(&job.spec, &Options::default(), |p| bar.update(p))
            .map_err(|e| Failed { code: 1, message: format!("{}D {}: {e}", job.spec.dim, job.spec.precision.name()) });
        bar.finish();
        o
    };
    let flags = (a.shard, &a.merge[..], a.out.as_deref());
    let key = format!("precision-{}", name.name());
    let Some(outcomes) = runs::outcomes(&key, &jobs, &Options::default(), flags, out, run_job)? else {
        return Ok(None);
    };
    let mut outcomes = outcomes.into_iter();
    let mut pairs = Vec::new();
    for &dim in &dims {
        let (Some(r32), Some(r64)) = (outcomes.next(), outcomes.next()) else {
            return Err(CliError::input("two runs expected"));
        };
        let (r32, r64) = (r32.map_err(Failed::into_error)?, r64.map_err(Failed::into_error)?);
        let difference =
            run_difference(&r32.snapshot, &r64.snapshot).map_err(|e| CliError::CheckFailed(format!("{dim}D: {e}")))?;
        pairs.push(Pair { dim, runs: [r32, r64], difference });
    }
    let label = pairs[0].runs[0].report.label;
    let velocity = pairs[0].runs[0].report.velocity;
    let mut runs = Table::new([
        "D".to_string(),
        "precision".into(),
        "particles".into(),
        "L1 ρ".into(),
        format!("L1 {velocity}"),
        "L1 p".into(),
        "L1 u".into(),
        "ΔE/E".into(),
        "momentum drift".into(),
        "wall [s]".into(),
        "peak heap [B/particle]".into(),
    ]);
    let mut diffs = Table::new(["D", "ρ", "v", "p", "u", "max ρ", "max v", "max p", "max u"]);
    for p in &pairs {
        for o in &p.runs {
            let l1 = |q| num(o.report.field(q).map(|f| f.norms.l1));
            runs.row([
                p.dim.to_string(),
                o.spec.precision.name().to_string(),
                o.summary.particles.to_string(),
                l1(Quantity::Rho),
                l1(Quantity::V),
                l1(Quantity::P),
                l1(Quantity::U),
                num(Some(o.summary.energy_error)),
                num(Some(o.summary.momentum_error)),
                format!("{:.2}", o.summary.wall_seconds),
                o.peak_heap_bytes.map_or("-".into(), |b| format!("{:.0}", b as f64 / o.summary.particles as f64)),
            ]);
        }
        let mut row = vec![p.dim.to_string()];
        row.extend(p.difference.iter().map(|d| num(Some(d.l1))));
        row.extend(p.difference.iter().map(|d| num(Some(d.max))));
        diffs.row(row);
    }
    let scheme = pairs[0].runs[0].spec.scheme.name();
    let text = format!(
        "### {label} with {scheme}: f32 against f64\n\nEach run against the exact solution:\n\n{}\n\
         f32 run against f64 run, particle by particle (L1 and max of |f32 − f64| over max |f64|):\n\n{}",
        runs.render(),
        diffs.render()
    );
    let json = json!({
        "problem": label,
        "scheme": scheme,
        "runs": pairs.iter().flat_map(|p| p.runs.iter().map(move |o| json!({
            "dim": p.dim,
            "precision": o.spec.precision.name(),
            "n": o.spec.n,
            "particles": o.summary.particles,
            "l1": Quantity::ALL.iter().map(|&q| (q.name().to_string(),
                o.report.field(q).map_or(Value::Null, |f| json!(f.norms.l1)))).collect::<serde_json::Map<_, _>>(),
            "energy_error": o.summary.energy_error,
            "momentum_error": o.summary.momentum_error,
            "wall_seconds": o.summary.wall_seconds,
            "peak_heap_bytes": o.peak_heap_bytes,
        }))).collect::<Vec<_>>(),
        "differences": pairs.iter().map(|p| json!({
            "dim": p.dim,
            "l1": p.difference.iter().map(|d| (d.quantity.name().to_string(), json!(d.l1))).collect::<serde_json::Map<_, _>>(),
            "max": p.difference.iter().map(|d| (d.quantity.name().to_string(), json!(d.max))).collect::<serde_json::Map<_, _>>(),
        })).collect::<Vec<_>>(),
    });
    if let Some(dir) = &a.out {
        for p in &pairs {
            figure(dir, name, &problem, p)?;
        }
    }
    Ok(Some((name.name().to_string(), text, json)))
}

/// The f32 and f64 final states of one dimension overlaid (maps side by side in 2D).
fn figure(dir: &Path, name: ProblemName, problem: &Problem, p: &Pair) -> Result<(), CliError> {
    let labelled: Vec<_> = p.runs.iter().map(|o| (&o.snapshot, o.spec.precision.name().to_string())).collect();
    let png = dir.join(format!("precision-{}-{}d.png", name.name(), p.dim));
    let maps = p.dim == 2 && matches!(problem, Problem::PressureEquilibrium(_) | Problem::KelvinHelmholtz(_));
    let (width, height) = if maps {
        let (rows, cols) = map_grid(2);
        (130 + 420 * cols, 420 * rows)
    } else {
        (1400, 1000)
    };
    draw(&Canvas { region: RegionArgs::default(), width, height, out: &png }, &labelled, problem, name.name())
}
