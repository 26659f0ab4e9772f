//! Force-pass pair evaluations per second for SSPH, DISPH, GSPH and GDISPH in 3D, f32 and f64.
//!
//! `cargo bench -p gdisph-kernel --bench schemes`. A perturbed 10³ lattice in a periodic unit
//! box (velocities and internal energies varied by ±10 % so that every Riemann problem is a
//! real one), cubic spline with h = 1.2 × spacing (≈ 58 neighbours); the neighbour pairs and
//! the density pass are computed once outside the timing; each iteration evaluates every
//! pair's force once, as a force loop does. GDISPH is measured with ANRS, the exact solver and
//! HLLC, so that the cost of the Riemann solve per pair is visible.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gdisph_kernel::kernels::{CubicSpline, Kernel};
use gdisph_kernel::riemann::{Anrs, Exact, Hllc};
use gdisph_kernel::schemes::{DensitySum, Derived, Disph, Force, Gdisph, Gsph, Pair, Particle, Scheme, Side, Ssph};
use gdisph_kernel::{IdealGas, Real, Vector};
use std::hint::black_box;

const SIDE: usize = 10;

struct Set<T: Real> {
    particles: Vec<Particle<T, 3>>,
    pairs: Vec<(u32, u32, Pair<T, 3>)>,
}

fn minimum_image<T: Real>(mut d: Vector<T, 3>) -> Vector<T, 3> {
    for k in 0..3 {
        if d[k] > T::lit(0.5) {
            d[k] -= T::one();
        } else if d[k] < T::lit(-0.5) {
            d[k] += T::one();
        }
    }
    d
}

fn particle_set<T: Real>() -> Set<T> {
    let dx = 1.0 / SIDE as f64;
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut particles = Vec::new();
    for i in 0..SIDE * SIDE * SIDE {
        let (a, b, c) = (i % SIDE, (i / SIDE) % SIDE, i / (SIDE * SIDE));
        let x = [a, b, c].map(|k| (k as f64 + 0.5 + 0.1 * next()) * dx);
        particles.push(Particle {
            position: Vector::new(x.map(T::lit)),
            velocity: Vector::new([0.1 * next(), 0.1 * next(), 0.1 * next()].map(T::lit)),
            mass: T::lit(dx * dx * dx),
            u: T::lit(1.5 * (1.0 + 0.2 * next())),
            h: T::lit(1.2 * dx),
        });
    }
    let support = Kernel::<T, 3>::support_radius(&CubicSpline, T::lit(1.2 * dx));
    let mut pairs = Vec::new();
    for i in 0..particles.len() {
        for j in 0..particles.len() {
            let d = minimum_image(particles[i].position - particles[j].position);
            if i != j && d.norm() < support {
                pairs.push((i as u32, j as u32, Pair::new(d)));
            }
        }
    }
    Set { particles, pairs }
}

fn derived<T: Real, S: Scheme<T, 3>>(scheme: &S, set: &Set<T>) -> Vec<Derived<T>> {
    let w = scheme.weight();
    let mut sums = vec![DensitySum::default(); set.particles.len()];
    for (i, p) in set.particles.iter().enumerate() {
        sums[i].add_self(&CubicSpline, w.of(p), p);
    }
    for &(i, j, pair) in &set.pairs {
        let (pi, pj) = (&set.particles[i as usize], &set.particles[j as usize]);
        sums[i as usize].add_neighbour(&CubicSpline, w.of(pj), pi, pj, &pair);
    }
    set.particles.iter().zip(&sums).map(|(p, s)| scheme.finish_density(p, s).expect("density")).collect()
}

fn bench_scheme<T: Real, S: Scheme<T, 3>>(c: &mut Criterion, name: &str, scheme: S, set: &Set<T>) {
    let d = derived(&scheme, set);
    let mut group = c.benchmark_group(format!("force_pairs_3d_{}", T::NAME));
    group.throughput(Throughput::Elements(set.pairs.len() as u64));
    group.bench_function(BenchmarkId::from_parameter(name), |b| {
        b.iter(|| {
            let mut acc = Force::<T, 3>::default();
            for &(i, j, pair) in &set.pairs {
                let (i, j) = (i as usize, j as usize);
                let si = Side { particle: &set.particles[i], derived: &d[i], gradients: None };
                let sj = Side { particle: &set.particles[j], derived: &d[j], gradients: None };
                if let Ok(f) = scheme.force(&CubicSpline, &si, &sj, black_box(&pair)) {
                    acc.accumulate(&f);
                }
            }
            black_box(acc)
        })
    });
    group.finish();
}

fn schemes_for<T: Real>(c: &mut Criterion) {
    let set = particle_set::<T>();
    let gas = IdealGas::new(T::lit(5.0 / 3.0)).unwrap();
    bench_scheme(c, "ssph", Ssph::new(gas), &set);
    bench_scheme(c, "disph", Disph::new(gas), &set);
    bench_scheme(c, "gsph-anrs", Gsph::new(gas, Anrs), &set);
    bench_scheme(c, "gdisph-anrs", Gdisph::new(gas, Anrs), &set);
    bench_scheme(c, "gdisph-exact", Gdisph::new(gas, Exact::<T>::default()), &set);
    bench_scheme(c, "gdisph-hllc", Gdisph::new(gas, Hllc::default()), &set);
}

fn schemes(c: &mut Criterion) {
    schemes_for::<f32>(c);
    schemes_for::<f64>(c);
}

criterion_group!(benches, schemes);
criterion_main!(benches);
