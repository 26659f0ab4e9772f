//! `gdisph run`: a test problem with a scheme, end to end, written as snapshots.

use crate::problem::{ProblemArgs, ProblemName};
use crate::{CliError, args};
use clap::{Args, ValueEnum};
use gdisph_driver::problems::{Deposit, LatticeKind, Problem};
use gdisph_driver::run::{Frame, Initial, Progress, RunError, RunSpec, Summary, run_from};
use gdisph_driver::{Defaults, RunConfig, SmoothingLength};
use gdisph_kernel::kernels::KernelKind;
use gdisph_kernel::riemann::SolverKind;
use gdisph_kernel::schemes::{Reconstruction, SchemeKind, SchemeOptions};
use gdisph_snapshot::WriteOptions;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

/// The snapshot format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// HDF5 in the SWIFT/GADGET layout.
    Hdf5,
    /// CSV with a header row.
    Csv,
}

/// The lattice of the initial conditions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Lattice {
    /// Equal masses, density contrasts by spacing.
    EqualMass,
    /// Equal spacing, density contrasts by mass.
    EqualSpacing,
}

/// The scheme, kernel, resolution and time-stepping choices shared by `run`, `converge` and
/// the studies.
#[derive(Clone, Debug, Args)]
pub struct SchemeArgs {
    /// The scheme: ssph, ssph-ac, gdf, disph, gsph, gsph-case3-2, gdisph, gdisph-balsara.
    #[arg(long, value_parser = args::named::<SchemeKind>)]
    pub scheme: SchemeKind,
    /// β of the modified switch F' = 1 + β(F − 1) (Yuasa & Mori 2023 eq. 40), for gdisph-balsara.
    #[arg(long, value_parser = args::non_negative)]
    pub beta: Option<f64>,
    /// The kernel (default: gaussian for GSPH, cubic-spline otherwise).
    #[arg(long, value_parser = args::named::<KernelKind>)]
    pub kernel: Option<KernelKind>,
    /// The pair Riemann solver for GSPH and GDISPH.
    #[arg(long, value_parser = args::named::<SolverKind>, default_value_t = SchemeOptions::DEFAULT.solver)]
    pub solver: SolverKind,
    /// First-order Riemann states (the particles' own values) instead of the default
    /// second-order, reconstructed and limited ones (GSPH, GDISPH).
    #[arg(long, conflicts_with_all = ["second_order", "reach"])]
    pub first_order: bool,
    /// Second-order Riemann states (the default; kept so that older command lines still run).
    #[arg(long)]
    pub second_order: bool,
    /// How far toward the pair midpoint the second-order states reach: 1 is the midpoint, the
    /// default keeps part of the first-order dissipation (docs/results.md, "Defaults").
    #[arg(long, value_parser = args::positive, default_value_t = Reconstruction::DEFAULT_REACH)]
    pub reach: f64,
    /// λ, the fraction of each GDISPH pair's Riemann heating that its two sides share equally
    /// (docs/equations.md §4.6): 0 is Yuasa & Mori 2023 eq. 15, each side its own (GDISPH only,
    /// as the viscosity's α is for the others).
    #[arg(long, value_parser = args::non_negative, default_value_t = SchemeOptions::DEFAULT.share)]
    pub share: f64,
    /// α_AV of the artificial viscosity (SSPH, SSPH+AC, GDF, DISPH).
    #[arg(long, value_parser = args::non_negative, default_value_t = SchemeOptions::DEFAULT.alpha_av)]
    pub alpha_av: f64,
    /// β_AV of the artificial viscosity.
    #[arg(long, value_parser = args::non_negative, default_value_t = SchemeOptions::DEFAULT.beta_av)]
    pub beta_av: f64,
    /// The Balsara switch on the artificial viscosity.
    #[arg(long)]
    pub balsara: bool,
    /// α_u of the artificial conductivity (ssph-ac).
    #[arg(long, value_parser = args::non_negative, default_value_t = SchemeOptions::DEFAULT.alpha_u)]
    pub alpha_u: f64,
    /// The dimension (default: the problem's).
    #[arg(long, value_parser = args::dimension)]
    pub dim: Option<usize>,
    /// Particles per unit length at density 1 (default: the problem's).
    #[arg(long, value_parser = crate::cmd::riemann::count)]
    pub n: Option<usize>,
    /// The end time (default: the problem's).
    #[arg(long, value_parser = args::positive)]
    pub t_end: Option<f64>,
    /// The float type the whole run computes in.
    #[arg(long, value_parser = args::named::<args::Precision>, default_value_t = args::Precision::F64)]
    pub precision: args::Precision,
    /// The lattice of the initial conditions.
    #[arg(long, value_enum, default_value_t = Lattice::EqualMass)]
    pub lattice: Lattice,
    /// η in h = η (m/ρ)^{1/D}.
    #[arg(long, value_parser = args::positive, default_value_t = Defaults::ETA)]
    pub eta: f64,
    /// C_CFL of the Courant condition dt ≤ C_CFL h/v_sig.
    #[arg(long, value_parser = args::positive, default_value_t = Defaults::COURANT)]
    pub courant: f64,
    /// One time step for all particles instead of hierarchical bins.
    #[arg(long)]
    pub global_dt: bool,
    /// The neighbour limiter: no particle's bin is more than this many bins (a factor 2 each)
    /// coarser than its finest neighbour's (Saitoh & Makino 2009); 0 keeps neighbours in step.
    #[arg(long, value_parser = clap::value_parser!(u8).range(0..=8), default_value_t = Defaults::MAX_BIN_GAP, conflicts_with = "global_dt")]
    pub max_bin_gap: u8,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = crate::cmd::riemann::count)]
    pub threads: Option<usize>,
}

