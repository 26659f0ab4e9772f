//! `gdisph kernel`: evaluate one smoothing kernel at one (r, h).

use crate::{CliError, args, with_precision_and_dim};
use clap::Args;
use gdisph_kernel::Real;
use gdisph_kernel::kernels::KernelKind;
use serde::Serialize;
use std::io::Write;

/// Arguments of `gdisph kernel`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct KernelArgs {
    /// The kernel: cubic-spline, wendland-c2, wendland-c4, wendland-c6, gaussian or quintic-spline.
    #[arg(long, value_parser = args::named::<KernelKind>)]
    pub name: KernelKind,
    /// Spatial dimension (1, 2 or 3).
    #[arg(long, value_parser = args::dimension)]
    pub dim: usize,
    /// Smoothing length h (the support radius is γ_K·h: 2h for the cubic spline and the
    /// Wendland kernels, 3h for the Gaussian).
    #[arg(long, value_parser = args::positive)]
    pub h: f64,
    /// Distance r ≥ 0.
    #[arg(long, value_parser = args::non_negative)]
    pub r: f64,
    /// Float type to compute in.
    #[arg(long, value_parser = args::named::<args::Precision>, default_value_t = args::Precision::F64)]
    pub precision: args::Precision,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Report<T> {
    kernel: &'static str,
    dim: usize,
    precision: &'static str,
    h: T,
    r: T,
    support_radius: T,
    w: T,
    dw_dr: T,
    dw_dh: T,
}

fn evaluate<T: Real + Serialize, const D: usize>(a: &KernelArgs) -> Result<Report<T>, CliError> {
    let (h, r) = (T::lit(a.h), T::lit(a.r));
    if !(h > T::zero() && h.is_finite()) {
        return Err(CliError::input(format!("--h {:?} is not a positive finite {}", a.h, T::NAME)));
    }
    let v = a.name.evaluate::<T, D>(r, h);
    let support_radius = a.name.support_factor::<T>() * h;
    if !(v.w.is_finite() && v.dw_dr.is_finite() && v.dw_dh.is_finite()) {
        return Err(CliError::input(format!(
            "W({:?}, {:?}) overflows {} (h too small for this precision)",
            a.r,
            a.h,
            T::NAME
        )));
    }
    Ok(Report {
        kernel: a.name.name(),
        dim: D,
        precision: T::NAME,
        h,
        r,
        support_radius,
        w: v.w,
        dw_dr: v.dw_dr,
        dw_dh: v.dw_dh,
    })
}

fn print<T: Real + Serialize>(rep: &Report<T>, json: bool, out: &mut dyn Write) -> Result<(), CliError> {
    if json {
        writeln!(out, "{}", serde_json::to_string(rep).map_err(CliError::input)?)?;
    } else {
        writeln!(out, "kernel          {} ({}D, {})", rep.kernel, rep.dim, rep.precision)?;
        writeln!(out, "h               {}", rep.h)?;
        writeln!(out, "r               {}", rep.r)?;
        writeln!(out, "support radius  {}", rep.support_radius)?;
        writeln!(out, "W               {:e}", rep.w)?;
        writeln!(out, "dW/dr           {:e}", rep.dw_dr)?;
        writeln!(out, "dW/dh           {:e}", rep.dw_dh)?;
    }
    Ok(())
}

/// Runs `gdisph kernel`.
pub fn run(a: &KernelArgs, out: &mut dyn Write) -> Result<(), CliError> {
    with_precision_and_dim!(a.precision, a.dim, |T, D| print(&evaluate::<T, D>(a)?, a.json, out))
}
