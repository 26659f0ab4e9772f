//! Laws every scheme must obey, on random particle sets and lattices in 1D, 2D and 3D, in f32
//! and f64: pairwise momentum conservation, energy conservation of the semi-discrete equations,
//! the exact reductions between schemes, the static lattice, the contact discontinuity, the
//! Balsara switch and the orientation of the pair Riemann problem.

extern crate std;

use super::*;
use crate::kernels::{CubicSpline, Gaussian, Kernel, WendlandC2};
use crate::riemann::{RiemannError, RiemannSolver, StarState, State, Wave, WaveSpeeds};
use approx::assert_relative_eq;
use std::vec::Vec;

// ---------------------------------------------------------------------------------------------
// Test solvers.

/// A Riemann "solver" returning the arithmetic means p* = (p_L + p_R)/2, u* = (u_L + u_R)/2:
/// with it GSPH must reduce to the SSPH-like form with the mean pressure.
#[derive(Clone, Copy, Debug, Default)]
struct MeanPressure;

fn star<T: Real>(p: T, u: T, left: &State<T>, right: &State<T>) -> StarState<T> {
    StarState {
        p,
        u,
        rho_left: left.rho(),
        rho_right: right.rho(),
        left_wave: Wave::Shock,
        right_wave: Wave::Shock,
        left_speeds: WaveSpeeds::default(),
        right_speeds: WaveSpeeds::default(),
        iterations: 0,
    }
}

impl<T: Real> RiemannSolver<T> for MeanPressure {
    const NAME: &'static str = "mean";
    fn solve(&self, _: &IdealGas<T>, l: &State<T>, r: &State<T>) -> Result<StarState<T>, RiemannError> {
        let half = T::lit(0.5);
        Ok(star(half * (l.p() + r.p()), half * (l.u() + r.u()), l, r))
    }
}

/// The primitive-variable linearisation (Toro eq. 9.20, 9.21), written symmetrically so that
/// mirrored problems give p*_ij = p*_ji exactly.
#[derive(Clone, Copy, Debug, Default)]
struct Linearised;

impl<T: Real> RiemannSolver<T> for Linearised {
    const NAME: &'static str = "linearised";
    fn solve(&self, _: &IdealGas<T>, l: &State<T>, r: &State<T>) -> Result<StarState<T>, RiemannError> {
        let quarter = T::lit(0.25);
        let half = T::lit(0.5);
        let impedance = quarter * (l.rho() + r.rho()) * (l.c() + r.c());
        let p = (half * (l.p() + r.p()) - half * (r.u() - l.u()) * impedance).max(T::zero());
        let u = half * (l.u() + r.u()) - half * (r.p() - l.p()) / impedance;
        Ok(star(p, u, l, r))
    }
}

// ---------------------------------------------------------------------------------------------
// Particle sets and brute-force passes.

/// SplitMix64: a small, deterministic generator for the random particle sets.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// `n` particles at random positions in the unit box, with random velocities, masses,
/// internal energies and smoothing lengths giving a few tens of neighbours.
fn random_particles<T: Real, const D: usize>(n: usize, seed: u64) -> Vec<Particle<T, D>> {
    let mut rng = Rng(seed);
    let spacing = (1.0 / n as f64).powf(1.0 / D as f64);
    (0..n)
        .map(|_| Particle {
            position: Vector::from_fn(|_| T::lit(rng.next())),
            velocity: Vector::from_fn(|_| T::lit(rng.range(-1.0, 1.0))),
            mass: T::lit(rng.range(0.5, 1.5) / n as f64),
            u: T::lit(rng.range(0.5, 2.0)),
            h: T::lit(1.6 * spacing * rng.range(0.8, 1.25)),
        })
        .collect()
}

/// r_i − r_j, as the minimum image when `period` is given.
fn separation<T: Real, const D: usize>(a: &Particle<T, D>, b: &Particle<T, D>, period: Option<T>) -> Pair<T, D> {
    let mut d = a.position - b.position;
    if let Some(l) = period {
        for k in 0..D {
            d[k] = d[k] - l * (d[k] / l).round();
        }
    }
    Pair::new(d)
}

struct Passes<T, const D: usize> {
    derived: Vec<Derived<T>>,
    gradients: Vec<Gradients<T, D>>,
    forces: Vec<Force<T, D>>,
    /// Σ_j |contribution| per particle, for round-off scales: (|dv|, |du|, |v·dv|).
    scales: Vec<(T, T, T)>,
}

