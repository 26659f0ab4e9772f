//! `gdisph reference`: an exact reference table (CSV) for a shock tube or the Sedov blast.

use crate::problem::{ProblemArgs, ProblemName, RegionArgs};
use crate::{CliError, args};
use clap::Args;
use gdisph_driver::problems::Problem;
use gdisph_validation::checker::ReferenceTable;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `gdisph reference`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ReferenceArgs {
    /// The problem: sod, strong-shock, riemann (with --left and --right) or sedov.
    #[arg(value_enum)]
    pub problem: ProblemName,
    /// Problem parameters.
    #[command(flatten)]
    pub params: ProblemArgs,
    /// The time (default: the problem's end time).
    #[arg(long, value_parser = args::positive)]
    pub t: Option<f64>,
    /// The number of rows (cell centres of the range).
    #[arg(long, value_parser = crate::cmd::riemann::count, default_value_t = 500)]
    pub n: usize,
    /// Sedov: the dimension, 1, 2 or 3.
    #[arg(long, value_parser = args::dimension)]
    pub dim: Option<usize>,
    /// The region compared (`--xmin`, `--xmax`).
    #[command(flatten)]
    pub region: RegionArgs,
    /// The CSV file (written atomically); standard output without it.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The table `a` asks for.
pub fn table(a: &ReferenceArgs) -> Result<ReferenceTable, CliError> {
    let problem = a.params.problem(a.problem)?;
    let t = a.t.unwrap_or(problem.t_end());
    let table = match problem {
        Problem::ShockTube(tube) => {
            if a.dim.is_some_and(|d| d != 1) {
                return Err(CliError::input("--dim: a shock-tube table is one-dimensional (along x)"));
            }
            let (lo, hi) = tube.validation_region();
            let range = (a.region.xmin.is_some() || a.region.xmax.is_some())
                .then(|| (a.region.xmin.unwrap_or(lo), a.region.xmax.unwrap_or(hi)));
            ReferenceTable::shock_tube(a.problem.name(), &tube, t, a.n, range)
        }
        Problem::Sedov(s) => {
            let dim = a.dim.unwrap_or(a.problem.default_dim());
            let range = match (a.region.xmin, a.region.xmax) {
                (None, None) => None,
                (lo, Some(hi)) => Some((lo.unwrap_or(0.0), hi)),
                (lo, None) => {
                    Some((lo.unwrap_or(0.0), ReferenceTable::sedov_default_rmax(&s, dim, t).map_err(CliError::input)?))
                }
            };
            ReferenceTable::sedov(&s, dim, t, a.n, range)
        }
        _ => {
            return Err(CliError::input(format!(
                "no reference table for {}: tables exist for sod, strong-shock, riemann and sedov",
                a.problem
            )));
        }
    };
    table.map_err(CliError::input)
}

/// Runs `gdisph reference`.
pub fn run(a: &ReferenceArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let text = table(a)?.render();
    match &a.out {
        Some(path) => crate::cmd::riemann::write_atomically(path, |w| Ok(w.write_all(text.as_bytes())?)),
        None => Ok(out.write_all(text.as_bytes())?),
    }
}
