//! The C entry points called from Rust: the same numbers as the kernel crate (bit for bit),
//! the error codes, and the null-pointer and panic-free contract.

use core::ffi::{CStr, c_char, c_int};
use core::ptr::{null, null_mut};
use gdisph_capi::error::*;
use gdisph_capi::kernels::*;
use gdisph_capi::riemann::*;
use gdisph_capi::schemes::*;
use gdisph_capi::types::*;
use gdisph_kernel::kernels::{CubicSpline, Gaussian, Kernel, QuinticSpline, WendlandC2, WendlandC4, WendlandC6};
use gdisph_kernel::riemann::{Anrs, Exact, Hll, Hllc, Pvrs, RiemannSolver, Side as RSide, State, Trrs, Tsrs, sample};
use gdisph_kernel::schemes::{self as rs, DensitySum, Pair, Scheme};
use gdisph_kernel::{IdealGas, Vector};

/// (r, h) points inside, at and outside the support, for every kernel.
const POINTS: [(f64, f64); 6] = [(0.0, 0.5), (0.1, 0.5), (0.37, 0.3), (0.59, 0.3), (1.0, 0.5), (1.7, 0.5)];

macro_rules! check_kernel {
    ($name:ident, $K:ident, $t:ident, $d:literal) => {
        pastey::paste! {
            for (r, h) in POINTS {
                let (r, h) = (r as $t, h as $t);
                let k = $K;
                let (mut w, mut dr, mut dh) = (<$t>::NAN, <$t>::NAN, <$t>::NAN);
                let mut v = [<gdisph_kernel_value_ $t>]::default();
                unsafe {
                    assert_eq!([<gdisph_kernel_ $name _w_ $d d_ $t>](r, h, &mut w), GDISPH_OK);
                    assert_eq!([<gdisph_kernel_ $name _dw_dr_ $d d_ $t>](r, h, &mut dr), GDISPH_OK);
                    assert_eq!([<gdisph_kernel_ $name _dw_dh_ $d d_ $t>](r, h, &mut dh), GDISPH_OK);
                    assert_eq!([<gdisph_kernel_ $name _evaluate_ $d d_ $t>](r, h, &mut v), GDISPH_OK);
                }
                let e = Kernel::<$t, $d>::evaluate(&k, r, h);
                assert_eq!((w, dr, dh), (e.w, e.dw_dr, e.dw_dh));
                assert_eq!((v.w, v.dw_dr, v.dw_dh), (e.w, e.dw_dr, e.dw_dh));
            }
            let mut w: $t = 7.0;
            unsafe {
                assert_eq!([<gdisph_kernel_ $name _w_ $d d_ $t>](-0.1, 1.0, &mut w), GDISPH_ERR_INVALID_ARGUMENT);
                assert_eq!([<gdisph_kernel_ $name _w_ $d d_ $t>](<$t>::NAN, 1.0, &mut w), GDISPH_ERR_INVALID_ARGUMENT);
                assert_eq!([<gdisph_kernel_ $name _dw_dr_ $d d_ $t>](0.1, 0.0, &mut w), GDISPH_ERR_INVALID_ARGUMENT);
                assert_eq!([<gdisph_kernel_ $name _dw_dh_ $d d_ $t>](0.1, <$t>::INFINITY, &mut w), GDISPH_ERR_INVALID_ARGUMENT);
                assert_eq!([<gdisph_kernel_ $name _w_ $d d_ $t>](0.0, <$t>::from_bits(1), &mut w), GDISPH_ERR_OVERFLOW);
                assert_eq!([<gdisph_kernel_ $name _w_ $d d_ $t>](0.1, 1.0, null_mut()), GDISPH_ERR_NULL_POINTER);
                assert_eq!([<gdisph_kernel_ $name _evaluate_ $d d_ $t>](0.1, 1.0, null_mut()), GDISPH_ERR_NULL_POINTER);
            }
            assert_eq!(w, 7.0, "outputs are untouched on error");
        }
    };
}

macro_rules! check_kernel_all {
    ($name:ident, $K:ident) => {
        check_kernel!($name, $K, f32, 1);
        check_kernel!($name, $K, f32, 2);
        check_kernel!($name, $K, f32, 3);
        check_kernel!($name, $K, f64, 1);
        check_kernel!($name, $K, f64, 2);
        check_kernel!($name, $K, f64, 3);
        pastey::paste! {
            let mut radius = 0.0_f64;
            assert_eq!(unsafe { [<gdisph_kernel_ $name _support_radius_f64>](0.25, &mut radius) }, GDISPH_OK);
            assert_eq!(radius, Kernel::<f64, 3>::support_radius(&$K, 0.25));
            let mut radius = 0.0_f32;
            assert_eq!(unsafe { [<gdisph_kernel_ $name _support_radius_f32>](0.25, &mut radius) }, GDISPH_OK);
            assert_eq!(radius, Kernel::<f32, 3>::support_radius(&$K, 0.25));
            assert_eq!(unsafe { [<gdisph_kernel_ $name _support_radius_f32>](-1.0, &mut radius) }, GDISPH_ERR_INVALID_ARGUMENT);
            assert_eq!(unsafe { [<gdisph_kernel_ $name _support_radius_f32>](1.0, null_mut()) }, GDISPH_ERR_NULL_POINTER);
        }
    };
}

#[test]
fn kernels_match_the_kernel_crate_bit_for_bit() {
    check_kernel_all!(cubic_spline, CubicSpline);
    check_kernel_all!(wendland_c2, WendlandC2);
    check_kernel_all!(wendland_c4, WendlandC4);
    check_kernel_all!(wendland_c6, WendlandC6);
    check_kernel_all!(gaussian, Gaussian);
    check_kernel_all!(quintic_spline, QuinticSpline);
}