/// Arguments of `gdisph run`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct RunArgs {
    /// The problem.
    #[arg(value_enum)]
    pub problem: ProblemName,
    /// Problem parameters.
    #[command(flatten)]
    pub params: ProblemArgs,
    /// Scheme and run parameters.
    #[command(flatten)]
    pub run: SchemeArgs,
    /// Snapshots after t = 0, evenly spaced; the last, at the end time, is written to --out and
    /// the others (with the initial conditions as number 0) to `STEM_K.EXT`.
    #[arg(long, value_parser = crate::cmd::riemann::count, default_value_t = 1)]
    pub snapshots: usize,
    /// The snapshot format (default: from the extension, HDF5 unless .csv).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// No progress bar and no per-snapshot lines.
    #[arg(long)]
    pub quiet: bool,
    /// Start from this initial-conditions file (SWIFT/GADGET HDF5 layout, singular or plural
    /// dataset names, periodic box [0, Header/BoxSize)) instead of the problem's lattice; the
    /// problem's flags give what the file cannot say (γ, and `--center` for Sedov).
    #[arg(long)]
    pub ic: Option<PathBuf>,
    /// Sedov: how the blast energy is deposited on the lattice: `equal` shares it among the
    /// particles within the central kernel support (SWIFT's example), `kernel` weights it by
    /// W(r, h0).
    #[arg(long, value_parser = |s: &str| s.parse::<Deposit>())]
    pub deposit: Option<Deposit>,
    /// The final snapshot (missing folders are created; default `PROBLEM.hdf5` in the current
    /// folder).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl SchemeArgs {
    /// The run specification for `problem` (with `snapshots` outputs).
    pub fn spec(&self, name: ProblemName, params: &ProblemArgs, snapshots: usize) -> Result<RunSpec, CliError> {
        let problem = params.problem(name)?;
        if self.beta.is_some() && self.scheme != SchemeKind::GdisphBalsara {
            return Err(CliError::input("--beta applies to the gdisph-balsara scheme only"));
        }
        if self.share > 1.0 {
            return Err(CliError::input(format!("--share {:?} must lie in [0, 1]", self.share)));
        }
        if let Some(b) = self.beta
            && b > 1.0
        {
            return Err(CliError::input(format!("--beta {b:?} must lie in [0, 1]")));
        }
        if self.reach > 1.0 {
            return Err(CliError::input(format!("--reach {:?} must lie in (0, 1]", self.reach)));
        }
        let dim = self.dim.unwrap_or(name.default_dim());
        let n = self.n.unwrap_or(name.default_n(dim));
        Ok(RunSpec {
            problem,
            scheme: self.scheme,
            options: SchemeOptions {
                alpha_av: self.alpha_av,
                beta_av: self.beta_av,
                balsara_viscosity: self.balsara,
                alpha_u: self.alpha_u,
                solver: self.solver,
                reconstruction: if self.first_order {
                    Reconstruction::FirstOrder
                } else {
                    Reconstruction::SecondOrder { reach: self.reach }
                },
                beta: self.beta,
                share: self.share,
            },
            kernel: self.kernel.unwrap_or(RunSpec::default_kernel(self.scheme)),
            dim,
            n,
            t_end: self.t_end.unwrap_or(problem.t_end()),
            precision: self.precision,
            snapshots,
            lattice: match self.lattice {
                Lattice::EqualMass => LatticeKind::EqualMass,
                Lattice::EqualSpacing => LatticeKind::EqualSpacing,
            },
            config: RunConfig {
                smoothing: SmoothingLength { eta: self.eta, ..SmoothingLength::default() },
                courant: self.courant,
                global_dt: self.global_dt,
                max_bin_gap: self.max_bin_gap,
                ..RunConfig::default()
            },
            threads: self.threads,
        })
    }
}

