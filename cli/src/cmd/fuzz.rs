//! `gdisph fuzz riemann`: hammer the Riemann solvers with seeded problems from easy to
//! pathological, check the laws they must obey, and print every broken law as a shrunk
//! `gdisph riemann` command line that reproduces it. The engine, its distributions and the
//! justification of its tolerances are `gdisph_validation::fuzz`.
//!
//! Exit codes: 0 when no law broke, 1 when one did, 2 for bad arguments.

use crate::CliError;
use crate::args;
use clap::{Args, Subcommand, ValueEnum};
use gdisph_kernel::riemann::SolverKind;
use gdisph_kernel::riemann::laws::Law;
use gdisph_validation::fuzz::{self, Config, Failure, Precisions, Report, Tally};
use serde_json::{Value, json};
use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// Arguments of `gdisph fuzz`.
#[derive(Debug, Args)]
pub struct FuzzArgs {
    /// What to fuzz.
    #[command(subcommand)]
    pub target: FuzzTarget,
}

/// The fuzz targets.
#[derive(Debug, Subcommand)]
pub enum FuzzTarget {
    /// Fuzz the Riemann solvers against the laws they must obey.
    Riemann(FuzzRiemannArgs),
    /// Merge the JSON reports of the shards of one `fuzz riemann` run (`--shard K/N --json`)
    /// into the report of the whole run.
    Merge(FuzzMergeArgs),
}

/// Arguments of `gdisph fuzz merge`.
#[derive(Debug, Args)]
pub struct FuzzMergeArgs {
    /// The shards' reports: files holding what `gdisph fuzz riemann --shard K/N --json` printed,
    /// every shard of one run exactly once, in any order.
    #[arg(required = true, value_name = "PART.json")]
    pub parts: Vec<std::path::PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The precisions to fuzz in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FuzzPrecision {
    /// Single precision.
    F32,
    /// Double precision.
    F64,
    /// Both, and single against double precision.
    Both,
}

/// Arguments of `gdisph fuzz riemann`.
#[derive(Debug, Args)]
pub struct FuzzRiemannArgs {
    /// The solver: exact, hll, hllc, pvrs, trrs, tsrs, anrs, or all.
    #[arg(long, default_value = "all", value_parser = parse_solvers)]
    pub solver: SolverChoice,
    /// Number of cases (with --invalid: random mixes of invalid and edge values, beyond the
    /// fixed grid).
    #[arg(long, value_parser = count)]
    pub cases: Option<u64>,
    /// Seed: case k is a function of (seed, k) alone.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Float type(s) to compute in; `both` also checks f32 against f64.
    #[arg(long, value_enum, default_value_t = FuzzPrecision::F64)]
    pub precision: FuzzPrecision,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = threads)]
    pub threads: Option<usize>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Check only shard K of N (numbered from 1) of the cases: a contiguous block of case
    /// indices, so that the shards' `--json` reports merge (`gdisph fuzz merge`) into exactly
    /// the unsharded report.
    #[arg(long, value_parser = args::shard, value_name = "K/N")]
    pub shard: Option<gdisph_validation::shard::Shard>,
    /// Stop after the batch of cases that ends after this many seconds.
    #[arg(long, value_parser = args::positive)]
    pub time_limit: Option<f64>,
    /// Feed invalid input (NaN, ±inf, negative and zero densities and pressures, gamma ≤ 1)
    /// and edge values instead, and check for typed errors.
    #[arg(long)]
    pub invalid: bool,
}

/// The solvers of `--solver`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SolverChoice(pub Vec<SolverKind>);

fn parse_solvers(s: &str) -> Result<SolverChoice, String> {
    if s == "all" {
        return Ok(SolverChoice(SolverKind::ALL.to_vec()));
    }
    s.parse::<SolverKind>().map(|k| SolverChoice(vec![k])).map_err(|e| format!("'{s}': {e} (or all)"))
}

fn count(s: &str) -> Result<u64, String> {
    match s.trim().parse::<u64>() {
        Ok(n) if n > 0 => Ok(n),
        Ok(_) => Err(format!("'{s}' must be a positive integer")),
        Err(_) => Err(format!("'{s}' is not a positive integer")),
    }
}

fn threads(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=4096).contains(&n) => Ok(n),
        _ => Err(format!("'{s}' is not a number of threads (1 to 4096)")),
    }
}

/// The default number of cases.
const DEFAULT_CASES: u64 = 100_000;
/// The default number of random mixes with --invalid.
const DEFAULT_INVALID_MIXES: u64 = 10_000;