/// Problems: Toro's tests 1–5, a vacuum state, vacuum generation.
const PROBLEMS: [([f64; 3], [f64; 3]); 7] = [
    ([1.0, 0.0, 1.0], [0.125, 0.0, 0.1]),
    ([1.0, -2.0, 0.4], [1.0, 2.0, 0.4]),
    ([1.0, 0.0, 1000.0], [1.0, 0.0, 0.01]),
    ([1.0, 0.0, 0.01], [1.0, 0.0, 100.0]),
    ([5.99924, 19.5975, 460.894], [5.99242, -6.19633, 46.0950]),
    ([1.0, 0.0, 1.0], [0.0, 0.0, 0.0]),
    ([1.0, -5.0, 0.4], [1.0, 5.0, 0.4]),
];

macro_rules! check_solver {
    ($name:ident, $solver:expr, $id:expr, $t:ident) => {
        pastey::paste! {
            let gamma: $t = 1.4;
            let gas = IdealGas::new(gamma).unwrap();
            for (l, r) in PROBLEMS {
                let cl = [<gdisph_primitive_ $t>] { rho: l[0] as $t, u: l[1] as $t, p: l[2] as $t };
                let cr = [<gdisph_primitive_ $t>] { rho: r[0] as $t, u: r[1] as $t, p: r[2] as $t };
                let sl = State::new(&gas, RSide::Left, cl.rho, cl.u, cl.p).unwrap();
                let sr = State::new(&gas, RSide::Right, cr.rho, cr.u, cr.p).unwrap();
                let expected = $solver.solve(&gas, &sl, &sr).unwrap();
                let mut star = [<gdisph_star_state_ $t>]::default();
                assert_eq!(unsafe { [<gdisph_riemann_ $name _ $t>](gamma, &cl, &cr, &mut star) }, GDISPH_OK);
                assert_eq!(star, expected.into());
                let mut selected = [<gdisph_star_state_ $t>]::default();
                assert_eq!(unsafe { [<gdisph_riemann_solve_ $t>]($id, gamma, &cl, &cr, &mut selected) }, GDISPH_OK);
                assert_eq!(selected, star);
                let xi: [$t; 5] = [<$t>::NEG_INFINITY, -1.0, 0.0, 0.9, 2.0];
                let mut out = [[<gdisph_primitive_ $t>]::default(); 5];
                let code = unsafe { [<gdisph_riemann_ $name _sample_ $t>](gamma, &cl, &cr, xi.as_ptr(), 5, out.as_mut_ptr()) };
                assert_eq!(code, GDISPH_OK);
                let mut out2 = [[<gdisph_primitive_ $t>]::default(); 5];
                let code = unsafe { [<gdisph_riemann_sample_ $t>]($id, gamma, &cl, &cr, xi.as_ptr(), 5, out2.as_mut_ptr()) };
                assert_eq!(code, GDISPH_OK);
                for k in 0..5 {
                    assert_eq!(out[k], sample(&gas, &sl, &sr, &expected, xi[k]).into());
                    assert_eq!(out2[k], out[k]);
                }
            }
            let good = [<gdisph_primitive_ $t>] { rho: 1.0, u: 0.0, p: 1.0 };
            let mut star = [<gdisph_star_state_ $t>]::default();
            let bad = |rho: $t, u: $t, p: $t| [<gdisph_primitive_ $t>] { rho, u, p };
            unsafe {
                assert_eq!([<gdisph_riemann_ $name _ $t>](1.0, &good, &good, &mut star), GDISPH_ERR_INVALID_GAMMA);
                assert_eq!([<gdisph_riemann_ $name _ $t>](<$t>::NAN, &good, &good, &mut star), GDISPH_ERR_INVALID_GAMMA);
                assert_eq!([<gdisph_riemann_ $name _ $t>](1.4, &bad(-1.0, 0.0, 1.0), &good, &mut star), GDISPH_ERR_INVALID_DENSITY);
                assert_eq!([<gdisph_riemann_ $name _ $t>](1.4, &good, &bad(1.0, 0.0, -1.0), &mut star), GDISPH_ERR_INVALID_PRESSURE);
                assert_eq!([<gdisph_riemann_ $name _ $t>](1.4, &good, &bad(0.0, 0.0, 1.0), &mut star), GDISPH_ERR_INVALID_PRESSURE);
                assert_eq!([<gdisph_riemann_ $name _ $t>](1.4, &bad(1.0, <$t>::INFINITY, 1.0), &good, &mut star), GDISPH_ERR_INVALID_VELOCITY);
                assert_eq!([<gdisph_riemann_ $name _ $t>](1.4, null(), &good, &mut star), GDISPH_ERR_NULL_POINTER);
                assert_eq!([<gdisph_riemann_ $name _ $t>](1.4, &good, null(), &mut star), GDISPH_ERR_NULL_POINTER);
                assert_eq!([<gdisph_riemann_ $name _ $t>](1.4, &good, &good, null_mut()), GDISPH_ERR_NULL_POINTER);
                assert_eq!([<gdisph_riemann_solve_ $t>](7, 1.4, &good, &good, &mut star), GDISPH_ERR_INVALID_ARGUMENT);
                assert_eq!([<gdisph_riemann_solve_ $t>](-1, 1.4, &good, &good, &mut star), GDISPH_ERR_INVALID_ARGUMENT);
                // n = 0 needs no arrays; n > 0 does; NaN ξ is rejected before anything is written.
                assert_eq!([<gdisph_riemann_ $name _sample_ $t>](1.4, &good, &good, null(), 0, null_mut()), GDISPH_OK);
                let mut out = [[<gdisph_primitive_ $t>] { rho: 9.0, u: 9.0, p: 9.0 }; 2];
                assert_eq!([<gdisph_riemann_ $name _sample_ $t>](1.4, &good, &good, null(), 2, out.as_mut_ptr()), GDISPH_ERR_NULL_POINTER);
                let xi: [$t; 2] = [0.0, <$t>::NAN];
                assert_eq!([<gdisph_riemann_ $name _sample_ $t>](1.4, &good, &good, xi.as_ptr(), 2, null_mut()), GDISPH_ERR_NULL_POINTER);
                assert_eq!([<gdisph_riemann_ $name _sample_ $t>](1.4, &good, &good, xi.as_ptr(), 2, out.as_mut_ptr()), GDISPH_ERR_INVALID_ARGUMENT);
                assert_eq!([<gdisph_riemann_ $name _sample_ $t>](1.4, &good, &good, xi.as_ptr(), usize::MAX, out.as_mut_ptr()), GDISPH_ERR_INVALID_ARGUMENT);
                assert_eq!(out[0].rho, 9.0);
            }
            assert_eq!(star, [<gdisph_star_state_ $t>]::default(), "outputs are untouched on error");
        }
    };
}

