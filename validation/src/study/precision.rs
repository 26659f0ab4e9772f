//! f32 against f64: the difference of two runs of one problem, and the relative error of every
//! kernel and Riemann solver evaluated in single precision against double.
//!
//! Inputs are rounded to f32 once and the f64 reference is evaluated on the rounded values, so
//! the figures measure the arithmetic in f32, not the rounding of the data.

use super::StudyError;
use crate::checker::Quantity;
use crate::fuzz::Histogram;
use crate::shard::Shard;
use gdisph_kernel::kernels::{AnyKernel, Kernel, KernelKind};
use gdisph_kernel::riemann::{AnySolver, RiemannError, RiemannSolver, Side, SolverKind, State};
use gdisph_kernel::{IdealGas, Vector};
use gdisph_snapshot::Snapshot;

/// The L1 difference of one quantity between two runs: (1/N) Σ |a_i − b_i| / max_i |b_i|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Difference {
    /// The quantity (v: the norm of the velocity difference).
    pub quantity: Quantity,
    /// The normalised L1 difference.
    pub l1: f64,
    /// max_i |a_i − b_i| / max_i |b_i|.
    pub max: f64,
}

/// The particle-by-particle difference of snapshot `a` (f32 run) from `b` (f64 run) of the same
/// problem at the same time, matched on ids, in ρ, v, p and u.
pub fn run_difference(a: &Snapshot, b: &Snapshot) -> Result<Vec<Difference>, StudyError> {
    if a.ids != b.ids {
        return Err(StudyError::Mismatch(format!(
            "the two runs have different particles ({} and {}, or other ids)",
            a.len(),
            b.len()
        )));
    }
    if (a.time - b.time).abs() > 1e-9 * b.time.abs().max(1e-300) {
        return Err(StudyError::Mismatch(format!("the two runs end at t = {} and t = {}", a.time, b.time)));
    }
    let norm = |v: &[f64; 3]| v.iter().map(|c| c * c).sum::<f64>().sqrt();
    let (pa, pb) = match (&a.pressures, &b.pressures) {
        (Some(x), Some(y)) => (x, y),
        _ => return Err(StudyError::Mismatch("both runs need pressures".into())),
    };
    let mut out = Vec::new();
    for q in Quantity::ALL {
        let pairs: Vec<(f64, f64)> = match q {
            Quantity::Rho => a.densities.iter().zip(&b.densities).map(|(x, y)| ((x - y).abs(), y.abs())).collect(),
            Quantity::V => a
                .velocities
                .iter()
                .zip(&b.velocities)
                .map(|(x, y)| (norm(&[x[0] - y[0], x[1] - y[1], x[2] - y[2]]), norm(y)))
                .collect(),
            Quantity::P => pa.iter().zip(pb).map(|(x, y)| ((x - y).abs(), y.abs())).collect(),
            Quantity::U => {
                a.internal_energies.iter().zip(&b.internal_energies).map(|(x, y)| ((x - y).abs(), y.abs())).collect()
            }
        };
        let scale = pairs.iter().fold(0.0_f64, |m, p| m.max(p.1));
        let (sum, max) = pairs.iter().fold((0.0, 0.0_f64), |(s, m), p| (s + p.0, m.max(p.0)));
        let n = pairs.len().max(1) as f64;
        let (l1, max) = if scale > 0.0 { (sum / n / scale, max / scale) } else { (sum / n, max) };
        out.push(Difference { quantity: q, l1, max });
    }
    Ok(out)
}

/// The distribution of a relative error over samples: the fuzzer's log-binned [`Histogram`]
/// (exact count and maximum, quantiles to 10^(1/20) ≈ 12 %), so that the statistics of the
/// shards of a study merge into exactly those of the whole ([`ErrorStats::merge`]).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ErrorStats {
    /// The errors' histogram.
    pub histogram: Histogram,
}

impl ErrorStats {
    /// The statistics of `errors` (NaN-free by construction of the callers).
    pub fn of(errors: impl IntoIterator<Item = f64>) -> Self {
        let mut histogram = Histogram::default();
        for e in errors {
            histogram.add(e);
        }
        Self { histogram }
    }

    /// Adds `other`'s samples.
    pub fn merge(&mut self, other: &ErrorStats) {
        self.histogram.merge(&other.histogram);
    }

    /// The largest error (exact).
    pub fn max(&self) -> f64 {
        self.histogram.max()
    }

    /// The median (the "typical" error), as the upper edge of its bin.
    pub fn median(&self) -> f64 {
        self.histogram.quantile(0.5)
    }

    /// The 99th percentile, as the upper edge of its bin.
    pub fn p99(&self) -> f64 {
        self.histogram.quantile(0.99)
    }

    /// Samples counted.
    pub fn samples(&self) -> u64 {
        self.histogram.count()
    }
}

/// Values whose f64 magnitude is below this fraction of the function's largest on [0, H] are
/// left out of the kernels' relative errors: W and ∂W/∂h vanish at the support's edge and ∇W
/// at the centre, where a relative error compares round-off with zero.
pub const KERNEL_MAGNITUDE_FLOOR: f64 = 1e-6;