/// The density, gradient and force passes by brute force over all pairs.
fn run<T: Real, const D: usize, K: Kernel<T, D>, S: Scheme<T, D>>(
    scheme: &S,
    kernel: &K,
    particles: &[Particle<T, D>],
    period: Option<T>,
    adjust: impl Fn(&mut Derived<T>),
) -> Passes<T, D> {
    let weight = scheme.weight();
    let n = particles.len();
    let mut derived = Vec::with_capacity(n);
    for (i, pi) in particles.iter().enumerate() {
        let mut sum = DensitySum::default();
        sum.add_self(kernel, weight.of(pi), pi);
        for (j, pj) in particles.iter().enumerate() {
            if j != i {
                sum.add_neighbour(kernel, weight.of(pj), pi, pj, &separation(pi, pj, period));
            }
        }
        let mut d = scheme.finish_density(pi, &sum).expect("density pass");
        adjust(&mut d);
        derived.push(d);
    }
    let gradients: Vec<Gradients<T, D>> = if scheme.needs_gradients() {
        (0..n)
            .map(|i| {
                let mut g = GradientSum::default();
                for j in 0..n {
                    if j != i {
                        let pair = separation(&particles[i], &particles[j], period);
                        g.add_neighbour(kernel, (&particles[i], &derived[i]), (&particles[j], &derived[j]), &pair);
                    }
                }
                g.finish()
            })
            .collect()
    } else {
        Vec::new()
    };
    let side = |i: usize| Side { particle: &particles[i], derived: &derived[i], gradients: gradients.get(i) };
    let mut forces = Vec::with_capacity(n);
    let mut scales = Vec::with_capacity(n);
    for i in 0..n {
        let mut acc = Force::default();
        let mut scale = (T::zero(), T::zero(), T::zero());
        for j in 0..n {
            if j == i {
                continue;
            }
            let pair = separation(&particles[i], &particles[j], period);
            let reach = kernel.support_radius(particles[i].h).max(kernel.support_radius(particles[j].h));
            if pair.r >= reach {
                continue;
            }
            let f = scheme.force(kernel, &side(i), &side(j), &pair).expect("force pass");
            scale.0 += f.dv_dt.norm();
            scale.1 += f.du_dt.abs() + f.du_pair.abs();
            scale.2 += particles[i].velocity.dot(f.dv_dt).abs();
            acc.accumulate(&f);
        }
        forces.push(acc);
        scales.push(scale);
    }
    Passes { derived, gradients, forces, scales }
}

/// `force_pair` is bit for bit the force of each side computed on its own, for every pair of
/// the set within reach (and a particle with itself).
fn check_force_pair<T: Real, const D: usize, K: Kernel<T, D>, S: Scheme<T, D>>(
    scheme: &S,
    kernel: &K,
    particles: &[Particle<T, D>],
    out: &Passes<T, D>,
) {
    let side = |k: usize| Side { particle: &particles[k], derived: &out.derived[k], gradients: out.gradients.get(k) };
    let mut checked = 0;
    for i in 0..particles.len() {
        for j in i..particles.len() {
            let pair = separation(&particles[i], &particles[j], None);
            let reach = kernel.support_radius(particles[i].h).max(kernel.support_radius(particles[j].h));
            if pair.r >= reach {
                continue;
            }
            let both = scheme.force_pair(kernel, &side(i), &side(j), &pair).expect("force pair");
            let alone = (
                scheme.force(kernel, &side(i), &side(j), &pair).expect("force i"),
                scheme.force(kernel, &side(j), &side(i), &pair.reversed()).expect("force j"),
            );
            assert_eq!(both, alone, "{} pair ({i}, {j})", S::NAME);
            assert_eq!(both.0.du_pair, both.1.du_pair, "{} pair ({i}, {j}): the pair heating is one number", S::NAME);
            checked += 1;
        }
    }
    assert!(checked > particles.len(), "{} pairs checked", checked);
}

/// Round-off allowance: each pair term is computed to a few ulp, and a sum of them can lose at
/// most that relative to the sum of the terms' magnitudes. 64 ε of the L1 scale.
fn round_off<T: Real>() -> f64 {
    64.0 * T::epsilon().as_f64()
}

