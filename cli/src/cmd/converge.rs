//! `gdisph converge`: a problem at several resolutions, validated, with the L1 convergence order.
//!
//! Each resolution n is a run of the problem (`SchemeArgs::spec` with that n, the reference
//! driver), validated at its end time as `gdisph validate` would; the order p of each field is
//! the least-squares slope of log L1 = log C + p log Δx with Δx = 1/n (faer's QR,
//! [`gdisph_validation::analysis::fit::convergence_order`]).

use crate::CliError;
use crate::cmd::run::SchemeArgs;
use crate::cmd::runs::{self, Failed, Job};
use crate::figure::{COLOURS, FONT, draw_err, render_png};
use crate::problem::{ProblemArgs, ProblemName, RegionArgs};
use clap::Args;
use gdisph_driver::problems::Problem;
use gdisph_driver::run::RunSpec;
use gdisph_validation::analysis::fit::{ConvergenceFit, convergence_order};
use gdisph_validation::checker::{Options, Quantity, Report};
use gdisph_validation::study::{StudyError, run_validated};
use plotters::prelude::*;
use serde_json::{Map, Value, json};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `gdisph converge`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
// The run flags' single `--n` is replaced by this command's list of resolutions.
#[command(mut_arg("n", |a| a.long("single-n").hide(true)))]
pub struct ConvergeArgs {
    /// The problem.
    #[arg(value_enum)]
    pub problem: ProblemName,
    /// Problem parameters.
    #[command(flatten)]
    pub params: ProblemArgs,
    /// Scheme and run parameters.
    #[command(flatten)]
    pub run: SchemeArgs,
    /// The resolutions: particles per unit length at density 1, comma-separated (at least two).
    #[arg(
        long = "n",
        id = "resolutions",
        value_name = "N,N,...",
        value_delimiter = ',',
        required = true,
        value_parser = crate::cmd::riemann::count
    )]
    pub resolutions: Vec<usize>,
    /// The region compared (`--xmin`, `--xmax`).
    #[command(flatten)]
    pub region: RegionArgs,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also write a log-log plot of L1 against Δx with the fitted lines.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// With `--shard` (or under MPI): write each run's result here
    /// (`runs/converge-PROBLEM/nN.json`, its final frame `…/nN.hdf5`, and `…/shard.json`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only shard K of N (numbered from 1) of the resolutions (the i-th smallest, counted
    /// from 0, belongs to shard i mod N + 1), writing their results under `--out`; merge with
    /// `--merge`.
    #[arg(long, value_parser = crate::args::shard, value_name = "K/N")]
    pub shard: Option<gdisph_validation::shard::Shard>,
    /// Run nothing: fit and print from the `--out` folders of every shard of this convergence
    /// study (the same flags), comma-separated.
    #[arg(long, value_delimiter = ',', value_name = "DIR,...")]
    pub merge: Vec<PathBuf>,
}

/// One resolution's result.
struct Row {
    n: usize,
    dx: f64,
    particles: usize,
    report: Report,
}

