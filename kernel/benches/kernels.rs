//! W + ∇W evaluations per second for every kernel in 3D, f32 and f64.
//!
//! `cargo bench -p gdisph-kernel --bench kernels`. Each iteration evaluates W and the gradient
//! vector for 4096 fixed pair separations spread over the support (q ∈ [0, 1.1), 10 % outside
//! the support, as in a neighbour loop with a cell-list margin).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gdisph_kernel::kernels::{AnyKernel, Kernel, KernelKind, KernelVisitor};
use gdisph_kernel::{Real, Vector};
use std::hint::black_box;

const PAIRS: usize = 4096;

fn separations<T: Real>(support: f64) -> Vec<Vector<T, 3>> {
    // A fixed low-discrepancy set (additive recurrence) so every run times the same work.
    let mut out = Vec::with_capacity(PAIRS);
    let g = [0.819_172_513_396_164_4, 0.671_043_606_703_789_2, 0.549_700_477_901_970_4];
    for k in 0..PAIRS {
        let u = g.map(|a| ((k as f64 + 0.5) * a).fract());
        let dir = Vector::<f64, 3>::new([2.0 * u[0] - 1.0, 2.0 * u[1] - 1.0, 2.0 * u[2] - 1.0]);
        let r = 1.1 * support * ((k as f64 + 0.5) / PAIRS as f64);
        let v = dir * (r / dir.norm().max(1e-12));
        out.push(v.cast());
    }
    out
}

struct Bench<'a> {
    c: &'a mut Criterion,
    /// Empty for concrete kernels; the kind's name for `AnyKernel`.
    label: &'static str,
}

impl<T: Real> KernelVisitor<T, 3> for Bench<'_> {
    type Output = ();
    fn visit<K: Kernel<T, 3>>(self, k: K) {
        let h = T::one();
        let pairs = separations::<T>(k.support_radius(h).as_f64());
        let mut group = self.c.benchmark_group(format!("kernel_w_grad_3d_{}", T::NAME));
        group.throughput(Throughput::Elements(PAIRS as u64));
        let id = if self.label.is_empty() { K::NAME.to_string() } else { format!("any/{}", self.label) };
        group.bench_with_input(BenchmarkId::from_parameter(id), &pairs, |b, pairs| {
            b.iter(|| {
                let mut w_sum = T::zero();
                let mut g_sum = Vector::<T, 3>::zero();
                for &r_ij in pairs {
                    let r = r_ij.norm();
                    let (w, dw_dr) = k.w_dw_dr(black_box(r), h);
                    w_sum += w;
                    if r > T::zero() {
                        g_sum += r_ij * (dw_dr / r);
                    }
                }
                black_box((w_sum, g_sum))
            })
        });
        group.finish();
    }
}

fn kernels(c: &mut Criterion) {
    for kind in KernelKind::ALL {
        kind.visit::<f32, 3, _>(Bench { c, label: "" });
        kind.visit::<f64, 3, _>(Bench { c, label: "" });
    }
    // The run-time-selected kernel the reference driver uses, for the price of its dispatch.
    for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        KernelVisitor::<f64, 3>::visit(Bench { c, label: kind.name() }, AnyKernel::from(kind));
        KernelVisitor::<f32, 3>::visit(Bench { c, label: kind.name() }, AnyKernel::from(kind));
    }
}

criterion_group!(benches, kernels);
criterion_main!(benches);