fn check_conservation<T: Real, const D: usize, K: Kernel<T, D>, S: Scheme<T, D>>(scheme: S, kernel: K, seed: u64) {
    let particles = random_particles::<T, D>(if D == 3 { 300 } else { 200 }, seed);
    let out = run(&scheme, &kernel, &particles, None, |_| {});
    check_force_pair(&scheme, &kernel, &particles, &out);
    let mut momentum = Vector::<f64, D>::zero();
    let mut momentum_scale = 0.0;
    let mut energy = 0.0;
    let mut energy_scale = 0.0;
    for ((p, f), s) in particles.iter().zip(&out.forces).zip(&out.scales) {
        let m = p.mass.as_f64();
        momentum += f.dv_dt.cast::<f64>() * m;
        momentum_scale += m * s.0.as_f64();
        // The pair heating reaches both particles of each pair (Force::du_pair).
        energy += m * (p.velocity.cast::<f64>().dot(f.dv_dt.cast()) + f.du_dt.as_f64() + f.du_pair.as_f64());
        energy_scale += m * (s.2.as_f64() + s.1.as_f64());
        assert!(f.dv_dt.is_finite() && f.du_dt.is_finite() && f.v_sig.is_finite());
    }
    let tol = round_off::<T>();
    assert!(momentum_scale > 0.0 && energy_scale > 0.0);
    assert!(
        momentum.norm() <= tol * momentum_scale,
        "{} {}D {}: |Σ m dv/dt| = {:e}, scale {:e}",
        S::NAME,
        D,
        T::NAME,
        momentum.norm(),
        momentum_scale
    );
    assert!(
        energy.abs() <= tol * energy_scale,
        "{} {}D {}: Σ m (v·dv/dt + du/dt) = {:e}, scale {:e}",
        S::NAME,
        D,
        T::NAME,
        energy,
        energy_scale
    );
}

fn gas<T: Real>() -> IdealGas<T> {
    IdealGas::new(T::lit(5.0 / 3.0)).unwrap()
}

/// Every scheme, with the options that change its equations, for one float and dimension.
fn conservation_for_every_scheme<T: Real, const D: usize>(seed: u64) {
    let g = gas::<T>();
    let k = CubicSpline;
    let balsara = Viscosity { balsara: true, ..Viscosity::default() };
    check_conservation::<T, D, _, _>(Ssph::new(g), k, seed);
    check_conservation::<T, D, _, _>(Ssph { gas: g, viscosity: balsara }, k, seed + 1);
    check_conservation::<T, D, _, _>(SsphAc::new(g), k, seed + 2);
    check_conservation::<T, D, _, _>(Gdf::new(g), k, seed + 3);
    check_conservation::<T, D, _, _>(Disph::new(g), k, seed + 4);
    check_conservation::<T, D, _, _>(Disph { gas: g, viscosity: balsara }, WendlandC2, seed + 5);
    for energy in [GsphEnergy::Case3, GsphEnergy::Case3_2] {
        for reconstruction in
            [Reconstruction::FirstOrder, Reconstruction::SECOND_ORDER, Reconstruction::SecondOrder { reach: 1.0 }]
        {
            let s = Gsph { gas: g, solver: Linearised, energy, reconstruction };
            check_conservation::<T, D, _, _>(s, Gaussian, seed + 6);
        }
    }
    for switch in [PressureSwitch::Off, PressureSwitch::Balsara, PressureSwitch::Modified(T::lit(0.3))] {
        for reconstruction in
            [Reconstruction::FirstOrder, Reconstruction::SECOND_ORDER, Reconstruction::SecondOrder { reach: 1.0 }]
        {
            for share in [T::zero(), T::lit(0.8), T::one()] {
                let s = Gdisph { gas: g, solver: Linearised, switch, reconstruction, share };
                check_conservation::<T, D, _, _>(s, k, seed + 7);
            }
        }
    }
    // The library's solvers, whose p*_ij = p*_ji holds to round-off (mirror symmetry).
    for kind in crate::riemann::SolverKind::ALL {
        let solver: crate::riemann::AnySolver<T> = kind.solver();
        check_conservation::<T, D, _, _>(Gdisph::new(g, solver), k, seed + 8);
        check_conservation::<T, D, _, _>(Gsph::new(g, solver), Gaussian, seed + 9);
    }
}

#[test]
fn momentum_and_energy_are_conserved_f64() {
    conservation_for_every_scheme::<f64, 1>(10);
    conservation_for_every_scheme::<f64, 2>(20);
    conservation_for_every_scheme::<f64, 3>(30);
}