/// Runs `gdisph converge`.
pub fn run_command(a: &ConvergeArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let mut ns = a.resolutions.clone();
    ns.sort_unstable();
    ns.dedup();
    if ns.len() < 2 {
        return Err(CliError::input("--n: at least two different resolutions"));
    }
    let base = a.run.spec(a.problem, &a.params, 1)?;
    if matches!(base.problem, Problem::KelvinHelmholtz(_)) {
        return Err(CliError::input("kelvin-helmholtz has no exact solution to converge to"));
    }
    let options = Options { region: a.region.region(&base.problem)?, ..Options::default() };
    let jobs: Vec<Job> = ns.iter().map(|&n| Job { label: format!("n{n}"), spec: RunSpec { n, ..base } }).collect();
    let run_job = |job: &Job| {
        let n = job.spec.n;
        run_validated(&job.spec, &options, |_| {}).map_err(|e| {
            let e = match e {
                StudyError::Run(e) => match crate::cmd::run::run_error(e) {
                    CliError::Input(m) => CliError::Input(format!("n = {n}: {m}")),
                    CliError::Internal(m) => CliError::Internal(format!("n = {n}: {m}")),
                    other => other,
                },
                StudyError::Check(e) => CliError::input(format!("n = {n}: {e}")),
                StudyError::Mismatch(m) => CliError::CheckFailed(format!("n = {n}: {m}")),
            };
            Failed::of(&e)
        })
    };
    let flags = (a.shard, &a.merge[..], a.out.as_deref());
    let key = format!("converge-{}", a.problem.name());
    let Some(outcomes) = runs::outcomes(&key, &jobs, &options, flags, out, run_job)? else {
        return Ok(());
    };
    let mut rows = Vec::new();
    for outcome in outcomes {
        let o = outcome.map_err(Failed::into_error)?;
        let n = o.spec.n;
        rows.push(Row { n, dx: 1.0 / n as f64, particles: o.summary.particles, report: o.report });
    }
    let dx: Vec<f64> = rows.iter().map(|r| r.dx).collect();
    let fits: Vec<(Quantity, Option<ConvergenceFit>)> = Quantity::ALL
        .iter()
        .map(|&q| {
            let l1: Vec<f64> = rows.iter().map(|r| r.report.field(q).map_or(f64::NAN, |f| f.norms.l1)).collect();
            (q, convergence_order(&dx, &l1).ok())
        })
        .collect();
    let velocity = rows[0].report.velocity;
    let label = a.problem.name();
    if a.json {
        let per = |f: &dyn Fn(Quantity) -> Value| -> Value {
            Value::Object(Quantity::ALL.iter().map(|&q| (q.name().to_string(), f(q))).collect::<Map<_, _>>())
        };
        let num = |x: f64| serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number);
        let runs: Vec<Value> = rows
            .iter()
            .map(|r| {
                json!({
                    "n": r.n,
                    "dx": num(r.dx),
                    "n_particles": r.particles,
                    "l1": per(&|q| r.report.field(q).map_or(Value::Null, |f| num(f.norms.l1))),
                    "l1_normalised": per(&|q| r.report.field(q).and_then(|f| f.norms.l1_normalised).map_or(Value::Null, num)),
                })
            })
            .collect();
        let fit = |q: Quantity| fits.iter().find(|f| f.0 == q).and_then(|f| f.1);
        let v = json!({
            "problem": label,
            "scheme": base.scheme.name(),
            "kernel": base.kernel.name(),
            "dim": base.dim,
            "velocity": velocity,
            "runs": runs,
            "order": per(&|q| fit(q).map_or(Value::Null, |f| num(f.order))),
            "order_standard_error": per(&|q| fit(q).and_then(|f| f.order_standard_error).map_or(Value::Null, num)),
            "r_squared": per(&|q| fit(q).map_or(Value::Null, |f| num(f.r_squared))),
        });
        writeln!(out, "{v}")?;
    } else {
        writeln!(
            out,
            "{label} {}D with {} ({}): L1 errors at t = {}",
            base.dim,
            base.scheme.name(),
            base.kernel.name(),
            rows[0].report.time
        )?;
        writeln!(
            out,
            "{:>6} {:>10} {:>9} {:>11} {:>11} {:>11} {:>11}",
            "n", "dx", "particles", "rho", velocity, "p", "u"
        )?;
        for r in &rows {
            let l1 = |q| r.report.field(q).map_or("-".to_string(), |f| format!("{:.3e}", f.norms.l1));
            writeln!(
                out,
                "{:>6} {:>10.3e} {:>9} {:>11} {:>11} {:>11} {:>11}",
                r.n,
                r.dx,
                r.particles,
                l1(Quantity::Rho),
                l1(Quantity::V),
                l1(Quantity::P),
                l1(Quantity::U)
            )?;
        }
        let orders: Vec<String> = fits
            .iter()
            .map(|(q, f)| {
                let name = if *q == Quantity::V { velocity } else { q.name() };
                match f {
                    Some(f) => match f.order_standard_error {
                        Some(se) => format!("{name} {:.2} ± {:.2}", f.order, se),
                        None => format!("{name} {:.2}", f.order),
                    },
                    None => format!("{name} -"),
                }
            })
            .collect();
        writeln!(out, "order (L1 ∝ dx^p): {}", orders.join(", "))?;
    }
    if let Some(path) = &a.plot {
        plot(path, &rows, &fits, label, velocity)?;
    }
    Ok(())
}

fn plot(
    path: &std::path::Path,
    rows: &[Row],
    fits: &[(Quantity, Option<ConvergenceFit>)],
    label: &str,
    velocity: &str,
) -> Result<(), CliError> {
    let l1s: Vec<f64> =
        rows.iter().flat_map(|r| r.report.fields.iter().map(|f| f.norms.l1)).filter(|v| *v > 0.0).collect();
    let (lo, hi) = l1s.iter().fold((f64::INFINITY, 0.0_f64), |(a, b), &v| (a.min(v), b.max(v)));
    let (lo, hi) = if lo.is_finite() && hi > 0.0 { (lo / 2.0, hi * 2.0) } else { (1e-6, 1.0) };
    let (dx_lo, dx_hi) = (rows[rows.len() - 1].dx / 1.5, rows[0].dx * 1.5);
    render_png(path, 1000, 750, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(format!("{label}: L1 error against resolution"), (FONT, 24))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(90)
            .build_cartesian_2d((dx_lo..dx_hi).log_scale(), (lo..hi).log_scale())
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("Δx = 1/n")
            .y_desc("L1")
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .x_label_formatter(&|v| format!("{v:.1e}"))
            .draw()
            .map_err(draw_err)?;
        for (k, (q, fit)) in fits.iter().enumerate() {
            let c = COLOURS[k % COLOURS.len()];
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter_map(|r| r.report.field(*q).map(|f| (r.dx, f.norms.l1)))
                .filter(|p| p.1 > 0.0)
                .collect();
            let name = if *q == Quantity::V { velocity } else { q.name() };
            let legend = match fit {
                Some(f) => format!("{name}: p = {:.2}", f.order),
                None => name.to_string(),
            };
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 6, c.filled())))
                .map_err(draw_err)?
                .label(legend)
                .legend(move |(x, y)| Circle::new((x + 10, y), 6, c.filled()));
            if let Some(f) = fit {
                let line: Vec<(f64, f64)> =
                    [rows[0].dx, rows[rows.len() - 1].dx].iter().map(|&d| (d, f.predict(d))).collect();
                chart.draw_series(LineSeries::new(line, c.stroke_width(2))).map_err(draw_err)?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 17))
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(draw_err)?;
        Ok(())
    })
}
