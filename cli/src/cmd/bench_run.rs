//! `gdisph bench run`: the reference driver's speed on the 3D Sedov blast.
//!
//! For each size n (n³ particles), precision and thread count, runs `sedov --dim 3 --n n` with
//! the given scheme (default GDISPH) and the run's defaults (kernel, solver, C_CFL) from t = 0
//! to `--t-end` (default 0.05, SWIFT's Sedov example's end time), and reports the
//! particle-steps per second (particles kicked as the finer particle of their pairs, summed over
//! the kicks, per second of wall time: N × steps for a global step), the pair evaluations per
//! second, the time split (density, force, other) and the peak heap per particle (the most
//! bytes the run held at once, counted by the binary's allocator, divided by n³; the output
//! frames are not kept), and the ratios a comparison asks for: the speed-up over one thread,
//! f32's speed against f64's, and the cost per update against the smallest size's (O(N) work
//! per step keeps it flat).
//!
//! The machines are shared and noisy: `--repeat K` runs every configuration K times, in turn
//! (so that a change of load hits them all alike), and keeps each one's fastest run. A ratio is
//! best measured in one go: `--side-by-side` runs each size's f32 and f64 one-thread runs at the
//! same time, one per core, so that the host's load, which on a shared machine changes within a
//! minute, slows both alike; their f64/f32 column is then the median over the K rounds of each
//! round's own ratio (and their peak memory, which one allocator counts for both, is not
//! reported).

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
    /// Runs of each configuration, taken in turn; the fastest is reported.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..), default_value_t = 1)]
    pub repeat: u32,
    /// Run each size's f32 and f64 one-thread runs at the same time, one per core: their
    /// f64/f32 ratio is then the median of the rounds' own ratios (needs `--precision f32,f64`,
    /// 1 in `--threads` and two cores).
    #[arg(long)]
    pub side_by_side: bool,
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
    /// wall(1 thread)/wall, same size and precision.
    speed_up: Option<f64>,
    /// wall(f64)/wall(f32), same size and threads (on the f32 row); with `--side-by-side`, on
    /// one thread, the median of `side_by_side_ratios`.
    f32_speed_ratio: Option<f64>,
    /// With `--side-by-side`, on the 1-thread f32 row: each round's wall(f64)/wall(f32) of the
    /// two runs made at once.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    side_by_side_ratios: Vec<f64>,
    /// ns/update over the smallest size's, same precision and threads.
    cost_per_update_ratio: Option<f64>,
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
    sizes.dedup();
    let configs: Vec<(usize, args::Precision, usize)> = sizes
        .iter()
        .flat_map(|&n| a.precision.iter().flat_map(move |&p| a.threads.iter().map(move |&t| (n, p, t))))
        .collect();
    // The index of each 1-thread f32 configuration's f64 partner, run at the same time.
    let partner: Vec<Option<usize>> = configs
        .iter()
        .map(|&(n, precision, threads)| {
            (a.side_by_side && threads == 1 && precision == args::Precision::F32)
                .then(|| configs.iter().position(|&c| c == (n, args::Precision::F64, 1)))
                .flatten()
        })
        .collect();
    if a.side_by_side && partner.iter().all(Option::is_none) {
        return Err(CliError::input("--side-by-side needs --precision f32,f64 and 1 among --threads"));
    }
    let spec_of = |(n, precision, threads): (usize, args::Precision, usize)| {
        let mut spec = RunSpec::new(Problem::Sedov(Sedov::default()), scheme, 3, n);
        spec.kernel = kernel;
        spec.precision = precision;
        spec.t_end = a.t_end;
        spec.threads = Some(threads);
        spec.config.global_dt = a.global_dt;
        spec
    };
    let run_one = |spec: &RunSpec| run_problem(spec, |_| Ok(()), |_| {}).map_err(crate::cmd::run::run_error);
    let mut best: Vec<Option<(gdisph_driver::run::Summary, Option<usize>)>> = configs.iter().map(|_| None).collect();
    let mut ratios: Vec<Vec<f64>> = configs.iter().map(|_| Vec::new()).collect();
    for _ in 0..a.repeat {
        for (k, &config) in configs.iter().enumerate() {
            if partner.contains(&Some(k)) {
                // Run with its f32 partner.
                continue;
            }
            let spec = spec_of(config);
            let done = match partner[k] {
                None => {
                    let (summary, peak) = memory::measure(|| run_one(&spec));
                    vec![(k, spec, summary?, peak)]
                }
                Some(other) => {
                    let other_spec = spec_of(configs[other]);
                    let (mine, theirs) = std::thread::scope(|s| {
                        let theirs = s.spawn(|| run_one(&other_spec));
                        let mine = run_one(&spec);
                        (mine, theirs.join().expect("a bench run does not panic"))
                    });
                    let (mine, theirs) = (mine?, theirs?);
                    ratios[k].push(theirs.wall_seconds / mine.wall_seconds);
                    vec![(k, spec, mine, None), (other, other_spec, theirs, None)]
                }
            };
            for (k, spec, summary, peak) in done {
                if !a.json {
                    writeln!(out, "{}", summary_line(&spec, &summary))?;
                }
                if best[k].as_ref().is_none_or(|(b, _)| summary.wall_seconds < b.wall_seconds) {
                    best[k] = Some((summary, peak));
                }
            }
        }
    }
    let mut rows = Vec::new();
    for ((&(n, precision, threads), best), side_by_side_ratios) in configs.iter().zip(best).zip(ratios) {
        let (summary, peak) = best.expect("every configuration ran at least once");
        let c = summary.counters;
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
            speed_up: None,
            f32_speed_ratio: None,
            side_by_side_ratios,
            cost_per_update_ratio: None,
        });
    }
    fill_ratios(&mut rows);
    if a.json {
        writeln!(out, "{}", serde_json::to_string(&rows).map_err(CliError::input)?)?;
    } else {
        writeln!(
            out,
            "\n|   n³ | precision | threads | steps | updates | wall s | ns/update | pairs/s | density / force / other s | bytes/particle | speed-up | f64/f32 wall | ns/update ÷ smallest n³ |"
        )?;
        writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|---|")?;
        let ratio = |x: Option<f64>| x.map_or("–".into(), |x| format!("{x:.2}"));
        for r in &rows {
            writeln!(
                out,
                "| {}³ | {} | {} | {} | {} | {:.2} | {:.0} | {:.3e} | {:.2} / {:.2} / {:.2} | {} | {} | {} | {} |",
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
                r.peak_bytes_per_particle.map_or("n/a".into(), |b| format!("{b:.0}")),
                ratio(r.speed_up),
                match r.side_by_side_ratios.len() {
                    0 => ratio(r.f32_speed_ratio),
                    k => format!("{} (side by side, median of {k})", ratio(r.f32_speed_ratio)),
                },
                ratio(r.cost_per_update_ratio),
            )?;
        }
    }
    Ok(())
}

