//! One run of a test problem with a scheme, end to end: initial conditions, the driver, output
//! frames at evenly spaced times (predictions: they do not change the run), and a summary.
//! The run-time choices of precision and dimension select one of six monomorphised runs; the
//! kernel and the scheme are dispatched inside the loops ([`AnyKernel`], [`AnyScheme`]).

use crate::problems::{LatticeKind, Problem, ProblemError, from_snapshot};
use crate::simulation::{State, Totals, totals};
use crate::{Counters, DriverError, RunConfig, Simulation};
use gdisph_kernel::kernels::{AnyKernel, KernelKind};
use gdisph_kernel::schemes::{AnyScheme, SchemeKind, SchemeOptions};
use gdisph_kernel::{IdealGas, Real};
use gdisph_snapshot::{MetaValue, Metadata, Snapshot};
use std::time::Instant;

pub use gdisph_kernel::Precision;

/// Everything that defines a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSpec {
    /// The problem and its parameters.
    pub problem: Problem,
    /// The scheme.
    pub scheme: SchemeKind,
    /// The scheme's options (viscosity, solver, switch).
    pub options: SchemeOptions,
    /// The kernel.
    pub kernel: KernelKind,
    /// The dimension, 1 to 3.
    pub dim: usize,
    /// Particles per unit length at density 1.
    pub n: usize,
    /// The end time.
    pub t_end: f64,
    /// The float type.
    pub precision: Precision,
    /// Output frames after t = 0, evenly spaced, the last at `t_end` (at least 1).
    pub snapshots: usize,
    /// How density contrasts are laid out.
    pub lattice: LatticeKind,
    /// Time stepping and smoothing lengths.
    pub config: RunConfig,
    /// Worker threads (None: rayon's default, all cores).
    pub threads: Option<usize>,
}

impl RunSpec {
    /// `scheme` on `problem` in `dim` dimensions with `n` particles per unit length, to the
    /// problem's end time, with every other choice at its default (one output, f64, the
    /// scheme's default kernel, [`RunConfig::default`]).
    pub fn new(problem: Problem, scheme: SchemeKind, dim: usize, n: usize) -> Self {
        Self {
            problem,
            scheme,
            options: SchemeOptions::DEFAULT,
            kernel: Self::default_kernel(scheme),
            dim,
            n,
            t_end: problem.t_end(),
            precision: Precision::F64,
            snapshots: 1,
            lattice: LatticeKind::EqualMass,
            config: RunConfig::default(),
            threads: None,
        }
    }

    /// The kernel a scheme uses unless told otherwise: the Gaussian for GSPH (which Yuasa & Mori
    /// (2023) note does not work as well with compact kernels), the cubic spline otherwise.
    pub fn default_kernel(scheme: SchemeKind) -> KernelKind {
        match scheme {
            SchemeKind::Gsph | SchemeKind::GsphCase32 => KernelKind::Gaussian,
            _ => KernelKind::CubicSpline,
        }
    }
}

/// The git revision this crate was built from (or `"unknown"`).
pub const GIT_REVISION: &str = env!("GDISPH_GIT_REVISION");