/// One kernel in one dimension: the relative error of f32 against f64 over q = r/H ∈ [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct KernelPrecision {
    /// The kernel.
    pub kernel: KernelKind,
    /// The dimension.
    pub dim: usize,
    /// W.
    pub w: ErrorStats,
    /// The gradient vector ∇W (error of the vector, relative to its norm).
    pub gradient: ErrorStats,
    /// ∂W/∂h.
    pub dw_dh: ErrorStats,
}

/// Every kernel in D = 1, 2, 3, sampled at `samples` + 1 evenly spaced q ∈ [0, 1] with h = 1
/// (W is homogeneous in h, so h = 1 loses nothing), r along the diagonal (1, …, 1)/√D so that
/// every component of ∇W is exercised; the points of `shard` only ([`Shard::range`] of the
/// `samples` + 1 points), so that the shards' rows merge ([`merge_kernels`]) into the rows of
/// every point.
pub fn kernel_precision(samples: usize, shard: Shard) -> Vec<KernelPrecision> {
    let mut out = Vec::new();
    for kernel in KernelKind::ALL {
        out.push(kernel_dim::<1>(kernel, samples, shard));
        out.push(kernel_dim::<2>(kernel, samples, shard));
        out.push(kernel_dim::<3>(kernel, samples, shard));
    }
    out
}

/// `into` with the samples of `from` added, row by row: the rows of two shards of one
/// [`kernel_precision`] (same kernels and dimensions in the same order).
pub fn merge_kernels(into: &mut [KernelPrecision], from: &[KernelPrecision]) {
    for (a, b) in into.iter_mut().zip(from) {
        a.w.merge(&b.w);
        a.gradient.merge(&b.gradient);
        a.dw_dh.merge(&b.dw_dh);
    }
}

fn kernel_dim<const D: usize>(kind: KernelKind, samples: usize, shard: Shard) -> KernelPrecision {
    let k = AnyKernel::from(kind);
    let support = Kernel::<f64, D>::support_radius(&k, 1.0);
    let unit = 1.0 / (D as f64).sqrt();
    // |f32 − f64| and |f64| of W, ∇W and ∂W/∂h at point s.
    let point = |s: usize| -> [(f64, f64); 3] {
        let r32 = (support * s as f64 / samples.max(1) as f64) as f32;
        let x32 = Vector::<f32, D>::new([(r32 as f64 * unit) as f32; D]);
        let x64 = x32.cast::<f64>();
        // One r for both: the norm's own rounding would move points across the support's
        // edge, where the truncated Gaussian's gradient jumps.
        let r32 = x32.norm();
        let r64 = r32 as f64;
        let w = (Kernel::<f32, D>::w(&k, r32, 1.0) as f64, Kernel::<f64, D>::w(&k, r64, 1.0));
        let g32 = Kernel::<f32, D>::gradient(&k, x32, r32, 1.0).cast::<f64>();
        let g64 = Kernel::<f64, D>::gradient(&k, x64, r64, 1.0);
        let g = ((g32 - g64).norm(), g64.norm());
        let h = (Kernel::<f32, D>::dw_dh(&k, r32, 1.0) as f64, Kernel::<f64, D>::dw_dh(&k, r64, 1.0));
        [((w.0 - w.1).abs(), w.1.abs()), g, ((h.0 - h.1).abs(), h.1.abs())]
    };
    let points = samples.max(1) as u64 + 1;
    // The floor is relative to each function's largest value over every point, whichever
    // shard holds it, so every shard evaluates the f64 magnitudes everywhere (cheap beside
    // the comparisons, which it makes on its own points only).
    let mut scale = [0.0_f64; 3];
    for s in 0..points as usize {
        let x32 =
            Vector::<f32, D>::new([((support * s as f64 / samples.max(1) as f64) as f32 as f64 * unit) as f32; D]);
        let r64 = x32.norm() as f64;
        let x64 = x32.cast::<f64>();
        let m = [
            Kernel::<f64, D>::w(&k, r64, 1.0).abs(),
            Kernel::<f64, D>::gradient(&k, x64, r64, 1.0).norm(),
            Kernel::<f64, D>::dw_dh(&k, r64, 1.0).abs(),
        ];
        for (a, b) in scale.iter_mut().zip(m) {
            *a = a.max(b);
        }
    }
    let values: Vec<[(f64, f64); 3]> = shard.range(points).map(|s| point(s as usize)).collect();
    let stats = |f: usize| {
        ErrorStats::of(
            values
                .iter()
                .filter(|v| v[f].1 > KERNEL_MAGNITUDE_FLOOR * scale[f] && v[f].0.is_finite())
                .map(|v| v[f].0 / v[f].1),
        )
    };
    KernelPrecision { kernel: kind, dim: D, w: stats(0), gradient: stats(1), dw_dh: stats(2) }
}