/// The ratios between rows: each row against the 1-thread row of its size and precision, the
/// f32 row against the f64 row of its size and threads (the median of its side-by-side rounds'
/// ratios where it has them), and each row's cost per update against the smallest size's of its
/// precision and threads (where those rows exist).
fn fill_ratios(rows: &mut [Row]) {
    let find = |rows: &[Row], n: usize, precision: &str, threads: usize| {
        rows.iter()
            .find(|r| r.n == n && r.precision == precision && r.threads == threads)
            .map(|r| (r.wall_seconds, r.ns_per_update))
    };
    let smallest = rows.iter().map(|r| r.n).min();
    let ratios: Vec<_> = rows
        .iter()
        .map(|r| {
            let speed_up = (r.threads != 1)
                .then(|| find(rows, r.n, &r.precision, 1))
                .flatten()
                .map(|(one, _)| one / r.wall_seconds);
            let f32_speed_ratio = if r.side_by_side_ratios.is_empty() {
                (r.precision == "f32")
                    .then(|| find(rows, r.n, "f64", r.threads))
                    .flatten()
                    .map(|(f64_wall, _)| f64_wall / r.wall_seconds)
            } else {
                Some(median(&r.side_by_side_ratios))
            };
            let cost = smallest
                .filter(|&n0| n0 != r.n)
                .and_then(|n0| find(rows, n0, &r.precision, r.threads))
                .map(|(_, ns0)| r.ns_per_update / ns0);
            (speed_up, f32_speed_ratio, cost)
        })
        .collect();
    for (r, (speed_up, f32_speed_ratio, cost)) in rows.iter_mut().zip(ratios) {
        r.speed_up = speed_up;
        r.f32_speed_ratio = f32_speed_ratio;
        r.cost_per_update_ratio = cost;
    }
}