impl RunSpec {
    /// The run's description as snapshot metadata: the problem's parameters and `scheme`,
    /// `kernel`, `solver`, `precision`, `dimension`, `n`, `eta`, `lattice`, the scheme options
    /// (GDISPH's with its `share`), the time stepping (`time_stepping`, `courant` and, with bins, `max_bin_gap`), `code` and
    /// `git_revision`.
    pub fn metadata(&self) -> Metadata {
        let mut m = self.problem.to_metadata();
        let mut s = |k: &str, v: &str| {
            m.insert(k.into(), MetaValue::Str(v.into()));
        };
        s("scheme", self.scheme.name());
        s("kernel", self.kernel.name());
        s("solver", if self.scheme.uses_riemann_solver() { self.options.solver.name() } else { "none" });
        s("precision", self.precision.name());
        s(
            "lattice",
            match self.lattice {
                LatticeKind::EqualMass => "equal-mass",
                LatticeKind::EqualSpacing => "equal-spacing",
            },
        );
        s("code", concat!("gdisph ", env!("CARGO_PKG_VERSION")));
        s("git_revision", GIT_REVISION);
        s("time_stepping", if self.config.global_dt { "global" } else { "hierarchical" });
        if !self.config.global_dt {
            m.insert("max_bin_gap".into(), MetaValue::I64(i64::from(self.config.max_bin_gap)));
        }
        m.insert("n".into(), MetaValue::I64(self.n as i64));
        for (k, v) in [
            ("eta", self.config.smoothing.eta),
            ("courant", self.config.courant),
            ("alpha_av", self.options.alpha_av),
            ("beta_av", self.options.beta_av),
            ("alpha_u", self.options.alpha_u),
        ] {
            m.insert(k.into(), MetaValue::F64(v));
        }
        m.insert("balsara_viscosity".into(), MetaValue::I64(self.options.balsara_viscosity as i64));
        let reconstruction = self.options.reconstruction;
        m.insert("second_order".into(), MetaValue::I64(reconstruction.is_second_order() as i64));
        if let Some(reach) = reconstruction.reach() {
            m.insert("reach".into(), MetaValue::F64(reach));
        }
        if let Some(beta) = self.options.beta {
            m.insert("beta".into(), MetaValue::F64(beta));
        }
        if matches!(self.scheme, SchemeKind::Gdisph | SchemeKind::GdisphBalsara) {
            m.insert("share".into(), MetaValue::F64(self.options.share));
        }
        m
    }
}

/// One output: the particle data at a time as the snapshot that is written (drifted
/// predictions in id order, widened to f64, with the run's metadata), and its conserved
/// totals. Frames are handed to the sink by value, so writing one borrows these arrays and
/// keeping one moves them: nothing is copied after the state is read out.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The particles, the box (its lower corner as `box_lo_x/y/z` in the metadata: our boxes
    /// need not start at the origin, SWIFT's do) and the run's metadata ([`RunSpec::metadata`]).
    pub snapshot: Snapshot,
    /// Conserved totals: mass, momentum (3 components), kinetic and internal energy.
    pub totals: FrameTotals,
}

/// Conserved totals of a frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FrameTotals {
    /// Σ m.
    pub mass: f64,
    /// Σ m v.
    pub momentum: [f64; 3],
    /// Σ m v²/2.
    pub kinetic: f64,
    /// Σ m u.
    pub internal: f64,
}

impl FrameTotals {
    /// Kinetic plus internal.
    pub fn energy(&self) -> f64 {
        self.kinetic + self.internal
    }

    fn from<const D: usize>(t: &Totals<D>) -> Self {
        let mut momentum = [0.0; 3];
        momentum[..D].copy_from_slice(&t.momentum);
        Self { mass: t.mass, momentum, kinetic: t.kinetic, internal: t.internal }
    }
}

/// A progress report, sent after each kick.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Simulation time.
    pub time: f64,
    /// The end time.
    pub t_end: f64,
    /// Kick events so far.
    pub steps: u64,
    /// Particle updates per second of wall time so far.
    pub updates_per_second: f64,
}

/// What a finished run reports.
#[derive(Clone, Copy, Debug)]
pub struct Summary {
    /// Particles.
    pub particles: usize,
    /// Work counters.
    pub counters: Counters,
    /// Wall time in seconds.
    pub wall_seconds: f64,
    /// (E_end − E_0)/E_0.
    pub energy_error: f64,
    /// |Σ m v(t_end) − Σ m v(0)| divided by Σ m |v| at the end (a scale for round-off).
    pub momentum_error: f64,
}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The problem could not be set up.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// The driver stopped.
    #[error(transparent)]
    Driver(#[from] DriverError),
    /// A parameter combination is invalid.
    #[error("{0}")]
    Invalid(String),
    /// The output sink failed.
    #[error("writing output: {0}")]
    Output(String),
}