#[test]
fn momentum_and_energy_are_conserved_f32() {
    conservation_for_every_scheme::<f32, 1>(40);
    conservation_for_every_scheme::<f32, 2>(50);
    conservation_for_every_scheme::<f32, 3>(60);
}

// ---------------------------------------------------------------------------------------------
// Exact reductions.

fn assert_same_forces<T: Real, const D: usize>(a: &Passes<T, D>, b: &Passes<T, D>, what: &str) {
    for (i, (fa, fb)) in a.forces.iter().zip(&b.forces).enumerate() {
        assert_eq!(fa.dv_dt, fb.dv_dt, "{what}: dv/dt of particle {i}");
        assert_eq!(fa.du_dt, fb.du_dt, "{what}: du/dt of particle {i}");
    }
}

fn reductions<T: Real, const D: usize>(seed: u64) {
    let g = gas::<T>();
    let k = CubicSpline;
    let particles = random_particles::<T, D>(150, seed);
    let gdisph = Gdisph::new(g, Linearised);

    // GDISPH with the Balsara switch at F = 0 is DISPH without viscosity (Yuasa & Mori 2023 eqs. 17–18).
    let zero_f = |d: &mut Derived<T>| d.balsara = T::zero();
    let switched = run(&gdisph.with_switch(PressureSwitch::Balsara), &k, &particles, None, zero_f);
    let disph = run(&Disph { gas: g, viscosity: Viscosity::off() }, &k, &particles, None, zero_f);
    assert_same_forces(&switched, &disph, "GDISPH-Balsara at F = 0 vs DISPH");

    // β = 0 is plain GDISPH, β = 1 is the Balsara form (Yuasa & Mori 2023 eq. 40).
    let plain = run(&gdisph, &k, &particles, None, |_| {});
    let beta0 = run(&gdisph.with_switch(PressureSwitch::Modified(T::zero())), &k, &particles, None, |_| {});
    assert_same_forces(&plain, &beta0, "β = 0 vs plain GDISPH");
    let balsara = run(&gdisph.with_switch(PressureSwitch::Balsara), &k, &particles, None, |_| {});
    let beta1 = run(&gdisph.with_switch(PressureSwitch::Modified(T::one())), &k, &particles, None, |_| {});
    assert_same_forces(&balsara, &beta1, "β = 1 vs Balsara GDISPH");
    // … and the switch really changes something when F is neither 0 nor 1.
    assert!(plain.forces.iter().zip(&balsara.forces).any(|(a, b)| a.dv_dt != b.dv_dt));

    // GSPH with the mean-pressure solver is the SSPH-like form with p̄_ij = (P_i + P_j)/2:
    // dv_i/dt = −Σ m_j p̄ B_ij, du_i/dt = ½ Σ m_j p̄ v_ij·B_ij, written out independently here.
    let gsph = run(&Gsph::new(g, MeanPressure), &k, &particles, None, |_| {});
    let d = &gsph.derived;
    for i in 0..particles.len() {
        let (mut dv, mut du) = (Vector::<f64, D>::zero(), 0.0);
        let pi = &particles[i];
        for j in 0..particles.len() {
            let pj = &particles[j];
            let pair = separation(pi, pj, None);
            let reach = Kernel::<T, D>::support_radius(&k, pi.h).max(Kernel::<T, D>::support_radius(&k, pj.h));
            if j == i || pair.r >= reach {
                continue;
            }
            let rij = pair.r_ij.cast::<f64>();
            let r = rij.norm();
            let grad = |h: T| rij * (Kernel::<f64, D>::dw_dr(&k, r, h.as_f64()) / r);
            let (rho_i, rho_j) = (d[i].rho.as_f64(), d[j].rho.as_f64());
            let b = grad(pi.h) / (rho_i * rho_i) + grad(pj.h) / (rho_j * rho_j);
            let p_bar = 0.5 * (d[i].pressure.as_f64() + d[j].pressure.as_f64());
            let m_j = pj.mass.as_f64();
            dv -= b * (m_j * p_bar);
            du += 0.5 * m_j * p_bar * (pi.velocity - pj.velocity).cast::<f64>().dot(b);
        }
        let f = &gsph.forces[i];
        let tol = 1e3 * T::epsilon().as_f64();
        assert!((f.dv_dt.cast::<f64>() - dv).norm() <= tol * gsph.scales[i].0.as_f64(), "GSPH mean dv/dt, i = {i}");
        assert!((f.du_dt.as_f64() - du).abs() <= tol * gsph.scales[i].1.as_f64(), "GSPH mean du/dt, i = {i}");
    }
}