/// The median of a non-empty list (the mean of the middle two for an even count).
fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 { v[m] } else { 0.5 * (v[m - 1] + v[m]) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(n: usize, precision: &str, threads: usize, wall_seconds: f64, updates: u64) -> Row {
        Row {
            n,
            particles: n * n * n,
            precision: precision.into(),
            threads,
            steps: 1,
            wall_seconds,
            updates,
            ns_per_update: wall_seconds * 1e9 / updates as f64,
            particle_steps_per_second: 0.0,
            pair_evaluations_per_second: 0.0,
            seconds_density: 0.0,
            seconds_force: 0.0,
            seconds_other: 0.0,
            peak_bytes_per_particle: None,
            energy_error: 0.0,
            speed_up: None,
            f32_speed_ratio: None,
            side_by_side_ratios: Vec::new(),
            cost_per_update_ratio: None,
        }
    }

    #[test]
    fn each_ratio_takes_its_own_reference_row() {
        let mut rows = vec![
            row(16, "f32", 1, 8.0, 100),
            row(16, "f64", 1, 10.0, 100),
            row(16, "f64", 2, 5.5, 100),
            row(32, "f64", 1, 130.0, 1000),
            row(32, "f64", 2, 70.0, 1000),
        ];
        fill_ratios(&mut rows);
        let close = |got: Option<f64>, want: Option<f64>| match (got, want) {
            (Some(g), Some(w)) => approx::relative_eq!(g, w, max_relative = 1e-12),
            (g, w) => g.is_none() && w.is_none(),
        };
        let want = [
            (None, Some(10.0 / 8.0), None),
            (None, None, None),
            (Some(10.0 / 5.5), None, None),
            // 130 ns against 100 ns per update; the 2-thread row against the 2-thread one.
            (None, None, Some(1.3)),
            (Some(130.0 / 70.0), None, Some(70.0 / 55.0)),
        ];
        for (r, w) in rows.iter().zip(want) {
            assert!(
                close(r.speed_up, w.0) && close(r.f32_speed_ratio, w.1) && close(r.cost_per_update_ratio, w.2),
                "{}³ {} {} threads: {:?} {:?} {:?} against {w:?}",
                r.n,
                r.precision,
                r.threads,
                r.speed_up,
                r.f32_speed_ratio,
                r.cost_per_update_ratio
            );
        }
    }

    #[test]
    fn a_side_by_side_ratio_is_the_median_of_its_rounds_not_that_of_the_fastest_runs() {
        let mut rows = vec![row(32, "f32", 1, 5.0, 100), row(32, "f64", 1, 5.5, 100), row(32, "f32", 2, 3.0, 100)];
        // The fastest runs, 5.0 s and 5.5 s, came from different rounds and would say 1.1.
        rows[0].side_by_side_ratios = vec![1.3, 1.1, 1.25];
        fill_ratios(&mut rows);
        approx::assert_relative_eq!(rows[0].f32_speed_ratio.expect("a ratio"), 1.25, max_relative = 1e-12);
        // No f64 row on 2 threads: no ratio, side by side or not.
        assert_eq!(rows[2].f32_speed_ratio, None);
        approx::assert_relative_eq!(median(&[1.4, 1.0, 1.2, 1.1]), 1.15, max_relative = 1e-12);
    }
}