#[test]
fn riemann_solvers_match_the_kernel_crate_bit_for_bit() {
    check_solver!(exact, Exact::default(), GDISPH_SOLVER_EXACT, f32);
    check_solver!(exact, Exact::default(), GDISPH_SOLVER_EXACT, f64);
    check_solver!(hll, Hll::default(), GDISPH_SOLVER_HLL, f32);
    check_solver!(hll, Hll::default(), GDISPH_SOLVER_HLL, f64);
    check_solver!(hllc, Hllc::default(), GDISPH_SOLVER_HLLC, f32);
    check_solver!(hllc, Hllc::default(), GDISPH_SOLVER_HLLC, f64);
    check_solver!(pvrs, Pvrs, GDISPH_SOLVER_PVRS, f32);
    check_solver!(pvrs, Pvrs, GDISPH_SOLVER_PVRS, f64);
    check_solver!(trrs, Trrs, GDISPH_SOLVER_TRRS, f32);
    check_solver!(trrs, Trrs, GDISPH_SOLVER_TRRS, f64);
    check_solver!(tsrs, Tsrs, GDISPH_SOLVER_TSRS, f32);
    check_solver!(tsrs, Tsrs, GDISPH_SOLVER_TSRS, f64);
    check_solver!(anrs, Anrs, GDISPH_SOLVER_ANRS, f32);
    check_solver!(anrs, Anrs, GDISPH_SOLVER_ANRS, f64);
}

#[test]
fn toro_test_1_exact() {
    let left = gdisph_primitive_f64 { rho: 1.0, u: 0.0, p: 1.0 };
    let right = gdisph_primitive_f64 { rho: 0.125, u: 0.0, p: 0.1 };
    let mut star = gdisph_star_state_f64::default();
    assert_eq!(unsafe { gdisph_riemann_exact_f64(1.4, &left, &right, &mut star) }, GDISPH_OK);
    assert!((star.p - 0.30313).abs() < 5e-6 && (star.u - 0.92745).abs() < 5e-6);
    assert_eq!((star.left_wave, star.right_wave), (GDISPH_WAVE_RAREFACTION, GDISPH_WAVE_SHOCK));
    assert!(star.iterations > 0);
}

/// A small jittered 3D lattice of particles with varied velocities, energies and h.
fn particles(n: usize) -> Vec<gdisph_particle_f64> {
    let mut out = Vec::new();
    let mut seed = 12345_u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for a in 0..n {
        for b in 0..n {
            for c in 0..n {
                let x = [a as f64 + 0.2 * next(), b as f64 + 0.2 * next(), c as f64 + 0.2 * next()];
                out.push(gdisph_particle_f64 {
                    position: x.map(|v| v * 0.1),
                    velocity: [next(), next(), next()],
                    mass: 1e-3 * (1.0 + 0.2 * next()),
                    u: 1.5 + next(),
                    h: 0.13 * (1.0 + 0.1 * next()),
                });
            }
        }
    }
    out
}

