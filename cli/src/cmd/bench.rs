//! `gdisph bench …`: timings of the kernel's hot paths.
//!
//! `gdisph bench riemann` times one Riemann solver over a fixed, seeded ensemble of problems
//! (`gdisph_kernel::riemann::ensemble`: log-uniform ρ and p over 1e-3…1e3 on each side,
//! velocities up to twice the sound speed, shocks and rarefactions, no vacuum) or over the
//! problems of a CSV file, so that other implementations can be timed on the same problems.
//! It times `solve` (the whole star state) or, with `--pressure-velocity`, (p*, u*) alone,
//! and prints Σp*, Σu* and a checksum (FNV-1a of the bits of every p*, u*) of the answers,
//! so that two runs, or two builds, can be seen to give the same answers.
//! `gdisph bench run` times the reference driver (see [`super::bench_run`]).

use crate::cmd::riemann::{gas, state};
use crate::{CliError, args, with_precision};
use clap::{Args, Subcommand};
use gdisph_kernel::IdealGas;
use gdisph_kernel::Real;
use gdisph_kernel::riemann::ensemble::Ensemble;
use gdisph_kernel::riemann::{RiemannSolver, Side, SolverKind, SolverVisitor, State};
use serde::Serialize;
use std::hint::black_box;
use std::io::Write;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Arguments of `gdisph bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// What to time.
    #[command(subcommand)]
    pub target: BenchTarget,
}

/// The benchmarks.
#[derive(Debug, Subcommand)]
pub enum BenchTarget {
    /// Time a Riemann solver: ns per solve and solves per second.
    Riemann(BenchRiemannArgs),
    /// Time the reference driver on 3D Sedov: particle-steps per second and memory.
    Run(super::bench_run::BenchRunArgs),
}

/// Arguments of `gdisph bench riemann`.
#[derive(Debug, Args)]
pub struct BenchRiemannArgs {
    /// The solver: exact, hll, hllc, pvrs, trrs, tsrs or anrs.
    #[arg(long, value_parser = args::named::<SolverKind>)]
    pub solver: SolverKind,
    /// Number of problems in the seeded ensemble.
    #[arg(long, value_parser = crate::cmd::riemann::count, conflicts_with = "input")]
    pub cases: Option<usize>,
    /// Seed of the ensemble.
    #[arg(long, default_value_t = 1, conflicts_with = "input")]
    pub seed: u64,
    /// Solve the problems of this CSV file instead: header `rho_l,u_l,p_l,rho_r,u_r,p_r`, one
    /// problem a row (read fully into memory before the clock starts). Needs --gamma.
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// Adiabatic index γ > 1, a number or a fraction such as 5/3 (default 1.4 for the ensemble).
    #[arg(long, value_parser = args::gamma)]
    pub gamma: Option<f64>,
    /// Float type to compute in.
    #[arg(long, value_parser = args::named::<args::Precision>, default_value_t = args::Precision::F64)]
    pub precision: args::Precision,
    /// Keep timing whole passes over the problems until at least this many seconds have
    /// passed (at least one pass).
    #[arg(long, value_parser = args::positive, default_value_t = 0.5)]
    pub min_time: f64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Time `pressure_velocity` (p* and u* alone, what an SPH pair loop needs) instead of
    /// `solve` (the whole star state: star densities and wave speeds too).
    #[arg(long)]
    pub pressure_velocity: bool,
}

/// The CSV header of `--input`.
pub const INPUT_HEADER: &str = "rho_l,u_l,p_l,rho_r,u_r,p_r";

/// Riemann problems, (left, right).
type Problems<T> = Vec<(State<T>, State<T>)>;

/// The problems of a `--input` CSV file, validated in precision `T`.
fn read_input<T: Real>(gas: &IdealGas<T>, path: &std::path::Path) -> Result<Problems<T>, CliError> {
    let text =
        std::fs::read_to_string(path).map_err(|e| CliError::input(format!("cannot read {}: {e}", path.display())))?;
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    match lines.next() {
        Some((_, h)) if h.split(',').map(str::trim).eq(INPUT_HEADER.split(',')) => {}
        Some((i, h)) => {
            return Err(CliError::input(format!(
                "{}:{}: header '{}' is not '{INPUT_HEADER}'",
                path.display(),
                i + 1,
                h.trim()
            )));
        }
        None => {
            return Err(CliError::input(format!("{}: empty file (expected header '{INPUT_HEADER}')", path.display())));
        }
    }
    let mut cases = Vec::new();
    for (i, line) in lines {
        let at = format!("{}:{}:", path.display(), i + 1);
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != 6 {
            return Err(CliError::input(format!("{at} '{}' has {} fields, not 6", line.trim(), fields.len())));
        }
        let mut v = [0.0; 6];
        for (x, f) in v.iter_mut().zip(&fields) {
            *x = args::finite(f).map_err(|e| CliError::input(format!("{at} {e}")))?;
        }
        let l = state(gas, Side::Left, [v[0], v[1], v[2]], &format!("{at} left state"))?;
        let r = state(gas, Side::Right, [v[3], v[4], v[5]], &format!("{at} right state"))?;
        cases.push((l, r));
    }
    if cases.is_empty() {
        return Err(CliError::input(format!("{}: no problems after the header", path.display())));
    }
    Ok(cases)
}

#[derive(Serialize)]
struct Report {
    solver: &'static str,
    precision: &'static str,
    source: String,
    gamma: f64,
    cases: usize,
    passes: u64,
    failures: usize,
    mean_iterations: f64,
    ns_per_solve: f64,
    solves_per_second: f64,
    /// `solve` or `pressure_velocity`.
    timed: &'static str,
    /// Σ p* and Σ u* over the problems, in `f64`.
    sum_p_star: f64,
    sum_u_star: f64,
    /// FNV-1a of the bits of every (p*, u*) widened to `f64`, in problem order: equal
    /// checksums, bit for bit the same answers.
    checksum: String,
}

/// Times the concrete solver over `cases` (monomorphised through the visitor).
struct Timing<'a, T> {
    gas: &'a IdealGas<T>,
    cases: &'a [(State<T>, State<T>)],
    min_time: Duration,
    pressure_velocity: bool,
}

struct Timed {
    elapsed: Duration,
    passes: u64,
    failures: usize,
    iterations: u64,
    sum_p: f64,
    sum_u: f64,
    hash: u64,
}

/// FNV-1a, 64 bits, over the bytes of `x`.
fn fnv1a(mut hash: u64, x: u64) -> u64 {
    for b in x.to_le_bytes() {
        hash = (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

impl<T: Real> SolverVisitor<T> for Timing<'_, T> {
    type Output = Timed;

    fn visit<S: RiemannSolver<T>>(self, solver: S) -> Timed {
        // Untimed pass: failures, iteration counts and the checksum of the answers, and a
        // warm cache.
        let (mut failures, mut iterations) = (0, 0u64);
        let (mut sum_p, mut sum_u, mut hash) = (0.0, 0.0, 0xcbf2_9ce4_8422_2325_u64);
        for (l, r) in self.cases {
            let answer = if self.pressure_velocity {
                solver.pressure_velocity(self.gas, l, r)
            } else {
                solver.solve(self.gas, l, r).map(|s| {
                    iterations += u64::from(s.iterations);
                    (s.p, s.u)
                })
            };
            match answer {
                Ok((p, u)) => {
                    let (p, u) = (p.as_f64(), u.as_f64());
                    (sum_p, sum_u) = (sum_p + p, sum_u + u);
                    hash = fnv1a(fnv1a(hash, p.to_bits()), u.to_bits());
                }
                Err(_) => failures += 1,
            }
        }
        let solver = black_box(solver);
        let start = Instant::now();
        let mut passes = 0;
        loop {
            if self.pressure_velocity {
                for (l, r) in self.cases {
                    let _ = black_box(solver.pressure_velocity(self.gas, black_box(l), black_box(r)));
                }
            } else {
                for (l, r) in self.cases {
                    let _ = black_box(solver.solve(self.gas, black_box(l), black_box(r)));
                }
            }
            passes += 1;
            if start.elapsed() >= self.min_time {
                break;
            }
        }
        Timed { elapsed: start.elapsed(), passes, failures, iterations, sum_p, sum_u, hash }
    }
}

fn run_in<T: Real>(a: &BenchRiemannArgs, out: &mut dyn Write) -> Result<(), CliError> {
    // (Checked here rather than by clap, whose messages for missing arguments take several
    // lines.)
    if a.input.is_some() && a.gamma.is_none() {
        return Err(CliError::input("--input needs --gamma (the file has no adiabatic index)"));
    }
    let gamma = a.gamma.unwrap_or(1.4);
    let gas = gas::<T>(gamma)?;
    let (cases, source) = match &a.input {
        Some(path) => (read_input(&gas, path)?, path.display().to_string()),
        None => {
            let n = a.cases.ok_or_else(|| CliError::input("--cases N (or --input FILE) is needed"))?;
            let mut v = Vec::new();
            v.try_reserve_exact(n).map_err(|_| CliError::input(format!("--cases {n}: not enough memory")))?;
            v.extend(Ensemble::new(gas, a.seed).take(n));
            (v, format!("ensemble seed {}", a.seed))
        }
    };
    let min_time = Duration::try_from_secs_f64(a.min_time)
        .map_err(|_| CliError::input(format!("--min-time {:?} is out of range", a.min_time)))?;
    let t = a.solver.visit(Timing { gas: &gas, cases: &cases, min_time, pressure_velocity: a.pressure_velocity });
    let solves = t.passes as f64 * cases.len() as f64;
    let ns = t.elapsed.as_secs_f64() * 1e9 / solves;
    let rep = Report {
        solver: a.solver.name(),
        precision: T::NAME,
        source,
        gamma,
        cases: cases.len(),
        passes: t.passes,
        failures: t.failures,
        mean_iterations: t.iterations as f64 / cases.len() as f64,
        ns_per_solve: ns,
        solves_per_second: 1e9 / ns,
        timed: if a.pressure_velocity { "pressure_velocity" } else { "solve" },
        sum_p_star: t.sum_p,
        sum_u_star: t.sum_u,
        checksum: format!("{:016x}", t.hash),
    };
    if t.failures > 0 && !a.json {
        // Reported, not fatal: a benchmark of a file may well contain unsolvable problems.
        writeln!(out, "warning: {} of {} problems failed", t.failures, cases.len())?;
    }
    if a.json {
        writeln!(out, "{}", serde_json::to_string(&rep).map_err(CliError::input)?)?;
    } else {
        writeln!(out, "solver             {} ({}, gamma {})", rep.solver, rep.precision, rep.gamma)?;
        writeln!(out, "problems           {} ({})", rep.cases, rep.source)?;
        writeln!(out, "passes             {}", rep.passes)?;
        writeln!(out, "mean iterations    {:.3}", rep.mean_iterations)?;
        writeln!(out, "timed              {}", rep.timed)?;
        writeln!(out, "ns per solve       {:.2}", rep.ns_per_solve)?;
        writeln!(out, "solves per second  {:.4e}", rep.solves_per_second)?;
        writeln!(out, "sum p*, sum u*     {:.17e} {:.17e}", rep.sum_p_star, rep.sum_u_star)?;
        writeln!(out, "checksum           {} (FNV-1a of the bits of every p*, u*)", rep.checksum)?;
    }
    Ok(())
}

/// Runs `gdisph bench …`.
pub fn run(a: &BenchArgs, out: &mut dyn Write) -> Result<(), CliError> {
    match &a.target {
        BenchTarget::Riemann(r) => with_precision!(r.precision, |T| run_in::<T>(r, out)),
        BenchTarget::Run(r) => super::bench_run::run(r, out),
    }
}
