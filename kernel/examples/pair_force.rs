//! One GDISPH pair, computed from both sides: the momentum it exchanges cancels to round-off
//! and the energy it moves between kinetic and internal sums to zero — the two laws
//! docs/equations.md §4 says every scheme keeps pair by pair (Yuasa & Mori 2023 eqs. 15–16),
//! shown in f64 and f32 on a small 3D cloud with a hot and a cold side.
//!
//! ```sh
//! cargo run --release -p gdisph-kernel --example pair_force
//! ```
//!
//! The density pass is brute force over the cloud here; `gdisph-driver` does the same with a
//! neighbour grid and solved smoothing lengths.

use gdisph_kernel::kernels::{CubicSpline, Kernel};
use gdisph_kernel::riemann::Pvrs;
use gdisph_kernel::schemes::{DensitySum, Derived, Gdisph, Pair, Particle, Scheme, Side};
use gdisph_kernel::{IdealGas, Real, Vector};

/// A 4×4×4 lattice of spacing 0.1, gently jittered and moving, hot for x > 0.15.
fn cloud<T: Real>() -> Vec<Particle<T, 3>> {
    let mut out = Vec::new();
    for k in 0..64 {
        let (a, b, c) = (k % 4, (k / 4) % 4, k / 16);
        let jitter = |s: usize| 0.01 * (((k * 7 + s * 13) % 11) as f64 / 11.0 - 0.5);
        let x = [0.1 * a as f64 + jitter(0), 0.1 * b as f64 + jitter(1), 0.1 * c as f64 + jitter(2)];
        out.push(Particle {
            position: Vector::new(x.map(T::lit)),
            velocity: Vector::new([T::lit(-x[0]), T::lit(0.3 * x[1]), T::zero()]),
            mass: T::lit(1e-3),
            u: T::lit(if x[0] > 0.15 { 10.0 } else { 1.0 }),
            h: T::lit(0.12),
        })
    }
    out
}

fn check<T: Real>(precision: &str) -> Result<(), Box<dyn std::error::Error>> {
    let kernel = CubicSpline;
    let scheme = Gdisph::new(IdealGas::new(T::lit(5.0 / 3.0))?, Pvrs);
    let weight = Scheme::<T, 3>::weight(&scheme);
    let particles = cloud::<T>();
    let derived: Vec<Derived<T>> = particles
        .iter()
        .map(|pi| {
            let mut sum = DensitySum::default();
            sum.add_self(&kernel, weight.of(pi), pi);
            for pj in &particles {
                let pair = Pair::new(pi.position - pj.position);
                if pair.r > T::zero() {
                    sum.add_neighbour(&kernel, weight.of(pj), pi, pj, &pair);
                }
            }
            scheme.finish_density(pi, &sum)
        })
        .collect::<Result<_, _>>()?;
    let side = |k: usize| Side { particle: &particles[k], derived: &derived[k], gradients: None };
    // The pair across the hot/cold boundary at the cloud's centre.
    let (i, j) = (21, 22);
    let pair = Pair::new(particles[i].position - particles[j].position);
    assert!(pair.r < Kernel::<T, 3>::support_radius(&kernel, particles[i].h));
    let f_ij = scheme.force(&kernel, &side(i), &side(j), &pair)?;
    let f_ji = scheme.force(&kernel, &side(j), &side(i), &pair.reversed())?;
    let (m_i, m_j) = (particles[i].mass, particles[j].mass);
    let momentum = f_ij.dv_dt * m_i + f_ji.dv_dt * m_j;
    let scale = (f_ij.dv_dt * m_i).norm();
    let energy = m_i * (particles[i].velocity.dot(f_ij.dv_dt) + f_ij.du_dt)
        + m_j * (particles[j].velocity.dot(f_ji.dv_dt) + f_ji.du_dt);
    let energy_scale = (m_i * f_ij.du_dt).abs() + (m_j * f_ji.du_dt).abs();
    println!(
        "{precision}: u_i = {}, u_j = {}; q_i = {:.4}, P_i = {:.4}, P_j = {:.4}",
        particles[i].u.as_f64(),
        particles[j].u.as_f64(),
        derived[i].y.as_f64(),
        derived[i].pressure.as_f64(),
        derived[j].pressure.as_f64()
    );
    println!(
        "  m_i a_ij = {:+.4e} (x), m_i du_i/dt = {:+.4e}, m_j du_j/dt = {:+.4e}",
        (f_ij.dv_dt * m_i)[0].as_f64(),
        (m_i * f_ij.du_dt).as_f64(),
        (m_j * f_ji.du_dt).as_f64()
    );
    println!(
        "  |m_i a_ij + m_j a_ji| / |m_i a_ij| = {:.1e}   (m_i e_ij + m_j e_ji) / |m du| = {:.1e}   (ε = {:.1e})",
        momentum.norm().as_f64() / scale.as_f64(),
        energy.as_f64() / energy_scale.as_f64(),
        T::epsilon().as_f64()
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    check::<f64>("f64")?;
    check::<f32>("f32")
}