/// Runs both passes through the C ABI for one scheme and D, compares every number with the
/// kernel crate called directly, and checks pairwise momentum antisymmetry.
macro_rules! check_scheme {
    ($s:ident, $scheme:expr, $object:expr, $d:literal) => {
        pastey::paste! {{
            let scheme = $scheme;
            let object = $object;
            let kernel = CubicSpline;
            let ps = particles(4);
            let rust: Vec<rs::Particle<f64, $d>> = ps.iter().map(|p| p.to_rust::<$d>()).collect();
            let pair = |i: usize, j: usize| Pair::new(rust[i].position - rust[j].position);
            let mut derived = Vec::new();
            let mut sums = Vec::new();
            for i in 0..ps.len() {
                let mut sum = gdisph_density_sum_f64::default();
                let mut expected = DensitySum::default();
                let w = |p: &rs::Particle<f64, $d>| Scheme::<f64, $d>::weight(&scheme).of(p);
                assert_eq!(unsafe { [<gdisph_ $s _density_self_ $d d_f64>](object, &ps[i], &mut sum) }, GDISPH_OK);
                expected.add_self(&kernel, w(&rust[i]), &rust[i]);
                for j in (0..ps.len()).filter(|&j| j != i) {
                    let code = unsafe { [<gdisph_ $s _density_neighbour_ $d d_f64>](object, &ps[i], &ps[j], &mut sum) };
                    assert_eq!(code, GDISPH_OK);
                    expected.add_neighbour(&kernel, w(&rust[j]), &rust[i], &rust[j], &pair(i, j));
                }
                assert_eq!(sum, expected.into());
                sums.push(sum);
                let mut d = gdisph_derived_f64::default();
                assert_eq!(unsafe { [<gdisph_ $s _density_finish_ $d d_f64>](object, &ps[i], &sum, &mut d) }, GDISPH_OK);
                assert_eq!(d, Scheme::<f64, $d>::finish_density(&scheme, &rust[i], &expected).unwrap().into());
                derived.push(d);
            }
            let rd: Vec<rs::Derived<f64>> = derived.iter().map(|d| d.to_rust()).collect();
            let mut pairs = 0;
            let mut acc = vec![gdisph_force_f64::default(); ps.len()];
            for i in 0..ps.len() {
                for j in (0..ps.len()).filter(|&j| j != i) {
                    let mut f = gdisph_force_f64::default();
                    let code = unsafe { [<gdisph_ $s _force_ $d d_f64>](object, &ps[i], &derived[i], &ps[j], &derived[j], &mut f) };
                    assert_eq!(code, GDISPH_OK);
                    for k in 0..3 {
                        acc[i].dv_dt[k] += f.dv_dt[k];
                    }
                    acc[i].du_dt += f.du_dt;
                    acc[i].v_sig = acc[i].v_sig.max(f.v_sig);
                    let side = |k: usize| rs::Side { particle: &rust[k], derived: &rd[k], gradients: None };
                    let expected = Scheme::<f64, $d>::force(&scheme, &kernel, &side(i), &side(j), &pair(i, j)).unwrap();
                    assert_eq!(f, expected.into());
                    assert!(f.dv_dt[$d..].iter().all(|&x| x == 0.0));
                    let mut g = gdisph_force_f64::default();
                    let code = unsafe { [<gdisph_ $s _force_ $d d_f64>](object, &ps[j], &derived[j], &ps[i], &derived[i], &mut g) };
                    assert_eq!(code, GDISPH_OK);
                    for k in 0..3 {
                        let (a, b) = (ps[i].mass * f.dv_dt[k], ps[j].mass * g.dv_dt[k]);
                        assert!((a + b).abs() <= 1e-14 * (a.abs() + b.abs()).max(f64::MIN_POSITIVE), "{a} {b}");
                    }
                    if f.dv_dt != [0.0; 3] {
                        pairs += 1;
                    }
                }
            }
            assert!(pairs > 100, "the lattice has interacting pairs ({pairs})");

            // The pass entry points give the same numbers, bit for bit: the density pass over
            // the self pairs and all (i, j), the finish, and the force pass over the (i, j).
            let n = ps.len();
            let list: Vec<gdisph_pair> = (0..n as u32)
                .flat_map(|i| (0..n as u32).map(move |j| gdisph_pair { i, j }))
                .collect();
            let mut pass_sums = vec![gdisph_density_sum_f64::default(); n];
            let code = unsafe {
                [<gdisph_ $s _density_pass_ $d d_f64>](object, ps.as_ptr(), n, list.as_ptr(), list.len(), pass_sums.as_mut_ptr())
            };
            assert_eq!(code, GDISPH_OK);
            // The per-pair calls added the self term first: the pass adds it in list order.
            let mut ordered = vec![gdisph_density_sum_f64::default(); n];
            for (i, o) in ordered.iter_mut().enumerate() {
                let mut s = DensitySum::default();
                let w = |p: &rs::Particle<f64, $d>| Scheme::<f64, $d>::weight(&scheme).of(p);
                for j in 0..n {
                    if j == i {
                        s.add_self(&kernel, w(&rust[i]), &rust[i]);
                    } else {
                        s.add_neighbour(&kernel, w(&rust[j]), &rust[i], &rust[j], &pair(i, j));
                    }
                }
                *o = s.into();
            }
            assert_eq!(pass_sums, ordered);
            let mut pass_derived = vec![gdisph_derived_f64::default(); n];
            let code = unsafe {
                [<gdisph_ $s _density_finish_pass_ $d d_f64>](object, ps.as_ptr(), sums.as_ptr(), n, pass_derived.as_mut_ptr())
            };
            assert_eq!(code, GDISPH_OK);
            assert_eq!(pass_derived, derived);
            let force_list: Vec<gdisph_pair> = list.iter().copied().filter(|p| p.i != p.j).collect();
            let mut forces = vec![gdisph_force_f64::default(); n];
            let code = unsafe {
                [<gdisph_ $s _force_pass_ $d d_f64>](
                    object, ps.as_ptr(), derived.as_ptr(), n, force_list.as_ptr(), force_list.len(), forces.as_mut_ptr(),
                )
            };
            assert_eq!(code, GDISPH_OK);
            assert_eq!(forces, acc);
        }}
    };
}

fn new_ssph(params: &gdisph_ssph_params_f64) -> *mut gdisph_ssph_f64 {
    let mut object = null_mut();
    assert_eq!(unsafe { gdisph_ssph_new_f64(params, &mut object) }, GDISPH_OK);
    object
}

fn new_disph(params: &gdisph_disph_params_f64) -> *mut gdisph_disph_f64 {
    let mut object = null_mut();
    assert_eq!(unsafe { gdisph_disph_new_f64(params, &mut object) }, GDISPH_OK);
    object
}

fn new_gdisph(params: &gdisph_gdisph_params_f64) -> *mut gdisph_gdisph_f64 {
    let mut object = null_mut();
    assert_eq!(unsafe { gdisph_gdisph_new_f64(params, &mut object) }, GDISPH_OK);
    object
}