/// The path of snapshot `k` of `count` for the final path `out`.
pub fn snapshot_path(out: &Path, k: usize, count: usize) -> PathBuf {
    if k == count {
        return out.to_path_buf();
    }
    let stem = out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "snapshot".into());
    let name = match out.extension() {
        Some(ext) => format!("{stem}_{k:04}.{}", ext.to_string_lossy()),
        None => format!("{stem}_{k:04}"),
    };
    out.with_file_name(name)
}

/// Writes `frame` as a snapshot at `path`, in `format`.
pub fn write_frame(frame: &Frame, spec: &RunSpec, path: &Path, format: Format) -> Result<(), String> {
    let snap = &frame.snapshot;
    let result = match format {
        Format::Csv => snap.write_csv(path),
        Format::Hdf5 => snap.write_hdf5(path, &WriteOptions { precision: spec.precision, ..WriteOptions::default() }),
    };
    result.map_err(|e| e.to_string())
}

/// The one-line summary of a run.
pub fn summary_line(spec: &RunSpec, s: &Summary) -> String {
    format!(
        "{} {}D {} with {} ({}, {}): {} particles, {} steps (finest bin {}, {} wake-ups, {} grid builds), {:.2} s (density {:.2} and force {:.2} for {} updates{} and {} pairs, other {:.2}), {:.3e} particle-updates/s, energy error {:+.2e}{}, momentum error {:.1e}",
        spec.problem.name(),
        spec.dim,
        spec.precision.name(),
        spec.scheme.name(),
        spec.kernel.name(),
        if spec.scheme.uses_riemann_solver() { spec.options.solver.name() } else { "no solver" },
        s.particles,
        s.counters.steps,
        s.counters.finest_bin,
        s.counters.wake_ups,
        s.counters.grid_builds,
        s.wall_seconds,
        s.counters.seconds_density,
        s.counters.seconds_force,
        s.counters.particle_updates,
        if s.counters.halo_updates > 0 {
            format!(" (and {} halo refreshes)", s.counters.halo_updates)
        } else {
            String::new()
        },
        s.counters.pair_evaluations,
        s.counters.seconds_other,
        s.counters.particle_updates as f64 / s.wall_seconds.max(1e-9),
        s.energy_error,
        if s.counters.cooling_floor_hits > 0 {
            format!(" ({} kicks held at the cooling floor)", s.counters.cooling_floor_hits)
        } else {
            String::new()
        },
        s.momentum_error,
    )
}

