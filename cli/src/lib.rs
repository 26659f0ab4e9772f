//! The `gdisph` checker CLI as a library: argument parsing and one module per subcommand, so
//! that the integration tests can run commands in-process as well as through the binary.
//!
//! Exit codes ([`CliError::exit_code`]): 0 success; 1 a check failed (a validation threshold, a
//! broken law); 2 invalid input (arguments, input files, a problem that cannot be set up, too
//! many particles, an output path that cannot be created); 3 an I/O or internal failure (writing
//! the output failed, or a run failed on its own: its time step collapsed or a particle became
//! unphysical). Every error is one line on stderr starting with `error: `.

#![deny(missing_docs)]

pub mod args;
pub mod cmd;
mod error;
mod figure;
pub mod markdown;
pub mod problem;
pub mod ranks;

pub use error::CliError;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;

/// gdisph: SPH kernels, Riemann solvers and Godunov DISPH, checked.
#[derive(Debug, Parser)]
#[command(name = "gdisph", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evaluate a smoothing kernel W(r, h), ∂W/∂r and ∂W/∂h.
    Kernel(cmd::kernel::KernelArgs),
    /// Solve a Riemann problem (exact or approximate solvers); print its star state or
    /// sample the solution.
    Riemann(cmd::riemann::RiemannArgs),
    /// Time the kernel's hot paths (`bench riemann`).
    Bench(cmd::bench::BenchArgs),
    /// Run a test problem with a scheme and write snapshots.
    Run(cmd::run::RunArgs),
    /// Check a snapshot (ours, SWIFT's, GADGET-layout HDF5 or CSV) against the exact solution:
    /// L1 errors of rho, v, p, u against thresholds.
    Validate(cmd::validate::ValidateArgs),
    /// Write an exact reference table (CSV) for a shock tube or the Sedov blast.
    Reference(cmd::reference::ReferenceArgs),
    /// Plot snapshots against the exact solution (PNG).
    Plot(cmd::plot::PlotArgs),
    /// Run a problem at several resolutions and fit the L1 convergence order.
    Converge(cmd::converge::ConvergeArgs),
    /// Run a problem with several schemes: a Markdown table, the seed's claims checked, and
    /// one overlaid figure.
    Study(cmd::study::StudyArgs),
    /// f32 against f64: a problem in both precisions per dimension, or every kernel, or every
    /// Riemann solver.
    Precision(cmd::precision::PrecisionArgs),
    /// Fuzz the Riemann solvers against the laws they must obey (`fuzz riemann`).
    Fuzz(cmd::fuzz::FuzzArgs),
}

/// Whether `command` splits its work over MPI ranks ([`ranks`]); the others run on rank 0
/// alone, the other ranks having nothing to do.
fn splits_over_ranks(command: &Command) -> bool {
    use cmd::fuzz::FuzzTarget;
    match command {
        Command::Study(_) | Command::Converge(_) => true,
        Command::Precision(a) => !matches!(a.target, cmd::precision::Target::Merge),
        Command::Fuzz(f) => matches!(&f.target, FuzzTarget::Riemann(r) if !r.invalid),
        _ => false,
    }
}

/// Runs the parsed command, writing its normal output to `out`.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<(), CliError> {
    if !ranks::Ranks::current().is_root() && !splits_over_ranks(&cli.command) {
        return Ok(());
    }
    match cli.command {
        Command::Kernel(a) => cmd::kernel::run(&a, out),
        Command::Riemann(a) => cmd::riemann::run(&a, out),
        Command::Bench(a) => cmd::bench::run(&a, out),
        Command::Run(a) => cmd::run::run_command(&a, out),
        Command::Validate(a) => cmd::validate::run(&a, out),
        Command::Reference(a) => cmd::reference::run(&a, out),
        Command::Plot(a) => cmd::plot::run(&a, out),
        Command::Converge(a) => cmd::converge::run_command(&a, out),
        Command::Study(a) => cmd::study::run(&a, out),
        Command::Precision(a) => cmd::precision::run(&a, out),
        Command::Fuzz(a) => cmd::fuzz::run(&a, out),
    }
}

/// Parses `args` (the first being the program name) and runs the command; returns the exit
/// code, writing output to `out` and the one-line error to `err`.
pub fn main_with<I, S>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = S>,
    S: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => return error::report_clap(e, out, err),
    };
    match run(cli, out) {
        Ok(()) => 0,
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            e.exit_code()
        }
    }
}

/// The binary's entry point: process arguments, stdout and stderr.
pub fn main_from_env() -> ExitCode {
    // Under an MPI launcher (the `mpi` feature), MPI lives until the command has returned.
    let _mpi = ranks::init();
    let stdout = std::io::stdout();
    let stderr = std::io::stderr();
    let code = main_with(std::env::args_os(), &mut stdout.lock(), &mut stderr.lock());
    ExitCode::from(code)
}