/// Where a run's particles come from.
#[derive(Clone, Copy, Debug)]
pub enum Initial<'a> {
    /// The problem's own lattice set-up.
    Lattice,
    /// An initial-conditions file in the SWIFT/GADGET layout ([`from_snapshot`]); the problem
    /// gives γ and what the checker needs (e.g. the Sedov centre).
    File(&'a Snapshot),
}

impl RunError {
    /// Whether the error is about the input (the problem's parameters, the initial conditions,
    /// an unwritable output) rather than a run that failed on its own.
    pub fn is_invalid_input(&self) -> bool {
        match self {
            RunError::Problem(_) | RunError::Invalid(_) | RunError::Output(_) => true,
            RunError::Driver(e) => e.is_invalid_input(),
        }
    }
}

/// Runs `spec` from the problem's own initial conditions, handing each frame (t = 0 first,
/// then the outputs) to `sink` and progress reports to `progress`.
pub fn run(
    spec: &RunSpec,
    sink: impl FnMut(Frame) -> Result<(), String> + Send,
    progress: impl FnMut(&Progress) + Send,
) -> Result<Summary, RunError> {
    run_from(spec, Initial::Lattice, sink, progress)
}

/// Runs `spec` from `initial` (see [`run`]).
pub fn run_from(
    spec: &RunSpec,
    initial: Initial<'_>,
    mut sink: impl FnMut(Frame) -> Result<(), String> + Send,
    mut progress: impl FnMut(&Progress) + Send,
) -> Result<Summary, RunError> {
    if !(1..=3).contains(&spec.dim) {
        return Err(RunError::Invalid(format!("dimension {} (expected 1, 2 or 3)", spec.dim)));
    }
    if !(spec.t_end > 0.0 && spec.t_end.is_finite()) {
        return Err(RunError::Invalid(format!("end time {} must be positive", spec.t_end)));
    }
    if spec.snapshots == 0 {
        return Err(RunError::Invalid("at least one snapshot".into()));
    }
    let mut body = move || -> Result<Summary, RunError> {
        macro_rules! go {
            ($t:ty, $d:literal) => {
                run_generic::<$t, $d>(spec, initial, &mut sink, &mut progress)
            };
        }
        match (spec.precision, spec.dim) {
            (Precision::F32, 1) => go!(f32, 1),
            (Precision::F32, 2) => go!(f32, 2),
            (Precision::F32, _) => go!(f32, 3),
            (Precision::F64, 1) => go!(f64, 1),
            (Precision::F64, 2) => go!(f64, 2),
            (Precision::F64, _) => go!(f64, 3),
        }
    };
    match spec.threads {
        Some(threads) => rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build()
            .map_err(|e| RunError::Invalid(format!("thread pool: {e}")))?
            .install(body),
        None => body(),
    }
}

