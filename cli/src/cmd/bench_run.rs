//! `gdisph bench run`: the reference driver's speed on the 3D Sedov blast.
//!
//! For each size n (n³ particles), precision and thread count, runs `sedov --dim 3 --n n` with
//! the given scheme (default GDISPH) and the run's defaults (kernel, solver, C_CFL) from t = 0
//! to `--t-end` (default 0.05, SWIFT's Sedov example's end time), and reports the
//! particle-steps per second (particles kicked as the finer particle of their pairs, summed over
//! the kicks, per second of wall time: N × steps for a global step), the pair evaluations per
//! second, the time split (density, force, other) and the peak heap per particle (the most
//! bytes the run held at once, counted by the binary's allocator, divided by n³; the output
//! frames are not kept).

use crate::cmd::run::summary_line;
use crate::{CliError, args};
use clap::Args;
use gdisph_driver::problems::{Problem, Sedov};
use gdisph_driver::run::RunSpec;
use gdisph_driver::run::run as run_problem;
use gdisph_kernel::kernels::KernelKind;
use gdisph_kernel::schemes::SchemeKind;
use gdisph_validation::study::memory;
use serde::Serialize;
use std::io::Write;

/// Arguments of `gdisph bench run`.
#[derive(Debug, Args)]
pub struct BenchRunArgs {
    /// Particles per unit length, a comma-separated list (n³ particles each).
    #[arg(long, value_delimiter = ',', default_value = "16,32,64")]
    pub sizes: Vec<usize>,
    /// Thread counts, a comma-separated list.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// The scheme.
    #[arg(long, default_value = "gdisph")]
    pub scheme: String,
    /// The kernel (default: the scheme's, as `gdisph run` chooses it).
    #[arg(long)]
    pub kernel: Option<String>,
    /// Simulated time of each run.
    #[arg(long, value_parser = args::positive, default_value_t = 0.05)]
    pub t_end: f64,
    /// The float types, a comma-separated list (f32, f64).
    #[arg(long, value_delimiter = ',', value_parser = args::named::<args::Precision>, default_value = "f64")]
    pub precision: Vec<args::Precision>,
    /// One time step for all particles.
    #[arg(long)]
    pub global_dt: bool,
    /// Print one JSON array instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Row {
    n: usize,
    particles: usize,
    precision: String,
    threads: usize,
    steps: u64,
    wall_seconds: f64,
    updates: u64,
    ns_per_update: f64,
    particle_steps_per_second: f64,
    pair_evaluations_per_second: f64,
    seconds_density: f64,
    seconds_force: f64,
    seconds_other: f64,
    peak_bytes_per_particle: Option<f64>,
    energy_error: f64,
}

/// Runs `gdisph bench run`.
pub fn run(a: &BenchRunArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if a.sizes.is_empty() || a.sizes.iter().any(|&n| n < 2) || a.threads.is_empty() || a.threads.contains(&0) {
        return Err(CliError::input("--sizes and --threads need positive values (sizes at least 2)"));
    }
    let scheme = args::named::<SchemeKind>(&a.scheme).map_err(|e| CliError::input(format!("--scheme {e}")))?;
    let kernel = match &a.kernel {
        Some(k) => args::named::<KernelKind>(k).map_err(|e| CliError::input(format!("--kernel {e}")))?,
        None => RunSpec::default_kernel(scheme),
    };
    let mut sizes = a.sizes.clone();
    sizes.sort_unstable();
    let mut rows = Vec::new();
    for &n in &sizes {
        for (&precision, &threads) in a.precision.iter().flat_map(|p| a.threads.iter().map(move |t| (p, t))) {
            let mut spec = RunSpec::new(Problem::Sedov(Sedov::default()), scheme, 3, n);
            spec.kernel = kernel;
            spec.precision = precision;
            spec.t_end = a.t_end;
            spec.threads = Some(threads);
            spec.config.global_dt = a.global_dt;
            let (summary, peak) = memory::measure(|| run_problem(&spec, |_| Ok(()), |_| {}));
            let summary = summary.map_err(crate::cmd::run::run_error)?;
            let c = summary.counters;
            if !a.json {
                writeln!(out, "{}", summary_line(&spec, &summary))?;
            }
            rows.push(Row {
                n,
                particles: summary.particles,
                precision: precision.name().to_string(),
                threads,
                steps: c.steps,
                wall_seconds: summary.wall_seconds,
                updates: c.particle_updates,
                ns_per_update: summary.wall_seconds * 1e9 / c.particle_updates.max(1) as f64,
                particle_steps_per_second: c.particle_updates as f64 / summary.wall_seconds,
                pair_evaluations_per_second: c.pair_evaluations as f64 / summary.wall_seconds,
                seconds_density: c.seconds_density,
                seconds_force: c.seconds_force,
                seconds_other: c.seconds_other,
                peak_bytes_per_particle: peak.map(|b| b as f64 / summary.particles as f64),
                energy_error: summary.energy_error,
            });
        }
    }
    if a.json {
        writeln!(out, "{}", serde_json::to_string(&rows).map_err(CliError::input)?)?;
    } else {
        writeln!(
            out,
            "\n|   n³ | precision | threads | steps | updates | wall s | ns/update | pairs/s | density / force / other s | bytes/particle |"
        )?;
        writeln!(out, "|---|---|---|---|---|---|---|---|---|---|")?;
        for r in &rows {
            writeln!(
                out,
                "| {}³ | {} | {} | {} | {} | {:.2} | {:.0} | {:.3e} | {:.2} / {:.2} / {:.2} | {} |",
                r.n,
                r.precision,
                r.threads,
                r.steps,
                r.updates,
                r.wall_seconds,
                r.ns_per_update,
                r.pair_evaluations_per_second,
                r.seconds_density,
                r.seconds_force,
                r.seconds_other,
                r.peak_bytes_per_particle.map_or("n/a".into(), |b| format!("{b:.0}"))
            )?;
        }
    }
    Ok(())
}
