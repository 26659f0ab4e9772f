//! `gdisph riemann`: solve one Riemann problem with any solver, print its star state, or
//! sample the whole self-similar solution to CSV.

use crate::{CliError, args, with_precision};
use clap::Args;
use gdisph_kernel::riemann::{RiemannError, RiemannSolver, Side, SolverKind, StarState, State, sample};
use gdisph_kernel::{IdealGas, Real};
use serde::Serialize;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Arguments of `gdisph riemann`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct RiemannArgs {
    /// The solver: exact, hll, hllc, pvrs, trrs, tsrs or anrs.
    #[arg(long, value_parser = args::named::<SolverKind>)]
    pub solver: SolverKind,
    /// Adiabatic index γ > 1 (a number or a fraction such as 5/3).
    #[arg(long, value_parser = args::gamma)]
    pub gamma: f64,
    /// Left state as RHO,U,P (density ≥ 0, velocity, pressure ≥ 0).
    #[arg(long, value_name = "RHO,U,P", value_parser = primitive_triple, allow_hyphen_values = true)]
    pub left: [f64; 3],
    /// Right state as RHO,U,P.
    #[arg(long, value_name = "RHO,U,P", value_parser = primitive_triple, allow_hyphen_values = true)]
    pub right: [f64; 3],
    /// Float type to compute in.
    #[arg(long, value_parser = args::named::<args::Precision>, default_value_t = args::Precision::F64)]
    pub precision: args::Precision,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Sample the solution at time --t on --n equal cells of [--xmin, --xmax] (at the cell
    /// centres), the initial discontinuity at --x0, and write CSV `x,rho,u,p,e` (e the
    /// specific internal energy, 0 in vacuum) to --out, or to stdout instead of the report.
    #[arg(long)]
    pub sample: bool,
    /// Time t > 0 of the sampled solution.
    #[arg(long, value_parser = args::positive)]
    pub t: Option<f64>,
    /// Position of the initial discontinuity (default 0).
    #[arg(long, value_parser = args::finite)]
    pub x0: Option<f64>,
    /// Left end of the sampled interval.
    #[arg(long, value_parser = args::finite)]
    pub xmin: Option<f64>,
    /// Right end of the sampled interval (> --xmin).
    #[arg(long, value_parser = args::finite)]
    pub xmax: Option<f64>,
    /// Number of sample points (≥ 1).
    #[arg(long, value_parser = count)]
    pub n: Option<usize>,
    /// Write the CSV here (atomically: a temporary file in the same folder, then renamed).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// A positive integer count.
pub(crate) fn count(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        Ok(_) => Err(format!("'{s}' must be a positive integer")),
        Err(_) => Err(format!("'{s}' is not a positive integer")),
    }
}

/// "RHO,U,P": three finite numbers, density and pressure not negative.
pub fn primitive_triple(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("'{s}' is not three comma-separated numbers RHO,U,P"));
    }
    let mut v = [0.0; 3];
    for (x, part) in v.iter_mut().zip(&parts) {
        *x = args::finite(part)?;
    }
    if v[0] < 0.0 {
        return Err(format!("density '{}' must not be negative", parts[0].trim()));
    }
    if v[2] < 0.0 {
        return Err(format!("pressure '{}' must not be negative", parts[2].trim()));
    }
    Ok(v)
}

/// The gas for γ in precision `T`, with the error naming `--gamma`.
pub(crate) fn gas<T: Real>(gamma: f64) -> Result<IdealGas<T>, CliError> {
    IdealGas::new(T::lit(gamma)).map_err(|e| CliError::input(format!("--gamma {gamma:?}: {e} (in {})", T::NAME)))
}

/// A validated state in precision `T`; `what` names the value in the error.
pub(crate) fn state<T: Real>(gas: &IdealGas<T>, side: Side, v: [f64; 3], what: &str) -> Result<State<T>, CliError> {
    State::new(gas, side, T::lit(v[0]), T::lit(v[1]), T::lit(v[2]))
        .map_err(|e| CliError::input(format!("{what} {:?},{:?},{:?}: {e} (in {})", v[0], v[1], v[2], T::NAME)))
}

/// A solver error as a CLI error: no convergence is a failed check (exit 1), the rest bad
/// input (exit 2).
pub(crate) fn solver_error(e: RiemannError) -> CliError {
    match e {
        RiemannError::NoConvergence { .. } => CliError::CheckFailed(e.to_string()),
        _ => CliError::input(e),
    }
}

#[derive(Serialize)]
struct Speeds<T> {
    head: T,
    tail: T,
}

#[derive(Serialize)]
struct Report<T> {
    solver: &'static str,
    precision: &'static str,
    gamma: T,
    p_star: T,
    u_star: T,
    rho_star_left: T,
    rho_star_right: T,
    left_wave: &'static str,
    right_wave: &'static str,
    left_speeds: Speeds<T>,
    right_speeds: Speeds<T>,
    iterations: u32,
}

fn report<T: Real>(solver: SolverKind, gas: &IdealGas<T>, s: &StarState<T>) -> Report<T> {
    Report {
        solver: solver.name(),
        precision: T::NAME,
        gamma: gas.gamma(),
        p_star: s.p,
        u_star: s.u,
        rho_star_left: s.rho_left,
        rho_star_right: s.rho_right,
        left_wave: s.left_wave.name(),
        right_wave: s.right_wave.name(),
        left_speeds: Speeds { head: s.left_speeds.head, tail: s.left_speeds.tail },
        right_speeds: Speeds { head: s.right_speeds.head, tail: s.right_speeds.tail },
        iterations: s.iterations,
    }
}