#[test]
fn schemes_match_the_kernel_crate_bit_for_bit_and_conserve_momentum() {
    let gamma = 1.4;
    let gas = IdealGas::new(gamma).unwrap();
    let ssph =
        gdisph_ssph_params_f64 { gamma, kernel: GDISPH_KERNEL_CUBIC_SPLINE, alpha_av: 1.0, beta_av: 2.0, balsara: 1 };
    let viscosity = rs::Viscosity { alpha: 1.0, beta: 2.0, balsara: true };
    let object = new_ssph(&ssph);
    check_scheme!(ssph, rs::Ssph { gas, viscosity }, object, 1);
    check_scheme!(ssph, rs::Ssph { gas, viscosity }, object, 2);
    check_scheme!(ssph, rs::Ssph { gas, viscosity }, object, 3);
    assert_eq!(unsafe { gdisph_ssph_free_f64(object) }, GDISPH_OK);

    let disph =
        gdisph_disph_params_f64 { gamma, kernel: GDISPH_KERNEL_CUBIC_SPLINE, alpha_av: 1.0, beta_av: 2.0, balsara: 0 };
    let viscosity = rs::Viscosity::default();
    let object = new_disph(&disph);
    check_scheme!(disph, rs::Disph { gas, viscosity }, object, 1);
    check_scheme!(disph, rs::Disph { gas, viscosity }, object, 2);
    check_scheme!(disph, rs::Disph { gas, viscosity }, object, 3);
    assert_eq!(unsafe { gdisph_disph_free_f64(object) }, GDISPH_OK);

    let switches = [
        (GDISPH_SWITCH_OFF, rs::PressureSwitch::Off),
        (GDISPH_SWITCH_BALSARA, rs::PressureSwitch::Balsara),
        (GDISPH_SWITCH_MODIFIED, rs::PressureSwitch::Modified(0.3)),
    ];
    for (code, switch) in switches {
        for (solver, kind) in
            [(GDISPH_SOLVER_ANRS, Anrs.into_any()), (GDISPH_SOLVER_EXACT, Exact::default().into_any())]
        {
            let params = gdisph_gdisph_params_f64 {
                gamma,
                kernel: GDISPH_KERNEL_CUBIC_SPLINE,
                solver,
                pressure_switch: code,
                switch_beta: 0.3,
            };
            let object = new_gdisph(&params);
            let scheme = rs::Gdisph::new(gas, kind).with_switch(switch);
            check_scheme!(gdisph, scheme, object, 1);
            check_scheme!(gdisph, scheme, object, 2);
            check_scheme!(gdisph, scheme, object, 3);
            assert_eq!(unsafe { gdisph_gdisph_free_f64(object) }, GDISPH_OK);
        }
    }
}

/// The solver as the kernel crate's run-time wrapper.
trait IntoAny {
    fn into_any(self) -> gdisph_kernel::riemann::AnySolver<f64>;
}
impl IntoAny for Anrs {
    fn into_any(self) -> gdisph_kernel::riemann::AnySolver<f64> {
        gdisph_kernel::riemann::AnySolver::Anrs(self)
    }
}
impl IntoAny for Exact<f64> {
    fn into_any(self) -> gdisph_kernel::riemann::AnySolver<f64> {
        gdisph_kernel::riemann::AnySolver::Exact(self)
    }
}

#[test]
fn scheme_construction_validates_parameters() {
    let mut p = gdisph_gdisph_params_f64 { gamma: 0.0, kernel: 0, solver: 0, pressure_switch: 0, switch_beta: 0.0 };
    assert_eq!(unsafe { gdisph_gdisph_params_default_f64(&mut p) }, GDISPH_OK);
    assert_eq!(
        (p.gamma, p.kernel, p.solver, p.pressure_switch),
        (5.0 / 3.0, GDISPH_KERNEL_CUBIC_SPLINE, GDISPH_SOLVER_ANRS, GDISPH_SWITCH_OFF)
    );
    let mut object: *mut gdisph_gdisph_f64 = null_mut();
    let with = |f: &dyn Fn(&mut gdisph_gdisph_params_f64)| {
        let mut q = p;
        f(&mut q);
        q
    };
    unsafe {
        assert_eq!(gdisph_gdisph_new_f64(&with(&|q| q.gamma = 1.0), &mut object), GDISPH_ERR_INVALID_GAMMA);
        assert_eq!(gdisph_gdisph_new_f64(&with(&|q| q.kernel = 6), &mut object), GDISPH_ERR_INVALID_ARGUMENT);
        assert_eq!(gdisph_gdisph_new_f64(&with(&|q| q.solver = 9), &mut object), GDISPH_ERR_INVALID_ARGUMENT);
        assert_eq!(gdisph_gdisph_new_f64(&with(&|q| q.pressure_switch = 3), &mut object), GDISPH_ERR_INVALID_ARGUMENT);
        let modified = with(&|q| {
            q.pressure_switch = GDISPH_SWITCH_MODIFIED;
            q.switch_beta = 1.5
        });
        assert_eq!(gdisph_gdisph_new_f64(&modified, &mut object), GDISPH_ERR_INVALID_ARGUMENT);
        assert_eq!(gdisph_gdisph_new_f64(null(), &mut object), GDISPH_ERR_NULL_POINTER);
        assert_eq!(gdisph_gdisph_new_f64(&p, null_mut()), GDISPH_ERR_NULL_POINTER);
        assert!(object.is_null(), "nothing is made on error");
        assert_eq!(gdisph_gdisph_free_f64(null_mut()), GDISPH_ERR_NULL_POINTER);

        let mut v = gdisph_ssph_params_f64 { gamma: 0.0, kernel: 0, alpha_av: 0.0, beta_av: 0.0, balsara: 0 };
        assert_eq!(gdisph_ssph_params_default_f64(&mut v), GDISPH_OK);
        assert_eq!((v.alpha_av, v.beta_av, v.balsara), (1.0, 2.0, 0));
        let mut object: *mut gdisph_ssph_f64 = null_mut();
        assert_eq!(
            gdisph_ssph_new_f64(&gdisph_ssph_params_f64 { alpha_av: -1.0, ..v }, &mut object),
            GDISPH_ERR_INVALID_ARGUMENT
        );
        assert_eq!(
            gdisph_ssph_new_f64(&gdisph_ssph_params_f64 { beta_av: f64::NAN, ..v }, &mut object),
            GDISPH_ERR_INVALID_ARGUMENT
        );
        assert_eq!(
            gdisph_ssph_new_f64(&gdisph_ssph_params_f64 { balsara: 2, ..v }, &mut object),
            GDISPH_ERR_INVALID_ARGUMENT
        );
        assert!(object.is_null());
        let mut v32 = gdisph_disph_params_f32 { gamma: 0.0, kernel: 0, alpha_av: 0.0, beta_av: 0.0, balsara: 0 };
        assert_eq!(gdisph_disph_params_default_f32(&mut v32), GDISPH_OK);
        let mut object: *mut gdisph_disph_f32 = null_mut();
        assert_eq!(gdisph_disph_new_f32(&v32, &mut object), GDISPH_OK);
        assert_eq!(gdisph_disph_free_f32(object), GDISPH_OK);
    }
}

