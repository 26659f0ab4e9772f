//! Every approximate Riemann solver (HLL, HLLC, PVRS, TRRS, TSRS, ANRS) on arbitrary
//! (γ, ρ, u, p) pairs, in f64 and f32: a finite, non-negative, mirror-symmetric answer or a
//! typed error, never a panic; the flux is finite or a typed error too.
#![no_main]

use gdisph_kernel::riemann::laws;
use gdisph_kernel::riemann::{RiemannSolver, Side, SolverKind, State};
use gdisph_kernel::{IdealGas, Real};
use libfuzzer_sys::fuzz_target;

include!("common.rs");

fn check<T: Real>(kind: SolverKind, v: &[f64]) {
    let Ok(gas) = IdealGas::new(T::lit(v[0])) else { return };
    let Ok(l) = State::new(&gas, Side::Left, T::lit(v[1]), T::lit(v[2]), T::lit(v[3])) else { return };
    let Ok(r) = State::new(&gas, Side::Right, T::lit(v[4]), T::lit(v[5]), T::lit(v[6])) else { return };
    let solver = kind.solver::<T>();
    if let Ok(f) = solver.flux(&gas, &l, &r) {
        assert!(f.mass.is_finite() && f.momentum.is_finite() && f.energy.is_finite(), "{kind:?}: {f:?}");
    }
    let Ok(s) = solver.solve(&gas, &l, &r) else { return };
    assert_eq!(laws::finite(&s), Ok(()), "{kind:?}: {s:?}");
    assert!(s.p >= T::zero() && s.rho_left >= T::zero() && s.rho_right >= T::zero(), "{kind:?}: {s:?}");
    // ρ* > 0 behind a wave into gas at p* > 0 (unless it is below the smallest normal number):
    // in f32 too, where it used to underflow next to a vacuum.
    assert_eq!(laws::positivity(&gas, &l, &r, &s), Ok(()), "{kind:?}: {s:?}");
    let (ml, mr) = laws::mirrored(&l, &r);
    if let Ok(m) = solver.solve(&gas, &ml, &mr) {
        assert_eq!(laws::mirror_symmetry(&s, &m), Ok(()), "{kind:?}");
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((selector, v)) = decode(data, 7) else { return };
    let approximate: Vec<SolverKind> = SolverKind::ALL.into_iter().filter(|k| *k != SolverKind::Exact).collect();
    let kind = approximate[usize::from(selector >> 1) % approximate.len()];
    if selector & 1 == 0 { check::<f64>(kind, &v) } else { check::<f32>(kind, &v) }
});
