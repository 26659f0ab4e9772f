//! The driver's density and force passes alone, over every particle of the 3D Sedov lattice
//! (16³ and 32³, SWIFT's deposit), for SSPH and GDISPH with the run defaults, f64 and f32.
//!
//! `cargo bench -p gdisph-driver --bench passes`. Each iteration is one density pass (h solve,
//! sums, the scheme's finish) and one force pass, as the first event of a run; the throughput
//! is in particles, so criterion prints particle updates per second.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gdisph_driver::problems::{LatticeKind, Problem, Sedov};
use gdisph_driver::{RunConfig, Simulation};
use gdisph_kernel::kernels::{AnyKernel, KernelKind};
use gdisph_kernel::schemes::{SchemeKind, SchemeOptions};
use gdisph_kernel::{IdealGas, Real};
use std::hint::black_box;

fn bench_one<T: Real>(c: &mut Criterion, precision: &str) {
    let mut group = c.benchmark_group(format!("passes_{precision}"));
    group.sample_size(10);
    for n in [16, 32] {
        for scheme in [SchemeKind::Ssph, SchemeKind::Gdisph] {
            let problem = Problem::Sedov(Sedov::default());
            let config = RunConfig::default();
            let ic = problem.initial_conditions::<T, 3>(n, LatticeKind::EqualMass, config.smoothing.eta).unwrap();
            let gas = IdealGas::new(T::lit(ic.gamma)).unwrap();
            let kernel = AnyKernel::from(KernelKind::CubicSpline);
            let built = scheme.build(gas, &SchemeOptions::DEFAULT);
            let mut sim = Simulation::new(kernel, built, ic.domain, ic.particles, ic.ids, 0.0, 0.05, config).unwrap();
            group.throughput(Throughput::Elements(sim.len() as u64));
            group.bench_with_input(BenchmarkId::new(scheme.name(), n), &n, |b, _| {
                b.iter(|| black_box(sim.evaluate_everybody().unwrap()))
            });
        }
    }
    group.finish();
}

fn passes(c: &mut Criterion) {
    bench_one::<f64>(c, "f64");
    bench_one::<f32>(c, "f32");
}

criterion_group!(benches, passes);
criterion_main!(benches);