#[test]
fn reductions_hold_exactly() {
    reductions::<f64, 1>(7);
    reductions::<f64, 2>(8);
    reductions::<f64, 3>(9);
    reductions::<f32, 2>(10);
    reductions::<f32, 3>(11);
}

// ---------------------------------------------------------------------------------------------
// Lattices.

/// A periodic cubic lattice of `n` points per side with spacing 1/n, uniform mass, u and h.
fn lattice<T: Real, const D: usize>(n: usize, u: f64, eta: f64) -> Vec<Particle<T, D>> {
    let count = n.pow(D as u32);
    let dx = 1.0 / n as f64;
    (0..count)
        .map(|mut index| {
            let position = Vector::from_fn(|_| {
                let k = index % n;
                index /= n;
                T::lit((k as f64 + 0.5) * dx)
            });
            Particle {
                position,
                velocity: Vector::zero(),
                mass: T::lit(dx.powi(D as i32)),
                u: T::lit(u),
                h: T::lit(eta * dx),
            }
        })
        .collect()
}

fn static_lattice<T: Real, const D: usize>() {
    let g = gas::<T>();
    let particles = lattice::<T, D>(if D == 3 { 8 } else { 12 }, 1.5, 1.2);
    let period = Some(T::one());
    let check = |name: &str, out: Passes<T, D>| {
        for (i, (f, s)) in out.forces.iter().zip(&out.scales).enumerate() {
            let tol = round_off::<T>() * (s.0.as_f64() + 1e-30);
            assert!(f.dv_dt.norm().as_f64() <= tol, "{name} {D}D {}: |a| = {:e} at {i}", T::NAME, f.dv_dt.norm());
            // du/dt has no antisymmetric cancellation to lean on (each pair's term is itself
            // round-off), so its scale is dimensional: c_i Σ_j |dv_ij/dt|.
            let du_scale = out.derived[i].sound_speed.as_f64() * s.0.as_f64();
            assert!(f.du_dt.abs().as_f64() <= round_off::<T>() * du_scale, "{name}: du/dt = {:e} at {i}", f.du_dt);
        }
    };
    let k = CubicSpline;
    check("ssph", run(&Ssph::new(g), &k, &particles, period, |_| {}));
    check("disph", run(&Disph::new(g), &k, &particles, period, |_| {}));
    check("gdf", run(&Gdf::new(g), &k, &particles, period, |_| {}));
    check("gsph", run(&Gsph::new(g, Linearised), &Gaussian, &particles, period, |_| {}));
    check("gdisph", run(&Gdisph::new(g, Linearised), &k, &particles, period, |_| {}));
}

#[test]
fn a_uniform_lattice_at_uniform_pressure_stays_at_rest() {
    static_lattice::<f64, 1>();
    static_lattice::<f64, 2>();
    static_lattice::<f64, 3>();
    static_lattice::<f32, 2>();
    static_lattice::<f32, 3>();
}

/// The contact discontinuity of the 2D pressure-equilibrium test (docs/equations.md §5): a square of
/// density 4 (half the spacing, equal masses) in a background of density 1, P = 2.5
/// everywhere, γ = 5/3, with h = η (m/ρ)^{1/2} iterated on the SPH density.
fn contact_accelerations<S: Scheme<f64, 2>>(scheme: S) -> f64 {
    let n = 24;
    let dx = 1.0 / n as f64;
    let p0 = 2.5;
    let g = gas::<f64>();
    let inside = |x: f64, y: f64| (0.25..0.75).contains(&x) && (0.25..0.75).contains(&y);
    let mut particles = Vec::new();
    let mass = dx * dx;
    for a in 0..2 * n {
        for b in 0..2 * n {
            let (x, y) = ((a as f64 + 0.5) * dx / 2.0, (b as f64 + 0.5) * dx / 2.0);
            let fine = inside(x, y);
            let coarse = a % 2 == 0 && b % 2 == 0 && !inside(x + dx / 4.0, y + dx / 4.0);
            if fine || coarse {
                let (x, y) = if fine { (x, y) } else { (x + dx / 4.0, y + dx / 4.0) };
                let rho = if fine { 4.0 } else { 1.0 };
                let u = g.internal_energy(rho, p0);
                let h = 1.2 * (mass / rho).sqrt();
                particles.push(Particle { position: Vector::new([x, y]), velocity: Vector::zero(), mass, u, h });
            }
        }
    }
    let k = CubicSpline;
    for _ in 0..4 {
        let out = run(&Ssph::new(g), &k, &particles, Some(1.0), |_| {});
        for (p, d) in particles.iter_mut().zip(&out.derived) {
            p.h = 1.2 * (p.mass / d.rho).sqrt();
        }
    }
    let out = run(&scheme, &k, &particles, Some(1.0), |_| {});
    out.forces.iter().map(|f| f.dv_dt.norm()).fold(0.0, f64::max)
}