fn precisions(p: FuzzPrecision) -> Precisions {
    match p {
        FuzzPrecision::F32 => Precisions::F32,
        FuzzPrecision::F64 => Precisions::F64,
        FuzzPrecision::Both => Precisions::Both,
    }
}

/// Runs `f` with every panic message silenced (each case runs under `catch_unwind`, and a
/// panic is reported with the case, not printed by the default hook).
fn quietly<R>(f: impl FnOnce() -> R) -> R {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let r = f();
    std::panic::set_hook(previous);
    r
}

/// A number for JSON: `null` if not finite.
fn num(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

fn failure_json(solver: &str, f: &Failure) -> Value {
    json!({
        "solver": solver,
        "precision": f.precision,
        "case": f.case,
        "family": f.family.name(),
        "law": f.violation.law.name(),
        "quantity": f.violation.quantity,
        "got": num(f.violation.got),
        "expected": num(f.violation.expected),
        "tolerance": num(f.violation.tolerance),
        "message": f.message,
        "shrunk": f.shrunk,
        "command": f.problem.command(solver, f.precision),
        "partner_command": f.partner.map(|p| p.command(solver, f.partner_precision.unwrap_or(f.precision))),
    })
}

/// The families with not-representable cases, by name.
fn not_representable_by_family(t: &Tally) -> Vec<(&'static str, u64)> {
    fuzz::cases::FAMILIES
        .iter()
        .map(|(f, _)| (f.name(), t.not_representable_by_family[f.index()]))
        .filter(|&(_, n)| n > 0)
        .collect()
}

fn not_representable_json(t: &Tally) -> Value {
    Value::Object(not_representable_by_family(t).into_iter().map(|(f, n)| (f.to_owned(), json!(n))).collect())
}

fn tally_json(t: &Tally) -> Value {
    let laws: serde_json::Map<String, Value> = Law::ALL
        .iter()
        .filter(|l| t.by_law[l.index()] > 0)
        .map(|l| (l.name().to_owned(), json!(t.by_law[l.index()])))
        .collect();
    json!({
        "cases": t.cases,
        "failures": t.failures,
        "max_rel_err_p_star": num(t.err_p.max()),
        "p50_rel_err_p_star": num(t.err_p.quantile(0.5)),
        "p99_rel_err_p_star": num(t.err_p.quantile(0.99)),
        "max_rel_err_u_star": num(t.err_u.max()),
        "p50_rel_err_u_star": num(t.err_u.quantile(0.5)),
        "p99_rel_err_u_star": num(t.err_u.quantile(0.99)),
        "non_finite": t.non_finite,
        "overflow": t.overflow,
        "unrepresentable": t.unrepresentable,
        "not_representable": t.not_representable,
        "not_representable_by_family": not_representable_json(t),
        "ill_conditioned": t.ill_conditioned,
        "galilean_unresolved": t.unresolved,
        "laws_broken": laws,
    })
}

fn print_json(
    report: &Report,
    failures: &[(String, Failure)],
    threads: usize,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let secs = report.elapsed.as_secs_f64();
    let mut solvers = serde_json::Map::new();
    for s in &report.solvers {
        let mut v = tally_json(&s.combined());
        let per: serde_json::Map<String, Value> =
            s.tallies.iter().map(|(p, t)| ((*p).to_owned(), tally_json(t))).collect();
        v["precisions"] = Value::Object(per);
        solvers.insert(s.name.clone(), v);
    }
    let v = json!({
        "cases": report.cases,
        "failures": report.failures(),
        "seed": report.seed,
        "threads": threads,
        "elapsed_s": secs,
        "cases_per_second": report.cases as f64 / secs,
        "solves_per_second": report.solved() as f64 / secs,
        "time_limit_reached": report.time_limit_reached,
        "shard": report.shard.to_string(),
        "solvers": solvers,
        "failure_list": failures.iter().map(|(s, f)| failure_json(s, f)).collect::<Vec<_>>(),
        "state": crate::cmd::fuzz_state::state_json(report),
    });
    writeln!(out, "{}", serde_json::to_string(&v).map_err(CliError::input)?)?;
    Ok(())
}

fn print_table(
    report: &Report,
    failures: &[(String, Failure)],
    threads: usize,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let secs = report.elapsed.as_secs_f64();
    writeln!(
        out,
        "gdisph fuzz riemann: {} cases, seed {}, {} threads, {:.2} s: {:.4e} cases/s, {:.4e} solves/s{}",
        report.cases,
        report.seed,
        threads,
        secs,
        report.cases as f64 / secs,
        report.solved() as f64 / secs,
        if report.time_limit_reached { " (time limit reached)" } else { "" }
    )?;
    writeln!(
        out,
        "{:<6} {:<4} {:>11} {:>8} {:>10} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "solver",
        "prec",
        "cases",
        "failures",
        "non-finite",
        "overflow",
        "not-repr",
        "skipped",
        "p* max",
        "p* p50",
        "p* p99",
        "u* max",
        "u* p99"
    )?;
    for s in &report.solvers {
        for (p, t) in &s.tallies {
            writeln!(
                out,
                "{:<6} {:<4} {:>11} {:>8} {:>10} {:>9} {:>9} {:>9} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e}",
                s.name,
                p,
                t.cases,
                t.failures,
                t.non_finite,
                t.overflow,
                t.not_representable,
                t.unrepresentable,
                t.err_p.max(),
                t.err_p.quantile(0.5),
                t.err_p.quantile(0.99),
                t.err_u.max(),
                t.err_u.quantile(0.99)
            )?;
        }
    }
    writeln!(
        out,
        "(p* and u* errors: against the exact solver; for exact, its Newton estimate |f(p*)|/(p* f'(p*)). \
         u* errors relative to c_L + c_R + |u_R - u_L|. not-repr: answered 'not representable in this \
         float type' (counted in cases, not a failure); skipped: the rounded problem itself is invalid.)"
    )?;
    for s in &report.solvers {
        for (p, t) in &s.tallies {
            let by = not_representable_by_family(t);
            if !by.is_empty() {
                let list: Vec<String> = by.iter().map(|(f, n)| format!("{f} {n}")).collect();
                writeln!(out, "not representable, {} {p}, by family: {}", s.name, list.join(", "))?;
            }
        }
    }
    let broken: Vec<String> = report
        .solvers
        .iter()
        .flat_map(|s| {
            let t = s.combined();
            Law::ALL
                .iter()
                .filter(move |l| t.by_law[l.index()] > 0)
                .map(move |l| format!("{} {}: {}", s.name, l.name(), t.by_law[l.index()]))
                .collect::<Vec<_>>()
        })
        .collect();
    if broken.is_empty() {
        writeln!(out, "no law broken")?;
        return Ok(());
    }
    writeln!(out, "laws broken (cases): {}", broken.join(", "))?;
    for (solver, f) in failures {
        writeln!(out, "FAIL {}{}", f.describe(solver), if f.shrunk { " [shrunk]" } else { "" })?;
        writeln!(out, "  reproduce: {}", f.problem.command(solver, f.precision))?;
        if let Some(p) = f.partner {
            writeln!(out, "  against:   {}", p.command(solver, f.partner_precision.unwrap_or(f.precision)))?;
        }
    }
    Ok(())
}

fn run_invalid(a: &FuzzRiemannArgs, solvers: &[SolverKind], out: &mut dyn Write) -> Result<(), CliError> {
    let extra = a.cases.unwrap_or(DEFAULT_INVALID_MIXES);
    let rep = quietly(|| fuzz::invalid::run(solvers, precisions(a.precision), a.seed, extra));
    if a.json {
        let v = json!({"mode": "invalid", "checks": rep.checks, "failures": rep.failures, "seed": a.seed, "examples": rep.examples});
        writeln!(out, "{}", serde_json::to_string(&v).map_err(CliError::input)?)?;
    } else {
        writeln!(out, "gdisph fuzz riemann --invalid: {} checks, {} failures", rep.checks, rep.failures)?;
        for e in &rep.examples {
            writeln!(out, "FAIL {e}")?;
        }
        if rep.failures == 0 {
            writeln!(
                out,
                "every invalid input gave its typed error; every edge value a finite answer or a typed error"
            )?;
        }
    }
    if rep.failures > 0 {
        return Err(CliError::CheckFailed(format!("{} invalid-input checks failed", rep.failures)));
    }
    Ok(())
}

fn run_riemann(a: &FuzzRiemannArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let solvers = &a.solver.0;
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = a.threads {
            b = b.num_threads(t);
        }
        b.build().map_err(|e| CliError::input(format!("cannot start the worker threads: {e}")))?
    };
    let threads = pool.current_num_threads();
    if a.invalid {
        if a.shard.is_some() {
            return Err(CliError::input("--shard: not with --invalid (its fixed grid of inputs is not split)"));
        }
        return run_invalid(a, solvers, out);
    }
    let ranks = crate::ranks::Ranks::current();
    let mut config = Config::new(a.seed, a.cases.unwrap_or(DEFAULT_CASES), precisions(a.precision));
    config.shard = ranks.shard_of(a.shard)?;
    if let Some(t) = a.time_limit {
        config.time_limit = Some(
            Duration::try_from_secs_f64(t)
                .map_err(|_| CliError::input(format!("--time-limit {t:?} is out of range")))?,
        );
    }
    let slice = config.shard.range(config.cases);
    let total = (slice.end - slice.start) * solvers.len() as u64 * config.precisions.names().len() as u64;
    let bar = std::io::stderr().is_terminal().then(|| {
        let pb = indicatif::ProgressBar::new(total);
        pb.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} checks, {per_sec}, eta {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        pb
    });
    // The checks run on the pool from a scoped thread while this thread, which holds the
    // locks of stdout and stderr, draws the progress bar.
    let done = AtomicU64::new(0);
    let progress = |n: u64| {
        done.fetch_add(n, Ordering::Relaxed);
    };
    let compare = config.precisions == Precisions::Both;
    let report = quietly(|| {
        std::thread::scope(|scope| {
            let work = scope.spawn(|| {
                pool.install(|| {
                    let mut report = fuzz::run(solvers, &config, &progress);
                    // Every kept failure, shrunk to the simplest problem that still breaks its
                    // law, in place: a shard's report then carries what the merge prints.
                    for (kind, r) in solvers.iter().zip(&mut report.solvers) {
                        for (_, t) in &mut r.tallies {
                            for f in &mut t.kept {
                                *f = fuzz::shrink(kind, a.seed, f, compare);
                            }
                        }
                    }
                    report
                })
            });
            while !work.is_finished() {
                if let Some(pb) = &bar {
                    pb.set_position(done.load(Ordering::Relaxed));
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            work.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        })
    });
    if let Some(pb) = &bar {
        pb.finish_and_clear();
    }
    if ranks.is_parallel() {
        // Each rank's report travels as the JSON a `--shard` run prints; rank 0 merges them
        // as `gdisph fuzz merge` does, and alone prints.
        let mut part = Vec::new();
        print_json(&report, &kept_failures(&report), threads, &mut part)?;
        let Some(parts) = ranks.gather(part)? else { return Ok(()) };
        let named = parts.into_iter().enumerate().map(|(rank, bytes)| (format!("rank {rank}"), bytes));
        let (merged, threads) = merge_parts(named)?;
        return print_report(&merged, threads, a.json, out);
    }
    print_report(&report, threads, a.json, out)
}

/// The merge of the shards' JSON reports `parts` (each named by its source, for errors) and
/// their threads together: the one path of `gdisph fuzz merge` and the MPI reduction.
fn merge_parts(parts: impl Iterator<Item = (String, Vec<u8>)>) -> Result<(Report, usize), CliError> {
    let mut reports = Vec::new();
    let mut threads = 0;
    for (name, bytes) in parts {
        threads += serde_json::from_slice::<Value>(&bytes).ok().and_then(|v| v["threads"].as_u64()).unwrap_or(0);
        reports.push((name.clone(), crate::cmd::fuzz_state::parse_part(&bytes, &name)?));
    }
    let merged = fuzz::merge::merge(reports).map_err(CliError::input)?;
    Ok((merged, threads as usize))
}

/// The kept (shrunk) failures of `report`, solver by solver, in precision then case order.
fn kept_failures(report: &Report) -> Vec<(String, Failure)> {
    report.solvers.iter().flat_map(|r| r.failures().map(|f| (r.name.clone(), f.clone()))).collect()
}

/// Prints `report` as JSON or a table; a broken law is exit code 1.
fn print_report(report: &Report, threads: usize, json: bool, out: &mut dyn Write) -> Result<(), CliError> {
    let failures = kept_failures(report);
    if json {
        print_json(report, &failures, threads, out)?;
    } else {
        print_table(report, &failures, threads, out)?;
    }
    let n = report.failures();
    if n > 0 {
        return Err(CliError::CheckFailed(format!("{n} cases broke a law (see the reproducing command lines)")));
    }
    Ok(())
}

/// Runs `gdisph fuzz …`.
pub fn run(a: &FuzzArgs, out: &mut dyn Write) -> Result<(), CliError> {
    match &a.target {
        FuzzTarget::Riemann(r) => run_riemann(r, out),
        FuzzTarget::Merge(m) => run_merge(m, out),
    }
}

/// `gdisph fuzz merge`: the shards' reports read, checked to be every shard of one run once,
/// and merged ([`fuzz::merge::merge`]); printed as the unsharded run would have been. The
/// threads are the shards' together, the elapsed time the longest shard's.
fn run_merge(a: &FuzzMergeArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let mut parts = Vec::new();
    for path in &a.parts {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| CliError::input(format!("{name}: cannot read: {e}")))?;
        parts.push((name, bytes));
    }
    let (merged, threads) = merge_parts(parts.into_iter())?;
    print_report(&merged, threads, a.json, out)
}