/// One Riemann solver: the relative error of its f32 star state against its own f64 one.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverPrecision {
    /// The solver.
    pub solver: SolverKind,
    /// |p*_32 − p*_64| / p*_64 (cases with p*_64 a normal f32 number).
    pub p_star: ErrorStats,
    /// |u*_32 − u*_64| / (|u*_64| + c_L + c_R): relative to the problem's velocity scale, since
    /// u* may vanish.
    pub u_star: ErrorStats,
    /// Cases where one precision answered and the other did not, or answered non-finite,
    /// except those below.
    pub disagreements: u64,
    /// Cases that f32 answered with `RiemannError::NotRepresentable` (a valid problem outside
    /// the domain f32's arithmetic can solve even in the problem's own units) and f64 solved:
    /// the documented limit of the precision, not a disagreement.
    pub not_representable: u64,
    /// Cases that do not survive the rounding to f32 (a value or sound speed out of its range).
    pub unrepresentable: u64,
}

/// Every solver on cases 0..`cases` of the fuzzer's seeded mix of distributions
/// ([`crate::fuzz::cases::case`]: moderate to extreme states, strong shocks and
/// rarefactions, near-vacuum, vacuum, cold, equal and nearly equal states, contacts, γ from
/// 1.001 to 5), drawn in f64 and rounded to f32 (γ included); the f64 solve takes the rounded
/// values. Both precisions solving without error is required of a case to count; an error in
/// both (a documented overflow) is no disagreement. Only the cases of `shard` are solved
/// ([`Shard::range`]); [`merge_riemann`] adds the shards' rows up.
pub fn riemann_precision(cases: u64, seed: u64, shard: Shard) -> Vec<SolverPrecision> {
    struct Problem {
        gas: (IdealGas<f32>, IdealGas<f64>),
        left: (State<f32>, State<f64>),
        right: (State<f32>, State<f64>),
    }
    let round = |c: &crate::fuzz::cases::Case| -> Option<Problem> {
        let g32 = IdealGas::new(c.gamma as f32).ok()?;
        let g64 = IdealGas::new(c.gamma as f32 as f64).ok()?;
        let pair = |side, s: [f64; 3]| -> Option<(State<f32>, State<f64>)> {
            let r = s.map(|x| x as f32);
            if r.iter().zip(&s).any(|(a, b)| !a.is_finite() || (*b != 0.0 && *a == 0.0)) {
                return None;
            }
            let a = State::new(&g32, side, r[0], r[1], r[2]).ok()?;
            let b = State::new(&g64, side, r[0] as f64, r[1] as f64, r[2] as f64).ok()?;
            a.c().is_finite().then_some((a, b))
        };
        Some(Problem { gas: (g32, g64), left: pair(Side::Left, c.left)?, right: pair(Side::Right, c.right)? })
    };
    let problems: Vec<Option<Problem>> =
        shard.range(cases).map(|k| round(&crate::fuzz::cases::case(seed, k))).collect();
    let unrepresentable = problems.iter().filter(|p| p.is_none()).count() as u64;
    SolverKind::ALL
        .iter()
        .map(|&kind| {
            let s32: AnySolver<f32> = kind.solver();
            let s64: AnySolver<f64> = kind.solver();
            let (mut p_err, mut u_err, mut disagreements, mut not_representable) = (Vec::new(), Vec::new(), 0, 0);
            for p in problems.iter().flatten() {
                let a = s32.solve(&p.gas.0, &p.left.0, &p.right.0);
                let b = s64.solve(&p.gas.1, &p.left.1, &p.right.1);
                match (a, b) {
                    (Ok(a), Ok(b)) if a.p.is_finite() && a.u.is_finite() && b.p.is_finite() && b.u.is_finite() => {
                        if b.p >= f32::MIN_POSITIVE as f64 && b.p <= f32::MAX as f64 {
                            p_err.push((a.p as f64 - b.p).abs() / b.p);
                        }
                        let scale = b.u.abs() + p.left.1.c() + p.right.1.c();
                        if scale > 0.0 {
                            u_err.push((a.u as f64 - b.u).abs() / scale);
                        }
                    }
                    (Err(_), Err(_)) => {}
                    (Err(RiemannError::NotRepresentable(_)), Ok(_)) => not_representable += 1,
                    _ => disagreements += 1,
                }
            }
            SolverPrecision {
                solver: kind,
                p_star: ErrorStats::of(p_err),
                u_star: ErrorStats::of(u_err),
                disagreements,
                not_representable,
                unrepresentable,
            }
        })
        .collect()
}

/// `into` with the cases of `from` added, row by row: the rows of two shards of one
/// [`riemann_precision`] (every solver, in the same order).
pub fn merge_riemann(into: &mut [SolverPrecision], from: &[SolverPrecision]) {
    for (a, b) in into.iter_mut().zip(from) {
        a.p_star.merge(&b.p_star);
        a.u_star.merge(&b.u_star);
        a.disagreements += b.disagreements;
        a.not_representable += b.not_representable;
        a.unrepresentable += b.unrepresentable;
    }
}