#[test]
fn density_independent_schemes_keep_the_contact_quiet() {
    let g = gas::<f64>();
    let ssph = contact_accelerations(Ssph { gas: g, viscosity: Viscosity::off() });
    let disph = contact_accelerations(Disph { gas: g, viscosity: Viscosity::off() });
    let gdisph = contact_accelerations(Gdisph::new(g, Linearised));
    // SSPH's pressure blip at the contact drives the surface-tension gap; DISPH and GDISPH,
    // whose pressure is smooth there, see much smaller accelerations.
    assert!(ssph > 1.0, "SSPH max |a| = {ssph}");
    assert!(disph < 0.25 * ssph, "DISPH max |a| = {disph} vs SSPH {ssph}");
    assert!(gdisph < 0.25 * ssph, "GDISPH max |a| = {gdisph} vs SSPH {ssph}");
}

#[test]
fn the_balsara_factor_tells_compression_from_shear() {
    let g = gas::<f64>();
    let n = 20;
    let k = CubicSpline;
    let mut particles = lattice::<f64, 2>(n, 1.0, 1.2);
    let centre = |p: &Particle<f64, 2>| p.position - Vector::splat(0.5);
    let interior: Vec<usize> = (0..particles.len()).filter(|&i| centre(&particles[i]).max_abs() < 0.25).collect();
    // Pure compression v = −(r − r_c), with a sound speed small against |∇·v| h.
    for p in &mut particles {
        p.velocity = -centre(p);
        p.u = 1e-4;
    }
    let out = run(&Ssph::new(g), &k, &particles, None, |_| {});
    for &i in &interior {
        assert!(out.derived[i].balsara > 0.99, "compression: F = {}", out.derived[i].balsara);
        // The discrete kernel sums are normalised to about a percent on a lattice.
        assert!((out.derived[i].div_v + 2.0).abs() < 0.05, "∇·v = {}", out.derived[i].div_v);
    }
    // Rigid rotation v = ω × (r − r_c): ∇·v = 0, |∇×v| = 2ω.
    for p in &mut particles {
        let c = centre(p);
        p.velocity = Vector::new([-c[1], c[0]]);
    }
    let out = run(&Ssph::new(g), &k, &particles, None, |_| {});
    for &i in &interior {
        assert!(out.derived[i].balsara < 0.01, "rotation: F = {}", out.derived[i].balsara);
        assert!((out.derived[i].curl_v - 2.0).abs() < 0.05, "|∇×v| = {}", out.derived[i].curl_v);
    }
}

// ---------------------------------------------------------------------------------------------
// Orientation of the pair Riemann problem: approaching particles heat up.

fn approaching_pair_heats<S: Scheme<f64, 3>>(scheme: S, approach: f64) -> (f64, f64) {
    let k = Gaussian;
    let particles: Vec<Particle<f64, 3>> = [(-0.05, approach), (0.05, -approach)]
        .into_iter()
        .map(|(x, v)| Particle {
            position: Vector::new([x, 0.0, 0.0]),
            velocity: Vector::new([v, 0.0, 0.0]),
            mass: 1.0,
            u: 1.0,
            h: 0.1,
        })
        .collect();
    let out = run(&scheme, &k, &particles, None, |_| {});
    (out.forces[0].du_dt, out.forces[1].du_dt)
}