fn run_generic<T: Real, const D: usize>(
    spec: &RunSpec,
    initial: Initial<'_>,
    sink: &mut dyn FnMut(Frame) -> Result<(), String>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Summary, RunError> {
    let start = Instant::now();
    let ic = match initial {
        Initial::Lattice => spec.problem.initial_conditions::<T, D>(spec.n, spec.lattice, spec.config.smoothing.eta)?,
        Initial::File(snapshot) => from_snapshot::<T, D>(
            snapshot,
            spec.problem.gamma(),
            spec.config.smoothing.eta,
            spec.kernel.support_factor::<f64>(),
        )?,
    };
    let gas = IdealGas::new(T::lit(ic.gamma)).map_err(|e| RunError::Invalid(e.to_string()))?;
    let scheme: AnyScheme<T> = spec.scheme.build(gas, &spec.options);
    let kernel = AnyKernel::from(spec.kernel);
    let mut sim = Simulation::new(kernel, scheme, ic.domain, ic.particles, ic.ids, 0.0, spec.t_end, spec.config)?;
    let first = sim.state_at(0.0);
    let start_totals = totals(&first.particles);
    let e0 = start_totals.energy();
    let metadata = spec.metadata();
    sink(frame(&first, &sim, &metadata, spec.kernel)).map_err(RunError::Output)?;
    let mut last = first;
    for k in 1..=spec.snapshots {
        let t_out = if k == spec.snapshots { spec.t_end } else { spec.t_end * k as f64 / spec.snapshots as f64 };
        let t_end = spec.t_end;
        sim.advance_to(t_out, |s| {
            let c = s.counters();
            let elapsed = start.elapsed().as_secs_f64().max(1e-9);
            progress(&Progress {
                time: s.time(),
                t_end,
                steps: c.steps,
                updates_per_second: c.particle_updates as f64 / elapsed,
            });
        })?;
        last = sim.state_at(t_out);
        sink(frame(&last, &sim, &metadata, spec.kernel)).map_err(RunError::Output)?;
    }
    let totals = totals(&last.particles);
    let momentum: f64 =
        totals.momentum.iter().zip(&start_totals.momentum).map(|(p, q)| (p - q) * (p - q)).sum::<f64>().sqrt();
    let scale: f64 = last.particles.iter().map(|p| p.mass.as_f64() * p.velocity.cast::<f64>().norm()).sum();
    Ok(Summary {
        particles: sim.len(),
        counters: sim.counters(),
        wall_seconds: start.elapsed().as_secs_f64(),
        energy_error: (totals.energy() - e0) / e0,
        momentum_error: if scale > 0.0 { momentum / scale } else { momentum },
    })
}

/// A state as a frame in id order, carrying `metadata`.
fn frame<T: Real, const D: usize, K, S>(
    state: &State<T, D>,
    sim: &Simulation<T, D, K, S>,
    metadata: &Metadata,
    kernel: KernelKind,
) -> Frame
where
    K: gdisph_kernel::kernels::Kernel<T, D>,
    S: gdisph_kernel::schemes::Scheme<T, D>,
{
    let mut order: Vec<usize> = (0..state.ids.len()).collect();
    order.sort_by_key(|&i| state.ids[i]);
    let pad = |v: gdisph_kernel::Vector<T, D>| -> [f64; 3] {
        let mut out = [0.0; 3];
        for k in 0..D {
            out[k] = v[k].as_f64();
        }
        out
    };
    let (p, d) = (&state.particles, &state.derived);
    let domain = sim.domain();
    // Unused directions: a unit box from 0.
    let box_size = core::array::from_fn(|k| if k < D { domain.size[k].as_f64() } else { 1.0 });
    let mut snap = Snapshot::new(D, state.time, box_size);
    snap.kernel_gamma = Some(kernel.support_factor::<f64>());
    snap.metadata = metadata.clone();
    for (k, key) in ["box_lo_x", "box_lo_y", "box_lo_z"].into_iter().enumerate() {
        let lo = if k < D { domain.lo[k].as_f64() } else { 0.0 };
        snap.metadata.insert(key.to_string(), MetaValue::F64(lo));
    }
    snap.positions = order.iter().map(|&i| pad(p[i].position)).collect();
    snap.velocities = order.iter().map(|&i| pad(p[i].velocity)).collect();
    snap.masses = order.iter().map(|&i| p[i].mass.as_f64()).collect();
    snap.densities = order.iter().map(|&i| d[i].mass_density.as_f64()).collect();
    snap.scheme_densities = Some(order.iter().map(|&i| d[i].rho.as_f64()).collect());
    snap.internal_energies = order.iter().map(|&i| p[i].u.as_f64()).collect();
    snap.pressures = Some(order.iter().map(|&i| d[i].pressure.as_f64()).collect());
    snap.smoothing_lengths = order.iter().map(|&i| p[i].h.as_f64()).collect();
    snap.ids = order.iter().map(|&i| state.ids[i]).collect();
    Frame { snapshot: snap, totals: FrameTotals::from(&totals(p)) }
}
