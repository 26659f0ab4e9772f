//! The grad-h terms are consistent with how h is set: the energy equation of every
//! volume-element scheme is m_i du_i/dt = −P_i dV_i/dt with V_i = x_i/y_i, which holds only if
//! the dy_i/dt the pair terms assume is the derivative of y_i with h_i re-solved as the
//! particles move (docs/equations.md §4.9). Checked against a centred finite difference of y_i
//! along a smooth velocity field, with h solved from the mass density at each displaced
//! configuration, for SSPH (y = ρ) and DISPH (y = q, Hopkins 2013's correction); the default
//! form, which takes f_i from q while h follows ρ, fails the same check (see `GradH`).

use gdisph_driver::{Domain, SmoothingLength, Solved};
use gdisph_kernel::kernels::CubicSpline;
use gdisph_kernel::schemes::{
    DensitySum, Derived, Disph, GradH, Pair, Particle, Scheme, Side, Ssph, Viscosity, finish_density_with,
};
use gdisph_kernel::{IdealGas, Vector};

const N: usize = 12;

/// A jittered N×N lattice in the periodic unit square, with u and v smooth but non-uniform
/// (u varies by a factor 3, so q and ρ set different smoothing lengths).
fn particles() -> Vec<Particle<f64, 2>> {
    let dx = 1.0 / N as f64;
    let mut out = Vec::new();
    for a in 0..N {
        for b in 0..N {
            let jitter = |k: usize| 0.15 * dx * ((k as f64 * 12.9898).sin() * 43758.5453).fract();
            let x =
                Vector::new([(a as f64 + 0.5) * dx + jitter(a * N + b), (b as f64 + 0.5) * dx + jitter(b * N + a + 7)]);
            let tau = std::f64::consts::TAU;
            out.push(Particle {
                position: x,
                velocity: Vector::new([(tau * x[1]).sin(), 0.5 * (tau * x[0]).cos()]),
                mass: dx * dx * (1.0 + 0.3 * (tau * x[0]).sin()),
                u: 2.0 + (tau * (x[0] + x[1])).sin(),
                h: 1.2 * dx,
            });
        }
    }
    out
}

fn domain() -> Domain<f64, 2> {
    Domain::periodic(Vector::splat(0.0), Vector::splat(1.0))
}

/// h and the density-pass quantities of every particle at these positions (brute force).
fn density<S: Scheme<f64, 2>>(scheme: &S, grad_h: GradH, ps: &mut [Particle<f64, 2>]) -> Vec<Derived<f64>> {
    let k = CubicSpline;
    let d = domain();
    let solve = SmoothingLength { tolerance: 1e-13, max_iterations: 200, ..SmoothingLength::default() };
    let snapshot: Vec<Particle<f64, 2>> = ps.to_vec();
    let mut out = Vec::new();
    for (i, p) in ps.iter_mut().enumerate() {
        let masses: Vec<f64> = snapshot.iter().map(|q| q.mass).collect();
        let radii: Vec<f64> = snapshot.iter().map(|q| d.minimum_image(p.position - q.position).norm()).collect();
        let h = match solve.solve::<f64, 2, _>(&k, p.mass, p.h, (&masses, &radii), 0.49) {
            Solved::Converged { h, .. } => h,
            other => panic!("h of particle {i}: {other:?}"),
        };
        p.h = h;
        let mut sum = DensitySum::default();
        let x = |q: &Particle<f64, 2>| scheme.weight().of(q);
        for (j, q) in snapshot.iter().enumerate() {
            if i == j {
                sum.add_self(&k, x(p), p);
            } else {
                sum.add_neighbour(&k, x(q), p, q, &Pair::new(d.minimum_image(p.position - q.position)));
            }
        }
        out.push(finish_density_with(scheme.gas(), scheme.weight(), grad_h, p, &sum).unwrap());
    }
    out
}

/// The largest relative mismatch over the particles between m_i du_i/dt from the scheme's
/// pair terms (no viscosity) and −P_i dV_i/dt from the finite difference of y_i, with the
/// grad-h form `grad_h` for y = q.
fn mismatch<S: Scheme<f64, 2>>(scheme: &S, grad_h: GradH) -> f64 {
    let base = particles();
    // Small: the centred difference's O(ε²) error has a large constant where a neighbour sits
    // near the support's edge (the cubic spline's third derivative jumps at q = 1): 2.9e-6 at
    // ε = 1e-5 with the default η of 1.05, 1e-7 at 2e-6, above the round-off of 1e-13/ε.
    let eps = 2e-6;
    let y_at = |sign: f64| {
        let mut ps: Vec<Particle<f64, 2>> = base
            .iter()
            .map(|p| Particle { position: domain().wrap(p.position + p.velocity * (sign * eps)), ..*p })
            .collect();
        density(scheme, grad_h, &mut ps).iter().map(|d| d.y).collect::<Vec<f64>>()
    };
    let (plus, minus) = (y_at(1.0), y_at(-1.0));
    let mut ps = base.clone();
    let derived = density(scheme, grad_h, &mut ps);
    let k = CubicSpline;
    let mut worst: f64 = 0.0;
    for i in 0..ps.len() {
        let si = Side { particle: &ps[i], derived: &derived[i], gradients: None };
        let mut du = 0.0;
        for j in 0..ps.len() {
            if i != j {
                let sj = Side { particle: &ps[j], derived: &derived[j], gradients: None };
                let pair = Pair::new(domain().minimum_image(ps[i].position - ps[j].position));
                du += scheme.force(&k, &si, &sj, &pair).unwrap().du_dt;
            }
        }
        let d = &derived[i];
        let dy_dt = (plus[i] - minus[i]) / (2.0 * eps);
        // m du/dt = −P dV/dt = P x/y² dy/dt.
        let expected = d.pressure * d.x / (d.y * d.y) * dy_dt;
        worst = worst.max((ps[i].mass * du - expected).abs() / expected.abs().max(1e-3 * d.pressure * d.x / d.y));
    }
    worst
}

#[test]
fn the_energy_equation_is_the_work_of_the_solved_volume() {
    let gas = IdealGas::new(5.0 / 3.0).unwrap();
    let none = Viscosity { alpha: 0.0, beta: 0.0, balsara: false };
    // Finite-difference error O(ε²) (1e-7 at the ε of `mismatch`), and the h solve to 1e-13:
    // 1e-6 is above both and far below the inconsistent form's O(0.1) error.
    let ssph = mismatch(&Ssph { gas, viscosity: none }, GradH::Hopkins);
    assert!(ssph < 1e-6, "SSPH: {ssph:e}");
    let disph = mismatch(&Disph { gas, viscosity: none }, GradH::Hopkins);
    assert!(disph < 1e-6, "DISPH with Hopkins's correction: {disph:e}");
    // The default form trades this exactness for sign-definite pair terms (see GradH): the
    // check must see the difference, or it could not tell the two forms apart.
    let smoothed = mismatch(&Disph { gas, viscosity: none }, GradH::Smoothed);
    assert!(smoothed > 1e-2, "the smoothed form agrees to {smoothed:e}");
}
