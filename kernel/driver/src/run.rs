//! One run of a test problem with a scheme, end to end: initial conditions, the driver, output
//! frames at evenly spaced times, and a summary. Generic code underneath; this module turns the
//! run-time choices (precision, dimension, scheme, kernel) into one monomorphised run.

use crate::driver::{Counters, DriverError, RunConfig, Simulation, Totals};
use crate::problems::{LatticeKind, Problem, ProblemError};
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
    /// `kernel`, `solver`, `precision`, `dimension`, `n`, `eta`, `lattice`, the scheme options,
    /// `code` and `git_revision`.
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
        m.insert("second_order".into(), MetaValue::I64(self.options.second_order as i64));
        if let Some(beta) = self.options.beta {
            m.insert("beta".into(), MetaValue::F64(beta));
        }
        m
    }
}

impl Frame {
    /// The frame as a snapshot carrying `metadata` (and the box's lower corner as
    /// `box_lo_x/y/z`: our boxes need not start at the origin, SWIFT's do).
    pub fn to_snapshot(&self, metadata: &Metadata, kernel: KernelKind) -> Snapshot {
        let mut snap = Snapshot::new(self.dim, self.time, self.box_size);
        snap.kernel_gamma = Some(kernel.support_factor::<f64>());
        snap.metadata = metadata.clone();
        for (k, lo) in ["box_lo_x", "box_lo_y", "box_lo_z"].iter().zip(self.box_lo) {
            snap.metadata.insert(k.to_string(), MetaValue::F64(lo));
        }
        snap.positions = self.positions.clone();
        snap.velocities = self.velocities.clone();
        snap.masses = self.masses.clone();
        snap.densities = self.densities.clone();
        snap.internal_energies = self.internal_energies.clone();
        snap.pressures = Some(self.pressures.clone());
        snap.smoothing_lengths = self.smoothing_lengths.clone();
        snap.ids = self.ids.clone();
        snap
    }
}

/// One output: the particle data at a time, widened to f64, in id order.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The time.
    pub time: f64,
    /// The dimension.
    pub dim: usize,
    /// The box's lower corner and size (unused directions 0 and 1).
    pub box_lo: [f64; 3],
    /// The box's edge lengths.
    pub box_size: [f64; 3],
    /// Positions (zero beyond `dim`).
    pub positions: Vec<[f64; 3]>,
    /// Velocities (zero beyond `dim`).
    pub velocities: Vec<[f64; 3]>,
    /// Masses.
    pub masses: Vec<f64>,
    /// Densities (the scheme's ρ: m q/U for density-independent schemes).
    pub densities: Vec<f64>,
    /// Specific internal energies.
    pub internal_energies: Vec<f64>,
    /// Pressures.
    pub pressures: Vec<f64>,
    /// Smoothing lengths h (support γ_K h).
    pub smoothing_lengths: Vec<f64>,
    /// Particle ids.
    pub ids: Vec<u64>,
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

/// Runs `spec`, handing each frame (t = 0 first, then the outputs) to `sink` and progress
/// reports to `progress`.
pub fn run(
    spec: &RunSpec,
    mut sink: impl FnMut(&Frame) -> Result<(), String> + Send,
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
                run_generic::<$t, $d>(spec, &mut sink, &mut progress)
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
    sink: &mut dyn FnMut(&Frame) -> Result<(), String>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Summary, RunError> {
    let start = Instant::now();
    let ic = spec.problem.initial_conditions::<T, D>(spec.n, spec.lattice, spec.config.smoothing.eta)?;
    let gas = IdealGas::new(T::lit(ic.gamma)).map_err(|e| RunError::Invalid(e.to_string()))?;
    let scheme: AnyScheme<T> = spec.scheme.build(gas, &spec.options);
    let kernel = AnyKernel::from(spec.kernel);
    let mut sim = Simulation::new(kernel, scheme, ic.domain, ic.particles, ic.ids, 0.0, spec.config)?;
    let start_totals = sim.totals();
    let e0 = start_totals.energy();
    sink(&frame(&sim)).map_err(RunError::Output)?;
    for k in 1..=spec.snapshots {
        let t_out = spec.t_end * k as f64 / spec.snapshots as f64;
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
        sim.refresh_density()?;
        sink(&frame(&sim)).map_err(RunError::Output)?;
    }
    let totals = sim.totals();
    let momentum: f64 =
        totals.momentum.iter().zip(&start_totals.momentum).map(|(p, q)| (p - q) * (p - q)).sum::<f64>().sqrt();
    let scale: f64 = sim.particles().iter().map(|p| p.mass.as_f64() * p.velocity.cast::<f64>().norm()).sum();
    Ok(Summary {
        particles: sim.particles().len(),
        counters: sim.counters(),
        wall_seconds: start.elapsed().as_secs_f64(),
        energy_error: (totals.energy() - e0) / e0,
        momentum_error: if scale > 0.0 { momentum / scale } else { momentum },
    })
}

/// The simulation's state as a frame in id order.
fn frame<T: Real, const D: usize, K, S>(sim: &Simulation<T, D, K, S>) -> Frame
where
    K: gdisph_kernel::kernels::Kernel<T, D>,
    S: gdisph_kernel::schemes::Scheme<T, D>,
{
    let mut order: Vec<usize> = (0..sim.ids().len()).collect();
    order.sort_by_key(|&i| sim.ids()[i]);
    let pad = |v: gdisph_kernel::Vector<T, D>| -> [f64; 3] {
        let mut out = [0.0; 3];
        for k in 0..D {
            out[k] = v[k].as_f64();
        }
        out
    };
    let p = sim.particles();
    let d = sim.derived();
    let domain = sim.domain();
    let mut box_lo = [0.0; 3];
    let mut box_size = [1.0; 3];
    for k in 0..D {
        box_lo[k] = domain.lo[k].as_f64();
        box_size[k] = domain.size[k].as_f64();
    }
    Frame {
        time: sim.time(),
        dim: D,
        box_lo,
        box_size,
        positions: order.iter().map(|&i| pad(p[i].position)).collect(),
        velocities: order.iter().map(|&i| pad(p[i].velocity)).collect(),
        masses: order.iter().map(|&i| p[i].mass.as_f64()).collect(),
        densities: order.iter().map(|&i| d[i].rho.as_f64()).collect(),
        internal_energies: order.iter().map(|&i| p[i].u.as_f64()).collect(),
        pressures: order.iter().map(|&i| d[i].pressure.as_f64()).collect(),
        smoothing_lengths: order.iter().map(|&i| p[i].h.as_f64()).collect(),
        ids: order.iter().map(|&i| sim.ids()[i]).collect(),
        totals: FrameTotals::from(&sim.totals()),
    }
}