fn print_report<T: Real + Serialize>(rep: &Report<T>, json: bool, out: &mut dyn Write) -> Result<(), CliError> {
    if json {
        writeln!(out, "{}", serde_json::to_string(rep).map_err(CliError::input)?)?;
        return Ok(());
    }
    let wave = |name: &str, s: &Speeds<T>| {
        if name == "shock" {
            format!("{name} (speed {:?})", s.head)
        } else {
            format!("{name} (head {:?}, tail {:?})", s.head, s.tail)
        }
    };
    writeln!(out, "solver      {} ({}, gamma {:?})", rep.solver, rep.precision, rep.gamma)?;
    writeln!(out, "p*          {:?}", rep.p_star)?;
    writeln!(out, "u*          {:?}", rep.u_star)?;
    writeln!(out, "rho*_L      {:?}", rep.rho_star_left)?;
    writeln!(out, "rho*_R      {:?}", rep.rho_star_right)?;
    writeln!(out, "left wave   {}", wave(rep.left_wave, &rep.left_speeds))?;
    writeln!(out, "right wave  {}", wave(rep.right_wave, &rep.right_speeds))?;
    writeln!(out, "iterations  {}", rep.iterations)?;
    Ok(())
}

/// The sampling grid, checked.
struct Grid {
    t: f64,
    x0: f64,
    xmin: f64,
    xmax: f64,
    n: usize,
}

fn grid(a: &RiemannArgs) -> Result<Option<Grid>, CliError> {
    // (Checked here rather than by clap, whose messages for missing arguments take several
    // lines.)
    if !a.sample {
        let given = [("t", a.t.is_some()), ("x0", a.x0.is_some()), ("xmin", a.xmin.is_some())].into_iter().chain([
            ("xmax", a.xmax.is_some()),
            ("n", a.n.is_some()),
            ("out", a.out.is_some()),
        ]);
        for (name, present) in given {
            if present {
                return Err(CliError::input(format!("--{name} needs --sample")));
            }
        }
        return Ok(None);
    }
    let missing = |name: &str| CliError::input(format!("--sample needs --{name}"));
    let t = a.t.ok_or_else(|| missing("t"))?;
    let xmin = a.xmin.ok_or_else(|| missing("xmin"))?;
    let xmax = a.xmax.ok_or_else(|| missing("xmax"))?;
    let n = a.n.ok_or_else(|| missing("n"))?;
    if xmax <= xmin {
        return Err(CliError::input(format!("--xmax {xmax:?} must be greater than --xmin {xmin:?}")));
    }
    Ok(Some(Grid { t, x0: a.x0.unwrap_or(0.0), xmin, xmax, n }))
}

/// Writes the CSV of the sampled solution.
fn write_csv<T: Real>(
    gas: &IdealGas<T>,
    l: &State<T>,
    r: &State<T>,
    star: &StarState<T>,
    g: &Grid,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let (t, x0, xmin) = (T::lit(g.t), T::lit(g.x0), T::lit(g.xmin));
    let dx = (T::lit(g.xmax) - xmin) / T::from_count(g.n);
    if !(t > T::zero() && t.is_finite() && dx > T::zero() && dx.is_finite()) {
        return Err(CliError::input(format!(
            "--t {:?}, --xmin {:?}, --xmax {:?}, --n {} give no usable grid in {}",
            g.t,
            g.xmin,
            g.xmax,
            g.n,
            T::NAME
        )));
    }
    let mut w = BufWriter::new(out);
    writeln!(w, "x,rho,u,p,e")?;
    for i in 0..g.n {
        let x = xmin + (T::from_count(i) + T::lit(0.5)) * dx;
        let s = sample(gas, l, r, star, (x - x0) / t);
        let e = if s.rho > T::zero() { gas.internal_energy(s.rho, s.p) } else { T::zero() };
        writeln!(w, "{:?},{:?},{:?},{:?},{:?}", x, s.rho, s.u, s.p, e)?;
    }
    w.flush()?;
    Ok(())
}

/// Writes `path` atomically: into a temporary file in the same folder, then renamed.
pub(crate) fn write_atomically(
    path: &Path,
    body: impl FnOnce(&mut dyn Write) -> Result<(), CliError>,
) -> Result<(), CliError> {
    let name = path.file_name().ok_or_else(|| CliError::input(format!("--out {}: not a file name", path.display())))?;
    let tmp = path.with_file_name(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)
            .map_err(|e| CliError::input(format!("cannot create {}: {e}", tmp.display())))?;
        body(&mut f)?;
        f.sync_all().map_err(|e| CliError::input(format!("cannot write {}: {e}", tmp.display())))?;
        drop(f);
        std::fs::rename(&tmp, path)
            .map_err(|e| CliError::input(format!("cannot rename {} to {}: {e}", tmp.display(), path.display())))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn run_in<T: Real + Serialize>(a: &RiemannArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let gas = gas::<T>(a.gamma)?;
    let l = state(&gas, Side::Left, a.left, "--left")?;
    let r = state(&gas, Side::Right, a.right, "--right")?;
    let grid = grid(a)?;
    let star = a.solver.solver::<T>().solve(&gas, &l, &r).map_err(solver_error)?;
    match (&grid, &a.out) {
        (Some(g), Some(path)) => {
            write_atomically(path, |f| write_csv(&gas, &l, &r, &star, g, f))?;
            print_report(&report(a.solver, &gas, &star), a.json, out)
        }
        (Some(g), None) => write_csv(&gas, &l, &r, &star, g, out),
        (None, _) => print_report(&report(a.solver, &gas, &star), a.json, out),
    }
}

/// Runs `gdisph riemann`.
pub fn run(a: &RiemannArgs, out: &mut dyn Write) -> Result<(), CliError> {
    with_precision!(a.precision, |T| run_in::<T>(a, out))
}