#[test]
fn pair_functions_reject_invalid_input_and_leave_outputs_untouched() {
    let mut params =
        gdisph_gdisph_params_f64 { gamma: 1.4, kernel: 0, solver: 0, pressure_switch: 0, switch_beta: 1.0 };
    unsafe { gdisph_gdisph_params_default_f64(&mut params) };
    let object = new_gdisph(&params);
    let i = gdisph_particle_f64 { position: [0.0; 3], velocity: [0.0; 3], mass: 1.0, u: 1.0, h: 0.5 };
    let j = gdisph_particle_f64 { position: [0.3, 0.0, 0.0], ..i };
    let mut sum = gdisph_density_sum_f64::default();
    let mut d = gdisph_derived_f64::default();
    unsafe {
        assert_eq!(gdisph_gdisph_density_self_3d_f64(object, &i, &mut sum), GDISPH_OK);
        assert_eq!(gdisph_gdisph_density_neighbour_3d_f64(object, &i, &j, &mut sum), GDISPH_OK);
        assert_eq!(gdisph_gdisph_density_finish_3d_f64(object, &i, &sum, &mut d), GDISPH_OK);
    }
    let bad_particles = [
        gdisph_particle_f64 { h: 0.0, ..i },
        gdisph_particle_f64 { h: f64::NAN, ..i },
        gdisph_particle_f64 { mass: -1.0, ..i },
        gdisph_particle_f64 { u: f64::INFINITY, ..i },
        gdisph_particle_f64 { position: [0.0, f64::NAN, 0.0], ..i },
        gdisph_particle_f64 { velocity: [0.0, 0.0, f64::INFINITY], ..i },
    ];
    let before = sum;
    for b in &bad_particles {
        let mut s = sum;
        let mut f = gdisph_force_f64 { dv_dt: [9.0; 3], du_dt: 9.0, v_sig: 9.0 };
        unsafe {
            assert_eq!(gdisph_gdisph_density_self_3d_f64(object, b, &mut s), GDISPH_ERR_INVALID_PARTICLE);
            assert_eq!(gdisph_gdisph_density_neighbour_3d_f64(object, &i, b, &mut s), GDISPH_ERR_INVALID_PARTICLE);
            assert_eq!(
                gdisph_gdisph_density_finish_3d_f64(object, b, &sum, &mut d.clone()),
                GDISPH_ERR_INVALID_PARTICLE
            );
            // The force does not read u.
            if b.u.is_finite() {
                assert_eq!(
                    gdisph_gdisph_force_3d_f64(object, &i, &d, b, &d, &mut f),
                    GDISPH_ERR_INVALID_PARTICLE,
                    "{b:?}"
                );
                assert_eq!(
                    gdisph_gdisph_force_3d_f64(object, b, &d, &j, &d, &mut f),
                    GDISPH_ERR_INVALID_PARTICLE,
                    "{b:?} {f:?}"
                );
            }
        }
        assert_eq!(s, before);
        assert_eq!(f.du_dt, 9.0);
    }
    // The unused components of a 1D or 2D particle are not read.
    let flat = gdisph_particle_f64 { position: [0.0, f64::NAN, f64::NAN], velocity: [0.0, f64::INFINITY, 0.0], ..i };
    let mut s = gdisph_density_sum_f64::default();
    assert_eq!(unsafe { gdisph_gdisph_density_self_1d_f64(object, &flat, &mut s) }, GDISPH_OK);
    // Derived quantities that no density finish gives.
    let bad_derived = [
        gdisph_derived_f64 { y: 0.0, ..d },
        gdisph_derived_f64 { rho: -1.0, ..d },
        gdisph_derived_f64 { pressure: f64::NAN, ..d },
        gdisph_derived_f64 { sound_speed: -1.0, ..d },
        gdisph_derived_f64 { f_grad: 0.0, ..d },
        gdisph_derived_f64 { balsara: 1.5, ..d },
        gdisph_derived_f64 { x: f64::INFINITY, ..d },
    ];
    let mut f = gdisph_force_f64::default();
    for b in &bad_derived {
        assert_eq!(unsafe { gdisph_gdisph_force_3d_f64(object, &i, b, &j, &d, &mut f) }, GDISPH_ERR_INVALID_DERIVED);
    }
    // The density finish's own errors.
    let empty = gdisph_density_sum_f64::default();
    let cold = gdisph_particle_f64 { u: 0.0, ..i };
    let nan_sum = gdisph_density_sum_f64 { div: f64::NAN, ..sum };
    unsafe {
        assert_eq!(
            gdisph_gdisph_density_finish_3d_f64(object, &i, &empty, &mut d.clone()),
            GDISPH_ERR_NON_POSITIVE_DENSITY
        );
        assert_eq!(
            gdisph_gdisph_density_finish_3d_f64(object, &cold, &sum, &mut d.clone()),
            GDISPH_ERR_NON_POSITIVE_WEIGHT
        );
        assert_eq!(
            gdisph_gdisph_density_finish_3d_f64(object, &i, &nan_sum, &mut d.clone()),
            GDISPH_ERR_INVALID_ARGUMENT
        );
    }
    // Null pointers, argument by argument.
    unsafe {
        assert_eq!(gdisph_gdisph_force_3d_f64(null(), &i, &d, &j, &d, &mut f), GDISPH_ERR_NULL_POINTER);
        assert_eq!(gdisph_gdisph_force_3d_f64(object, null(), &d, &j, &d, &mut f), GDISPH_ERR_NULL_POINTER);
        assert_eq!(gdisph_gdisph_force_3d_f64(object, &i, null(), &j, &d, &mut f), GDISPH_ERR_NULL_POINTER);
        assert_eq!(gdisph_gdisph_force_3d_f64(object, &i, &d, null(), &d, &mut f), GDISPH_ERR_NULL_POINTER);
        assert_eq!(gdisph_gdisph_force_3d_f64(object, &i, &d, &j, null(), &mut f), GDISPH_ERR_NULL_POINTER);
        assert_eq!(gdisph_gdisph_force_3d_f64(object, &i, &d, &j, &d, null_mut()), GDISPH_ERR_NULL_POINTER);
        assert_eq!(gdisph_gdisph_density_self_3d_f64(object, &i, null_mut()), GDISPH_ERR_NULL_POINTER);
        assert_eq!(gdisph_gdisph_density_neighbour_3d_f64(object, &i, &j, null_mut()), GDISPH_ERR_NULL_POINTER);
        assert_eq!(gdisph_gdisph_density_finish_3d_f64(object, &i, null(), &mut d.clone()), GDISPH_ERR_NULL_POINTER);
        // A misaligned pointer is rejected like a null one.
        let misaligned = (&raw const i).cast::<u8>().wrapping_add(1).cast::<gdisph_particle_f64>();
        assert_eq!(gdisph_gdisph_force_3d_f64(object, misaligned, &d, &j, &d, &mut f), GDISPH_ERR_NULL_POINTER);
        assert_eq!(gdisph_gdisph_free_f64(object), GDISPH_OK);
    }
}