#[test]
fn approaching_particles_heat_up_and_receding_ones_cool() {
    let g = gas::<f64>();
    for (name, heating) in [
        ("gsph", approaching_pair_heats(Gsph::new(g, Linearised), 1.0)),
        ("gdisph", approaching_pair_heats(Gdisph::new(g, Linearised), 1.0)),
        ("ssph", approaching_pair_heats(Ssph::new(g), 1.0)),
    ] {
        assert!(heating.0 > 0.0 && heating.1 > 0.0, "{name}: approaching pair du/dt = {heating:?}");
    }
    for (name, heating) in [
        ("gsph", approaching_pair_heats(Gsph::new(g, Linearised), -0.1)),
        ("gdisph", approaching_pair_heats(Gdisph::new(g, Linearised), -0.1)),
    ] {
        assert!(heating.0 < 0.0 && heating.1 < 0.0, "{name}: receding pair du/dt = {heating:?}");
    }
    // The Riemann pressure of the approaching pair exceeds the particles' own pressure: GDISPH
    // heats more than DISPH without viscosity would.
    let disph = approaching_pair_heats(Disph { gas: g, viscosity: Viscosity::off() }, 1.0);
    let gdisph = approaching_pair_heats(Gdisph::new(g, Linearised), 1.0);
    assert!(gdisph.0 > disph.0, "GDISPH {gdisph:?} vs DISPH {disph:?}");
}

#[test]
fn bad_particles_are_typed_errors() {
    let g = gas::<f64>();
    let k = CubicSpline;
    let p = Particle { position: Vector::new([0.0]), velocity: Vector::new([0.0]), mass: 1.0, u: 0.0, h: 0.1 };
    let mut sum = DensitySum::default();
    sum.add_self(&k, Weight::InternalEnergy.of(&p), &p);
    assert_eq!(
        Scheme::<f64, 1>::finish_density(&Disph::new(g), &p, &sum),
        Err(SchemeError::NonPositiveWeight { value: 0.0 })
    );
    let bad = Particle { h: f64::NAN, ..p };
    assert_eq!(Scheme::<f64, 1>::finish_density(&Ssph::new(g), &bad, &sum), Err(SchemeError::InvalidParticle));
    let empty = DensitySum::default();
    assert!(matches!(
        Scheme::<f64, 1>::finish_density(&Ssph::new(g), &p, &empty),
        Err(SchemeError::NonPositiveDensity { .. })
    ));
}

// ---------------------------------------------------------------------------------------------
// GDISPH's shared dissipation: the same pair momentum and energy, the heating split equally.

#[test]
fn shared_dissipation_keeps_each_pair_s_momentum_and_energy_and_gives_both_sides_one_heating() {
    let g = gas::<f64>();
    let k = CubicSpline;
    let particles = random_particles::<f64, 3>(200, 77);
    let per_side = Gdisph::new(g, Linearised);
    let shared = Gdisph { share: 1.0, ..per_side };
    let disph = Disph { gas: g, viscosity: Viscosity::off() };
    assert!(!Scheme::<f64, 3>::heats_by_pairs(&per_side) && Scheme::<f64, 3>::heats_by_pairs(&shared));
    let out = run(&per_side, &k, &particles, None, |_| {});
    let side = |k: usize| Side { particle: &particles[k], derived: &out.derived[k], gradients: None };
    let mut heated = 0;
    for i in 0..particles.len() {
        for j in i + 1..particles.len() {
            let pair = separation(&particles[i], &particles[j], None);
            if pair.r
                >= Kernel::<f64, 3>::support_radius(&k, particles[i].h)
                    .max(Kernel::<f64, 3>::support_radius(&k, particles[j].h))
            {
                continue;
            }
            let (a, b) = per_side.force_pair(&k, &side(i), &side(j), &pair).unwrap();
            let (c, d) = shared.force_pair(&k, &side(i), &side(j), &pair).unwrap();
            let (e, f) = disph.force_pair(&k, &side(i), &side(j), &pair).unwrap();
            // Momentum is eq. 16's, bit for bit.
            assert_eq!((a.dv_dt, b.dv_dt), (c.dv_dt, d.dv_dt));
            // What each side keeps as a rate is DISPH's (at its own pressure, without viscosity).
            assert_relative_eq!(c.du_dt, e.du_dt, max_relative = 1e-12, epsilon = 1e-12 * a.du_dt.abs());
            assert_relative_eq!(d.du_dt, f.du_dt, max_relative = 1e-12, epsilon = 1e-12 * b.du_dt.abs());
            // And the pair's total energy rate is eq. 15's.
            let (m_i, m_j) = (particles[i].mass, particles[j].mass);
            let per = m_i * a.du_dt + m_j * b.du_dt;
            let sh = m_i * (c.du_dt + c.du_pair) + m_j * (d.du_dt + d.du_pair);
            let scale = m_i * (a.du_dt.abs() + c.du_dt.abs() + c.du_pair.abs())
                + m_j * (b.du_dt.abs() + d.du_dt.abs() + d.du_pair.abs());
            assert_relative_eq!(per, sh, epsilon = 1e-12 * scale);
            heated += (c.du_pair != 0.0) as usize;
        }
    }
    assert!(heated > 100, "{heated} pairs heated");
}