/// A progress bar on a terminal, nothing otherwise.
pub struct ProgressBar(Option<indicatif::ProgressBar>);

impl ProgressBar {
    /// A bar (of the run's fraction done), shown only when stderr is a terminal and not
    /// `quiet`.
    pub fn new(quiet: bool) -> Self {
        if quiet || !std::io::stderr().is_terminal() {
            return Self(None);
        }
        let bar = indicatif::ProgressBar::new(1000);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise}]")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Self(Some(bar))
    }

    /// Updates the bar.
    pub fn update(&self, p: &Progress) {
        if let Some(bar) = &self.0 {
            bar.set_position((1000.0 * p.time / p.t_end).round() as u64);
            bar.set_message(format!(
                "{:.4} / {}, step {}, {:.3e} updates/s",
                p.time, p.t_end, p.steps, p.updates_per_second
            ));
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.0 {
            bar.finish_and_clear();
        }
    }
}

/// Runs `gdisph run`.
pub fn run_command(a: &RunArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let mut spec = a.run.spec(a.problem, &a.params, a.snapshots)?;
    match (&mut spec.problem, a.deposit) {
        (Problem::Sedov(s), Some(d)) => s.deposit = d,
        (_, Some(_)) => return Err(CliError::input("--deposit applies to the sedov problem only")),
        _ => {}
    }
    let ic = match &a.ic {
        Some(path) => {
            let snapshot = gdisph_snapshot::Snapshot::read(path)
                .map_err(|e| CliError::input(format!("--ic {}: {e}", path.display())))?;
            spec.dim = snapshot.dimension;
            Some(snapshot)
        }
        None => None,
    };
    let out_path = a.out.clone().unwrap_or_else(|| PathBuf::from(format!("{}.hdf5", a.problem.name())));
    let format = a.format.unwrap_or(match out_path.extension().and_then(|e| e.to_str()) {
        Some("csv") => Format::Csv,
        _ => Format::Hdf5,
    });
    if let Some(dir) = out_path.parent()
        && !dir.as_os_str().is_empty()
    {
        std::fs::create_dir_all(dir).map_err(|e| {
            CliError::input(format!("--out {}: cannot create {}: {e}", out_path.display(), dir.display()))
        })?;
    }
    let bar = ProgressBar::new(a.quiet);
    let mut index = 0usize;
    let mut lines = Vec::new();
    let initial = ic.as_ref().map_or(Initial::Lattice, Initial::File);
    let result = run_from(
        &spec,
        initial,
        |frame| {
            let path = snapshot_path(&out_path, index, spec.snapshots);
            if index > 0 || spec.snapshots > 1 {
                write_frame(&frame, &spec, &path, format)?;
            }
            let t = &frame.totals;
            lines.push(format!(
                "t = {:<10.6} mass {:.12e}  momentum ({:+.3e}, {:+.3e}, {:+.3e})  energy {:.12e}{}",
                frame.snapshot.time,
                t.mass,
                t.momentum[0],
                t.momentum[1],
                t.momentum[2],
                t.energy(),
                if index > 0 || spec.snapshots > 1 { format!("  -> {}", path.display()) } else { String::new() }
            ));
            index += 1;
            Ok(())
        },
        |p| bar.update(p),
    );
    bar.finish();
    let summary = result.map_err(run_error)?;
    if !a.quiet {
        for l in &lines {
            writeln!(out, "{l}")?;
        }
    }
    writeln!(out, "{}", summary_line(&spec, &summary))?;
    Ok(())
}

/// A driver error as the CLI reports it: invalid input (exit 2) or a run that failed on its
/// own (exit 3).
pub fn run_error(e: RunError) -> CliError {
    if e.is_invalid_input() { CliError::input(e.to_string()) } else { CliError::Internal(e.to_string()) }
}