#[test]
fn coincident_particles_give_only_a_signal_velocity() {
    let mut params =
        gdisph_gdisph_params_f64 { gamma: 1.4, kernel: 0, solver: 0, pressure_switch: 0, switch_beta: 1.0 };
    unsafe { gdisph_gdisph_params_default_f64(&mut params) };
    let object = new_gdisph(&params);
    let i = gdisph_particle_f64 { position: [0.1; 3], velocity: [0.0; 3], mass: 1.0, u: 1.0, h: 0.5 };
    let mut sum = gdisph_density_sum_f64::default();
    let mut d = gdisph_derived_f64::default();
    let mut f = gdisph_force_f64::default();
    unsafe {
        assert_eq!(gdisph_gdisph_density_self_3d_f64(object, &i, &mut sum), GDISPH_OK);
        assert_eq!(gdisph_gdisph_density_finish_3d_f64(object, &i, &sum, &mut d), GDISPH_OK);
        assert_eq!(gdisph_gdisph_force_3d_f64(object, &i, &d, &i, &d, &mut f), GDISPH_OK);
        assert_eq!(gdisph_gdisph_free_f64(object), GDISPH_OK);
    }
    assert_eq!((f.dv_dt, f.du_dt), ([0.0; 3], 0.0));
    assert_eq!(f.v_sig, 2.0 * d.sound_speed);
}

#[test]
fn error_messages() {
    let message = |code: c_int| {
        let mut m: *const c_char = null();
        let rc = unsafe { gdisph_error_message(code, &mut m) };
        (rc, unsafe { CStr::from_ptr(m) }.to_str().unwrap().to_owned())
    };
    assert_eq!(message(GDISPH_OK), (GDISPH_OK, "success".to_owned()));
    assert_eq!(message(GDISPH_ERR_NO_CONVERGENCE).0, GDISPH_OK);
    assert_eq!(message(12345), (GDISPH_ERR_INVALID_ARGUMENT, "unknown error code".to_owned()));
    assert_eq!(unsafe { gdisph_error_message(0, null_mut()) }, GDISPH_ERR_NULL_POINTER);
}