// ---------------------------------------------------------------------------------------------
// The vectorised density sum.

fn columns_agree_with_the_sequential_sum<T: Real, const D: usize>(n: usize, seed: u64) {
    let ps = random_particles::<T, D>(n, seed);
    let kernel = CubicSpline;
    for (weight, i) in [(Weight::Mass, 0), (Weight::InternalEnergy, n / 2)] {
        let me = &ps[i];
        // Every particle a candidate, the far ones outside the support as a gather's are.
        let pairs: Vec<Pair<T, D>> = ps.iter().map(|q| separation(me, q, Some(T::one()))).collect();
        let mut sequential = DensitySum::default();
        let mut scale = [0.0f64; 6];
        for (j, (q, pair)) in ps.iter().zip(&pairs).enumerate() {
            let mut one = DensitySum::default();
            if j == i {
                one.add_self(&kernel, weight.of(me), me);
            } else {
                one.add_neighbour(&kernel, weight.of(q), me, q, pair);
            }
            let curl = one.curl.0.iter().map(|c| c.as_f64().abs()).sum::<f64>();
            for (s, v) in scale.iter_mut().zip([one.rho, one.drho_dh, one.y, one.dy_dh, one.div]) {
                *s += v.as_f64().abs();
            }
            scale[5] += curl;
            sequential.merge(&one);
        }
        let r: Vec<T> = pairs.iter().map(|p| p.r).collect();
        let r_ij: [Vec<T>; D] = core::array::from_fn(|c| pairs.iter().map(|p| p.r_ij[c]).collect());
        let mass: Vec<T> = ps.iter().map(|q| q.mass).collect();
        let x: Vec<T> = ps.iter().map(|q| weight.of(q)).collect();
        let velocity: [Vec<T>; D] = core::array::from_fn(|c| ps.iter().map(|q| q.velocity[c]).collect());
        let columns = NeighbourColumns {
            r: &r,
            r_ij: core::array::from_fn(|c| r_ij[c].as_slice()),
            mass: &mass,
            x: &x,
            velocity: core::array::from_fn(|c| velocity[c].as_slice()),
        };
        let mut lanes = DensitySum::default();
        lanes.add_columns(&kernel, me, &columns);
        assert_eq!(lanes.neighbours, sequential.neighbours, "D={D} {}", T::NAME);
        // Each term carries a few roundings: 64 ε of the sum of the terms' magnitudes.
        let eps = 64.0 * T::epsilon().as_f64();
        let pairs_of = [
            (lanes.rho, sequential.rho, scale[0]),
            (lanes.drho_dh, sequential.drho_dh, scale[1]),
            (lanes.y, sequential.y, scale[2]),
            (lanes.dy_dh, sequential.dy_dh, scale[3]),
            (lanes.div, sequential.div, scale[4]),
        ];
        for (k, (a, b, s)) in pairs_of.into_iter().enumerate() {
            assert!((a - b).as_f64().abs() <= eps * s, "D={D} {} sum {k}: {a:?} vs {b:?}", T::NAME);
        }
        for c in 0..3 {
            let (a, b) = (lanes.curl[c], sequential.curl[c]);
            assert!((a - b).as_f64().abs() <= eps * scale[5], "D={D} {} curl {c}: {a:?} vs {b:?}", T::NAME);
        }
    }
}

#[test]
fn the_vectorised_density_sum_is_the_sequential_sum() {
    for (n, seed) in [(1, 1), (17, 2), (200, 3)] {
        columns_agree_with_the_sequential_sum::<f64, 1>(n, seed);
        columns_agree_with_the_sequential_sum::<f64, 2>(n, seed);
        columns_agree_with_the_sequential_sum::<f64, 3>(n, seed);
        columns_agree_with_the_sequential_sum::<f32, 3>(n, seed);
    }
}