/// The configuration of the C and Fortran examples' GDISPH pair (kernel/capi/examples): the
/// kernel crate's own numbers, printed for comparison with what the examples print.
#[test]
fn example_pair_reference_values() {
    let gas = IdealGas::new(1.4).unwrap();
    let scheme = rs::Gdisph::new(gas, Exact::default());
    let k = WendlandC2;
    let pi = rs::Particle {
        position: Vector::new([0.0, 0.0, 0.0]),
        velocity: Vector::new([0.3, 0.1, 0.0]),
        mass: 1.0,
        u: 2.0,
        h: 0.5,
    };
    let pj = rs::Particle {
        position: Vector::new([0.6, 0.2, -0.1]),
        velocity: Vector::new([-0.2, 0.0, 0.05]),
        mass: 1.2,
        u: 1.5,
        h: 0.45,
    };
    let derived = |a: &rs::Particle<f64, 3>, b: &rs::Particle<f64, 3>| {
        let mut s = DensitySum::default();
        s.add_self(&k, a.mass * a.u, a);
        s.add_neighbour(&k, b.mass * b.u, a, b, &Pair::new(a.position - b.position));
        Scheme::<f64, 3>::finish_density(&scheme, a, &s).unwrap()
    };
    let (di, dj) = (derived(&pi, &pj), derived(&pj, &pi));
    let side = |p, d| rs::Side { particle: p, derived: d, gradients: None };
    let fi = scheme.force(&k, &side(&pi, &di), &side(&pj, &dj), &Pair::new(pi.position - pj.position)).unwrap();
    let fj = scheme.force(&k, &side(&pj, &dj), &side(&pi, &di), &Pair::new(pj.position - pi.position)).unwrap();
    println!("dv_i/dt = {:?}, du_i/dt = {:e}, v_sig = {:e}", fi.dv_dt.0, fi.du_dt, fi.v_sig);
    println!("dv_j/dt = {:?}, du_j/dt = {:e}", fj.dv_dt.0, fj.du_dt);
    // Approaching particles heat up, and momentum is conserved.
    assert!(fi.du_dt > 0.0 && fj.du_dt > 0.0);
    for c in 0..3 {
        assert!((pi.mass * fi.dv_dt[c] + pj.mass * fj.dv_dt[c]).abs() < 1e-14);
    }
}

#[test]
fn pass_functions_check_their_arrays_and_indices() {
    let mut params =
        gdisph_gdisph_params_f64 { gamma: 0.0, kernel: 0, solver: 0, pressure_switch: 0, switch_beta: 0.0 };
    assert_eq!(unsafe { gdisph_gdisph_params_default_f64(&mut params) }, GDISPH_OK);
    let object = new_gdisph(&params);
    let ps = particles(2);
    let n = ps.len();
    let all: Vec<gdisph_pair> = (0..n as u32).flat_map(|i| (0..n as u32).map(move |j| gdisph_pair { i, j })).collect();
    let mut sums = vec![gdisph_density_sum_f64::default(); n];
    let density = |pairs: *const gdisph_pair, n_pairs: usize, particles: &[gdisph_particle_f64], sums: &mut [_]| unsafe {
        gdisph_gdisph_density_pass_3d_f64(object, particles.as_ptr(), n, pairs, n_pairs, sums.as_mut_ptr())
    };
    // An index out of range, a NULL pair list, an invalid particle: nothing is written.
    let out_of_range = [gdisph_pair { i: 0, j: n as u32 }];
    assert_eq!(density(out_of_range.as_ptr(), 1, &ps, &mut sums), GDISPH_ERR_INVALID_ARGUMENT);
    assert_eq!(density(null(), 1, &ps, &mut sums), GDISPH_ERR_NULL_POINTER);
    let mut bad = ps.clone();
    bad[n - 1].h = -1.0;
    assert_eq!(density(all.as_ptr(), all.len(), &bad, &mut sums), GDISPH_ERR_INVALID_PARTICLE);
    assert!(sums.iter().all(|s| *s == gdisph_density_sum_f64::default()));
    // No pairs (then the list may be NULL) is a pass that adds nothing.
    assert_eq!(density(null(), 0, &ps, &mut sums), GDISPH_OK);
    assert!(sums.iter().all(|s| *s == gdisph_density_sum_f64::default()));
    assert_eq!(density(all.as_ptr(), all.len(), &ps, &mut sums), GDISPH_OK);

    let mut derived = vec![gdisph_derived_f64::default(); n];
    let code = unsafe { gdisph_gdisph_density_finish_pass_3d_f64(object, ps.as_ptr(), sums.as_ptr(), n, null_mut()) };
    assert_eq!(code, GDISPH_ERR_NULL_POINTER);
    let code = unsafe {
        gdisph_gdisph_density_finish_pass_3d_f64(object, ps.as_ptr(), sums.as_ptr(), n, derived.as_mut_ptr())
    };
    assert_eq!(code, GDISPH_OK);

    let pairs: Vec<gdisph_pair> = all.iter().copied().filter(|p| p.i != p.j).collect();
    let mut forces = vec![gdisph_force_f64::default(); n];
    let force = |pairs: &[gdisph_pair], derived: &[gdisph_derived_f64], forces: &mut [gdisph_force_f64]| unsafe {
        gdisph_gdisph_force_pass_3d_f64(
            object,
            ps.as_ptr(),
            derived.as_ptr(),
            n,
            pairs.as_ptr(),
            pairs.len(),
            forces.as_mut_ptr(),
        )
    };
    assert_eq!(force(&out_of_range, &derived, &mut forces), GDISPH_ERR_INVALID_ARGUMENT);
    let mut bad = derived.clone();
    bad[0].balsara = 2.0;
    assert_eq!(force(&pairs, &bad, &mut forces), GDISPH_ERR_INVALID_DERIVED);
    assert!(forces.iter().all(|f| *f == gdisph_force_f64::default()));
    assert_eq!(force(&pairs, &derived, &mut forces), GDISPH_OK);
    assert!(forces.iter().any(|f| f.du_dt != 0.0));
    let code = unsafe {
        gdisph_gdisph_force_pass_3d_f64(
            null(),
            ps.as_ptr(),
            derived.as_ptr(),
            n,
            pairs.as_ptr(),
            pairs.len(),
            forces.as_mut_ptr(),
        )
    };
    assert_eq!(code, GDISPH_ERR_NULL_POINTER);
    assert_eq!(unsafe { gdisph_gdisph_free_f64(object) }, GDISPH_OK);
}
